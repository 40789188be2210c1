"""SIGINT, double SIGINT and SIGTERM at random moments of ``propagate`` and ``sweep``.

Each run is a real ``python -m tetherdyn`` process in its own session, signalled after a random
delay. Whatever the moment: no traceback, exit 0 (too late) or 130, the files are all there and
mutually consistent or none is, no temporary is left, and no process of the session survives.
20 runs per command (the three kinds in turn; ``TETHERDYN_SIGNAL_RUNS`` for more).
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

RUNS = int(os.environ.get("TETHERDYN_SIGNAL_RUNS", "20"))

KINDS = ("SIGINT", "double SIGINT", "SIGTERM")

SCENARIO = """
[primary]
preset = "moon"
[perturber]
preset = "earth"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.6
argp_deg = 90.0
[propagation]
model = "full"
duration_days = {days}
output_step_s = 1800.0
"""

SWEEP = """
[scenario.primary]
preset = "moon"
[scenario.perturber]
preset = "earth"
[scenario.orbit]
a_km = 3476.0
e = 0.1
i_deg = 50.0
[scenario.propagation]
model = "full"
duration_days = 30.0
output_step_s = 3600.0
[grid]
"orbit.i_deg" = [30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
"""


def _signal(proc: subprocess.Popen, kind: str, rng: random.Random) -> None:
    if kind == "SIGTERM":
        proc.send_signal(signal.SIGTERM)
        return
    proc.send_signal(signal.SIGINT)
    if kind == "double SIGINT":
        time.sleep(rng.uniform(0.01, 0.3))
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)


def _no_survivors(proc: subprocess.Popen) -> None:
    t0 = time.time()
    while True:
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return
        if time.time() - t0 > 15:
            os.killpg(proc.pid, signal.SIGKILL)
            pytest.fail("processes of the run outlived it")
        time.sleep(0.05)


def _run(args, cwd: Path, delay: float, kind: str, rng: random.Random):
    proc = subprocess.Popen(
        [sys.executable, "-m", "tetherdyn", *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    time.sleep(delay)
    if proc.poll() is None:
        _signal(proc, kind, rng)
    out, err = proc.communicate(timeout=120)
    _no_survivors(proc)
    assert "Traceback" not in err, err
    # our lines only: no raw library warning (multiprocessing's "leaked semaphore objects"
    # after a sweep was interrupted; heyoka's cache warnings)
    assert all(ln.startswith("tetherdyn: ") for ln in err.splitlines()), err
    # -SIGTERM: only when the signal came before Python reached tetherdyn's first line (nothing ran)
    assert proc.returncode in (0, 130) or (
        proc.returncode == -signal.SIGTERM and not out and not err
    ), (proc.returncode, err)
    return proc.returncode, out, err


def _startup_s(args, cwd: Path) -> float:
    """Wall time of a complete short run: start-up (imports, compiled-model cache) dominates it.

    The signal delays are drawn against it, so the two phases (before and during the
    integration) are both hit however loaded the machine is."""
    t0 = time.monotonic()
    subprocess.run(
        [sys.executable, "-m", "tetherdyn", *args], cwd=cwd, check=True, capture_output=True
    )
    return time.monotonic() - t0


@pytest.mark.slow
def test_signals_during_propagate(tmp_path):
    rng = random.Random(11)
    (tmp_path / "s.toml").write_text(SCENARIO.format(days=120.0))
    (tmp_path / "short.toml").write_text(SCENARIO.format(days=1.0))
    startup = _startup_s(
        ["propagate", str(tmp_path / "short.toml"), "--out", "warm.nc", "--no-progress"], tmp_path
    )
    seen = set()
    for k in range(RUNS):
        kind = KINDS[k % 3]
        d = tmp_path / f"run{k}"
        d.mkdir()
        if k % 2:  # half the runs have complete earlier results that must survive
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "tetherdyn",
                    "propagate",
                    str(tmp_path / "short.toml"),
                    "--out",
                    "o.nc",
                    "--csv",
                    "o.csv",
                ],
                cwd=d,
                check=True,
                capture_output=True,
            )
        before = {p: (d / p).read_bytes() for p in ("o.nc", "o.csv") if (d / p).exists()}
        code, out, err = _run(
            [
                "propagate",
                str(tmp_path / "s.toml"),
                "--out",
                "o.nc",
                "--csv",
                "o.csv",
                "--no-progress",
            ],
            d,
            # even runs: during start-up; odd runs: during the integration of the 120 days
            rng.uniform(0.05, 0.6) * startup if k % 2 == 0 else startup + rng.uniform(0.3, 2.0),
            kind,
            rng,
        )
        files = {p.name for p in d.iterdir()}
        assert not [f for f in files if f.startswith(".tmp")], files
        for stem in ("o", "o.interrupted"):
            have = {f"{stem}.nc", f"{stem}.csv"} & files
            assert have in (set(), {f"{stem}.nc", f"{stem}.csv"}), files  # all or none
            if have:
                import xarray as xr

                with xr.open_dataset(d / f"{stem}.nc", decode_times=False) as ds:
                    t_nc = ds["time"].values
                csv = np.loadtxt(
                    d / f"{stem}.csv", delimiter=",", skiprows=1, ndmin=2, usecols=[0]
                )  # t_s (the date_tdb column beside it is text)
                np.testing.assert_array_equal(csv[:, 0], t_nc)  # the two files hold the same run
        for p, data in before.items():
            if "termination: interrupted" in out:
                assert (d / p).read_bytes() == data  # earlier complete results never replaced
        seen.add((code, "interrupted" in out))
    assert len(seen) >= 2, seen  # the moments did hit different phases


@pytest.mark.slow
def test_signals_during_sweep(tmp_path):
    rng = random.Random(13)
    (tmp_path / "w.toml").write_text(SWEEP)
    for k in range(RUNS):
        kind = KINDS[k % 3]
        d = tmp_path / f"run{k}"
        d.mkdir()
        code, out, err = _run(
            ["sweep", str(tmp_path / "w.toml"), "--out", "w.nc", "--workers", "2", "--no-progress"],
            d,
            rng.uniform(0.3, 3.0),
            kind,
            rng,
        )
        parts = d / "w.nc.parts"
        names = sorted(p.name for p in parts.iterdir()) if parts.exists() else []
        assert ".lock" not in names and not [n for n in names if n.startswith(".tmp")], names
        for n in names:  # every part complete
            rec = json.loads((parts / n).read_text())
            assert rec["result"]["termination"] in ("end", "impact", "escape")
        if code == 0:
            assert (d / "w.nc").exists() and len(names) == 6
        elif (d / "w.nc").exists():  # the signal came while the netCDF was written: it is complete
            assert len(names) == 6
        if k == RUNS - 1:  # resuming the last one completes it
            r = subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "tetherdyn",
                    "sweep",
                    str(tmp_path / "w.toml"),
                    "--out",
                    "w.nc",
                    "--workers",
                    "2",
                    "--no-progress",
                ],
                cwd=d,
                capture_output=True,
                text=True,
                timeout=300,
            )
            assert r.returncode == 0 and f"{len(names)} reused" in r.stdout, r.stderr


POOL_START_INTERRUPTED = """
import os, signal, sys, time
from multiprocessing import util
from tetherdyn.core import interrupts
from tetherdyn.workflows import _sweep_pool

real = util.spawnv_passfds


def spawnv(path, args, passfds):
    pid = real(path, args, passfds)
    if "spawn_main" in " ".join(map(str, args)) and not getattr(spawnv, "done", False):
        spawnv.done = True  # the first worker runs; its start data is not written to it yet
        os.kill(os.getpid(), signal.SIGINT)
    return pid


util.spawnv_passfds = spawnv
interrupts.install()
try:
    list(_sweep_pool.run([(0, 1.0)], abs, 2))
except KeyboardInterrupt:
    print("interrupted")
    time.sleep(1.0)  # as the CLI writes its parts: time for a half-started worker to fail
    sys.exit(130)
"""


def test_ctrl_c_while_the_pool_spawns_leaves_no_half_started_worker(tmp_path):
    """The fresh-clone CI failure of test_signals_during_sweep, made deterministic: SIGINT lands
    between a worker's spawn and the write of its start data. Without the held start of
    _sweep_pool.run the worker, never terminated, printed multiprocessing's EOFError
    traceback (measured: 1 of 1 runs before, 0 after)."""
    script = tmp_path / "pool_start.py"
    script.write_text(POOL_START_INTERRUPTED)
    proc = subprocess.Popen(
        [sys.executable, str(script)],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    out, err = proc.communicate(timeout=120)
    _no_survivors(proc)  # every process of the session is gone, so all stderr is in err
    assert proc.returncode == 130 and out.strip() == "interrupted", (proc.returncode, out, err)
    assert "Traceback" not in err, err
