"""The draws of a Monte Carlo: one random stream per sample, the dispersed start and set-up.

Sample ``k`` of seed ``s`` draws from its own stream, ``numpy.random.default_rng(
SeedSequence(s, spawn_key=(k,)))``, which is ``SeedSequence(s).spawn(N)[k]`` for every N > k:
its numbers depend on (s, k) alone, not on the number of samples, the workers, or the order
in which samples are computed. Each sample draws, always in this order and always all of
them (a zero sigma still takes its numbers, so adding a table leaves the other draws as they
were): 6 standard normals z_x for the injection (delta x = L z_x, L L^T the injection
covariance, :class:`~tetherdyn.workflows.dispersions.ResolvedDispersions`), 2 for the tether's
length and spin period, 2 for the spin axis' tilt, then one per field coefficient.

The spin axis is tilted by the rotation vector sigma (z_1 e_1 + z_2 e_2), e_1, e_2 a fixed
orthonormal pair perpendicular to h (the tilt's magnitude is Rayleigh-distributed with scale
sigma): u and w turn together, and w is rescaled to the drawn spin period (Omega = 2 pi / P).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..core.state import InitialState

if TYPE_CHECKING:  # pragma: no cover
    from .dispersions import ResolvedDispersions
    from .scenario import Scenario

__all__ = [
    "Sample",
    "N_FIXED_DRAWS",
    "axis_basis",
    "dispersed_directions",
    "draw_normals",
    "draw_sample",
    "sample_from_normals",
    "rotation",
    "sample_rng",
    "sample_scenario",
]

#: standard normals every sample draws before the field's: injection (6), tether (2), axis (2)
N_FIXED_DRAWS = 10


def sample_rng(seed: int, k: int) -> np.random.Generator:
    """The random stream of sample ``k``: ``SeedSequence(seed).spawn(N)[k]`` for any N > k.

    Parameters
    ----------
    seed : int
        The Monte Carlo's seed (>= 0).
    k : int
        The sample's index (>= 0).

    Returns
    -------
    numpy.random.Generator
        PCG64 seeded by ``SeedSequence(seed, spawn_key=(k,))``.
    """
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(int(k),)))


def draw_normals(seed: int, k: int, n_gravity: int) -> np.ndarray:
    """Every standard normal of sample ``k``, in the documented order (module docstring).

    Parameters
    ----------
    seed : int
        The seed.
    k : int
        The sample.
    n_gravity : int
        Field coefficients drawn.

    Returns
    -------
    numpy.ndarray
        Shape (:data:`N_FIXED_DRAWS` + n_gravity,).
    """
    return sample_rng(seed, k).standard_normal(N_FIXED_DRAWS + n_gravity)


def rotation(theta: np.ndarray) -> np.ndarray:
    """The rotation matrix of a rotation vector (Rodrigues' formula).

    Parameters
    ----------
    theta : numpy.ndarray
        Axis times angle (rad), shape (3,).

    Returns
    -------
    numpy.ndarray
        R (3x3), R x = cos t x + sin t (k x x) + (1 - cos t)(k . x) k.
    """
    t = float(np.linalg.norm(theta))
    if t == 0.0:
        return np.eye(3)
    k = np.asarray(theta, dtype=float) / t
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(t) * K + (1.0 - math.cos(t)) * (K @ K)


def axis_basis(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A fixed orthonormal pair perpendicular to the unit vector ``h``.

    Parameters
    ----------
    h : numpy.ndarray
        Unit spin axis, shape (3,).

    Returns
    -------
    e1 : numpy.ndarray
        Unit vector perpendicular to h: the component of the coordinate axis least aligned
        with h.
    e2 : numpy.ndarray
        h x e1.
    """
    h = np.asarray(h, dtype=float)
    a = np.eye(3)[int(np.argmin(np.abs(h)))]
    e1 = a - np.dot(a, h) * h
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(h, e1)


@dataclass(frozen=True)
class Sample:
    """One drawn sample: its start and the tether and field it flies.

    Attributes
    ----------
    k : int
        Its index.
    state : InitialState
        The dispersed osculating start (km, km/s, u, w in 1/s).
    length_km : float or None
        Drawn tether length (km); None: a point mass.
    spin_period_s : float or None
        Drawn spin period (s).
    axis_tilt_rad : numpy.ndarray
        The spin axis' rotation vector (rad), shape (3,).
    gravity_delta : numpy.ndarray
        Drawn changes of the field's coefficients (-), shape (n_gravity,).
    normals : numpy.ndarray
        The standard normals it was drawn from (module docstring).
    """

    k: int
    state: InitialState
    length_km: float | None
    spin_period_s: float | None
    axis_tilt_rad: np.ndarray
    gravity_delta: np.ndarray
    normals: np.ndarray


def draw_sample(
    disp: ResolvedDispersions,
    nominal: InitialState,
    sc: Scenario,
    seed: int,
    k: int,
) -> Sample:
    """Draw sample ``k``: the nominal osculating start and set-up, dispersed.

    Parameters
    ----------
    disp : ResolvedDispersions
        The dispersions in the integration frame.
    nominal : InitialState
        The nominal osculating start (the scenario's, after any mean -> osculating conversion).
    sc : Scenario
        The nominal scenario (its tether's length and period).
    seed : int
        The seed.
    k : int
        The sample's index; -1: the nominal itself (no draw).

    Returns
    -------
    Sample
        The dispersed start, tether and field changes.
    """
    ng = disp.n_gravity
    z = np.zeros(N_FIXED_DRAWS + ng) if k < 0 else draw_normals(seed, k, ng)
    return sample_from_normals(disp, nominal, sc, k, z)


def sample_from_normals(
    disp: ResolvedDispersions, nominal: InitialState, sc: Scenario, k: int, z: np.ndarray
) -> Sample:
    """The sample of given standard normals ``z`` (the rule of :func:`draw_sample`).

    Parameters
    ----------
    disp : ResolvedDispersions
        The dispersions in the integration frame.
    nominal : InitialState
        The nominal osculating start.
    sc : Scenario
        The nominal scenario.
    k : int
        The index to give the sample.
    z : numpy.ndarray
        Its normals, in the order of the module docstring.

    Returns
    -------
    Sample
        The dispersed start, tether and field changes.
    """
    z = np.asarray(z, dtype=float)
    dx = disp.injection_factor @ z[0:6]
    r = np.asarray(nominal.r_km, float) + dx[:3]
    v = np.asarray(nominal.v_km_s, float) + dx[3:]
    t = sc.tether if sc.tether is not None and sc.tether.length_km > 0 else None
    length = period = None
    tilt = np.zeros(3)
    u = w = None
    if t is not None and nominal.u is not None:
        ts = disp.tether
        length = t.length_km + ts.length_sigma_km * z[6]
        period = t.spin_period_s + ts.spin_period_sigma_s * z[7]
        e1, e2 = axis_basis(nominal.h)
        tilt = math.radians(ts.spin_axis_sigma_deg) * (z[8] * e1 + z[9] * e2)
        R = rotation(tilt)
        u = R @ np.asarray(nominal.u, float)
        w = (R @ np.asarray(nominal.w, float)) * (t.spin_period_s / period)
    gdelta = np.zeros(0) if disp.gravity is None else disp.gravity.sigmas * z[N_FIXED_DRAWS:]
    return Sample(k, InitialState(r, v, u, w), length, period, tilt, gdelta, z)


def sample_scenario(sc: Scenario, disp: ResolvedDispersions, s: Sample) -> Scenario:
    """The scenario sample ``s`` flies: the drawn tether length and spin period, the drawn field.

    Parameters
    ----------
    sc : Scenario
        The nominal scenario.
    disp : ResolvedDispersions
        The dispersions (the field's coefficients).
    s : Sample
        The sample.

    Returns
    -------
    Scenario
        ``sc`` itself for an undispersed set-up, else a copy.
    """
    out = sc
    if s.length_km is not None and sc.tether is not None:
        if s.length_km != sc.tether.length_km or s.spin_period_s != sc.tether.spin_period_s:
            out = replace(
                out,
                tether=replace(sc.tether, length_km=s.length_km, spin_period_s=s.spin_period_s),
            )
    if disp.gravity is not None and s.gravity_delta.size and np.any(s.gravity_delta != 0):
        out = replace(out, primary=disp.gravity.apply(sc.primary, s.gravity_delta))
    return out


def dispersed_directions(disp: ResolvedDispersions, rod: bool) -> np.ndarray:
    """Which of a sample's normals move it (the others have zero sigmas).

    Parameters
    ----------
    disp : ResolvedDispersions
        The dispersions.
    rod : bool
        The start has a rod (the tether's normals act).

    Returns
    -------
    numpy.ndarray
        Booleans, one per normal (module docstring order).
    """
    t = disp.tether
    tether = [
        t.length_sigma_km,
        t.spin_period_sigma_s,
        t.spin_axis_sigma_deg,
        t.spin_axis_sigma_deg,
    ]
    out = [bool(np.any(disp.injection_factor[:, j] != 0)) for j in range(6)]
    out += [rod and s > 0 for s in tether]
    if disp.gravity is not None:
        out += [bool(s > 0) for s in disp.gravity.sigmas]
    return np.array(out, dtype=bool)
