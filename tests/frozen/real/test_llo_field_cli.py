"""``frozen lifetime --ephemeris`` and ``frozen refine`` with ``--field grgm1200a``: the field's
zonals and GM reach the model (a different answer than LP165P's at the same degree; the JSON says
which field), and misuse is a one-line error."""

from __future__ import annotations

import json

import pytest

from tetherdyn.cli import main


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


LIFETIME = (
    "frozen", "lifetime", "--ephemeris", "de421", "--epoch", "2030-01-01T00:00:00",
    "--a-km", "1838", "--e", "0.01", "--argp-deg", "90", "--i-deg", "40", "--length-km", "0",
    "--max-days", "200", "--zonal-degree", "30", "--json",
)  # fmt: skip


@pytest.mark.slow
def test_lifetime_takes_grails_zonals(capsys):
    code, out, err = _run(capsys, *LIFETIME, "--field", "grgm1200a")
    assert code == 0, err
    grail = json.loads(out)
    code, out, err = _run(capsys, *LIFETIME, "--field", "lp165p")
    assert code == 0, err
    lp = json.loads(out)
    assert grail["field"] == "grgm1200a" and grail["zonal_degree"] == 30
    assert 0 < grail["lifetime_days"] < 200 and 0 < lp["lifetime_days"] < 200
    assert grail["lifetime_days"] != pytest.approx(lp["lifetime_days"], rel=1e-3)


def test_field_options_misused_are_one_line_errors(capsys):
    code, _, err = _run(
        capsys, "frozen", "lifetime", "--field", "grgm1200a", "--a-km", "1838", "--e", "0.01",
        "--argp-deg", "90", "--i-deg", "40",
    )  # fmt: skip
    assert code == 2 and err.count("\n") == 1 and "--ephemeris" in err
    code, _, err = _run(capsys, *LIFETIME, "--field", "egm2008")
    assert code == 2


@pytest.mark.slow
def test_refine_takes_grails_zonals(capsys):
    base = ("frozen", "refine", "--a-km", "3476", "--e", "0.1", "--argp-deg", "90",
            "--length-km", "40", "--zonal-degree", "4", "--json")  # fmt: skip
    code, out, err = _run(capsys, *base, "--field", "grgm1200a")
    assert code == 0, err
    grail = json.loads(out)
    code, out, err = _run(capsys, *base)
    lp = json.loads(out)
    assert grail["field"] == "grgm1200a" and grail["zonal_degree"] == 4
    assert grail["i_deg"] != pytest.approx(lp["i_deg"], abs=1e-6)
    assert abs(grail["i_deg"] - lp["i_deg"]) < 1.0  # two solutions of one Moon
