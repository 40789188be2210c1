"""Starts from a Cartesian state, a CCSDS OPM or the first state of an OEM:
frames converted to the integration frame; OEM out -> OEM in gives the same start."""

from __future__ import annotations

import numpy as np
import pytest

from tetherdyn import InputError
from tetherdyn.core.frames import pole_rotation
from tetherdyn.workflows.runner import run_scenario, scenario_initial_state
from tetherdyn.workflows.scenario import dumps, load, loads

R_ICRF = pole_rotation(269.9949, 66.5392)  # Moon mean-equator axes -> ICRF axes

BASE = """
[primary]
preset = "moon"
[orbit]
{orbit}
[tether]
length_km = 20.0
spin_period_s = 600.0
phi1_deg = 5.0
phi2_deg = 10.0
[propagation]
model = "full"
duration_days = 0.05
output_step_s = 600.0
rtol = 1e-12
"""
ELEMENTS = (
    "a_km = 3476.0\ne = 0.1\ni_deg = 50.0\n"
    "raan_deg = 20.0\nargp_deg = 60.0\nmean_anomaly_deg = 30.0"
)


def _write(tmp_path, name, orbit, extra=""):
    p = tmp_path / name
    p.write_text(BASE.format(orbit=orbit) + extra)
    return p


@pytest.mark.parametrize("frame", ["ICRF", "native"])
def test_oem_out_oem_in_same_start(tmp_path, frame):
    """Propagate, export an OEM, start a new run from its first state: the same start (to one
    rounding of the ICRF rotation and back; bit for bit in the native frame), the same epoch,
    and the same trajectory."""
    sc = load(_write(tmp_path, "a.toml", ELEMENTS))
    tr = run_scenario(sc)
    tr.to_oem(tmp_path / "a.oem", frame=frame)
    sc2 = load(_write(tmp_path, "b.toml", 'kind = "oem"\nfile = "a.oem"'))
    s0, s1 = scenario_initial_state(sc), scenario_initial_state(sc2)
    if frame == "native":
        assert np.array_equal(s1.r_km, s0.r_km) and np.array_equal(s1.v_km_s, s0.v_km_s)
    else:
        assert (
            np.max(np.abs(s1.r_km - s0.r_km)) < 2e-12
            and np.max(np.abs(s1.v_km_s - s0.v_km_s)) < 2e-15
        )
    assert np.array_equal(s1.u, s0.u) and np.array_equal(s1.w, s0.w)
    assert sc2.orbit.a_km == pytest.approx(3476.0, rel=1e-13) and sc2.orbit.i_deg == pytest.approx(
        50.0, abs=1e-11
    )
    tr2 = run_scenario(sc2)
    assert tr2.epoch.startswith("2030-01-01T00:00:00")
    assert np.max(np.abs(tr2.r_km - tr.r_km)) < 1e-6  # 1 mm after 0.05 days


def test_cartesian_frames(tmp_path):
    r, v = np.array([1200.0, -2500.5, 2100.25]), np.array([0.9, 0.6, -0.75])
    orbit = f'kind = "cartesian"\nr_km = {r.tolist()}\nv_km_s = {v.tolist()}\nframe = "native"'
    s_nat = scenario_initial_state(load(_write(tmp_path, "n.toml", orbit)))
    assert np.array_equal(s_nat.r_km, r) and np.array_equal(s_nat.v_km_s, v)
    s_icrf = scenario_initial_state(
        load(_write(tmp_path, "i.toml", orbit.replace("native", "icrf")))
    )
    assert np.allclose(R_ICRF @ s_icrf.r_km, r, rtol=0, atol=1e-12)
    assert np.allclose(R_ICRF @ s_icrf.v_km_s, v, rtol=0, atol=1e-15)
    # saved and loaded again: the same scenario, the state as given (not converted) in the file
    sc = load(tmp_path / "i.toml")
    assert loads(dumps(sc)) == sc
    import tomllib

    assert tomllib.loads(dumps(sc))["orbit"] == {
        "kind": "cartesian",
        "r_km": r.tolist(),
        "v_km_s": v.tolist(),
        "frame": "icrf",
    }


OPM = """CCSDS_OPM_VERS = 2.0
COMMENT a hand-written OPM in the layout of CCSDS 502.0-B-2 (units in brackets, comments)
CREATION_DATE = 2029-12-31T00:00:00
ORIGINATOR = TEST
OBJECT_NAME = TETHER
OBJECT_ID = 2030-001A
CENTER_NAME = MOON
REF_FRAME = ICRF
TIME_SYSTEM = TDB
COMMENT State vector
EPOCH = 2030-032T06:00:00.250
X = 1.2000000000000000e+03 [km]
Y = -2500.5 [km]
Z = 2100.25 [km]
X_DOT = 0.9 [km/s]
Y_DOT = 0.6 [km/s]
Z_DOT = -0.75 [km/s]
COMMENT Keplerian elements (ignored: the state vector is the start)
SEMI_MAJOR_AXIS = 9999.0 [km]
ECCENTRICITY = 0.5
"""


def test_opm_state_and_epoch(tmp_path):
    (tmp_path / "s.opm").write_text(OPM)
    sc = load(_write(tmp_path, "o.toml", 'kind = "opm"\nfile = "s.opm"'))
    s0 = scenario_initial_state(sc)
    assert np.allclose(R_ICRF @ s0.r_km, [1200.0, -2500.5, 2100.25], rtol=0, atol=1e-12)
    assert np.allclose(R_ICRF @ s0.v_km_s, [0.9, 0.6, -0.75], rtol=0, atol=1e-15)
    assert sc.orbit.state.epoch == "2030-02-01T06:00:00.250"  # day of year 32
    tr = run_scenario(sc)
    assert tr.epoch == "2030-02-01T06:00:00.250" and tr.date_tdb(600.0) == "2030-02-01T06:10:00.250"
    assert tr.to_dataset().attrs["epoch_tdb"] == "2030-02-01T06:00:00.250"


def test_opm_is_valid_for_ccsds_ndm(tmp_path):
    """The OPM of the test is a valid message for an independent parser (ccsds-ndm)."""
    pytest.importorskip("ccsds_ndm")
    from ccsds_ndm.ndm_io import NdmIo

    (tmp_path / "s.opm").write_text(OPM)
    msg = NdmIo().from_path(str(tmp_path / "s.opm"))
    sv = msg.body.segment.data.state_vector
    assert (sv.x.value, sv.y.value, sv.z.value) == (1200.0, -2500.5, 2100.25)


def test_de421_takes_the_state_epoch(tmp_path):
    (tmp_path / "s.opm").write_text(OPM)
    extra = '\n[perturber]\npreset = "earth"\nephemeris = "de421"\n'
    sc = load(_write(tmp_path, "d.toml", 'kind = "opm"\nfile = "s.opm"', extra))
    assert sc.perturber.epoch == "2030-02-01T06:00:00.250"
    bad = extra + 'epoch = "2030-01-01T00:00:00"\n'
    with pytest.raises(InputError, match="differs from the epoch"):
        load(_write(tmp_path, "e.toml", 'kind = "opm"\nfile = "s.opm"', bad))


@pytest.mark.parametrize(
    "edit, message",
    [
        (("CENTER_NAME = MOON", "CENTER_NAME = EARTH"), "not the primary"),
        (("TIME_SYSTEM = TDB", "TIME_SYSTEM = UT1"), "cannot be converted to TDB"),
        (("REF_FRAME = ICRF", "REF_FRAME = EME2000"), "not supported"),
        (("X = 1.2000000000000000e+03 [km]", "X = 1200.0 [m]"), r"\[km\]"),
        (("Z_DOT = -0.75 [km/s]\n", ""), "lacks Z_DOT"),
        (("X_DOT = 0.9 [km/s]", "X_DOT = 9.0 [km/s]"), "elliptic"),
    ],
)
def test_bad_opm(tmp_path, edit, message):
    (tmp_path / "s.opm").write_text(OPM.replace(*edit))
    with pytest.raises(InputError, match=message):
        load(_write(tmp_path, "o.toml", 'kind = "opm"\nfile = "s.opm"'))


CART = 'kind = "cartesian"\nr_km = [3000.0, 0.0, 0.0]\nv_km_s = [0.0, 1.2, 0.0]'


@pytest.mark.parametrize(
    "orbit, message",
    [
        ('kind = "opm"\nfile = "missing.opm"', "cannot read"),
        ('kind = "oem"', "needs file"),
        (
            'kind = "cartesian"\nr_km = [3000.0, 0.0]\nv_km_s = [0.0, 1.2, 0.0]',
            "r_km = \\[x, y, z\\]",
        ),
        (
            CART + "\na_km = 3000.0",
            "takes no a_km",
        ),
        (
            CART + '\nframe = "eme2000"',
            "frame",
        ),
        ('kind = "cartesian"\nr_km = [1000.0, 0.0, 0.0]\nv_km_s = [0.0, 2.2, 0.0]', "below"),
        (ELEMENTS + "\nr_km = [3000.0, 0.0, 0.0]", "only with kind"),
    ],
)
def test_bad_orbit_tables(tmp_path, orbit, message):
    with pytest.raises(InputError, match=message):
        load(_write(tmp_path, "x.toml", orbit))


@pytest.mark.slow
def test_oem_written_by_orekit_starts_the_same(tmp_path):
    """A foreign producer: Orekit parses our OEM and writes it again with its own KVN writer;
    starting from Orekit's file gives the start (and epoch) of starting from ours, to one ulp."""
    from ..orekit_oracle import orekit_or_skip

    orekit_or_skip()
    from java.lang import StringBuilder
    from org.orekit.data import DataSource
    from org.orekit.files.ccsds.ndm import ParserBuilder, WriterBuilder
    from org.orekit.files.ccsds.utils.generation import KvnGenerator

    sc = load(_write(tmp_path, "a.toml", ELEMENTS))
    run_scenario(sc).to_oem(tmp_path / "ours.oem")
    oem = ParserBuilder().buildOemParser().parseMessage(DataSource(str(tmp_path / "ours.oem")))
    text = StringBuilder()
    gen = KvnGenerator(text, 25, "orekit.oem", 86400.0, 0)
    WriterBuilder().buildOemWriter().writeMessage(gen, oem)
    gen.close()
    (tmp_path / "orekit.oem").write_text(str(text.toString()))
    ours = load(_write(tmp_path, "b.toml", 'kind = "oem"\nfile = "ours.oem"'))
    theirs = load(_write(tmp_path, "c.toml", 'kind = "oem"\nfile = "orekit.oem"'))
    a, b = theirs.orbit.state, ours.orbit.state
    assert (a.frame, a.epoch) == (b.frame, b.epoch) == ("icrf", "2030-01-01T00:00:00.000")
    # Orekit keeps SI metres and divides by 1000 on output: one ulp at most
    for x, y in ((a.r_km, b.r_km), (a.v_km_s, b.v_km_s)):
        assert np.max(np.abs(np.subtract(x, y)) / np.abs(y)) <= 2.3e-16
