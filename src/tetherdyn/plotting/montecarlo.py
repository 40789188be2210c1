"""Figures of a Monte Carlo file (``tetherdyn plot MC.nc``): percentile bands and histograms.

Draws :func:`tetherdyn.workflows.montecarlo_stats.summarise_montecarlo`: the 5-95 % band and
the median of e, omega, i and the periapsis altitude against time (the nominal run dashed), and
histograms of max |<e> - e_design|, max |<omega> - omega_design| (the frozen tolerances marked)
and of the lifetime of the samples that impact, with the share that stays frozen in the title.
"""

from __future__ import annotations

import numpy as np

from . import new_figure, save_figure

__all__ = ["draw_montecarlo", "plot_montecarlo"]

_PANELS = [
    ("e", "eccentricity", "e"),
    ("argp_deg", "argument of periapsis", r"$\omega$ [deg]"),
    ("i_deg", "inclination", "i [deg]"),
    ("periapsis_altitude_km", "periapsis altitude", "altitude [km]"),
]


def _hist(ax, x: np.ndarray, title: str, xlabel: str, tol: float | None = None) -> None:
    x = x[np.isfinite(x)]
    if x.size:
        ax.hist(x, bins=min(40, max(5, int(np.sqrt(x.size)))), color="C0", alpha=0.8)
    else:
        ax.text(0.5, 0.5, "no sample", ha="center", va="center", transform=ax.transAxes)
    if tol is not None:
        ax.axvline(tol, color="C3", ls="--", label=f"frozen tolerance {tol:g}")
        ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("samples")


def draw_montecarlo(summary, name: str = "Monte Carlo"):
    """The statistics figure of a Monte Carlo.

    Parameters
    ----------
    summary : MonteCarloSummary
        From :func:`tetherdyn.workflows.montecarlo_stats.summarise_montecarlo`.
    name : str
        Shown in the title.

    Returns
    -------
    matplotlib.figure.Figure
        Four band panels against time (days) and three histograms.
    """
    s = summary
    fig = new_figure((13, 10))
    grid = fig.add_gridspec(3, 6)
    t = s.t_days
    lo_p, mid_p, hi_p = (f"{p:g}" for p in (5, 50, 95))
    for j, (key, title, ylabel) in enumerate(_PANELS):
        ax = fig.add_subplot(grid[j // 2, 3 * (j % 2) : 3 * (j % 2) + 3])
        lo, mid, hi = s.bands[key]
        ax.fill_between(t, lo, hi, color="C0", alpha=0.3, label=f"{lo_p}-{hi_p} %")
        ax.plot(t, mid, color="C0", lw=1.2, label=f"median ({mid_p} %)")
        ax.plot(t, s.nominal[key], color="k", lw=0.8, ls="--", label="nominal")
        kind = "orbit mean" if s.banded_from[key].startswith("mean_") else "osculating"
        ax.set_title(f"{title} ({kind})", fontsize=10)
        ax.set_ylabel(ylabel)
        ax.set_xlabel("time [days]")
        if j == 0:
            ax.legend(fontsize=8)
    ax = fig.add_subplot(grid[2, 0:2])
    _hist(ax, s.max_de, r"max $|\langle e\rangle - e_{design}|$", "max |de|", s.e_tol)
    ax = fig.add_subplot(grid[2, 2:4])
    _hist(
        ax,
        s.max_dargp_deg,
        r"max $|\langle\omega\rangle - \omega_{design}|$",
        "max |d omega| [deg]",
        s.argp_tol_deg,
    )
    ax = fig.add_subplot(grid[2, 4:6])
    impacts = int(np.isfinite(s.lifetime_days).sum())
    _hist(
        ax,
        s.lifetime_days,
        f"lifetime: {impacts} of {s.n_samples} impact, "
        f"{s.n_samples - impacts} outlive {s.duration_days:g} d",
        "lifetime [days]",
    )
    fig.suptitle(
        f"{name}: {s.n_samples} samples of the {s.model} model over {s.duration_days:g} days; "
        f"{100 * s.frozen_share:.1f} % stay frozen (|<e> - {s.e_design:.4g}| < {s.e_tol:g}, "
        f"|<omega> - {s.argp_design_deg:.4g}| < {s.argp_tol_deg:g} deg; <.>: orbit, then "
        f"perturber-period means)",
        fontsize=10,
    )
    return fig


def plot_montecarlo(summary, out: str, name: str = "Monte Carlo") -> None:
    """Draw :func:`draw_montecarlo` and save it atomically.

    Parameters
    ----------
    summary : MonteCarloSummary
        The statistics.
    out : str
        Image file (.png, .pdf, .svg).
    name : str
        Shown in the title.
    """
    save_figure(draw_montecarlo(summary, name), out)
