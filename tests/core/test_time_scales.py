"""Epochs on their time scale: ``Z`` and ``UTC``/``TT``/``TAI`` converted to TDB, never taken as TDB.

``epoch = "2030-01-01T00:00:00Z"`` (UTC, by ISO 8601) was taken as TDB and written as
``epoch_tdb "...Z"``: 69.184 s wrong without a word. The truth here is Astropy's ``Time`` (IERS
leap seconds from astropy-iers-data), the 2017-01-01 leap second and the definition
TT = TAI + 32.184 s.
"""

from __future__ import annotations

import warnings

import pytest

from tetherdyn.core.epochs import epoch_to_tdb, seconds_between, to_tdb
from tetherdyn.core.errors import InputError, NoteWarning

from ..support import cli

CASES = [
    ("2020-01-01T00:00:00", "UTC"),
    ("2016-12-31T23:59:59.5", "UTC"),
    ("2017-01-01T00:00:00", "UTC"),
    ("2030-06-01T12:00:00", "UTC"),
    ("2030-01-01T00:00:00", "TT"),
    ("1990-05-05T05:05:05.5", "TAI"),
    ("2000-01-01T11:58:55.816", "UTC"),
]


@pytest.mark.parametrize("epoch, scale", CASES)
def test_tdb_agrees_with_astropy_to_the_nanosecond(epoch, scale):
    Time = pytest.importorskip("astropy.time").Time
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # ERFA's "dubious year" and our note, past 2028
        want = Time(epoch, scale=scale.lower(), precision=9).tdb.isot
        got = epoch_to_tdb(f"{epoch} {scale}")
    assert abs(seconds_between(want, got)) < 1e-9, (want, got)


def test_z_is_utc_and_leap_seconds_count():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = epoch_to_tdb("2016-12-31T23:59:59Z")
        b = epoch_to_tdb("2017-01-01T00:00:00Z")
    assert seconds_between(a, b) == pytest.approx(2.0, abs=1e-8)  # 23:59:60 lies between
    # TDB - UTC = (TAI - UTC) + 32.184 s + (TDB - TT), |TDB - TT| < 1.7 ms
    assert seconds_between("2020-01-01T00:00:00", epoch_to_tdb("2020-01-01T00:00:00Z")) == (
        pytest.approx(37 + 32.184, abs=1.7e-3)
    )
    assert epoch_to_tdb("2030-01-01T00:00:00") == "2030-01-01T00:00:00"  # TDB as written
    assert epoch_to_tdb("2030-01-01T00:00:00 tdb") == "2030-01-01T00:00:00.000"


def test_a_date_past_the_leap_second_table_is_said():
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        to_tdb("2030-01-01T00:00:00", "UTC")
        to_tdb("2020-01-01T00:00:00", "UTC")
    notes = [str(w.message) for w in seen if issubclass(w.category, NoteWarning)]
    assert len(notes) == 1 and "2030-01-01T00:01:09.18392619 TDB" in notes[0]
    assert not [w for w in seen if not issubclass(w.category, NoteWarning)]  # ERFA's: held


@pytest.mark.parametrize("bad", ["2030-01-01T00:00:00 UT1", "2030-01-01T00:00:00ZZ", 2030])
def test_other_scales_are_refused(bad):
    with pytest.raises(InputError):
        epoch_to_tdb(bad)


def test_julian_date_tdb_refuses_a_z():
    from tetherdyn.environment.ephemeris import julian_date_tdb

    with pytest.raises(InputError, match="is UTC"):
        julian_date_tdb("2030-01-01T00:00:00Z")


SCENARIO = """
[primary]
preset = "moon"
[perturber]
preset = "earth"
ephemeris = "de421"
epoch = "{epoch}"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.6
argp_deg = 90.0
[propagation]
model = "full"
duration_days = 0.05
output_step_s = 3600.0
"""


def test_a_utc_scenario_epoch_is_converted_and_files_say_tdb(tmp_path, capsys):
    import xarray as xr

    (tmp_path / "s.toml").write_text(SCENARIO.format(epoch="2030-01-01T00:00:00Z"))
    code, out, err = cli(
        capsys,
        "propagate",
        tmp_path / "s.toml",
        "--out",
        tmp_path / "o.nc",
        "--oem",
        tmp_path / "o.oem",
    )
    assert code == 0, err
    assert err.startswith(
        "tetherdyn: note: UTC epoch 2030-01-01T00:00:00 is 2030-01-01T00:01:09.18392619 TDB"
    )
    with xr.open_dataset(tmp_path / "o.nc") as ds:
        assert ds.attrs["epoch_tdb"] == "2030-01-01T00:01:09.18392619"
    oem = (tmp_path / "o.oem").read_text()
    assert (
        "TIME_SYSTEM          = TDB" in oem
        and "START_TIME           = 2030-01-01T00:01:09.18392619" in oem
    )


def test_an_opm_on_utc_is_converted(tmp_path):
    from tetherdyn.io.state_input import read_opm_state

    from ..support import ROOT

    opm = (ROOT / "src/tetherdyn/examples/lunar_state.opm").read_text()
    (tmp_path / "u.opm").write_text(opm.replace("TIME_SYSTEM = TDB", "TIME_SYSTEM = UTC"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = read_opm_state(tmp_path / "u.opm", "moon")
    assert seconds_between("2030-03-20T12:00:00.000", s.epoch) == pytest.approx(69.184, abs=2e-3)


def test_an_epoch_option_is_converted_too(capsys):
    code, out, err = cli(
        capsys,
        "frozen",
        "lifetime",
        "--ephemeris",
        "de421",
        "--epoch",
        "2030-01-01T00:00:00Z",
        "--a-km",
        "3476",
        "--e",
        "0.1",
        "--i-deg",
        "50",
    )
    assert code == 0, err
    assert "from 2030-01-01T00:01:09.18392619 TDB" in out
    assert err.startswith("tetherdyn: note: UTC epoch") and err.count("\n") == 1
