"""GRGM1200A's body frame, DE430's principal axes: the published rotation PA421 -> ME421 <- PA430.

Truths: SPICE itself (spiceypy reading a frame kernel with the published TKFRAME angles, the way
NAIF's lunar frame kernels define MOON_ME from MOON_PA), the published size of the PA421/PA430
difference (Williams et al. 2013: a fraction of an arcsecond), and the NumPy field of the DE430
frame against the compiled one.
"""

from __future__ import annotations

import dataclasses

import heyoka as hy
import numpy as np

from tetherdyn.environment.bodies import System, moon
from tetherdyn.environment.ephemeris import EphemerisPerturber
from tetherdyn.environment.gravity import tidal_acceleration
from tetherdyn.environment.gravity_field import grgm1200a, primary_field_numpy
from tetherdyn.environment.moon_orientation import PA_TO_ME421_ARCSEC, pa421_to_pa430, pa_to_me421
from tetherdyn.models.full_model import build_equations, parameter_values, structure_of

_FK = """KPL/FK
\\begindata
FRAME_TD_ME_{name} = {code}
FRAME_{code}_NAME = 'TD_ME_{name}'
FRAME_{code}_CLASS = 4
FRAME_{code}_CLASS_ID = {code}
FRAME_{code}_CENTER = 301
TKFRAME_{code}_SPEC = 'ANGLES'
TKFRAME_{code}_RELATIVE = 'J2000'
TKFRAME_{code}_ANGLES = ( {a} {b} {c} )
TKFRAME_{code}_AXES = ( 3 2 1 )
TKFRAME_{code}_UNITS = 'ARCSECONDS'
\\begintext
"""


def test_pa_to_me_matrices_are_spices(tmp_path):
    import spiceypy as sp

    for code, name in ((1400421, "DE421"), (1400430, "DE430")):
        a, b, c = PA_TO_ME421_ARCSEC[name.lower()]
        fk = tmp_path / f"{name}.tf"
        fk.write_text(_FK.format(code=code, name=name, a=a, b=b, c=c))
        sp.furnsh(str(fk))
        try:
            # J2000 stands in for the PA frame: pxform gives r_ME = M r_PA
            M = np.array(sp.pxform("J2000", f"TD_ME_{name}", 0.0))
        finally:
            sp.unload(str(fk))
        assert np.max(np.abs(M - pa_to_me421(name.lower()))) < 1e-15


def test_pa430_is_pa421_turned_by_a_fifth_of_an_arcsecond():
    K = pa421_to_pa430()
    assert np.allclose(K @ K.T, np.eye(3), atol=1e-15)
    angle_arcsec = (
        np.degrees(np.linalg.norm(K - K.T) / np.sqrt(8.0)) * 3600.0
    )  # |K - K^T| = 2 sqrt 2 sin
    assert 0.15 < angle_arcsec < 0.25  # 0.195 arcsec = 1.6 m on the surface


def test_de430_orientation_compiled_equals_numpy():
    epoch = "2030-06-01T00:00:00"
    pert = EphemerisPerturber(epoch=epoch, bodies=("earth",))
    pr = dataclasses.replace(
        moon(), harmonics=grgm1200a(8, 8), orientation="de430", orientation_epoch=epoch
    )
    sysm = System(pr, pert)
    st = structure_of(sysm, None)
    assert st.de430_frame and st.de421_orientation
    V, eqs, _ = build_equations(st)
    cf = hy.cfunc([e[1] for e in eqs][3:6], vars=V, compact_mode=True)
    pars = parameter_values(st, sysm, None)
    r, t = np.array([1500.0, 700.0, -1000.0]), 4321.0
    ref = np.array(primary_field_numpy(pr, t)(*r))
    ref = ref + np.array(tidal_acceleration(*r, *pert.body_position_km("earth", t), pert.mu_km3_s2))
    out = cf(np.r_[r, 0, 0, 0], pars=pars[: cf.nparams], time=t)
    assert np.linalg.norm(out - ref) <= 1e-14 * np.linalg.norm(ref)
    de421 = np.array(primary_field_numpy(dataclasses.replace(pr, orientation="de421"), t)(*r))
    d = np.linalg.norm(de421 - np.array(primary_field_numpy(pr, t)(*r)))
    assert 1e-13 < d < 1e-10  # km/s^2: 0.2 arcsec of the degree-8 harmonics
