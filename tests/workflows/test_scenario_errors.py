"""Bad scenarios: one clean line (exit 2) before any work, and the step budget."""

from __future__ import annotations

import pytest

from ..support import BASE, cli, files_in, one_line_error

SCENARIO_CASES = {
    "a_km = 1e300": ("a_km = 3476.0", "a_km = 1e300"),
    "spin_period_s = 1e-300": ("spin_period_s = 600.0", "spin_period_s = 1e-300"),
    "spin_period_s = 1e-6": ("spin_period_s = 600.0", "spin_period_s = 1e-6"),
    "length_km = 1e-300": ("length_km = 10.0", "length_km = 1e-300"),
    "length_km = 1e300": ("length_km = 10.0", "length_km = 1e300"),
    "distance_km = 1e300": ('preset = "earth"', 'preset = "earth"\ndistance_km = 1e300'),
    "distance_km = 1e-300": ('preset = "earth"', 'preset = "earth"\ndistance_km = 1e-300'),
    "earth 1 km away": ('preset = "earth"', 'preset = "earth"\ndistance_km = 1.0'),
    "beyond the Earth's orbit": ("a_km = 3476.0", "a_km = 500000.0"),
    "beyond the Hill sphere": ("a_km = 3476.0", "a_km = 70000.0"),
    "J2 = 1e10": ('preset = "moon"', 'preset = "moon"\nzonal = [1e10]'),
    "J2 = -1": ('preset = "moon"', 'preset = "moon"\nzonal = [-1.0]'),
    "mu = 1e-30": ('preset = "moon"', 'preset = "moon"\nmu_km3_s2 = 1e-30'),
    "thousands of digits": ("a_km = 3476.0", "a_km = " + "9" * 5000),
    "nested thousands deep": (
        "[propagation]",
        "x = " + "[" * 5000 + "]" * 5000 + "\n[propagation]",
    ),
    "4.99e7 samples": ("output_step_s = 3600.0", "output_step_s = 0.0004"),
    "unknown 2 MB name": ("[tether]", "[tether]\n" + "x" * 2_000_000 + " = 1"),
    # the elastic line
    "negative diameter": (
        "[tether]",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = -1.5\nmodel = "elastic"',
    ),
    "zero beads": (
        "[tether]",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = 1.5\nmodel = "elastic"\nbeads = 0',
    ),
    "beads = 10^6": (
        "[tether]",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = 1.5\nmodel = "elastic"\n'
        "beads = 1000000",
    ),
    "unknown material": (
        "[tether]",
        '[tether]\nmaterial = "unobtainium"\ndiameter_mm = 1.5\nmodel = "elastic"',
    ),
    "strain past breaking": (
        "[tether]",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = 0.1\nmodel = "elastic"',
    ),
    "cable mass 2 % off": (
        "[tether]",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = 1.5\ncable_mass_kg = 17.58',
    ),
    "elastic without a line": ("[tether]", '[tether]\nmodel = "elastic"'),
    "diameter without a material": ("[tether]", "[tether]\ndiameter_mm = 1.5"),
    "negative damping": (
        "[tether]",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = 1.5\nmodel = "elastic"\n'
        "damping_ratio = -0.1",
    ),
    "elastic with an averaged model": (
        'spin_period_s = 600.0\n[propagation]\nmodel = "full"',
        'spin_period_s = 600.0\nmaterial = "kevlar-49"\ndiameter_mm = 1.0\nmodel = "elastic"\n'
        '[propagation]\nmodel = "orbit-averaged"',
    ),
}


@pytest.mark.parametrize("case", list(SCENARIO_CASES))
def test_bad_scenario_is_one_line_exit_2(case, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    old, new = SCENARIO_CASES[case]
    (tmp_path / "s.toml").write_text(BASE.replace(old, new, 1))
    code, out, err = cli(capsys, "propagate", "s.toml", "--csv", "s.csv")
    assert code == 2, (case, err)
    one_line_error(err)
    assert len(err) < 600  # a long echoed value is cut
    assert files_in(tmp_path) == {"s.toml"}  # nothing written


def test_step_budget_refuses_before_the_run(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("TETHERDYN_MAX_STEPS", "1e4")
    (tmp_path / "s.toml").write_text(BASE.replace("duration_days = 0.2", "duration_days = 30.0"))
    code, _, err = cli(capsys, "propagate", "s.toml")
    assert code == 2 and "integrator steps" in err and "wall time" in err
    one_line_error(err)


def test_step_estimate_matches_a_measured_run():
    """The budget's rule (16 steps per spin period) against heyoka's own count: within 30 %."""
    from tetherdyn.core.validation import estimate_full_model_steps
    from tetherdyn.workflows import scenario as scn
    from tetherdyn.workflows.runner import run_scenario

    sc = scn.loads(BASE.replace("duration_days = 0.2", "duration_days = 1.0"))
    tr = run_scenario(sc)
    est = estimate_full_model_steps(
        sc.primary.mu_km3_s2, 3476.0, 0.1, 86400.0, sc.make_tether().spin_rate_rad_s
    )
    assert tr.stats["nsteps"] == pytest.approx(est, rel=0.3)


def test_slack_start_with_averaged_models_is_input_error(tmp_path, capsys):
    (tmp_path / "s.toml").write_text(BASE.replace("spin_period_s = 600.0", "spin_period_s = 1.5e4"))
    for model in ("spin-averaged", "orbit-averaged"):
        code, _, err = cli(
            capsys, "propagate", tmp_path / "s.toml", "--model", model, "--out", tmp_path / "x.nc"
        )
        assert code == 2, err
        one_line_error(err)
        assert "slack" in err
    assert not (tmp_path / "x.nc").exists()
