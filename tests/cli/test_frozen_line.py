"""``tetherdyn frozen solve | find | lifetime`` with an elastic line: the tools fly the line's
rigid rod stretched at the spin rate (docs/physics.md section 13), which is checked against
the rigid rod of the same stretched length and cable mass (what the line is, up to its mass
distribution) and against the rod of the cut length (what the stretch moves)."""

from __future__ import annotations

import json

import pytest

from ..support import cli, one_line_error

LINE = ["--material", "dyneema-sk78", "--diameter-mm", "1.5"]
SOLVE = ["frozen", "solve", "--argp-deg", "90", "--a-km", "3476", "--e", "0.1", "--json"]


def _json(capsys, *args) -> dict:
    code, out, err = cli(capsys, *args)
    assert code == 0, err
    return json.loads(out)


def test_solve_flies_the_stretched_line(capsys):
    d = _json(capsys, *SOLVE, "--length-km", "40", *LINE)
    ln = d["line"]
    assert ln["length_to_cut_km"] == 40.0 and 40.18 < ln["stretched_length_km"] < 40.25
    rod = _json(
        capsys, *SOLVE, "--length-km", repr(ln["stretched_length_km"]),
        "--cable-mass-kg", repr(ln["cable_mass_kg"]),
    )  # fmt: skip
    cut = _json(capsys, *SOLVE, "--length-km", "40", "--cable-mass-kg", repr(ln["cable_mass_kg"]))
    # the uniform rod of the stretched length: the line's mass distribution alone, ~5e-6 deg
    assert abs(d["i_deg"][0] - rod["i_deg"][0]) < 2e-5
    # the rod of the cut length: the stretch moves the frozen i by ~0.015 deg
    assert 0.01 < d["i_deg"][0] - cut["i_deg"][0] < 0.02


def test_solve_for_the_length_gives_the_length_to_cut(capsys):
    d = _json(capsys, *SOLVE, "--i-deg", "51.7", *LINE)
    (ln,) = d["line"]
    assert d["length_km"] == [ln["stretched_length_km"]] and d["sigma"] == [ln["sigma"]]
    back = _json(capsys, *SOLVE, "--length-km", repr(ln["length_to_cut_km"]), *LINE)
    assert back["i_deg"][0] == pytest.approx(51.7, abs=1e-7)  # the round trip
    assert back["line"]["stretched_length_km"] == pytest.approx(ln["stretched_length_km"], rel=1e-9)


def test_find_and_lifetime_fly_the_stretched_line(capsys):
    find = ["frozen", "find", "--a-km", "3476", "--i-deg", "51.7", "--json"]
    d = _json(capsys, *find, "--length-km", "40", *LINE)
    ln = d["line"]
    rod = _json(
        capsys, *find, "--length-km", repr(ln["stretched_length_km"]),
        "--cable-mass-kg", repr(ln["cable_mass_kg"]),
    )  # fmt: skip
    assert d["orbits"][0]["e"] == pytest.approx(rod["orbits"][0]["e"], abs=1e-5)
    plain = _json(capsys, *find, "--length-km", "40")
    assert d["orbits"][0]["e"] - plain["orbits"][0]["e"] > 1e-3  # longer and lighter-tipped
    life = ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "70", "--json"]
    t = _json(capsys, *life, "--length-km", "40", *LINE)
    t_rod = _json(
        capsys, *life, "--length-km", repr(ln["stretched_length_km"]),
        "--cable-mass-kg", repr(ln["cable_mass_kg"]),
    )  # fmt: skip
    assert t["lifetime_days"] == pytest.approx(t_rod["lifetime_days"], rel=1e-3)
    assert t["line"]["length_to_cut_km"] == 40.0


def test_a_faster_spin_stretches_the_line_more(capsys):
    args = [*SOLVE, "--length-km", "40", *LINE]
    slow = _json(capsys, *args, "--spin-period-s", "900")["line"]
    fast = _json(capsys, *args, "--spin-period-s", "450")["line"]
    # the stretch goes as Omega^2 (docs/physics.md section 13): 4x from 900 s to 450 s
    assert (fast["stretched_length_km"] - 40) / (slow["stretched_length_km"] - 40) == (
        pytest.approx(4.0, rel=0.02)
    )


@pytest.mark.parametrize(
    "args, match",
    [
        (["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "70", "--length-km",
          "40", "--map", "m", *LINE], "drop --map"),
        ([*SOLVE, "--length-km", "40", "--cable-mass-kg", "20", *LINE], "disagrees"),
        ([*SOLVE, "--length-km", "0", *LINE], "its cut length"),
        ([*SOLVE, "--length-km", "40", "--spin-period-s", "60", *LINE], "the line breaks"),
    ],
)  # fmt: skip
def test_a_line_misused_is_one_line(args, match, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, *args)
    assert code == 2, err
    one_line_error(err)
    assert match in err, err
    assert list(tmp_path.iterdir()) == []
