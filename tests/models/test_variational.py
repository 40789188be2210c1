"""The full model's state transition matrix from heyoka's variational equations against finite
differences of the full model itself, and, for a point mass in a conservative field, against
the symplectic identity Phi^T J Phi = J (the CoM flow is Hamiltonian)."""

from __future__ import annotations

import numpy as np
import pytest

from tetherdyn.core.state import InitialState, output_grid
from tetherdyn.models.variational import propagate_covariance, state_transition
from tetherdyn.workflows.runner import scenario_initial_state, scenario_propagator
from tetherdyn.workflows.scenario import loads

SC = """
[primary]
preset = "moon"
[perturber]
preset = "{perturber}"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.8
argp_deg = 90.0
{tether}
[propagation]
model = "full"
attitude = "{attitude}"
duration_days = 0.6
output_step_s = 1800.0
"""
TETHER = "[tether]\nlength_km = 40.0\nspin_period_s = 600.0\nphi1_deg = 3.0"


@pytest.mark.parametrize("attitude", ["held", pytest.param("free", marks=pytest.mark.slow)])
def test_stm_equals_central_differences(attitude):
    """Phi against central differences of the full model over 0.6 days (about 3 orbits), steps
    of 1 m and 1 mm/s: agreement to 1e-7 of Phi's largest element (the differences' own
    truncation and tolerance noise)."""
    sc = loads(SC.format(perturber="earth", tether=TETHER, attitude=attitude))
    prop, s0 = scenario_propagator(sc), scenario_initial_state(sc)
    grid = output_grid(0.6 * 86400.0, 1800.0)
    tr, stm = state_transition(prop, s0, grid)
    ref = prop.propagate(s0, grid)
    assert tr.termination == "end" and np.max(np.abs(tr.r_km - ref.r_km)) < 1e-8
    h = np.array([1e-3] * 3 + [1e-6] * 3)
    fd = np.zeros_like(stm)
    for j in range(6):
        dx = np.zeros(6)
        dx[j] = h[j]
        ends = []
        for sign in (1, -1):
            s = InitialState(s0.r_km + sign * dx[:3], s0.v_km_s + sign * dx[3:], s0.u, s0.w)
            t = prop.propagate(s, grid)
            ends.append(np.hstack([t.r_km, t.v_km_s]))
        fd[:, :, j] = (ends[0] - ends[1]) / (2 * h[j])
    assert np.array_equal(stm[0], np.eye(6))
    assert np.max(np.abs(fd - stm)) < 1e-7 * np.max(np.abs(stm))
    assert np.max(np.abs(stm[-1])) > 100  # the along-track growth over three orbits


def test_point_mass_stm_is_symplectic():
    sc = loads(SC.format(perturber="earth", tether="", attitude="free"))
    prop, s0 = scenario_propagator(sc), scenario_initial_state(sc)
    _, stm = state_transition(prop, s0, output_grid(0.6 * 86400.0, 1800.0))
    J = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.eye(3), np.zeros((3, 3))]])
    for P in stm:
        assert np.max(np.abs(P.T @ J @ P - J)) < 1e-9 * max(1.0, np.max(np.abs(P)) ** 2)
        assert np.linalg.det(P) == pytest.approx(1.0, abs=1e-8)


def test_covariance_time_update():
    """P = Phi P0 Phi^T (symmetric, and the identity Phi gives P0 back)."""
    rng = np.random.default_rng(1)
    A = rng.standard_normal((6, 6))
    P0 = A @ A.T
    phi = np.stack([np.eye(6), rng.standard_normal((6, 6))])
    P = propagate_covariance(phi, P0)
    assert np.allclose(P[0], P0) and np.allclose(P[1], phi[1] @ P0 @ phi[1].T)
    assert np.array_equal(P[1], P[1].T)
