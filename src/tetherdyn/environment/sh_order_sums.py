"""The whole field's acceleration as sums over degree at each order (the compiled form).

The same field as :func:`tetherdyn.environment.gravity_field.sh_acceleration` (Cunningham's
normalised solid harmonics, eq. 3.33 of Montenbruck & Gill), in fewer operations. At a fixed
order k the recursion in degree is the same for V and W, so

    Vbar_jk = Vbar_kk p_jk,   Wbar_jk = Wbar_kk p_jk,
    p_kk = 1,  p_{k+1,k} = a_{k+1,k} z0,  p_jk = a_jk z0 p_{j-1,k} - b_jk rho p_{j-2,k}

(one real recursion per (j, k) instead of two; p_jk is the Legendre function divided by its
sectoral factor, bounded like Holmes and Featherstone's). Every term of eq. 3.33 is a
coefficient times Vbar or Wbar of degree n + 1 and order m - 1, m or m + 1, so the acceleration
is

    g = g0 + mu/R^2 sum_k [Vbar_kk (sum_j G^xV_jk p_jk, ...) + Wbar_kk (sum_j G^xW_jk p_jk, ...)]

with six coefficient sets G_jk (x, y, z against Vbar_kk and Wbar_kk), each a linear combination
of Cbar_nm, Sbar_nm with the normalisation factors of eq. 3.33, computed once in NumPy
(:func:`order_sum_coefficients`). Per (j, k): five operations of recursion and six
multiply-adds, against about 38 for the two recursions and eq. 3.33 term by term: measured at
50x50 in the compiled full model with the tether, the field's evaluation about twice as fast, a
simulated day 1.5x cheaper and the cold compile 2.7x faster (the DOP853 path uses it; Taylor
keeps eq. 3.33; docs/decisions.md, "GRAIL's Moon and a fast real field"). Any backend, like
:mod:`tetherdyn.environment.gravity_field` (NumPy or heyoka expressions, the coefficients
numbers or ``heyoka.par``). Units: km, s.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence

import numpy as np

from .gravity_field import acceleration_factors, coefficient_pairs, recursion_factors

__all__ = ["SLOTS", "order_sum_coefficients", "order_sum_terms", "sh_acceleration_by_order"]

#: the six coefficient sets: component (x, y, z) against Vbar_kk or Wbar_kk
SLOTS = ("xV", "xW", "yV", "yW", "zV", "zW")


def _contributions(n: int, m: int):
    """(j, k, slot, factor on C, factor on S) of pair (n, m) in eq. 3.33."""
    fp, fm, fz = acceleration_factors(n, m)
    j = n + 1
    if m == 0:
        return [(j, 1, 0, -fp, 0.0), (j, 1, 3, -fp, 0.0), (j, 0, 4, -fz, 0.0)]
    out = [
        (j, m - 1, 0, 0.5 * fm, 0.0),
        (j, m - 1, 2, 0.0, 0.5 * fm),
        (j, m + 1, 0, -0.5 * fp, 0.0),
        (j, m + 1, 1, 0.0, -0.5 * fp),
        (j, m + 1, 2, 0.0, 0.5 * fp),
        (j, m + 1, 3, -0.5 * fp, 0.0),
        (j, m, 4, -fz, 0.0),
        (j, m, 5, 0.0, -fz),
    ]
    if m > 1:  # Wbar_{n+1,0} = 0: no W terms at order 0
        out += [(j, m - 1, 1, 0.0, 0.5 * fm), (j, m - 1, 3, -0.5 * fm, 0.0)]
    return out


@functools.cache
def _assembly(degree: int, order: int):
    """The terms (j, k, slot) and the sparse map from (C, S) to their coefficients."""
    rows: dict[tuple[int, int, int], list[tuple[int, int, float, float]]] = {}
    for n, m in coefficient_pairs(degree, order):
        for j, k, slot, fc, fs in _contributions(n, m):
            rows.setdefault((j, k, slot), []).append((n, m, fc, fs))
    terms = tuple(sorted(rows))
    return terms, tuple(tuple(rows[t]) for t in terms)


def order_sum_terms(degree: int, order: int) -> tuple[tuple[int, int, int], ...]:
    """The (j, k, slot) of every coefficient G of a field of degree N and order M.

    Parameters
    ----------
    degree : int
        Highest degree N.
    order : int
        Highest order M.

    Returns
    -------
    tuple
        Sorted (j, k, slot): degree j in 3..N+1, order k in 0..M+1, slot an index into
        :data:`SLOTS`; only the structurally non-zero ones.

    References
    ----------
    Module docstring; Montenbruck and Gill, Satellite Orbits (2000), eq. 3.33.
    """
    return _assembly(degree, order)[0]


def order_sum_coefficients(C, S, degree: int, order: int) -> np.ndarray:
    """The coefficients G of :func:`order_sum_terms` from Cbar_nm, Sbar_nm (NumPy).

    Parameters
    ----------
    C : numpy.ndarray
        Normalised Cbar_nm (-), indexed ``C[n, m]``.
    S : numpy.ndarray
        Normalised Sbar_nm (-), indexed ``S[n, m]``.
    degree : int
        Highest degree N.
    order : int
        Highest order M.

    Returns
    -------
    numpy.ndarray
        G (-), one per term of :func:`order_sum_terms`, in its order.

    References
    ----------
    Module docstring (eq. 3.33 of Montenbruck and Gill regrouped by the order of Vbar, Wbar).
    """
    C, S = np.asarray(C, float), np.asarray(S, float)
    return np.array(
        [
            sum(fc * C[n, m] + fs * S[n, m] for n, m, fc, fs in row)
            for row in _assembly(degree, order)[1]
        ]
    )


def _total(terms: list, sum_: Callable | None):
    if len(terms) == 1 or sum_ is None:
        out = terms[0]
        for t in terms[1:]:
            out = out + t
        return out
    return sum_(terms)


def sh_acceleration_by_order(
    x,
    y,
    z,
    mu,
    radius,
    G: Sequence,
    degree: int,
    order: int,
    sqrt: Callable = np.sqrt,
    sum_: Callable | None = None,
):
    """Acceleration of the field in the body-fixed frame from the coefficients G.

    Parameters
    ----------
    x : float, numpy.ndarray or heyoka.expression
        Body-fixed position along x (km).
    y : float, numpy.ndarray or heyoka.expression
        Body-fixed position along y (km).
    z : float, numpy.ndarray or heyoka.expression
        Body-fixed position along z (km).
    mu : float
        Gravitational parameter (km^3/s^2).
    radius : float
        Reference radius R (km).
    G : Sequence
        :func:`order_sum_coefficients` (numbers or heyoka parameters), in the order of
        :func:`order_sum_terms`.
    degree : int
        Highest degree N.
    order : int
        Highest order M.
    sqrt : Callable
        Square root of the backend.
    sum_ : Callable | None
        Sum of a list of terms (e.g. ``heyoka.sum``); None: left-to-right additions.

    Returns
    -------
    tuple
        (gx, gy, gz) in body axes (km/s^2), the central term -mu r/r^3 included.

    References
    ----------
    Module docstring; Montenbruck and Gill, Satellite Orbits (2000), eqs. 3.30-3.33.
    """
    r2 = x * x + y * y + z * z
    r = sqrt(r2)
    inv_r = 1.0 / r
    inv_r3 = inv_r * inv_r * inv_r
    g0 = (-mu * x * inv_r3, -mu * y * inv_r3, -mu * z * inv_r3)
    terms = order_sum_terms(degree, order)
    if not terms:
        return g0
    inv_r2 = 1.0 / r2
    rho = radius * radius * inv_r2
    x0, y0, z0 = radius * x * inv_r2, radius * y * inv_r2, radius * z * inv_r2
    kmax = max(k for _, k, _ in terms)
    jmax = max(j for j, _, _ in terms)
    # sectoral Vbar_kk, Wbar_kk (Wbar_00 = 0: None, no expression built)
    Vs, Ws = [radius * inv_r], [None]
    for k in range(1, kmax + 1):
        c = recursion_factors(k, k)[0]
        vp, wp = Vs[-1], Ws[-1]
        Vs.append(c * (x0 * vp - y0 * wp) if wp is not None else c * (x0 * vp))
        Ws.append(c * (x0 * wp + y0 * vp) if wp is not None else c * (y0 * vp))
    sums: dict[tuple[int, int], list] = {}
    by_k: dict[int, list[tuple[int, int, int]]] = {}
    for i, (j, k, slot) in enumerate(terms):
        by_k.setdefault(k, []).append((i, j, slot))
    for k, rows in by_k.items():
        p = {k: None}  # p_kk = 1 (None: no product)
        for j in range(k + 1, jmax + 1):
            a, b = recursion_factors(j, k)[1:]
            if j == k + 1:
                p[j] = a * z0
            elif j == k + 2:
                p[j] = a * z0 * p[j - 1] - b * rho
            else:
                p[j] = a * z0 * p[j - 1] - b * rho * p[j - 2]
        for i, j, slot in rows:
            sums.setdefault((k, slot), []).append(G[i] if p[j] is None else G[i] * p[j])
    comp: list[list] = [[], [], []]
    for (k, slot), ts in sums.items():
        s = _total(ts, sum_)
        sect = Vs[k] if slot % 2 == 0 else Ws[k]
        if sect is not None:
            comp[slot // 2].append(sect * s)
    f = mu / (radius * radius)
    return tuple(g0[q] + f * _total(comp[q], sum_) if comp[q] else g0[q] for q in range(3))
