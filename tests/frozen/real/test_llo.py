"""Low lunar orbits in the real Moon (docs/physics.md section 12): the frozen inclinations.

Published (NASA Science News, "Bizarre lunar orbits", 2006, on Konopliv et al. 2001 and Ely
2005; Folta & Quinn 2006): low lunar orbits have frozen inclinations near 27, 50, 76 and 86 deg
where they live indefinitely, while elsewhere (e.g. 40 deg) they hit the surface within months.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tetherdyn.environment.bodies import moon
from tetherdyn.frozen.real.llo import (
    frozen_llo,
    frozen_llo_full,
    llo_full_model,
    true_equator_to_model,
)

E_IMPACT = 1.0 - 1738.0 / 1838.0  # periapsis on the surface for a = R + 100 km


@pytest.mark.parametrize("i_deg", [15.0, 27.0, 50.0])
def test_j2_j3_frozen_eccentricity_is_the_closed_form(i_deg):
    # J2 + J3 only, no perturbers: e_f = -J3 R sin i / (2 J2 a) (Kozai's frozen orbit;
    # negative: omega = 270 deg) up to O(e^2) terms (measured 3e-4 relative at 27 deg,
    # 1.9e-3 at 50 deg, where e_f is 1.7 times larger)
    J2, J3 = moon().zonal[:2]
    e_closed = -J3 * 1738.0 * math.sin(math.radians(i_deg)) / (2 * J2 * 1838.0)
    (f,) = frozen_llo(i_deg, 100.0, degree=3, bodies=())
    assert f.argp_deg == 270.0
    assert f.e == pytest.approx(abs(e_closed), rel=2.5e-3)


def test_true_equator_is_the_iau_pole_about_1_5_deg_from_the_constant_pole():
    A = true_equator_to_model("2030-01-01T00:00:00")
    assert np.allclose(A.T @ A, np.eye(3), atol=1e-14)
    # IAU 2009: delta0 = 66.5392 + 1.5419 cos E1 ..., alpha0 = 269.9949 - 3.8787 sin E1 ...
    tilt = math.degrees(math.acos(A[2, 2]))
    assert 1.3 < tilt < 1.7


@pytest.mark.slow
def test_averaged_real_field_singles_out_the_published_inclinations():
    # a circular orbit's mean eccentricity vector circles the frozen point: e reaches ~2 e_f,
    # so the orbit lives when 2 e_f < the impact eccentricity; converged in the degree
    for i_deg, lives in [(27.0, True), (40.0, False), (50.0, True), (76.0, True), (86.0, True)]:
        f50, f100 = frozen_llo(i_deg, 100.0, 50), frozen_llo(i_deg, 100.0, 100)
        assert len(f50) == len(f100) == 1
        assert f50[0].argp_deg == f100[0].argp_deg
        assert abs(f50[0].e - f100[0].e) < 1e-3
        assert (2 * f100[0].e < E_IMPACT) is lives


@pytest.mark.slow
def test_full_field_frozen_orbit_at_27_deg_stays_frozen_and_40_deg_impacts():
    degree = 10
    f = frozen_llo_full(27.0, degree)
    assert f.residual < 1e-4 and abs(f.map_spectral_radius - 1.0) < 0.01
    r = llo_full_model(27.0, f.e0, f.argp0_deg, 90.0, degree)
    assert r["termination"] == "end"
    n = f.n_orbits
    mx = np.convolve(r["ex"], np.ones(n) / n, "valid")
    my = np.convolve(r["ey"], np.ones(n) / n, "valid")
    assert len(mx) > 2 * n  # more than two months of month means beyond the fitted month
    # the month-mean eccentricity vector stays put for three months (measured: 2e-4) ...
    assert np.max(np.hypot(mx - mx[0], my - my[0])) < 1e-3
    # ... at the zonal averaged model's frozen point (measured 0.0111 @ 273 deg vs 0.0110 @ 270)
    (fa,) = frozen_llo(27.0, 100.0, degree)
    e_m, w_m = math.hypot(mx.mean(), my.mean()), math.degrees(math.atan2(my.mean(), mx.mean()))
    assert e_m == pytest.approx(fa.e, abs=1e-3)
    assert abs((w_m - fa.argp_deg + 180.0) % 360.0 - 180.0) < 10.0
    assert np.max(r["e"]) < E_IMPACT
    # 40 deg: from a circular start the eccentricity grows to the surface (measured: 50.6 d)
    r40 = llo_full_model(40.0, 0.0, 0.0, 120.0, degree)
    assert r40["termination"] == "impact" and r40["lifetime_d"] < 120.0


def test_grgm1200a_zonals_give_kozais_frozen_eccentricity_too():
    """The same closed form with GRGM1200A's J2, J3 (read from the PDS table, not the preset)."""
    from tetherdyn.environment.gravity_field import grgm1200a

    J2, J3 = grgm1200a(3, 0).zonal_J()
    assert J2 != moon().zonal[0]
    e_closed = -J3 * 1738.0 * math.sin(math.radians(27.0)) / (2 * J2 * 1838.0)
    (f,) = frozen_llo(27.0, 100.0, degree=3, bodies=(), field="grgm1200a")
    assert (f.argp_deg, f.field) == (270.0, "grgm1200a")
    assert f.e == pytest.approx(abs(e_closed), rel=2.5e-3)
