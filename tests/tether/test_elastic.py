"""The elastic line: materials, the steady stretch, the bead chain, the stretched rigid rod.

Independent truths: the steady tension of a spinning line with end masses (rigid limit)
T(s) = Omega^2 [M l + mu (l^2 - s^2) / 2], SciPy's collocation BVP solver on the same ODEs,
the first-order stretch int T/EA, and convergence of the bead chain to the continuum.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_bvp

from tetherdyn.core.errors import InputError
from tetherdyn.tether.elastic import MAX_BEADS, Cable, ElasticTether, check_beads
from tetherdyn.tether.materials import MATERIALS, custom_material, material
from tetherdyn.tether.properties import Tether

W = 2 * math.pi / 600.0


def nominal(**kw):
    mat = kw.pop("mat", material("dyneema-sk78"))
    d = kw.pop("diameter_mm", 1.5)
    args = dict(cut_length_km=40.0, mass1_kg=500.0, mass2_kg=500.0, spin_rate_rad_s=W)
    args.update(kw)
    return ElasticTether(cable=Cable(mat, d), **args)


def test_materials_table_has_sources_and_breaking_strain():
    for key in ("dyneema-sk75", "dyneema-sk78", "spectra-1000", "kevlar-49", "zylon-as"):
        m = MATERIALS[key]
        assert m.name == key and len(m.source) > 40
        assert 50 < m.young_modulus_gpa < 300 and 900 < m.density_kg_m3 < 1600
        assert 0.01 < m.breaking_strain < 0.05  # 1-5 % for these fibres
    assert math.isclose(material("zylon-as").breaking_strain, 5.8 / 180)
    with pytest.raises(InputError, match="unknown tether material 'nylon'"):
        material("nylon")
    assert math.isinf(custom_material(100.0, 1000.0).breaking_strain)
    with pytest.raises(InputError, match="young_modulus_gpa"):
        custom_material(-1.0, 1000.0)


def test_nominal_line_numbers():
    """1.5 mm SK78 over 40 km: 68.9 kg, ~1.1 kN at the centre, ~0.55 % strain, ~0.2 km stretch."""
    line = nominal()
    assert math.isclose(line.cable_mass_kg, 975 * math.pi * 0.75e-3**2 * 40e3, rel_tol=1e-14)
    assert abs(line.cable_mass_kg - 68.9) < 0.05
    st = line.steady()
    assert 1100 < st.max_tension_n < 1180
    assert 0.0050 < st.max_strain < 0.0058
    assert 0.19 < st.stretched_length_m * 1e-3 - 40.0 < 0.24


@pytest.mark.parametrize("m1, m2", [(500.0, 500.0), (300.0, 700.0)])
def test_stiff_limit_tension_is_the_rigid_formula(m1, m2):
    """E -> large: T(s) = Omega^2 [M_j |s_j| + mu int_s^{s_j} s' ds'] (equal ends: the issue's form)."""
    line = nominal(mat=custom_material(1.2e6, 975.0), mass1_kg=m1, mass2_kg=m2)
    st = line.steady()
    mu = st.mu0_kg_m
    p = np.linspace(0, st.cut_length_m, 41)
    s = st.position_m(p)
    s1, s2 = st.end_positions_m
    # rigid rod: CoM from the masses, positions linear in p
    L = st.cut_length_m
    xc = (m2 * L + 0.5 * mu * L * L) / (m1 + m2 + mu * L)
    assert np.allclose(s, p - xc, rtol=0, atol=1e-6 * L)  # stretch ~ 5e-7 L
    T_rigid = W**2 * (m2 * s2 + 0.5 * mu * (s2**2 - s**2))  # from m2's side
    assert np.allclose(st.tension_n(p), T_rigid, rtol=2e-5)
    if m1 == m2:
        l = 0.5 * (s2 - s1)
        assert np.allclose(st.tension_n(p), W**2 * (m1 * l + 0.5 * mu * (l * l - s * s)), rtol=2e-5)


def test_steady_line_against_scipy_bvp_and_first_order_stretch():
    line = nominal()
    st = line.steady()
    c = line.cable
    EA, mu0, L0 = c.axial_stiffness_n, c.linear_density_kg_m, st.cut_length_m

    def f(p, y):  # y = (x, T)
        return np.vstack([1 + y[1] / EA, -mu0 * W**2 * y[0]])

    def bc(ya, yb):
        return np.array([ya[1] + 500 * W**2 * ya[0], yb[1] - 500 * W**2 * yb[0]])

    p = np.linspace(0, L0, 201)
    guess = np.vstack([p - L0 / 2, np.full_like(p, 1100.0)])
    sol = solve_bvp(f, bc, p, guess, tol=1e-10, max_nodes=100000)
    assert sol.success
    assert np.allclose(sol.sol(p)[0], st.position_m(p), rtol=0, atol=1e-6)  # 1 micron
    assert np.allclose(sol.sol(p)[1], st.tension_n(p), rtol=1e-8)
    # end tensions M Omega^2 |x_end| (the boundary conditions, on the stretched positions)
    x1, x2 = st.end_positions_m
    assert math.isclose(st.tension_n(0.0), 500 * W**2 * -x1, rel_tol=1e-12)
    assert math.isclose(st.tension_n(L0), 500 * W**2 * x2, rel_tol=1e-12)
    # the stretch to first order in the strain: int T_rigid / EA over the rigid rod
    l = L0 / 2
    first = 2 * W**2 / EA * (500 * l * l + mu0 * l**3 / 3)
    dL = st.stretched_length_m - L0
    assert abs(dL - first) < 3 * st.max_strain * first


def test_beads_converge_to_the_continuum():
    line = nominal()
    st = line.steady()
    err = []
    for n in (4, 8, 16, 32):
        b = line.beads(n)
        assert math.isclose(b.mass_kg.sum(), line.total_mass_kg, rel_tol=1e-14)
        assert abs(np.dot(b.mass_kg, b.position_m)) < 1e-9 * st.cut_length_m * line.total_mass_kg
        err.append(abs(b.stretched_length_m - st.stretched_length_m))
        # segment tensions at segment midpoints vs the continuum (in p)
        pm = (np.arange(n + 1) + 0.5) * b.rest_length_m
        assert np.allclose(b.tension_n, st.tension_n(pm), rtol=5.0 / (n + 1) ** 2)
    # second order in the segment length L0 / (N + 1)
    ratios = np.array(err[:-1]) / np.array(err[1:])
    h2 = (np.array([9, 17, 33]) / np.array([5, 9, 17])) ** 2
    assert np.allclose(ratios, h2, rtol=0.03), ratios / h2


def test_stretched_tether_is_the_line_as_a_rigid_rod():
    line = nominal()
    rod = line.stretched_tether()
    assert isinstance(rod, Tether)
    st = line.steady()
    assert math.isclose(rod.length_km, st.stretched_length_m * 1e-3, rel_tol=1e-15)
    assert rod.cut_length_km == 40.0
    # inertia: end masses plus the cable, by adaptive quadrature of mu0 x(p)^2 dp
    cable = quad(lambda p: st.mu0_kg_m * float(st.position_m(p)) ** 2, 0, st.cut_length_m)[0]
    x1, x2 = st.end_positions_m
    assert math.isclose(rod.inertia_kg_km2, 1e-6 * (500 * (x1**2 + x2**2) + cable), rel_tol=1e-12)
    # more inertia than a uniform rod of the stretched length: the cable stretches most in the
    # middle, so its mass sits a little more towards the ends
    uniform = Tether(rod.length_km, 500, 500, line.cable_mass_kg).inertia_kg_km2
    assert 0 < rod.inertia_kg_km2 / uniform - 1 < 1e-5
    s, f = rod.mass_nodes(n_cable=12)
    assert math.isclose(f.sum(), 1.0, rel_tol=1e-14)
    assert abs(np.dot(f, s)) < 1e-12
    assert math.isclose(np.dot(f, s * s), rod.inertia_per_mass_km2, rel_tol=1e-12)
    # the stretched length is the knob of the frozen tools: with_length finds the cut length
    other = rod.with_length(40.5)
    assert math.isclose(other.length_km, 40.5, rel_tol=1e-12)
    assert other.cut_length_km < 40.5
    assert math.isclose(line.cut_length_for(rod.length_km), 40.0, rel_tol=1e-12)


def test_cable_mass_check_and_bad_input():
    t = Tether.from_period(40.0, 600.0)
    cab = Cable(material("dyneema-sk78"), 1.5)
    ElasticTether.from_tether(t, cab, cable_mass_kg=68.9)  # within 1 %
    with pytest.raises(InputError, match=r"disagrees .* by \+45"):
        ElasticTether.from_tether(t, cab, cable_mass_kg=100.0)
    with pytest.raises(InputError, match="diameter_mm"):
        Cable(material("dyneema-sk78"), -1.5)
    for bad in (0, -3, 10**6, 2.5, True):
        with pytest.raises(InputError, match="beads"):
            check_beads(bad)
    assert check_beads(MAX_BEADS) == MAX_BEADS
    with pytest.raises(InputError, match="damping_ratio"):
        nominal().damping_n_s(-0.1, 8)


def test_strain_past_breaking_says_by_how_much():
    # 0.2 mm: the end masses' pull on a 0.03 mm^2 line
    line = nominal(diameter_mm=0.2)
    eb = line.cable.material.breaking_strain
    with pytest.raises(
        InputError, match=r"the line breaks: strain .* exceeds the breaking strain .* by"
    ):
        line.steady()
    st = line.steady(check_strength=False)
    assert st.max_strain > eb
    with pytest.raises(InputError, match="no taut steady state"):
        nominal(mat=custom_material(0.001, 975.0), spin_rate_rad_s=0.05).steady()


def test_damping_coefficient_is_the_ratio_of_the_highest_mode():
    line = nominal()
    b = line.beads(8)
    eta = line.damping_n_s(0.1, 8)
    # stiffness-proportional damping: zeta = (eta / EA) omega_max / 2
    assert math.isclose(eta / line.cable.axial_stiffness_n * b.highest_axial_mode_rad_s / 2, 0.1)
    # the chain's top mode: about 2 sqrt(k / m_bead) for equal beads
    k = line.cable.axial_stiffness_n / b.rest_length_m
    assert 0.9 < b.highest_axial_mode_rad_s / (2 * math.sqrt(k / b.mass_kg[1])) <= 1.0
