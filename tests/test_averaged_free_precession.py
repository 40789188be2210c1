"""Issue 9 acceptance: Fig. 7's 38 months of free precession, the doubly averaged model's e at
order 2 against order 1 (full model as the truth, filtered over one orbit; ~35 s of CPU)."""

from __future__ import annotations

import pytest

from tetherdyn.averaged.mean_osculating import mean_to_osculating
from tetherdyn.paper.cases import fig7_state, fig7_tether, paper_system
from tetherdyn.paper.figures import nominal_inclination_deg
from tetherdyn.paper.free_precession import eccentricity_residuals, full_run, point_mass_floor


@pytest.mark.slow
def test_free_precession_38_months_order_two_leaves_the_orbit_floor():
    """With the exact tide (compiled quadrature) order 2 leaves <= 1/10 of order 1's e error (max
    and RMS; measured 12.3x both). With the paper's quadrupole tide (closed forms) it leaves what
    a point mass leaves on the same orbit (no attitude at all: the orbit average of the Earth,
    docs/averaged.md) to 10 %, 9.4x (max) and 8.7x (RMS) below order 1."""
    system, tether = paper_system(), fig7_tether()
    s0 = mean_to_osculating(
        "orbit-averaged", system, tether, fig7_state(system, tether, nominal_inclination_deg())
    )
    days = 1156.0
    res = eccentricity_residuals(full_run(system, tether, s0, days), s0)
    floor = point_mass_floor(system, s0, days)
    print(
        {k: f"{v:.2e}" for k, v in {**res, **{f"floor_{k}": v for k, v in floor.items()}}.items()}
    )
    for stat in ("max", "rms"):
        assert res[f"{stat}_compiled_o2"] <= res[f"{stat}_compiled_o1"] / 10
        assert res[f"{stat}_closed_o2"] <= 1.1 * floor[f"{stat}_closed_o1"]
        assert res[f"{stat}_closed_o2"] <= res[f"{stat}_closed_o1"] / 8
        assert res[f"{stat}_closed_o1"] >= 5 * floor[f"{stat}_closed_o1"]
