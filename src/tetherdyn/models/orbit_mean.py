"""The orbit-mean service: means over a window, and the corrector that matches a start's mean.

The project defines the mean state operationally (docs/averaged.md, "Mean <->
osculating"): the K-sample mean of the Milankovitch vectors H, e (and of the spin axis h) over one
window W of uniform samples (one orbital period, or one spin period), representing the state at
the window centre t_c = (K - 1) W / (2 K). Everything that takes such a mean goes through here:

* :func:`running_mean`, the one mean over a sliding (or stepping) window of samples;
* :func:`window_means` (and :meth:`Trajectory.window_means`), the running window means of a
  trajectory and their elements, with unambiguous names (``e_vec`` the eccentricity vector,
  ``e`` its norm, as in :meth:`Trajectory.elements`);
* :func:`one_window_mean`, one run over one window and its mean ("propagate one orbit, take its
  mean");
* :func:`match_orbit_mean`, the fixed point "propagate one window, take its mean, correct the
  start" of every start correction (the flyable starts of frozen designs, the window start in
  the real environment, the mean -> osculating map), and :func:`match_mean_elements`, its form
  on osculating elements.

Units: km, s, rad.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.attitude import spin_axis_angles
from ..core.elements import elements_from_milankovitch, mean_anomaly_of_direction
from ..core.errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    from ..core.state import InitialState
    from ..tether.properties import Tether
    from .registry import Propagator
    from .trajectory import Trajectory

__all__ = [
    "running_mean",
    "WindowMeans",
    "window_means",
    "window_samples",
    "orbit_window",
    "mean_elements",
    "WindowMean",
    "one_window_mean",
    "MeanMatch",
    "match_orbit_mean",
    "match_mean_elements",
]

_TWO_PI = 2.0 * math.pi


def running_mean(x, K: int, *, stride: int = 1, centred: bool = False) -> np.ndarray:
    """Mean of every K consecutive samples along axis 0.

    Parameters
    ----------
    x : array_like
        Samples, shape (N, ...), on a uniform grid.
    K : int
        Window length (samples), >= 1.
    stride : int
        Step between windows (samples); ``stride = K``: disjoint windows (summed directly, no
        cumulative-sum round-off).
    centred : bool
        Return shape (N, ...) with the mean of the window centred on each sample (the window
        [j - K // 2, j - K // 2 + K)), NaN where it does not fit; ``stride`` must be 1.

    Returns
    -------
    np.ndarray
        Shape ((N - K) // stride + 1, ...) (window j starts at sample j stride), or (N, ...) when
        ``centred``.

    Raises
    ------
    ValueError
        For K < 1, a stride < 1, or ``centred`` with a stride.
    """
    x = np.asarray(x, float)
    if K < 1 or stride < 1 or (centred and stride != 1):
        raise ValueError("running_mean needs K >= 1, stride >= 1 and stride 1 when centred")
    if stride == K and not centred:
        n = (len(x) // K) * K
        return x[:n].reshape(-1, K, *x.shape[1:]).mean(axis=1)
    c = np.cumsum(np.concatenate([np.zeros((1,) + x.shape[1:]), x], axis=0), axis=0)
    m = (c[K:] - c[:-K]) / K
    if not centred:
        return m[::stride]
    out = np.full(x.shape, np.nan)
    out[K // 2 : K // 2 + len(m)] = m
    return out


def mean_elements(H, e_vec, mu: float) -> dict[str, np.ndarray]:
    """Keplerian elements of mean Milankovitch vectors (no mean anomaly).

    Parameters
    ----------
    H : array_like
        Mean specific angular momentum (km^2/s), shape (3,) or (N, 3).
    e_vec : array_like
        Mean eccentricity vector (-), same shape.
    mu : float
        GM of the primary (km^3/s^2).

    Returns
    -------
    dict[str, np.ndarray]
        ``a_km``, ``e`` (-), ``i_rad``, ``raan_rad``, ``argp_rad``, each (N,)
        (:func:`tetherdyn.core.elements.elements_from_milankovitch`).
    """
    H, e_vec = np.atleast_2d(H), np.atleast_2d(e_vec)
    el = elements_from_milankovitch(H, e_vec, np.zeros(len(H)), mu)
    return {
        "a_km": el["a"],
        "e": el["e"],
        "i_rad": el["i"],
        "raan_rad": el["raan"],
        "argp_rad": el["argp"],
    }


@dataclass(frozen=True)
class WindowMeans:
    """Running window means of a trajectory (:func:`window_means`), each of length N - K + 1.

    Attributes
    ----------
    t_s : numpy.ndarray
        Window centres (s).
    H_km2_s : numpy.ndarray
        Mean specific angular momentum (km^2/s), (n, 3).
    e_vec : numpy.ndarray
        Mean eccentricity vector (-), (n, 3).
    a_km, e, i_rad, raan_rad, argp_rad : numpy.ndarray
        The elements of (H_km2_s, e_vec) (:func:`mean_elements`); ``e`` = |e_vec|.
    h : numpy.ndarray or None
        Mean spin axis, renormalised (-), (n, 3); None for a point mass.
    phi1_rad, phi2_rad : numpy.ndarray or None
        Its Tait-Bryan angles (rad).
    """

    t_s: np.ndarray
    H_km2_s: np.ndarray
    e_vec: np.ndarray
    a_km: np.ndarray
    e: np.ndarray
    i_rad: np.ndarray
    raan_rad: np.ndarray
    argp_rad: np.ndarray
    h: np.ndarray | None = None
    phi1_rad: np.ndarray | None = None
    phi2_rad: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.t_s)

    def legacy_dict(self) -> dict[str, np.ndarray]:
        """The dict of :func:`tetherdyn.models.averaged.mean_osculating.filter_trajectory`.

        Returns
        -------
        dict[str, np.ndarray]
            ``t``, ``H``, ``e`` (the *vector*, as the old callers read it; also ``e_vec``),
            ``a``, ``ecc`` (|e|), ``i``, ``raan``, ``argp`` and, with a spin axis, ``h``,
            ``phi1``, ``phi2``.
        """
        out = {
            "t": self.t_s,
            "H": self.H_km2_s,
            "e": self.e_vec,
            "e_vec": self.e_vec,
            "a": self.a_km,
            "ecc": self.e,
            "i": self.i_rad,
            "raan": self.raan_rad,
            "argp": self.argp_rad,
        }
        if self.h is not None and self.phi1_rad is not None and self.phi2_rad is not None:
            out.update(h=self.h, phi1=self.phi1_rad, phi2=self.phi2_rad)
        return out


def _samples_per_window(t_s: np.ndarray, window_s: float) -> int:
    dt = t_s[1] - t_s[0]
    K = int(round(window_s / dt))
    if (
        K < 2
        or abs(K * dt - window_s) > 1e-6 * window_s
        or np.max(np.abs(np.diff(t_s) - dt)) > 1e-9 * dt
    ):
        raise ValueError("a window mean needs a uniform grid whose step divides the window")
    return K


def window_means(tr: Trajectory, window_s: float) -> WindowMeans:
    """Running means over ``window_s`` of H, e and h of a trajectory (module docstring).

    Parameters
    ----------
    tr : Trajectory
        The run (osculating states) on a uniform grid whose step divides the window.
    window_s : float
        The window (s), e.g. one orbital period.

    Returns
    -------
    WindowMeans
        The means at the window centres and their elements.

    Raises
    ------
    ValueError
        For a grid that is not uniform or whose step does not divide the window.
    """
    t = tr.t_s
    K = _samples_per_window(t, window_s)
    H, ev = tr.milankovitch()
    Hm, em = running_mean(H, K), running_mean(ev, K)
    el = mean_elements(Hm, em, tr.system.primary.mu_km3_s2)
    h = p1 = p2 = None
    if tr.h is not None:
        h = running_mean(tr.h, K)
        h /= np.linalg.norm(h, axis=1, keepdims=True)
        p1, p2 = spin_axis_angles(h)
    return WindowMeans(
        t[: len(Hm)] + 0.5 * (K - 1) * (t[1] - t[0]), Hm, em, **el, h=h, phi1_rad=p1, phi2_rad=p2
    )


def window_samples(window_s: float, tether: Tether | None, k_min: int = 256) -> int:
    """Samples per filter window: at least ``k_min`` and at least 8 per spin period.

    Parameters
    ----------
    window_s : float
        Window length (s).
    tether : Tether | None
        The tether (its spin period); None: ``k_min``.
    k_min : int
        Fewest samples.

    Returns
    -------
    int
        Samples per window.
    """
    k = k_min
    if tether is not None:
        k = max(k, int(math.ceil(8 * window_s / tether.spin_period_s)))
    return k


def orbit_window(a_km: float, mu: float, tether: Tether | None) -> tuple[float, int]:
    """One orbital period and an odd sample count (:func:`window_samples`, the centre a sample).

    Parameters
    ----------
    a_km : float
        Semi-major axis (km).
    mu : float
        GM of the primary (km^3/s^2).
    tether : Tether | None
        The tether (its spin period sets the fewest samples).

    Returns
    -------
    W : float
        The window 2 pi sqrt(a^3 / mu) (s).
    K : int
        Samples in it, odd.
    """
    W = _TWO_PI * math.sqrt(a_km**3 / mu)
    K = window_samples(W, tether)
    return W, K + 1 - K % 2


@dataclass(frozen=True)
class WindowMean:
    """One run over one window and its K-sample mean (:func:`one_window_mean`).

    Attributes
    ----------
    trajectory : Trajectory
        The run on the K samples t_j = j W / K.
    H_km2_s, e_vec : numpy.ndarray
        Mean H (km^2/s) and e vector (-), shape (3,).
    h : numpy.ndarray or None
        Mean spin axis, renormalised (-), or None for a point mass.
    t_centre_s : float
        The window centre (K - 1) W / (2 K) (s), the time the mean represents.
    """

    trajectory: Trajectory
    H_km2_s: np.ndarray
    e_vec: np.ndarray
    h: np.ndarray | None
    t_centre_s: float


def one_window_mean(
    prop: Propagator, state0: InitialState, window_s: float, samples: int, stops: str
) -> WindowMean:
    """Propagate ``state0`` over one window and take the K-sample mean (module docstring).

    Parameters
    ----------
    prop : Propagator
        The model run (the full model, in every use).
    state0 : InitialState
        The start.
    window_s : float
        The window W (s).
    samples : int
        K, samples at t_j = j W / K, j = 0..K-1.
    stops : str
        The error message if the run stops early; ``{termination}`` is replaced by its
        termination.

    Returns
    -------
    WindowMean
        The run and its mean.

    Raises
    ------
    InputError
        If the run stops (impact, slack, escape) within the window.
    """
    tr = prop.propagate(state0, window_s * np.arange(samples) / samples)
    if tr.termination != "end":
        raise InputError(stops.format(termination=tr.termination))
    H, ev = tr.milankovitch()
    h = None
    if tr.h is not None:
        h = tr.h.mean(axis=0)
        h /= np.linalg.norm(h)
    tc = 0.5 * (samples - 1) * window_s / samples
    return WindowMean(tr, H.mean(axis=0), ev.mean(axis=0), h, tc)


@dataclass(frozen=True)
class MeanMatch:
    """The result of :func:`match_orbit_mean`.

    Attributes
    ----------
    start : object
        The corrected start (in the caller's form: elements, a state).
    iterations : int
        Corrections made.
    mismatch : float
        The size of the last correction (the caller's measure).
    """

    start: Any
    iterations: int
    mismatch: float


def match_orbit_mean(
    start: Any,
    mean_of: Callable[[Any], Any],
    correct: Callable[[Any, Any], tuple[Any, float]],
    *,
    max_iterations: int,
    tol: float = 0.0,
) -> MeanMatch:
    """The start whose orbit mean is the target: start <- correct(start, mean_of(start)).

    The one "propagate one window, take its mean, correct the start" of every start correction:
    ``mean_of`` runs the model from ``start`` over one window and returns its mean,
    ``correct`` adds (target - mean) to the start and measures that step. Fixed-point iteration,
    converging linearly with ratio the short-period part of the map (O(J2 (R/a)^2, tether,
    n/Omega)).

    Parameters
    ----------
    start : object
        First guess (e.g. the target itself).
    mean_of : Callable
        start -> its window mean.
    correct : Callable
        (start, mean) -> (corrected start, size of the correction).
    max_iterations : int
        Most corrections.
    tol : float
        Stop once a correction is smaller; 0: make all ``max_iterations``.

    Returns
    -------
    MeanMatch
        The start, the corrections made and the last one's size.
    """
    mismatch, it = math.inf, 0
    for it in range(1, max_iterations + 1):  # noqa: B007 (the count is reported)
        start, mismatch = correct(start, mean_of(start))
        if mismatch < tol:
            break
    return MeanMatch(start, it, mismatch)


def match_mean_elements(
    prop: Propagator,
    state_of: Callable[[np.ndarray], InitialState],
    osc0: np.ndarray,
    target: np.ndarray,
    window_s: float,
    samples: int,
    *,
    max_iterations: int,
    tol: float,
) -> MeanMatch:
    """Osculating elements at t = 0 whose one-window mean at t_c equals ``target`` (eq. (I1)).

    x_osc <- x_osc + (x_target - x_mean(t_c)) on x = (a, e, i, Omega, omega[, M]) (the node,
    periapsis and mean anomaly differences wrapped to (-pi, pi]); M, when ``target`` holds it,
    is the mean anomaly of the centre sample in the mean orbit (``samples`` odd).

    Parameters
    ----------
    prop : Propagator
        The model (the full model).
    state_of : Callable
        Osculating elements (km, rad) -> InitialState.
    osc0 : numpy.ndarray
        First guess of the osculating elements (same layout as ``target``); its a sets the
        scale of the a correction.
    target : numpy.ndarray
        (a_km, e, i, raan, argp[, M]) (km, -, rad) of the mean at t_c.
    window_s : float
        The window W (s), one orbital period.
    samples : int
        K, samples of the window.
    max_iterations : int
        Most corrections.
    tol : float
        Stop below this correction: max(|da| / a, |de|, |d angle| (rad)).

    Returns
    -------
    MeanMatch
        ``start``: the osculating elements (same layout as ``target``).

    Raises
    ------
    InputError
        If the model stops within the first window.
    """
    target = np.asarray(target, float)
    a_scale = float(osc0[0])
    with_anomaly = len(target) == 6

    def mean_of(osc: np.ndarray) -> np.ndarray:
        w = one_window_mean(
            prop,
            state_of(osc),
            window_s,
            samples,
            "the full model stops ({termination}) within the first orbit",
        )
        mu = w.trajectory.system.primary.mu_km3_s2
        M = 0.0
        if with_anomaly:
            M = mean_anomaly_of_direction(w.trajectory.r_km[(samples - 1) // 2], w.H_km2_s, w.e_vec)
        el = elements_from_milankovitch(w.H_km2_s[None], w.e_vec[None], np.atleast_1d(M), mu)
        keys = ("a", "e", "i", "raan", "argp", "M")[: len(target)]
        return np.array([el[k][0] for k in keys])

    def correct(osc: np.ndarray, mean: np.ndarray) -> tuple[np.ndarray, float]:
        d = target - mean
        d[3:] = (d[3:] + math.pi) % _TWO_PI - math.pi
        return osc + d, float(max(abs(d[0]) / a_scale, np.max(np.abs(d[1:]))))

    return match_orbit_mean(
        np.asarray(osc0, float), mean_of, correct, max_iterations=max_iterations, tol=tol
    )
