"""The elastic bead tether in the full dynamics, against physics that it does not compute.

Truths: energy and H_z conserved with damping off in a zonal field (a tilted, unequal line in
LP165P J2..J7); with damping on, energy lost = work dissipated (integrated separately); the
stiff limit (E -> infinity: the CoM orbit of the rigid rod with the same lumped masses, flown by
the rigid model); the linear axial mode of the chain (:func:`tetherdyn.tether.modes.bead_modes`)
seen in the nonlinear run, also from a scenario's initial disturbance (whose start keeps the
CoM and has the shapes asked for); slack segments reported.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tetherdyn import FullPropagator, Primary, System, Tether, initial_state, moon, output_grid
from tetherdyn.core.errors import InputError
from tetherdyn.models.elastic_propagator import ElasticPropagator
from tetherdyn.tether.elastic import Cable, ElasticTether
from tetherdyn.tether.materials import custom_material, material
from tetherdyn.tether.modes import bead_modes

from ..conftest import fig7_elements

W = 2 * math.pi / 600.0
SK78 = material("dyneema-sk78")


def _line(m1=500.0, m2=500.0, mat=SK78, d=1.5, L=40.0, spin=W):
    return ElasticTether(L, m1, m2, spin, Cable(mat, d))


def test_energy_and_hz_conserved_without_damping():
    sysm = System(moon())  # LP165P J2..J7, no perturber
    line = _line(300.0, 700.0)
    prop = ElasticPropagator(sysm, line, beads=6)
    s0 = initial_state(sysm, *fig7_elements(), prop.tether, phi1_rad=0.4, phi2_rad=-0.3)
    tr = prop.propagate(s0, output_grid(0.5 * 86400.0, 600.0))
    assert tr.termination == "end" and tr.model == "elastic"
    E = tr.energy_per_mass()
    H = tr.angular_momentum_per_mass()
    assert np.max(np.abs(E / E[0] - 1)) < 1e-10
    assert np.max(np.abs(H[:, 2] / H[0, 2] - 1)) < 1e-10
    # the spin axis moves (the torque acts): the check is not of a frozen state
    assert np.ptp(tr.angles()["phi1"]) > 1e-5
    # a taut nominal line: no slack, tensions near the steady ones
    assert tr.stats["slack_switches"] == 0 and tr.stats["slack_time_s"] == 0.0
    T1, T2 = tr.tensions_n()
    assert np.all(T1 > 0.9 * prop.chain.tension_n[0]) and np.all(T2 > 0)
    assert np.allclose(tr.length_km(), prop.chain.stretched_length_m * 1e-3, rtol=1e-4)


def _disturbed(prop, s0, dx_km):
    """Nodes on the steady line, the two end masses pushed outwards by dx_km each."""
    X = prop.node_state(s0)
    X[0, :3] -= dx_km * np.asarray(s0.u)
    X[-1, :3] += dx_km * np.asarray(s0.u)
    return X


def test_damping_energy_lost_equals_work_dissipated():
    sysm = System(Primary("j2", 4902.801056, 1738.0, (2.032366e-4,)))
    line = _line()
    prop = ElasticPropagator(sysm, line, beads=4, damping_ratio=0.2)
    s0 = initial_state(sysm, 3476.0, 0.1, 0.9, 0.0, 1.5, 0.0, prop.tether)
    tr = prop.propagate_nodes(s0, _disturbed(prop, s0, 0.01), output_grid(3600.0, 10.0))
    E = tr.energy_per_mass()
    D = tr.line.dissipated_km2_s2
    assert D[0] == 0 and np.all(np.diff(D) >= -1e-18)
    lost = E[0] - E
    # the axial oscillation (10 m at the ends) is damped away: a real loss ...
    assert D[-1] > 1e-3 * abs(tr.line.elastic_energy_per_mass()[0])
    assert D[-1] > 1e-14 * abs(E[0])
    # ... that equals the work dissipated
    assert np.max(np.abs(lost - D)) < 1e-11 * abs(E[0])
    # and the length settles (the oscillation decays)
    L = tr.length_km()
    assert np.ptp(L[-60:]) < 0.2 * np.ptp(L[:60])


@dataclass(frozen=True)
class _LumpedRod(Tether):
    """The rigid rod whose mass nodes are the bead chain (the comparator of the stiff limit)."""

    nodes_km: tuple = ()
    masses_kg: tuple = ()

    @property
    def end_offsets_km(self):
        return self.nodes_km[0], self.nodes_km[-1]

    @property
    def inertia_kg_km2(self):
        return float(np.dot(self.masses_kg, np.square(self.nodes_km)))

    def mass_nodes(self, n_cable=None, r_min_km=None):
        x, m = np.array(self.nodes_km), np.array(self.masses_kg)
        order = [0, len(x) - 1, *range(1, len(x) - 1)]  # the two ends first
        return x[order], m[order] / m.sum()


@pytest.mark.slow
def test_stiff_limit_converges_to_the_rigid_rod():
    sysm = System(Primary("j2", 4902.801056, 1738.0, (2.032366e-4,)))
    beads = 3
    rest = _line(mat=custom_material(1e9, 975.0)).beads(beads)  # inextensible chain
    x = 1e-3 * rest.position_m
    rod = _LumpedRod(
        length_km=float(x[-1] - x[0]),
        mass1_kg=500.0,
        mass2_kg=500.0,
        cable_mass_kg=float(rest.mass_kg.sum() - 1000.0),
        spin_rate_rad_s=W,
        nodes_km=tuple(x),
        masses_kg=tuple(rest.mass_kg),
    )
    el = (3476.0, 0.1, 0.9, 0.0, 1.5, 0.0)
    s0 = initial_state(sysm, *el, rod)
    grid = output_grid(7200.0, 600.0)
    rigid = FullPropagator(sysm, rod, rtol=1e-13, n_cable=beads).propagate(s0, grid)
    dist = []
    for E_gpa in (120.0, 1200.0, 12000.0):
        prop = ElasticPropagator(sysm, _line(mat=custom_material(E_gpa, 975.0)), beads=beads)
        tr = prop.propagate(s0, grid)
        dist.append(np.max(np.linalg.norm(tr.r_km - rigid.r_km, axis=1)))
    dist = np.array(dist)
    assert np.all(dist[:-1] / dist[1:] > 5), dist  # ~1/E: 10x per decade
    print("stiff limit: max |r_elastic - r_rigid| [km] for E = 120, 1200, 12000 GPa:", dist)
    assert dist[-1] < 3e-5, dist  # km: 2 cm after 2 h (measured 1.8e-5 km)


@pytest.mark.slow
def test_axial_mode_of_the_run_is_the_linear_mode():
    """Far from the Moon (tide/spin^2 ~ 1e-8) the stretched line rings at the chain's axial mode."""
    sysm = System(Primary("j2", 4902.801056, 1738.0, (2.032366e-4,)))
    line = _line()
    beads = 4
    prop = ElasticPropagator(sysm, line, beads=beads)
    s0 = initial_state(sysm, 200000.0, 0.0, 0.3, 0.0, 0.0, 0.0, prop.tether)
    tr = prop.propagate_nodes(s0, _disturbed(prop, s0, 0.002), output_grid(1500.0, 0.5))
    L = tr.length_km() - np.mean(tr.length_km())
    # zero crossings of the length: half periods of the symmetric axial mode
    up = np.nonzero((L[:-1] < 0) & (L[1:] >= 0))[0]
    tc = tr.t_s[up] - L[up] * (tr.t_s[up + 1] - tr.t_s[up]) / (L[up + 1] - L[up])
    measured = 2 * math.pi / np.mean(np.diff(tc))
    expected = bead_modes(line, beads).axial_rad_s[0]
    assert measured == pytest.approx(expected, rel=2e-4)


def test_slack_is_reported_not_hidden():
    """A line spun too slowly for its disturbance goes slack: counted, timed, zero tension."""
    sysm = System(Primary("j2", 4902.801056, 1738.0, (2.032366e-4,)))
    line = _line(spin=2 * math.pi / 6000.0)  # tension ~ 11 N, strain 5e-5: 2 m of stretch
    prop = ElasticPropagator(sysm, line, beads=4)
    s0 = initial_state(sysm, 3476.0, 0.1, 0.9, 0.0, 1.5, 0.0, prop.tether)
    X = prop.node_state(s0)
    X[0, 3:6] += 2e-4 * np.asarray(s0.u)  # m1 thrown inwards at 0.2 m/s ...
    X[-1, 3:6] -= 2e-4 * np.asarray(s0.u)  # ... and m2
    tr = prop.propagate_nodes(s0, X, output_grid(1800.0, 5.0))
    assert tr.termination == "end"
    assert tr.stats["slack_switches"] > 0 and tr.stats["slack_time_s"] > 0
    assert tr.stats["slack_segments"] >= 1
    T = tr.line.segment_tension_n()
    assert np.any(T == 0.0) and np.all(T >= 0.0)
    assert math.isclose(tr.line.slack_time_s.sum(), tr.stats["slack_time_s"])
    # energy is still conserved through the switches (the events stop the steps on them)
    E = tr.energy_per_mass()
    assert np.max(np.abs(E / E[0] - 1)) < 1e-10


def test_initial_disturbance_keeps_the_com_and_has_the_mode_shapes():
    """The disturbed start: the CoM state is the start's, the shapes are the ones asked for."""
    sysm = System(Primary("j2", 4902.801056, 1738.0, (2.032366e-4,)))
    line = _line(300.0, 700.0)
    steady = ElasticPropagator(sysm, line, beads=6)
    s0 = initial_state(sysm, 3476.0, 0.1, 0.9, 0.0, 1.5, 0.0, steady.tether, phi1_rad=0.3)
    A = (7.0, -5.0, 3.0)  # m: out of plane, in plane, axial
    prop = ElasticPropagator(sysm, line, beads=6, disturbance_m=A)
    X, X0 = prop.node_state(s0), steady.node_state(s0)
    m = prop.chain.mass_kg
    com = m @ X[:, :3] / m.sum() - s0.r_km, m @ X[:, 3:] / m.sum() - s0.v_km_s
    assert np.max(np.abs(com[0])) < 1e-9 and np.max(np.abs(com[1])) < 1e-12  # um, um/s
    u, w = np.asarray(s0.u), np.asarray(s0.w)
    h = np.cross(u, w) / np.linalg.norm(np.cross(u, w))
    d = 1e3 * (X[:, :3] - X0[:, :3])  # m
    q = np.pi * np.arange(8) / 7
    rel = d - d[0]  # the CoM shift is common to every node
    assert np.allclose(rel @ h, A[0] * np.sin(q), atol=1e-9)
    assert np.allclose(rel @ np.cross(h, u), A[1] * np.sin(q), atol=1e-9)
    assert np.allclose(rel @ u, -A[2] * (np.cos(q) - 1), atol=1e-9)
    # at rest in the spin frame: the extra velocity is Omega h x d
    dv = 1e3 * (X[:, 3:] - X0[:, 3:])
    assert np.allclose(dv, np.cross(np.cross(u, w), d), rtol=0, atol=1e-9)


def test_axial_disturbance_from_the_scenario_rings_at_the_chain_mode(tmp_path):
    """``disturbance_axial_m``: the ends 10 m outwards, the length rings at the linear mode."""
    from tetherdyn.workflows import scenario as scn
    from tetherdyn.workflows.runner import run_scenario

    text = (Path(__file__).resolve().parents[2] / "examples/elastic_tether.toml").read_text()
    text = text.replace("duration_days = 10.0", "duration_days = 0.006")
    text = text.replace("output_step_s = 600.0", "output_step_s = 0.5")
    text = text.replace("beads = 8", "beads = 4\ndisturbance_axial_m = 10.0")
    sc = scn.loads(text)
    assert sc.tether.disturbance_m == (0.0, 0.0, 10.0) and scn.loads(scn.dumps(sc)) == sc
    tr = run_scenario(sc)
    chain = sc.tether.elastic().beads(4)
    assert tr.length_km()[0] == pytest.approx(chain.stretched_length_m * 1e-3 + 0.020, abs=1e-9)
    L = tr.length_km() - np.mean(tr.length_km())
    up = np.nonzero((L[:-1] < 0) & (L[1:] >= 0))[0]
    tc = tr.t_s[up] - L[up] * (tr.t_s[up + 1] - tr.t_s[up]) / (L[up + 1] - L[up])
    measured = 2 * math.pi / np.mean(np.diff(tc))
    assert measured == pytest.approx(bead_modes(sc.tether.elastic(), 4).axial_rad_s[0], rel=2e-3)


def test_a_disturbance_beyond_a_tenth_of_the_line_is_refused():
    sysm = System(Primary("j2", 4902.801056, 1738.0, (2.032366e-4,)))
    with pytest.raises(InputError, match=r"disturbance_in_plane_m must lie within \+-4000 m"):
        ElasticPropagator(sysm, _line(), beads=4, disturbance_m=(0.0, 4001.0, 0.0))
    with pytest.raises(InputError, match="disturbance_axial_m"):
        ElasticPropagator(sysm, _line(), beads=4, disturbance_m=(0.0, 0.0, math.nan))
