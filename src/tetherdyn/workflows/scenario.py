"""Scenario files (TOML): load, validate, save, and set parameters by dotted path.

A scenario is what a run needs: ``[primary]``, ``[perturber]``, ``[orbit]``,
``[tether]`` (omit for a point mass) and ``[propagation]``. Unknown sections
or keys, wrong types and out-of-range values raise :class:`InputError` with a
one-line message naming the key. ``save`` writes every value explicitly, so
``load(save(load(f)))`` equals ``load(f)``.

Example::

    [primary]
    preset = "moon"            # optional: mu_km3_s2, radius_km, zonal = [J2, J3, ...]
    # field = "lp165p"         # or the whole field (full model): "lp165p" | "grgm1200a", or
    # field_file = "gggrx_0900c_sha.tab"  # any PDS SHADR (GRAIL-format) table; degree = N,
    # degree = 50              #   order = M, orientation = "iau" (IAU 2009 rotation of the Moon,
    # order = 50               #   epoch = [perturber] epoch) | "de421" | "de430" (principal axes,
    #                          #   with the DE421 perturber); docs/physics.md "The real Moon"
    [perturber]
    preset = "earth"           # or "none"; optional: mu_km3_s2, distance_km, phase_deg, normal
    # ephemeris = "de421"      # the Earth from JPL DE421 instead of a circular orbit (full model)
    # bodies = ["earth", "sun"]       # with the ephemeris: the bodies whose tides act
    # epoch = "2030-01-01T00:00:00"   # epoch of t = 0: TDB, or "...Z" / "... UTC" (converted)
    [orbit]
    a_km = 3476.0
    e = 0.1
    i_deg = 51.601812
    raan_deg = 0.0
    argp_deg = 90.0
    mean_anomaly_deg = 0.0
    kind = "osculating"        # or "mean"; or a Cartesian start (tetherdyn.io.state_input):
    # kind = "cartesian", r_km = [x, y, z], v_km_s = [vx, vy, vz], frame = "icrf" | "native"
    # kind = "opm" | "oem", file = "state.opm"   (the OPM's state / the OEM's first state)
    [tether]
    length_km = 40.0
    mass1_kg = 500.0
    mass2_kg = 500.0
    cable_mass_kg = 0.0
    spin_period_s = 600.0
    phi1_deg = 0.0
    phi2_deg = 0.0
    phi3_deg = 0.0
    # material = "dyneema-sk78"  # an elastic line (length_km: the cut length; cable mass derived;
    # diameter_mm = 1.5          #   or young_modulus_gpa = E, density_kg_m3 = rho): the rigid
    # model = "elastic"          #   models fly it stretched; "elastic": the bead model
    # beads = 8                  #   (docs/physics.md section 13)
    # damping_ratio = 0.0
    # disturbance_axial_m = 0.0  # the elastic start off the steady line (m): also
    #                            #   disturbance_out_of_plane_m, disturbance_in_plane_m
    [propagation]
    model = "full"             # "spin-averaged" | "orbit-averaged" | "perturber-averaged"
                               # | "orbit-averaged-de421" | "perturber-averaged-de421" (the
                               # registry, tetherdyn.models.registry)
    duration_days = 30.0
    output_step_s = 600.0
    rtol = 1e-12
    attitude = "free"          # or "held": h held at its initial direction ("fixed" reads as "held")
    averaging_order = 2        # averaged models: 1 = the paper's first order, 2 = the spin axis
                               # to second order in n/Omega_perp (docs/averaged.md)
    integrator = "auto"        # full model: "taylor" (heyoka, the reference) | "dop853" (the same
                               # equations compiled, fast for the whole field) | "auto"
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

from ..core.epochs import DEFAULT_EPOCH
from ..core.errors import InputError
from ..core.options import (
    INTEGRATORS,
    MODELS,
    check_attitude,
    check_averaging_order,
    check_rtol,
)
from ..environment.bodies import Perturber, Primary, System, perturber_preset, primary_preset
from ..tether.properties import Tether

__all__ = [
    "Scenario",
    "OrbitSpec",
    "TetherSpec",
    "TETHER_MODELS",
    "PropagationSpec",
    "load",
    "loads",
    "save",
    "dumps",
    "assumed_sections",
    "MODELS",
]


#: ``[orbit] kind`` values: elements (osculating or mean), or a Cartesian state (given or read)
ORBIT_KINDS = ("osculating", "mean", "cartesian", "opm", "oem")
_STATE_KINDS = ("cartesian", "opm", "oem")
_ELEMENT_KEYS = ("a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg")


@dataclass(frozen=True)
class OrbitSpec:
    """Initial orbit of the CoM, primary equatorial frame [km, deg].

    For ``kind`` "cartesian", "opm" or "oem" the start is the Cartesian ``state``
    (:class:`tetherdyn.io.state_input.StateSpec`, given or read from ``file``), and the element
    fields hold its osculating elements in the integration frame (derived, for display and
    checks; ``save`` does not write them).
    """

    a_km: float
    e: float
    i_deg: float
    raan_deg: float = 0.0
    argp_deg: float = 0.0
    mean_anomaly_deg: float = 0.0
    kind: str = "osculating"
    state: Any = None
    file: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``[orbit]`` table as written in TOML.

        Returns
        -------
        dict[str, Any]
            Elements in km and deg with ``kind``; or ``kind`` and ``file`` for OPM/OEM; or
            ``r_km``, ``v_km_s`` (km, km/s), ``frame`` and ``epoch`` for a Cartesian state.
        """
        if self.kind in ("opm", "oem"):
            return {"kind": self.kind, "file": self.file}
        if self.kind == "cartesian":
            d = {
                "kind": "cartesian",
                "r_km": list(self.state.r_km),
                "v_km_s": list(self.state.v_km_s),
                "frame": self.state.frame,
            }
            if self.state.epoch is not None:
                d["epoch"] = self.state.epoch
            return d
        return {k: getattr(self, k) for k in (*_ELEMENT_KEYS, "kind")}


#: ``[tether] model`` values: the rigid rod (default) or the elastic bead line
TETHER_MODELS = ("rigid", "elastic")
#: the keys of the cable (the elastic line), written only when given
_CABLE_KEYS = ("material", "young_modulus_gpa", "density_kg_m3", "diameter_mm")
#: the keys of the elastic model (read by it alone), written when the line is given
#: the initial disturbance of the line (m): out of the spin plane, in it, along the line
_DISTURBANCE_KEYS = ("disturbance_out_of_plane_m", "disturbance_in_plane_m", "disturbance_axial_m")
_ELASTIC_KEYS = ("beads", "damping_ratio", *_DISTURBANCE_KEYS)
#: the line's keys held to the rows of the same name in tetherdyn.core.validation.PHYSICAL_LIMITS
_LINE_LIMITS = ("young_modulus_gpa", "density_kg_m3", "diameter_mm", "damping_ratio")


@dataclass(frozen=True)
class TetherSpec:
    """Tether data as written in a scenario [km, kg, s, deg; GPa, kg/m^3, mm].

    With ``material`` (or ``young_modulus_gpa`` and ``density_kg_m3``) and ``diameter_mm`` the
    line is elastic: ``length_km`` is its cut (unstretched) length, the cable mass is derived,
    and the rigid models fly the line stretched at the spin rate
    (:class:`tetherdyn.tether.elastic.StretchedTether`); ``model = "elastic"`` flies the bead
    model with ``beads`` beads and ``damping_ratio``, from the steady line or, with the
    ``disturbance_*_m`` keys, off it (docs/physics.md section 13).
    """

    length_km: float
    mass1_kg: float = 500.0
    mass2_kg: float = 500.0
    cable_mass_kg: float = 0.0
    spin_period_s: float = 600.0
    phi1_deg: float = 0.0
    phi2_deg: float = 0.0
    phi3_deg: float = 0.0
    material: str | None = None
    young_modulus_gpa: float | None = None
    density_kg_m3: float | None = None
    diameter_mm: float | None = None
    model: str = "rigid"
    beads: int = 8
    damping_ratio: float = 0.0
    disturbance_out_of_plane_m: float = 0.0
    disturbance_in_plane_m: float = 0.0
    disturbance_axial_m: float = 0.0

    @property
    def disturbance_m(self) -> tuple[float, float, float]:
        """The initial disturbance (out of plane, in plane, axial) (m)."""
        return tuple(getattr(self, k) for k in _DISTURBANCE_KEYS)  # type: ignore[return-value]

    @classmethod
    def of_tether(cls, tether: Tether, **angles) -> TetherSpec:
        """The ``[tether]`` of a tether the models fly: a stretched line keeps its cut length,
        material and diameter (so the scenario flies the same line).

        Parameters
        ----------
        tether : Tether
            A rigid rod or a :class:`tetherdyn.tether.elastic.StretchedTether`.
        **angles
            ``phi1_deg``, ``phi2_deg``, ``phi3_deg``.

        Returns
        -------
        TetherSpec
            The table.
        """
        kw = dict(
            length_km=tether.length_km,
            mass1_kg=tether.mass1_kg,
            mass2_kg=tether.mass2_kg,
            cable_mass_kg=tether.cable_mass_kg,
            spin_period_s=tether.spin_period_s,
            **angles,
        )
        line = getattr(tether, "elastic", None)
        if line is not None:
            mat = line.cable.material
            kw.update(length_km=line.cut_length_km, diameter_mm=line.cable.diameter_mm)
            if mat.name == "custom":
                kw.update(young_modulus_gpa=mat.young_modulus_gpa, density_kg_m3=mat.density_kg_m3)
            else:
                kw.update(material=mat.name)
        return cls(**kw)

    def rigid_tether(self) -> Tether:
        """The inextensible rod of the given length and cable mass (no stretch).

        Returns
        -------
        Tether
            The validated tether.
        """
        return Tether.from_period(
            self.length_km,
            self.spin_period_s,
            mass1_kg=self.mass1_kg,
            mass2_kg=self.mass2_kg,
            cable_mass_kg=self.cable_mass_kg,
        )

    def elastic(self):
        """The elastic line (:class:`tetherdyn.tether.elastic.ElasticTether`), or None without a cable.

        Returns
        -------
        ElasticTether | None
            The line of cut length ``length_km``.

        Raises
        ------
        InputError
            An unknown material, a bad diameter, or a ``cable_mass_kg`` that disagrees with the
            derived mass by more than 1 %.
        """
        from ..tether.elastic import ElasticTether, cable_from

        cable = cable_from(
            self.material, self.young_modulus_gpa, self.density_kg_m3, self.diameter_mm
        )
        if cable is None:
            return None
        rod = Tether.from_period(
            self.length_km, self.spin_period_s, mass1_kg=self.mass1_kg, mass2_kg=self.mass2_kg
        )
        return ElasticTether.from_tether(rod, cable, self.cable_mass_kg)

    def tether(self) -> Tether:
        """The :class:`~tetherdyn.tether.properties.Tether` the models fly.

        Without a cable, the rigid rod of the given length; with one, the line stretched at the
        spin rate (:class:`tetherdyn.tether.elastic.StretchedTether`: its length, mass
        distribution and inertia).

        Returns
        -------
        Tether
            The validated tether.

        Raises
        ------
        InputError
            Bad tether data, or a line that breaks at the spin rate.
        """
        line = self.elastic()
        return self.rigid_tether() if line is None else line.stretched_tether()

    def to_dict(self) -> dict[str, Any]:
        """The ``[tether]`` table as written in TOML (the cable and elastic keys only when used).

        Returns
        -------
        dict[str, Any]
            Keys in km, kg, s, deg (and GPa, kg/m^3, mm).
        """
        d = asdict(self)
        for k in _CABLE_KEYS:
            if d[k] is None:
                del d[k]
        if self.diameter_mm is None:  # no line: the inextensible rod, as before
            for k in ("model", *_ELASTIC_KEYS):
                del d[k]
        else:
            if self.cable_mass_kg == 0:  # not given: the line's mass is derived
                del d["cable_mass_kg"]
            for k in _DISTURBANCE_KEYS:  # the steady start unless a disturbance is asked for
                if d[k] == 0:
                    del d[k]
        return d


@dataclass(frozen=True)
class PropagationSpec:
    """The ``[propagation]`` table of a scenario.

    Attributes
    ----------
    model : str
        A model of :data:`tetherdyn.core.options.MODELS` (``"full"``, ``"spin-averaged"``,
        ``"orbit-averaged"``, ``"perturber-averaged"``, ``"orbit-averaged-de421"``,
        ``"perturber-averaged-de421"``).
    duration_days : float
        Length of the run (days).
    output_step_s : float
        Sampling step of the output grid (s).
    rtol : float
        Integrator tolerance (-), in :data:`tetherdyn.core.options.RTOL_RANGE`.
    attitude : str
        ``"free"`` or ``"held"`` (:data:`tetherdyn.core.options.ATTITUDES`); a file's older
        ``"fixed"`` is read as ``"held"``.
    averaging_order : int
        Averaged models: 1 (the paper's) or 2 (the spin axis to second order).
    integrator : str
        Full model: ``"taylor"`` (heyoka's Taylor method, the reference), ``"dop853"`` (the same
        equations on a compiled right-hand side) or ``"auto"`` (DOP853 for the whole field from
        degree :data:`tetherdyn.models.full_propagator.DOP853_FROM_DEGREE`).
    """

    model: str = "full"
    duration_days: float = 1.0
    output_step_s: float = 600.0
    rtol: float = 1e-12
    attitude: str = "free"
    averaging_order: int = 2
    integrator: str = "auto"


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: the bodies, the start, the tether and the propagation settings.

    Built by :func:`load`, :func:`loads` or :func:`from_dict`; immutable (:meth:`with_value`
    makes a changed copy); :meth:`save` (or :func:`save`) writes it back so that
    ``load(path) == sc``.

    Attributes
    ----------
    primary : Primary
        The primary (zonal list or whole field).
    perturber : Perturber, EphemerisPerturber or None
        The perturber.
    orbit : OrbitSpec
        The start of the CoM (km, deg) or its Cartesian state.
    tether : TetherSpec or None
        The tether (km, kg, s, deg); None: a point mass.
    propagation : PropagationSpec
        Model and run settings.
    primary_preset : str
        Name of the preset the primary came from (kept for the TOML round trip).
    perturber_preset : str
        Name of the perturber preset.
    """

    primary: Primary
    perturber: Perturber | None
    orbit: OrbitSpec
    tether: TetherSpec | None = None
    propagation: PropagationSpec = field(default_factory=PropagationSpec)
    primary_preset: str = "moon"
    perturber_preset: str = "earth"

    @property
    def system(self) -> System:
        """The :class:`~tetherdyn.environment.bodies.System` of the primary and perturber."""
        return System(self.primary, self.perturber)

    def make_tether(self) -> Tether | None:
        """The tether, or None for a point mass (no [tether], or length_km = 0).

        Returns
        -------
        Tether | None
            The validated tether.
        """
        return self.tether.tether() if self.tether and self.tether.length_km > 0 else None

    def to_dict(self) -> dict[str, Any]:
        """Plain dict in the TOML layout, every value explicit (the inverse of :func:`from_dict`).

        Returns
        -------
        dict[str, Any]
            Sections ``primary``, ``perturber``, ``orbit``, ``tether`` (if any), ``propagation``.
        """
        p = self.primary
        d: dict[str, Any] = {
            "primary": {
                "preset": self.primary_preset,
                "mu_km3_s2": p.mu_km3_s2,
                "radius_km": p.radius_km,
                "zonal": list(p.zonal),
            },
        }
        if p.harmonics is not None:  # the whole field: field keys instead of zonal
            del d["primary"]["zonal"]
            src = (
                {"field_file": p.harmonics.file}
                if p.harmonics.file
                else {"field": p.harmonics.name}
            )
            d["primary"].update(
                **src,
                degree=p.harmonics.degree,
                order=p.harmonics.order,
                orientation=p.orientation,
            )
        from ..environment.ephemeris import EphemerisPerturber

        if self.perturber is None:
            d["perturber"] = {"preset": "none"}
        elif isinstance(self.perturber, EphemerisPerturber):
            q = self.perturber
            d["perturber"] = {
                "preset": self.perturber_preset,
                "ephemeris": "de421",
                "epoch": q.epoch,
                "mu_km3_s2": q.mu_km3_s2,
                "bodies": list(q.bodies),
            }
        else:
            q = self.perturber
            d["perturber"] = {
                "preset": self.perturber_preset,
                "mu_km3_s2": q.mu_km3_s2,
                "distance_km": q.distance_km,
                "phase_deg": math.degrees(q.phase_rad),
                "normal": list(q.normal),
            }
        d["orbit"] = self.orbit.to_dict()
        if self.tether is not None:
            d["tether"] = self.tether.to_dict()
        d["propagation"] = asdict(self.propagation)
        return d

    def with_value(self, path: str, value) -> Scenario:
        """Copy with one parameter set by dotted path, e.g. ``"tether.length_km"``.

        Parameters
        ----------
        path : str
            ``"section.key"`` of the TOML layout.
        value : Any
            The new value, in the key's unit.

        Returns
        -------
        Scenario
            The validated copy.
        """
        return from_dict(set_value(self.to_dict(), path, value))

    def save(self, path) -> None:
        """Write the scenario as a TOML file, atomically (:func:`save`; ``load(path)`` gives it
        back).

        Parameters
        ----------
        path : str or os.PathLike
            Output file (its folder is created if missing; the file is complete or absent).
        """
        save(self, path)


def set_value(d: dict, path: str, value) -> dict:
    """Set ``"section.key"`` in a TOML-layout dict (in place; returned).

    The one rule behind :meth:`Scenario.with_value` and the grid points of sweeps.

    Parameters
    ----------
    d : dict
        The TOML-layout dict (changed in place).
    path : str
        ``"section.key"``.
    value : Any
        The new value.

    Returns
    -------
    dict
        ``d``.

    Raises
    ------
    InputError
        A path that is not ``section.key``, a ``tether`` key without a ``[tether]``, or a
        section that is not a table.
    """
    try:
        sec, key = path.split(".")
    except ValueError:
        raise InputError(
            f"parameter path must look like 'section.key', got {str(path)[:80]!r}"
        ) from None
    if sec == "tether" and "tether" not in d:
        raise InputError(f"{path}: the scenario has no [tether]")
    if not isinstance(d.setdefault(sec, {}), dict):
        raise InputError(f"{path}: [{sec}] is not a table")
    d[sec][key] = value
    return d


# ----------------------------------------------------------------------------- parsing

_ALLOWED = {
    "primary": {
        "preset",
        "mu_km3_s2",
        "radius_km",
        "zonal",
        "field",
        "field_file",
        "degree",
        "order",
        "orientation",
    },
    "perturber": {
        "preset",
        "mu_km3_s2",
        "distance_km",
        "phase_deg",
        "normal",
        "ephemeris",
        "epoch",
        "bodies",
    },
    "orbit": {*_ELEMENT_KEYS, "kind", "r_km", "v_km_s", "frame", "epoch", "file"},
    "tether": {f.name for f in fields(TetherSpec)},
    "propagation": {f.name for f in fields(PropagationSpec)},
}


def _num(sec: str, key: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"[{sec}] {key} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise InputError(f"[{sec}] {key} must be finite, got {v!r}")
    return v


def _angle(sec: str, key: str, v) -> float:
    from ..core.validation import check_limit

    return check_limit("angle_deg", _num(sec, key, v), f"[{sec}] {key}")


def _epoch(sec: str, v) -> str:
    """``[sec] epoch`` on TDB: a ``Z`` or a `` UTC``/`` TT``/`` TAI`` epoch is converted (ERFA)."""
    from ..core.epochs import epoch_to_tdb

    return epoch_to_tdb(_str(sec, "epoch", v), f"[{sec}] epoch")


def _str(sec: str, key: str, v, choices=None) -> str:
    if not isinstance(v, str):
        raise InputError(f"[{sec}] {key} must be a string, got {v!r}")
    if choices is not None and v not in choices:
        raise InputError(f"[{sec}] {key} must be one of {list(choices)}, got {v!r}")
    return v


def _section(d: dict, name: str, required: bool) -> dict:
    from ..core.validation import toml_table

    if name not in d and required:
        raise InputError(f"scenario has no [{name}] section")
    sec = toml_table(d, name, _ALLOWED[name])
    return {} if sec is None else sec


def from_dict(d: dict, base_dir=None) -> Scenario:
    """Validate a TOML-layout dict and build a :class:`Scenario`.

    Parameters
    ----------
    d : dict
        Sections ``primary``, ``perturber``, ``orbit``, ``tether``, ``propagation``.
    base_dir : str or None
        Folder for a relative ``[orbit] file``; None: the current folder.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    InputError
        An unknown section or key, a missing or bad value (the message names the key).
    """
    if not isinstance(d, dict):
        raise InputError("scenario must be a table")
    unknown = set(d) - set(_ALLOWED)
    if unknown:
        raise InputError(
            f"unknown section(s): {', '.join(sorted(unknown))}; allowed: {', '.join(_ALLOWED)}"
        )
    # primary
    ps = _section(d, "primary", False)
    pname = _str("primary", "preset", ps.get("preset", "moon"))
    prim = primary_preset(pname)
    over = {}
    if "mu_km3_s2" in ps:
        over["mu_km3_s2"] = _num("primary", "mu_km3_s2", ps["mu_km3_s2"])
    if "radius_km" in ps:
        over["radius_km"] = _num("primary", "radius_km", ps["radius_km"])
    if "zonal" in ps:
        z = ps["zonal"]
        if not isinstance(z, list):
            raise InputError("[primary] zonal must be a list [J2, J3, ...]")
        over["zonal"] = tuple(_num("primary", "zonal", x) for x in z)
    prim = replace(prim, **over)
    # perturber
    qs = _section(d, "perturber", False)
    if {"field", "field_file", "degree", "order", "orientation"} & set(ps):
        prim = _primary_field(ps, prim, qs, base_dir, explicit_mu="mu_km3_s2" in ps)
    qname = _str("perturber", "preset", qs.get("preset", "default"))
    pert = perturber_preset(qname, prim)
    if "bodies" in qs and not ("ephemeris" in qs or "epoch" in qs):
        raise InputError('[perturber] bodies needs ephemeris = "de421"')
    if "ephemeris" in qs or "epoch" in qs:
        pert = _ephemeris_perturber(qs, prim, pert)
    elif pert is not None:
        over = {"primary_mu_km3_s2": prim.mu_km3_s2}
        if "mu_km3_s2" in qs:
            over["mu_km3_s2"] = _num("perturber", "mu_km3_s2", qs["mu_km3_s2"])
        if "distance_km" in qs:
            over["distance_km"] = _num("perturber", "distance_km", qs["distance_km"])
        if "phase_deg" in qs:
            phase = _angle("perturber", "phase_deg", qs["phase_deg"])
            over["phase_rad"] = math.radians(phase)
        if "normal" in qs:
            n = qs["normal"]
            if not (isinstance(n, list) and len(n) == 3):
                raise InputError("[perturber] normal must be a list of 3 numbers")
            over["normal"] = tuple(_num("perturber", "normal", x) for x in n)
        pert = replace(pert, **over)
    elif set(qs) - {"preset"}:
        raise InputError('[perturber] preset = "none" takes no other keys')
    # orbit
    os_ = _section(d, "orbit", True)
    if os_.get("kind") in _STATE_KINDS:
        orbit = _state_orbit(os_, prim, base_dir)
        pert = _epoch_from_state(orbit.state.epoch, qs, pert)
    else:
        orbit = _element_orbit(os_, prim)
    # tether
    teth = None
    if "tether" in d:
        ts = _section(d, "tether", True)
        if "length_km" not in ts:
            raise InputError("[tether] needs length_km")
        teth = _tether_spec(ts)
        # validates masses, length, spin, the cable (length_km = 0: a point mass)
        (teth if teth.length_km != 0 else replace(teth, length_km=1.0)).tether()
        if teth.length_km != 0:  # the one spin rule of every command (core.validation)
            from ..core.validation import check_spin_rate

            check_spin_rate(
                prim.mu_km3_s2,
                orbit.a_km,
                orbit.e,
                2 * math.pi / teth.spin_period_s,
                "[tether] spin_period_s",
            )
    # propagation
    gs = _section(d, "propagation", False)
    gk = {}
    for k, v in gs.items():
        if k == "model":
            gk[k] = _str("propagation", k, v, MODELS)
        elif k == "attitude":
            gk[k] = check_attitude(_str("propagation", k, v), "[propagation] attitude")
        elif k == "averaging_order":
            gk[k] = check_averaging_order(v, "[propagation] averaging_order")
        elif k == "integrator":
            gk[k] = _str("propagation", k, v, INTEGRATORS)
        else:
            gk[k] = _num("propagation", k, v)
    prop = PropagationSpec(**gk)
    if prop.integrator != "auto" and prop.model != "full":
        raise InputError(
            f'[propagation] integrator = "{prop.integrator}" chooses the full model\'s integrator: '
            f"not for {prop.model!r}"
        )
    from ..core.validation import check_count, check_limit, max_output_samples

    check_limit("duration_days", prop.duration_days, "[propagation] duration_days")
    check_limit("output_step_s", prop.output_step_s, "[propagation] output_step_s")
    check_rtol(prop.rtol, "[propagation] rtol")

    check_count(
        prop.duration_days * 86400 / prop.output_step_s + 1,
        max_output_samples(),
        "[propagation] output samples",
        "raise output_step_s or shorten duration_days",
    )
    return Scenario(prim, pert, orbit, teth, prop, pname, qname)


def _tether_spec(ts: dict) -> TetherSpec:
    """``[tether]``: numbers, the material's name, the model and the bead count, cross-checked."""
    from ..core.validation import check_limit
    from ..tether.elastic import cable_from, check_beads

    kw: dict[str, Any] = {}
    for k, v in ts.items():
        if k == "material":
            kw[k] = _str("tether", k, v)
        elif k == "model":
            kw[k] = _str("tether", k, v, TETHER_MODELS)
        elif k == "beads":
            kw[k] = check_beads(v, "[tether] beads")
        elif k.endswith("_deg"):
            kw[k] = _angle("tether", k, v)
        elif k in _LINE_LIMITS:  # the line's numbers: the table of physical limits
            kw[k] = check_limit(k, _num("tether", k, v), f"[tether] {k}")
        else:
            kw[k] = _num("tether", k, v)
    try:  # the one rule of what gives a line (tetherdyn.tether.elastic.cable_from)
        line = cable_from(*(kw.get(k) for k in _CABLE_KEYS))
    except InputError as exc:
        raise InputError(f"[tether] {exc}") from None
    cable = line is not None
    if cable and kw.get("cable_mass_kg") == 0 and kw.get("length_km", 0) > 0:
        # 0 is the default "not given" of TetherSpec; written, it contradicts the line
        raise InputError(
            f"[tether] cable_mass_kg = 0 kg disagrees with the {line.mass_kg(kw['length_km']):.4g}"
            f" kg of {line.diameter_mm:g} mm of {line.material.name} over {kw['length_km']:g} km:"
            " drop it (the line's mass is derived) or give that mass"
        )
    if kw.get("model") == "elastic" and not cable:
        raise InputError(
            '[tether] model = "elastic" needs material (or young_modulus_gpa + '
            "density_kg_m3) and diameter_mm"
        )
    if not cable:
        extra = sorted(set(_ELASTIC_KEYS) & set(kw))
        if extra:
            raise InputError(
                f"[tether] {', '.join(extra)} need the line: material (or young_modulus_gpa + "
                "density_kg_m3) and diameter_mm"
            )
    return TetherSpec(**kw)


def _element_orbit(os_: dict, prim: Primary) -> OrbitSpec:
    """``[orbit]`` given by elements (kind osculating or mean)."""
    for k in ("a_km", "e", "i_deg"):
        if k not in os_:
            raise InputError(f"[orbit] needs {k}")
    extra = set(os_) - {*_ELEMENT_KEYS, "kind"}
    if extra:
        raise InputError(
            f'[orbit] {", ".join(sorted(extra))}: only with kind = "cartesian", "opm" or "oem"'
        )
    ok = {
        k: (
            _str("orbit", k, v, ORBIT_KINDS)
            if k == "kind"
            else _angle("orbit", k, v)
            if k.endswith("_deg") and k != "i_deg"
            else _num("orbit", k, v)
        )
        for k, v in os_.items()
    }
    orbit = OrbitSpec(**ok)
    if not (0 <= orbit.e < 1):
        raise InputError(f"[orbit] e must satisfy 0 <= e < 1, got {orbit.e}")
    if orbit.a_km <= 0:
        raise InputError(f"[orbit] a_km must be positive, got {orbit.a_km}")
    from ..core.validation import check_limit

    check_limit("semi_major_axis_km", orbit.a_km, "[orbit] a_km")
    if not (0 <= orbit.i_deg <= 180):
        raise InputError(f"[orbit] i_deg must lie in [0, 180], got {orbit.i_deg}")
    if orbit.a_km * (1 - orbit.e) <= prim.radius_km:
        raise InputError(
            f"[orbit] periapsis radius a(1-e) = {orbit.a_km * (1 - orbit.e):.3f} km is below "
            f"the surface of {prim.name} (R = {prim.radius_km} km)"
        )
    return orbit


def _state_orbit(os_: dict, prim: Primary, base_dir) -> OrbitSpec:
    """``[orbit]`` of kind cartesian/opm/oem (:mod:`tetherdyn.io.state_input`)."""
    from ..core.elements import cartesian_to_kepler
    from ..io.state_input import FRAMES, StateSpec, normal_epoch, read_state_file

    kind = os_["kind"]
    if kind == "cartesian":
        extra = set(os_) - {"kind", "r_km", "v_km_s", "frame", "epoch"}
        vecs = []
        for k in ("r_km", "v_km_s"):
            x = os_.get(k)
            if not (isinstance(x, list) and len(x) == 3):
                raise InputError(f'[orbit] kind = "cartesian" needs {k} = [x, y, z]')
            vecs.append(tuple(_num("orbit", k, c) for c in x))
        frame = _str("orbit", "frame", os_.get("frame", "icrf"), FRAMES)
        epoch = normal_epoch(_epoch("orbit", os_["epoch"])) if "epoch" in os_ else None
        state, file = StateSpec(vecs[0], vecs[1], frame, epoch), None
    else:
        extra = set(os_) - {"kind", "file"}
        if "file" not in os_:
            raise InputError(f'[orbit] kind = "{kind}" needs file = "..."')
        file = _str("orbit", "file", os_["file"])
        state = read_state_file(kind, file, prim.name, base_dir)
        if base_dir is not None and not os.path.isabs(file):
            file = os.path.join(os.fspath(base_dir), file)
    if extra:
        raise InputError(f'[orbit] kind = "{kind}" takes no {", ".join(sorted(extra))}')
    r, v = state.in_integration_frame(prim.name)
    if 0.5 * v @ v - prim.mu_km3_s2 / math.sqrt(r @ r) >= 0:
        raise InputError("[orbit] the Cartesian state is not on an elliptic orbit (energy >= 0)")
    a, e, i, O, w, M = (float(x) for x in cartesian_to_kepler(r, v, prim.mu_km3_s2))
    from ..core.validation import check_limit

    check_limit("semi_major_axis_km", a, "[orbit] the state's semi-major axis")
    if a * (1 - e) <= prim.radius_km:
        raise InputError(
            f"[orbit] periapsis radius a(1-e) = {a * (1 - e):.3f} km is below "
            f"the surface of {prim.name} (R = {prim.radius_km} km)"
        )
    deg = math.degrees
    return OrbitSpec(a, e, deg(i), deg(O), deg(w), deg(M), kind, state, file)


def _epoch_from_state(epoch: str | None, qs: dict, pert):
    """The DE421 perturber takes the state's epoch; an explicit, different [perturber] epoch is refused."""
    from ..core.epochs import seconds_between
    from ..environment.ephemeris import EphemerisPerturber

    if epoch is None or not isinstance(pert, EphemerisPerturber):
        return pert
    if "epoch" in qs and seconds_between(pert.epoch, epoch) != 0.0:
        raise InputError(
            f"[perturber] epoch {pert.epoch} differs from the epoch of the [orbit] state {epoch}"
        )
    return replace(pert, epoch=epoch[:26])


def _ephemeris_perturber(qs: dict, prim: Primary, circular: Perturber | None):
    from ..environment.ephemeris import EphemerisPerturber

    eph = _str("perturber", "ephemeris", qs.get("ephemeris", "de421"), ("de421",))
    del eph
    if prim.name != "moon" or circular is None or circular.name != "earth":
        raise InputError(
            '[perturber] ephemeris = "de421" is available for the Earth perturbing the Moon'
        )
    extra = set(qs) - {"preset", "ephemeris", "epoch", "mu_km3_s2", "bodies"}
    if extra:
        raise InputError(f"[perturber] with an ephemeris takes no {', '.join(sorted(extra))}")
    mu = (
        _num("perturber", "mu_km3_s2", qs["mu_km3_s2"]) if "mu_km3_s2" in qs else circular.mu_km3_s2
    )
    epoch = _epoch("perturber", qs.get("epoch", DEFAULT_EPOCH))
    bodies = qs.get("bodies", ["earth"])
    if not (isinstance(bodies, list) and all(isinstance(b, str) for b in bodies)):
        raise InputError(
            f'[perturber] bodies must be a list of names like ["earth", "sun"], got {bodies!r}'
        )
    return EphemerisPerturber(epoch=epoch, mu_km3_s2=mu, bodies=tuple(bodies))


def _primary_field(
    ps: dict, prim: Primary, qs: dict, base_dir=None, explicit_mu: bool = False
) -> Primary:
    """``[primary] field | field_file / degree / order / orientation``: the whole field of the Moon.

    The primary's mu becomes the field's GM (one solution), unless ``mu_km3_s2`` is given.
    """
    from ..environment.gravity_field import FIELDS, named_field, sha_file_field

    if "field" in ps and "field_file" in ps:
        raise InputError("[primary] give either field or field_file, not both")
    if "field" not in ps and "field_file" not in ps:
        raise InputError(
            '[primary] degree, order and orientation need field = "lp165p" | "grgm1200a" '
            "(or field_file)"
        )
    name = _str("primary", "field", ps["field"], tuple(FIELDS)) if "field" in ps else "field_file"
    if prim.name != "moon":
        raise InputError(f"[primary] {name} is a field of the Moon, not of {prim.name}")
    if "zonal" in ps:
        raise InputError("[primary] give either zonal or field, not both")
    if "degree" not in ps:
        top = f"2..{FIELDS[name][0]}" if name in FIELDS else "2..the file's degree"
        raise InputError(f"[primary] {name} needs degree = N ({top})")
    for k in ("degree", "order"):
        if k in ps and (isinstance(ps[k], bool) or not isinstance(ps[k], int)):
            raise InputError(f"[primary] {k} must be an integer, got {ps[k]!r}")
    orientation = _str(
        "primary",
        "orientation",
        ps.get("orientation", "iau"),
        ("iau", "de421", "de430", "mean-equator"),
    )
    if orientation in ("de421", "de430") and "ephemeris" not in qs and "epoch" not in qs:
        raise InputError(
            f'[primary] orientation = "{orientation}" needs [perturber] ephemeris = "de421"'
        )
    if orientation == "mean-equator" and ps.get("order", ps["degree"]) > 0:
        raise InputError(
            '[primary] a field with order > 0 turns with the Moon: it needs orientation = "iau"'
        )
    epoch = _epoch("perturber", qs.get("epoch", DEFAULT_EPOCH))
    from ..environment.ephemeris import julian_date_tdb

    julian_date_tdb(epoch)
    if name == "field_file":
        path = _str("primary", "field_file", ps["field_file"])
        if base_dir is not None and not os.path.isabs(path):
            path = os.path.join(base_dir, path)
        sh = sha_file_field(path, ps["degree"], ps.get("order", ps["degree"]))
    else:
        sh = named_field(name, ps["degree"], ps.get("order", ps["degree"]))
    mu = {} if explicit_mu else {"mu_km3_s2": sh.mu_km3_s2}
    return replace(
        prim,
        zonal=sh.zonal_J(),
        harmonics=sh,
        orientation=orientation,
        orientation_epoch=epoch,
        **mu,
    )


def assumed_sections(d: dict) -> str | None:
    """What a scenario without some of its sections runs with, in one sentence (None: nothing).

    A file cut in half ran as a point mass for the default day without a word; :func:`load`
    and sweep files say this as one note. An intended point mass says ``[tether] length_km =
    0``; the defaults are written in :class:`PropagationSpec`.

    Parameters
    ----------
    d : dict
        The TOML-layout dict.

    Returns
    -------
    str or None
        ``"no [tether], no [propagation]: ..."``.
    """
    if not isinstance(d, dict):
        return None
    p = PropagationSpec()
    what = {
        "primary": 'the Moon (preset = "moon")',
        "perturber": "the primary's default perturber",
        "tether": "a point mass",
        "propagation": (
            f"the {p.model} model for {p.duration_days:g} day, output every {p.output_step_s:g} s, "
            f"rtol {p.rtol:g}"
        ),
    }
    missing = [k for k in what if k not in d]
    if not missing:
        return None
    return (
        ", ".join(f"no [{k}]" for k in missing)
        + ": running "
        + ", ".join(what[k] for k in missing)
        + " (write the sections to say so)"
    )


def _say_assumed(d: dict, where: str) -> None:
    import warnings

    from ..core.errors import NoteWarning

    text = assumed_sections(d)
    if text:
        warnings.warn(f"{where}: {text}", NoteWarning, stacklevel=3)


def _toml(text: str) -> dict:
    from ..core.validation import parse_toml  # malformed, too deep, too large: one-line errors

    return parse_toml(text)


def loads(text: str, base_dir=None) -> Scenario:
    """Parse scenario TOML text.

    Parameters
    ----------
    text : str
        The TOML document.
    base_dir : str or None
        Folder for a relative ``[orbit] file``.

    Returns
    -------
    Scenario
        The validated scenario.
    """
    return from_dict(_toml(text), base_dir)


def load(path) -> Scenario:
    """Read and validate a scenario file.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file (a relative ``[orbit] file`` is read from its folder).

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    InputError
        Unreadable file (not a regular file, over 10 MB, not UTF-8), malformed TOML or a bad
        key or value (prefixed with the path).

    Warns
    -----
    NoteWarning
        The file lacks a section: what runs instead (:func:`assumed_sections`).
    """
    from ..core.input_files import read_input_text
    from ..core.validation import MAX_TOML_CHARS

    text = read_input_text(path, f"scenario {path}", MAX_TOML_CHARS)
    try:
        d = _toml(text)
        sc = from_dict(d, base_dir=os.path.dirname(os.path.abspath(os.fspath(path))))
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None
    _say_assumed(d, os.fspath(path))
    return sc


def dumps(sc: Scenario) -> str:
    """Scenario TOML text of ``sc`` (the inverse of :func:`loads`).

    Parameters
    ----------
    sc : Scenario
        The scenario.

    Returns
    -------
    str
        The TOML text.
    """
    import tomli_w

    return tomli_w.dumps(sc.to_dict())


def save(sc: Scenario, path) -> None:
    """Write ``sc`` as a scenario TOML file, atomically (``load(save(sc)) == sc``).

    Parameters
    ----------
    sc : Scenario
        The scenario.
    path : str or os.PathLike
        Output file.
    """
    from ..io.atomic import atomic_write

    text = dumps(sc)
    atomic_write(path, lambda fh: fh.write(text))
