"""Physical sanity limits and resource budgets, checked before a run starts.

One place for the ranges that make a scenario meaningful and a run affordable:

* bodies: mu, R and the zonal coefficients in physical ranges (:func:`check_primary`), the
  perturber outside the primary and not absurdly far (:func:`check_perturber`);
* the orbit inside the primary's Hill sphere (:func:`hill_radius_km`,
  :func:`check_orbit_in_hill_sphere`):
  ``r_H = rho_p (mu / (3 mu_p))^(1/3)`` (Hamilton & Burns 1992; Murray & Dermott, *Solar System
  Dynamics*, eq. 3.75); an apoapsis beyond it is refused, beyond half of it warned (orbits
  there are rarely bound for long);
* the tether: length, and a tip speed ``Omega L`` below :data:`MAX_TIP_SPEED_KM_S`;
* a step budget for the full model (:func:`estimate_full_model_steps`): about
  :data:`STEPS_PER_PERIOD` Taylor steps per spin or orbital period (measured: 15-17 steps per
  spin period at rtol = 1e-12 for 600, 60 and 10 s spins, docs/decisions.md), refused above
  :data:`MAX_STEPS` (environment ``TETHERDYN_MAX_STEPS`` overrides); the wall-time estimate and
  the note before a long run are the cost model's (:mod:`tetherdyn.models.cost`);
* counts of grid points and samples capped by memory (:func:`check_count`,
  :func:`max_output_samples`).
"""

from __future__ import annotations

import math
import os
import re
import warnings
from dataclasses import dataclass
from typing import Any

from .errors import InputError, NoteWarning

__all__ = [
    "PHYSICAL_LIMITS",
    "toml_table",
    "Limit",
    "check_limit",
    "check_spin_rate",
    "BYTES_PER_SAMPLE",
    "LENGTH_RANGE_KM",
    "MAX_ABS_ZONAL",
    "MAX_PERTURBER_DISTANCE_KM",
    "MAX_STEPS",
    "MAX_TIP_SPEED_KM_S",
    "MU_RANGE_KM3_S2",
    "RADIUS_RANGE_KM",
    "SECONDS_PER_NODE_STEP",
    "SECONDS_PER_STEP",
    "STEPS_PER_SEGMENT_PERIOD",
    "STEPS_PER_PERIOD",
    "WARN_STEPS",
    "CostWarning",
    "MAX_SAMPLES",
    "check_count",
    "check_orbit_in_hill_sphere",
    "check_perturber",
    "check_primary",
    "check_step_budget",
    "check_tether",
    "estimate_elastic_steps",
    "estimate_full_model_steps",
    "hill_radius_km",
    "max_output_samples",
]


@dataclass(frozen=True)
class Limit:
    """One row of :data:`PHYSICAL_LIMITS`: a range and why.

    Attributes
    ----------
    low, high : float
        The range (inclusive, in ``unit``).
    unit : str
        Its unit, as the messages print it.
    reason : str
        Why these bounds (printed with a refusal).
    """

    low: float
    high: float
    unit: str
    reason: str


#: every number we take, in one table: name -> (range, unit, reason). ``check_limit`` refuses
#: a value outside (or not finite) with the reason; the CLI's flags take their ranges from here.
PHYSICAL_LIMITS: dict[str, Limit] = {
    "mu_km3_s2": Limit(1e-6, 2e11, "km^3/s^2", "from small moons (Deimos 9.6e-5) to the Sun"),
    "radius_km": Limit(1e-3, 1e6, "km", "a metre to ten solar radii"),
    "perturber_distance_km": Limit(1e-3, 1e11, "km", "out to ~670 au"),
    "semi_major_axis_km": Limit(1e-3, 1e11, "km", "bound orbits end far inside ~670 au"),
    "length_km": Limit(1e-9, 1e5, "km", "a micrometre (the frozen tools' L = 0) to 100 000 km"),
    "end_mass_kg": Limit(
        1e-12,
        1e7,
        "kg",
        "up to 10 000 t (the ISS is 420 t); 1e-12 kg stands in for the ends of a bare cable",
    ),
    "cable_mass_kg": Limit(0.0, 1e7, "kg", "none (a massless cable) to 10 000 t, as an end"),
    "angle_deg": Limit(
        -360.0, 360.0, "deg", "an angle beyond a full turn is a slip: give it modulo 360"
    ),
    "duration_days": Limit(
        1e-3 / 86400.0, 1e6, "days", "from the shortest output step (1 ms) to ~2700 years"
    ),
    "output_step_s": Limit(1e-3, 1e12, "s", "a millisecond at least"),
    "spin_period_s": Limit(
        1.0,
        1e12,
        "s",
        "a tether faster than a turn a second has tips beyond 3 km/s for any length over 1 km, "
        "above the characteristic velocity of the strongest fibre",
    ),
    "tip_speed_km_s": Limit(
        0.0,
        8.0,
        "km/s",
        "three times the characteristic velocity sqrt(2 sigma / rho) = 2.7 km/s of Zylon, the "
        "strongest fibre in use: a tapered tether that fast weighs ~4e4 times its end mass "
        "(Moravec 1977)",
    ),
    # the elastic line (docs/physics.md section 13; tetherdyn.tether.materials for real fibres)
    "diameter_mm": Limit(
        1e-3, 1e3, "mm", "a micrometre (a tenth of one fibre) to a metre (a hawser)"
    ),
    "young_modulus_gpa": Limit(
        1e-3,
        1e5,
        "GPa",
        "softer than rubber (~0.01 GPa) to 100 times graphene (1 TPa), room for the stiff limit",
    ),
    "density_kg_m3": Limit(
        1.0, 1e5, "kg/m^3", "an aerogel (~1 kg/m^3) to four times osmium (22 590 kg/m^3)"
    ),
    "damping_ratio": Limit(
        0.0,
        10.0,
        "-",
        "of the line's highest axial mode: 1 is critical, beyond 10 the segments are dashpots",
    ),
    "beads": Limit(
        1,
        256,
        "beads",
        'one at least (none: model = "rigid"); the state grows as 6 (N + 2) and the cost per '
        "day as N^2 (256 beads: ~800 times 8)",
    ),
}

#: gravitational parameters from small moons (Deimos 9.6e-5) to the Sun (1.33e11) [km^3/s^2]
MU_RANGE_KM3_S2 = (PHYSICAL_LIMITS["mu_km3_s2"].low, PHYSICAL_LIMITS["mu_km3_s2"].high)
#: reference radii [km]
RADIUS_RANGE_KM = (PHYSICAL_LIMITS["radius_km"].low, PHYSICAL_LIMITS["radius_km"].high)
#: |J_n| bound: the most oblate bodies have J2 ~ 1.5e-2 (Saturn 1.6e-2)
MAX_ABS_ZONAL = 0.1
#: farthest perturber [km] (~ 670 au)
MAX_PERTURBER_DISTANCE_KM = PHYSICAL_LIMITS["perturber_distance_km"].high
#: tether length [km]: 1 micrometre (the frozen tools' "L = 0" stand-in) to 100 000 km
LENGTH_RANGE_KM = (PHYSICAL_LIMITS["length_km"].low, PHYSICAL_LIMITS["length_km"].high)
#: speed of the faster end about the centre of mass, Omega_perp max|s_j| [km/s]
MAX_TIP_SPEED_KM_S = PHYSICAL_LIMITS["tip_speed_km_s"].high
#: Taylor steps per shortest period (spin or orbit), measured at rtol = 1e-12
STEPS_PER_PERIOD = 16.0
#: wall time per full-model step [s] (measured ~1.6e-5 s on the CI machine, two end masses)
SECONDS_PER_STEP = 2e-5
WARN_STEPS = 2e6
#: Taylor steps per period of the elastic model's highest segment mode (measured 0.88 at rtol
#: 1e-12 for 8 and 16 beads on the nominal line, docs/decisions.md "The elastic tether")
STEPS_PER_SEGMENT_PERIOD = 0.9
#: wall time of one elastic-model step per node [s] (measured on the shared 2-core machine)
SECONDS_PER_NODE_STEP = 1.5e-5
MAX_STEPS = 5e8
#: most samples of one Monte Carlo (``tetherdyn montecarlo --samples``)
MAX_SAMPLES = 100_000
#: memory per output sample in a run (states, elements, derived series, netCDF buffers) [bytes]
BYTES_PER_SAMPLE = 600


class CostWarning(NoteWarning):
    """A run that will take long or use much memory (a note the CLI prints before the work)."""


def _in(name: str, v: float, lo: float, hi: float, unit: str) -> None:
    if not (math.isfinite(v) and lo <= v <= hi):
        raise InputError(f"{name} must lie in [{lo:g}, {hi:g}] {unit}, got {v!r}")


def check_limit(kind: str, value, what: str) -> float:
    """``value`` as a float inside the row ``kind`` of :data:`PHYSICAL_LIMITS`.

    Parameters
    ----------
    kind : str
        A key of :data:`PHYSICAL_LIMITS` (``"end_mass_kg"``, ``"angle_deg"``, ...).
    value : float
        The number.
    what : str
        Its name in the message (``"[tether] mass1_kg"``).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    InputError
        Not a finite number in the range; the message gives the range and its reason.
    """
    lim = PHYSICAL_LIMITS[kind]
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and lim.low <= v <= lim.high):
        raise InputError(
            f"{what} must lie in [{lim.low:g}, {lim.high:g}] {lim.unit}, got {value!r}: "
            f"{lim.reason}"
        )
    return v


def check_spin_rate(
    mu_km3_s2: float, a_km: float, e: float, spin_rate_rad_s: float, what: str
) -> None:
    """The spin must keep the cable taut in every attitude at periapsis: Omega_perp > n_p.

    The tension per end mass is s (Omega^2 + (mu / r^3)(3 (u.r)^2 - 1)) to first order in the
    tide (docs/physics.md section 4), least for a rod across the radius: a spin slower than
    ``n_p = sqrt(mu / r_p^3)`` lets the cable go slack there, and the averaged models, which
    expand in n / Omega_perp, are not valid. The same rule for every command that takes a spin
    with an orbit (scenarios, ``precession rate|period``).

    Parameters
    ----------
    mu_km3_s2 : float
        GM of the primary (km^3/s^2).
    a_km : float
        Semi-major axis (km).
    e : float
        Eccentricity (-).
    spin_rate_rad_s : float
        Omega_perp (rad/s).
    what : str
        The spin's name in the message.

    Raises
    ------
    InputError
        Omega_perp <= n_p.
    """
    r_p = a_km * (1.0 - e)
    n_p = math.sqrt(mu_km3_s2 / r_p**3)
    if not spin_rate_rad_s > n_p:
        raise InputError(
            f"{what}: a spin period of {2 * math.pi / spin_rate_rad_s:.4g} s is too slow for this "
            f"orbit (n/Omega_perp = {math.sqrt(mu_km3_s2 / a_km**3) / spin_rate_rad_s:.3g}): the "
            f"cable goes slack across the radius at periapsis unless Omega_perp > "
            f"sqrt(mu / r_p^3), a period below {2 * math.pi / n_p:.4g} s"
        )


def check_primary(mu_km3_s2: float, radius_km: float, zonal) -> None:
    """Physical ranges of a primary: mu, R and |J_n| <= :data:`MAX_ABS_ZONAL`.

    Parameters
    ----------
    mu_km3_s2 : float
        Gravitational parameter (km^3/s^2), in :data:`MU_RANGE_KM3_S2`.
    radius_km : float
        Reference radius (km), in :data:`RADIUS_RANGE_KM`.
    zonal : Sequence[float]
        Unnormalised (J2, J3, ...) (-).

    Raises
    ------
    InputError
        For a value outside its range or not finite.
    """
    _in("primary mu", mu_km3_s2, *MU_RANGE_KM3_S2, "km^3/s^2")
    _in("primary radius", radius_km, *RADIUS_RANGE_KM, "km")
    for k, j in enumerate(zonal):
        if not (math.isfinite(j) and abs(j) <= MAX_ABS_ZONAL):
            raise InputError(
                f"zonal coefficient J{k + 2} = {j!r} is outside [-{MAX_ABS_ZONAL}, {MAX_ABS_ZONAL}]"
                " (unnormalised J_n)"
            )


def check_perturber(mu_km3_s2: float, distance_km: float) -> None:
    """Physical ranges of a circular perturber.

    Parameters
    ----------
    mu_km3_s2 : float
        Gravitational parameter (km^3/s^2), in :data:`MU_RANGE_KM3_S2`.
    distance_km : float
        Orbit radius (km), in [1e-3, :data:`MAX_PERTURBER_DISTANCE_KM`].

    Raises
    ------
    InputError
        For a value outside its range or not finite.
    """
    _in("perturber mu", mu_km3_s2, *MU_RANGE_KM3_S2, "km^3/s^2")
    _in("perturber distance", distance_km, 1e-3, MAX_PERTURBER_DISTANCE_KM, "km")


def hill_radius_km(
    primary_mu_km3_s2: float, perturber_mu_km3_s2: float, distance_km: float
) -> float:
    """Hill radius of the primary in the perturber's field, r_H = rho_p (mu / (3 mu_p))^(1/3).

    Parameters
    ----------
    primary_mu_km3_s2 : float
        GM of the primary (km^3/s^2).
    perturber_mu_km3_s2 : float
        GM of the perturber (km^3/s^2).
    distance_km : float
        Distance between them (km).

    Returns
    -------
    float
        r_H (km).

    References
    ----------
    Hamilton and Burns 1992, Icarus 96; Murray and Dermott, Solar System Dynamics (1999),
    eq. 3.75.
    """
    return distance_km * (primary_mu_km3_s2 / (3.0 * perturber_mu_km3_s2)) ** (1.0 / 3.0)


def check_orbit_in_hill_sphere(system, a_km: float, e: float) -> None:
    """Refuse an apoapsis beyond the Hill sphere (or a perturber inside the primary); warn past
    half.

    Parameters
    ----------
    system : System
        Primary and perturber (circular: ``distance_km``; DE421: ``mean_distance_km``); no
        perturber: nothing is checked.
    a_km : float
        Semi-major axis of the orbit (km).
    e : float
        Eccentricity (-).

    Raises
    ------
    InputError
        Perturber inside the primary, Hill sphere inside the surface, or apoapsis a (1 + e)
        beyond r_H.

    Warns
    -----
    CostWarning
        Apoapsis beyond r_H / 2 (orbits there are rarely bound for long).
    """
    pt = system.perturber
    if pt is None:
        return
    pr = system.primary
    d_any: Any = getattr(pt, "distance_km", None)
    if d_any is None:
        d_any = getattr(pt, "mean_distance_km", 384400.0)
    d = float(d_any)
    # (mean_distance_km: the DE421 Earth seen from the Moon)
    if d <= pr.radius_km:
        raise InputError(
            f"the perturber {pt.name} at {d:g} km is inside {pr.name} (R = {pr.radius_km:g} km)"
        )
    rh = hill_radius_km(pr.mu_km3_s2, pt.mu_km3_s2, d)
    apo = a_km * (1.0 + e)
    if rh <= pr.radius_km:
        raise InputError(
            f"the Hill sphere of {pr.name} ({rh:.4g} km, perturber {pt.name} at {d:g} km) "
            "lies inside "
            f"its surface (R = {pr.radius_km:g} km): no bound orbit exists"
        )
    if apo >= rh:
        raise InputError(
            f"apoapsis a(1+e) = {apo:.6g} km lies beyond the Hill sphere of {pr.name} "
            f"(r_H = {rh:.6g} km with {pt.name} at {d:g} km): the orbit is not bound to it"
        )
    if apo >= 0.5 * rh:
        warnings.warn(
            f"apoapsis a(1+e) = {apo:.6g} km is beyond half the Hill radius of {pr.name} "
            f"(r_H = {rh:.6g} km): the orbit may escape",
            CostWarning,
            stacklevel=2,
        )


def check_tether(
    length_km: float,
    spin_rate_rad_s: float,
    end_offset_km: float | None = None,
    max_tip_speed_km_s: float | None = None,
    limit_reason: str | None = None,
) -> None:
    """Length, spin period and tip speed of a spinning tether, against :data:`PHYSICAL_LIMITS`.

    Parameters
    ----------
    length_km : float
        Cable length L (km).
    spin_rate_rad_s : float
        Spin rate Omega_perp (rad/s).
    end_offset_km : float | None
        Distance of the farther end from the centre of mass (km); None: L (an upper bound).
    max_tip_speed_km_s : float | None
        The material's tip-speed limit (km/s); None: the stated limit of the table.
    limit_reason : str | None
        Why that limit (the material's name and strength), for the message.

    Raises
    ------
    InputError
        Length or spin period outside the table, or a tip speed Omega_perp max|s_j| above the
        limit.
    """
    check_limit("length_km", length_km, "tether length_km")
    if not (math.isfinite(spin_rate_rad_s) and spin_rate_rad_s > 0):
        raise InputError(f"tether spin rate must be a positive number, got {spin_rate_rad_s!r}")
    check_limit("spin_period_s", 2 * math.pi / spin_rate_rad_s, "tether spin period")
    lim = PHYSICAL_LIMITS["tip_speed_km_s"]
    top = lim.high if max_tip_speed_km_s is None else max_tip_speed_km_s
    tip = spin_rate_rad_s * (length_km if end_offset_km is None else end_offset_km)
    if not tip <= top:
        raise InputError(
            f"tether spin too fast: its tip moves at {tip:.3g} km/s about the centre of mass, "
            f"above {top:g} km/s (spin period {2 * math.pi / spin_rate_rad_s:.3g} s, "
            f"L = {length_km:g} km): {limit_reason or lim.reason}"
        )


def estimate_full_model_steps(
    mu_km3_s2: float, a_km: float, e: float, duration_s: float, spin_rate_rad_s: float | None
) -> float:
    """Estimated Taylor steps of a full-model run: :data:`STEPS_PER_PERIOD` per shortest period.

    The shortest period is the spin period or the orbital period (scaled by (1 - e)^1.5 for the
    faster periapsis passage), whichever is shorter.

    Parameters
    ----------
    mu_km3_s2 : float
        GM of the primary (km^3/s^2).
    a_km : float
        Semi-major axis (km).
    e : float
        Eccentricity (-).
    duration_s : float
        Length of the run (s).
    spin_rate_rad_s : float | None
        Spin rate Omega_perp (rad/s); None or 0: a point mass (orbit period only).

    Returns
    -------
    float
        Steps (-), a budget estimate (measured 15-17 steps per spin period at rtol 1e-12).
    """
    t_orbit = 2 * math.pi * math.sqrt(a_km**3 / mu_km3_s2) * (1.0 - e) ** 1.5
    t_min = t_orbit if not spin_rate_rad_s else min(t_orbit, 2 * math.pi / spin_rate_rad_s)
    return STEPS_PER_PERIOD * duration_s / t_min


def _max_steps() -> float:
    try:
        return float(os.environ.get("TETHERDYN_MAX_STEPS", MAX_STEPS))
    except ValueError:
        return MAX_STEPS


def _duration_text(s: float) -> str:
    for unit, div in (("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if s >= div:
            return f"{s / div:.3g} {unit}"
    return f"{s:.3g} s"


def estimate_elastic_steps(duration_s: float, highest_mode_rad_s: float) -> float:
    """Estimated Taylor steps of the elastic bead model: limited by its fastest segment mode.

    :data:`STEPS_PER_SEGMENT_PERIOD` steps per period 2 pi / omega_max of the chain's highest
    axial mode (measured, docs/decisions.md "The elastic tether").

    Parameters
    ----------
    duration_s : float
        Length of the run (s).
    highest_mode_rad_s : float
        omega_max (rad/s), :attr:`tetherdyn.tether.elastic.BeadLine.highest_axial_mode_rad_s`.

    Returns
    -------
    float
        Steps.
    """
    return STEPS_PER_SEGMENT_PERIOD * duration_s * highest_mode_rad_s / (2 * math.pi)


def check_step_budget(
    steps: float, what: str = "the full model", wall_s: float | None = None
) -> None:
    """Refuse a run above the step limit, with its steps and wall time.

    The note about a long run that is not refused is the cost model's
    (:func:`tetherdyn.models.cost.say`).

    Parameters
    ----------
    steps : float
        Estimated steps (:func:`tetherdyn.models.cost.estimate_run`,
        :func:`estimate_elastic_steps`).
    what : str
        The run named in the message.
    wall_s : float | None
        Its estimated wall time (s); None: ``steps`` x :data:`SECONDS_PER_STEP`.

    Raises
    ------
    InputError
        Above :data:`MAX_STEPS` (or the environment's ``TETHERDYN_MAX_STEPS``).
    """
    wall = steps * SECONDS_PER_STEP if wall_s is None else wall_s
    text = f"{what} needs about {steps:.3g} integrator steps (~{_duration_text(wall)} of wall time)"
    limit = _max_steps()
    if not steps <= limit:
        raise InputError(
            f"{text}, above the limit of {limit:.3g}: shorten the run, spin slower, "
            "use an averaged "
            "model, or raise TETHERDYN_MAX_STEPS"
        )


def max_output_samples() -> int:
    """Samples one run may keep: a quarter of the physical memory at :data:`BYTES_PER_SAMPLE` each.

    Returns
    -------
    int
        The cap (at most 5e7; 4 GiB of memory assumed where the system does not say).
    """
    try:
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        mem = 4 * 2**30
    return int(min(5e7, 0.25 * mem / BYTES_PER_SAMPLE))


#: deepest nesting of arrays/tables accepted in a TOML file, and its longest text
MAX_TOML_DEPTH = 32
MAX_TOML_CHARS = 10_000_000


def _depth(x, level: int = 0) -> int:
    if level > MAX_TOML_DEPTH:
        return level
    if isinstance(x, dict):
        return max((_depth(v, level + 1) for v in x.values()), default=level)
    if isinstance(x, list):
        return max((_depth(v, level + 1) for v in x), default=level)
    return level


_TOML_TOKEN = re.compile(
    r'''"""(?:\\.|[^\\])*?"""{0,2}'''  # multi-line basic string
    r"|'''.*?'''{0,2}"  # multi-line literal string
    r'''|"(?:\\.|[^"\\\n])*"'''  # basic string
    r"|'[^'\n]*'"  # literal string
    r"|#[^\n]*"  # comment
    r"|[\[\]{}=,.\n]"  # punctuation
    r"|[^\"'#\[\]{}=,.\n]+"  # anything else: bare keys, numbers, dates, blanks
    r"|.",  # an unterminated quote: tomllib says what is wrong
    re.DOTALL,
)


#: a line with more dots than a dotted name may have parts (a name is on one line; the token
#: scan then decides whether they are a name's, outside strings and comments)
_MANY_DOTS = re.compile(rf"\.(?:[^\n.]*\.){{{MAX_TOML_DEPTH - 1}}}")


def check_toml_shape(text: str) -> None:
    """Refuse, in one linear pass, TOML whose keys or nesting would cost the parser dearly.

    tomllib resolves a dotted key of k parts (``a.b.c = 1``, ``[a.b.c]``) in O(k^2) time and
    memory (a 20,000-part key took 16.7 s and 2.4 GB) and recurses once per nested array or
    inline table (deep nesting ends in a quick RecursionError, refused by :func:`parse_toml`).
    This scan bounds the parts of every dotted name, and the bracket nesting on the way, by
    :data:`MAX_TOML_DEPTH` before tomllib sees the text; only a text with a line of more dots
    than that is scanned token by token (outside strings and comments).

    Parameters
    ----------
    text : str
        The TOML document.

    Raises
    ------
    InputError
        A dotted name of more than :data:`MAX_TOML_DEPTH` parts, or arrays and inline tables
        nested deeper.
    """
    if not _MANY_DOTS.search(text):
        return  # the common case, found in C: no line holds a name of too many parts
    parts = depth = 0
    after_dot = False
    for m in _TOML_TOKEN.finditer(text):
        tok = m.group()
        c = tok[0]
        if c in "[{":
            depth += 1
            if depth > MAX_TOML_DEPTH:
                raise InputError(f"malformed TOML: nested more than {MAX_TOML_DEPTH} levels deep")
        elif c in "]}":
            depth -= 1
        if c == ".":
            after_dot = True
            continue
        if c == '"' or c == "'" or (c not in "[]{}=,#\n" and tok.strip()):
            parts = parts + 1 if after_dot else 1
            if parts > MAX_TOML_DEPTH:
                raise InputError(
                    f"malformed TOML: a dotted name of more than {MAX_TOML_DEPTH} parts"
                )
        elif not tok.strip() and c != "\n":
            continue  # blanks around a dot
        else:
            parts = 0
        after_dot = False


def parse_toml(text: str) -> dict:
    """``tomllib.loads`` with every failure as a one-line :class:`InputError`.

    Malformed syntax, numbers too long to convert (Python's 4300-digit limit), nesting deeper
    than :data:`MAX_TOML_DEPTH` or dotted names of more parts (refused in linear time before
    parsing, :func:`check_toml_shape`) and texts longer than :data:`MAX_TOML_CHARS` are refused.

    Parameters
    ----------
    text : str
        The TOML document.

    Returns
    -------
    dict
        The parsed tables.

    Raises
    ------
    InputError
        For any of the failures above.
    """
    import tomllib

    if len(text) > MAX_TOML_CHARS:
        raise InputError(f"the TOML text is longer than {MAX_TOML_CHARS} characters")
    check_toml_shape(text)
    try:
        d = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"malformed TOML: {exc}") from None
    except RecursionError:
        raise InputError("malformed TOML: nested too deeply") from None
    except ValueError as exc:  # e.g. an integer with thousands of digits
        raise InputError(f"malformed TOML: {str(exc).split(';')[0]}") from None
    if _depth(d) > MAX_TOML_DEPTH:
        raise InputError(f"malformed TOML: nested more than {MAX_TOML_DEPTH} levels deep")
    return d


def toml_table(d: dict, name: str, allowed) -> dict | None:
    """Table ``[name]`` of a parsed TOML document, holding only ``allowed`` keys.

    Parameters
    ----------
    d : dict
        The document (:func:`parse_toml`).
    name : str
        The table's name.
    allowed : Collection[str]
        Its keys.

    Returns
    -------
    dict or None
        The table; None when the document has none.

    Raises
    ------
    InputError
        ``[name]`` is not a table, or holds a key not allowed (all named, and the allowed ones).
    """
    if name not in d:
        return None
    t = d[name]
    if not isinstance(t, dict):
        raise InputError(f"[{name}] must be a table")
    unknown = set(t) - set(allowed)
    if unknown:
        raise InputError(
            f"unknown key(s) in [{name}]: {', '.join(sorted(unknown))}; "
            f"allowed: {', '.join(sorted(allowed))}"
        )
    return t


def check_count(n: float, limit: float, what: str, remedy: str) -> int:
    """Refuse a count above ``limit`` (before anything is allocated).

    Parameters
    ----------
    n : float
        The count (e.g. grid points or samples), possibly a float estimate.
    limit : float
        Largest count allowed.
    what : str
        What is counted, for the message.
    remedy : str
        What the user can do, for the message.

    Returns
    -------
    int
        ``int(n)``.

    Raises
    ------
    InputError
        Above the limit or not finite.
    """
    if not (math.isfinite(n) and n <= limit):
        raise InputError(f"{n:.4g} {what} exceed the limit of {limit:.4g}: {remedy}")
    return int(n)


def check_grid(t_grid: Any) -> Any:
    """An output grid as a float array: one-dimensional, finite, starting at 0, increasing.

    The one grid rule of every propagator (:mod:`tetherdyn.models.registry`).

    Parameters
    ----------
    t_grid : array_like
        Output times (s) since the epoch of t = 0.

    Returns
    -------
    numpy.ndarray
        The grid as float64 (s).

    Raises
    ------
    InputError
        Otherwise (empty, not 1-D, non-finite, not increasing or not starting at 0).
    """
    import numpy as np

    t = np.asarray(t_grid, dtype=float)
    if t.ndim != 1 or len(t) < 1:
        raise InputError("the output grid must be a non-empty 1-D array of times [s]")
    if not np.all(np.isfinite(t)):
        raise InputError("the output grid holds non-finite times")
    if t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise InputError("the output grid must be increasing and start at t = 0")
    return t
