"""The full model on DOP853 (``integrator = "dop853"``): the same equations as the Taylor path.

Truths: heyoka's Taylor integrator on the same structure (states after a run in the whole
field, the times of the impact and slack events), the geometry of the impact (the lowest point
of the rod on the sphere), and the scenario rules of the key.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tetherdyn import FullPropagator, InitialState, Tether, initial_state, output_grid
from tetherdyn.core.attitude import rod_state
from tetherdyn.core.errors import InputError
from tetherdyn.environment.bodies import System, moon
from tetherdyn.environment.ephemeris import EphemerisPerturber
from tetherdyn.environment.gravity_field import grgm1200a
from tetherdyn.models.full_propagator import DOP853_FROM_DEGREE
from tetherdyn.workflows import scenario as scn

R = 1738.0
EPOCH = "2030-01-01T00:00:00"


def _real(degree: int, order: int | None = None, orientation: str = "iau") -> System:
    f = grgm1200a(degree, order)
    pr = dataclasses.replace(
        moon(),
        mu_km3_s2=f.mu_km3_s2,
        harmonics=f,
        orientation=orientation,
        orientation_epoch=EPOCH,
    )
    return System(pr, EphemerisPerturber(epoch=EPOCH, bodies=("earth", "sun")))


def _axis_deg(h1, h2) -> float:
    return math.degrees(float(np.max(np.linalg.norm(np.cross(h1, h2), axis=-1))))


@pytest.mark.parametrize("attitude", ["free", "fixed"])
def test_dop853_equals_taylor_in_grails_field(attitude):
    sysm = _real(10, orientation="de430")
    tt = Tether(40.0, 500.0, 500.0, 0.0, spin_rate_rad_s=2 * math.pi / 600.0)
    s0 = initial_state(sysm, R + 100.0, 0.001, math.radians(60.0), 0.0, 0.0, 0.0, tt)
    grid = output_grid(0.2 * 86400.0, 600.0)
    ref = FullPropagator(sysm, tt, 1e-12, attitude=attitude, integrator="taylor").propagate(
        s0, grid
    )
    tr = FullPropagator(sysm, tt, 1e-12, attitude=attitude, integrator="dop853").propagate(s0, grid)
    assert tr.termination == ref.termination == "end"
    assert tr.stats["integrator"] == "dop853" and ref.stats["integrator"] == "taylor"
    # measured 2e-7 m and < 1e-9 deg after 0.25 days (free)
    assert np.max(np.linalg.norm(tr.r_km - ref.r_km, axis=1)) < 1e-6  # km
    assert _axis_deg(tr.h, ref.h) < 1e-6


def test_dop853_impact_is_taylors():
    sysm = System(moon())
    tt = Tether.from_period(40.0, 600.0)
    u, w = rod_state(0.0, 0.0, 0.0, tt.spin_rate_rad_s)
    s0 = InitialState(np.array([R + 200.0, 0, 0]), np.array([-0.5, 0.1, 0]), u, w)
    grid = output_grid(3600.0, 10.0)
    ref = FullPropagator(sysm, tt, 1e-12, integrator="taylor").propagate(s0, grid)
    tr = FullPropagator(sysm, tt, 1e-12, integrator="dop853").propagate(s0, grid)
    assert tr.termination == ref.termination == "impact"
    assert tr.t_event_s == pytest.approx(ref.t_event_s, abs=1e-6)
    assert len(tr.t_s) == len(ref.t_s) and np.all(np.diff(tr.t_s) > 0)
    s1, s2 = tt.end_offsets_km
    lowest = min(np.linalg.norm(tr.r_km[-1] + s * tr.u[-1]) for s in np.linspace(s1, s2, 2001))
    assert abs(lowest - R) < 1e-3
    pm = FullPropagator(sysm, None, 1e-12, integrator="dop853").propagate(
        InitialState(s0.r_km, s0.v_km_s), grid
    )
    assert pm.termination == "impact"
    assert np.linalg.norm(pm.r_km[-1]) == pytest.approx(R, abs=1e-6)


def test_dop853_slack_is_taylors():
    sysm = System(moon().point_mass())
    a = 2 * R
    n = math.sqrt(sysm.primary.mu_km3_s2 / a**3)
    tt = Tether(4.0, spin_rate_rad_s=n)
    s0 = initial_state(sysm, a, 0.0, 0.0, 0.0, 0.0, 0.0, tt, phi1_rad=math.pi)
    grid = output_grid(86400.0, 60.0)
    ref = FullPropagator(sysm, tt, 1e-13, integrator="taylor").propagate(s0, grid)
    tr = FullPropagator(sysm, tt, 1e-13, integrator="dop853").propagate(s0, grid)
    assert tr.termination == ref.termination == "slack"
    assert tr.t_event_s == pytest.approx(ref.t_event_s, abs=1e-4)
    assert len(tr.t_s) == len(ref.t_s)


def test_auto_takes_dop853_for_the_whole_field_from_its_degree():
    tt = Tether(40.0)
    assert FullPropagator(System(moon()), tt).integrator_name == "taylor"
    low = _real(DOP853_FROM_DEGREE - 1)
    high = _real(DOP853_FROM_DEGREE)
    assert FullPropagator(low, tt).integrator_name == "taylor"
    assert FullPropagator(high, tt).integrator_name == "dop853"
    assert FullPropagator(high, tt, integrator="taylor").integrator_name == "taylor"
    with pytest.raises(InputError, match="integrator"):
        FullPropagator(high, tt, integrator="rk4")


_SC = """
[primary]
field = "grgm1200a"
degree = 12
[perturber]
ephemeris = "de421"
bodies = ["earth", "sun"]
[orbit]
a_km = 1838.0
e = 0.001
i_deg = 60.0
[propagation]
duration_days = 0.01
output_step_s = 60.0
"""


def test_the_scenario_chooses_the_integrator():
    sc = scn.loads(_SC + 'integrator = "taylor"\n')
    assert sc.propagation.integrator == "taylor"
    assert scn.loads(scn.dumps(sc)).propagation.integrator == "taylor"
    from tetherdyn.workflows.runner import run_scenario, scenario_propagator

    assert scenario_propagator(sc).integrator_name == "taylor"
    assert scenario_propagator(scn.loads(_SC)).integrator_name == "dop853"
    a = run_scenario(sc)
    b = run_scenario(scn.loads(_SC + 'integrator = "dop853"\n'))
    assert np.max(np.abs(a.r_km - b.r_km)) < 1e-7
    with pytest.raises(InputError, match="integrator"):
        scn.loads(_SC + 'integrator = "euler"\n')
    with pytest.raises(InputError, match="full model"):
        scn.loads(
            _SC.replace('field = "grgm1200a"\ndegree = 12\n', "").replace(
                'ephemeris = "de421"\nbodies = ["earth", "sun"]\n', ""
            )
            + 'model = "orbit-averaged"\nintegrator = "dop853"\n'
        )
