"""`tetherdyn paper --quick`: every figure is made, rendered and labelled, and report.md compares numbers."""

import json
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

FIGURES = ["fig2a", "fig2b", "fig3a", "fig3b", "fig3c", "fig5", "fig6", "fig7"]


@pytest.fixture(scope="module")
def paper_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    r = subprocess.run([sys.executable, "-m", "tetherdyn", "paper", "--out", str(out), "--quick", "--no-progress"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return out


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
    for stem in ["fig2a_full", "fig2a_averaged", "fig2b", "fig3a", "fig3b", "fig3c", "fig5_fixed_length",
                 "fig5_fixed_a", "fig6_fixed_length", "fig6_fixed_a", "fig7_full_free", "fig7_perturber_fixed"]:
        assert (paper_out / f"{stem}.nc").stat().st_size > 0
        assert (paper_out / f"{stem}.csv").read_text().count("\n") > 3


def test_report_puts_paper_claims_beside_our_numbers(paper_out):
    rep = (paper_out / "report.md").read_text()
    assert "| where | the paper says | tetherdyn finds |" in rep
    for claim in ("63 < i < 117", "40 to 63 deg", "51.601812", "first integral", "unstable", "Omega_perp"):
        assert claim in rep
    res = json.loads((paper_out / "results.json").read_text())
    # independent truths behind the numbers: the period scales like Omega/n, the nominal frozen inclination
    # is within 0.1 deg of the paper's, and the forced-attitude frozen orbit keeps e
    assert res["fig2b"]["loglog_slope"] == pytest.approx(1.0, abs=1e-3)
    assert abs(res["fig7"]["i_nominal_deg"] - 51.601812) < 0.1
    f7 = res["fig7"]["perturber_fixed"]
    assert f7["e_max"] - f7["e_min"] < 1e-9
    # the full model follows the doubly averaged model (same monthly terms)
    full, dbl = res["fig7"]["full_free"], res["fig7"]["orbit_free"]
    assert abs(full["e_max"] - dbl["e_max"]) < 2e-4 and abs(full["i_min_deg"] - dbl["i_min_deg"]) < 0.02
    assert "![fig7](fig7.png)" in rep
