"""Gravity fields: zonal harmonics of any degree and the perturber's tide.

The functions are written once for two backends: NumPy arrays (``sqrt=np.sqrt``)
and heyoka expressions (``sqrt=heyoka.sqrt``), so the compiled full model and the
NumPy reference share the same formulas (heyoka.py's separation of model
expressions from integrators). Units: km, s.

Zonal potential per unit mass (PHYSICS.md 2), with zeta = z/r:

    V(x) = -mu/r + sum_{n>=2} mu J_n R^n r^-(n+1) P_n(zeta)

Legendre recursion  n P_n = (2n-1) zeta P_{n-1} - (n-1) P_{n-2}  and
P'_n = zeta P'_{n-1} + n P_{n-1} (non-singular at the poles). The acceleration
g = -grad V uses grad r = x/r and grad zeta = (e_z - zeta x/r)/r.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

__all__ = [
    "legendre_polynomials",
    "zonal_potential",
    "zonal_acceleration",
    "tidal_potential",
    "tidal_acceleration",
]


def legendre_polynomials(zeta, nmax: int):
    """Lists [P_0..P_nmax] and [P'_0..P'_nmax] at zeta by the three-term recursion."""
    P = [1.0 + 0.0 * zeta, zeta]
    dP = [0.0 * zeta, 1.0 + 0.0 * zeta]
    for n in range(2, nmax + 1):
        P.append(((2 * n - 1) * zeta * P[n - 1] - (n - 1) * P[n - 2]) / n)
        dP.append(zeta * dP[n - 1] + n * P[n - 1])
    return P[: nmax + 1], dP[: nmax + 1]


def zonal_potential(x, y, z, mu, radius, zonal: Sequence, sqrt: Callable = np.sqrt):
    """V(x, y, z) [km^2/s^2] of a zonal field with coefficients ``zonal = (J2, J3, ...)``."""
    r2 = x * x + y * y + z * z
    r = sqrt(r2)
    inv_r = 1.0 / r
    V = -mu * inv_r
    if len(zonal) == 0:
        return V
    zeta = z * inv_r
    P, _ = legendre_polynomials(zeta, len(zonal) + 1)
    q = radius * inv_r  # R/r
    qn = q
    for k, Jn in enumerate(zonal):
        n = k + 2
        qn = qn * q
        V = V + mu * inv_r * Jn * qn * P[n]
    return V


def zonal_acceleration(x, y, z, mu, radius, zonal: Sequence, sqrt: Callable = np.sqrt):
    """g = -grad V of :func:`zonal_potential`; returns (gx, gy, gz) [km/s^2]."""
    r2 = x * x + y * y + z * z
    r = sqrt(r2)
    inv_r = 1.0 / r
    inv_r3 = inv_r * inv_r * inv_r
    gx, gy, gz = -mu * x * inv_r3, -mu * y * inv_r3, -mu * z * inv_r3
    if len(zonal) == 0:
        return gx, gy, gz
    zeta = z * inv_r
    P, dP = legendre_polynomials(zeta, len(zonal) + 1)
    q = radius * inv_r
    qn = q
    # U_n = mu J_n R^n r^-(n+1) P_n(zeta) = (mu/r) J_n q^n P_n
    # grad U_n = (mu/r^2) J_n q^n [ -(n+1) P_n x/r + P'_n (e_z - zeta x/r) ]
    A = 0.0 * zeta  # coefficient of x/r
    B = 0.0 * zeta  # coefficient of e_z
    for k, Jn in enumerate(zonal):
        n = k + 2
        qn = qn * q
        c = Jn * qn
        A = A + c * (-(n + 1) * P[n] - zeta * dP[n])
        B = B + c * dP[n]
    f = mu * inv_r * inv_r
    # g = -grad V: the zonal part of V is +sum U_n, so subtract grad U_n
    gx = gx - f * A * x * inv_r
    gy = gy - f * A * y * inv_r
    gz = gz - f * (A * z * inv_r + B)
    return gx, gy, gz


def tidal_potential(x, y, z, px, py, pz, mu_p, sqrt: Callable = np.sqrt):
    """Perturber's tidal potential per unit mass at (x, y, z) for a perturber at (px, py, pz).

    V_p = -mu_p (1/|x - rho| - x.rho/|rho|^3) (direct minus indirect term; the
    constant -mu_p/|rho| is dropped).
    """
    dx, dy, dz = x - px, y - py, z - pz
    d = sqrt(dx * dx + dy * dy + dz * dz)
    rp2 = px * px + py * py + pz * pz
    rp3 = rp2 * sqrt(rp2)
    return -mu_p * (1.0 / d - (x * px + y * py + z * pz) / rp3)


def tidal_acceleration(x, y, z, px, py, pz, mu_p, sqrt: Callable = np.sqrt):
    """Perturber's tidal acceleration: -mu_p [(x - rho)/|x - rho|^3 + rho/|rho|^3]."""
    dx, dy, dz = x - px, y - py, z - pz
    d2 = dx * dx + dy * dy + dz * dz
    d3 = d2 * sqrt(d2)
    rp2 = px * px + py * py + pz * pz
    rp3 = rp2 * sqrt(rp2)
    return (
        -mu_p * (dx / d3 + px / rp3),
        -mu_p * (dy / d3 + py / rp3),
        -mu_p * (dz / d3 + pz / rp3),
    )
