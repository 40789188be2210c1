"""Design explorer: one self-contained HTML page (Plotly, no server, no network).

Shows the frozen-orbit loci e(i) of both families at a chosen semi-major axis
(:func:`tetherdyn.frozen.loci.eccentricity_curves`) with a tether-length slider:
every (L, family, root) curve is one trace and the slider's steps switch the
visible set (Plotly "update" steps, so the page needs only the embedded plotly.js).
Units: km, deg.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError
from .frozen.families import SecularModel
from .frozen.loci import FAMILY_LABEL, eccentricity_curves

__all__ = ["explorer_figure", "write_explorer"]


def explorer_figure(model: SecularModel | None = None, a_km: float | None = None, lengths_km=None, i_deg=None):
    """Plotly figure: e vs i for both families at fixed a, one slider step per tether length."""
    import plotly.graph_objects as go

    model = SecularModel.moon() if model is None else model
    R = model.radius_km
    a_km = 2 * R if a_km is None else float(a_km)
    if not a_km > R:
        raise InputError(f"a must exceed the radius {R} km")
    lengths_km = np.arange(0.0, 201.0, 10.0) if lengths_km is None else np.asarray(lengths_km, float)
    if lengths_km.size == 0 or np.any(lengths_km < 0) or not np.all(np.isfinite(lengths_km)):
        raise InputError("tether lengths must be finite and >= 0")
    i_deg = np.linspace(0.0, 180.0, 721) if i_deg is None else np.asarray(i_deg, float)
    emax = 1 - R / a_km
    fig = go.Figure()
    colours = {"omega0": "#1f77b4", "omega90": "#d62728"}
    per_step = 0
    for k, L in enumerate(lengths_km):
        n0 = len(fig.data)
        for fam in ("omega0", "omega90"):
            ds = eccentricity_curves(fam, model, a_km, [L], i_deg)
            for r in (0, 1):
                e = ds["e"].values[0, :, r]
                if r == 1 and not np.isfinite(e).any():
                    continue
                fig.add_trace(go.Scatter(
                    x=i_deg, y=[None if not math.isfinite(v) else float(v) for v in e], mode="lines",
                    name=f"{FAMILY_LABEL[fam]}" + (" (2nd root)" if r else ""),
                    line=dict(color=colours[fam], dash="dot" if r else "solid", width=2.5),
                    visible=(k == 0), legendgroup=fam, meta={"length_km": float(L), "family": fam},
                    hovertemplate="i = %{x:.2f}°<br>e = %{y:.4f}<extra>" + f"L = {L:g} km</extra>"))
        per_step = max(per_step, len(fig.data) - n0)
    bounds = []
    k0 = 0
    for k, L in enumerate(lengths_km):
        k1 = k0
        while k1 < len(fig.data) and fig.data[k1].meta["length_km"] == float(L):
            k1 += 1
        bounds.append((k0, k1))
        k0 = k1
    steps = []
    for k, L in enumerate(lengths_km):
        vis = [bounds[k][0] <= j < bounds[k][1] for j in range(len(fig.data))]
        steps.append(dict(method="update", label=f"{L:g}",
                          args=[{"visible": vis}, {"title.text": _title(model, a_km, L)}]))
    fig.update_layout(
        title=dict(text=_title(model, a_km, lengths_km[0])),
        xaxis=dict(title="inclination i [deg]", range=[0, 180]),
        yaxis=dict(title="eccentricity e [-]", range=[0, max(emax, 0.05)]),
        sliders=[dict(active=0, currentvalue=dict(prefix="tether length L [km]: "), pad=dict(t=50), steps=steps)],
        legend=dict(title="family (argument of periapsis)"), template="plotly_white", height=600,
        meta={"a_km": a_km, "radius_km": R, "sigma": model.sigma})
    return fig


def _title(model: SecularModel, a_km: float, L: float) -> str:
    return (f"Frozen orbits at a = {a_km:g} km ({a_km / model.radius_km:.3g} R), L = {L:g} km, σ = {model.sigma:.4g}"
            " — triply averaged J2 + tether + Earth")


def write_explorer(path: str, **kw) -> str:
    """Write the explorer page to ``path`` (plotly.js embedded: opens offline)."""
    from .outputs import require_output_dirs

    require_output_dirs(path)
    fig = explorer_figure(**kw)
    fig.write_html(path, include_plotlyjs=True, full_html=True, div_id="explorer", auto_open=False)
    return path
