"""heyoka's on-disk cache of compiled models: where its folder cannot serve (it cannot be made, a
file-size limit below the cache, ...), memory only with one note, and never heyoka's raw
``[heyoka-...] [warning] ... on-disk cache`` lines on stderr (was: one per lookup and insertion)."""

from __future__ import annotations

import os
import resource
import subprocess
import sys

from tetherdyn.models.jit_cache import jit_cache_problem

from ..support import write_scenario


def _run(tmp_path, env, limit=None):
    s = write_scenario(tmp_path, days=0.05)
    s.write_text(s.read_text().replace("length_km = 10.0", "length_km = 0.0"))  # a point mass

    def apply():
        if limit:
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return subprocess.run(
        [
            sys.executable,
            "-m",
            "tetherdyn",
            "propagate",
            str(s),
            "--out",
            str(tmp_path / "o.nc"),
            "--no-progress",
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, **env},
        preexec_fn=apply,
    )


def test_a_cache_folder_that_cannot_be_made_is_one_note(tmp_path):
    (tmp_path / "file").write_text("x")  # XDG_CACHE_HOME below a regular file: ENOTDIR
    r = _run(tmp_path, {"XDG_CACHE_HOME": str(tmp_path / "file" / "cache")})
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("tetherdyn: note: heyoka's compiled-model cache")
    assert "cannot be made (Not a directory): compiling in memory only" in lines[0]


def test_a_file_size_limit_below_the_cache_is_one_note(tmp_path):
    cache = tmp_path / "cache" / "heyoka"
    cache.mkdir(parents=True)
    with open(cache / "cache.db", "wb") as fh:  # a cache of 8 MiB (sparse), a 4 MiB limit
        fh.truncate(8 * 2**20)
    r = _run(tmp_path, {"XDG_CACHE_HOME": str(tmp_path / "cache")}, limit=4 * 2**20)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and "the file-size limit (ulimit -f) of 4 MiB" in lines[0], r.stderr
    assert "[heyoka" not in r.stderr


def test_the_workers_inherit_the_decision_silently(tmp_path):
    r = _run(tmp_path, {"TETHERDYN_JIT_DISK_CACHE": "0", "XDG_CACHE_HOME": str(tmp_path / "x")})
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert not (tmp_path / "x").exists()  # heyoka never touched it


def test_a_good_folder_serves(tmp_path):
    assert jit_cache_problem(str(tmp_path / "new")) is None
    assert os.listdir(tmp_path / "new") == []  # the probe left nothing
