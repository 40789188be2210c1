"""Statistical tests of samples against a known Gaussian (the Monte Carlo's independent truths).

Textbook multivariate tests (Anderson, An Introduction to Multivariate Statistical Analysis,
3rd ed. 2003): the mean against a known covariance (chi-square with p degrees of freedom,
sec. 5.2) and the covariance against a known one (the likelihood-ratio criterion of sec. 10.8,
with Bartlett's correction, chi-square with p (p + 1) / 2 degrees of freedom).
"""

from __future__ import annotations

import numpy as np
from scipy import stats


def mean_p_value(x: np.ndarray, mu: np.ndarray, cov: np.ndarray) -> float:
    """p-value of H0: the rows of x have mean mu (covariance cov known).

    N (xbar - mu)^T cov^-1 (xbar - mu) ~ chi2(p).
    """
    x = np.asarray(x, float)
    d = x.mean(axis=0) - mu
    q = len(x) * d @ np.linalg.solve(cov, d)
    return float(stats.chi2.sf(q, x.shape[1]))


def covariance_p_value(x: np.ndarray, cov: np.ndarray) -> float:
    """p-value of H0: the rows of x (mean unknown) have covariance ``cov``.

    With n = N - 1, S the sample covariance and p the dimension, the modified likelihood-ratio
    statistic n (tr(cov^-1 S) - ln det(cov^-1 S) - p), times Bartlett's factor
    1 - (2p + 1 - 2 / (p + 1)) / (6 n), is chi2 with p (p + 1) / 2 degrees of freedom.
    """
    x = np.asarray(x, float)
    N, p = x.shape
    n = N - 1
    S = np.cov(x, rowvar=False)
    # whiten with the known covariance's Cholesky factor (well conditioned for km and km/s)
    Lc = np.linalg.cholesky(cov)
    W = np.linalg.solve(Lc, np.linalg.solve(Lc, S).T)  # Lc^-1 S Lc^-T
    lam = np.linalg.eigvalsh(0.5 * (W + W.T))
    stat = n * (np.sum(lam) - np.sum(np.log(lam)) - p)
    stat *= 1.0 - (2 * p + 1 - 2.0 / (p + 1)) / (6.0 * n)
    return float(stats.chi2.sf(stat, p * (p + 1) // 2))


def variance_interval(n: int, sigma2: float, alpha: float = 1e-3) -> tuple[float, float]:
    """The two-sided 1 - alpha interval of a sample variance of n normal draws of variance
    sigma2: (n - 1) s^2 / sigma2 ~ chi2(n - 1)."""
    lo = stats.chi2.ppf(alpha / 2, n - 1) / (n - 1)
    hi = stats.chi2.isf(alpha / 2, n - 1) / (n - 1)
    return sigma2 * lo, sigma2 * hi
