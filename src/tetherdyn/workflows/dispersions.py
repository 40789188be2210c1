"""Dispersion files (TOML): what a Monte Carlo or a linear covariance disperses, parsed strictly.

Every table is optional; the keys are exactly these::

    [injection]
    frame = "rtn"                               # "rtn" (radial, along-track, cross-track at t = 0) or "inertial"
    position_sigma_km = [0.1, 0.1, 0.1]
    velocity_sigma_km_s = [1e-4, 1e-4, 1e-4]
    # covariance = [[...], ...]                 # instead: a full 6x6 covariance (km, km/s) in that frame
    [tether]
    length_sigma_km = 0.1
    spin_period_sigma_s = 1.0
    spin_axis_sigma_deg = 0.5
    [gravity]
    sigma_scale = 1.0                           # C_nm, S_nm drawn from the field's published sigmas x this

The injection errors are Gaussian on the osculating CoM state of t = 0 (the state the scenario
defines, after any mean -> osculating conversion); "rtn" components lie along the radial,
transverse and normal axes of that state (:func:`tetherdyn.core.frames.rtn_basis`), "inertial"
along the integration frame's. Without an ``[injection]`` table, the covariance block of an OPM
start (``[orbit] kind = "opm"``) is the injection covariance. The tether's length and spin
period are Gaussian; the spin axis is tilted by a Gaussian angle of the given sigma about each
of two axes perpendicular to it (docs/montecarlo.md). ``[gravity]`` draws the field's
coefficients (:mod:`tetherdyn.environment.gravity_sigmas`).

Unknown tables or keys, wrong types, negative sigmas, a covariance that is not symmetric
positive semi-definite, both sigmas and a covariance: one-line :class:`InputError`, before any
work. :func:`resolve` checks the file against a scenario (a tether table needs a tether, a
gravity table a field with sigmas, sigmas far beyond an injection error are refused).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.covariance import check_covariance, finite_number, symmetric_factor
from ..core.errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    from ..environment.gravity_sigmas import GravityDispersion
    from .scenario import Scenario

__all__ = [
    "DispersionSpec",
    "InjectionSpec",
    "ResolvedDispersions",
    "TetherSigmas",
    "dispersion_dict",
    "load_dispersions",
    "loads_dispersions",
    "from_dict",
    "resolve",
    "FRAMES",
]

#: ``[injection] frame`` values
FRAMES = ("rtn", "inertial")
_KEYS = {
    "injection": {"frame", "position_sigma_km", "velocity_sigma_km_s", "covariance"},
    "tether": {"length_sigma_km", "spin_period_sigma_s", "spin_axis_sigma_deg"},
    "gravity": {"sigma_scale"},
}
#: the largest dispersion read as an error of a start, as a fraction of its nominal value
#: (position, velocity, length, spin period) and in degrees (spin axis); the scale of the
#: published sigmas
MAX_STATE_FRACTION = 0.1
MAX_TETHER_FRACTION = 0.25
MAX_AXIS_SIGMA_DEG = 30.0
MAX_SIGMA_SCALE = 1000.0


@dataclass(frozen=True)
class InjectionSpec:
    """The injection covariance as given: 6x6 (km^2, km^2/s, km^2/s^2) in ``frame``.

    Attributes
    ----------
    frame : {"rtn", "inertial"}
        The axes of the covariance's components.
    covariance : numpy.ndarray
        The 6x6 covariance of (position, velocity), symmetric positive semi-definite.
    source : str
        Where it comes from (``"sigmas"``, ``"covariance"``, ``"OPM"``), for the outputs.
    """

    frame: str
    covariance: np.ndarray
    source: str = "sigmas"


@dataclass(frozen=True)
class TetherSigmas:
    """1-sigma dispersions of the tether: length (km), spin period (s), spin axis (deg)."""

    length_sigma_km: float = 0.0
    spin_period_sigma_s: float = 0.0
    spin_axis_sigma_deg: float = 0.0


@dataclass(frozen=True)
class DispersionSpec:
    """A parsed dispersion file (:func:`loads_dispersions`).

    Attributes
    ----------
    injection : InjectionSpec or None
        The injection covariance; None: the OPM start's, or none.
    tether : TetherSigmas or None
        The tether's sigmas; None: the tether is not dispersed.
    sigma_scale : float or None
        Factor on the field's published sigmas; None: the field is not dispersed.
    source : str
        Name of the file (for the outputs).
    text : str
        The file's text (kept in the outputs).
    """

    injection: InjectionSpec | None = None
    tether: TetherSigmas | None = None
    sigma_scale: float | None = None
    source: str = ""
    text: str = ""


def _sigma(where: str, v: Any) -> float:
    x = finite_number(where, v)
    if x < 0:
        raise InputError(f"{where} must be a non-negative sigma, got {x:g}")
    return x


def _triple(where: str, v: Any) -> np.ndarray:
    if not (isinstance(v, list) and len(v) == 3):
        raise InputError(f"{where} must be a list of 3 sigmas, got {str(v)[:60]}")
    return np.array([_sigma(f"{where}[{k}]", x) for k, x in enumerate(v)])


def _table(d: dict, name: str) -> dict | None:
    from ..core.validation import toml_table

    return toml_table(d, name, _KEYS[name])


def from_dict(d: dict, source: str = "", text: str = "") -> DispersionSpec:
    """Validate a dispersion file's tables and build a :class:`DispersionSpec`.

    Parameters
    ----------
    d : dict
        Tables ``injection``, ``tether``, ``gravity`` (each optional).
    source : str
        Name of the file.
    text : str
        The file's text.

    Returns
    -------
    DispersionSpec
        The validated dispersions.

    Raises
    ------
    InputError
        An unknown table or key, a wrong type, a negative sigma, a covariance that is not
        symmetric positive semi-definite, sigmas and a covariance together.
    """
    if not isinstance(d, dict):
        raise InputError("a dispersion file must be a table")
    unknown = set(d) - set(_KEYS)
    if unknown:
        raise InputError(
            f"unknown table(s) in the dispersion file: {', '.join(sorted(map(str, unknown)))}; "
            f"allowed: {', '.join(_KEYS)}"
        )
    injection = None
    t = _table(d, "injection")
    if t is not None:
        frame = t.get("frame", "rtn")
        if frame not in FRAMES:
            raise InputError(
                f"[injection] frame must be one of {list(FRAMES)}, got {str(frame)[:40]!r}"
            )
        sig = {"position_sigma_km", "velocity_sigma_km_s"} & set(t)
        if "covariance" in t:
            if sig:
                raise InputError(
                    "[injection] give either covariance or position_sigma_km and "
                    "velocity_sigma_km_s, not both"
                )
            P = check_covariance(t["covariance"], "[injection] covariance")
            injection = InjectionSpec(frame, P, "covariance")
        elif sig:
            sp = _triple("[injection] position_sigma_km", t.get("position_sigma_km", [0, 0, 0]))
            sv = _triple("[injection] velocity_sigma_km_s", t.get("velocity_sigma_km_s", [0, 0, 0]))
            injection = InjectionSpec(frame, np.diag(np.concatenate([sp, sv]) ** 2), "sigmas")
        else:
            raise InputError(
                "[injection] needs position_sigma_km and/or velocity_sigma_km_s, or covariance"
            )
    tether = None
    t = _table(d, "tether")
    if t is not None:
        if not t:
            raise InputError(
                "[tether] needs length_sigma_km, spin_period_sigma_s or spin_axis_sigma_deg"
            )
        tether = TetherSigmas(**{k: _sigma(f"[tether] {k}", v) for k, v in t.items()})
    scale = None
    t = _table(d, "gravity")
    if t is not None:
        if "sigma_scale" not in t:
            raise InputError("[gravity] needs sigma_scale")
        scale = _sigma("[gravity] sigma_scale", t["sigma_scale"])
        if scale > MAX_SIGMA_SCALE:
            raise InputError(
                f"[gravity] sigma_scale must be at most {MAX_SIGMA_SCALE:g}, got {scale:g}"
            )
    return DispersionSpec(injection, tether, scale, source, text)


def loads_dispersions(text: str, source: str = "") -> DispersionSpec:
    """Parse dispersion TOML text.

    Parameters
    ----------
    text : str
        The TOML document.
    source : str
        Name of the file.

    Returns
    -------
    DispersionSpec
        The validated dispersions.
    """
    from ..core.validation import parse_toml

    return from_dict(parse_toml(text), source, text)


def load_dispersions(path) -> DispersionSpec:
    """Read and validate a dispersion file.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file.

    Returns
    -------
    DispersionSpec
        The validated dispersions.

    Raises
    ------
    InputError
        Unreadable file (missing, not a regular file, too large, not UTF-8: the one bounded
        reader, :func:`tetherdyn.core.input_files.read_input_text`), malformed TOML or a bad
        table or key (prefixed with the path).
    """
    from ..core.input_files import read_input_text
    from ..core.validation import MAX_TOML_CHARS

    path = os.fspath(path)
    text = read_input_text(path, f"dispersion file {path}", MAX_TOML_CHARS)
    try:
        return loads_dispersions(text, os.path.basename(path))
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def dispersion_dict(spec: DispersionSpec) -> dict[str, Any]:
    """The dispersions as plain data (the tables of the file, the covariance in full).

    Parameters
    ----------
    spec : DispersionSpec
        The dispersions.

    Returns
    -------
    dict[str, Any]
        ``injection`` (frame, covariance, source), ``tether`` and ``gravity`` when present.
    """
    out: dict[str, Any] = {}
    if spec.injection is not None:
        out["injection"] = {
            "frame": spec.injection.frame,
            "covariance": spec.injection.covariance.tolist(),
            "source": spec.injection.source,
        }
    if spec.tether is not None:
        t = spec.tether
        out["tether"] = {
            "length_sigma_km": t.length_sigma_km,
            "spin_period_sigma_s": t.spin_period_sigma_s,
            "spin_axis_sigma_deg": t.spin_axis_sigma_deg,
        }
    if spec.sigma_scale is not None:
        out["gravity"] = {"sigma_scale": spec.sigma_scale}
    return out


@dataclass(frozen=True)
class ResolvedDispersions:
    """The dispersions of one scenario, ready to draw (:func:`resolve`).

    Attributes
    ----------
    injection_factor : numpy.ndarray
        L (6x6) with L L^T the injection covariance in the integration frame (km, km/s), its
        columns the principal directions times their sigmas (zero columns where the covariance
        is singular).
    injection_covariance : numpy.ndarray
        That covariance, inertial (6x6).
    injection : InjectionSpec or None
        The covariance as given (its frame and source).
    tether : TetherSigmas
        The tether's sigmas (zero when not dispersed or without a tether).
    gravity : GravityDispersion or None
        The field's coefficients and sigmas (already multiplied by ``sigma_scale``).
    spec : DispersionSpec
        The file.
    """

    injection_factor: np.ndarray
    injection_covariance: np.ndarray
    injection: InjectionSpec | None
    tether: TetherSigmas
    gravity: GravityDispersion | None
    spec: DispersionSpec

    @property
    def n_gravity(self) -> int:
        """Number of drawn field coefficients."""
        return 0 if self.gravity is None else self.gravity.size


def injection_in_frame(inj: InjectionSpec, r_km, v_km_s) -> np.ndarray:
    """The injection covariance in the integration frame, inertial axes.

    Parameters
    ----------
    inj : InjectionSpec
        The covariance as given.
    r_km : numpy.ndarray
        Nominal position at t = 0 (km), for the RTN axes.
    v_km_s : numpy.ndarray
        Nominal velocity at t = 0 (km/s).

    Returns
    -------
    numpy.ndarray
        P = B P_given B^T with B = diag(C, C), C the RTN axes (identity for ``"inertial"``).
    """
    if inj.frame == "inertial":
        return np.array(inj.covariance, dtype=float)
    from ..core.frames import rtn_basis

    C = rtn_basis(r_km, v_km_s)
    B = np.zeros((6, 6))
    B[:3, :3] = B[3:, 3:] = C
    return B @ inj.covariance @ B.T


def resolve(spec: DispersionSpec, sc: Scenario, r_km, v_km_s) -> ResolvedDispersions:
    """Check the dispersions against a scenario and put them in the integration frame.

    Parameters
    ----------
    spec : DispersionSpec
        The dispersion file.
    sc : Scenario
        The scenario (its tether, field and OPM covariance).
    r_km : numpy.ndarray
        Its osculating CoM position at t = 0 (km).
    v_km_s : numpy.ndarray
        Its osculating CoM velocity (km/s).

    Returns
    -------
    ResolvedDispersions
        What :mod:`tetherdyn.workflows.samples` draws.

    Raises
    ------
    InputError
        A ``[tether]`` table without a tether, a ``[gravity]`` table for a field without
        sigmas, nothing dispersed at all, or sigmas beyond :data:`MAX_STATE_FRACTION` of the
        state, :data:`MAX_TETHER_FRACTION` of the tether's length or period, or
        :data:`MAX_AXIS_SIGMA_DEG`.
    """
    r, v = np.asarray(r_km, dtype=float), np.asarray(v_km_s, dtype=float)
    inj = spec.injection
    if inj is None and sc.orbit.state is not None:
        given = sc.orbit.state.covariance_in_integration_frame(sc.primary.name)
        if given is not None:
            inj = InjectionSpec(given[1], given[0], "OPM")
    P = np.zeros((6, 6)) if inj is None else injection_in_frame(inj, r, v)
    for what, block, ref, unit in (
        ("position", P[:3, :3], np.linalg.norm(r), "km"),
        ("velocity", P[3:, 3:], np.linalg.norm(v), "km/s"),
    ):
        s = math.sqrt(max(float(np.trace(block)), 0.0))  # the same in every frame
        if s > MAX_STATE_FRACTION * ref:
            raise InputError(
                f"[injection] a {what} sigma of {s:.4g} {unit} (the root of the trace) is more "
                f"than {MAX_STATE_FRACTION:g} of the {what} ({ref:.4g} {unit}): not an "
                "injection error"
            )
    ts = spec.tether or TetherSigmas()
    if spec.tether is not None:
        t = sc.tether
        if t is None or t.length_km == 0:
            raise InputError(
                "[tether] disperses the tether, but the scenario has none (a point mass)"
            )
        for what, s, ref, unit in (
            ("length_sigma_km", ts.length_sigma_km, t.length_km, "km"),
            ("spin_period_sigma_s", ts.spin_period_sigma_s, t.spin_period_s, "s"),
        ):
            if s > MAX_TETHER_FRACTION * ref:
                raise InputError(
                    f"[tether] {what} = {s:g} {unit} is more than {MAX_TETHER_FRACTION:g} of the "
                    f"tether's {ref:g} {unit}"
                )
        if ts.spin_axis_sigma_deg > MAX_AXIS_SIGMA_DEG:
            raise InputError(
                f"[tether] spin_axis_sigma_deg must be at most {MAX_AXIS_SIGMA_DEG:g}, got "
                f"{ts.spin_axis_sigma_deg:g}"
            )
    gravity = None
    if spec.sigma_scale is not None:
        from dataclasses import replace

        from ..environment.gravity_sigmas import gravity_dispersion

        g = gravity_dispersion(sc.primary)
        gravity = replace(g, sigmas=spec.sigma_scale * g.sigmas)
    moves = (
        np.any(P != 0)
        or (
            spec.tether is not None
            and max(ts.length_sigma_km, ts.spin_period_sigma_s, ts.spin_axis_sigma_deg) > 0
        )
        or (gravity is not None and np.any(gravity.sigmas > 0))
    )
    if not moves:
        raise InputError(
            "nothing to disperse: give [injection], [tether] or [gravity] (or an OPM start with "
            "a covariance)"
        )
    return ResolvedDispersions(symmetric_factor(P), P, inj, ts, gravity, spec)
