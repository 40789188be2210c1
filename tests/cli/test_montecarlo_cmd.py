"""tetherdyn montecarlo and tetherdyn plot MC.nc through the CLI: bad input is one line before any
work; a killed (SIGKILL) or interrupted (SIGINT, Ctrl-C) run keeps its finished chunks and the
rerun reuses them, giving the bits of an uninterrupted run; a real ``dask scheduler`` +
``dask worker`` pair on localhost gives the bits of the serial path."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from tests.support import DISPERSIONS as DISP
from tests.support import cli, design_toml
from tetherdyn.workflows.montecarlo import parts_dir_for


def _files(tmp_path: Path, days: float = 0.2, disp: str = DISP) -> tuple[Path, Path]:
    sc, d = tmp_path / "sc.toml", tmp_path / "disp.toml"
    sc.write_text(design_toml(days, rtol=1e-12))
    d.write_text(disp)
    return sc, d


def _values(path) -> dict[str, np.ndarray]:
    with xr.open_dataset(path) as ds:
        return {k: ds[k].values for k in ds.variables}


def _same(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for k, v in a.items():
        assert np.array_equal(v, b[k], equal_nan=v.dtype.kind == "f"), k


# ----------------------------------------------------------------------------- bad input
_NOT_PSD = "[injection]\ncovariance = [{rows}]\n".format(
    rows=", ".join(
        "["
        + ", ".join("-1e-2" if (i == j == 0) else ("1e-2" if i == j else "0") for j in range(6))
        + "]"
        for i in range(6)
    )
)
BAD = [
    ("not PSD", [], _NOT_PSD, "positive semi-definite"),
    (
        "negative sigma",
        [],
        "[injection]\nposition_sigma_km = [0.1, -0.1, 0.1]\n",
        "must be a non-negative",
    ),
    ("unknown key", [], "[tether]\nlength_sigma_km = 0.1\nlenght = 1\n", "unknown key"),
    ("samples 0", ["--samples", "0"], DISP, r"--samples:? must lie in \[1, 100000\], got "),
    (
        "samples 1e9",
        ["--samples", str(10**9)],
        DISP,
        r"--samples:? must lie in \[1, 100000\], got ",
    ),
    ("workers 0", ["--workers", "0"], DISP, "--workers:? must be at least 1"),
    ("seed", ["--seed", "-3"], DISP, r"--seed: must lie in \[0, "),
]


@pytest.mark.parametrize("name, extra, disp, message", BAD, ids=[b[0] for b in BAD])
def test_bad_input_is_one_line_before_any_work(tmp_path, capsys, name, extra, disp, message):
    sc, d = _files(tmp_path, disp=disp)
    out = tmp_path / "mc.nc"
    args = ["montecarlo", sc, "--dispersions", d, "--out", out, "--no-progress"]
    if "--samples" not in extra:
        args += ["--samples", "4"]
    t0 = time.perf_counter()
    code, stdout, err = cli(capsys, *args, *extra)
    assert code == 2, (stdout, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tetherdyn: error: "), err
    assert re.search(message, lines[0]), lines[0]
    assert not out.exists() and not os.path.exists(parts_dir_for(out))  # before any work
    assert time.perf_counter() - t0 < 10.0


def test_covariance_bad_input_one_line(tmp_path, capsys):
    sc, d = _files(tmp_path, disp=_NOT_PSD)
    code, _, err = cli(capsys, "covariance", sc, "--dispersions", d, "--out", tmp_path / "c.nc")
    assert code == 2 and err.count("\n") == 1 and "positive semi-definite" in err


def test_plot_of_a_montecarlo_file(tmp_path, capsys):
    """tetherdyn plot MC.nc: the statistics figure, the frozen share on stdout (the Monte Carlo
    itself on the serial path, in this process)."""
    from tetherdyn.workflows.dispersions import load_dispersions
    from tetherdyn.workflows.montecarlo import plan_montecarlo, run_montecarlo
    from tetherdyn.workflows.scenario import load

    sc, d = _files(tmp_path, days=0.3)
    out = tmp_path / "mc.nc"
    run_montecarlo(plan_montecarlo(load(sc), load_dispersions(d), 6), out, scheduler="serial")
    code, stdout, err = cli(capsys, "plot", out, "--out", tmp_path / "mc.png")
    assert code == 0, err
    assert "6 samples" in stdout and "stay frozen" in stdout
    assert (tmp_path / "mc.png").stat().st_size > 20_000


# ----------------------------------------------------------------------------- kill, Ctrl-C
def _start(args, cwd) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "tetherdyn", "montecarlo", *map(str, args), "--no-progress"],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _chunks(out) -> list[str]:
    d = parts_dir_for(out)
    return sorted(n for n in os.listdir(d) if n.startswith("c")) if os.path.isdir(d) else []


def _wait_for_chunks(out, n: int, proc: subprocess.Popen, timeout: float = 240.0) -> None:
    t0 = time.time()
    while len(_chunks(out)) < n:
        if proc.poll() is not None:
            pytest.fail(f"the run ended before {n} chunks: {proc.communicate()}")
        if time.time() - t0 > timeout:
            os.killpg(proc.pid, signal.SIGKILL)
            pytest.fail("no chunk appeared")
        time.sleep(0.05)


@pytest.mark.slow
@pytest.mark.parametrize("how", ["SIGKILL", "SIGINT"])
def test_killed_or_interrupted_run_keeps_its_chunks_and_resumes(tmp_path, how):
    """A run of 6 chunks stopped after its first: the finished chunks stay (complete files,
    not rewritten by the rerun), the rerun computes only the rest and gives the bits of an
    uninterrupted run; Ctrl-C exits 130 with one line and no traceback."""
    sc, d = _files(tmp_path, days=1.0)
    out = tmp_path / "mc.nc"
    args = [sc, "--dispersions", d, "--samples", 48, "--out", out, "--workers", 1, "--seed", 5]
    proc = _start(args, tmp_path)
    _wait_for_chunks(out, 1, proc)
    if how == "SIGKILL":
        os.killpg(proc.pid, signal.SIGKILL)  # no chance to clean up
        proc.communicate(timeout=60)
    else:  # Ctrl-C at a terminal: SIGINT to the foreground process group
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 130, err
        assert "Traceback" not in err
    kept = {n: (Path(parts_dir_for(out), n).read_bytes()) for n in _chunks(out)}
    assert 1 <= len(kept) < 6 and not out.exists()
    if how == "SIGINT":  # the line counts what it kept
        assert f"montecarlo interrupted; {8 * len(kept)} finished sample(s) kept in " in err, err
    proc = _start(args, tmp_path)
    stdout, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    m = re.search(r"(\d+) reused, (\d+) computed", stdout)
    assert m and int(m.group(1)) == 8 * len(kept) and int(m.group(2)) == 48 - 8 * len(kept)
    for n, data in kept.items():
        assert Path(parts_dir_for(out), n).read_bytes() == data
    ref = tmp_path / "ref.nc"
    proc = _start([*args[:6], ref, *args[7:]], tmp_path)
    proc.communicate(timeout=600)
    assert proc.returncode == 0
    _same(_values(out), _values(ref))


def test_an_interrupt_before_any_sample_finished_says_so(tmp_path, capsys, monkeypatch):
    """It said the samples were kept in a folder that did not exist."""
    from tetherdyn.cli import main
    from tetherdyn.workflows import montecarlo

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(montecarlo, "run_montecarlo", interrupted)
    sc, d = _files(tmp_path)
    out = tmp_path / "mc.nc"
    argv = ["montecarlo", str(sc), "--dispersions", str(d), "--samples", "8", "--out", str(out)]
    assert main([*argv, "--workers", "1", "--no-progress"]) == 130
    err = capsys.readouterr().err.splitlines()
    assert err[-1] == (
        "tetherdyn: montecarlo interrupted before any sample finished (nothing to resume)"
    )
    assert not Path(parts_dir_for(out)).exists() and not out.exists()


# ----------------------------------------------------------------------------- a real cluster
def _dask_executable() -> str | None:
    here = Path(sys.executable).parent / "dask"
    return str(here) if here.exists() else shutil.which("dask")


@pytest.mark.slow
def test_real_dask_scheduler_and_worker_give_the_serial_bits(tmp_path, capsys):
    """``dask scheduler`` and ``dask worker`` (2 processes) started here, on localhost: the
    same seed gives the bits of the serial path and of a local cluster of 2 workers."""
    dask = _dask_executable()
    if dask is None:
        pytest.skip("the dask executable is absent")
    from tetherdyn.workflows.dispersions import load_dispersions
    from tetherdyn.workflows.montecarlo import plan_montecarlo, run_montecarlo
    from tetherdyn.workflows.scenario import load

    sc, d = _files(tmp_path, days=0.2)
    plan = plan_montecarlo(load(sc), load_dispersions(d), 20, seed=12)
    run_montecarlo(plan, tmp_path / "serial.nc", scheduler="serial")
    run_montecarlo(plan, tmp_path / "local2.nc", workers=2)
    sfile = tmp_path / "scheduler.json"
    env = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
    procs = [
        subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"]
            + ["--scheduler-file", str(sfile)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            env=env,
        )
    ]
    try:
        t0 = time.time()
        while not sfile.exists() or not sfile.read_text().strip():
            assert time.time() - t0 < 60, "the scheduler did not start"
            time.sleep(0.1)
        address = json.loads(sfile.read_text())["address"]
        procs.append(
            subprocess.Popen(
                [dask, "worker", address, "--nworkers", "2", "--nthreads", "1"]
                + ["--no-dashboard", "--memory-limit", "0"],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
                env=env,
            )
        )
        from distributed import Client

        with Client(address, timeout=60) as c:
            c.wait_for_workers(2, timeout=120)
        code, stdout, err = cli(
            capsys,
            "montecarlo",
            sc,
            "--dispersions",
            d,
            "--samples",
            "20",
            "--seed",
            "12",
            "--out",
            tmp_path / "real.nc",
            "--scheduler",
            address,
            "--no-progress",
        )
        assert code == 0, err
        assert f"dask {address}" in stdout
    finally:
        for p in reversed(procs):
            os.killpg(p.pid, signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    serial = _values(tmp_path / "serial.nc")
    _same(serial, _values(tmp_path / "real.nc"))
    _same(serial, _values(tmp_path / "local2.nc"))
