"""The CLI's one error policy: bad flags, warnings after the result, internal errors, one vocabulary."""

from __future__ import annotations

import json
import sys

import pytest

from tetherdyn.core.errors import InputError

from ..support import BASE, cli, files_in, one_line_error

FLAG_CASES = [
    ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "50", "--argp-deg", "nan"],
    ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "50", "--max-days", "nan"],
    ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "50", "--max-days", "inf"],
    ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "50", "--max-days", "1e300"],
    ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "50", "--max-days", "-1"],
    ["explore", "--length-max-km", "inf"],
    ["explore", "--length-step-km", "1e-6"],
    ["frozen", "locus", "--argp-deg", "90", "--length-km", "nan"],
    ["precession", "rate", "--phi1-deg", "nan"],
    ["frozen", "find", "--a-km", "3476", "--i-deg", "50", "--zonal-degree", "100"],
    [
        "frozen",
        "design",
        "--argp-deg",
        "90",
        "--a-km",
        "3476",
        "--i-deg",
        "50",
        "--length-max-km",
        "-1",
    ],
    ["precession", "field", "--i-deg", "30", "--out", "field.png"],
    ["propagate", "NOSUCH.toml"],
    ["frozen", "locus", "--argp-deg", "90", "--out", "."],
    ["explore", "--out", "."],
    ["sweep", "x.toml", "--scheduler", "foo://bar"],
    # found by tests/cli/test_fuzz.py: these hung (tether longer than the periapsis altitude, an
    # orbit far beyond the Hill sphere in the secular model, a long explorer slider)
    ["frozen", "lifetime", "--a-km", "3476", "--e", "0.1", "--i-deg", "50", "--length-km", "1692"],
    ["frozen", "lifetime", "--a-km", "1e7", "--e", "0.1", "--i-deg", "50"],
    ["explore", "--length-max-km", "1e5", "--length-step-km", "100"],
    ["explore", "--a-km", "1e7"],
]


@pytest.mark.parametrize("args", FLAG_CASES, ids=[" ".join(a[:3] + a[-2:]) for a in FLAG_CASES])
def test_bad_flag_is_one_line_exit_2(args, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if args[0] == "sweep":
        (tmp_path / "x.toml").write_text(
            "[scenario]\n"
            + BASE.replace("[", "[scenario.").replace("[scenario.scenario", "[scenario")
            + '\n[grid]\n"orbit.i_deg" = [40.0, 50.0]\n'
        )
    before = files_in(tmp_path)
    code, _, err = cli(capsys, *args)
    assert code == 2, err
    one_line_error(err)
    assert files_in(tmp_path) == before


def test_warnings_never_before_the_error_line(tmp_path, capsys):
    import warnings

    from tetherdyn.cli.errors import run_command

    def noisy():
        warnings.warn("something odd", stacklevel=2)
        raise InputError("bad")

    assert run_command(noisy) == 2
    err = capsys.readouterr().err
    assert err == "tetherdyn: error: bad\n"


def test_a_library_warning_is_one_line_after_the_work_and_resource_warnings_are_not_said(capsys):
    """A sweep cut by Ctrl-C printed an import's unclosed .pyc as a second line."""
    import warnings

    from tetherdyn.cli.errors import run_command

    def noisy():
        warnings.warn("unclosed file <_io.FileIO name='x.pyc'>", ResourceWarning, stacklevel=2)
        warnings.warn("something odd\nover two lines", UserWarning, stacklevel=2)
        print("done", file=sys.stderr)
        return 0

    assert run_command(noisy) == 0
    err = capsys.readouterr().err
    assert err == "done\ntetherdyn: warning: UserWarning: something odd over two lines\n", err


def test_internal_errors_are_one_line_exit_1(capsys):
    from tetherdyn.cli.errors import run_command

    def broken():
        raise KeyError("oops")

    assert run_command(broken) == 1
    err = capsys.readouterr().err
    one_line_error(err)
    assert "--debug" in err


def _subparsers(parser):
    import argparse

    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for name, sp in a.choices.items():
                yield name, sp
                yield from ((f"{name} {n}", p) for n, p in _subparsers(sp))


def test_every_option_has_help_and_one_vocabulary():
    import argparse

    from tetherdyn.cli import build_parser

    for name, sp in _subparsers(build_parser()):
        dests = {}
        for a in sp._actions:
            if not a.option_strings or isinstance(a, argparse._HelpAction):
                continue
            if a.help == argparse.SUPPRESS:
                assert a.option_strings == ["--primary"]  # the deprecated alias of --preset
                continue
            assert a.help, (name, a.option_strings)
            dests[a.option_strings[0]] = a
        assert "--primary" not in dests, name
        help_text = sp.format_help()
        for opt, a in dests.items():
            if a.default not in (None, False, argparse.SUPPRESS) and a.nargs != 0:
                assert "default" in (a.help or "") or "(default: " in help_text, (name, opt)


def test_precession_primary_alias_still_works(tmp_path, capsys):
    code, out, _ = cli(capsys, "precession", "rate", "--primary", "europa", "--a-km", "3000")
    code2, out2, _ = cli(capsys, "precession", "rate", "--preset", "europa", "--a-km", "3000")
    assert code == code2 == 0 and out == out2


def test_frozen_design_prints_a_table(capsys):
    code, out, _ = cli(
        capsys,
        "frozen",
        "design",
        "--argp-deg",
        "90",
        "--a-km",
        "3476",
        "--i-deg",
        "50",
        "--e-target",
        "0.05",
        "--min-periapsis-alt-km",
        "1000",
    )
    assert code == 0 and "[" not in out and "lowest e" in out and "11.0177 km" in out


def test_frozen_solve_json_names_the_perturber(capsys):
    code, out, _ = cli(
        capsys,
        "frozen",
        "solve",
        "--argp-deg",
        "90",
        "--a-km",
        "3476",
        "--e",
        "0.1",
        "--length-km",
        "40",
        "--json",
    )
    assert code == 0 and json.loads(out)["perturber"] == "earth"


def test_presets_show_sources(capsys):
    code, out, _ = cli(capsys, "presets")
    assert code == 0 and out.count("source:") >= 4
    sources = [ln for ln in out.splitlines() if "source:" in ln]
    # the sources, not the docstrings' numpydoc sections
    assert not any("Returns" in ln or "---" in ln for ln in sources), sources
    assert any("Konopliv et al. 2001" in ln for ln in sources)
