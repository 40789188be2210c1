"""Spherical-harmonic synthesis to degree 1200 (Holmes and Featherstone in NumPy).

Truths: the Cunningham recursion of gravity_field (degree <= 100, a different algorithm), closed
forms on the polar axis (only P_n0(1) = sqrt(2n+1) and dP_n1/dtheta(0) enter) and on the equator
(Pbar_nm(0) from exact integer arithmetic), at degree 1200 with GRGM1200A.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from tetherdyn.environment.gravity_field import grgm1200a, sh_acceleration, sh_potential
from tetherdyn.environment.sh_synthesis import sh_synthesis


@pytest.mark.parametrize(("N", "M"), [(10, 10), (50, 50), (50, 20), (100, 100), (30, 0)])
def test_equals_the_cunningham_recursion(N, M):
    f = grgm1200a(N, M)
    C, S = 1e6 * f.C, 1e6 * f.S  # the harmonics dominate: compare them, not the central term
    rng = np.random.default_rng(N + M)
    p = rng.normal(size=(3, 40))
    p *= rng.uniform(1738.0, 2600.0, 40) / np.linalg.norm(p, axis=0)
    p[:, 0], p[:, 1] = [0.0, 0.0, 1800.0], [1e-9, 0.0, -1900.0]  # the poles
    g_ref = np.array(sh_acceleration(*p, f.mu_km3_s2, f.radius_km, C, S, N, M))
    V_ref = sh_potential(*p, f.mu_km3_s2, f.radius_km, C, S, N, M)
    V, g = sh_synthesis(*p, f.mu_km3_s2, f.radius_km, C, S, N, M)
    # measured <= 9e-15 (g) and 5e-13 (V: a sum with cancellation, 30 x 0 with scaled zonals)
    assert np.max(np.abs(np.array(g) - g_ref) / np.linalg.norm(g_ref, axis=0)) < 3e-14
    assert np.max(np.abs(V - V_ref) / np.abs(V_ref)) < 2e-12


def test_degree_1200_on_the_polar_axis_is_the_closed_form():
    f = grgm1200a(1200)
    mu, R = f.mu_km3_s2, f.radius_km
    Cs, Ss = 1e6 * f.C, 1e6 * f.S  # harmonics >> central term: their error is what is seen
    n = np.arange(2, 1201)
    for sign, r in ((1.0, R), (-1.0, R), (1.0, 1740.0)):  # at r = R every degree counts
        V, g = sh_synthesis(0.0, 0.0, sign * r, mu, R, Cs, Ss, 1200, 1200)
        rho = (R / r) ** n
        p0 = np.sqrt(2 * n + 1) * sign**n  # Pbar_n0(+-1)
        q1 = np.sqrt((2 * n + 1) * n * (n + 1) / 2.0) * sign ** (n + 1)  # dPbar_n1 / d(u) at u = 0
        C0, C1, S1 = Cs[n, 0], Cs[n, 1], Ss[n, 1]
        # measured: V to 2e-14, g to 9e-12 (1200 recursion steps, then sums of terms ~100x the
        # result: the closed-form sums carry ~1e-12 themselves)
        assert V == pytest.approx(-mu / r * (1 + np.sum(rho * p0 * C0)), rel=1e-13)
        gz = -sign * mu / r**2 * (1 + np.sum((n + 1) * rho * p0 * C0))
        assert g[2] == pytest.approx(gz, rel=5e-11)
        k = mu / r**2
        assert g[0] == pytest.approx(k * np.sum(rho * q1 * C1), rel=5e-11)
        assert g[1] == pytest.approx(k * np.sum(rho * q1 * S1), rel=5e-11)
    # a hair off the pole: finite and continuous (no u^m underflow, no 1/cos(latitude))
    V1, g1 = sh_synthesis(0.0, 0.0, R, mu, R, Cs, Ss, 1200, 1200)
    V2, g2 = sh_synthesis(1e-7, 0.0, R, mu, R, Cs, Ss, 1200, 1200)
    assert np.isfinite(V2) and np.all(np.isfinite(g2))
    assert abs(V2 - V1) < 1e-9 * abs(V1)


def _pbar_equator(n: int, m: int) -> float:
    """Pbar_nm(0) exactly: (-1)^((n-m)/2) (n+m-1)!!/(n-m)!! times the 4-pi normalisation."""
    if (n - m) % 2:
        return 0.0
    dfact = math.prod(range(n + m - 1, 0, -2)) if n + m > 1 else 1
    dfact2 = math.prod(range(n - m, 0, -2)) if n - m > 0 else 1
    sq = Fraction((2 - (m == 0)) * (2 * n + 1) * math.factorial(n - m), math.factorial(n + m))
    sq *= Fraction(dfact, dfact2) ** 2
    return (-1) ** ((n - m) // 2) * math.sqrt(sq)


@pytest.mark.parametrize("n", [1199, 1200])
def test_a_degree_1200_band_on_the_equator_is_the_exact_legendre_sum(n):
    f = grgm1200a(1200)
    C = np.zeros_like(f.C)
    S = np.zeros_like(f.S)
    C[n], S[n] = 1e9 * f.C[n], 1e9 * f.S[n]  # this band only, >> the central term
    lam = np.radians([0.0, 17.3, 123.4, 271.0])
    R = f.radius_km
    V, g = sh_synthesis(R * np.cos(lam), R * np.sin(lam), 0.0, f.mu_km3_s2, R, C, S, 1200, 1200)
    pbar = np.array([_pbar_equator(n, m) for m in range(n + 1)])
    m = np.arange(n + 1)
    U = np.array(
        [
            np.sum(pbar * (C[n, : n + 1] * np.cos(m * x) + S[n, : n + 1] * np.sin(m * x)))
            for x in lam
        ]
    )
    exact = -f.mu_km3_s2 / R * (1 + U)
    assert np.max(np.abs(V - exact)) < 1e-12 * np.max(np.abs(exact + f.mu_km3_s2 / R))
    assert np.all(np.isfinite(g))
