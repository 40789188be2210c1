"""The cost model: step counts against heyoka's own, the note's form, said before the work.

Wall times are measured in ``benchmarks/bench_cost_model.py`` (a test may not time); here the
step estimate meets the steps heyoka takes (deterministic), within a factor of 2.
"""

from __future__ import annotations

import re
import warnings

import pytest

from tetherdyn.core.validation import CostWarning
from tetherdyn.models.cost import (
    MODEL_COSTS,
    REMEDY_ABOVE_S,
    Cost,
    batch,
    estimate_run,
    say,
    taylor_order,
    wall_text,
)
from tetherdyn.workflows import scenario as scn
from tetherdyn.workflows.runner import run_scenario, scenario_cost

from ..support import BASE, cli

NOTE = re.compile(r"^tetherdyn: note: .+ \(~\d+(\.\d)? (s|min|h|d) of wall time\)$")

FIELD = """
[primary]
preset = "moon"
field = "lp165p"
degree = {deg}
order = {deg}
[perturber]
ephemeris = "de421"
bodies = ["earth", "sun"]
[orbit]
a_km = 1838.0
e = 0.001
i_deg = 60.0
argp_deg = 90.0
[tether]
length_km = 0.0
[propagation]
model = "full"
duration_days = {days}
output_step_s = 600.0
"""

STEP_CASES = {
    "rod, Fig. 7 orbit": BASE.replace("duration_days = 0.2", "duration_days = 1.0"),
    "rod, 60 s spin": BASE.replace("[tether]\n", "[tether]\nspin_period_s = 60.0\n", 1)
    .replace("spin_period_s = 600.0\n", "")
    .replace("duration_days = 0.2", "duration_days = 0.2"),
    "massive cable": BASE.replace("[tether]\n", "[tether]\ncable_mass_kg = 100.0\n", 1),
    "point mass, low orbit": BASE.replace("a_km = 3476.0", "a_km = 1838.0")
    .replace("e = 0.1", "e = 0.001")
    .split("[tether]")[0]
    + "[propagation]\nmodel = 'full'\nduration_days = 5.0\noutput_step_s = 3600.0\n",
    "rtol 1e-9": BASE.replace("duration_days = 0.2", "duration_days = 1.0\nrtol = 1e-9"),
    "degree-7 field, low orbit": FIELD.format(deg=7, days=0.5),
    # the bead line: its step set by its highest axial mode (its count varies with the run's
    # length: 0.9 per period here, 2 over 10 days of the nominal line, measured)
    "elastic line, 8 beads": BASE.replace(
        "[tether]\n",
        '[tether]\nmaterial = "dyneema-sk78"\ndiameter_mm = 1.5\nmodel = "elastic"\n',
        1,
    ).replace("duration_days = 0.2", "duration_days = 0.1"),
}


@pytest.mark.parametrize("case", list(STEP_CASES))
def test_step_estimate_within_a_factor_of_two_of_heyoka(case):
    sc = scn.loads(STEP_CASES[case])
    est = scenario_cost(sc)
    tr = run_scenario(sc)
    assert tr.termination == "end"
    ratio = est.steps / tr.stats["nsteps"]
    assert 0.5 <= ratio <= 2.0, (case, est.steps, tr.stats["nsteps"])


def _taylor(text: str) -> str:
    return text.replace('model = "full"', 'model = "full"\nintegrator = "taylor"')


@pytest.mark.slow
def test_step_estimate_of_the_degree_50_field():
    sc = scn.loads(_taylor(FIELD.format(deg=50, days=0.2)))
    est = scenario_cost(sc)
    tr = run_scenario(sc)
    assert 0.5 <= est.steps / tr.stats["nsteps"] <= 2.0, (est.steps, tr.stats["nsteps"])


def test_dop853_evaluations_within_a_factor_of_two_of_scipys():
    """The whole field from degree 10 runs DOP853 by default: its right-hand-side evaluations
    (SciPy's count) against the estimate (the wall time it was 13-18 times below at degrees 120
    and 165 while the estimate was the Taylor method's: benchmarks/bench_cost_model.py)."""
    sc = scn.loads(FIELD.format(deg=10, days=0.2))
    est = scenario_cost(sc)
    assert est.details["integrator"] == "dop853" and "DOP853 evaluations" in est.note()
    tr = run_scenario(sc)
    assert tr.stats["integrator"] == "dop853"
    ratio = est.details["evaluations"] / tr.stats["nfev"]
    assert 0.5 <= ratio <= 2.0, (est.details["evaluations"], tr.stats["nfev"])


def test_the_field_raises_steps_and_step_cost_with_its_degree():
    costs = [
        scenario_cost(scn.loads(_taylor(FIELD.format(deg=d, days=1.0)))) for d in (7, 50, 120, 165)
    ]
    assert [c.details["coefficients"] for c in costs] == [33, 1323, 7378, 13858]
    steps = [c.steps for c in costs]
    per = [c.seconds_per_step for c in costs]
    assert steps == sorted(steps) and per == sorted(per) and per[-1] / per[0] > 100
    # 1000 days at degree 165 with the Taylor method: the "about 74 hours" (0.05 days
    # took 13.3 s of integration)
    long = scenario_cost(scn.loads(_taylor(FIELD.format(deg=165, days=1000.0))))
    assert 37 * 3600 <= long.wall_s <= 148 * 3600
    # the default there is DOP853: ~4 h (0.05 days measured 0.71 s on the reference machine)
    auto = scenario_cost(scn.loads(FIELD.format(deg=165, days=1000.0)))
    assert auto.details["integrator"] == "dop853"
    assert 2 * 3600 <= auto.wall_s <= 8 * 3600 and auto.steps == long.steps


def test_taylor_order_is_heyokas():
    import heyoka as hy

    for tol in (1e-9, 1e-12, 1e-15):
        ta = hy.taylor_adaptive([(hy.make_vars("x"), -hy.make_vars("x"))], [1.0], tol=tol)
        assert taylor_order(tol) == ta.order


def test_wall_text():
    assert [wall_text(x) for x in (4.2, 45, 700, 4 * 3600, 74 * 3600, 1e7)] == [
        "4.2 s",
        "45 s",
        "12 min",
        "4.0 h",
        "3.1 d",
        "116 d",
    ]


def test_note_has_the_form_and_remedies_only_above_an_hour():
    sc = scn.loads(FIELD.format(deg=165, days=1000.0))
    long = scenario_cost(sc)
    text = "tetherdyn: note: " + long.note()
    assert NOTE.match(text) and "cheaper: a lower [primary] degree" in text
    assert "averaged model" not in text  # the averaged models take neither the field nor DE421
    short = scenario_cost(scn.loads(FIELD.format(deg=50, days=100.0)))
    assert 30 < short.wall_s < REMEDY_ABOVE_S and "cheaper" not in short.note()
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        say(Cost("a tiny run", 1.0))
        say(long)
    assert [w.category for w in seen] == [CostWarning]


def test_batch_is_items_times_per_item_over_workers():
    one = Cost("a run", 10.0, compile_s=60.0, cheaper=("x",))
    b = batch(one, 1000, 4, "the sweep of 1000 points", overhead_s=0.002, noun="points")
    from tetherdyn.models.cost import BATCH_FIXED_S, WORKER_START_S

    assert b.wall_s == pytest.approx(BATCH_FIXED_S + WORKER_START_S + 1000 * 10.002 / 4)
    assert b.compile_s == 60.0 and b.cheaper[:2] == ("fewer points", "more workers (now 4)")
    assert NOTE.match("tetherdyn: note: " + b.note())


def test_every_model_has_a_row():
    from tetherdyn.core.options import MODELS

    assert set(MODELS) <= set(MODEL_COSTS)
    sc = scn.loads(BASE)
    for m in MODELS:
        c = estimate_run(m, sc.system, sc.make_tether(), 3476.0, 0.1, 86400.0 * 365)
        assert 0 < c.wall_s < 60, m


def test_propagate_says_the_cost_before_the_work(tmp_path, capsys, monkeypatch):
    """Degree 165 for 1000 days started without a word (about 74 h)."""
    (tmp_path / "s.toml").write_text(FIELD.format(deg=165, days=1000.0))
    from tetherdyn.models import full_propagator

    def stop(self, *a, **k):
        raise KeyboardInterrupt  # the note must already be out when the work would start

    monkeypatch.setattr(full_propagator.FullPropagator, "propagate", stop)
    code, out, err = cli(capsys, "propagate", tmp_path / "s.toml", "--out", tmp_path / "o.nc")
    assert code == 130
    note, last = err.splitlines()
    assert NOTE.match(note) and "degree-165" in note and last == "tetherdyn: interrupted"


def test_a_large_sweep_says_its_cost_before_validating_the_points(tmp_path, capsys, monkeypatch):
    """316 x 316 points: over a minute of validation without a word, then ~47 h of runs."""
    sweep = (
        "[scenario]\n"
        + "\n".join(
            f"[scenario.{line[1:]}" if line.startswith("[") else line
            for line in BASE.replace("duration_days = 0.2", "duration_days = 30.0").splitlines()
            if line
        )
        + '\n[grid]\n"orbit.i_deg" = {start = 10, stop = 80, num = 316}\n'
        + '"orbit.raan_deg" = {start = 0, stop = 350, num = 316}\n'
    )
    (tmp_path / "w.toml").write_text(sweep)
    import tetherdyn.workflows.sweep as sw

    def stop(spec, check=True):
        raise KeyboardInterrupt

    monkeypatch.setattr(sw, "expand", stop)
    code, out, err = cli(
        capsys, "sweep", tmp_path / "w.toml", "--out", tmp_path / "w.nc", "--workers", "2"
    )
    assert code == 130
    note = err.splitlines()[0]
    assert NOTE.match(note) and "99856 points on 2 workers" in note and "cheaper" in note


@pytest.mark.parametrize("model", ["orbit-averaged", "perturber-averaged"])
def test_a_j2_only_field_is_priced_as_the_closed_form_model_it_flies(model):
    """The quadrupole numbers apply exactly where the propagator takes its closed forms."""
    from tetherdyn.workflows.runner import scenario_propagator

    base = BASE.replace('model = "full"', f'model = "{model}"').replace(
        "duration_days = 0.2", "duration_days = 1156.0\noutput_step_s = 86400.0"
    )
    base = base.replace("output_step_s = 3600.0\n", "")
    j2 = base.replace('preset = "moon"\n', 'preset = "moon"\nzonal = [2.032366e-4]\n', 1)
    row = MODEL_COSTS[model]
    for text, closed in ((j2, True), (base, False)):
        sc = scn.loads(text)
        assert (scenario_propagator(sc).method == "closed") is closed
        setup, per_day = row.averaged(sc.propagation.averaging_order, sc.primary.degree)
        quadrupole = row.quadrupole_setup_s, row.quadrupole_seconds_per_day
        k = sc.propagation.averaging_order - 1
        assert (setup, per_day) == (
            (quadrupole[0][k], quadrupole[1][k])
            if closed
            else (row.setup_s[k], row.seconds_per_day[k])
        )
        assert scenario_cost(sc).wall_s == pytest.approx(setup + per_day * 1156.0)
