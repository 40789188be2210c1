"""Every scenario shipped in examples/ and docs/scenarios/ loads, and runs (shortened) through the CLI."""

import glob
import os
import subprocess
import sys

import pytest

from tetherdyn.workflows import scenario as scn
from tetherdyn.workflows.sweep import expand, load_sweep

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FILES = sorted(
    glob.glob(os.path.join(ROOT, "examples", "*.toml"))
    + glob.glob(os.path.join(ROOT, "docs", "scenarios", "*.toml"))
)
SWEEPS = [f for f in FILES if "sweep" in os.path.basename(f)]
DISPERSIONS = [f for f in FILES if f.endswith("_dispersions.toml")]
SCENARIOS = [f for f in FILES if f not in SWEEPS and f not in DISPERSIONS]


def _mentioned_examples() -> dict[str, list[str]]:
    """examples/<file> mentioned in the README and docs/ -> where (file:line)."""
    import re

    seen: dict[str, list[str]] = {}
    pages = [os.path.join(ROOT, "README.md"), *glob.glob(os.path.join(ROOT, "docs", "*.md"))]
    for page in pages:
        with open(page, encoding="utf-8") as fh:
            for n, line in enumerate(fh, 1):
                for name in re.findall(r"examples/([A-Za-z0-9_.-]+\.(?:toml|opm|oem))", line):
                    seen.setdefault(name, []).append(f"{os.path.basename(page)}:{n}")
    return seen


def test_every_example_is_documented_and_every_documented_example_exists():
    """No orphan in examples/ (each file is shown somewhere in the README or the docs) and no
    dead reference (each examples/<file> the docs mention is shipped)."""
    shipped = {os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "examples", "*"))}
    mentioned = _mentioned_examples()
    assert sorted(shipped - set(mentioned)) == [], "examples no page shows"
    dead = {  # docs/decisions.md is history: it may name an example that was removed
        n: where
        for n, where in mentioned.items()
        if n not in shipped and any(not w.startswith("decisions.md") for w in where)
    }
    assert not dead, f"pages mention examples that do not exist: {dead}"


@pytest.mark.slow
@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_example_scenario_runs(path, tmp_path):
    sc = scn.load(path)
    assert scn.loads(scn.dumps(sc)) == sc
    out = tmp_path / "run.nc"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "tetherdyn",
            "propagate",
            path,
            "--out",
            str(out),
            "--duration-days",
            "0.25",
            "--no-progress",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 0 and "termination: end" in r.stdout


@pytest.mark.parametrize("path", SWEEPS, ids=os.path.basename)
def test_example_sweep_expands(path):
    """Every grid point is a valid scenario, and the points are exactly the cross product of the
    file's [grid] (read here with tomllib; a {start, stop, num} table is numpy.linspace, as
    docs/guide.md says), in C order, each value set in its scenario."""
    import itertools
    import tomllib

    import numpy as np

    with open(path, "rb") as fh:
        grid = tomllib.load(fh)["grid"]
    axes = {
        k: list(v) if isinstance(v, list) else list(np.linspace(v["start"], v["stop"], v["num"]))
        for k, v in grid.items()
    }
    expected = list(itertools.product(*axes.values()))
    points = expand(load_sweep(path))
    assert len(points) == len(expected) > 1
    for point, want in zip(points, expected):
        got = tuple(point.values[k] for k in axes)
        np.testing.assert_allclose(got, want, rtol=1e-15)
        for dotted, value in zip(axes, want):
            section, key = dotted.split(".")
            assert getattr(getattr(point.scenario, section), key) == pytest.approx(value, rel=1e-15)


def test_presets_command_lists_every_preset():
    import json

    from tetherdyn.environment.bodies import PERTURBER_PRESETS, PRIMARY_PRESETS

    r = subprocess.run(
        [sys.executable, "-m", "tetherdyn", "presets", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0
    d = json.loads(r.stdout)
    assert set(d["primaries"]) == set(PRIMARY_PRESETS) and set(d["perturbers"]) == set(
        PERTURBER_PRESETS
    )
    assert (
        d["primaries"]["moon"]["zonal"][0] == 2.032366e-4
        and "LP165P" in d["primaries"]["moon"]["source"]
    )


@pytest.mark.parametrize("path", DISPERSIONS, ids=os.path.basename)
def test_example_dispersions_load_and_fit_their_scenario(path):
    """A dispersion file of examples/ parses strictly and fits the scenario it names."""
    from tetherdyn.workflows.dispersions import load_dispersions, resolve
    from tetherdyn.workflows.runner import scenario_initial_state

    spec = load_dispersions(path)
    for model in ("full", "doubly_averaged"):
        sc = scn.load(path.replace("_dispersions.toml", f"_{model}.toml"))
        s0 = scenario_initial_state(sc)
        assert resolve(spec, sc, s0.r_km, s0.v_km_s).n_gravity == 0
