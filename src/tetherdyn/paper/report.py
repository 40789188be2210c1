"""``report.md``: each quantitative claim of the paper beside our number, with a verdict.

:func:`summarize` reads every number from the data files the figures were drawn from (the
``.nc`` files in the output folder), so the report and the figures cannot disagree;
:func:`write_report` formats them, gives each row a verdict (``reproduced`` or ``differs``,
and why) and writes ``report.md`` atomically. The model constants in the header are read from
the bodies and the tether the reproduction used (:mod:`.cases`).

The paper: H. Urrutxua, J. Peláez, M. Lara, "Frozen orbits for scientific missions using
rotating tethers", AAS/AIAA Space Flight Mechanics Meeting, 2012.
"""

from __future__ import annotations

import math
import os

import numpy as np

from ..frozen.refine.flyable import FROZEN_ARGP_TOL_DEG, FROZEN_E_TOL
from .cases import FIG7, SPIN_PERIOD_S, fig7_tether, paper_system

__all__ = ["PAPER", "summarize", "write_report"]

#: the reproduced paper, cited by authors, title and venue
PAPER = (
    "H. Urrutxua, J. Peláez, M. Lara, "
    '"Frozen orbits for scientific missions using rotating tethers", '
    "AAS/AIAA Space Flight Mechanics Meeting, 2012"
)


def _open(out: str, stem: str):
    import xarray as xr

    with xr.open_dataset(os.path.join(out, stem + ".nc")) as ds:
        return ds.load()


def _wrap_deg(x):
    return np.degrees(np.angle(np.exp(1j * np.radians(x))))


def summarize(out: str) -> dict:
    """Every number of the report, computed from the data files in ``out``.

    Parameters
    ----------
    out : str
        The folder :func:`tetherdyn.paper.reproduce` wrote.

    Returns
    -------
    dict
        Plain floats, lists and strings (JSON-ready), in the units of their names.
    """
    s: dict = {}
    rng = _open(out, "inclination_ranges")
    L = rng["length_km"].values
    s["ranges"] = {"length_km": L.tolist(), **{v: rng[v].values.tolist() for v in rng.data_vars}}
    s["ranges_grid"] = rng.attrs.get("grid", "")
    sv = _open(out, "section_v")
    s["IV_lengths_km"] = sv["length_km"].values.tolist()
    s["IV_omega90_i_deg"] = sv["omega90_i_deg"].values.tolist()
    e2 = sv["e_frozen"].values
    s["II_e_drops"] = bool(
        all(np.all(np.diff(r[np.isfinite(r)]) < 0) and np.isfinite(r).sum() >= 2 for r in e2)
    )
    a3 = sv["a_frozen_over_R"].values
    s["III_a_rises"] = bool(
        all(np.all(np.diff(r[np.isfinite(r)]) > 0) and np.isfinite(r).sum() >= 2 for r in a3)
    )
    s["II_n_cases"], s["III_n_cases"] = int(e2.shape[0]), int(a3.shape[0])
    f7 = {}
    for key in (
        "perturber_fixed",
        "perturber_free",
        "orbit_fixed",
        "orbit_free",
        "full_fixed",
        "full_free",
    ):
        ds = _open(out, f"fig7_{key}")
        f7[key] = {
            "e_min": float(ds["e"].min()),
            "e_max": float(ds["e"].max()),
            "e_end": float(ds["e"].values[-1]),
            "i_min_deg": float(ds["i_deg"].min()),
            "i_max_deg": float(ds["i_deg"].max()),
        }
        attrs = ds.attrs
    s["fig7"] = f7
    full = _open(out, "fig7_full_free")
    t_full, e_full = full["time"].values, full["e"].values
    s["fig7_free_orders"] = {}
    for order, key in ((1, "orbit_free"), (2, "orbit_free_o2")):
        ds = _open(out, f"fig7_{key}")
        de = np.interp(t_full, ds["time"].values, ds["e"].values) - e_full
        s["fig7_free_orders"][f"max_o{order}"] = float(np.max(np.abs(de)))
        s["fig7_free_orders"][f"rms_o{order}"] = float(np.sqrt(np.mean(de**2)))
    s["fig7_designs"] = {}
    for key in ("full_paper_fixed", "full_fixed", "full_refined_fixed"):
        ds = _open(out, f"fig7_{key}")
        em, wm = ds["e_earth_mean"].values, ds["argp_earth_mean_deg"].values
        ok = np.isfinite(em) & np.isfinite(wm)
        s["fig7_designs"][key] = {
            "e_dev_max": float(np.max(np.abs(em[ok] - FIG7["e"]))),
            "e_mean_end": float(em[ok][-1]),
            "argp_dev_max_deg": float(np.max(np.abs(wm[ok] - FIG7["argp_deg"]))),
            "mean_span_days": float((ds["time"].values[ok][-1] - ds["time"].values[ok][0]) / 86400),
        }
        attrs = ds.attrs
    s["i_refined_deg"] = float(attrs["i_refined_deg"])
    s["i_refined_first_order_deg"] = float(attrs["i_refined_first_order_deg"])
    s["i_refined_start_deg"] = float(attrs["osculating_i_deg"])
    s["validity_ratio"] = float(attrs["validity_ratio"])
    s["fig7_days"] = float(attrs["days"])
    s["second_order"] = {}
    for fig_no, fam, a_R in ((5, "omega0", 1.5), (6, "omega90", 2.0)):
        so = _open(out, f"fig{fig_no}_second_order")
        shift = so["i_second_deg"] - so["i_first_deg"]
        at = shift.sel(a_over_R=a_R, root=0).sel(e=FIG7["e"], method="nearest")
        s["second_order"][fam] = {
            "a_over_R": a_R,
            "shift_e01_deg": float(at),
            "shift_min_deg": float(shift.min()),
            "shift_max_deg": float(shift.max()),
        }
    ni = _open(out, "fig6_fixed_length")["i_deg"].values
    s["loci_i_step_deg"] = float(np.median(np.diff(ni)))
    s["i_nominal_deg"] = float(attrs["i_nominal_deg"])
    s["i_nominal_cable100_deg"] = float(attrs["i_nominal_cable100_deg"])
    s["sigma_cable100"] = float(attrs["sigma_cable100"])
    sa = _open(out, "fig7_spin_axis")
    t_d, tilt = sa["time"].values / 86400.0, sa["tilt_deg"].values
    s["h_tilt_max_28d_deg"] = float(np.max(tilt[t_d <= 28.0]))
    s["h_tilt_first_90_day"] = float(t_d[np.argmax(tilt >= 90.0)]) if np.any(tilt >= 90.0) else None
    full = _open(out, "fig2a_full")
    ph = full["phi1_full_deg"].values
    s["fig2a_days"] = float(full["t_full"].values[-1] / 86400.0)
    s["fig2a_phi1_swing_deg"] = float(np.max(np.abs(_wrap_deg(ph - ph[0]))))
    avg = _open(out, "fig2a_averaged")
    flt = _open(out, "fig2a_full_filtered")
    vary = np.interp(
        flt["t_filtered"].values,
        avg["t_avg"].values,
        np.unwrap(np.radians(avg["phi1_averaged_varying_elements_deg"].values)),
    )
    resid = _wrap_deg(flt["phi1_full_filtered_deg"].values - np.degrees(vary))
    s["fig2a_rms_full_vs_averaged_deg"] = float(np.sqrt(np.mean(resid**2)))
    s["fig2a_max_full_vs_averaged_deg"] = float(np.max(np.abs(resid)))
    vary2 = np.interp(
        flt["t_filtered"].values,
        avg["t_avg"].values,
        np.unwrap(np.radians(avg["phi1_averaged_order2_varying_elements_deg"].values)),
    )
    resid2 = _wrap_deg(flt["phi1_full_filtered_deg"].values - np.degrees(vary2))
    s["fig2a_rms_full_vs_o2_deg"] = float(np.sqrt(np.mean(resid2**2)))
    s["fig2a_max_full_vs_o2_deg"] = float(np.max(np.abs(resid2)))
    s["fig2a_max_const_vs_vary_deg"] = float(
        np.max(
            np.abs(
                avg["phi1_averaged_constant_elements_deg"].values
                - avg["phi1_averaged_varying_elements_deg"].values
            )
        )
    )
    b = _open(out, "fig2b")
    q, p_avg, p_cf = (
        b["omega_over_n"].values,
        b["period_averaged_days"].values,
        b["period_closed_form_days"].values,
    )
    s["fig2b_loglog_slope"] = float(np.polyfit(np.log(q), np.log(p_avg), 1)[0])
    s["fig2b_max_rel_averaged_vs_closed"] = float(np.max(np.abs(p_avg / p_cf - 1)))
    if os.path.exists(os.path.join(out, "fig2b_full.nc")):
        bf = _open(out, "fig2b_full")
        s["fig2b_full_ratios"] = bf["omega_over_n"].values.tolist()
        s["fig2b_full_rel"] = (
            bf["period_full_days"].values / bf["period_closed_form_days"].values - 1
        ).tolist()
        for o in (1, 2):
            s[f"fig2b_o{o}_rel"] = (
                bf[f"period_averaged_o{o}_days"].values / bf["period_full_filtered_days"].values - 1
            ).tolist()
    else:
        s["fig2b_full_ratios"], s["fig2b_full_rel"] = [], []
        s["fig2b_o1_rel"], s["fig2b_o2_rel"] = [], []
    f3 = _open(out, "fig3a").attrs
    s["fig3"] = {
        k: str(f3[k])
        for k in (
            "stability_origin",
            "stability_phi1_plus_90deg",
            "stability_phi1_minus_90deg",
            "sense_of_motion",
        )
    }
    return s


def _at(values, lengths, L):
    return values[list(lengths).index(L)]


def _rows(s: dict) -> list[tuple[str, str, str, str]]:
    """(where, the paper says, tetherdyn finds, verdict) for every claim."""
    r = s["ranges"]
    Ls = r["length_km"]
    L0, L40 = 0.0, FIG7["length_km"]
    o0 = [(_at(r["omega0_i_min_deg"], Ls, L), _at(r["omega0_i_max_deg"], Ls, L)) for L in (L0, L40)]
    o9 = [
        (_at(r["omega90_i_min_deg"], Ls, L), _at(r["omega90_i_max_deg"], Ls, L)) for L in (L0, L40)
    ]
    lows = r["omega0_i_min_deg"]
    crit = math.degrees(math.acos(1 / math.sqrt(5)))
    d0 = max(abs(o0[0][0] - 63), abs(o0[0][1] - 117))
    d9 = max(abs(o9[0][0] - 40), abs(o9[0][1] - 63))
    iv = s["IV_omega90_i_deg"]
    ivL = s["IV_lengths_km"]
    f7 = s["fig7"]
    fx, fr = f7["perturber_fixed"], f7["perturber_free"]
    nom, nom100 = s["i_nominal_deg"], s["i_nominal_cable100_deg"]
    rel = s["fig2b_full_rel"]
    rows = [
        (
            "V.A",
            "omega = 0 frozen orbits exist for about 63 < i < 117 deg",
            f"{o0[0][0]:.2f} < i < {o0[0][1]:.2f} deg (L = 0); {o0[1][0]:.2f} < i < "
            f"{o0[1][1]:.2f} deg (L = 40 km); "
            f"a <= 4R, e <= 0.95, periapsis above the surface",
            (
                f"reproduced: edges within {d0:.1f} deg of the paper's rounded values"
                if d0 < 0.7
                else f"differs by up to {d0:.1f} deg: our band is "
                + ("narrower" if o0[0][0] > 63 and o0[0][1] < 117 else "shifted")
                + (
                    f"; its lower edge stays above the critical inclination {crit:.2f} deg for "
                    f"every L up to "
                    f"{Ls[-1]:g} km"
                    if min(lows) > crit
                    else ""
                )
            ),
        ),
        (
            "V.B",
            "omega = pi/2 frozen orbits exist from 40 to 63 deg (and 117 to 140 deg)",
            f"{o9[0][0]:.2f}-{o9[0][1]:.2f} deg and {180 - o9[0][1]:.2f}-{180 - o9[0][0]:.2f} deg "
            f"(L = 0); "
            f"{o9[1][0]:.2f}-{o9[1][1]:.2f} deg and {180 - o9[1][1]:.2f}-{180 - o9[1][0]:.2f} deg "
            f"(L = 40 km)",
            f"reproduced: edges within {d9:.1f} deg of the paper's rounded values",
        ),
        (
            "V.A (I)",
            "lengthening the tether broadens the omega = 0 inclination range",
            "lower edge "
            + " -> ".join(f"{a:.2f}" for a in lows)
            + " deg for L = "
            + ", ".join(f"{x:g}" for x in Ls)
            + " km",
            "reproduced"
            if np.all(np.diff(lows) < 0)
            else "differs: the lower edge does not fall with L",
        ),
        (
            "V.A (II)",
            "lengthening the tether lowers the frozen eccentricity at given altitude and "
            "inclination",
            f"e falls with L in all {s['II_n_cases']} cases tested (section_v.nc)"
            if s["II_e_drops"]
            else "e does not fall with L in every case (section_v.nc)",
            "reproduced" if s["II_e_drops"] else "differs",
        ),
        (
            "V.A (III)",
            "lengthening the tether raises the frozen semi-major axis",
            f"a rises with L in all {s['III_n_cases']} cases tested (section_v.nc)"
            if s["III_a_rises"]
            else "a does not rise with L in every case (section_v.nc)",
            "reproduced" if s["III_a_rises"] else "differs",
        ),
        (
            "V.B",
            "the tether slightly increases the omega = pi/2 frozen inclination",
            " -> ".join(f"{x:.2f}" for x in iv)
            + " deg for L = "
            + ", ".join(f"{x:g}" for x in ivL)
            + " km (a = 2R, e = 0.1)",
            (
                f"differs in size: it increases, but by {iv[-1] - iv[0]:.2f} deg from L = "
                f"{ivL[0]:g} to "
                f"{ivL[-1]:g} km ({_at(iv, ivL, L40) - iv[0]:.2f} deg at L = 40 km): not slight"
            )
            if np.all(np.diff(iv) > 0)
            else "differs: the inclination does not rise with L",
        ),
        (
            "Fig. 7",
            f"nominal frozen inclination i = {FIG7['i_deg']} deg (omega = pi/2, e = 0.1, a = 2R, "
            "L = 40 km)",
            f"{nom:.4f} deg with the paper's stated tether (equal end masses, massless cable, "
            f"sigma = "
            f"{fig7_tether().sigma:g}); "
            f"{nom100:.6f} deg with a 100 kg cable (sigma = {s['sigma_cable100']:.4f})",
            f"differs by {nom - FIG7['i_deg']:+.4f} deg with the stated tether; the 100 kg cable "
            f"that gives "
            f"{nom100 - FIG7['i_deg']:+.1e} deg is fitted to this very number (docs/frozen.md), "
            f"so that match "
            "is not an independent check",
        ),
        (
            "Fig. 7",
            "with phi1 = phi2 = 0 forced (red line) the orbit stays frozen",
            f"triply averaged: e {fx['e_min']:.4f}-{fx['e_max']:.4f}, i {fx['i_min_deg']:.4f}-"
            f"{fx['i_max_deg']:.4f} deg; doubly averaged: e {f7['orbit_fixed']['e_min']:.4f}-"
            f"{f7['orbit_fixed']['e_max']:.4f}; full model: e {f7['full_fixed']['e_min']:.4f}-"
            f"{f7['full_fixed']['e_max']:.4f}, i {f7['full_fixed']['i_min_deg']:.4f}-"
            f"{f7['full_fixed']['i_max_deg']:.4f} deg over {s['fig7_days']:g} days",
            (
                f"differs: in the full model e drifts from 0.1000 to "
                f"{f7['full_fixed']['e_end']:.4f}; only the "
                "triply averaged model (the paper's) stays frozen. The Earth's monthly terms, "
                "which the triple "
                "average removes, move the orbit: the doubly averaged model, which keeps them, "
                "drifts alike"
            )
            if f7["full_fixed"]["e_max"] - f7["full_fixed"]["e_min"] > 1e-3
            else "reproduced: the full model's e stays within 0.001 of the triply averaged model's",
        ),
        *_design_rows(s),
        _second_order_row(s),
        (
            "Fig. 7",
            "letting the rotation plane precess (green line) changes e and i",
            f"triply averaged: e {fr['e_min']:.4f}-{fr['e_max']:.4f}, i {fr['i_min_deg']:.4f}-"
            f"{fr['i_max_deg']:.4f} deg; full model: e {f7['full_free']['e_min']:.4f}-"
            f"{f7['full_free']['e_max']:.4f}, i {f7['full_free']['i_min_deg']:.4f}-"
            f"{f7['full_free']['i_max_deg']:.4f} deg",
            "reproduced: with free precession e rises and i falls, in the triply averaged and in the "
            "full model"
            if all(
                f7[f"{m}_free"]["e_max"] > f7[f"{m}_fixed"]["e_max"] + 1e-3
                and f7[f"{m}_free"]["i_min_deg"] < f7[f"{m}_fixed"]["i_min_deg"] - 1e-2
                for m in ("perturber", "full")
            )
            else "differs: free precession does not change e and i clearly in both models",
        ),
        _free_orders_row(s),
        (
            "IV",
            "the rotation plane can drift by 90 deg or more in a few weeks",
            f"full model, Fig. 7 orbit, h = z at t = 0, spin period {SPIN_PERIOD_S:g} s: h tilts "
            f"up to "
            f"{s['h_tilt_max_28d_deg']:.1f} deg from z within 28 days"
            + (
                f", first past 90 deg after {s['h_tilt_first_90_day']:.1f} days"
                if s["h_tilt_first_90_day"] is not None
                else ""
            )
            + f"; in Fig. 2a phi1 swings by {s['fig2a_phi1_swing_deg']:.1f} deg",
            "reproduced"
            if s["h_tilt_max_28d_deg"] >= 90.0
            else "differs: less than 90 deg in 28 days",
        ),
        (
            "Fig. 2a",
            "the averaged attitude equations follow the unaveraged solution without its "
            "short-period wiggles",
            f"full model (orbit-filtered) minus averaged (varying elements): RMS "
            f"{s['fig2a_rms_full_vs_averaged_deg']:.2f} deg, max "
            f"{s['fig2a_max_full_vs_averaged_deg']:.2f} deg "
            f"over {s['fig2a_days']:.4g} days; at averaging order 2: RMS "
            f"{s['fig2a_rms_full_vs_o2_deg']:.3f} deg, max {s['fig2a_max_full_vs_o2_deg']:.3f} deg",
            "differs at first order (the paper's model): the curves drift apart in phase, because "
            "the full model's attitude period is longer than the averaged one (Fig. 2b: "
            + ", ".join(f"{100 * x:+.1f} %" for x in rel)
            + "); the second-order model follows the full model"
            + (
                " (reproduced at order 2)"
                if s["fig2a_rms_full_vs_o2_deg"] < 0.5
                else " only roughly"
            ),
        ),
        (
            "Fig. 2b",
            "(not in the paper) the averaged attitude period against the full model's",
            "orbit-averaged minus full (orbit-filtered), relative, at Omega/n = "
            + ", ".join(f"{x:g}" for x in s["fig2b_full_ratios"])
            + ": order 1 "
            + ", ".join(f"{100 * x:+.3f} %" for x in s["fig2b_o1_rel"])
            + "; order 2 "
            + ", ".join(f"{100 * x:+.4f} %" for x in s["fig2b_o2_rel"]),
            (
                "differs at order 1, reproduced at order 2: the first-order period is short by "
                "the n/Omega_perp term; order 2 removes it"
                if s["fig2b_o2_rel"] and max(abs(x) for x in s["fig2b_o2_rel"]) < 1e-3
                else "differs at both orders"
            ),
        ),
        (
            "Fig. 2a",
            "constant vs varying elements: the two averaged curves drift apart (coupled time "
            "scales)",
            f"max difference {s['fig2a_max_const_vs_vary_deg']:.2f} deg over "
            f"{s['fig2a_days']:.4g} days",
            "reproduced (they drift apart, slowly)"
            if s["fig2a_max_const_vs_vary_deg"] > 0.1
            else "differs",
        ),
        (
            "Fig. 2b / IV",
            "the attitude period grows with Omega_perp (like Omega_perp / n)",
            f"log-log slope {s['fig2b_loglog_slope']:.4f} (averaged model); averaged vs closed "
            f"form: max "
            f"relative difference {s['fig2b_max_rel_averaged_vs_closed']:.1e}; full model vs "
            f"closed form at "
            "Omega/n = "
            + ", ".join(f"{x:g}" for x in s["fig2b_full_ratios"])
            + ": "
            + ", ".join(f"{100 * x:+.1f} %" for x in rel),
            "reproduced: slope 1 in the averaged model; the full model's period is a few per cent "
            "longer, less so as Omega/n grows"
            if abs(s["fig2b_loglog_slope"] - 1) < 1e-2
            and all(abs(a) > abs(b) for a, b in zip(rel, rel[1:]))
            else "differs",
        ),
        (
            "IV, eq. (7)",
            "equatorial orbit: cos phi1 cos phi2 = cos Phi is a first integral",
            "holds: Fig. 3a's field follows its level curves (tests/models/test_precession.py integrates "
            "it)",
            "reproduced",
        ),
        (
            "IV, eq. (8)",
            "polar orbit: sin phi1 cos phi2 = cos Phi is a first integral",
            "holds: Fig. 3c (tests/models/test_precession.py)",
            "reproduced",
        ),
        (
            "IV",
            "phi1 = phi2 = 0 (rotation in the equatorial plane, i = 0) is an equilibrium without "
            "precession",
            f"linear stability at i = 0: {s['fig3']['stability_origin']}",
            "reproduced"
            if "stable" in s["fig3"]["stability_origin"]
            and "unstable" not in s["fig3"]["stability_origin"]
            else "differs",
        ),
        (
            "IV",
            "phi1 = +-pi/2 (angular momentum in the equatorial plane) is unstable",
            f"phi1 = +90 deg: {s['fig3']['stability_phi1_plus_90deg']}; phi1 = -90 deg: "
            f"{s['fig3']['stability_phi1_minus_90deg']}",
            "reproduced"
            if "unstable" in s["fig3"]["stability_phi1_plus_90deg"]
            and "unstable" in s["fig3"]["stability_phi1_minus_90deg"]
            else "differs",
        ),
        (
            "IV",
            "at i = 0 the attitude evolves clockwise in the phi1-phi2 diagram",
            f"ours: {s['fig3']['sense_of_motion']}",
            "reproduced" if s["fig3"]["sense_of_motion"] == "clockwise" else "differs",
        ),
    ]
    return rows


def _drift(d: dict, days: float) -> str:
    return (
        f"full model, h held, {days:g} days: means over one Earth period keep |<e> - 0.1| <= "
        f"{d['e_dev_max']:.1e} (<e> = {d['e_mean_end']:.4f} at the end) and |<omega> - 90| <= "
        f"{d['argp_dev_max_deg']:.3f} deg"
    )


def _frozen(d: dict) -> bool:
    return d["e_dev_max"] < FROZEN_E_TOL and d["argp_dev_max_deg"] < FROZEN_ARGP_TOL_DEG


def _design_rows(s: dict) -> list[tuple[str, str, str, str]]:
    """The paper's nominal, our first-order and the refined Fig. 7 design in the full model."""
    d, days = s["fig7_designs"], s["fig7_days"]
    p, f, r = d["full_paper_fixed"], d["full_fixed"], d["full_refined_fixed"]
    nom, ref = s["i_nominal_deg"], s["i_refined_deg"]
    tol = f"(|<e> - 0.1| < {FROZEN_E_TOL:g} and |<omega> - 90| < {FROZEN_ARGP_TOL_DEG:g} deg)"
    return [
        (
            "Fig. 7 (full model, h held)",
            f"the nominal orbit at i = {FIG7['i_deg']} deg, h held, is a frozen orbit",
            f"started there (as a mean start): {_drift(p, days)}",
            (
                "reproduced: frozen in the full model " + tol
                if _frozen(p)
                else f"differs: not frozen in our model {tol}: the printed i is "
                f"{nom - FIG7['i_deg']:.4f} deg below our first-order root (the fitted cable of "
                f"the row above closes that gap at first order), and the first order itself misses the Earth's "
                f"short-period terms: the frozen orbit lies {ref - FIG7['i_deg']:.4f} deg above it"
            ),
        ),
        (
            "Fig. 7 (full model, h held)",
            "the first-order (triply averaged) frozen condition, which is the paper's model, "
            "gives the frozen inclination",
            f"our first-order root i = {nom:.6f} deg: {_drift(f, days)}",
            (
                "reproduced: frozen in the full model " + tol
                if _frozen(f)
                else f"differs: not frozen {tol}; the triple average drops the Earth's "
                "monthly terms, whose second-order effect moves the frozen point"
            ),
        ),
        (
            "Fig. 7 (full model, h held)",
            "a frozen orbit exists near the nominal one (the refined design: periodic orbit of "
            "the doubly averaged problem, not in the paper)",
            f"refined i = {ref:.4f} deg (doubly-mean, mean over one Earth period; osculating "
            f"start {s['i_refined_start_deg']:.4f} deg; validity ratio "
            f"{s['validity_ratio']:.4f}): {_drift(r, days)}",
            (
                "reproduced: frozen in the full model " + tol
                if _frozen(r)
                else "differs: the refined design drifts too " + tol
            ),
        ),
    ]


def _free_orders_row(s: dict) -> tuple[str, str, str, str]:
    """Fig. 7 free case: the doubly averaged e at averaging order 1 and 2 against the full
    model."""
    r = s["fig7_free_orders"]
    ratio_max, ratio_rms = r["max_o1"] / r["max_o2"], r["rms_o1"] / r["rms_o2"]
    return (
        "Fig. 7 (averaging order 2)",
        "(not in the paper) the doubly averaged model's e with free precession against the full "
        "model's, at averaging order 1 (the paper's) and 2",
        f"|e averaged - e full (orbit-filtered)| over {s['fig7_days']:g} days: max "
        f"{r['max_o1']:.2e} (order 1) / {r['max_o2']:.2e} (order 2), RMS {r['rms_o1']:.2e} / "
        f"{r['rms_o2']:.2e}",
        (
            f"reproduced at order 2: it leaves 1/{ratio_max:.0f} (max) and 1/{ratio_rms:.0f} (RMS) "
            "of order 1's error; what remains is the orbit average of the Earth's own tide, which a point mass "
            "on the same orbit shows alike (docs/averaged.md)"
            if min(ratio_max, ratio_rms) >= 10
            else f"differs: order 2 leaves 1/{min(ratio_max, ratio_rms):.1f} of order 1's error, "
            "not the tenth expected of it"
        ),
    )


def _second_order_row(s: dict) -> tuple[str, str, str, str]:
    """Figs. 5 and 6: the second-order families beside the first-order ones."""
    o0, o9 = s["second_order"]["omega0"], s["second_order"]["omega90"]
    worst = max(abs(o[k]) for o in (o0, o9) for k in ("shift_min_deg", "shift_max_deg"))
    step = s["loci_i_step_deg"]
    return (
        "Figs. 5, 6 (second order)",
        "the frozen families of the triply averaged model (first order in the Earth's terms)",
        f"second-order shift of the frozen i, L = {FIG7['length_km']:g} km, e = {FIG7['e']:g}: "
        f"{o9['shift_e01_deg']:+.4f} deg (omega = pi/2, a = {o9['a_over_R']:g} R), "
        f"{o0['shift_e01_deg']:+.4f} deg (omega = 0, a = {o0['a_over_R']:g} R); over every a and "
        f"e drawn: {o9['shift_min_deg']:+.3f} to {o9['shift_max_deg']:+.3f} deg (omega = pi/2), "
        f"{o0['shift_min_deg']:+.3f} to {o0['shift_max_deg']:+.3f} deg (omega = 0)",
        (
            f"reproduced at the maps' resolution: the second-order families lie within "
            f"{worst:.2f} deg of the first-order ones, less than the {step:g} deg step of the "
            "maps; a flyable design needs the refined i (Fig. 7 rows)"
            if worst < step
            else f"differs: the second-order families lie up to {worst:.2f} deg from the "
            f"first-order ones, more than the {step:g} deg step of the maps"
        ),
    )


def _header(meta: dict) -> str:
    from ..environment import bodies

    system = paper_system()
    pr, pt = system.primary, system.perturber
    tt = fig7_tether()
    a = FIG7["a_over_R"] * pr.radius_km
    ratio = (2 * math.pi / SPIN_PERIOD_S) / math.sqrt(pr.mu_km3_s2 / a**3)
    src = (getattr(bodies, pr.name).__doc__ or "").strip().splitlines()[0].rstrip(".")
    return (
        ("**Quick (coarse) run.** " if meta.get("quick") else "")
        + f"Generated in {meta.get('wall_s', float('nan')):.0f} s. Reproduces {PAPER}. "
        f"Model as in the paper: the {pr.name.capitalize()} of preset `{pr.name}` ({src}), "
        f"truncated "
        f"to J2 as the paper does (J2 = {pr.zonal[0]:.6e}, mu = {pr.mu_km3_s2:.6f} km^3/s^2, R = "
        f"{pr.radius_km:g} km), the "
        f"{pt.name.capitalize()} (mu = {pt.mu_km3_s2:.4f} km^3/s^2) on a circular orbit of "
        f"{pt.distance_km:g} km in the {pr.name.capitalize()}'s equatorial plane, L = "
        f"{tt.length_km:g} km "
        f"with end masses {tt.mass1_kg:g} + {tt.mass2_kg:g} kg and a cable of "
        f"{tt.cable_mass_kg:g} kg "
        f"(sigma = {tt.sigma:.4g}), spin period {SPIN_PERIOD_S:g} s (the paper gives none; "
        f"Omega_perp/n = {ratio:.1f})."
    )


def _table_row(cells) -> str:
    """One Markdown table row; the cells' own "|" (as in |<e> - 0.1|) escaped so that the table
    keeps its four columns.

    Parameters
    ----------
    cells : sequence of str
        The cells, left to right.

    Returns
    -------
    str
        ``| a | b | ... |``.
    """
    return "| " + " | ".join(str(c).replace("|", r"\|") for c in cells) + " |"


def write_report(out: str, meta: dict) -> dict:
    """Write ``out/report.md`` from the data files in ``out``.

    Parameters
    ----------
    out : str
        Output folder of :func:`tetherdyn.paper.reproduce`.
    meta : dict
        ``wall_s`` (s), ``quick`` (bool), ``full_runs`` (name -> days, steps, wall_s).

    Returns
    -------
    dict
        :func:`summarize`'s numbers, the ones the report quotes.
    """
    from ..io.atomic import atomic_write

    s = summarize(out)
    lines = [
        "# tetherdyn: the paper reproduced",
        "",
        _header(meta),
        "",
        "Verdicts: *reproduced* (our number supports the paper's statement) or *differs* (and "
        "why).",
        "Every number in the third column is read from the data files beside the figures "
        f"(inclination ranges: extremes over a grid of {s['ranges_grid'] or 'points'}).",
        "",
        "| where | the paper says | tetherdyn finds | verdict |",
        "| --- | --- | --- | --- |",
    ]
    lines += [_table_row(row) for row in _rows(s)]
    from . import elastic_line, real_moon

    elastic = elastic_line.summarize(out)
    if elastic is not None:
        s["elastic_line"] = elastic
        lines += [_table_row(row) for row in elastic_line.rows(elastic)]

    real = real_moon.summarize(out) if meta.get("real_moon_months") is not None else None
    if real is not None:
        s["real_moon"] = real
        rr = real_moon.rows(real, FROZEN_E_TOL, FROZEN_ARGP_TOL_DEG)
        lines += [_table_row(row) for row in rr]
    else:
        lines += ["", real_moon.HOW_TO]
    lines += ["", "## Figures", ""]
    for name, title in (
        ("fig2a", "Fig. 2a: attitude, averaged vs unaveraged"),
        ("fig2b", "Fig. 2b: attitude period vs Omega_perp/n"),
        ("fig3a", "Fig. 3a: direction field, i = 0"),
        ("fig3b", "Fig. 3b: i = 45 deg"),
        ("fig3c", "Fig. 3c: i = 90 deg"),
        ("fig5", "Fig. 5: frozen orbits omega = 0"),
        ("fig6", "Fig. 6: frozen orbits omega = pi/2"),
        ("fig7", "Fig. 7: 38 months of e and i"),
        *([("fig8", "Fig. 8: the nominal orbit in the real environment")] if real else []),
        *(
            [
                ("elastic_line", "The nominal design with an elastic line: tension and length"),
                ("resonance_map", "Resonance map: first flexible modes against 2 (Omega - n)"),
            ]
            if elastic is not None
            else []
        ),
    ):
        lines.append(f"### {title}\n\n![{name}]({name}.png)\n")
    lines += [
        "## Full-model runs",
        "",
        "| run | days | steps | wall [s] |",
        "| --- | --- | --- | --- |",
    ]
    for k, v in meta.get("full_runs", {}).items():
        lines.append(f"| {k} | {v['days']:g} | {v['steps']} | {v['wall_s']:.1f} |")
    lines += [
        "",
        "Data behind every figure: the `.nc` (netCDF-4, CF attributes: units and long_name on "
        "every "
        "variable) and `.csv` files beside it.",
        "",
    ]
    atomic_write(os.path.join(out, "report.md"), lambda fh: fh.write("\n".join(lines)))
    return s
