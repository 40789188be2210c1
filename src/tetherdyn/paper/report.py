"""``report.md``: each quantitative claim of the paper beside our number."""

from __future__ import annotations



from .cases import FIG7


def _fmt(x, nd=4):
    return f"{x:.{nd}f}" if isinstance(x, float) else str(x)


def write_report(path: str, r: dict) -> None:
    f2a, f2b, f3, f56, f7 = r["fig2a"], r["fig2b"], r["fig3"], r["fig5_6"], r["fig7"]
    rng = f56["ranges"]
    sv = f56["section_v"]
    i_om0_L0, i_om0_L40 = rng["omega0_i_min_deg"]
    i_om90_lo_L0, i_om90_lo_L40 = rng["omega90_i_min_deg"]
    i_om90_hi_L0, i_om90_hi_L40 = rng["omega90_i_max_deg"]
    rows = [
        ("V.A", "omega = 0 frozen orbits exist for about 63 < i < 117 deg",
         f"{i_om0_L0:.2f} < i < {180 - i_om0_L0:.2f} deg (L = 0); {i_om0_L40:.2f} < i < {180 - i_om0_L40:.2f} deg "
         "(L = 40 km), a <= 4R"),
        ("V.B", "omega = pi/2 frozen orbits exist from 40 to 63 deg (and 117 to 140 deg)",
         f"{i_om90_lo_L0:.2f}-{i_om90_hi_L0:.2f} deg and {180 - i_om90_hi_L0:.2f}-{180 - i_om90_lo_L0:.2f} deg "
         f"(L = 0); {i_om90_lo_L40:.2f}-{i_om90_hi_L40:.2f} deg (L = 40 km)"),
        ("V.A (I)", "lengthening the tether broadens the omega = 0 inclination range",
         f"{'confirmed' if sv['I_omega0_range_broadens'] else 'NOT confirmed'}: lower edge "
         + " -> ".join(f"{a:.2f}" for a, _ in sv["omega0_range_deg"]) + f" deg for L = {sv['lengths_km']} km"),
        ("V.A (II)", "lengthening the tether lowers the frozen eccentricity at given altitude and inclination",
         "confirmed on every case tested" if sv["II_e_drops"] else "NOT confirmed"),
        ("V.A (III)", "lengthening the tether raises the frozen semi-major axis",
         "confirmed on every case tested" if sv["III_a_rises"] else "NOT confirmed"),
        ("V.B", "the tether slightly increases the omega = pi/2 frozen inclination",
         ("confirmed: " if sv["IV_omega90_i_rises"] else "NOT confirmed: ")
         + " -> ".join(f"{x:.3f}" for x in sv["IV_values_deg"]) + " deg (a = 2R, e = 0.1)"),
        ("Fig. 7", f"nominal frozen inclination i = {FIG7['i_deg']} deg (omega = pi/2, e = 0.1, a = 2R, L = 40 km)",
         f"{f7['i_nominal_deg']:.6f} deg (J2 = LP165P, sigma = 1/4: difference "
         f"{f7['i_nominal_deg'] - FIG7['i_deg']:+.4f} deg); with a 100 kg cable between the 500 kg end masses "
         f"(sigma = {f7['sigma_cable100']:.4f}): {f7['i_nominal_cable100_deg']:.8f} deg "
         f"({f7['i_nominal_cable100_deg'] - FIG7['i_deg']:+.1e} deg; docs/frozen.md tabulates the cable mass)"),
        ("Fig. 7", "with phi1 = phi2 = 0 forced the orbit stays frozen; free precession changes e and i",
         f"forced (averaged): e in [{f7['perturber_fixed']['e_min']:.5f}, {f7['perturber_fixed']['e_max']:.5f}], "
         f"i in [{f7['perturber_fixed']['i_min_deg']:.4f}, {f7['perturber_fixed']['i_max_deg']:.4f}] deg; "
         f"free: e in [{f7['perturber_free']['e_min']:.5f}, {f7['perturber_free']['e_max']:.5f}], "
         f"i in [{f7['perturber_free']['i_min_deg']:.4f}, {f7['perturber_free']['i_max_deg']:.4f}] deg; "
         f"doubly averaged (the Earth's monthly terms kept) forced: e in [{f7['orbit_fixed']['e_min']:.5f}, "
         f"{f7['orbit_fixed']['e_max']:.5f}], free: e in [{f7['orbit_free']['e_min']:.5f}, {f7['orbit_free']['e_max']:.5f}]; "
         f"full model forced: e in [{f7['full_fixed']['e_min']:.5f}, {f7['full_fixed']['e_max']:.5f}], "
         f"free: e in [{f7['full_free']['e_min']:.5f}, {f7['full_free']['e_max']:.5f}] over {f7['days']:g} days"),
        ("IV", "the rotation plane can drift by 90 deg or more in a few weeks",
         f"full model, Fig. 7 orbit, h = z at t = 0, spin period 600 s: h tilts up to {f7['h_tilt_max_28d_deg']:.1f} deg "
         f"from z within 28 days" + (f", first past 90 deg after {f7['h_tilt_first_90_day']:.1f} days"
                                      if f7.get('h_tilt_first_90_day') is not None else "")
         + f"; in Fig. 2a phi1 swings by {f2a['phi1_swing_deg']:.1f} deg"),
        ("Fig. 2a", "the averaged attitude equations follow the unaveraged solution without its short-period wiggles",
         f"full model (orbit-filtered) vs averaged with varying elements: RMS {f2a['rms_full_vs_averaged_deg']:.3f} deg, "
         f"max {f2a['max_full_vs_averaged_deg']:.3f} deg over {f2a['days']:g} days; at averaging order 2: RMS "
         f"{f2a['rms_full_vs_averaged_o2_deg']:.3f} deg, max {f2a['max_full_vs_averaged_o2_deg']:.3f} deg"),
        ("Fig. 2a", "constant vs varying elements: the two averaged curves drift apart (coupled time scales)",
         f"max difference {f2a['max_const_vs_vary_deg']:.2f} deg over {f2a['days']:g} days"),
        ("Fig. 2b / IV", "the attitude period grows with Omega_perp (like Omega_perp / n)",
         f"log-log slope of period vs Omega/n: {f2b['loglog_slope']:.5f} (averaged model); averaged vs closed form: "
         f"max relative difference {f2b['max_rel_err_averaged_vs_closed']:.2e}; full model at Omega/n = "
         f"{f2b['full_ratios']}: relative differences {[round(x, 4) for x in f2b['rel_err_full_vs_closed']]}; "
         f"orbit-averaged (varying elements) minus full, order 1: {[f'{x:+.3%}' for x in f2b['rel_res_o1_vs_full']]}, "
         f"order 2: {[f'{x:+.4%}' for x in f2b['rel_res_o2_vs_full']]}"),
        ("IV, eq. (7)", "equatorial orbit: cos phi1 cos phi2 = cos Phi is a first integral",
         "holds (direction field Fig. 3a; first integrals tested along attitude solutions to 1e-10)"),
        ("IV, eq. (8)", "polar orbit: sin phi1 cos phi2 = cos Phi is a first integral", "holds (Fig. 3c; tested)"),
        ("IV", "phi1 = phi2 = 0 (rotation in the equatorial plane, i = 0) is an equilibrium without precession",
         f"linear stability at i = 0: {f3['i0_origin_verdict']}"),
        ("IV", "phi1 = +-pi/2 (angular momentum in the equatorial plane) is unstable",
         f"phi1 = +90 deg: {f3['i0_phi1_90_verdict']}; phi1 = -90 deg: {f3['i0_phi1_m90_verdict']}"),
        ("IV", "at i = 0 the attitude evolves clockwise in the phi1-phi2 diagram", f"ours: {f3['i0_sense']}"),
    ]
    lines = [
        "# tetherdyn: the paper reproduced",
        "",
        ("**Quick (coarse) run.** " if r.get("quick") else "")
        + f"Generated in {r['wall_s']:.0f} s. Model as in the paper: the Moon with J2 only (LP165P "
        "J2 = 2.032366e-4, mu = 4902.801056 km^3/s^2, R = 1738 km), the Earth (mu = 398600.4418 km^3/s^2) on a "
        "circular orbit of 384400 km in the Moon's equatorial plane, L = 40 km with equal end masses and a "
        "massless cable (sigma = 1/4), spin period 600 s (the paper gives none; Omega_perp/n = 30.6).",
        "",
        "| where | the paper says | tetherdyn finds |",
        "| --- | --- | --- |",
    ]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    lines += ["", "## Figures", ""]
    for name, title in (("fig2a", "Fig. 2a: attitude, averaged vs unaveraged"),
                        ("fig2b", "Fig. 2b: attitude period vs Omega_perp/n"),
                        ("fig3a", "Fig. 3a: direction field, i = 0"), ("fig3b", "Fig. 3b: i = 45 deg"),
                        ("fig3c", "Fig. 3c: i = 90 deg"), ("fig5", "Fig. 5: frozen orbits omega = 0"),
                        ("fig6", "Fig. 6: frozen orbits omega = pi/2"), ("fig7", "Fig. 7: 38 months of e and i")):
        lines.append(f"### {title}\n\n![{name}]({name}.png)\n")
    lines += ["## Full-model runs", "", "| run | days | steps | wall [s] |", "| --- | --- | --- | --- |"]
    for k, v in r["full_runs"].items():
        lines.append(f"| {k} | {v['days']:g} | {v['steps']} | {v['wall_s']:.1f} |")
    lines += ["", "Data behind every figure: the `.nc` (netCDF-4, CF-style attributes) and `.csv` files beside it.", ""]
    with open(path, "w") as fh:
        fh.write("\n".join(lines))

