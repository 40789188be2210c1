"""The elastic line in scenarios, the runner, the writers and the CLI (tether modes, frozen).

Truths: the scenario round trip (load(save) == load), the derived cable mass rho A L0, the rigid
models flying the stretched length the closed form gives, every rigid column kept, netCDF
segment tensions equal to the end tensions at the ends, the ``tether modes`` JSON keys exactly as
documented, and the refined inclination of the stretched line against the rigid rod of the
same stretched length (the stretch, not the mass distribution, moves the design).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

from tetherdyn.io.trajectory_csv import CSV_COLUMNS
from tetherdyn.tether.elastic import StretchedTether
from tetherdyn.workflows import scenario as scn
from tetherdyn.workflows.runner import model_of, run_scenario

from ..support import BASE, cli, files_in, one_line_error

LINE = 'material = "dyneema-sk78"\ndiameter_mm = 1.5\n'


def _scenario(extra: str = "", days: float = 0.02, **replace) -> str:
    text = BASE.replace("[tether]\n", "[tether]\n" + LINE + extra, 1)
    text = text.replace("duration_days = 0.2", f"duration_days = {days}")
    for a, b in replace.items():
        text = text.replace(a, b)
    return text


def test_scenario_keys_round_trip_and_derived_mass():
    sc = scn.loads(_scenario('model = "elastic"\nbeads = 4\ndamping_ratio = 0.05\n'))
    assert sc.tether.material == "dyneema-sk78" and sc.tether.beads == 4
    assert model_of(sc) == "elastic"
    assert scn.loads(scn.dumps(sc)) == sc
    line = sc.tether.elastic()
    assert math.isclose(line.cable_mass_kg, 975.0 * math.pi * 0.75e-3**2 * 10e3, rel_tol=1e-14)
    t = sc.make_tether()
    assert isinstance(t, StretchedTether) and t.cut_length_km == 10.0
    assert math.isclose(t.length_km, line.steady().stretched_length_m * 1e-3, rel_tol=1e-15)
    # the rigid default with a line: the stretched rod, not the elastic model
    rigid = scn.loads(_scenario())
    assert model_of(rigid) == "full" and isinstance(rigid.make_tether(), StretchedTether)
    assert scn.loads(scn.dumps(rigid)) == rigid
    # without a line nothing changes: the plain rod, and no new keys written
    plain = scn.loads(BASE)
    assert type(plain.make_tether()).__name__ == "Tether"
    assert set(plain.to_dict()["tether"]) == {
        "length_km", "mass1_kg", "mass2_kg", "cable_mass_kg", "spin_period_s",
        "phi1_deg", "phi2_deg", "phi3_deg",
    }  # fmt: skip
    # a custom line
    custom = scn.loads(
        BASE.replace("[tether]\n", "[tether]\nyoung_modulus_gpa = 90.0\ndensity_kg_m3 = 1400.0\n"
                     "diameter_mm = 2.0\n", 1)
    )  # fmt: skip
    assert custom.tether.elastic().cable.material.young_modulus_gpa == 90.0
    assert scn.loads(scn.dumps(custom)) == custom
    # a sweep can switch the model
    assert model_of(sc.with_value("tether.model", "rigid")) == "full"


def test_elastic_run_writes_every_rigid_column_and_the_line(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(_scenario('model = "elastic"\nbeads = 4\n', days=0.02))
    code, out, err = cli(capsys, "propagate", "s.toml", "--out", "o.nc", "--csv", "o.csv")
    assert code == 0, err
    assert out.startswith("elastic:") and "slack: 0 times" in out
    with xr.open_dataset(tmp_path / "o.nc", decode_times=False) as ds:
        T = ds["segment_tension_n"].values
        assert T.shape == (ds.sizes["time"], 5)
        # the end masses' share of the end segments' pull (the nodes carry half a segment)
        m = ds["node_mass_kg"].values
        assert np.allclose(T[:, 0] * 500.0 / m[0], ds["tension1"].values)
        assert np.allclose(T[:, -1] * 500.0 / m[-1], ds["tension2"].values)
        assert ds["bead_position_km"].shape == (ds.sizes["time"], 6, 3)
        # the nodes' mass-weighted positions are the CoM: zero relative to it
        assert np.abs(np.einsum("n,tnk->tk", m, ds["bead_position_km"].values)).max() < 1e-9
        assert ds.attrs["tether_model"] == "elastic" and ds.attrs["tether_cut_length_km"] == 10.0
        assert ds.attrs["stats_slack_switches"] == 0
        L = ds["length_km"].values
        assert np.all(np.abs(L - 10.0) < 0.02) and np.all(L > 10.0)  # stretched, ~0.3 %
    header = (tmp_path / "o.csv").read_text().splitlines()[0].split(",")
    assert header == CSV_COLUMNS and header[-1] == "length_km"


def test_rigid_run_writes_its_constant_length(tmp_path):
    tr = run_scenario(scn.loads(_scenario(days=0.01)))
    assert tr.model == "full" and np.all(tr.length_km() == tr.tether.length_km)
    assert tr.tether.length_km > 10.0  # the stretched line
    point = run_scenario(scn.loads(BASE.replace("length_km = 10.0", "length_km = 0.0")))
    assert np.all(np.isnan(point.length_km()))


@pytest.mark.parametrize(
    "extra, match",
    [
        ('model = "elastic"\nbeads = 0\n', "beads must lie in 1..256"),
        ('model = "elastic"\nbeads = 1000000\n', "beads must lie in 1..256"),
        ("cable_mass_kg = 20.0\n", r"disagrees .* by \+16"),
        ("cable_mass_kg = 0.0\n", r"cable_mass_kg = 0 kg disagrees with the 17.23 kg"),
        ('model = "elastic"\ndamping_ratio = -0.1\n', r"damping_ratio must lie in \[0, 10\]"),
    ],
)
def test_bad_line_is_one_line_and_writes_nothing(extra, match, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(_scenario(extra))
    code, _, err = cli(capsys, "propagate", "s.toml", "--csv", "s.csv")
    assert code == 2
    one_line_error(err)
    assert __import__("re").search(match, err), err
    assert files_in(tmp_path) == {"s.toml"}


MODES = [
    "tether", "modes", "--length-km", "40", "--mass1-kg", "500", "--mass2-kg", "500",
    "--spin-period-s", "600", "--material", "dyneema-sk78", "--diameter-mm", "1.5",
]  # fmt: skip


def test_tether_modes_json_keys_exactly(capsys):
    code, out, err = cli(capsys, *MODES, "--a-km", "3476", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert list(d) == [
        "spin_rate_rad_s", "cable_mass_kg", "stretched_length_km", "max_tension_n", "max_strain",
        "out_of_plane_rad_s", "in_plane_rad_s", "axial_rad_s", "resonances",
    ]  # fmt: skip
    W = 2 * math.pi / 600
    assert d["out_of_plane_rad_s"][0] == pytest.approx(W, rel=1e-9)  # the rigid tilt
    assert d["out_of_plane_rad_s"][1] > 5 * W  # the first flexible mode, far above
    assert all(np.diff(d["in_plane_rad_s"]) > 0) and all(np.diff(d["axial_rad_s"]) > 0)
    assert d["resonances"] == []
    code, out, _ = cli(capsys, *MODES, "--beads", "8", "--json")
    b = json.loads(out)
    assert len(b["out_of_plane_rad_s"]) == 9 and len(b["axial_rad_s"]) == 9
    assert b["resonances"] is None  # no orbit given: not checked


def test_tether_modes_warns_near_a_resonance(capsys):
    # light end masses (2 kg on a 69 kg line): the n = 2 out-of-plane mode near 2 (Omega - n)
    args = [a if a != "500" else "2" for a in MODES]
    code, out, _ = cli(capsys, *args, "--a-km", "3476")
    assert code == 0
    assert "warning" in out and "2(Omega-n)" in out


@pytest.mark.parametrize(
    "change, match",
    [
        (("--diameter-mm", "0.3"), "the line breaks: strain .* exceeds the breaking strain .* by"),
        (("--diameter-mm", "0.1"), "the line breaks: .* exceeded by a factor"),
        (("--material", "nylon"), "unknown tether material"),
        (("--diameter-mm", "-1"), "--diameter-mm"),
    ],
)
def test_tether_modes_bad_input(change, match, capsys):
    args = list(MODES)
    args[args.index(change[0]) + 1] = change[1]
    code, _, err = cli(capsys, *args)
    assert code == 2
    one_line_error(err)
    assert __import__("re").search(match, err), err


@pytest.mark.slow
def test_frozen_refine_reports_the_stretch_and_the_length_to_cut(capsys):
    base = [
        "frozen", "refine", "--argp-deg", "90", "--a-km", "3476", "--e", "0.1",
        "--zonal-degree", "2", "--json",
    ]  # fmt: skip
    code, out, err = cli(capsys, *base, "--length-km", "40", *MODES[10:14])
    assert code == 0, err
    d = json.loads(out)
    assert d["length_to_cut_km"] == 40.0 and 40.18 < d["stretched_length_km"] < 40.25
    # the rigid rod of the same stretched length and cable mass: the stretch is what moves i
    code, out, _ = cli(
        capsys, *base, "--length-km", str(d["stretched_length_km"]),
        "--cable-mass-kg", str(d["cable_mass_kg"]),
    )  # fmt: skip
    r = json.loads(out)
    assert abs(r["i_deg"] - d["i_deg"]) < 2e-4  # the mass distribution: below 1e-4 deg
    code, out, _ = cli(
        capsys, *base, "--length-km", "40", "--cable-mass-kg", str(d["cable_mass_kg"])
    )
    cut = json.loads(out)
    assert 0.01 < d["i_deg"] - cut["i_deg"] < 0.02  # the stretch: ~0.014 deg


def test_a_sweep_switches_the_tether_model(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "base.toml").write_text(_scenario("beads = 2\n", days=0.01))
    (tmp_path / "sweep.toml").write_text(
        'base = "base.toml"\n[grid]\n"tether.model" = ["rigid", "elastic"]\n'
        '[outputs]\nquantities = ["i_deg", "spin_rate_rad_s"]\nstats = ["final"]\n'
    )
    code, _, err = cli(capsys, "sweep", "sweep.toml", "--out", "sw.nc", "--workers", "1")
    assert code == 0, err
    with xr.open_dataset(tmp_path / "sw.nc") as ds:
        assert list(ds["termination"].values) == ["end", "end"]
        i = ds["i_deg_final"].values
        assert abs(i[0] - i[1]) < 1e-4  # the elastic line flies as its stretched rod, briefly
