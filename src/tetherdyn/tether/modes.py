"""Linear modes of the spinning elastic line, in the frame rotating with the spin.

Gravity-free: the tide of the primary enters the line's equations with n^2 (n the orbital mean
motion) against the spin's Omega^2, so it shifts the frequencies by O(n^2 / Omega^2) (1e-3 on the
nominal line) and is left out (docs/physics.md section 13). About the steady line of
:mod:`tetherdyn.tether.elastic` (straight, along e1, tension T, axial stiffness EA):

* out of the spin plane (z): mu z_tt = (q z_p)_p with q = T / (1 + eps): a string whose modes
  are the rigid tilt at exactly Omega and the flexible ones above it;
* in the plane, axial xi and lateral eta, coupled by Coriolis:
  mu (xi_tt - 2 Omega eta_t - Omega^2 xi) = (EA xi_p)_p,
  mu (eta_tt + 2 Omega xi_t - Omega^2 eta) = (q eta_p)_p,
  with the spin phase at zero frequency (left out: every eigenvalue below Omega / 2 is taken
  for its numerically split pair; the flexible modes lie above sqrt(2) Omega, the free string's,
  and rise with the end masses) and the modes sorted into ``in_plane`` (mostly lateral) and
  ``axial`` (mostly along the line) by their kinetic energy.

Two independent computations: the bead chain (:func:`bead_modes`, the end masses and N beads of
:class:`tetherdyn.tether.elastic.BeadLine`, an eigenproblem) and the continuum
(:func:`continuum_modes`, shooting on the ODEs above with the end masses as boundary conditions).
Translations of the centre of mass are projected out of both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError
from .elastic import ElasticTether

__all__ = ["LineModes", "bead_modes", "continuum_modes", "resonances", "RESONANCE_TOLERANCE"]

#: a mode within this fraction of a forcing frequency is reported as a resonance
RESONANCE_TOLERANCE = 0.10


@dataclass(frozen=True)
class LineModes:
    """Mode frequencies of a spinning line (rad/s, ascending).

    Attributes
    ----------
    out_of_plane_rad_s : numpy.ndarray
        Out of the spin plane; element 0 is the rigid tilt (at Omega), element 1 the first
        flexible mode.
    in_plane_rad_s : numpy.ndarray
        In the plane, lateral (the spin phase at zero left out).
    axial_rad_s : numpy.ndarray
        In the plane, along the line.
    spin_rate_rad_s : float
        Omega (rad/s).
    beads : int | None
        N of the bead chain; None: the continuum (the first modes only).
    """

    out_of_plane_rad_s: np.ndarray
    in_plane_rad_s: np.ndarray
    axial_rad_s: np.ndarray
    spin_rate_rad_s: float
    beads: int | None


def _laplacian(w: np.ndarray) -> np.ndarray:
    """Stiffness matrix of a chain with segment stiffnesses ``w``."""
    n = len(w) + 1
    K = np.zeros((n, n))
    i = np.arange(n - 1)
    K[i, i] += w
    K[i + 1, i + 1] += w
    K[i, i + 1] -= w
    K[i + 1, i] -= w
    return K


def _in_plane_matrix(ka: np.ndarray, kg: np.ndarray, W: float) -> np.ndarray:
    """First-order form of the in-plane equations, state (xi, eta, xi_t, eta_t):
    xi_tt = 2 W eta_t - (ka - W^2) xi, eta_tt = -2 W xi_t - (kg - W^2) eta (stiffness per mass)."""
    k = len(ka)
    I, Z = np.eye(k), np.zeros((k, k))
    return np.block(
        [
            [Z, Z, I, Z],
            [Z, Z, Z, I],
            [-(ka - W * W * I), Z, Z, 2 * W * I],
            [Z, -(kg - W * W * I), -2 * W * I, Z],
        ]
    )


def bead_modes(line: ElasticTether, n_beads: int) -> LineModes:
    """Modes of the bead chain about its steady state (an eigenproblem).

    Parameters
    ----------
    line : ElasticTether
        The line.
    n_beads : int
        N beads (0: the two end masses on one segment, the light line).

    Returns
    -------
    LineModes
        N + 1 out-of-plane, N in-plane and N + 1 axial frequencies (rad/s).

    Raises
    ------
    InputError
        A bead count out of range or a line without a taut steady state.
    """
    from scipy.linalg import null_space

    bl = line.beads(n_beads)
    W = line.spin_rate_rad_s
    m = bl.mass_kg
    n = len(m)
    r = 1.0 / np.sqrt(m)
    Kg = _laplacian(bl.tension_n / bl.segment_length_m)
    Ka = _laplacian(np.full(n - 1, bl.ea_n / bl.rest_length_m))
    Q = null_space(np.sqrt(m)[None, :])  # mass-weighted complement of the translations
    kg = Q.T @ (r[:, None] * Kg * r[None, :]) @ Q
    ka = Q.T @ (r[:, None] * Ka * r[None, :]) @ Q
    w_out = np.sqrt(np.clip(np.linalg.eigvalsh(0.5 * (kg + kg.T)), 0.0, None))
    k = n - 1
    lam, vec = np.linalg.eig(_in_plane_matrix(ka, kg, W))
    keep = (lam.imag > 0.5 * W) & (np.abs(lam.real) < 1e-6 * np.abs(lam.imag) + 1e-9 * W)
    lam, vec = lam[keep], vec[:, keep]
    axial = np.sum(np.abs(vec[:k]) ** 2, axis=0) > np.sum(np.abs(vec[k : 2 * k]) ** 2, axis=0)
    w = lam.imag
    return LineModes(np.sort(w_out), np.sort(w[~axial]), np.sort(w[axial]), W, int(n_beads))


# ----------------------------------------------------------------------------- the continuum
def _chebyshev(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Chebyshev points t_j = cos(pi j / n), their differentiation matrix and Clenshaw-Curtis weights.

    Trefethen, Spectral Methods in MATLAB (SIAM 2000), programs cheb.m and clencurt.m.
    """
    j = np.arange(n + 1)
    t = np.cos(np.pi * j / n)
    c = np.where((j == 0) | (j == n), 2.0, 1.0) * (-1.0) ** j
    dt = t[:, None] - t[None, :]
    D = np.outer(c, 1.0 / c) / (dt + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    theta = np.pi * j / n
    w = np.zeros(n + 1)
    v = np.ones(n - 1)
    if n % 2 == 0:
        w[0] = w[n] = 1.0 / (n * n - 1)
        for k in range(1, n // 2):
            v -= 2 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
        v -= np.cos(n * theta[1:-1]) / (n * n - 1)
    else:
        w[0] = w[n] = 1.0 / (n * n)
        for k in range(1, (n - 1) // 2 + 1):
            v -= 2 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
    w[1:-1] = 2 * v / n
    return t, D, w


def continuum_modes(
    line: ElasticTether,
    count: int = 10,
    axial_count: int = 5,
    points: int = 64,
    check_strength: bool = True,
) -> LineModes:
    """The first modes of the continuum line (Chebyshev collocation of the module's equations).

    The line's equations are collocated at ``points + 1`` Chebyshev points in p; at the two
    ends the end masses' equations replace them (the tension of the line accelerates m1 and
    m2). The collocation converges exponentially in ``points`` for the low modes
    (docs/physics.md section 13): it is a different discretisation from the bead chain.

    Parameters
    ----------
    line : ElasticTether
        The line (both end masses > 0).
    count : int
        Out-of-plane and in-plane modes wanted.
    axial_count : int
        Axial modes wanted.
    points : int
        Chebyshev intervals (accurate modes: well below ``points / 3`` of each family).
    check_strength : bool
        Refuse a line strained past breaking (False: the linear modes regardless, for maps).

    Returns
    -------
    LineModes
        ``count`` out-of-plane (the tilt first), ``count`` in-plane and ``axial_count`` axial
        frequencies (rad/s), ``beads = None``.

    Raises
    ------
    InputError
        A line without both end masses or without a taut steady state.
    """
    if line.mass1_kg <= 0 or line.mass2_kg <= 0:
        raise InputError("the continuum modes need both end masses (use --beads for a free string)")
    st = line.steady(check_strength=check_strength)
    W = line.spin_rate_rad_s
    t, Dt, cw = _chebyshev(points)
    L0 = st.cut_length_m
    p = 0.5 * L0 * (1.0 - t)  # p = 0 (m1) at j = 0
    D = Dt * (-2.0 / L0)
    wq = 0.5 * L0 * cw  # quadrature weights in p
    T = st.tension_n(p)
    q = T / (1.0 + T / st.ea_n)
    mass = np.full(points + 1, st.mu0_kg_m)  # row "masses": mu0 inside, m1 and m2 at the ends
    mass[0], mass[-1] = line.mass1_kg, line.mass2_kg

    def stiffness(k):
        K = -D @ (k[:, None] * D)
        K[0] = -k[0] * D[0]  # m1: M1 z_tt = k z_p at p = 0
        K[-1] = k[-1] * D[-1]  # m2: M2 z_tt = -k z_p at p = L0
        return K / mass[:, None]

    Kg, Ka = stiffness(q), stiffness(np.full(points + 1, st.ea_n))
    energy = (
        np.concatenate([[line.mass1_kg], np.zeros(points - 1), [line.mass2_kg]]) + st.mu0_kg_m * wq
    )

    def constant_part(v):  # share of a vector's energy in a uniform translation
        mean = np.dot(energy, v) / energy.sum()
        return abs(mean) ** 2 * energy.sum() / max(np.dot(energy, np.abs(v) ** 2), 1e-300)

    lam, vec = np.linalg.eig(Kg)
    order = np.argsort(lam.real)
    out = [
        math.sqrt(max(lam[i].real, 0.0))
        for i in order
        if constant_part(vec[:, i]) < 0.5 and abs(lam[i].imag) <= 1e-6 * abs(lam[i].real)
    ]
    n1 = points + 1
    lam, vec = np.linalg.eig(_in_plane_matrix(Ka, Kg, W))
    inpl, ax = [], []
    for i in np.nonzero(lam.imag > 0.5 * W)[0]:
        xi, eta = vec[:n1, i], vec[n1 : 2 * n1, i]
        if abs(lam[i].real) > 1e-6 * lam[i].imag:
            continue  # a spurious (non-oscillatory) eigenvalue of the collocation
        ex, ey = np.dot(energy, np.abs(xi) ** 2), np.dot(energy, np.abs(eta) ** 2)
        if constant_part(xi) * ex + constant_part(eta) * ey > 0.5 * (ex + ey):
            continue  # a translation of the centre of mass (at Omega in this frame)
        (ax if ex > ey else inpl).append(float(lam[i].imag))
    return LineModes(
        np.array(out[:count]),
        np.array(sorted(inpl)[:count]),
        np.array(sorted(ax)[:axial_count]),
        W,
        None,
    )


def resonances(
    modes: LineModes, mean_motion_rad_s: float, tolerance: float = RESONANCE_TOLERANCE
) -> list[dict]:
    """Flexible modes within ``tolerance`` of the tidal forcing n, 2n and 2 (Omega - n).

    The rigid tilt (out-of-plane element 0) is not a flexible mode and is left out.

    Parameters
    ----------
    modes : LineModes
        The modes.
    mean_motion_rad_s : float
        Orbital mean motion n (rad/s), > 0.
    tolerance : float
        Relative distance |omega / f - 1| that counts (-).

    Returns
    -------
    list[dict]
        One dict per near coincidence: ``family``, ``index`` (in its list), ``mode_rad_s``,
        ``forcing`` (``"n"``, ``"2n"`` or ``"2(Omega-n)"``), ``forcing_rad_s``, ``ratio``
        (mode / forcing).
    """
    n, W = mean_motion_rad_s, modes.spin_rate_rad_s
    forcing = {"n": n, "2n": 2 * n, "2(Omega-n)": 2 * (W - n)}
    out = []
    families = {
        "out_of_plane": modes.out_of_plane_rad_s,
        "in_plane": modes.in_plane_rad_s,
        "axial": modes.axial_rad_s,
    }
    for fam, ws in families.items():
        for i, w in enumerate(ws):
            if fam == "out_of_plane" and i == 0:
                continue
            for name, f in forcing.items():
                if f > 0 and abs(w / f - 1) <= tolerance:
                    out.append(
                        {
                            "family": fam,
                            "index": i,
                            "mode_rad_s": float(w),
                            "forcing": name,
                            "forcing_rad_s": float(f),
                            "ratio": float(w / f),
                        }
                    )
    return out
