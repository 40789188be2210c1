"""Every file we read: a regular file, size-capped before reading, strict UTF-8 (with the byte
offset), KVN numbers by their grammar, a keyword once per block; TOML names in linear time.

Each case was a failure: ``/dev/zero`` read until memory ran out, a FIFO blocked forever, a
1.2e6-line OEM start took 49 s and 1.1 GB, a latin-1 byte in an OPM was an internal error
(exit 1), ``X = 0_071`` read as 71 km, a repeated OPM key silently kept its first value.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tetherdyn.core.errors import InputError
from tetherdyn.core.input_files import MAX_INPUT_BYTES, read_input_text
from tetherdyn.io.state_input import read_oem_first_state, read_opm_state

from ..support import ROOT, cli, one_line_error

OPM = (ROOT / "src/tetherdyn/examples/lunar_state.opm").read_text()
SCENARIO = """
[primary]
preset = "moon"
[orbit]
kind = "{kind}"
file = "{file}"
[propagation]
model = "full"
duration_days = 0.01
output_step_s = 600.0
"""


def _scenario(tmp_path: Path, kind: str, file: str) -> Path:
    p = tmp_path / "s.toml"
    p.write_text(SCENARIO.format(kind=kind, file=file))
    return p


def _propagate(tmp_path, capsys, kind, file):
    code, out, err = cli(
        capsys, "propagate", _scenario(tmp_path, kind, file), "--out", tmp_path / "o.nc"
    )
    assert code == 2 and out == "", err
    one_line_error(err)
    assert not (tmp_path / "o.nc").exists()
    return err


@pytest.mark.parametrize("kind", ["opm", "oem"])
def test_a_device_is_refused_before_reading(tmp_path, capsys, kind):
    err = _propagate(tmp_path, capsys, kind, "/dev/zero")
    assert "/dev/zero is a character device, not a regular file" in err


@pytest.mark.parametrize("kind", ["opm", "oem"])
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path, kind):
    os.mkfifo(tmp_path / "state.fifo")
    s = _scenario(tmp_path, kind, "state.fifo")
    r = subprocess.run(  # a child with a timeout: a regression must fail, not hang the suite
        [sys.executable, "-m", "tetherdyn", "propagate", str(s), "--out", str(tmp_path / "o.nc")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2, r.stderr
    assert "state.fifo is a FIFO (named pipe), not a regular file" in r.stderr


def test_a_file_over_the_cap_is_refused_before_reading(tmp_path, capsys):
    big = tmp_path / "big.oem"
    with open(big, "wb") as fh:  # sparse: 101 MiB that are never read
        fh.write(b"CCSDS_OEM_VERS = 2.0\n")
        fh.truncate(MAX_INPUT_BYTES + 2**20)
    err = _propagate(tmp_path, capsys, "oem", "big.oem")
    assert "is 101 MiB, larger than the 100 MiB such a file may have" in err


def test_a_long_oem_start_stops_at_its_first_state(tmp_path):
    """Only the first state is read: a long tail, even a broken one, is never parsed."""
    tr_text = OEM_TEXT.splitlines()
    head = "\n".join(tr_text[: tr_text.index(FIRST_DATA) + 1])
    (tmp_path / "a.oem").write_text(head + "\n" + "garbage line\n" * 200_000)
    s = read_oem_first_state(tmp_path / "a.oem", "moon")
    assert s.epoch == "2030-03-20T12:00:00.000" and s.r_km[1] == 806.386832752


FIRST_DATA = "2030-03-20T12:00:00.000 0.071777937 806.386832752 3022.685367486 -1.312977663018 0.000116870495 0.0"
OEM_TEXT = f"""CCSDS_OEM_VERS = 2.0
CREATION_DATE = 2026-12-13T00:00:00
ORIGINATOR = TEST

META_START
OBJECT_NAME = T
OBJECT_ID = T-1
CENTER_NAME = MOON
REF_FRAME = ICRF
TIME_SYSTEM = TDB
START_TIME = 2030-03-20T12:00:00.000
STOP_TIME = 2030-03-20T12:10:00.000
META_STOP

{FIRST_DATA}
2030-03-20T12:10:00.000 0.0 806.0 3022.0 -1.3 0.0 0.0
"""


@pytest.mark.parametrize(
    "name, data, where",
    [
        ("latin-1 in a COMMENT", OPM.replace("lunar state", "lunar \xe9tat").encode("latin-1"), 37),
        ("binary", b"\x89PNG\r\n\x1a\n\x00\x00", 0),
        ("UTF-16", OPM.encode("utf-16"), 0),
        ("a NUL byte", OPM.replace("ORIGINATOR", "ORIG\0INATOR").encode(), None),
    ],
)
def test_an_opm_that_is_not_utf8_is_bad_input_with_its_offset(tmp_path, capsys, name, data, where):
    (tmp_path / "x.opm").write_bytes(data)
    err = _propagate(tmp_path, capsys, "opm", "x.opm")
    if where is None:
        assert "is not a text file: a NUL byte at offset" in err
    else:
        assert f"is not UTF-8 text: byte 0x{data[where]:02X} at offset {where}" in err


def test_a_utf8_byte_order_mark_is_dropped(tmp_path):
    (tmp_path / "x.opm").write_bytes(b"\xef\xbb\xbf" + OPM.encode())
    assert read_opm_state(tmp_path / "x.opm", "moon").r_km[0] == 0.071777937


@pytest.mark.parametrize(
    "value", ["0_071", "inf", "nan", "-Infinity", "1e999", "0x1F", "1.0e", "+", "1 2", "١٢"]
)
def test_opm_numbers_follow_the_kvn_grammar(tmp_path, value):
    (tmp_path / "x.opm").write_text(OPM.replace("X = 0.071777937", f"X = {value}"))
    with pytest.raises(InputError, match=r"X (must be a number|overflows)"):
        read_opm_state(tmp_path / "x.opm", "moon")


@pytest.mark.parametrize("value", ["71", "-7.1E+01", ".5", "5.", "+0.071777937"])
def test_kvn_numbers_that_are_numbers(tmp_path, value):
    (tmp_path / "x.opm").write_text(OPM.replace("X = 0.071777937", f"X = {value}"))
    assert read_opm_state(tmp_path / "x.opm", "moon").r_km[0] == float(value)


def test_a_repeated_opm_key_is_refused(tmp_path):
    (tmp_path / "x.opm").write_text(OPM.replace("Y = 806", "X = 5.0 [km]\nY = 806"))
    with pytest.raises(InputError, match="line 14: X is given twice"):
        read_opm_state(tmp_path / "x.opm", "moon")


def test_manoeuvre_blocks_repeat_their_keys(tmp_path):
    man = "MAN_EPOCH_IGNITION = 2030-03-21T00:00:00\nMAN_DURATION = 10.0\n"
    (tmp_path / "x.opm").write_text(OPM + man + man)
    assert read_opm_state(tmp_path / "x.opm", "moon").v_km_s[0] == -1.312977663018


def test_oem_numbers_and_keys(tmp_path):
    (tmp_path / "a.oem").write_text(OEM_TEXT)
    from tetherdyn.io.oem import read_oem

    assert len(read_oem(tmp_path / "a.oem").segments[0].epochs) == 2
    for bad, msg in (
        (OEM_TEXT.replace(" 806.0 ", " 8_06.0 "), "must be a number"),
        (OEM_TEXT.replace(" 806.0 ", " nan "), "must be a number"),
        (OEM_TEXT.replace("OBJECT_ID = T-1", "OBJECT_ID = T-1\nOBJECT_ID = T-2"), "twice"),
    ):
        (tmp_path / "b.oem").write_text(bad)
        with pytest.raises(InputError, match=msg):
            read_oem(tmp_path / "b.oem")


def test_every_text_reader_is_the_one_bounded_reader(tmp_path, capsys):
    """Scenario and sweep files: a device, a FIFO and a non-UTF-8 file, one line each."""
    os.mkfifo(tmp_path / "s.fifo")
    (tmp_path / "bad.toml").write_bytes(b'[primary]\npreset = "m\xf6on"\n')
    for args, want in (
        (["propagate", "/dev/zero"], "scenario /dev/zero is a character device"),
        (["propagate", tmp_path / "s.fifo"], "is a FIFO (named pipe)"),
        (["propagate", tmp_path / "bad.toml"], "is not UTF-8 text: byte 0xF6 at offset 21"),
        (["sweep", "/dev/zero"], "sweep file /dev/zero is a character device"),
        (["sweep", tmp_path / "s.fifo"], "is a FIFO (named pipe)"),
    ):
        code, _, err = cli(capsys, *args, "--out", tmp_path / "o.nc")
        assert code == 2 and want in err, (args, err)
        one_line_error(err)
    (tmp_path / "w.toml").write_text('base = "/dev/zero"\n[grid]\n"orbit.e" = [0.1]\n')
    code, _, err = cli(capsys, "sweep", tmp_path / "w.toml", "--out", tmp_path / "o.nc")
    assert code == 2 and "base scenario /dev/zero is a character device" in err


def test_read_input_text_says_line_and_column(tmp_path):
    (tmp_path / "f").write_bytes(b"ab\ncd\xffe")
    with pytest.raises(InputError, match=r"byte 0xFF at offset 5 \(line 2, column 3\)"):
        read_input_text(tmp_path / "f", "file f")


@pytest.mark.parametrize(
    "text",
    [
        ".".join(["a"] * 20000) + " = 1\n",  # 16.7 s and 2.4 GB in tomllib
        "[" + ".".join(["a"] * 20000) + "]\n",
        " . ".join(['"a"'] * 40) + " = 1\n",
    ],
)
def test_long_dotted_toml_names_are_refused_before_parsing(text, monkeypatch):
    import tomllib

    from tetherdyn.core.validation import parse_toml

    monkeypatch.setattr(tomllib, "loads", lambda t: pytest.fail("parsed"))
    with pytest.raises(InputError, match="a dotted name of more than 32 parts"):
        parse_toml(text)


def test_dots_in_strings_and_values_are_not_names():
    from tetherdyn.core.validation import parse_toml

    dots = ".".join(["a"] * 100)
    d = parse_toml(f'x = "{dots}"\ny = """\n{dots}\n"""\n# {dots}\nz = [1.5, 2.5]\n')
    assert d["x"] == dots and d["z"] == [1.5, 2.5]


AEM = """CCSDS_AEM_VERS = 1.0
CREATION_DATE = 2030-01-01T00:00:00
ORIGINATOR = TEST

META_START
OBJECT_NAME = T
OBJECT_ID = T-1
CENTER_NAME = MOON
REF_FRAME_A = ICRF
REF_FRAME_B = SC_BODY_1
ATTITUDE_DIR = A2B
TIME_SYSTEM = TDB
START_TIME = 2030-01-01T00:00:00
STOP_TIME = 2030-01-01T00:01:00
ATTITUDE_TYPE = QUATERNION
META_STOP

DATA_START
2030-01-01T00:00:00 0 0 0 1
2030-01-01T00:01:00 0 0 0 1
DATA_STOP
"""


@pytest.mark.parametrize(
    "edit, words",
    [
        (("META_START\n", ""), "META_STOP out of place"),  # was IndexError (the fuzz suite)
        (("META_STOP\n", ""), "DATA_START out of place"),
        (("DATA_START\n", ""), "outside a metadata or data block"),
        (("DATA_STOP\n", ""), "ends inside a block"),
        (("2030-01-01T00:00:00 0 0 0 1\n2030-01-01T00:01:00 0 0 0 1\n", ""), "without data"),
        (("ORIGINATOR = TEST\n", "ORIGINATOR\n"), "expected KEY = VALUE"),
        (("ORIGINATOR = TEST\n", "ORIGINATOR = A\nORIGINATOR = B\n"), "given twice"),
    ],
)
def test_an_aem_out_of_order_is_one_line(tmp_path, edit, words):
    from tetherdyn.io.aem import read_aem

    p = tmp_path / "x.aem"
    p.write_text(AEM.replace(*edit, 1))
    with pytest.raises(InputError, match=words):
        read_aem(p)
    p.write_text(AEM)
    (seg,) = read_aem(p)
    assert seg.quaternions.shape == (2, 4) and len(seg.epochs) == 2
