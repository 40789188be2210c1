"""The paper's figures: data (CSV + netCDF) and PNG plots, and the numbers for the report.

Each ``fig_*`` function writes its files into ``out`` and returns a dict of
measured quantities that :mod:`.report` puts beside the paper's claims. The
full-model runs are defined by :func:`full_jobs` so that the caller can run
them in parallel; their results come in as ``runs[name]``.
"""

from __future__ import annotations

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from ..averaged import make_averaged_propagator, osculating_to_mean  # noqa: E402
from ..averaged.mean_osculating import filter_trajectory  # noqa: E402
from ..frozen import SecularModel, solve  # noqa: E402
from ..frozen.loci import inclination_ranges, locus_fixed_a, locus_fixed_length, plot_loci, section_v_checks  # noqa: E402
from ..ncio import write_dataset  # noqa: E402
from ..precession import (cos_precession_angle, direction_field, first_integral_equatorial,  # noqa: E402
                          first_integral_polar, linear_stability, precession_period)
from ..propagator import output_grid  # noqa: E402
from .cases import FIG7, SPIN_PERIOD_S, fig7_state, fig7_tether, paper_system  # noqa: E402

DAY = 86400.0
__all__ = ["full_jobs", "nominal_inclination_deg", "fig2a", "fig2b", "fig3", "fig5_6", "fig7"]


def _orbit_period_s(system) -> float:
    a = FIG7["a_over_R"] * system.primary.radius_km
    return 2 * math.pi * math.sqrt(a**3 / system.primary.mu_km3_s2)


def nominal_inclination_deg() -> float:
    """Our omega = pi/2 frozen inclination for the Fig. 7 orbit (J2, sigma = 1/4, L = 40 km)."""
    system = paper_system()
    model = SecularModel.from_system(system, tether=fig7_tether())
    R = system.primary.radius_km
    return math.degrees(float(solve("omega90", model, a_km=FIG7["a_over_R"] * R, e=FIG7["e"],
                                    length_km=FIG7["length_km"])[0]))


FIG2A_PHI1_DEG = 20.0
FIG2B_RATIOS = (10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 80.0, 100.0)
FIG2B_FULL_RATIOS = (15.0, 30.0, 60.0)


def full_jobs(quick: bool) -> dict[str, dict]:
    """Full-model runs of the reproduction (plain dicts for :func:`.cases.full_run`)."""
    system = paper_system()
    T = _orbit_period_s(system)
    i_nom = nominal_inclination_deg()
    jobs = {"fig2a": {"i_deg": FIG7["i_deg"], "phi1_deg": FIG2A_PHI1_DEG, "days": 6.0 if quick else 60.0,
                      "step_s": T / 64}}
    for q in ((30.0,) if quick else FIG2B_FULL_RATIOS):
        P = _period_from_ratio(q)
        days = _fig2b_days(q)
        jobs[f"fig2b_{q:g}"] = {"i_deg": FIG7["i_deg"], "phi1_deg": FIG2A_PHI1_DEG, "spin_period_s": P,
                                "days": min(days, 12.0) if quick else days, "step_s": T / 32}
    days7 = 30.0 if quick else 1156.0
    for att in ("fixed", "free"):
        jobs[f"fig7_{att}"] = {"i_deg": i_nom, "days": days7, "step_s": T / 16, "attitude": att, "rtol": 1e-11,
                               "mean_start": True}
    return jobs


def _period_from_ratio(omega_over_n: float) -> float:
    """Spin period [s] for Omega_perp / n = ``omega_over_n`` on the Fig. 7 orbit."""
    return _orbit_period_s(paper_system()) / omega_over_n


def _fig2b_days(omega_over_n: float) -> float:
    """Enough days for ~2 attitude periods of the Fig. 2a attitude."""
    system = paper_system()
    n = 2 * math.pi / _orbit_period_s(system)
    cphi = float(cos_precession_angle(math.radians(FIG2A_PHI1_DEG), 0.0, math.radians(FIG7["i_deg"])))
    P = float(precession_period(n, omega_over_n * n, cphi, FIG7["e"]))
    return 2.2 * P / DAY


#: what each saved figure shows (axes labels, titles, legend entries), filled by :func:`_savefig`
FIGURE_INFO: dict[str, dict] = {}


def _savefig(fig, path: str, dpi: int = 130) -> str:
    """Save ``fig`` and record its axes labels, titles and legend texts in :data:`FIGURE_INFO`."""
    info = []
    for ax in fig.axes:
        leg = ax.get_legend()
        info.append({"xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(), "title": ax.get_title(),
                     "legend": [t.get_text() for t in leg.get_texts()] if leg else [],
                     "n_artists": len(ax.lines) + len(ax.collections)})
    FIGURE_INFO[os.path.basename(path)] = {"axes": info, "suptitle": fig._suptitle.get_text() if fig._suptitle else ""}
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _save(ds: xr.Dataset, out: str, stem: str) -> list[str]:
    nc = os.path.join(out, stem + ".nc")
    csv = os.path.join(out, stem + ".csv")
    write_dataset(ds, nc)
    ds.to_dataframe().to_csv(csv)
    return [nc, csv]


def _relative_azimuth(tr) -> np.ndarray:
    """Azimuth of the spin axis h about the orbit normal k(t), from the ascending node [rad, unwrapped]."""
    H = np.cross(tr.r_km, tr.v_km_s)
    k = H / np.linalg.norm(H, axis=1, keepdims=True)
    N = np.stack([-k[:, 1], k[:, 0], np.zeros(len(k))], axis=1)
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    Q = np.cross(k, N)
    h = tr.h
    return np.unwrap(np.arctan2(np.sum(h * Q, axis=1), np.sum(h * N, axis=1)))


def _period_from_azimuth(t, az) -> float:
    slope = np.polyfit(t, az, 1)[0]
    return 2 * math.pi / abs(slope)


# ----------------------------------------------------------------------------- Fig. 2a
def fig2a(out: str, runs: dict, quick: bool) -> dict:
    """phi1(t): averaged attitude with constant elements, averaged roto-translational problem
    with varying elements, and the unaveraged (full) model."""
    system = paper_system()
    tt = fig7_tether()
    job = full_jobs(quick)["fig2a"]
    full = runs["fig2a"]
    s0 = fig7_state(system, tt, FIG7["i_deg"], FIG2A_PHI1_DEG)
    grid = output_grid(job["days"] * DAY, 1800.0)
    m0 = osculating_to_mean("orbit-averaged", system, tt, s0)
    const = make_averaged_propagator("orbit-averaged", system, tt, rtol=1e-11, frozen_elements=True).propagate(m0, grid)
    vary = make_averaged_propagator("orbit-averaged", system, tt, rtol=1e-11).propagate(m0, grid)
    m2 = osculating_to_mean("orbit-averaged", system, tt, s0, averaging_order=2)  # issue 9: order 2
    vary2 = make_averaged_propagator("orbit-averaged", system, tt, rtol=1e-11, averaging_order=2).propagate(m2, grid)
    ph_vary2 = np.degrees(vary2.angles()["phi1"])
    T = _orbit_period_s(system)
    filt = filter_trajectory(full, T)
    ph_full = np.degrees(full.angles()["phi1"])
    ph_const = np.degrees(const.angles()["phi1"])
    ph_vary = np.degrees(vary.angles()["phi1"])
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(full.t_s / DAY, ph_full, color="gold", lw=0.6, label="unaveraged (full 6-DOF model)")
    ax.plot(vary.t_s / DAY, ph_vary, color="k", lw=1.4, label="averaged, varying elements")
    ax.plot(vary2.t_s / DAY, ph_vary2, color="tab:red", lw=1.0, ls=":", label="averaged at order 2, varying elements")
    ax.plot(const.t_s / DAY, ph_const, color="tab:green", lw=1.4, ls="--", label="averaged, constant elements")
    ax.set_xlabel("time [days]")
    ax.set_ylabel(r"$\varphi_1$ [deg]")
    ax.set_title(f"Fig. 2a: attitude of the rotation plane (L = 40 km, spin period {SPIN_PERIOD_S:g} s, "
                 f"$\\varphi_1(0)$ = {FIG2A_PHI1_DEG:g} deg)", fontsize=9)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    png = os.path.join(out, "fig2a.png")
    fig.tight_layout()
    _savefig(fig, png)
    ds = xr.Dataset({"phi1_averaged_constant_elements_deg": ("t_avg", ph_const),
                     "phi1_averaged_varying_elements_deg": ("t_avg", ph_vary),
                     "phi1_averaged_order2_varying_elements_deg": ("t_avg", ph_vary2)},
                    coords={"t_avg": ("t_avg", const.t_s, {"units": "s"})})
    ds2 = xr.Dataset({"phi1_full_deg": ("t_full", ph_full), "phi2_full_deg": ("t_full", np.degrees(full.angles()["phi2"]))},
                     coords={"t_full": ("t_full", full.t_s, {"units": "s"})})
    files = [png] + _save(ds, out, "fig2a_averaged") + _save(ds2, out, "fig2a_full")
    # agreement: the full model, orbit-filtered, against the averaged varying-elements curve
    ph_f = np.degrees(filt["phi1"])
    ph_v = np.interp(filt["t"], vary.t_s, np.unwrap(np.radians(ph_vary)))
    resid = np.degrees(np.angle(np.exp(1j * (np.radians(ph_f) - ph_v))))
    ph_v2 = np.interp(filt["t"], vary2.t_s, np.unwrap(np.radians(ph_vary2)))
    resid2 = np.degrees(np.angle(np.exp(1j * (np.radians(ph_f) - ph_v2))))
    drift = float(np.max(np.abs(np.degrees(np.angle(np.exp(1j * np.radians(ph_full - ph_full[0])))))))
    return {"files": files, "phi1_swing_deg": drift, "rms_full_vs_averaged_deg": float(np.sqrt(np.mean(resid**2))),
            "max_full_vs_averaged_deg": float(np.max(np.abs(resid))),
            "rms_full_vs_averaged_o2_deg": float(np.sqrt(np.mean(resid2**2))),
            "max_full_vs_averaged_o2_deg": float(np.max(np.abs(resid2))),
            "max_const_vs_vary_deg": float(np.max(np.abs(ph_const - ph_vary))), "days": job["days"]}


# ----------------------------------------------------------------------------- Fig. 2b
def fig2b(out: str, runs: dict, quick: bool) -> dict:
    """Attitude period vs Omega_perp / n: closed form, averaged model, full model."""
    system = paper_system()
    T = _orbit_period_s(system)
    n = 2 * math.pi / T
    cphi = float(cos_precession_angle(math.radians(FIG2A_PHI1_DEG), 0.0, math.radians(FIG7["i_deg"])))
    ratios = np.array(FIG2B_RATIOS[::2] if quick else FIG2B_RATIOS)
    closed = np.array([float(precession_period(n, q * n, cphi, FIG7["e"])) for q in ratios]) / DAY
    measured = []
    for q in ratios:
        tt = fig7_tether(_period_from_ratio(q))
        s0 = fig7_state(system, tt, FIG7["i_deg"], FIG2A_PHI1_DEG)
        days = _fig2b_days(q)
        tr = make_averaged_propagator("orbit-averaged", system, tt, rtol=1e-11, frozen_elements=True).propagate(
            s0, output_grid(days * DAY, 3600.0))
        measured.append(_period_from_azimuth(tr.t_s, _relative_azimuth(tr)) / DAY)
    measured = np.array(measured)
    full_q, full_p = [], []
    for name, tr in sorted(runs.items()):
        if name.startswith("fig2b_"):
            full_q.append(float(name.split("_")[1]))
            full_p.append(_period_from_azimuth(tr.t_s, _relative_azimuth(tr)) / DAY)
    order = np.argsort(full_q)
    full_q, full_p = np.array(full_q)[order], np.array(full_p)[order]
    from .second_order_series import period_residuals  # issue 9: orders 1 and 2 vs the full model

    res_o, per_o = {1: [], 2: []}, {1: [], 2: []}
    for q in full_q:
        s0q = fig7_state(system, fig7_tether(_period_from_ratio(q)), FIG7["i_deg"], FIG2A_PHI1_DEG)
        pr = period_residuals(runs[f"fig2b_{q:g}"], s0q, rtol=1e-11, window_s=T)
        for o in (1, 2):
            res_o[o].append(pr[f"res_orbit-averaged_o{o}"])
            per_o[o].append(pr[f"period_orbit-averaged_o{o}_s"] / DAY)
    slope = float(np.polyfit(np.log(ratios), np.log(measured), 1)[0])
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.plot(ratios, closed, "-", color="tab:blue", label=r"closed form $(8\pi/3)\,\Omega_\perp (1-e^2)^{3/2}/(n^2 |\cos\Phi|)$")
    ax.plot(ratios, measured, "o", color="k", label="averaged attitude equations (measured)")
    if len(full_q):
        ax.plot(full_q, full_p, "s", color="gold", mec="k", label="full 6-DOF model (measured)")
        ax.plot(full_q, per_o[1], "x", color="tab:gray", label="orbit-averaged, order 1, varying elements")
        ax.plot(full_q, per_o[2], "+", color="tab:red", label="orbit-averaged, order 2, varying elements")
    ax.set_xlabel(r"$\Omega_\perp / n$")
    ax.set_ylabel("period of the attitude variation [days]")
    ax.set_title(f"Fig. 2b: attitude period grows like Omega/n (log-log slope {slope:.4f})", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    png = os.path.join(out, "fig2b.png")
    fig.tight_layout()
    _savefig(fig, png)
    ds = xr.Dataset({"period_closed_form_days": ("omega_over_n", closed),
                     "period_averaged_days": ("omega_over_n", measured)},
                    coords={"omega_over_n": ratios})
    files = [png] + _save(ds, out, "fig2b")
    if len(full_q):
        files += _save(xr.Dataset({"period_full_days": ("omega_over_n", full_p)}, coords={"omega_over_n": full_q}),
                       out, "fig2b_full")
    rel_full = (np.abs(full_p / np.interp(full_q, ratios, closed) - 1)).tolist() if len(full_q) else []
    return {"files": files, "loglog_slope": slope,
            "max_rel_err_averaged_vs_closed": float(np.max(np.abs(measured / closed - 1))),
            "full_ratios": full_q.tolist(), "full_periods_days": full_p.tolist(), "rel_err_full_vs_closed": rel_full,
            "rel_res_o1_vs_full": res_o[1], "rel_res_o2_vs_full": res_o[2]}


# ----------------------------------------------------------------------------- Fig. 3
def fig3(out: str, quick: bool) -> dict:
    """Direction fields dphi2/dphi1 for i = 0, 0 < i < pi/2 (45 deg), pi/2, with first integrals."""
    n = 25 if quick else 41
    p1 = np.linspace(-math.pi, math.pi, n)
    p2 = np.linspace(-0.49 * math.pi, 0.49 * math.pi, n)
    P1, P2 = np.meshgrid(p1, p2)
    files, res = [], {}
    for tag, i_deg in (("a", 0.0), ("b", 45.0), ("c", 90.0)):
        d1, d2, _ = direction_field(math.radians(i_deg), P1, P2)
        norm = np.hypot(d1, d2)
        norm[norm == 0] = 1.0
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        ax.quiver(np.degrees(P1), np.degrees(P2), d1 / norm, d2 / norm, norm, cmap="viridis", angles="xy",
                  scale=38, width=0.0028)
        if i_deg in (0.0, 90.0):
            fi = first_integral_equatorial if i_deg == 0.0 else first_integral_polar
            G1, G2 = np.meshgrid(np.linspace(-math.pi, math.pi, 361), np.linspace(-0.49 * math.pi, 0.49 * math.pi, 181))
            cs = ax.contour(np.degrees(G1), np.degrees(G2), fi(G1, G2), levels=np.linspace(-0.9, 0.9, 7),
                            colors="tab:red", linewidths=0.8)
            ax.clabel(cs, fontsize=6, fmt="%.2f")
            label = r"$\cos\varphi_1\cos\varphi_2$" if i_deg == 0.0 else r"$\sin\varphi_1\cos\varphi_2$"
            ax.plot([], [], color="tab:red", label=f"first integral {label} = cos Phi")
        ax.plot([], [], color="tab:blue", marker=r"$\rightarrow$", ls="none",
                label="direction of (dphi1/dtau, dphi2/dtau), colour: speed")
        ax.legend(loc="lower left", fontsize=7)
        ax.set_xlabel(r"$\varphi_1$ [deg]")
        ax.set_ylabel(r"$\varphi_2$ [deg]")
        ax.set_title(f"Fig. 3{tag}: direction field of d phi2/d phi1, i = {i_deg:g} deg", fontsize=9)
        png = os.path.join(out, f"fig3{tag}.png")
        fig.tight_layout()
        _savefig(fig, png)
        ds = xr.Dataset({"dphi1_dtau": (("phi2", "phi1"), d1), "dphi2_dtau": (("phi2", "phi1"), d2)},
                        coords={"phi1": np.degrees(p1), "phi2": np.degrees(p2)},
                        attrs={"i_deg": i_deg, "note": "rates in tau = n t with n/Omega_perp = 1"})
        files += [png] + _save(ds, out, f"fig3{tag}")
        res[f"i{i_deg:g}"] = {"origin": linear_stability(0.0, 0.0, math.radians(i_deg))["stability"]}
    # the paper's stability statements at i = 0: phi1 = phi2 = 0 stable, phi1 = +-pi/2 unstable
    res["i0_origin_verdict"] = linear_stability(0.0, 0.0, 0.0)["stability"]
    res["i0_phi1_90_verdict"] = linear_stability(math.pi / 2, 0.0, 0.0)["stability"]
    res["i0_phi1_m90_verdict"] = linear_stability(-math.pi / 2, 0.0, 0.0)["stability"]
    # clockwise motion at i = 0: at phi1 = 0, phi2 > 0 the flow has dphi1 > 0? record the sign
    d1, d2, _ = direction_field(0.0, np.array([0.0]), np.array([0.3]))
    res["i0_sense"] = "clockwise" if d1[0] > 0 else "counter-clockwise"
    res["files"] = files
    return res


# ----------------------------------------------------------------------------- Figs. 5, 6
def fig5_6(out: str, quick: bool) -> dict:
    """Frozen-orbit loci for omega = 0 (Fig. 5) and omega = pi/2 (Fig. 6), fixed L and fixed a."""
    system = paper_system()
    model = SecularModel.from_system(system, tether=fig7_tether())
    R = system.primary.radius_km
    ne, ni = (41, 61) if quick else (101, 181)
    e = np.linspace(0.0, 0.9, ne)
    i_deg = np.linspace(0.0, 180.0, ni)
    files, res = [], {}
    for fig_no, fam in ((5, "omega0"), (6, "omega90")):
        fl = locus_fixed_length(fam, model, FIG7["length_km"], e=e, i_deg=i_deg)
        fa = locus_fixed_a(fam, model, FIG7["a_over_R"] * R, e=e, i_deg=i_deg)
        png = os.path.join(out, f"fig{fig_no}.png")
        plot_loci(fl, fa, png, title=f"Fig. {fig_no}: lunar frozen orbits, {fam} (left L = 40 km, right a = 2R)",
                  savefig=lambda f, p: _savefig(f, p, dpi=110))
        files += [png] + _save(fl, out, f"fig{fig_no}_fixed_length") + _save(fa, out, f"fig{fig_no}_fixed_a")
    rng = inclination_ranges(model, [0.0, FIG7["length_km"]], n_a=120 if quick else 300, n_e=120 if quick else 300)
    files += _save(rng, out, "inclination_ranges")
    res["ranges"] = {k: rng[k].values.tolist() for k in rng.data_vars}
    res["section_v"] = section_v_checks(model) if not quick else section_v_checks(model, (0.0, 40.0, 160.0))
    res["files"] = files
    return res


# ----------------------------------------------------------------------------- Fig. 7
def fig7(out: str, runs: dict, quick: bool) -> dict:
    """38 months of e(t), i(t) from the nominal frozen orbit: h forced to z vs free precession,
    perturber-averaged model and full model."""
    system = paper_system()
    tt = fig7_tether()
    i_nom = nominal_inclination_deg()
    days = 30.0 if quick else 1156.0
    s0 = fig7_state(system, tt, i_nom)
    grid = output_grid(days * DAY, 6 * 3600.0)
    T = _orbit_period_s(system)
    curves = {}
    for att in ("fixed", "free"):
        for model in ("perturber-averaged", "orbit-averaged"):
            tr = make_averaged_propagator(model, system, tt, rtol=1e-11, attitude=att).propagate(s0, grid)
            el = tr.mean_elements
            curves[f"{model.split('-')[0]}_{att}"] = (tr.t_s, np.asarray(el["e"]), np.degrees(np.asarray(el["i"])))
        f = filter_trajectory(runs[f"fig7_{att}"], T)
        curves[f"full_{att}"] = (f["t"], f["ecc"], np.degrees(f["i"]))
    style = {"perturber_fixed": ("tab:red", "-", r"triply averaged, $\varphi_1=\varphi_2=0$ forced"),
             "perturber_free": ("tab:green", "-", "triply averaged, free precession"),
             "orbit_fixed": ("salmon", "--", "doubly averaged (Earth moving), forced"),
             "orbit_free": ("yellowgreen", "--", "doubly averaged (Earth moving), free"),
             "full_fixed": ("darkred", ":", "full 6-DOF model (orbit-filtered), attitude held"),
             "full_free": ("darkgreen", ":", "full 6-DOF model (orbit-filtered), free precession")}
    fig, axs = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for name, (t, e, i) in curves.items():
        c, ls, lab = style[name]
        axs[0].plot(t / DAY / 30.44, e, color=c, ls=ls, lw=1.3, label=lab)
        axs[1].plot(t / DAY / 30.44, i, color=c, ls=ls, lw=1.3, label=lab)
    axs[0].set_ylabel("eccentricity")
    axs[1].set_ylabel("inclination [deg]")
    axs[1].set_xlabel("time [months]")
    axs[0].set_title(f"Fig. 7: nominal frozen orbit omega = 90 deg, e = 0.1, a = 2R, i = {i_nom:.6f} deg, L = 40 km",
                     fontsize=9)
    axs[0].legend(fontsize=7, loc="best")
    for ax in axs:
        ax.grid(alpha=0.3)
    png = os.path.join(out, "fig7.png")
    fig.tight_layout()
    _savefig(fig, png)
    files = [png]
    res = {"i_nominal_deg": i_nom, "days": days}
    from ..tether import Tether

    heavy = SecularModel.from_system(system, tether=Tether(40.0, 500.0, 500.0, 100.0))
    R = system.primary.radius_km
    res["i_nominal_cable100_deg"] = math.degrees(float(solve("omega90", heavy, a_km=FIG7["a_over_R"] * R, e=FIG7["e"],
                                                             length_km=FIG7["length_km"])[0]))
    res["sigma_cable100"] = heavy.sigma
    free = runs["fig7_free"]
    tilt = np.degrees(np.arccos(np.clip(free.h[:, 2], -1.0, 1.0)))
    first = free.t_s <= 28 * DAY
    res["h_tilt_max_28d_deg"] = float(np.max(tilt[first]))
    res["h_tilt_first_90_day"] = (float(free.t_s[np.argmax(tilt >= 90.0)] / DAY) if np.any(tilt >= 90.0)
                                  else None)
    for name, (t, e, i) in curves.items():
        ds = xr.Dataset({"e": ("time", e), "i_deg": ("time", i)}, coords={"time": ("time", t, {"units": "s"})},
                        attrs={"curve": name})
        files += _save(ds, out, f"fig7_{name}")
        res[name] = {"e_min": float(np.min(e)), "e_max": float(np.max(e)), "i_min_deg": float(np.min(i)),
                     "i_max_deg": float(np.max(i))}
    res["files"] = files
    return res
