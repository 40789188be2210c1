"""Writes that fail for want of room: one line naming the cause and the file, exit 1, the old
file kept, no temporary left; the SPK (SPICE hides its write errors) is read back first.

Room runs out for real: a child process under ``RLIMIT_FSIZE`` (EFBIG: any user, any CI), and a
64 KiB tmpfs (ENOSPC) where this process may mount one (root).
"""

from __future__ import annotations

import errno
import os
import resource
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from ..support import cli, files_in, one_line_error, write_scenario


def _limited(limit_bytes: int):
    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))

    return apply


def _run(args, cwd: Path, limit_bytes: int | None = None, env=None):
    return subprocess.run(
        [sys.executable, *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
        preexec_fn=_limited(limit_bytes) if limit_bytes else None,
        env={**os.environ, **(env or {})},
    )


SPK_SCRIPT = textwrap.dedent(
    """
    import resource, sys
    from tetherdyn.workflows import scenario as scn
    from tetherdyn.workflows.runner import run_scenario
    from tetherdyn.io.spk import write_spk
    from tetherdyn.io.atomic import OutputWriteError
    tr = run_scenario(scn.load("s.toml"))
    lim = int(sys.argv[1])
    resource.setrlimit(resource.RLIMIT_FSIZE, (lim, lim))
    try:
        write_spk(tr, "x.bsp")
    except OutputWriteError as exc:
        print("refused:", exc)
    else:
        print("written")
    """
)


def test_spk_cut_by_the_file_size_limit_is_refused_and_the_old_kernel_kept(tmp_path):
    """SPICE wrote 60000 of 166912 bytes and said nothing (exit 0, the old file replaced by a
    kernel claiming full coverage): now the kernel is read back before the rename."""
    write_scenario(tmp_path, days=1.0)
    (tmp_path / "s.toml").write_text(
        (tmp_path / "s.toml").read_text().replace("3600.0", "30.0")  # 2881 samples
    )
    (tmp_path / "spk.py").write_text(SPK_SCRIPT)
    (tmp_path / "x.bsp").write_bytes(b"OLD")
    r = _run(["spk.py", "60000"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "refused: cannot write x.bsp: the file would exceed the file-size limit" in r.stdout
    assert (tmp_path / "x.bsp").read_bytes() == b"OLD"
    assert files_in(tmp_path) == {"s.toml", "spk.py", "x.bsp"}
    r = _run(["spk.py", str(10**7)], tmp_path)  # room enough: written and readable
    assert "written" in r.stdout, r.stdout + r.stderr
    import spiceypy as sp

    cover = sp.spkcov(str(tmp_path / "x.bsp"), -10001)
    assert sp.wncard(cover) == 1 and sp.wnfetd(cover, 0)[1] - sp.wnfetd(cover, 0)[0] == 86400.0


def test_netcdf_cut_by_the_file_size_limit_names_the_cause(tmp_path):
    """netCDF/HDF5 says only "NetCDF: HDF error" (was: internal error, exit 1)."""
    s = write_scenario(tmp_path, days=0.3)
    (tmp_path / "o.nc").write_bytes(b"OLD")
    r = _run(
        ["-m", "tetherdyn", "propagate", str(s), "--out", "o.nc", "--no-progress"],
        tmp_path,
        limit_bytes=20000,
        env={"XDG_CACHE_HOME": str(tmp_path / "cache")},
    )
    assert r.returncode == 1, r.stderr
    lines = r.stderr.splitlines()
    assert all(ln.startswith("tetherdyn: ") for ln in lines), r.stderr  # no raw library lines
    assert lines[-1] == (
        "tetherdyn: error: cannot write o.nc: the file would exceed the file-size limit "
        "(ulimit -f) or the file system's (File too large); the earlier file, if any, is kept"
    )
    assert (tmp_path / "o.nc").read_bytes() == b"OLD"
    assert {p for p in files_in(tmp_path) if not p.startswith("cache")} == {"s.toml", "o.nc"}


@pytest.fixture
def small_disk(tmp_path):
    """A 64 KiB tmpfs (root only; skipped elsewhere)."""
    d = tmp_path / "small"
    d.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(d)], capture_output=True
    )
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    try:
        yield d
    finally:
        subprocess.run(["umount", str(d)], check=False)


@pytest.mark.parametrize("fmt", ["--out", "--csv", "--oem", "--aem", "--spk"])
def test_every_output_on_a_full_disk_says_the_disk_is_full(small_disk, tmp_path, capsys, fmt):
    s = write_scenario(tmp_path, days=1.0)
    s.write_text(s.read_text().replace("3600.0", "30.0"))
    ext = {"--out": "nc", "--csv": "csv", "--oem": "oem", "--aem": "aem", "--spk": "bsp"}[fmt]
    target = small_disk / f"x.{ext}"
    target.write_bytes(b"OLD")
    args = [fmt, target] + (["--out", tmp_path / "o.nc"] if fmt != "--out" else [])
    code, _, err = cli(capsys, "propagate", s, *args, "--no-progress")
    assert code == 1, err
    one_line_error(err)
    assert f"cannot write {target}: the disk is full (No space left on device)" in err
    assert target.read_bytes() == b"OLD" and os.listdir(small_disk) == [target.name]


def test_a_raw_os_error_of_the_table_is_said_with_its_cause(tmp_path, capsys, monkeypatch):
    """An OSError outside the writers (a folder made on a full disk) uses the same table."""
    s = write_scenario(tmp_path)

    def full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp_path / "w.nc.parts"))

    import tetherdyn.workflows.runner as runner

    monkeypatch.setattr(runner, "run_scenario", full)
    code, _, err = cli(capsys, "propagate", s, "--out", tmp_path / "o.nc")
    assert code == 1
    assert err == (
        f"tetherdyn: error: the disk is full (No space left on device): {tmp_path / 'w.nc.parts'}\n"
    )


def test_a_library_failure_with_room_to_spare_is_not_called_a_full_disk(tmp_path):
    from tetherdyn.io.atomic import atomic_write

    (tmp_path / "a.nc").write_text("old")

    def broken(tmp):
        Path(tmp).write_bytes(b"x" * 100)
        raise RuntimeError("NetCDF: HDF error")

    with pytest.raises(RuntimeError, match="HDF error"):
        atomic_write(tmp_path / "a.nc", broken, text=False, pass_path=True)
    assert os.listdir(tmp_path) == ["a.nc"] and (tmp_path / "a.nc").read_text() == "old"


def test_probe_room_sees_the_file_size_limit(tmp_path):
    script = textwrap.dedent(
        """
        import resource, errno
        from tetherdyn.io.atomic import probe_room
        open("f", "wb").write(b"x" * 1000)
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))
        print(probe_room("f", 1000), probe_room("f", 10**6) == errno.EFBIG)
        """
    )
    r = _run(["-c", script], tmp_path)
    assert r.stdout.split() == ["None", "True"], r.stderr
    assert (tmp_path / "f").stat().st_size == 1000  # cut back to its size
