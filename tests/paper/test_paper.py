"""`tetherdyn paper --quick`: every figure made and labelled; report.md checked on the data."""

import json
import math
import re
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest
import xarray as xr

FIGURES = [
    "fig2a", "fig2b", "fig3a", "fig3b", "fig3c", "fig5", "fig6", "fig7",
    "elastic_line", "resonance_map",
]  # fmt: skip


@pytest.fixture(scope="module")
def paper_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    r = subprocess.run(
        [sys.executable, "-m", "tetherdyn", "paper", "--out", str(out), "--quick", "--no-progress"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", FIGURES)
def test_figure_rendered_with_axes_labels_and_legend(paper_out, name):
    img = mpimg.imread(paper_out / f"{name}.png")
    assert img.shape[0] > 300 and img.shape[1] > 500
    assert np.std(img[..., :3]) > 0.05  # not blank
    info = json.loads((paper_out / "results.json").read_text())["figure_info"][f"{name}.png"]
    main = [ax for ax in info["axes"] if ax["n_artists"] > 0 and ax["xlabel"]]
    assert main, info
    for ax in main:
        assert ax["ylabel"], ax
    assert any(ax["title"] for ax in info["axes"]) or info["suptitle"]
    assert any(ax["legend"] for ax in info["axes"]), info


def test_data_files_beside_each_figure(paper_out):
    for stem in [
        "elastic_line",
        "resonance_map",
        "fig2a_full",
        "fig2a_averaged",
        "fig2b",
        "fig3a",
        "fig3b",
        "fig3c",
        "fig5_fixed_length",
        "fig5_fixed_a",
        "fig6_fixed_length",
        "fig6_fixed_a",
        "fig5_second_order",
        "fig6_second_order",
        "fig5_fixed_length_order2",
        "fig6_fixed_a_order2",
        "fig7_full_free",
        "fig7_full_paper_fixed",
        "fig7_full_refined_fixed",
        "fig7_perturber_fixed",
    ]:
        assert (paper_out / f"{stem}.nc").stat().st_size > 0
        assert (paper_out / f"{stem}.csv").read_text().count("\n") > 3


def test_report_puts_paper_claims_beside_our_numbers(paper_out):
    rep = (paper_out / "report.md").read_text()
    assert "| where | the paper says | tetherdyn finds | verdict |" in rep
    for claim in (
        "63 < i < 117",
        "40 to 63 deg",
        "51.601812",
        "first integral",
        "unstable",
        "Omega_perp",
    ):
        assert claim in rep
    res = json.loads((paper_out / "results.json").read_text())["report"]
    # independent truths behind the numbers: the period scales like Omega/n, the nominal inclination
    # is within 0.1 deg of the paper's, and the forced-attitude frozen orbit keeps e
    assert res["fig2b_loglog_slope"] == pytest.approx(1.0, abs=1e-3)
    assert abs(res["i_nominal_deg"] - 51.601812) < 0.1
    f7 = res["fig7"]["perturber_fixed"]
    assert f7["e_max"] - f7["e_min"] < 1e-9
    # the full model follows the doubly averaged model (same monthly terms)
    full, dbl = res["fig7"]["full_free"], res["fig7"]["orbit_free"]
    assert (
        abs(full["e_max"] - dbl["e_max"]) < 2e-4
        and abs(full["i_min_deg"] - dbl["i_min_deg"]) < 0.02
    )
    assert "![fig7](fig7.png)" in rep
    # the second-order family of Fig. 6 meets the doubly averaged periodic orbit behind
    # Fig. 7's refined design to 0.01 deg, and the refined start holds e better than the first order
    so = _open(paper_out, "fig6_second_order").sel(a_over_R=2.0, root=0)
    i2 = float(so["i_second_deg"].sel(e=0.1, method="nearest"))
    assert abs(i2 - res["i_refined_deg"]) < 0.01
    d = res["fig7_designs"]
    assert d["full_refined_fixed"]["e_dev_max"] < 0.1 * d["full_fixed"]["e_dev_max"]


#: a file outside the repository or a history label (history lives in git and docs/decisions.md)
OUTSIDE_OR_HISTORY = re.compile(r"PHYSICS\.md|\.\./[s]hared|[Ii]ssues? #?\d")


def test_paper_text_names_no_outside_file_and_no_issue(paper_out):
    """report.md, the figures' titles, axis labels and legends (results.json), the data files'
    attributes and the CSV headers name no file outside the repository and no issue number; the
    labels say what each thing is."""
    texts = {p.name: p.read_text() for p in (paper_out / "report.md", paper_out / "results.json")}
    for p in sorted(paper_out.glob("*.nc")):
        ds = _open(paper_out, p.stem)
        texts[p.name] = "\n".join(
            str(a) for v in (ds, *ds.variables.values()) for a in v.attrs.values()
        )
    for p in sorted(paper_out.glob("*.csv")):
        texts[p.name] = p.read_text().split("\n", 1)[0]
    assert len(texts) > 40
    bad = [f"{n}: {m.group(0)!r}" for n, t in texts.items() for m in OUTSIDE_OR_HISTORY.finditer(t)]
    assert not bad, bad
    info = json.loads(texts["results.json"])["figure_info"]
    legends = {t for ax in info["fig7.png"]["axes"] for t in ax["legend"]}
    assert "full model, refined design, monthly mean" in legends, legends
    where = {row[0] for row in _table(texts["report.md"])}
    assert {
        "Fig. 7 (full model, h held)",
        "Fig. 7 (averaging order 2)",
        "Figs. 5, 6 (second order)",
    } <= where, where


# ------------------------------------------------------------------ report.md vs data files
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")


def _open(out, stem):
    with xr.open_dataset(out / f"{stem}.nc") as ds:
        return ds.load()


def _table(rep: str) -> list[list[str]]:
    lines = rep.splitlines()
    k = lines.index("| where | the paper says | tetherdyn finds | verdict |")
    end = lines.index("", k)
    rows = [ln for ln in lines[k:end] if not ln.startswith("| ---")]
    return [[c.strip() for c in ln.strip("|").split(" | ")] for ln in rows[1:]]


def _pools(out) -> dict[str, list[float]]:
    """Per claim (a phrase of the paper's column): the values its row may quote, from the data."""
    rng = _open(out, "inclination_ranges")
    L = rng["length_km"].values
    r = {v: rng[v].values for v in rng.data_vars}
    ranges = [
        *L,
        4,
        0.95,
        *np.concatenate([r[v] for v in r]),
        *np.concatenate([180 - r[v] for v in r]),
    ]
    sv = _open(out, "section_v")
    f7 = {
        k: _open(out, f"fig7_{k}")
        for k in (
            "perturber_fixed",
            "perturber_free",
            "orbit_fixed",
            "orbit_free",
            "full_fixed",
            "full_free",
        )
    }

    def ei(keys):
        v = [0.1, 2, f7["full_fixed"].attrs["days"]]
        for k in keys:
            e, i = f7[k]["e"].values, f7[k]["i_deg"].values
            v += [e.min(), e.max(), e[-1], i.min(), i.max()]
        return v

    def free_orders():
        """max and RMS of the order-1 and order-2 doubly averaged e minus the filtered full e,
        the ratios and the days, from the three data files."""
        full = f7["full_free"]
        tf, ef = full["time"].values, full["e"].values
        v = [full.attrs["days"], 1, 2]
        for k in ("orbit_free", "orbit_free_o2"):
            ds = f7[k] if k in f7 else _open(out, f"fig7_{k}")
            de = np.interp(tf, ds["time"].values, ds["e"].values) - ef
            v += [np.max(np.abs(de)), np.sqrt(np.mean(de**2))]
        v += [v[3] / v[5], v[4] / v[6]]
        return v

    att = f7["full_fixed"].attrs
    sa = _open(out, "fig7_spin_axis")
    t_d, tilt = sa["time"].values / 86400, sa["tilt_deg"].values
    a2 = _open(out, "fig2a_averaged")
    a2f = _open(out, "fig2a_full")
    a2ff = _open(out, "fig2a_full_filtered")
    ph = a2f["phi1_full_deg"].values
    swing = np.max(np.abs((ph - ph[0] + 180) % 360 - 180))
    t_end = a2f["t_full"].values[-1] / 86400
    ref = np.interp(
        a2ff["t_filtered"].values,
        a2["t_avg"].values,
        np.unwrap(np.radians(a2["phi1_averaged_varying_elements_deg"].values)),
    )
    d = (a2ff["phi1_full_filtered_deg"].values - np.degrees(ref) + 180) % 360 - 180
    ref2 = np.interp(
        a2ff["t_filtered"].values,
        a2["t_avg"].values,
        np.unwrap(np.radians(a2["phi1_averaged_order2_varying_elements_deg"].values)),
    )
    d2 = (a2ff["phi1_full_filtered_deg"].values - np.degrees(ref2) + 180) % 360 - 180
    b = _open(out, "fig2b")
    bf = _open(out, "fig2b_full")
    rel = 100 * (bf["period_full_days"].values / bf["period_closed_form_days"].values - 1)
    slope = np.polyfit(
        np.log(b["omega_over_n"].values), np.log(b["period_averaged_days"].values), 1
    )[0]

    def design(key):  # the full-model drift of one Fig. 7 design, from its data file
        ds = _open(out, f"fig7_{key}")
        em, wm = ds["e_earth_mean"].values, ds["argp_earth_mean_deg"].values
        ok = np.isfinite(em)
        a = ds.attrs
        return [
            0.1,
            90,
            a["days"],
            np.max(np.abs(em[ok] - 0.1)),
            em[ok][-1],
            np.max(np.abs(wm[ok] - 90)),
            a["i_refined_deg"],
            a["i_nominal_deg"],
            a["validity_ratio"],
            a.get("osculating_i_deg", 0.0),
        ]

    shifts = [0.1, 40, 2, 0, 1.5]
    for fig_no, a_R in ((5, 1.5), (6, 2.0)):
        so = _open(out, f"fig{fig_no}_second_order")
        sh = so["i_second_deg"].values - so["i_first_deg"].values
        k = int(np.argmin(np.abs(so["e"].values - 0.1)))
        shifts += [np.nanmin(sh), np.nanmax(sh), sh[list(so["a_over_R"].values).index(a_R), k, 0]]

    return {
        "frozen families of the triply": shifts,
        "is a frozen orbit": design("full_paper_fixed"),
        "gives the frozen inclination": design("full_fixed"),
        "exists near the nominal": design("full_refined_fixed"),
        "63 < i < 117": ranges,
        "40 to 63": ranges,
        "broadens": [*L, *r["omega0_i_min_deg"]],
        "lowers the frozen eccentricity": [sv["e_frozen"].shape[0]],
        "raises the frozen semi-major": [sv["a_frozen_over_R"].shape[0]],
        "slightly increases": [*sv["length_km"].values, *sv["omega90_i_deg"].values, 2, 0.1],
        "nominal frozen": [
            att["i_nominal_deg"],
            att["i_nominal_cable100_deg"],
            att["sigma_cable100"],
            100,
            1 / 4,
        ],
        "stays frozen": ei(["perturber_fixed", "orbit_fixed", "full_fixed"]),
        "rotation plane precess": ei(["perturber_free", "full_free"]),
        "with free precession against the full": free_orders(),
        "drift by 90": [600, 28, 0, 90, np.max(tilt[t_d <= 28]), t_d[np.argmax(tilt >= 90)], swing],
        "short-period wiggles": [
            np.sqrt(np.mean(d**2)),
            np.max(np.abs(d)),
            t_end,
            2,
            np.sqrt(np.mean(d2**2)),
            np.max(np.abs(d2)),
        ],
        "averaged attitude period against": [
            *bf["omega_over_n"].values,
            1,
            2,
            *(
                100
                * (
                    bf["period_averaged_o1_days"].values / bf["period_full_filtered_days"].values
                    - 1
                )
            ),
            *(
                100
                * (
                    bf["period_averaged_o2_days"].values / bf["period_full_filtered_days"].values
                    - 1
                )
            ),
        ],
        "drift apart": [
            np.max(
                np.abs(
                    a2["phi1_averaged_constant_elements_deg"].values
                    - a2["phi1_averaged_varying_elements_deg"].values
                )
            ),
            t_end,
        ],
        "grows with Omega_perp": [
            slope,
            np.max(np.abs(b["period_averaged_days"] / b["period_closed_form_days"] - 1)),
            *bf["omega_over_n"].values,
            *rel,
        ],
        "rigid, inextensible rod": _elastic_pool(out),
        "without precession": [0],  # "at i = 0": the case, an input
        "is unstable": [90],  # "phi1 = +90 deg", the case
    }


def _elastic_pool(out) -> list[float]:
    """The elastic-line row's numbers, recomputed here from ``elastic_line.nc``."""
    ds = _open(out, "elastic_line")
    a = ds.attrs
    mean = {
        (m, k): float(ds[f"{m}_{k}"].mean())
        for m in ("elastic", "stretched", "cut")
        for k in ("e", "argp_deg", "i_deg")
    }
    diffs = [
        mean[("elastic", k)] - mean[(m, k)]
        for m in ("stretched", "cut")
        for k in ("e", "argp_deg", "i_deg")
    ]
    return [
        1.5, 40,  # the line as given: 1.5 mm cut to 40 km
        a["cable_mass_kg"], a["stretched_length_km"], a["max_tension_n"], 100 * a["max_strain"],
        a["duration_days"], a["beads"], a["elastic_slack_switches"],
        a["i_refined_stretched_deg"] - a["i_refined_cut_deg"], a["cut_for_40_km_stretched_km"],
        *diffs,
    ]  # fmt: skip


def _matches(text: str, pool: list[float]) -> bool:
    """``text`` (a printed number) equals a pool value to its printed precision."""
    x = abs(float(text))
    if "e" in text.lower():
        mant = text.lower().split("e")[0]
        digits = len(mant.split(".")[1]) if "." in mant else 0
        return any(
            abs(x - abs(v)) <= 0.51 * 10 ** (math.floor(math.log10(abs(v) or 1)) - digits)
            for v in pool
        )
    digits = len(text.split(".")[1]) if "." in text else 0
    return any(abs(x - abs(v)) <= 0.51 * 10**-digits + 1e-12 for v in pool)


def test_report_every_number_matches_the_data_files(paper_out):
    rep = (paper_out / "report.md").read_text()
    rows = _table(rep)
    pools = _pools(paper_out)
    used = set()
    for _where, claim, ours, verdict in rows:
        assert verdict.split(":")[0].split(" ")[0] in ("reproduced", "differs"), (claim, verdict)
        key = next((k for k in pools if k in claim), None)
        nums = NUMBER.findall(re.sub(r"Figs?\. \d+[a-c]?", "", ours))  # figure numbers are names
        if key is None:
            assert not nums, f"no data-file check for the numbers of: {claim}"
            continue
        used.add(key)
        for t in nums:
            assert _matches(t, pools[key]), f"{claim}: {t} is not in the data files"
    assert used == set(pools), set(pools) - used


def test_report_wording_and_citation(paper_out):
    rep = (paper_out / "report.md").read_text()
    assert "Frozen orbits for scientific missions using rotating tethers" in rep
    assert "Urrutxua" in rep and "AAS/AIAA Space Flight Mechanics Meeting, 2012" in rep
    assert "../shared" not in rep
    rows = {r[1]: r[3] for r in _table(rep)}
    slight = next(v for k, v in rows.items() if "slightly" in k)
    assert slight.startswith("differs") and "not slight" in slight
    assert next(v for k, v in rows.items() if "short-period wiggles" in k).startswith("differs")
    assert "fitted" in next(v for k, v in rows.items() if "nominal frozen" in k)
    # the edges quoted in the ranges row and the broadening row are the same numbers
    ours = {r[1]: r[2] for r in _table(rep)}
    lo40 = re.search(
        r"(\d+\.\d+) < i < (\d+\.\d+) deg \(L = 40 km\)",
        next(v for k, v in ours.items() if "63 < i < 117" in k),
    )
    assert lo40.group(1) in next(v for k, v in ours.items() if "broadens" in k)
    rng = _open(paper_out, "inclination_ranges")
    assert float(lo40.group(2)) == pytest.approx(
        float(rng["omega0_i_max_deg"].sel(length_km=40.0)), abs=0.006
    )


def test_paper_data_files_are_cf_complete(paper_out):
    files = sorted(paper_out.glob("*.nc"))
    assert len(files) >= 18
    for f in files:
        with xr.open_dataset(f, decode_times=False) as ds:
            for name, v in {**ds.data_vars, **ds.coords}.items():
                if name in ("case_II", "case_III"):
                    continue
                assert v.attrs.get("units") and v.attrs.get("long_name"), (f.name, name)
                if "deg" in name or name in ("phi1", "phi2", "i_deg"):
                    assert v.attrs["units"] == "deg", (f.name, name)
            assert ds.attrs.get("Conventions", "").startswith("CF-")


def test_figures_fixed_as_listed(paper_out):
    info = json.loads((paper_out / "results.json").read_text())["figure_info"]
    b = info["fig2b.png"]["axes"][0]
    assert b["xscale"] == b["yscale"] == "log" and "log-log" in b["title"]
    a = info["fig2a.png"]["axes"][0]
    assert any("full" in t for t in a["legend"])
    for tag in "abc":
        axes = info[f"fig3{tag}.png"]["axes"]
        assert len(axes) == 2  # the field and its colour bar
        assert any("cos Φ = 0" in t for t in axes[0]["legend"])
    for n in ("fig5.png", "fig6.png"):
        ax = info[n]["axes"]
        assert len(ax) == 5  # two maps, two colour bars, the second-order shift
        text = json.dumps(info[n])
        assert "omega0" not in text and "omega90" not in text and "impact limit" in text
    f7 = info["fig7.png"]["axes"]
    assert len(f7) == 4 and all("months of" in ax["xlabel"] for ax in f7[2:])
    assert sum(ax["n_artists"] for ax in f7) >= 12


@pytest.mark.slow
def test_importing_the_library_does_not_import_matplotlib():
    code = (
        "import tetherdyn, tetherdyn.paper, tetherdyn.frozen, tetherdyn.paper.figures, "
        "tetherdyn.paper.report, tetherdyn.plotting, tetherdyn.plotting.loci, sys; "
        "assert 'matplotlib' not in sys.modules, 'matplotlib imported'"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@pytest.mark.slow
def test_plotting_keeps_the_users_backend(tmp_path):
    """Drawing the paper's maps leaves the selected backend and pyplot's figure list alone."""
    code = f"""
import matplotlib
matplotlib.use("svg")
import matplotlib.pyplot as plt
import numpy as np
from tetherdyn.frozen import SecularModel
from tetherdyn.frozen.maps.loci import locus_fixed_a, locus_fixed_length
from tetherdyn.plotting.loci import plot_loci
m = SecularModel.moon()
e, i = np.linspace(0, 0.5, 6), np.linspace(30, 70, 9)
plot_loci(locus_fixed_length("omega90", m, 40.0, e=e, i_deg=i),
          locus_fixed_a("omega90", m, 3476.0, e=e, i_deg=i),
          {str(tmp_path / "x.png")!r})
assert matplotlib.get_backend().lower() == "svg", matplotlib.get_backend()
assert plt.get_fignums() == []
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "x.png").read_bytes()[:4] == b"\x89PNG"


def test_default_report_says_how_to_get_the_real_moon_section(paper_out):
    from tetherdyn.paper.real_moon import HOW_TO

    text = (paper_out / "report.md").read_text()
    assert HOW_TO in text and "`tetherdyn paper --real-moon`" in HOW_TO
    assert "Fig. 8" not in text.replace(HOW_TO, "") and not (paper_out / "fig8.png").exists()


def test_fig2b_azimuth_of_an_equatorial_orbit_is_measured_from_x():
    """The Fig. 2b period fit uses core.attitude.azimuth_about_normal: on an equatorial orbit (no
    node) the azimuth of h is measured from x instead of being NaN; here h turns about z at a
    known rate, so the azimuth is that rate times t (independent of the fit)."""
    from tetherdyn.environment.bodies import System, moon
    from tetherdyn.models.trajectory import Trajectory
    from tetherdyn.paper.figures import _period_from_azimuth, _relative_azimuth

    t = np.linspace(0.0, 86400.0, 200)
    n, rate, tilt = 1e-3, 2e-5, 0.3
    r = 3476.0 * np.column_stack([np.cos(n * t), np.sin(n * t), 0 * t])
    v = 3476.0 * n * np.column_stack([-np.sin(n * t), np.cos(n * t), 0 * t])
    h = np.column_stack(
        [np.sin(tilt) * np.cos(rate * t), np.sin(tilt) * np.sin(rate * t), np.cos(tilt) + 0 * t]
    )
    tr = Trajectory(t_s=t, r_km=r, v_km_s=v, model="full", system=System(moon()), h=h)
    az = _relative_azimuth(tr)
    np.testing.assert_allclose(az, rate * t, rtol=0, atol=1e-12)
    assert _period_from_azimuth(t, az) == pytest.approx(2 * math.pi / rate, rel=1e-10)
