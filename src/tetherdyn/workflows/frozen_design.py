"""Frozen designs as runs: the notebook door of ``tetherdyn frozen refine``.

:func:`frozen_design` takes the options of ``tetherdyn frozen refine`` as keyword arguments
(same names, same units: ``_km``, ``_deg``, ``_kg``, ``_s``) and returns a
:class:`FrozenDesign`: the periodic frozen orbit of the doubly averaged problem
(:func:`tetherdyn.frozen.refine.periodic.refine_frozen`), its flyable osculating start
(:func:`tetherdyn.frozen.refine.flyable.flyable_start`, corrected in the full model with
``full_model=True``: :mod:`tetherdyn.frozen.refine.full_refine`) and, with
``ephemeris="de421"``, its refinement for a mission window (:mod:`tetherdyn.frozen.real.window`).
The CLI prints :meth:`FrozenDesign.to_json` or :meth:`FrozenDesign.summary` and saves
:meth:`FrozenDesign.scenario`: one code path for both doors.

:func:`scenario_for` turns a flyable start into the full-model
:class:`~tetherdyn.workflows.scenario.Scenario` (osculating start, the attitude the design flies
in: :data:`tetherdyn.core.options.FLOWN_ATTITUDE`), which :meth:`FrozenDesign.propagate` runs
through :func:`tetherdyn.workflows.runner.run_scenario`, as ``tetherdyn propagate`` would.
Angles are degrees here, radians inside the frozen tools.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from ..core.errors import InputError
from ..core.options import FLOWN_ATTITUDE, check_design_attitude
from ..environment.bodies import System
from ..frozen.refine.flyable import FlyableStart
from ..tether.properties import POINT_MASS_ROD_LENGTH_KM, Tether
from .scenario import OrbitSpec, PropagationSpec, Scenario, TetherSpec

if TYPE_CHECKING:
    from ..frozen.real.window import WindowFrozenOrbit
    from ..frozen.refine.full_refine import FullModelFrozenStart
    from ..frozen.refine.periodic import PeriodicFrozenOrbit
    from ..models.trajectory import Trajectory

__all__ = ["FrozenDesign", "frozen_design", "scenario_for"]

#: ephemerides a window design can be refined with (``--ephemeris``)
EPHEMERIDES = ("de421",)


@dataclass(frozen=True, repr=False)
class FrozenDesign:
    """A refined frozen design and its flyable start (:func:`frozen_design` builds it).

    The refined elements are means (degrees, km): ``i_deg``, ``e`` and ``argp_deg`` are the
    doubly mean elements averaged over one period of the periodic orbit
    (:class:`~tetherdyn.frozen.refine.periodic.PeriodicFrozenOrbit`, kept as ``orbit``).
    ``start`` is the flyable osculating start at t = 0 (the full-model correction's with
    ``full_model=True``), ``flown_attitude`` the mode the full model flies it in (``"held"``
    for the held strategy: the spin axis stays along z; ``"free"`` for the orbit plane).

    Attributes
    ----------
    preset : str
        Primary preset.
    perturber : str
        Perturber preset (``"default"``: the preset's).
    a_km : float
        Mean semi-major axis (km).
    e_design : float
        Design eccentricity (-), the mean over one perturber period asked for.
    argp_design_deg : float
        Design argument of periapsis (deg): the family and branch.
    length_km : float
        Cable length L (km), 0 for a point mass.
    attitude : str
        Design strategy, ``"held"`` or ``"orbit-plane"``.
    system : System
        Primary (zonal field as truncated) and perturber the design was computed for.
    tether : Tether
        The tether (a vanishing rod for L = 0).
    orbit : PeriodicFrozenOrbit
        The periodic orbit of the doubly averaged problem.
    start : FlyableStart
        The flyable osculating start.
    full_model : FullModelFrozenStart or None
        The full-model correction (``full_model=True``), else None.
    full_model_periods : int or None
        Perturber periods the correction closed over.
    window : WindowFrozenOrbit or None
        The mission-window refinement (``ephemeris="de421"``), else None.
    ephemeris : str or None
        ``"de421"`` for a window design.
    bodies : tuple[str, ...]
        The window's DE421 bodies.
    field : str or None
        The lunar field whose zonals and GM the design used (``"lp165p"``, ``"grgm1200a"``),
        None: the preset's.
    """

    preset: str
    perturber: str
    a_km: float
    e_design: float
    argp_design_deg: float
    length_km: float
    attitude: str
    system: System
    tether: Tether
    orbit: PeriodicFrozenOrbit
    start: FlyableStart
    full_model: FullModelFrozenStart | None = None
    full_model_periods: int | None = None
    window: WindowFrozenOrbit | None = None
    ephemeris: str | None = None
    bodies: tuple[str, ...] = ()
    field: str | None = None

    # --- the refined design (means; degrees and km) -------------------------------------------
    @property
    def i_deg(self) -> float:
        """Refined inclination (deg): doubly mean, averaged over one period of the orbit."""
        return self.orbit.i_deg

    @property
    def e(self) -> float:
        """Mean eccentricity (-) over one period (the design value, to the solver's tolerance)."""
        return self.orbit.e

    @property
    def argp_deg(self) -> float:
        """Mean argument of periapsis (deg) over one period."""
        return self.orbit.argp_deg

    @property
    def i_deg_first_order(self) -> float:
        """Inclination of the first-order (triply averaged) solution (deg)."""
        return self.orbit.i_deg_first_order

    @property
    def family(self) -> str:
        """Family of the design, ``"omega0"`` or ``"omega90"``."""
        return self.orbit.family

    @property
    def zonal_degree(self) -> int:
        """Highest zonal degree of the field the design was computed with."""
        return self.system.primary.degree

    @property
    def period_s(self) -> float:
        """Period T of the periodic orbit (s): the node's synodic period with the perturber."""
        return self.orbit.period_s

    @property
    def floquet_moduli(self) -> list[float]:
        """Moduli of the Floquet multipliers, largest first (all 1 when stable)."""
        return self.orbit.floquet_moduli

    @property
    def stable(self) -> bool | None:
        """Linearly stable (elliptic) periodic orbit."""
        return self.orbit.stable

    @property
    def stability_index(self) -> float | None:
        """Stability index s = (tr M - 2) / 2 of the monodromy matrix (|s| < 1: stable)."""
        return self.orbit.stability_index

    @property
    def libration_period_days(self) -> float | None:
        """Period of the linear libration about the orbit (days); None if unstable."""
        return self.orbit.libration_period_days

    @property
    def validity_ratio(self) -> float:
        """|dOmega/dt| / n_p: the small parameter of the perturber-period averaging."""
        return self.orbit.validity_ratio

    @property
    def osculating(self) -> dict[str, float]:
        """The flyable start: osculating a_km, e, i_deg, raan_deg, argp_deg, mean_anomaly_deg
        and the spin-axis angles phi1_deg, phi2_deg (primary equatorial frame, t = 0)."""
        return dict(self.start.osculating)

    @property
    def flown_attitude(self) -> str:
        """Spin-axis mode the full model flies the design in, ``"held"`` or ``"free"``."""
        return FLOWN_ATTITUDE[self.attitude]

    # --- what the CLI prints ------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        """The JSON object of ``tetherdyn frozen refine --json``.

        Returns
        -------
        dict[str, Any]
            The set-up, the refined orbit (``i_deg``, ``e``, ``argp_deg``,
            ``i_deg_first_order``), the Floquet moduli, stability and libration period (days),
            the validity ratio, the doubly mean and osculating starts, ``full_model_attitude``,
            and ``full_model`` / ``window`` when refined so.
        """
        o = self.orbit
        out: dict[str, Any] = {
            "family": o.family,
            "attitude": self.attitude,
            "preset": self.preset,
            "perturber": self.perturber,
            "zonal_degree": self.zonal_degree,
            "field": self.field,
            "a_km": self.a_km,
            "length_km": self.length_km,
            "i_deg": o.i_deg,
            "i_deg_first_order": o.i_deg_first_order,
            "e": o.e,
            "argp_deg": o.argp_deg,
            "floquet_moduli": o.floquet_moduli,
            "stable": o.stable,
            "stability_index": o.stability_index,
            "libration_period_days": o.libration_period_days,
            "validity_ratio": o.validity_ratio,
            "period_s": o.period_s,
            "doubly_mean_start": dict(o.start),
            "osculating": self.osculating,
            "full_model_attitude": self.flown_attitude,
        }
        line = getattr(self.tether, "elastic", None)
        if line is not None:  # a line: its stretch at the spin rate and the length to cut
            c = line.cable
            out.update(
                stretched_length_km=self.tether.length_km,
                length_to_cut_km=line.cut_length_km,
                cable_mass_kg=line.cable_mass_kg,
                max_tension_n=self.tether.max_tension_n,
                line={
                    "material": c.material.name,
                    "young_modulus_gpa": c.material.young_modulus_gpa,
                    "density_kg_m3": c.material.density_kg_m3,
                    "diameter_mm": c.diameter_mm,
                },
            )
        if self.full_model is not None:
            f = self.full_model
            out["full_model"] = {
                "i_deg": f.means["i_deg"],
                "means": f.means,
                "period_s": f.period_s,
                "correction": f.correction,
                "residual": f.residual,
                "iterations": f.iterations,
                "periods": self.full_model_periods,
            }
        if self.window is not None:
            out["window"] = {
                "ephemeris": self.ephemeris,
                "bodies": list(self.bodies),
                **self.window.to_json(),
            }
        return out

    def summary(self) -> str:
        """The text ``tetherdyn frozen refine`` prints (one line per figure).

        Returns
        -------
        str
            The design, its refined i, mean e and omega, Floquet moduli, validity ratio, the
            full-model correction and the window refinement (when done) and the osculating
            start.
        """
        o = self.orbit
        lines = [
            f"{o.family} (argp {self.argp_design_deg:g} deg), a = {self.a_km:g} km, "
            f"e = {self.e_design:g}, L = {self.length_km:g} km, zonal degree {self.zonal_degree}, "
            f"attitude {self.attitude}:",
            f"  i = {o.i_deg:.6f} deg (doubly mean, over one perturber period); first order "
            f"{o.i_deg_first_order:.6f} deg",
        ]
        line = getattr(self.tether, "elastic", None)
        if line is not None:
            lines.append(
                f"  line: {line.cable.diameter_mm:g} mm of {line.cable.material.name}, "
                f"{line.cable_mass_kg:.4g} kg, stretched at the spin rate to "
                f"{self.tether.length_km:.6f} km (max tension {self.tether.max_tension_n:.4g} N); "
                f"length to cut {line.cut_length_km:.6f} km"
            )
        lib = o.libration_period_days
        lines.append(
            f"  mean e = {o.e:.8g}, mean argp = {o.argp_deg:.6f} deg; Floquet moduli "
            + ", ".join(f"{m:.8f}" for m in o.floquet_moduli)
            + (f" (stable, libration period {lib:.0f} days)" if o.stable else " (unstable)")
        )
        lines.append(f"  validity ratio |dOmega/dt| / n_p = {o.validity_ratio:.4g}")
        if self.full_model is not None:
            f = self.full_model
            lines.append(
                f"  full model (start corrected by shooting): i = {f.means['i_deg']:.6f} deg "
                f"(mean over one perturber period of the one-orbit means), osculating i changed "
                f"by {f.correction['i_deg']:+.4f} deg"
            )
        lines.append(
            "  osculating start: " + ", ".join(f"{k} = {v:.9g}" for k, v in self.osculating.items())
        )
        if self.window is not None:
            w, d = self.window, self.window.deviations
            lines.append(
                f"  window {w.epoch} + {w.duration_days:g} d (DE421 {'+'.join(self.bodies)}): "
                f"mean start i = {w.i_deg:.6f} deg, e = {w.e0:.8g}, argp = {w.argp0_deg:.6f} deg"
            )
            lines.append(
                f"  over the window: |e - e_d| max {d['e_max_dev']:.3g} rms "
                f"{d['e_rms_dev']:.3g}, |argp - argp_d| max {d['argp_max_dev_deg']:.3g} rms "
                f"{d['argp_rms_dev_deg']:.3g} deg"
            )
        return "\n".join(lines)

    def __repr__(self) -> str:
        return "FrozenDesign: " + self.summary()

    # --- the design as a run ------------------------------------------------------------------
    @functools.cached_property
    def _window_start(self) -> tuple[System, FlyableStart]:
        """The window design's osculating start in the DE421 environment (computed on first use:
        a few one-orbit full-model runs)."""
        from ..frozen.real.window import ephemeris_system, flyable_window_start

        assert self.window is not None
        primary = self.system.primary
        state, oe, it, mismatch = flyable_window_start(
            self.window, primary, self.tether, bodies=self.bodies
        )
        oe = {**oe, "phi1_deg": 0.0, "phi2_deg": 0.0}  # held: h = z
        start = FlyableStart(
            osculating=oe, state=state, full_attitude="held", iterations=it, mismatch=mismatch
        )
        return ephemeris_system(primary, self.window.epoch, self.bodies), start

    def scenario(
        self,
        duration_days: float | None = None,
        output_step_s: float = 600.0,
        rtol: float = 1e-12,
    ) -> Scenario:
        """The full-model scenario of the flyable start, with the attitude as designed.

        A window design (``ephemeris="de421"``) starts from its window start (the osculating
        state whose one-orbit mean is the window-refined mean start, :func:`tetherdyn.frozen.
        real.window.flyable_window_start`) with the DE421 bodies from its epoch.

        Parameters
        ----------
        duration_days : float | None
            Length of the run (days); None: one period of the periodic orbit (the span the
            design's means are taken over), or the window of a window design.
        output_step_s : float
            Output step (s).
        rtol : float
            Full-model tolerance (-).

        Returns
        -------
        Scenario
            The scenario (``.save(path)`` writes it for ``tetherdyn propagate``).

        Raises
        ------
        InputError
            For a non-positive duration or step, or an rtol out of range.
        """
        system, start = self.system, self.start
        if duration_days is None:
            duration_days = (
                self.window.duration_days if self.window is not None else self.period_s / 86400.0
            )
        if self.window is not None:
            system, start = self._window_start
        return scenario_for(
            start,
            system,
            self.tether,
            duration_days,
            output_step_s,
            primary_preset=self.preset,
            perturber_preset=self.perturber,
            rtol=rtol,
        )

    def propagate(
        self,
        duration_days: float | None = None,
        output_step_s: float = 600.0,
        rtol: float = 1e-12,
        progress: bool = False,
    ) -> Trajectory:
        """Fly the design in the full model: :meth:`scenario` run by the scenario runner.

        Parameters
        ----------
        duration_days : float | None
            Length of the run (days); None as in :meth:`scenario`.
        output_step_s : float
            Output step (s).
        rtol : float
            Full-model tolerance (-).
        progress : bool
            Show a progress bar on the terminal.

        Returns
        -------
        Trajectory
            The full-model run (``.plot()``, ``.to_oem(path)``, ...).
        """
        from .runner import run_scenario

        return run_scenario(self.scenario(duration_days, output_step_s, rtol), progress=progress)


def _finite(name: str, value: float) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    return x


def _window_bodies(bodies: str | Sequence[str]) -> tuple[str, ...]:
    from ..environment.ephemeris import EPHEMERIS_BODIES

    names = bodies.split(",") if isinstance(bodies, str) else list(bodies)
    out = tuple(str(b).strip() for b in names if str(b).strip())
    if not out or any(b not in EPHEMERIS_BODIES for b in out) or len(set(out)) != len(out):
        raise InputError(f"bodies must be distinct names from {list(EPHEMERIS_BODIES)}")
    return out


def _check_window(epoch: str | None, duration_days: float | None, attitude: str) -> None:
    from ..environment.ephemeris import DE421_SPAN_JD, julian_date_tdb

    if epoch is None or duration_days is None:
        raise InputError("ephemeris needs epoch and duration_days (the mission window)")
    if attitude != "held":
        raise InputError("ephemeris refines the held attitude only")
    if not (math.isfinite(duration_days) and duration_days > 0):
        raise InputError(f"duration_days must be a positive number, got {duration_days!r}")
    jd = julian_date_tdb(epoch)
    if jd < DE421_SPAN_JD[0] or jd + duration_days > DE421_SPAN_JD[1]:
        raise InputError("the window must lie within DE421's span (1899-12-04 to 2200-02-01)")


def frozen_design(
    *,
    a_km: float,
    e: float,
    argp_deg: float,
    length_km: float,
    preset: str = "moon",
    perturber: str = "default",
    zonal_degree: int | None = None,
    mass1_kg: float = 500.0,
    mass2_kg: float = 500.0,
    cable_mass_kg: float = 0.0,
    spin_period_s: float = 600.0,
    attitude: str = "held",
    full_model: bool = False,
    full_model_periods: int | None = None,
    ephemeris: str | None = None,
    epoch: str | None = None,
    duration_days: float | None = None,
    raan_deg: float = 0.0,
    bodies: str | Sequence[str] = ("earth", "sun"),
    field: str | None = None,
    material: str | None = None,
    young_modulus_gpa: float | None = None,
    density_kg_m3: float | None = None,
    diameter_mm: float | None = None,
) -> FrozenDesign:
    """A frozen design refined to a periodic orbit of the doubly averaged problem, and its
    flyable start: ``tetherdyn frozen refine`` as a function (same options, same units).

    Parameters
    ----------
    a_km : float
        Mean semi-major axis (km), above the radius.
    e : float
        Design eccentricity (-), in (0, 1): the mean over one perturber period.
    argp_deg : float
        Family and branch: 0, 90, 180 or 270 (deg).
    length_km : float
        Tether length L (km), >= 0 (0: a point mass).
    preset : str
        Primary preset (``"moon"``, ``"europa"``, ...).
    perturber : str
        Perturber preset; ``"default"``: the preset's.
    zonal_degree : int | None
        Keep J2..JN (2: J2 alone, the paper's model); None: the preset's whole field.
    mass1_kg : float
        End mass m1 (kg).
    mass2_kg : float
        End mass m2 (kg).
    cable_mass_kg : float
        Cable mass (kg).
    spin_period_s : float
        Spin period (s).
    attitude : str
        ``"held"`` (spin axis held along z) or ``"orbit-plane"`` (along the orbit normal, free).
    full_model : bool
        Correct the start in the full model itself (:mod:`tetherdyn.frozen.refine.full_refine`;
        where the doubly averaged model's missing (n_p/n)^2 terms matter: Europa, Ganymede).
    full_model_periods : int | None
        With ``full_model``: perturber periods the shooting closes over (>= 2; None: 2).
    ephemeris : str | None
        ``"de421"``: refine the idealised orbit for a mission window with the DE421 Earth and
        Sun (:mod:`tetherdyn.frozen.real.window`); needs ``epoch`` and ``duration_days``.
    epoch : str | None
        Window start, ISO 8601 TDB (with ``ephemeris``).
    duration_days : float | None
        Window length (days) (with ``ephemeris``).
    raan_deg : float
        Mean node at the epoch, Moon mean-equator frame (deg) (with ``ephemeris``).
    bodies : str | Sequence[str]
        DE421 bodies, e.g. ``("earth", "sun")`` or ``"earth,sun"`` (with ``ephemeris``).
    field : str | None
        ``"lp165p"`` or ``"grgm1200a"``: the Moon's zonals J2..JN (N: ``zonal_degree``,
        default 7) and GM from that field; None: the preset's.
    material : str | None
        An elastic line (:data:`tetherdyn.tether.materials.MATERIALS`): ``length_km`` is then
        its cut length, the design flies the line stretched at the spin rate and reports the
        stretched length and the length to cut (docs/physics.md section 13).
    young_modulus_gpa : float | None
        Or the line's modulus (GPa), with ``density_kg_m3``.
    density_kg_m3 : float | None
        The line's density (kg/m^3).
    diameter_mm : float | None
        The line's diameter (mm), with a material.

    Returns
    -------
    FrozenDesign
        The refined design (degrees, km), its flyable start, ``scenario()`` and ``propagate()``.

    Raises
    ------
    InputError
        A non-finite number, an unknown preset or attitude, a <= R, e outside (0, 1), a
        periapsis below the surface, a negative length, an argp outside the families, bad
        window or full-model options, or no frozen orbit (the correction does not converge).
    """
    from ..environment.bodies import system_preset
    from ..frozen.refine.flyable import flyable_start
    from ..frozen.refine.periodic import make_tether, refine_frozen, truncate_zonal
    from ..frozen.theory.families import family_for_argp

    a_km, e, argp_deg, length_km = (
        _finite(n, v)
        for n, v in (("a_km", a_km), ("e", e), ("argp_deg", argp_deg), ("length_km", length_km))
    )
    masses = [_finite(n, v) for n, v in (("mass1_kg", mass1_kg), ("mass2_kg", mass2_kg))]
    cable_mass_kg = _finite("cable_mass_kg", cable_mass_kg)
    spin_period_s = _finite("spin_period_s", spin_period_s)
    raan_deg = _finite("raan_deg", raan_deg)
    attitude = check_design_attitude(attitude)
    family_for_argp(argp_deg)
    if full_model_periods is not None:
        if not full_model:
            raise InputError("full_model_periods needs full_model")
        n = full_model_periods
        if isinstance(n, bool) or not isinstance(n, int | float) or int(n) != n or n < 2:
            raise InputError(f"full_model_periods must be an integer >= 2, got {n!r}")
    window_bodies: tuple[str, ...] = ()
    if ephemeris is not None:
        if ephemeris not in EPHEMERIDES:
            raise InputError(f"ephemeris must be one of {list(EPHEMERIDES)}, got {ephemeris!r}")
        if full_model:
            raise InputError("full_model corrects the idealised orbit: drop ephemeris")
        window_bodies = _window_bodies(bodies)
        _check_window(epoch, None if duration_days is None else float(duration_days), attitude)
    elif raan_deg != 0.0 or epoch is not None or duration_days is not None:
        raise InputError(
            "epoch, duration_days and raan_deg set a mission window: they need ephemeris='de421' "
            "(the idealised design's node is at the perturber)"
        )
    if field is None:
        system = truncate_zonal(system_preset(preset, perturber), zonal_degree)
    else:
        from ..environment.gravity_field import with_field_zonals

        system = system_preset(preset, perturber)
        system = replace(system, primary=with_field_zonals(system.primary, field, zonal_degree))
    R = system.primary.radius_km
    if not a_km > R:
        raise InputError(f"a_km = {a_km:g} must exceed the radius {R} km")
    if not 0 < e < 1:
        raise InputError(f"e must lie in (0, 1), got {e:g}")
    if not a_km * (1 - e) > R:
        raise InputError(f"periapsis a (1 - e) = {a_km * (1 - e):g} km is below the surface")
    from ..tether.elastic import ElasticTether, cable_from

    cable = cable_from(material, young_modulus_gpa, density_kg_m3, diameter_mm)
    tether = make_tether(
        length_km, masses[0], masses[1], 0.0 if cable else cable_mass_kg, spin_period_s
    )
    flown_length = length_km
    if cable is not None:  # the line stretched at the spin rate: length_km is its cut length
        if not length_km > 0:
            raise InputError("a line needs length_km > 0 (its cut length)")
        tether = ElasticTether.from_tether(tether, cable, cable_mass_kg).stretched_tether()
        flown_length = tether.length_km
    orbit = refine_frozen(
        system, tether, a_km, e, argp_deg, attitude=attitude, length_km=flown_length
    )
    start = flyable_start(orbit, system, tether)
    full, periods = None, None
    if full_model:
        from ..frozen.refine.full_refine import refine_in_full_model

        periods = int(full_model_periods or 2)
        full = refine_in_full_model(orbit, start, system, tether, periods=periods)
        start = full.start
    window = None
    if ephemeris is not None:
        from ..frozen.real.window import refine_window

        assert epoch is not None and duration_days is not None  # checked above
        window = refine_window(
            system.primary,
            tether,
            a_km,
            e,
            argp_deg,
            epoch,
            float(duration_days),
            orbit.i_deg,
            raan_deg=raan_deg,
            bodies=window_bodies,
        )
    return FrozenDesign(
        preset=preset,
        perturber=perturber,
        a_km=a_km,
        e_design=e,
        argp_design_deg=argp_deg,
        length_km=length_km,
        attitude=attitude,
        system=system,
        tether=tether,
        orbit=orbit,
        start=start,
        full_model=full,
        full_model_periods=periods,
        window=window,
        ephemeris=ephemeris,
        bodies=window_bodies,
        field=field,
    )


def scenario_for(
    start: FlyableStart,
    system: System,
    tether: Tether,
    duration_days: float,
    output_step_s: float,
    primary_preset: str = "moon",
    perturber_preset: str = "default",
    rtol: float = 1e-12,
) -> Scenario:
    """A full-model :class:`tetherdyn.workflows.scenario.Scenario` from ``start``.

    ``attitude`` is the start's flown mode: ``"held"`` for the held strategy, ``"free"`` for
    the orbit plane.

    Parameters
    ----------
    start : FlyableStart
        The osculating start.
    system : System
        Primary and perturber.
    tether : Tether
        The tether.
    duration_days : float
        Length of the run (days), > 0.
    output_step_s : float
        Output step (s), > 0.
    primary_preset : str
        Preset name written in the scenario.
    perturber_preset : str
        Perturber preset name written in the scenario.
    rtol : float
        Full-model tolerance (-).

    Returns
    -------
    Scenario
        The scenario.

    Raises
    ------
    InputError
        For a non-positive duration or step, an rtol out of range, or more output samples than
        a scenario allows.
    """
    from ..core.options import check_attitude, check_rtol
    from .scenario import from_dict

    for name, v in (("duration_days", duration_days), ("output_step_s", output_step_s)):
        if not _finite(name, v) > 0:
            raise InputError(f"{name} must be a positive number, got {v!r}")
    o = start.osculating
    orbit = OrbitSpec(
        a_km=o["a_km"],
        e=o["e"],
        i_deg=o["i_deg"],
        raan_deg=o["raan_deg"],
        argp_deg=o["argp_deg"],
        mean_anomaly_deg=o["mean_anomaly_deg"],
        kind="osculating",
    )
    ts: TetherSpec | None = TetherSpec.of_tether(
        tether, phi1_deg=o["phi1_deg"], phi2_deg=o["phi2_deg"], phi3_deg=0.0
    )
    if tether.length_km <= POINT_MASS_ROD_LENGTH_KM:  # L = 0: the scenario of a point mass
        ts = None
    prop = PropagationSpec(
        model="full",
        duration_days=float(duration_days),
        output_step_s=float(output_step_s),
        rtol=check_rtol(rtol),
        attitude=check_attitude(start.full_attitude),
    )
    sc = Scenario(
        primary=system.primary,
        perturber=system.perturber,
        orbit=orbit,
        tether=ts,
        propagation=prop,
        primary_preset=primary_preset,
        perturber_preset=perturber_preset,
    )
    return from_dict(sc.to_dict())  # validated, and equal to what its saved file loads as
