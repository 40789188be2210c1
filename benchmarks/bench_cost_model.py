"""The cost model (tetherdyn.models.cost) against measured runs: estimate / measured per case.

Run:  python benchmarks/bench_cost_model.py [--quick]

Each case is run once after a warm-up that compiles it (heyoka's disk cache then holds it);
"measured" is the propagation's own wall time (``Trajectory.stats["wall_s"]``) for the full
model and the elastic line, the whole ``run_scenario`` call (its start conversion included) for
the averaged models, and the whole ``run_sweep`` or ``run_montecarlo`` for sweeps and Monte
Carlo runs. The reference case (the Fig. 7 rod, 10 days) is measured just before and just after
every case: its measured / estimated ratio is this machine's speed under its current load
("factor"), and "ratio/ref" (estimate x factor / measured) divides it out (the model's
constants are for the reference machine). The check:
every ratio / ref within [0.5, 2]. Cold compile times are printed beside (measured once per
structure with the disk cache off; ``--quick`` skips degrees 120 and 165).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(__file__))
from common import environment_line  # noqa: E402
from tetherdyn.workflows import scenario as scn  # noqa: E402
from tetherdyn.workflows.runner import run_scenario, scenario_cost  # noqa: E402

ROD = """
[primary]
preset = "moon"
[perturber]
preset = "earth"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.6
argp_deg = 90.0
[tether]
length_km = 40.0
spin_period_s = {spin}
cable_mass_kg = {cable}
[propagation]
model = "{model}"
duration_days = {days}
output_step_s = {step}
rtol = {rtol}
"""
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
[propagation]
model = "full"
duration_days = {days}
output_step_s = 600.0
"""


TAYLOR = '[propagation]\nintegrator = "taylor"\n'


#: the nominal line (docs/physics.md section 13) flown with the bead model
ELASTIC = (
    ROD.replace(
        "cable_mass_kg = {cable}", 'material = "dyneema-sk78"\ndiameter_mm = 1.5\nmodel = "elastic"'
    )
    .replace("[propagation]", '[propagation]\nattitude = "free"')
    .format(spin=600.0, model="full", days="{days}", rtol=1e-12, step=600.0)
)


def rod(days=1.0, spin=600.0, cable=0.0, model="full", rtol=1e-12, step=600.0) -> str:
    return ROD.format(spin=spin, cable=cable, model=model, days=days, rtol=rtol, step=step)


def measure(text: str) -> tuple[float, float]:
    """(estimated, measured) wall [s] of one run after a compiling warm-up."""
    sc = scn.loads(text)
    est = scenario_cost(sc)
    run_scenario(
        sc.with_value("propagation.duration_days", min(sc.propagation.duration_days, 0.01))
    )
    t0 = time.perf_counter()
    tr = run_scenario(sc)
    total = time.perf_counter() - t0
    measured = tr.stats["wall_s"] if sc.propagation.model == "full" else total  # elastic too
    return est.wall_s, measured


def sweep_case(points: int, workers: int) -> tuple[float, float]:
    import tomli_w

    from tetherdyn.workflows.sweep import loads_sweep, run_sweep, sweep_cost

    d = {
        "scenario": {
            "primary": {"preset": "moon"},
            "perturber": {"preset": "earth"},
            "orbit": {"a_km": 3476.0, "e": 0.1, "i_deg": 50.0, "argp_deg": 90.0},
            "tether": {"length_km": 40.0},
            "propagation": {"model": "full", "duration_days": 5.0, "output_step_s": 3600.0},
        },
        "grid": {"orbit.i_deg": {"start": 30.0, "stop": 80.0, "num": points}},
    }
    spec = loads_sweep(tomli_w.dumps(d))
    est = sweep_cost(spec, workers).wall_s
    best = float("inf")
    for _ in range(2):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            run_sweep(spec, os.path.join(tmp, "w.nc"), workers=workers)
            best = min(best, time.perf_counter() - t0)
    return est, best


def montecarlo_case(zonal: str, samples: int, workers: int) -> tuple[float, float]:
    """(estimated, measured) wall of a doubly averaged Monte Carlo of the Fig. 7 design."""
    from tetherdyn.workflows.dispersions import load_dispersions
    from tetherdyn.workflows.montecarlo import montecarlo_cost, plan_montecarlo, run_montecarlo

    examples = os.path.join(os.path.dirname(__file__), "..", "examples")
    with open(os.path.join(examples, "fig7_doubly_averaged.toml"), encoding="utf-8") as f:
        text = f.read()
    if zonal == "J2..J7":  # the preset Moon's zonals in place of the example's J2
        head, rest = text.split("zonal = [", 1)
        text = head + rest.split("]\n", 1)[1]
    sc = scn.loads(text)
    spec = load_dispersions(os.path.join(examples, "fig7_dispersions.toml"))
    plan = plan_montecarlo(sc, spec, samples, seed=1)
    est = montecarlo_cost(plan, workers).wall_s
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_montecarlo(plan, os.path.join(tmp, "mc.nc"), workers=workers)
        return est, time.perf_counter() - t0


def cold_compile_s(text: str) -> float:
    import heyoka as hy

    from tetherdyn.models import full_model, rk_integration
    from tetherdyn.workflows.runner import scenario_propagator

    prop = scenario_propagator(scn.loads(text))
    enabled = hy.llvm_state.get_diskcache_enabled()
    hy.llvm_state.set_diskcache_enabled(False)
    try:
        full_model._template.cache_clear()  # the in-process caches too: a real compilation
        rk_integration.compiled_rhs.cache_clear()
        hy.llvm_state.clear_memcache()
        t0 = time.perf_counter()
        if prop.integrator_name == "dop853":  # what the run compiles ("auto" from degree 10)
            rk_integration.compiled_rhs(prop.structure)
        else:
            full_model.compiled_integrator(prop.structure, prop.rtol)
        return time.perf_counter() - t0
    finally:
        hy.llvm_state.set_diskcache_enabled(enabled)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="skip degrees 120 and 165")
    ap.add_argument("--only", help="only the cases whose name holds this text (no cold compiles)")
    args = ap.parse_args()
    print(environment_line())
    cases: list[tuple[str, str | None, tuple]] = [
        ("reference: Fig. 7 rod, 10 days", rod(days=10.0), ()),
        ("rod, 60 s spin, 1 day", rod(spin=60.0), ()),
        ("rod, rtol 1e-9, 1 day", rod(rtol=1e-9), ()),
        ("rod, rtol 1e-14, 1 day", rod(rtol=1e-14), ()),
        ("massive cable (7 nodes), 1 day", rod(cable=100.0), ()),
        ("field degree 7, 1 day", FIELD.format(deg=7, days=1.0), ()),
        ("field degree 50, 0.2 day", FIELD.format(deg=50, days=0.2), ()),
        ("elastic line, 8 beads, 1 day", ELASTIC.replace("{days}", "1.0"), ()),
        (
            "elastic line, 32 beads, 0.02 day",
            ELASTIC.replace("{days}", "0.02").replace('"elastic"', '"elastic"\nbeads = 32'),
            (),
        ),
    ]
    if not args.quick:
        cases += [
            ("field degree 120, 0.05 day", FIELD.format(deg=120, days=0.05), ()),
            ("field degree 165, 0.05 day", FIELD.format(deg=165, days=0.05), ()),
        ]
    # the whole field runs DOP853 from degree 10 by default; the Taylor method on request
    for deg, days in ((50, 0.2),) if args.quick else ((50, 0.2), (120, 0.05), (165, 0.05)):
        text = FIELD.format(deg=deg, days=days).replace("[propagation]\n", TAYLOR)
        cases.append((f"field degree {deg}, {days:g} day, Taylor", text, ()))
    for model in ("spin-averaged", "orbit-averaged", "perturber-averaged"):
        step = 3600.0 if model == "spin-averaged" else 86400.0
        cases.append((f"{model}, 365 days", rod(days=365.0, model=model, step=step), ()))
    for model in ("orbit-averaged", "perturber-averaged"):  # J2 only: the closed forms
        text = rod(days=1156.0, model=model, step=86400.0)
        text = text.replace('preset = "moon"\n', 'preset = "moon"\nzonal = [2.032366e-4]\n', 1)
        cases.append((f"{model}, J2 only, 1156 days", text, ()))
    for model in ("orbit-averaged-de421", "perturber-averaged-de421"):
        text = rod(days=365.0, model=model, step=86400.0).replace(
            'preset = "earth"', 'preset = "earth"\nephemeris = "de421"'
        )
        cases.append(
            (f"{model}, 365 days", text.replace("rtol = ", 'attitude = "held"\nrtol = '), ())
        )
    cases += [
        ("sweep of 4 points, 1 worker", None, (4, 1)),
        ("sweep of 16 points, 1 worker", None, (16, 1)),
        ("sweep of 16 points, 2 workers", None, (16, 2)),
        ("sweep of 64 points, 2 workers", None, (64, 2)),
        ("montecarlo, J2 only, 1024 samples, 1 worker", None, ("J2", 1024, 1)),
        ("montecarlo, J2 only, 2048 samples, 2 workers", None, ("J2", 2048, 2)),
        ("montecarlo, J2..J7, 256 samples, 2 workers", None, ("J2..J7", 256, 2)),
        ("end", None, ()),
    ]
    rows = []
    ref_text = cases[0][1]
    for name, text, sw in cases[1:-1]:
        if args.only and args.only not in name:
            continue
        # the machine's speed beside each case: the reference just before and just after
        e0, m0 = measure(ref_text)
        if text is not None:
            est, meas = measure(text)
        elif isinstance(sw[0], str):
            est, meas = montecarlo_case(*sw)
        else:
            est, meas = sweep_case(*sw)
        e1, m1 = measure(ref_text)
        factor = (m0 / e0 + m1 / e1) / 2
        rows.append((name, est, meas, factor))
        print(f"  measured {name}: {meas:.3g} s (machine factor {factor:.2f})", flush=True)
    print(f"\n{'case':<46} {'estimate s':>11} {'measured s':>11} {'factor':>7} {'ratio/ref':>9}")
    bad = 0
    for name, est, meas, factor in rows:
        rr = est * factor / meas
        bad += not 0.5 <= rr <= 2.0
        print(f"{name:<46} {est:11.3g} {meas:11.3g} {factor:7.2f} {rr:9.2f}")
    print()
    for deg in () if args.only else (7, 50) if args.quick else (7, 50, 120, 165):
        text = FIELD.format(deg=deg, days=1.0)
        est = scenario_cost(scn.loads(text)).compile_s
        print(
            f"cold compile, degree {deg}: estimated {est:.0f} s, measured {cold_compile_s(text):.0f} s"
        )
    print(
        f"\n{len(rows) - bad} of {len(rows)} cases within a factor of 2 (after the machine factor)"
    )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
