"""Covariance matrices of a state: the checks every reader applies, and their square root.

A 6x6 covariance of (position, velocity) is accepted when it is finite, symmetric to
:data:`SYMMETRY_RTOL` of its largest element and positive semi-definite to :data:`PSD_RTOL` of
its largest eigenvalue (:func:`check_covariance`: dispersion files, OPM covariance blocks).
:func:`symmetric_factor` gives a matrix L with L L^T = P for the draws of a Monte Carlo, a
singular P too.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .errors import InputError

__all__ = ["PSD_RTOL", "SYMMETRY_RTOL", "check_covariance", "finite_number", "symmetric_factor"]

#: relative asymmetry |P - P^T| / max|P| and negative eigenvalue / largest one tolerated
SYMMETRY_RTOL = 1e-9
PSD_RTOL = 1e-12


def finite_number(where: str, v: Any) -> float:
    """A TOML or JSON value as a finite float.

    Parameters
    ----------
    where : str
        The key, for the message.
    v : Any
        The value.

    Returns
    -------
    float
        The number.

    Raises
    ------
    InputError
        Not a number (a bool neither), or not finite.
    """
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"{where} must be a number, got {str(v)[:40]}")
    x = float(v)
    if not math.isfinite(x):
        raise InputError(f"{where} must be finite, got {v!r}")
    return x


def check_covariance(P: Any, where: str) -> np.ndarray:
    """A 6x6 covariance: finite, symmetric and positive semi-definite.

    Parameters
    ----------
    P : Any
        The matrix (nested lists or an array).
    where : str
        What it is, for the message.

    Returns
    -------
    numpy.ndarray
        The matrix, symmetrised ((P + P^T) / 2), shape (6, 6).

    Raises
    ------
    InputError
        Not 6x6 numbers, not finite, asymmetric beyond :data:`SYMMETRY_RTOL`, or with an
        eigenvalue below -:data:`PSD_RTOL` times the largest.
    """
    if isinstance(P, list):
        if len(P) != 6 or not all(isinstance(row, list) and len(row) == 6 for row in P):
            raise InputError(f"{where} must be a 6x6 list of lists (km, km/s), got {str(P)[:60]}")
        P = [
            [finite_number(f"{where}[{i}][{j}]", x) for j, x in enumerate(row)]
            for i, row in enumerate(P)
        ]
    M = np.asarray(P, dtype=float)
    if M.shape != (6, 6) or not np.all(np.isfinite(M)):
        raise InputError(f"{where} must be a finite 6x6 matrix")
    scale = float(np.max(np.abs(M)))
    if scale == 0.0:
        return M
    asym = float(np.max(np.abs(M - M.T)))
    if asym > SYMMETRY_RTOL * scale:
        i, j = np.unravel_index(int(np.argmax(np.abs(M - M.T))), M.shape)
        raise InputError(
            f"{where} is not symmetric: element [{i}][{j}] = {M[i, j]:.6g} but [{j}][{i}] = "
            f"{M[j, i]:.6g}"
        )
    M = 0.5 * (M + M.T)
    lam = np.linalg.eigvalsh(M)
    if lam[0] < -PSD_RTOL * max(lam[-1], 0.0) or lam[-1] <= 0.0:
        raise InputError(
            f"{where} is not positive semi-definite (smallest eigenvalue {lam[0]:.4g}, largest "
            f"{lam[-1]:.4g})"
        )
    return M


def symmetric_factor(P: np.ndarray) -> np.ndarray:
    """L = V sqrt(max(lambda, 0)) of P = V diag(lambda) V^T, so that L L^T = P.

    Parameters
    ----------
    P : numpy.ndarray
        A symmetric positive semi-definite matrix (n x n), singular ones too.

    Returns
    -------
    numpy.ndarray
        L (n x n), its columns the principal axes times their standard deviations, each with
        its largest component positive (a deterministic sign).
    """
    lam, V = np.linalg.eigh(0.5 * (P + P.T))
    L = V * np.sqrt(np.clip(lam, 0.0, None))
    k = np.argmax(np.abs(V), axis=0)
    L = L * np.sign(V[k, np.arange(len(P))])
    return L
