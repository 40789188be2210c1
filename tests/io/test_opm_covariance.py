"""The covariance block of an OPM start: read as Orekit and ccsds-ndm read it, turned from RTN
to inertial axes as Orekit turns it (LOFType.QSW_INERTIAL), the injection covariance of a
dispersion file without [injection]; a bad block is a one-line error."""

from __future__ import annotations

import numpy as np
import pytest

from tests.orekit_oracle import orekit_or_skip
from tetherdyn import InputError
from tetherdyn.core.frames import mean_equator_to_icrf
from tetherdyn.io.state_input import read_opm_state
from tetherdyn.workflows.dispersions import injection_in_frame, loads_dispersions, resolve
from tetherdyn.workflows.runner import scenario_initial_state
from tetherdyn.workflows.scenario import load

# the covariance of the example messages of the CCSDS ODM standard (502.0-B-2), lower
# triangle row by row (km**2, km**2/s, km**2/s**2), with a Moon-centred state
COVARIANCE = """CX_X = 3.331349476038534e-04
CY_X = 4.618927349220216e-04
CY_Y = 6.782421679971363e-04
CZ_X = -3.070007847730449e-04
CZ_Y = -4.221234189514228e-04
CZ_Z = 3.231931992380369e-04
CX_DOT_X = -3.349365033922630e-07
CX_DOT_Y = -4.686084221046758e-07
CX_DOT_Z = 2.484949578400095e-07
CX_DOT_X_DOT = 4.296022805587290e-10
CY_DOT_X = -2.211832501084875e-07
CY_DOT_Y = -2.864186892102733e-07
CY_DOT_Z = 1.798098699846038e-07
CY_DOT_X_DOT = 2.608899201686016e-10
CY_DOT_Y_DOT = 1.767514756338532e-10
CZ_DOT_X = -3.041346050686871e-07
CZ_DOT_Y = -4.989496988610662e-07
CZ_DOT_Z = 3.540310904497689e-07
CZ_DOT_X_DOT = 1.869263192954590e-10
CZ_DOT_Y_DOT = 1.008862586240695e-10
CZ_DOT_Z_DOT = 6.224444338635500e-10
"""
OPM = f"""CCSDS_OPM_VERS = 2.0
CREATION_DATE = 2029-12-31T00:00:00
ORIGINATOR = TEST
OBJECT_NAME = TETHER
OBJECT_ID = 2030-001A
CENTER_NAME = MOON
REF_FRAME = ICRF
TIME_SYSTEM = TDB
EPOCH = 2030-032T06:00:00.250
X = 1200.0 [km]
Y = -2500.5 [km]
Z = 2100.25 [km]
X_DOT = 0.9 [km/s]
Y_DOT = 0.6 [km/s]
Z_DOT = -0.75 [km/s]
COMMENT the covariance, in the RTN axes of the state
COV_REF_FRAME = RTN
{COVARIANCE}"""
SCENARIO = """[primary]
preset = "moon"
[orbit]
kind = "opm"
file = "s.opm"
[tether]
length_km = 10.0
[propagation]
model = "full"
duration_days = 0.1
output_step_s = 600.0
"""


def _lower(text: str) -> np.ndarray:
    vals = [float(line.split("=")[1]) for line in text.strip().splitlines()]
    P, k = np.zeros((6, 6)), 0
    for i in range(6):
        for j in range(i + 1):
            P[i, j] = P[j, i] = vals[k]
            k += 1
    return P


def _orekit_covariance(path, lof: bool):
    """Orekit's reading of the OPM's covariance (km, km/s), as given, or turned from its LOF
    (QSW_INERTIAL: RTN axes taken as inertial) into the state's ICRF axes."""
    orekit_or_skip()
    from org.orekit.data import DataSource
    from org.orekit.files.ccsds.ndm import ParserBuilder
    from org.orekit.frames import LOFType
    from org.orekit.propagation import StateCovariance

    opm = ParserBuilder().buildOpmParser().parseMessage(DataSource(str(path)))
    M = opm.getData().getCovarianceBlock().getCovarianceMatrix()
    if lof:
        orbit = opm.generateCartesianOrbit()
        cov = StateCovariance(M, orbit.getDate(), LOFType.QSW_INERTIAL)
        M = cov.changeCovarianceFrame(orbit, orbit.getFrame()).getMatrix()
    return np.array([[M.getEntry(i, j) for j in range(6)] for i in range(6)]) * 1e-6  # m -> km


def test_covariance_block_read_as_orekit_and_ccsds_ndm_read_it(tmp_path):
    path = tmp_path / "s.opm"
    path.write_text(OPM)
    s = read_opm_state(path, "moon")
    P = np.array(s.covariance)
    assert s.covariance_frame == "rtn"
    assert np.array_equal(P, _lower(COVARIANCE))  # the numbers as written
    assert np.allclose(P, _orekit_covariance(path, lof=False), rtol=1e-15, atol=0)
    pytest.importorskip("ccsds_ndm")
    from ccsds_ndm.ndm_io import NdmIo

    cm = NdmIo().from_path(str(path)).body.segment.data.covariance_matrix
    assert cm.cx_x.value == P[0, 0] and cm.cz_dot_y.value == P[5, 1]
    assert cm.cz_dot_z_dot.value == P[5, 5]


def test_rtn_covariance_turned_to_inertial_as_orekit_turns_it(tmp_path):
    """The RTN block in the integration frame (our rtn_basis of the state), turned to ICRF axes,
    equals Orekit's QSW_INERTIAL -> ICRF transformation of the same block."""
    path = tmp_path / "s.opm"
    path.write_text(OPM)
    (tmp_path / "o.toml").write_text(SCENARIO)
    sc = load(tmp_path / "o.toml")
    s0 = scenario_initial_state(sc)
    P_rtn, frame = sc.orbit.state.covariance_in_integration_frame("moon")
    assert frame == "rtn"
    from tetherdyn.workflows.dispersions import InjectionSpec

    P_int = injection_in_frame(InjectionSpec("rtn", P_rtn), s0.r_km, s0.v_km_s)
    R = mean_equator_to_icrf("moon")
    B = np.zeros((6, 6))
    B[:3, :3] = B[3:, 3:] = R
    P_icrf = B @ P_int @ B.T
    ref = _orekit_covariance(path, lof=True)
    assert np.max(np.abs(P_icrf - ref)) < 1e-12 * np.max(np.abs(ref))


def test_opm_covariance_is_the_injection_without_an_injection_table(tmp_path):
    (tmp_path / "s.opm").write_text(OPM.replace("COV_REF_FRAME = RTN", "COV_REF_FRAME = ICRF"))
    (tmp_path / "o.toml").write_text(SCENARIO)
    sc = load(tmp_path / "o.toml")
    s0 = scenario_initial_state(sc)
    disp = resolve(loads_dispersions("[tether]\nlength_sigma_km = 0.01\n"), sc, s0.r_km, s0.v_km_s)
    assert disp.injection.source == "OPM" and disp.injection.frame == "inertial"
    R = mean_equator_to_icrf("moon")  # ICRF axes -> the integration frame: R^T P R
    B = np.zeros((6, 6))
    B[:3, :3] = B[3:, 3:] = R.T
    assert np.allclose(disp.injection_covariance, B @ _lower(COVARIANCE) @ B.T, rtol=1e-13, atol=0)
    # a dispersion file's own [injection] wins over the OPM's
    own = resolve(
        loads_dispersions("[injection]\nposition_sigma_km = [0.1, 0.1, 0.1]\n"),
        sc,
        s0.r_km,
        s0.v_km_s,
    )
    assert own.injection.source == "sigmas"


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("CZ_DOT_Z_DOT = 6.224444338635500e-10\n", ""), "needs all 21.*CZ_DOT_Z_DOT"),
        (("COV_REF_FRAME = RTN", "COV_REF_FRAME = TNW"), "COV_REF_FRAME.*not supported"),
        (("CX_X = 3.331349476038534e-04", "CX_X = 3.3e-04 [m**2]"), r"CX_X must be in \[km\*\*2\]"),
        (("CX_X = 3.331349476038534e-04", "CX_X = -3.3e-04"), "not positive semi-definite"),
        (("CX_X = 3.331349476038534e-04", "CX_X = abc"), "CX_X must be a number"),
    ],
)
def test_bad_covariance_block(tmp_path, edit, message):
    path = tmp_path / "s.opm"
    path.write_text(OPM.replace(*edit))
    with pytest.raises(InputError, match=message) as exc:
        read_opm_state(path, "moon")
    assert "\n" not in str(exc.value)
