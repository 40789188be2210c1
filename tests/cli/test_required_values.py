"""An empty option value is refused by every command; a scenario without its sections says what
it runs instead (one note); was: ``--out ""`` quietly the default name, a scenario cut in half
ran as a point mass for the default day without a word."""

from __future__ import annotations

import pytest

from ..support import BASE, cli, files_in, one_line_error

#: values for the required options, so that the empty one is what the parser meets
REQUIRED = {
    "argp_deg": "90",
    "a_km": "3476",
    "e": "0.1",
    "i_deg": "50",
    "length_km": "10",
    "mass1_kg": "500",
    "mass2_kg": "500",
    "spin_period_s": "600",
    "diameter_mm": "1.5",
    "material": "dyneema-sk78",
    "dispersions": "d.toml",
    "samples": "4",
    "out": "o.nc",
}


def _required(words) -> list[str]:
    import argparse

    from tetherdyn.cli import build_parser

    p = build_parser()
    for w in words:
        p = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction)).choices[w]
    out = []
    for a in p._actions:
        if a.required and a.option_strings:
            out += [a.option_strings[0], REQUIRED[a.dest]]
    for g in p._mutually_exclusive_groups:  # one of a required group (tether modes' material)
        if g.required:
            a = g._group_actions[0]
            out += [a.option_strings[0], REQUIRED[a.dest]]
    return out


def _options_of_every_command():
    """(command words, option) for every option that takes a value, of every subcommand."""
    import argparse

    from tetherdyn.cli import build_parser

    out = []

    def walk(parser, words):
        for a in parser._actions:
            if isinstance(a, argparse._SubParsersAction):
                for name, sub in a.choices.items():
                    walk(sub, [*words, name])
            elif a.option_strings and a.nargs != 0 and a.help != argparse.SUPPRESS:
                out.append((tuple(words), a.option_strings[0]))

    walk(build_parser(), [])
    return out


OPTIONS = _options_of_every_command()


def test_the_walk_finds_the_output_options():
    found = set(OPTIONS)
    assert (("propagate",), "--out") in found and (("sweep",), "--out") in found
    assert (("precession", "rate"), "--plot") in found and len(OPTIONS) > 100


@pytest.mark.parametrize(
    "words, option", OPTIONS, ids=lambda x: " ".join(x) if isinstance(x, tuple) else x
)
def test_an_empty_value_is_refused(tmp_path, capsys, monkeypatch, words, option):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(BASE)
    positional = {
        "propagate": ["s.toml"],
        "sweep": ["s.toml"],
        "plot": ["r.nc"],
        "montecarlo": ["s.toml"],
        "covariance": ["s.toml"],
    }.get(words[0], [])
    req = _required(words)
    pairs = [req[k : k + 2] for k in range(0, len(req), 2) if req[k] != option]
    req = [x for pair in pairs for x in pair]
    code, out, err = cli(capsys, *words, *positional, *req, option, "")
    assert code == 2 and out == "", err
    one_line_error(err)
    # a number or a choice says so (argparse's type), anything else "an empty value"
    assert f"argument {option}" in err, err
    assert files_in(tmp_path) == {"s.toml"}


def _scenario_without(*sections: str) -> str:
    keep, out = True, []
    for line in BASE.splitlines():
        if line.startswith("["):
            keep = line.strip("[]") not in sections
        if keep:
            out.append(line)
    return "\n".join(out) + "\n"


def test_a_scenario_cut_in_half_says_what_it_runs(tmp_path, capsys):
    (tmp_path / "s.toml").write_text(_scenario_without("tether", "propagation"))
    code, out, err = cli(capsys, "propagate", tmp_path / "s.toml", "--out", tmp_path / "o.nc")
    assert code == 0, err
    assert err == (
        f"tetherdyn: note: {tmp_path / 's.toml'}: no [tether], no [propagation]: running a point "
        "mass, the full model for 1 day, output every 600 s, rtol 1e-12 (write the sections to "
        "say so)\n"
    )


def test_a_complete_or_explicit_point_mass_scenario_says_nothing(tmp_path, capsys):
    for text in (BASE, BASE.replace("length_km = 10.0", "length_km = 0.0")):
        (tmp_path / "s.toml").write_text(text)
        code, _, err = cli(capsys, "propagate", tmp_path / "s.toml", "--out", tmp_path / "o.nc")
        assert code == 0 and err == "", err


def test_a_sweep_base_without_sections_says_it_once(tmp_path, capsys):
    text = _scenario_without("tether")
    sweep = (
        "\n".join(f"[scenario.{ln[1:]}" if ln.startswith("[") else ln for ln in text.splitlines())
        + '\n[grid]\n"orbit.i_deg" = [40.0, 50.0, 60.0]\n'
    )
    (tmp_path / "w.toml").write_text(sweep)
    code, _, err = cli(
        capsys,
        "sweep",
        tmp_path / "w.toml",
        "--out",
        tmp_path / "w.nc",
        "--workers",
        "1",
        "--no-progress",
    )
    assert code == 0, err
    notes = [ln for ln in err.splitlines() if ln.startswith("tetherdyn: note:")]
    assert notes == [
        "tetherdyn: note: w.toml: base scenario: no [tether]: running a point mass (write the sections to say so)"
    ]


def test_aem_of_an_explicit_point_mass_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    (tmp_path / "s.toml").write_text(BASE.replace("length_km = 10.0", "length_km = 0.0"))
    ran = []
    monkeypatch.setattr("tetherdyn.workflows.runner.run_scenario", lambda *a, **k: ran.append(1))
    code, _, err = cli(capsys, "propagate", tmp_path / "s.toml", "--aem", tmp_path / "a.aem")
    assert code == 2 and not ran and "--aem needs the rod's phase" in err
