"""Spherical-harmonic synthesis to degree 1200 in NumPy: potential and acceleration at many points.

The potential of :mod:`tetherdyn.environment.gravity_field` (normalised, 4-pi, no Condon-Shortley
phase),

    V = -mu/r [1 + U],   U = sum_n rho^n sum_m Qbar_nm(t) Re(z^m (Cbar_nm - i Sbar_nm)),

written with rho = R/r, t = z/r = sin(latitude), z = (x + i y)/r = cos(latitude) e^(i lambda)
and Qbar_nm = Pbar_nm / cos^m(latitude) (Pines 1973's "derived" functions, normalised).

* Qbar_nm comes from the modified forward column recursion of Holmes and Featherstone (2002,
  J. Geodesy 76, 279-299, eqs. 11-13 with the u^m factor left out): Qbar_mm = prod_k c_k, then
  for n > m

      Qbar_nm = a_nm t Qbar_{n-1,m} - b_nm Qbar_{n-2,m}

  with the a_nm, b_nm of the Cunningham recursion, run for every m at once (arrays over m and the
  points; one Python step per degree). rho^n is folded in (rho Qbar recursions), so no power of
  rho is formed.
* The sum over m is Horner's scheme in z (Holmes and Featherstone's point: the u^m factors that
  underflow in the standard method are applied one at a time), so nothing under- or overflows
  up to degree 1200: the largest |Qbar_nm| is ~1e249 at N = 1200 near the poles (overflow would
  come near degree 2700).
* The acceleration is Pines' non-singular gradient: with U a function of (r, xi, eta, t),
  g = (mu/r^2) [-(1 + U_(n+1)) e + U_e - e (e . U_e)], U_xi = Re sum m z^(m-1) A_m,
  U_eta = -Im sum m z^(m-1) A_m, U_t = Re sum z^m D_m, and dQbar_nm/dt = d_nm Qbar_{n,m+1},
  d_n0 = sqrt(n (n+1) / 2), d_nm = sqrt((n-m)(n+m+1)).

Valid for r >= R (rho <= 1), every latitude including the poles. Units: km, s.
"""

from __future__ import annotations

import functools
import math

import numpy as np

__all__ = ["sh_synthesis"]

#: doubles per work array: bounds the memory at high degree (points per block x (M + 2))
_BLOCK_DOUBLES = 2**21


@functools.lru_cache(maxsize=4)
def _factors(N: int):
    """a_nm, b_nm (recursion), c_m (sectoral seeds, cumulated) and d_nm (t-derivative)."""
    n = np.arange(N + 2, dtype=float)[:, None]
    m = np.arange(N + 3, dtype=float)[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.sqrt((2 * n + 1) * (2 * n - 1) / ((n - m) * (n + m)))
        b = np.sqrt((2 * n + 1) * (n + m - 1) * (n - m - 1) / ((2 * n - 3) * (n + m) * (n - m)))
    a = np.where(n > m, a, 0.0)
    b = np.where(n > m + 1, b, 0.0)
    c = np.ones(N + 3)
    c[1] = math.sqrt(3.0)
    k = np.arange(2, N + 3, dtype=float)
    c[2:] = np.sqrt((2 * k + 1) / (2 * k))
    d = np.sqrt(np.where(n > m, (n - m) * (n + m + 1), 0.0) * np.where(m == 0, 0.5, 1.0))
    return a, b, c, d


def sh_synthesis(x, y, z, mu, radius, C, S, degree: int, order: int):
    """Potential and acceleration of a normalised spherical-harmonic field at many points.

    The same field as :func:`tetherdyn.environment.gravity_field.sh_potential` and
    :func:`tetherdyn.environment.gravity_field.sh_acceleration`, by a recursion that stays finite to
    degree 1200 (module docstring); vectorised over the points (one Python step per degree).

    Parameters
    ----------
    x : array_like
        Body-fixed position along x (km), any shape (broadcast with y and z).
    y : array_like
        Body-fixed position along y (km).
    z : array_like
        Body-fixed position along z (km).
    mu : float
        Gravitational parameter (km^3/s^2).
    radius : float
        Reference radius R (km); the points must lie at r >= R.
    C : numpy.ndarray
        Normalised Cbar_nm (-), shape (>= degree+1, >= order+1); n < 2 entries are ignored.
    S : numpy.ndarray
        Normalised Sbar_nm (-), same shape.
    degree : int
        Highest degree N.
    order : int
        Highest order M (<= N).

    Returns
    -------
    V : numpy.ndarray
        Potential (km^2/s^2), central term -mu/r included.
    g : tuple of numpy.ndarray
        (gx, gy, gz) = -grad V in body axes (km/s^2).

    References
    ----------
    Holmes and Featherstone 2002, J. Geodesy 76, 279-299 (modified forward column method,
    Horner's scheme in u); Pines 1973, AIAA J. 11, 1508-1511 (the non-singular gradient);
    docs/physics.md section 12.
    """
    x, y, z = np.broadcast_arrays(*(np.asarray(v, float) for v in (x, y, z)))
    shape = x.shape
    xs, ys, zs = x.ravel(), y.ravel(), z.ravel()
    N, M = int(degree), min(int(order), int(degree))
    Cn = np.zeros((N + 1, M + 1))
    Sn = np.zeros((N + 1, M + 1))
    Cn[2:, :] = np.asarray(C, float)[2 : N + 1, : M + 1]
    Sn[2:, :] = np.asarray(S, float)[2 : N + 1, : M + 1]
    out = np.empty((4, xs.size))
    block = max(16, _BLOCK_DOUBLES // (M + 2))
    for k in range(0, xs.size, block):
        sl = slice(k, k + block)
        out[:, sl] = _block(xs[sl], ys[sl], zs[sl], float(mu), float(radius), Cn, Sn, N, M)
    return out[0].reshape(shape), tuple(out[j].reshape(shape) for j in (1, 2, 3))


def _block(x, y, z, mu, R, C, S, N, M):
    """(V, gx, gy, gz) for a block of points (module docstring)."""
    r = np.sqrt(x * x + y * y + z * z)
    ir = 1.0 / r
    xi, eta, t = x * ir, y * ir, z * ir
    rho = R * ir
    rt, r2 = rho * t, rho * rho
    a, b, c, d = _factors(N)
    P = x.size
    K = M + 2  # orders carried: m <= M + 1 (the t-derivative needs Qbar_{n, m+1})
    AC = np.zeros((M + 1, P))
    AS = np.zeros((M + 1, P))
    BC = np.zeros((M + 1, P))  # (n + 1)-weighted, for the radial derivative
    BS = np.zeros((M + 1, P))
    DC = np.zeros((M + 1, P))  # t-derivative
    DS = np.zeros((M + 1, P))
    # rho^n Qbar_{n, m} for n - 2, n - 1 (rows m = 0..K-1)
    q2 = np.zeros((K, P))
    q1 = np.zeros((K, P))
    q1[0] = 1.0  # n = 0: Qbar_00 = 1 (rho^0)
    sect = np.ones(P)  # rho^m Qbar_mm
    for n in range(1, N + 1):
        q = np.zeros((K, P))
        j = min(n - 1, K)  # three-term rows m < n - 1
        if j > 0:
            q[:j] = a[n, :j, None] * rt * q1[:j] - b[n, :j, None] * r2 * q2[:j]
        if n - 1 < K:
            q[n - 1] = a[n, n - 1] * rt * q1[n - 1]
        if n < K:
            sect = c[n] * rho * sect
            q[n] = sect
        if n >= 2:
            mt = min(n, M)
            cn, sn = C[n, : mt + 1, None], S[n, : mt + 1, None]
            w = q[: mt + 1]
            AC[: mt + 1] += cn * w
            AS[: mt + 1] += sn * w
            BC[: mt + 1] += (n + 1) * cn * w
            BS[: mt + 1] += (n + 1) * sn * w
            dq = d[n, : mt + 1, None] * q[1 : mt + 2]
            DC[: mt + 1] += cn * dq
            DS[: mt + 1] += sn * dq
        q2, q1 = q1, q
    zc = xi + 1j * eta
    A = AC - 1j * AS
    B = BC - 1j * BS
    D = DC - 1j * DS
    hA = np.zeros(P, complex)
    hB = np.zeros(P, complex)
    hD = np.zeros(P, complex)
    hX = np.zeros(P, complex)
    for m in range(M, -1, -1):
        hA = hA * zc + A[m]
        hB = hB * zc + B[m]
        hD = hD * zc + D[m]
        if m >= 1:
            hX = hX * zc + m * A[m]
    U, U1, Ut = hA.real, hB.real, hD.real
    Ux, Uy = hX.real, -hX.imag
    k = mu * ir * ir
    dot = xi * Ux + eta * Uy + t * Ut
    gx = k * (-(1.0 + U1) * xi + Ux - xi * dot)
    gy = k * (-(1.0 + U1) * eta + Uy - eta * dot)
    gz = k * (-(1.0 + U1) * t + Ut - t * dot)
    return np.stack([-(mu * ir) * (1.0 + U), gx, gy, gz])
