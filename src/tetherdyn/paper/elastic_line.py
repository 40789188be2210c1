"""The rigid-rod error of the paper's design: the nominal orbit flown with an elastic line.

Not in the paper, which (like every model before the elastic one) flies a rigid, inextensible
rod. The Fig. 7 design (a = 2 R, e = 0.1, omega = 90 deg, J2 and the circular Earth) with a real
line, 1.5 mm of Dyneema SK78 cut to 40 km (68.9 kg) between the two 500 kg end masses at a
10-minute spin, refined for the line stretched at the spin rate and flown free from the same
osculating start by three models: the elastic bead model (8 beads), the rigid rod of the
stretched line, and the rigid rod of the cut length with the same cable mass. :func:`compute`
runs them (picklable, for the paper's process pool), :func:`write` draws the tension and the
length and saves the data, :func:`resonance_map` draws the first flexible modes against the tidal
forcing 2 (Omega - n) over the end-mass / cable-mass ratio, and :func:`summarize` and
:func:`rows` read the numbers back for the report (docs/physics.md section 13).
"""

from __future__ import annotations

import math
import os

import numpy as np

__all__ = ["nominal_line", "compute", "write", "resonance_map", "summarize", "rows", "MODELS"]

#: the three ways of flying the line, in the order of the report
MODELS = ("elastic", "stretched", "cut")
_LABELS = {
    "elastic": ("elastic line, 8 beads", "tab:red"),
    "stretched": ("rigid rod of the stretched line", "tab:blue"),
    "cut": ("rigid rod of the cut length", "tab:green"),
}
#: the design agreement the stretch is compared with [deg] (full model vs the refined design)
DESIGN_AGREEMENT_DEG = 0.002
BEADS = 8
DAY_S = 86400.0


def nominal_line():
    """1.5 mm of Dyneema SK78 cut to 40 km between two 500 kg end masses, 600 s spin.

    Returns
    -------
    ElasticTether
        The line.
    """
    from ..tether.elastic import Cable, ElasticTether
    from ..tether.materials import material
    from .cases import SPIN_PERIOD_S

    return ElasticTether(
        40.0, 500.0, 500.0, 2 * math.pi / SPIN_PERIOD_S, Cable(material("dyneema-sk78"), 1.5)
    )


def compute(quick: bool = False) -> dict:
    """The three runs of the nominal design and the refined inclinations (module docstring).

    Parameters
    ----------
    quick : bool
        Half a day instead of ten.

    Returns
    -------
    dict
        ``t_s`` and per model (``elastic``, ``stretched``, ``cut``) ``e``, ``argp_deg``,
        ``i_deg``, ``length_km``, ``tension1_n``, ``tension2_n``, ``steps``, ``wall_s``; the
        elastic run's ``segment_tension_max_n`` and ``slack_switches``; the refined ``i_deg``
        of the stretched line and of the cut-length rod, the length to cut of a 40 km stretched
        line, the line's numbers (``stretched_length_km``, ``cable_mass_kg``,
        ``max_tension_n``, ``max_strain``).
    """
    from ..core.state import initial_state, output_grid
    from ..frozen.refine.flyable import flyable_start
    from ..frozen.refine.periodic import refine_frozen
    from ..models.elastic_propagator import ElasticPropagator
    from ..models.full_propagator import FullPropagator
    from ..tether.properties import Tether
    from .cases import FIG7, SPIN_PERIOD_S, paper_system

    system = paper_system()
    line = nominal_line()
    stretched = line.stretched_tether()
    cut = Tether.from_period(40.0, SPIN_PERIOD_S, cable_mass_kg=line.cable_mass_kg)
    a = FIG7["a_over_R"] * system.primary.radius_km
    e, argp = FIG7["e"], FIG7["argp_deg"]
    orbit = refine_frozen(system, stretched, a, e, argp, length_km=stretched.length_km)
    orbit_cut = refine_frozen(system, cut, a, e, argp, length_km=cut.length_km)
    o = flyable_start(orbit, system, stretched).osculating
    rad = math.radians
    elements = (
        o["a_km"],
        o["e"],
        rad(o["i_deg"]),
        rad(o["raan_deg"]),
        rad(o["argp_deg"]),
        rad(o["mean_anomaly_deg"]),
    )
    angles = dict(phi1_rad=rad(o["phi1_deg"]), phi2_rad=rad(o["phi2_deg"]))
    days = 0.5 if quick else 10.0
    grid = output_grid(days * DAY_S, 600.0)
    props = {
        "elastic": (ElasticPropagator(system, line, beads=BEADS), stretched),
        "stretched": (FullPropagator(system, stretched), stretched),
        "cut": (FullPropagator(system, cut), cut),
    }
    out: dict = {"t_s": grid, "days": days, "beads": BEADS}
    for name, (prop, rod) in props.items():
        tr = prop.propagate(initial_state(system, *elements, rod, **angles), grid)
        el = tr.elements()
        T1, T2 = tr.tensions_n()
        out[name] = {
            "e": el["e"],
            "argp_deg": np.degrees(el["argp"]),
            "i_deg": np.degrees(el["i"]),
            "length_km": tr.length_km(),
            "tension1_n": T1,
            "tension2_n": T2,
            "steps": int(tr.stats["nsteps"]),
            "wall_s": float(tr.stats["wall_s"]),
            "termination": tr.termination,
        }
        if tr.line is not None:
            out[name]["segment_tension_max_n"] = tr.line.segment_tension_n().max(axis=1)
            out[name]["slack_switches"] = int(tr.stats["slack_switches"])
    st = line.steady()
    out.update(
        i_refined_stretched_deg=orbit.i_deg,
        i_refined_cut_deg=orbit_cut.i_deg,
        start=o,
        cut_for_40_km=line.cut_length_for(40.0),
        stretched_length_km=stretched.length_km,
        cable_mass_kg=line.cable_mass_kg,
        max_tension_n=st.max_tension_n,
        max_strain=st.max_strain,
        highest_axial_mode_rad_s=line.beads(BEADS).highest_axial_mode_rad_s,
    )
    return out


def write(out_dir: str, data: dict) -> dict:
    """Draw the tension and the length of the three runs and save their data.

    Parameters
    ----------
    out_dir : str
        Output folder.
    data : dict
        :func:`compute`'s result.

    Returns
    -------
    dict
        ``files`` and ``figure_info`` (``elastic_line.png``).
    """
    import xarray as xr

    from ..plotting import new_figure, save_figure
    from .figures import _save, _time, _var

    t_h = data["t_s"] / 3600.0
    fig = new_figure((10, 7.5))
    ax_t, ax_l, ax_i = fig.subplots(3, 1, sharex=True)
    el, rod = data["elastic"], data["stretched"]
    ax_t.plot(
        t_h,
        el["segment_tension_max_n"],
        color="tab:red",
        lw=0.8,
        label="elastic: largest segment tension",
    )
    for name in MODELS:
        label, color = _LABELS[name]
        ax_t.plot(
            t_h, data[name]["tension1_n"], color=color, lw=0.6, ls="--", label=f"{label}: at m1"
        )
    dl_cut = 1e3 * (data["cut"]["length_km"][0] - rod["length_km"][0])
    ax_l.plot(
        t_h,
        1e3 * (el["length_km"] - rod["length_km"]),
        color="tab:red",
        lw=0.8,
        label=f"elastic line minus the stretched rod (the cut rod: {dl_cut:.1f} m)",
    )
    for name in ("stretched", "cut"):
        label, color = _LABELS[name]
        ax_i.plot(
            t_h,
            el["i_deg"] - data[name]["i_deg"],
            color=color,
            lw=0.6,
            label=f"elastic line minus the {label.removeprefix('rigid ')}",
        )
    ax_t.set_ylabel("tension [N]")
    ax_l.set_ylabel("end-to-end length\ndifference [m]")
    ax_i.set_ylabel("osculating i\ndifference [deg]")
    ax_i.set_xlabel("time [h]")
    for ax in (ax_t, ax_l, ax_i):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle(
        "The nominal design with an elastic line (not in the paper): 1.5 mm Dyneema SK78 cut to "
        f"40 km, {data['beads']} beads,\nagainst the rigid rod of the stretched line and of the "
        f"cut length, {data['days']:g} days from the same start (free attitude)",
        fontsize=9,
    )
    png = os.path.join(out_dir, "elastic_line.png")
    info = save_figure(fig, png)
    vars_ = {}
    for name in MODELS:
        d = data[name]
        for key, units, long in (
            ("e", "1", "osculating eccentricity"),
            ("argp_deg", "deg", "osculating argument of periapsis"),
            ("i_deg", "deg", "osculating inclination"),
            ("length_km", "km", "end-to-end length"),
            ("tension1_n", "N", "tension at m1"),
        ):
            vars_[f"{name}_{key}"] = _var("time", d[key], units, f"{long}, {_LABELS[name][0]}")
    vars_["elastic_segment_tension_max_n"] = _var(
        "time", el["segment_tension_max_n"], "N", "largest segment tension, elastic line"
    )
    attrs = {
        "line": "1.5 mm Dyneema SK78 cut to 40 km, 500 + 500 kg, 600 s spin",
        "beads": int(data["beads"]),
        "duration_days": float(data["days"]),
        "i_refined_stretched_deg": float(data["i_refined_stretched_deg"]),
        "i_refined_cut_deg": float(data["i_refined_cut_deg"]),
        "cut_for_40_km_stretched_km": float(data["cut_for_40_km"]),
        "stretched_length_km": float(data["stretched_length_km"]),
        "cable_mass_kg": float(data["cable_mass_kg"]),
        "max_tension_n": float(data["max_tension_n"]),
        "max_strain": float(data["max_strain"]),
        "highest_axial_mode_rad_s": float(data["highest_axial_mode_rad_s"]),
        "elastic_slack_switches": int(el["slack_switches"]),
        **{f"{m}_steps": int(data[m]["steps"]) for m in MODELS},
        **{f"{m}_wall_s": float(data[m]["wall_s"]) for m in MODELS},
        **{f"start_{k}": float(v) for k, v in data["start"].items()},
    }
    ds = xr.Dataset(vars_, coords={"time": _time("time", data["t_s"])}, attrs=attrs)
    files = [png, *_save(ds, out_dir, "elastic_line")]
    return {"files": files, "figure_info": {"elastic_line.png": info}}


def resonance_map(out_dir: str, quick: bool = False) -> dict:
    """First flexible modes of the nominal line against the tidal forcing, over M / m_c.

    The continuum modes (:func:`tetherdyn.tether.modes.continuum_modes`) of 1.5 mm Dyneema SK78
    cut to 40 km at a 600 s spin, both end masses M from 1 % to 100 times the cable's mass,
    with n of the orbit a = 2 R; where the line would break the curve is drawn dashed.

    Parameters
    ----------
    out_dir : str
        Output folder.
    quick : bool
        A coarse grid.

    Returns
    -------
    dict
        ``files``, ``figure_info`` (``resonance_map.png``) and the ratios ``crossings`` where a
        first flexible mode meets 2 (Omega - n).
    """
    import xarray as xr

    from ..plotting import new_figure, save_figure
    from ..tether.modes import continuum_modes
    from .cases import FIG7, paper_system
    from .figures import _save, _var

    line = nominal_line()
    W = line.spin_rate_rad_s
    pr = paper_system().primary
    n = math.sqrt(pr.mu_km3_s2 / (FIG7["a_over_R"] * pr.radius_km) ** 3)
    q = np.logspace(-2, 2, 13 if quick else 61)
    rows = {"out_of_plane": [], "in_plane": [], "axial": [], "strain": []}
    for x in q:
        m = x * line.cable_mass_kg
        ln = type(line)(line.cut_length_km, m, m, W, line.cable)
        modes = continuum_modes(ln, count=2, axial_count=1, points=48, check_strength=False)
        rows["out_of_plane"].append(modes.out_of_plane_rad_s[1] / W)
        rows["in_plane"].append(modes.in_plane_rad_s[0] / W)
        rows["axial"].append(modes.axial_rad_s[0] / W)
        rows["strain"].append(ln.steady(check_strength=False).max_strain)
    arr = {k: np.array(v) for k, v in rows.items()}
    broken = arr["strain"] > line.cable.material.breaking_strain
    forcing = 2 * (W - n) / W
    crossings = {}
    for k in ("out_of_plane", "in_plane", "axial"):
        y = arr[k] - forcing
        j = np.nonzero(np.sign(y[:-1]) != np.sign(y[1:]))[0]
        crossings[k] = [
            float(10 ** np.interp(0.0, [y[i], y[i + 1]], np.log10([q[i], q[i + 1]]))) for i in j
        ]
    fig = new_figure((8, 5))
    ax = fig.subplots()
    styles = {
        "out_of_plane": ("first flexible out-of-plane mode", "tab:blue"),
        "in_plane": ("first in-plane mode", "tab:green"),
        "axial": ("first axial mode", "tab:red"),
    }
    for k, (label, color) in styles.items():
        ok = np.where(broken, np.nan, arr[k])
        ax.loglog(q, ok, color=color, lw=1.5, label=label)
        ax.loglog(q, np.where(broken, arr[k], np.nan), color=color, lw=1.0, ls="--")
    for f, name in ((forcing, "2 (Omega - n)"), (2 * n / W, "2n"), (n / W, "n")):
        ax.axhline(f, color="k", lw=0.8, ls=":")
        ax.text(q[0], f * 1.06, name, fontsize=8)
    q_nom = 500.0 / line.cable_mass_kg
    ax.axvline(q_nom, color="gray", lw=0.8)
    ax.text(q_nom * 1.05, 0.012, "nominal (500 kg)", fontsize=8, rotation=90)
    ax.set_xlabel("end mass / cable mass M / m_c")
    ax.set_ylabel("frequency / Omega (spin frame)")
    ax.set_title(
        "Resonance map (not in the paper): 1.5 mm Dyneema SK78, 40 km, 600 s spin, a = 2R "
        "(dashed: the line breaks)",
        fontsize=9,
    )
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="center left")
    png = os.path.join(out_dir, "resonance_map.png")
    info = save_figure(fig, png)
    ds = xr.Dataset(
        {
            **{
                f"{k}_over_spin": _var("ratio", arr[k], "1", f"{styles[k][0]} / Omega")
                for k in styles
            },
            "max_strain": _var("ratio", arr["strain"], "1", "largest steady strain"),
        },
        coords={"ratio": _var("ratio", q, "1", "end mass / cable mass")},
        attrs={
            "forcing_2_omega_minus_n_over_spin": forcing,
            "n_over_spin": n / W,
            **{f"crossing_{k}": ", ".join(f"{c:.4g}" for c in v) for k, v in crossings.items()},
        },
    )
    files = [png, *_save(ds, out_dir, "resonance_map")]
    return {"files": files, "figure_info": {"resonance_map.png": info}, "crossings": crossings}


def summarize(out_dir: str) -> dict | None:
    """The numbers of the report's elastic-line row, read back from ``elastic_line.nc``.

    Parameters
    ----------
    out_dir : str
        The folder :func:`write` wrote.

    Returns
    -------
    dict or None
        Mean e, omega, i of each model over the run and their differences (elastic minus rigid),
        the length and tension ranges, the refined inclinations and the resonance crossings;
        None when the file is absent.
    """
    import xarray as xr

    path = os.path.join(out_dir, "elastic_line.nc")
    if not os.path.exists(path):
        return None
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    s: dict = {k: ds.attrs[k] for k in ds.attrs if not k.startswith("start_")}
    for m in MODELS:
        s[m] = {
            "e_mean": float(ds[f"{m}_e"].mean()),
            "argp_mean_deg": float(ds[f"{m}_argp_deg"].mean()),
            "i_mean_deg": float(ds[f"{m}_i_deg"].mean()),
            "length_min_km": float(ds[f"{m}_length_km"].min()),
            "length_max_km": float(ds[f"{m}_length_km"].max()),
            "tension_min_n": float(ds[f"{m}_tension1_n"].min()),
            "tension_max_n": float(ds[f"{m}_tension1_n"].max()),
        }
    for m in ("stretched", "cut"):
        s[f"elastic_minus_{m}"] = {
            k: s["elastic"][k] - s[m][k] for k in ("e_mean", "argp_mean_deg", "i_mean_deg")
        }
    s["segment_tension_max_n"] = float(ds["elastic_segment_tension_max_n"].max())
    rm = os.path.join(out_dir, "resonance_map.nc")
    if os.path.exists(rm):
        with xr.open_dataset(rm) as r:
            s["crossings"] = {
                k: r.attrs.get(f"crossing_{k}", "") for k in ("out_of_plane", "in_plane", "axial")
            }
    return s


def rows(s: dict) -> list[tuple[str, str, str, str]]:
    """The report's row on the rigid-rod error, with its verdict.

    Parameters
    ----------
    s : dict
        :func:`summarize`'s numbers.

    Returns
    -------
    list of tuple
        (where, the paper says, tetherdyn finds, verdict).
    """
    ds, dc = s["elastic_minus_stretched"], s["elastic_minus_cut"]
    di = s["i_refined_stretched_deg"] - s["i_refined_cut_deg"]
    worst = abs(ds["i_mean_deg"])
    finding = (
        f"the Fig. 7 design with 1.5 mm Dyneema SK78 cut to 40 km ({s['cable_mass_kg']:.1f} kg, "
        f"stretched to {s['stretched_length_km']:.4f} km, {s['max_tension_n']:.0f} N, strain "
        f"{100 * s['max_strain']:.2f} %), {s['duration_days']:g} days, {s['beads']} beads: mean "
        f"i, e, omega of the elastic line minus the rigid rod of the stretched line "
        f"{ds['i_mean_deg']:+.2e} deg, {ds['e_mean']:+.1e}, {ds['argp_mean_deg']:+.2e} deg; "
        f"minus the rod of the cut length {dc['i_mean_deg']:+.2e} deg, {dc['e_mean']:+.1e}, "
        f"{dc['argp_mean_deg']:+.2e} deg; the refined i moves by {di:+.4f} deg with the stretch "
        f"(length to cut for 40.000 km stretched: {s['cut_for_40_km_stretched_km']:.4f} km); "
        f"slack {s['elastic_slack_switches']} times"
    )
    if worst < DESIGN_AGREEMENT_DEG and abs(di) > DESIGN_AGREEMENT_DEG:
        verdict = (
            f"reproduced with the stretched length: the rigid rod of the line stretched at the "
            f"spin rate stands for the elastic line to {abs(ds['i_mean_deg']):.1e} deg, below "
            f"the {DESIGN_AGREEMENT_DEG:g} deg to which our designs agree; the rod of the cut "
            f"length differs by {abs(di):.3f} deg in the design, so a design must use the "
            "stretched length (`frozen refine --material ... --diameter-mm ...`)"
        )
    else:
        verdict = (
            f"differs: the elastic line departs from the stretched rigid rod by "
            f"{abs(ds['i_mean_deg']):.2e} deg in mean i (the design agreement is "
            f"{DESIGN_AGREEMENT_DEG:g} deg)"
        )
    return [
        (
            "Fig. 7, an elastic line (not in the paper)",
            "the tether is a rigid, inextensible rod (the paper's model, and every tetherdyn "
            "model but the elastic one)",
            finding,
            verdict,
        )
    ]
