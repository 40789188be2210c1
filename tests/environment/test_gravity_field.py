"""The whole lunar field: LP165P, the Cunningham recursion, the IAU Moon, Earth + Sun.

Truths: complex-step derivatives of the potential (acceleration = -grad V), today's zonal code
(the zonal part), the published LP165P numbers (J2 of the Moon preset), orthonormality of the
rotation, and the main-branch results (zonal default bit for bit, numbers recorded from commit
3b1e55d before the whole field existed).
"""

from __future__ import annotations

import dataclasses
import math

import heyoka as hy
import numpy as np
import pytest

from tetherdyn import FullPropagator, Tether, initial_state, system_preset
from tetherdyn.core.errors import InputError
from tetherdyn.core.frames import mean_equator_to_icrf
from tetherdyn.environment.bodies import System, moon
from tetherdyn.environment.ephemeris import EphemerisPerturber, julian_date_tdb
from tetherdyn.environment.gravity import tidal_acceleration, zonal_acceleration
from tetherdyn.environment.gravity_field import (
    lp165p,
    primary_field_numpy,
    sh_acceleration,
    sh_potential,
)
from tetherdyn.environment.moon_orientation import (
    angles_rad,
    epoch_phases,
    iau_moon_angles_deg,
    icrf_to_body,
    model_to_body,
)
from tetherdyn.models.full_model import build_equations, parameter_values, structure_of
from tetherdyn.tether.loads import (
    rod_angular_acceleration,
    tether_acceleration_and_torque,
)
from tetherdyn.workflows import scenario as scn
from tetherdyn.workflows.runner import run_scenario

H = 1e-30  # complex step [km]


def _points():
    rng = np.random.default_rng(10)
    pts = [
        np.array([0.0, 0.0, 1740.0]),
        np.array([0.0, 0.0, -1745.0]),
        np.array([0.0, 1e-12, 1800.0]),
        np.array([1750.0, 0.0, 0.0]),
        np.array([0.0, -1760.0, 0.0]),
    ]
    for _ in range(12):
        d = rng.normal(size=3)
        pts.append(d / np.linalg.norm(d) * rng.uniform(1738.5, 3500.0))
    return pts


def _complex_step_gradient(V, p):
    out = []
    for k in range(3):
        q = np.array(p, complex)
        q[k] += 1j * H
        out.append(V(*q).imag / H)
    return np.array(out)


@pytest.mark.slow
@pytest.mark.parametrize("degree,order", [(50, 50), (50, 0), (20, 7), (3, 3)])
def test_acceleration_is_minus_gradient_of_potential(degree, order):
    f = lp165p(degree, order)
    mu, R = f.mu_km3_s2, f.radius_km

    def V(x, y, z):
        return sh_potential(x, y, z, mu, R, f.C, f.S, degree, order)

    def V_harm(x, y, z):  # the harmonics alone: V minus the central term
        return V(x, y, z) + mu / np.sqrt(x * x + y * y + z * z)

    for p in _points():
        g = np.array(sh_acceleration(*p, mu, R, f.C, f.S, degree, order))
        grad = _complex_step_gradient(V, p)
        assert np.linalg.norm(g + grad) <= 1e-12 * np.linalg.norm(g), p
        # the harmonics alone, ~1e-4 of the total at 3500 km: recovering them from g by subtracting
        # the central term costs ~1e-16 |g| / |g_h| ~ 1e-12 of them; bound 2e-11 (measured <= 7e-12)
        g_h = g + mu * p / np.linalg.norm(p) ** 3
        grad_h = _complex_step_gradient(V_harm, p)
        assert np.linalg.norm(g_h + grad_h) <= 2e-11 * np.linalg.norm(g_h), p


def test_zonal_part_equals_the_zonal_code():
    for degree in (2, 7, 30, 50):
        f = lp165p(degree, 0)
        J = f.zonal_J()
        for p in _points():
            a = np.array(sh_acceleration(*p, f.mu_km3_s2, f.radius_km, f.C, f.S, degree, 0))
            b = np.array(zonal_acceleration(*p, f.mu_km3_s2, f.radius_km, J))
            harm = np.linalg.norm(b + f.mu_km3_s2 * p / np.linalg.norm(p) ** 3)
            assert np.linalg.norm(a - b) <= 1e-13 * harm


def test_lp165p_data_matches_published_numbers():
    f = lp165p(165)
    assert (f.mu_km3_s2, f.radius_km, f.degree, f.order) == (4902.801056, 1738.0, 165, 165)
    # the Moon preset's J2..J7 are LP165P's, rounded to 7 digits
    for Jf, Jp in zip(f.zonal_J(), moon().zonal):
        assert Jf == pytest.approx(Jp, rel=1e-6)
    assert f.C[2, 2] == 3.46354993722000e-05 and f.S[165, 165] == -1.46436247594000e-08
    t = lp165p(50, 10)
    assert t.C[50, 10] == f.C[50, 10] and t.C[50, 11] == 0.0 and t.C.shape == (51, 51)


@pytest.mark.parametrize("degree,order", [(1, 0), (166, 0), (10, 11), (10, -1)])
def test_lp165p_range(degree, order):
    with pytest.raises(InputError):
        lp165p(degree, order)


def test_iau_rotation_matrix_and_phases():
    jd = julian_date_tdb("2031-03-04T05:06:07")
    ph = epoch_phases(jd)
    t = np.array([0.0, 1e5, 3e7])
    a, d, W = angles_rad(t, ph)
    a_ref, d_ref, W_ref = iau_moon_angles_deg(jd + t / 86400.0)
    wrap = (np.degrees(W) - W_ref + 180.0) % 360.0 - 180.0
    assert np.allclose(np.degrees(a), a_ref, atol=1e-10) and np.allclose(
        np.degrees(d), d_ref, atol=1e-10
    )
    assert np.all(np.abs(wrap) < 1e-8)
    B = np.array(icrf_to_body(a[1], d[1], W[1]))
    assert np.allclose(B @ B.T, np.eye(3), atol=1e-15) and np.linalg.det(B) == pytest.approx(1.0)
    # z_body = the pole (alpha0, delta0) in ICRF
    pole = [math.cos(d[1]) * math.cos(a[1]), math.cos(d[1]) * math.sin(a[1]), math.sin(d[1])]
    assert np.allclose(B[2], pole, atol=1e-15)
    A = np.array(model_to_body(1e5, ph, mean_equator_to_icrf("moon")))
    assert np.allclose(A, B @ mean_equator_to_icrf("moon"), atol=1e-15)


def _real_system(degree, order, bodies=("earth", "sun"), epoch="2030-06-01T00:00:00"):
    pr = dataclasses.replace(
        moon(), harmonics=lp165p(degree, order), orientation="iau", orientation_epoch=epoch
    )
    return System(pr, EphemerisPerturber(epoch=epoch, bodies=bodies))


@pytest.mark.slow
def test_compiled_tether_model_equals_numpy_on_every_node():
    """Force and torque summed over every mass node, compiled (heyoka) against NumPy."""
    sysm = _real_system(8, 8)
    tt = Tether(40.0, 500.0, 300.0, 50.0, spin_rate_rad_s=2 * math.pi / 600)
    st = structure_of(sysm, tt, n_cable=4)
    V, eqs, _ = build_equations(st)
    cf = hy.cfunc([e[1] for e in eqs], vars=V)
    # the layout ends with the escape event's parameter, which the equations do not use
    pars = parameter_values(st, sysm, tt, n_cable=4)
    s, f = tt.mass_nodes(n_cable=4)
    r = np.array([1200.0, -900.0, 1150.0])
    v = np.array([0.3, 1.2, -0.5])
    u = np.array([0.48, 0.6, -0.64])
    w = 0.01 * np.cross(u, [0.0, 0.0, 1.0])
    t = 5000.0
    out = cf(np.r_[r, v, u, w], pars=pars[: cf.nparams], time=t)
    prim = primary_field_numpy(sysm.primary, t)
    tides = sysm.perturber.tide_sources(np.array([t]))

    def field(x, y, z):
        g = prim(x, y, z)
        for mu_p, P in tides:
            gp = tidal_acceleration(x, y, z, *P[0], mu_p)
            g = tuple(a + b for a, b in zip(g, gp))
        return g

    a, tq, _ = tether_acceleration_and_torque(r, u, s, f, field)
    dw = rod_angular_acceleration(u, w, tq, tt.inertia_per_mass_km2)
    assert np.linalg.norm(out[3:6] - a) <= 1e-14 * np.linalg.norm(a)
    assert np.linalg.norm(out[9:12] - dw) <= 1e-13 * np.linalg.norm(dw)
    # the field turns with the Moon: the Earth-fixed (non-rotating) evaluation differs
    g_fixed = sh_acceleration(*r, sysm.primary.mu_km3_s2, 1738.0, lp165p(8).C, lp165p(8).S, 8, 8)
    assert np.linalg.norm(np.array(prim(*r)) - g_fixed) > 1e-9


@pytest.mark.slow
def test_compiled_point_mass_field_equals_numpy_degree_50():
    sysm = System(_real_system(50, 50).primary, None)
    st = structure_of(sysm, None)
    V, eqs, _ = build_equations(st)
    cf = hy.cfunc([e[1] for e in eqs][3:6], vars=V, compact_mode=True)
    pars = parameter_values(st, sysm, None)
    for t, r in ((0.0, [1200.0, -900.0, 1100.0]), (4e5, [0.0, 0.0, 1790.0])):
        ref = np.array(primary_field_numpy(sysm.primary, t)(*r))
        out = cf(np.r_[r, 0, 0, 0], pars=pars[: cf.nparams], time=t)
        assert np.linalg.norm(out - ref) <= 1e-14 * np.linalg.norm(ref)


def test_de421_principal_axis_orientation_compiled_equals_numpy():
    """orientation = "de421": DE421's libration angles, Chebyshev-fitted per segment (compiled)
    against jplephem's exact angles (NumPy); the PA frame differs from the IAU one by ~100 arcsec."""
    epoch = "2030-06-01T00:00:00"
    pert = EphemerisPerturber(epoch=epoch, bodies=("earth",))
    assert pert.fit_error_km(7, body="librations") < 1e-10  # rad
    pr = dataclasses.replace(
        moon(), harmonics=lp165p(6, 6), orientation="de421", orientation_epoch=epoch
    )
    sysm = System(pr, pert)
    st = structure_of(sysm, None)
    V, eqs, _ = build_equations(st)
    cf = hy.cfunc([e[1] for e in eqs][3:6], vars=V, compact_mode=True)
    pars = parameter_values(st, sysm, None)
    r, t = np.array([1500.0, 700.0, -1000.0]), 4321.0
    ref = np.array(primary_field_numpy(pr, t)(*r))
    ref = ref + np.array(tidal_acceleration(*r, *pert.body_position_km("earth", t), pert.mu_km3_s2))
    out = cf(np.r_[r, 0, 0, 0], pars=pars[: cf.nparams], time=t)
    assert np.linalg.norm(out - ref) <= 1e-14 * np.linalg.norm(ref)
    iau = np.array(primary_field_numpy(dataclasses.replace(pr, orientation="iau"), t)(*r))
    assert np.linalg.norm(iau - np.array(primary_field_numpy(pr, t)(*r))) > 1e-11
    with pytest.raises(InputError, match="DE421 perturber"):
        structure_of(System(pr, None), None)


# values recorded on the main branch (commit 3b1e55d) before the whole field existed
MAIN_PM = [
    -517.3263313857644,
    -1295.6173460456223,
    -1306.048222426214,
    1.50078481860495,
    -0.03279143608169185,
    -0.5445989443469827,
]
MAIN_TETHER = [
    -1968.8595534955907,
    1559.9654354843037,
    1966.992149617498,
    -1.0586617213158112,
    -0.45711951519186594,
    -0.577402583250824,
    -0.5958237525363529,
    0.7922076099749352,
    0.13191345121442288,
    -0.008364004600653127,
    -0.0063207261720800295,
    0.00018083649906409439,
]
MAIN_DE421 = [
    -986.7709299421609,
    900.6630835548054,
    1353.8058332251906,
    -1.3380839576467016,
    -0.7648013847287295,
    -0.4460036946491056,
]


def test_zonal_default_reproduces_main_bit_for_bit():
    sysm = system_preset("moon")
    s0 = initial_state(sysm, 1900.0, 0.01, math.radians(50), 0.3, 0.2, 0.1)
    tr = FullPropagator(sysm, None, rtol=1e-12).propagate(s0, np.linspace(0, 86400, 5))
    assert list(np.r_[tr.r_km[-1], tr.v_km_s[-1]]) == MAIN_PM
    tt = Tether(40.0, 500.0, 500.0, 0.0, spin_rate_rad_s=2 * math.pi / 600)
    s1 = initial_state(
        sysm, 3476.0, 0.1, math.radians(51.6), 0.0, math.pi / 2, 0.0, tt, phi1_rad=0.1
    )
    tr = FullPropagator(sysm, tt, rtol=1e-12).propagate(s1, np.linspace(0, 20000, 3))
    assert list(np.r_[tr.r_km[-1], tr.v_km_s[-1], tr.u[-1], tr.w[-1]]) == MAIN_TETHER
    se = System(sysm.primary, EphemerisPerturber(epoch="2031-05-01T00:00:00"))
    tr = FullPropagator(se, None, rtol=1e-12).propagate(s0, np.linspace(0, 2 * 86400, 3))
    assert list(np.r_[tr.r_km[-1], tr.v_km_s[-1]]) == MAIN_DE421


def test_sun_tide_and_ephemeris_fit():
    p = EphemerisPerturber(epoch="2030-01-01T00:00:00", bodies=("earth", "sun"))
    assert p.fit_error_km(5, body="sun") < 1e-3 and p.fit_error_km(5) < 1e-6
    d_sun = np.linalg.norm(p.body_position_km("sun", 0.0))
    assert 1.46e8 < d_sun < 1.53e8  # about 1 au
    # the Sun's tide at 100 km altitude: mu_s r / d^3 ~ 7e-11 km/s^2, 1/180 of the Earth's
    r = np.array([1838.0, 0.0, 0.0])
    gs = np.linalg.norm(
        tidal_acceleration(*r, *p.body_position_km("sun", 0.0), p.body_mu_km3_s2("sun"))
    )
    ge = np.linalg.norm(tidal_acceleration(*r, *p.body_position_km("earth", 0.0), p.mu_km3_s2))
    assert 3e-11 < gs < 2e-10 and 80 < ge / gs < 400


BASE = """
[primary]
preset = "moon"
field = "lp165p"
degree = 8
order = 8
orientation = "iau"
[perturber]
ephemeris = "de421"
bodies = ["earth", "sun"]
epoch = "2030-01-01T00:00:00"
[orbit]
a_km = 1838.0
e = 0.001
i_deg = 60
[propagation]
duration_days = 0.05
output_step_s = 600
"""


def test_scenario_keys_run_and_round_trip(tmp_path):
    sc = scn.loads(BASE)
    assert sc.primary.harmonics.degree == 8 and sc.primary.orientation == "iau"
    assert sc.perturber.bodies == ("earth", "sun")
    assert scn.loads(scn.dumps(sc)) == sc
    tr = run_scenario(sc)
    assert tr.termination == "end" and np.all(np.isfinite(tr.r_km))
    ds = tr.to_dataset()
    assert ds.attrs["time_scale"] == "TDB" and ds.attrs["primary_field"] == "lp165p"
    assert "icrf" in ds.attrs["frame_to_icrf"] and ds.attrs["perturber_bodies"] == "earth, sun"
    assert np.all(np.isfinite(tr.energy_per_mass()))


@pytest.mark.parametrize(
    "old,new,msg",
    [
        ('field = "lp165p"', 'field = "grail"', "field"),
        ("degree = 8", "degree = 166", "degree"),
        ("degree = 8", "degree = 1", "degree"),
        ("degree = 8", "degree = 8.0", "integer"),
        ("order = 8", "order = 9", "order"),
        ("order = 8", "order = -1", "order"),
        ('orientation = "iau"', 'orientation = "pa"', "orientation"),
        ('orientation = "iau"', 'orientation = "mean-equator"', "iau"),
        ('field = "lp165p"', "zonal = [2e-4]", "field"),
        ('field = "lp165p"', 'field = "lp165p"\nzonal = [2e-4]', "zonal or field"),
        ('bodies = ["earth", "sun"]', 'bodies = ["earth", "mars"]', "bodies"),
        ('bodies = ["earth", "sun"]', "bodies = []", "bodies"),
        ('bodies = ["earth", "sun"]', 'bodies = ["sun", "sun"]', "bodies"),
        ('bodies = ["earth", "sun"]', 'bodies = "sun"', "bodies"),
        ('epoch = "2030-01-01T00:00:00"', 'epoch = "2030-13-01"', "epoch"),
        ('preset = "moon"', 'preset = "europa"', "Moon"),
    ],
)
def test_scenario_bad_values_one_line_errors(old, new, msg):
    text = BASE.replace(old, new, 1)
    with pytest.raises(InputError) as exc:
        scn.loads(text)
    assert msg in str(exc.value) and "\n" not in str(exc.value)


def test_de421_orientation_key():
    sc = scn.loads(BASE.replace('orientation = "iau"', 'orientation = "de421"'))
    assert sc.primary.orientation == "de421" and scn.loads(scn.dumps(sc)) == sc
    text = BASE.replace('orientation = "iau"', 'orientation = "de421"').replace(
        'ephemeris = "de421"\nbodies = ["earth", "sun"]\nepoch = "2030-01-01T00:00:00"',
        'preset = "none"',
    )
    with pytest.raises(InputError, match="needs \\[perturber\\] ephemeris"):
        scn.loads(text)


def test_bodies_need_the_ephemeris_and_field_needs_the_full_model():
    text = BASE.replace('ephemeris = "de421"\n', "").replace('epoch = "2030-01-01T00:00:00"\n', "")
    with pytest.raises(InputError, match="bodies needs ephemeris"):
        scn.loads(text)
    sc = scn.loads(BASE.replace("[propagation]", '[propagation]\nmodel = "orbit-averaged"'))
    with pytest.raises(InputError, match="with the full and elastic models only"):
        run_scenario(sc)
