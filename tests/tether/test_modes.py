"""Linear modes of the spinning line, against closed forms and an independent shooting solver.

Truths: the spinning free string's lateral modes, out of plane Omega sqrt(n (n + 1) / 2) and in
plane (inextensible) Omega sqrt((n - 1)(n + 2) / 2); the light line's axial mode
omega^2 = 2 EA / (M L0) + 3 Omega^2; the rigid tilt at Omega; SciPy shooting (solve_ivp +
brentq) on the continuum's out-of-plane equation; convergence of the beads to the continuum.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from tetherdyn.core.errors import InputError
from tetherdyn.tether.elastic import Cable, ElasticTether
from tetherdyn.tether.materials import custom_material, material
from tetherdyn.tether.modes import bead_modes, continuum_modes, resonances

W = 2 * math.pi / 600.0


def line(m1=500.0, m2=500.0, mat=None, d=1.5, L=40.0):
    return ElasticTether(L, m1, m2, W, Cable(mat or material("dyneema-sk78"), d))


@pytest.mark.parametrize("n_beads", [64, 128])
def test_free_string_lateral_modes(n_beads):
    free = line(0.0, 0.0, custom_material(2000.0, 975.0))  # stiff: in-plane ~ inextensible
    m = bead_modes(free, n_beads)
    n = np.arange(1, 7)
    out = W * np.sqrt(n * (n + 1) / 2)  # n = 1: the rigid tilt
    inp = W * np.sqrt((n + 1 - 1) * (n + 1 + 2) / 2)  # n = 2, 3, ...
    tol = 60.0 / n_beads**2 * n**2  # second order in 1/N, worse for higher n
    assert np.all(np.abs(m.out_of_plane_rad_s[:6] / out - 1) < tol)
    assert np.all(np.abs(m.in_plane_rad_s[:6] / inp - 1) < tol + 2e-3)
    assert math.isclose(m.out_of_plane_rad_s[0], W, rel_tol=1e-8)  # the tilt


def test_light_line_axial_mode():
    light = line(mat=custom_material(120.0, 1e-6))  # a massless line between two 500 kg
    m = bead_modes(light, 0)
    EA = light.cable.axial_stiffness_n
    expected = math.sqrt(2 * EA / (500.0 * 40e3) + 3 * W * W)
    assert math.isclose(m.axial_rad_s[0], expected, rel_tol=1e-9)
    assert math.isclose(m.out_of_plane_rad_s[0], W, rel_tol=1e-12) and len(m.in_plane_rad_s) == 0
    # the continuum of an almost massless line gives the same
    c = continuum_modes(light, count=1, axial_count=1, points=24)
    assert math.isclose(c.axial_rad_s[0], expected, rel_tol=1e-7)


def _shoot_out_of_plane(ln, guesses):
    """Independent: shoot (q Z')' + mu0 w^2 Z = 0 with the end-mass conditions (SciPy)."""
    st = ln.steady()
    L0, mu0, EA = st.cut_length_m, st.mu0_kg_m, st.ea_n

    def q(p):
        T = st.tension_n(p)
        return T / (1 + T / EA)

    def residual(w):
        sol = solve_ivp(
            lambda p, y: [y[1] / q(p), -mu0 * w * w * y[0]],
            (0, L0),
            [1.0, -ln.mass1_kg * w * w],
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
        )
        Z, Y = sol.y[:, -1]
        return Y - ln.mass2_kg * w * w * Z

    return [brentq(residual, g * 0.97, g * 1.03, xtol=1e-15) for g in guesses]


def test_continuum_against_shooting_and_its_own_convergence():
    ln = line(300.0, 700.0)
    c = continuum_modes(ln, points=48)
    shot = _shoot_out_of_plane(ln, c.out_of_plane_rad_s[:4])
    assert np.allclose(c.out_of_plane_rad_s[:4], shot, rtol=1e-9)
    assert math.isclose(c.out_of_plane_rad_s[0], W, rel_tol=1e-9)  # the tilt
    c2 = continuum_modes(ln, points=80)
    for a, b in (
        (c.out_of_plane_rad_s, c2.out_of_plane_rad_s),
        (c.in_plane_rad_s, c2.in_plane_rad_s),
        (c.axial_rad_s, c2.axial_rad_s),
    ):
        assert np.allclose(a, b, rtol=1e-9)


def test_beads_converge_to_the_continuum():
    ln = line()
    c = continuum_modes(ln)
    errs = []
    for n in (8, 16, 32, 64):
        m = bead_modes(ln, n)
        assert len(m.out_of_plane_rad_s) == n + 1 and len(m.axial_rad_s) == n + 1
        assert len(m.in_plane_rad_s) == n
        errs.append(
            [
                abs(m.out_of_plane_rad_s[1] / c.out_of_plane_rad_s[1] - 1),
                abs(m.in_plane_rad_s[0] / c.in_plane_rad_s[0] - 1),
                abs(m.axial_rad_s[1] / c.axial_rad_s[1] - 1),
            ]
        )
    errs = np.array(errs)
    ratio = errs[:-1] / errs[1:]
    assert np.all((ratio > 3.0) & (ratio < 4.6)), ratio  # second order in 1 / (N + 1)
    assert np.all(errs[-1] < 2e-3)


def test_resonances_and_the_nominal_spectrum():
    ln = line()
    c = continuum_modes(ln)
    # the nominal line: the first flexible modes are far above the tidal forcing 2 (Omega - n)
    assert c.out_of_plane_rad_s[1] > 5 * W and c.in_plane_rad_s[0] > 5 * W
    assert resonances(c, 3.4e-4) == []
    # a free-ish string (end masses 1 % of the cable): its n = 2 out-of-plane mode sits at
    # sqrt(3) Omega, within 10 % of 2 (Omega - n) for n = 0.07 Omega
    soft = bead_modes(line(0.7, 0.7), 64)
    n = 0.07 * W
    hits = resonances(soft, n)
    assert any(h["family"] == "out_of_plane" and h["index"] == 1 for h in hits)
    for h in hits:
        assert abs(h["ratio"] - 1) <= 0.1 and h["forcing"] in ("n", "2n", "2(Omega-n)")


def test_continuum_needs_end_masses():
    with pytest.raises(InputError, match="end masses"):
        continuum_modes(line(0.0, 0.0))
