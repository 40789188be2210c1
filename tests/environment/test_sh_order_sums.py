"""The whole field's acceleration summed over degree at each order (the DOP853 path's form).

Truths: eq. 3.33 term by term (gravity_field.sh_acceleration, the same recursion's functions
combined differently), Holmes and Featherstone's synthesis (sh_synthesis, a different
recursion), the central field when every coefficient vanishes, the coefficient map linear in
(C, S), and heyoka's compiled expression equal to the NumPy evaluation.
"""

from __future__ import annotations

import numpy as np
import pytest

from tetherdyn.environment.gravity_field import coefficient_pairs, grgm1200a, sh_acceleration
from tetherdyn.environment.sh_order_sums import (
    order_sum_coefficients,
    order_sum_terms,
    sh_acceleration_by_order,
)
from tetherdyn.environment.sh_synthesis import sh_synthesis


def _points(seed: int, n: int = 60) -> np.ndarray:
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(3, n))
    p *= rng.uniform(1738.0, 2600.0, n) / np.linalg.norm(p, axis=0)
    p[:, 0], p[:, 1], p[:, 2] = [0.0, 0.0, 1800.0], [1e-9, 0.0, -1900.0], [1838.0, 0.0, 0.0]
    return p


@pytest.mark.parametrize(
    ("N", "M"), [(2, 0), (2, 2), (3, 1), (7, 0), (10, 10), (20, 13), (50, 50), (100, 100)]
)
def test_equals_eq_3_33_term_by_term_and_holmes_featherstone(N, M):
    f = grgm1200a(N, M)
    C, S = 1e6 * f.C, 1e6 * f.S  # the harmonics dominate: compare them, not the central term
    p = _points(N + M)
    G = order_sum_coefficients(C, S, N, M)
    g = np.array(sh_acceleration_by_order(*p, f.mu_km3_s2, f.radius_km, G, N, M))
    g_ref = np.array(sh_acceleration(*p, f.mu_km3_s2, f.radius_km, C, S, N, M))
    _, g_hf = sh_synthesis(*p, f.mu_km3_s2, f.radius_km, C, S, N, M)
    scale = np.linalg.norm(g_ref, axis=0)
    # measured: <= 6e-15 against eq. 3.33 (degree 100); Holmes-Featherstone is a third recursion
    assert np.max(np.abs(g - g_ref) / scale) < 2e-14
    assert np.max(np.abs(g - np.array(g_hf)) / scale) < 3e-14


def test_the_real_field_to_1e_14_of_the_total():
    f = grgm1200a(50, 50)
    p = _points(7, 200)
    p *= 1838.0 / np.linalg.norm(p, axis=0)  # the 100 km orbit
    G = order_sum_coefficients(f.C, f.S, 50, 50)
    g = np.array(sh_acceleration_by_order(*p, f.mu_km3_s2, f.radius_km, G, 50, 50))
    g0 = -f.mu_km3_s2 * p / 1838.0**3
    g_ref = np.array(sh_acceleration(*p, f.mu_km3_s2, f.radius_km, f.C, f.S, 50, 50))
    _, g_hf = sh_synthesis(*p, f.mu_km3_s2, f.radius_km, f.C, f.S, 50, 50)
    total = np.linalg.norm(g_ref, axis=0)
    assert np.max(np.linalg.norm(g - g_ref, axis=0) / total) < 1e-14
    assert np.max(np.linalg.norm(g - np.array(g_hf), axis=0) / total) < 1e-14
    # and the harmonics themselves (~1e-3 of the total at 100 km) to the central term's rounding
    harm = np.linalg.norm(g_ref - g0, axis=0)
    assert np.max(np.linalg.norm(g - g_ref, axis=0) / harm) < 1e-12


def test_no_coefficients_is_the_central_field():
    p = _points(3)
    G = order_sum_coefficients(np.zeros((21, 21)), np.zeros((21, 21)), 20, 20)
    assert np.all(G == 0.0)
    g = np.array(sh_acceleration_by_order(*p, 4900.0, 1738.0, G, 20, 20))
    r = np.linalg.norm(p, axis=0)
    np.testing.assert_allclose(g, -4900.0 * p / r**3, rtol=1e-15, atol=0.0)


def test_the_coefficients_are_linear_in_c_and_s_and_count_the_terms():
    N, M = 12, 9
    rng = np.random.default_rng(5)
    C1, S1, C2, S2 = (rng.normal(size=(N + 1, N + 1)) for _ in range(4))
    G = order_sum_coefficients(2.0 * C1 - C2, 2.0 * S1 - S2, N, M)
    ref = 2.0 * order_sum_coefficients(C1, S1, N, M) - order_sum_coefficients(C2, S2, N, M)
    np.testing.assert_allclose(G, ref, rtol=1e-13, atol=1e-13)
    terms = order_sum_terms(N, M)
    assert len(terms) == len(G)
    assert {j for j, _, _ in terms} == set(range(3, N + 2))  # degree n + 1 of every pair
    assert max(k for _, k, _ in terms) == M + 1
    # coefficients above the order do not enter
    C3 = C1.copy()
    C3[:, M + 1 :] = 99.0
    np.testing.assert_array_equal(
        order_sum_coefficients(C3, S1, N, M), order_sum_coefficients(C1, S1, N, M)
    )
    n_jk = sum(min(j, M + 1) + 1 for j in range(3, N + 2))  # (j, k) of Vbar_jk, Wbar_jk used
    assert len(coefficient_pairs(N, M)) < len(terms) <= 6 * n_jk


def test_heyoka_compiled_equals_numpy():
    hy = pytest.importorskip("heyoka")
    N = 15
    f = grgm1200a(N, N)
    G = order_sum_coefficients(f.C, f.S, N, N)
    x, y, z = hy.make_vars("x", "y", "z")
    Gp = [hy.par[i] for i in range(len(G))]
    g = sh_acceleration_by_order(
        x, y, z, f.mu_km3_s2, f.radius_km, Gp, N, N, sqrt=hy.sqrt, sum_=hy.sum
    )
    cf = hy.cfunc(list(g), vars=[x, y, z], compact_mode=True)
    p = _points(11, 8)
    out = cf(p, pars=np.repeat(G[:, None], p.shape[1], axis=1))
    ref = np.array(sh_acceleration(*p, f.mu_km3_s2, f.radius_km, f.C, f.S, N, N))
    assert np.max(np.abs(out - ref) / np.linalg.norm(ref, axis=0)) < 1e-15
