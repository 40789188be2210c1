"""Nonsense refused: every number against the one table of physical limits, the one spin rule for
``propagate`` and ``precession``, perturber presets only around their own primaries.

Each case ran with exit 0 before: end masses of 1e300, 9.2e18 or 1e-300 kg, a 1e300 kg cable,
``duration_days = 1e-300``, angles of 1e20 to 1e300 deg, Jupiter 671 100 km from the Moon, a
2780 km tether with its tips at 14.6 km/s, ``precession rate --spin-period-s 1e7`` (n/Omega =
544, which ``propagate`` refused as a slack cable) and ``1e-9``.
"""

from __future__ import annotations

import pytest

from tetherdyn.core.validation import PHYSICAL_LIMITS

from ..support import BASE, cli, files_in, one_line_error

NONSENSE = {
    "mass1_kg = 1e300": ("[tether]\n", "[tether]\nmass1_kg = 1e300\n", "mass1_kg must lie in"),
    "mass2_kg = 9.2e18": ("[tether]\n", "[tether]\nmass2_kg = 9.2e18\n", "mass2_kg must lie in"),
    "mass1_kg = 1e-300": ("[tether]\n", "[tether]\nmass1_kg = 1e-300\n", "mass1_kg must lie in"),
    "cable_mass_kg = 1e300": (
        "[tether]\n",
        "[tether]\ncable_mass_kg = 1e300\n",
        "cable_mass_kg must lie in",
    ),
    "duration_days = 1e-300": (
        "duration_days = 0.2",
        "duration_days = 1e-300",
        "duration_days must lie in",
    ),
    "output_step_s = 1e-300": (
        "output_step_s = 3600.0",
        "output_step_s = 1e-300",
        "output_step_s must lie in",
    ),
    "Jupiter around the Moon": (
        'preset = "earth"',
        'preset = "jupiter"',
        "is Jupiter seen from europa or ganymede, not from moon",
    ),
    "jupiter-europa around the Moon": (
        'preset = "earth"',
        'preset = "jupiter-europa"',
        "is measured around europa, not moon",
    ),
    "2780 km tether at 600 s": (
        "length_km = 10.0",
        "length_km = 2780.0",
        "its tip moves at 14.6 km/s",
    ),
    "spin period 1e7 s": (
        "spin_period_s = 600.0",
        "spin_period_s = 1e7",
        "n/Omega_perp = 544",
    ),
    "spin period 1e-9 s": (
        "spin_period_s = 600.0",
        "spin_period_s = 1e-9",
        "spin period must lie in [1,",
    ),
    "a_km = 1e20 without a perturber": (
        'preset = "earth"',
        'preset = "none"',
        "a_km must lie in",
    ),
}
ANGLES = [
    (sec, key, v)
    for sec, key in (
        ("orbit", "raan_deg"),
        ("orbit", "argp_deg"),
        ("orbit", "mean_anomaly_deg"),
        ("tether", "phi1_deg"),
        ("tether", "phi2_deg"),
        ("tether", "phi3_deg"),
        ("perturber", "phase_deg"),
    )
    for v in (1e20, -1e300, 360.5)
]


def _bad(tmp_path, capsys, text, want):
    (tmp_path / "s.toml").write_text(text)
    code, out, err = cli(capsys, "propagate", tmp_path / "s.toml", "--out", tmp_path / "o.nc")
    assert code == 2 and out == "", err
    one_line_error(err)
    assert want in err, err
    assert files_in(tmp_path) == {"s.toml"}
    return err


@pytest.mark.parametrize("case", list(NONSENSE))
def test_nonsense_is_refused_with_its_reason(tmp_path, capsys, case):
    old, new, want = NONSENSE[case]
    text = BASE.replace(old, new, 1)
    if case.startswith("a_km"):
        text = text.replace("a_km = 3476.0", "a_km = 1e20")
    _bad(tmp_path, capsys, text, want)


@pytest.mark.parametrize("sec, key, value", ANGLES)
def test_angles_beyond_a_turn_are_refused(tmp_path, capsys, sec, key, value):
    import tomllib

    import tomli_w

    d = tomllib.loads(BASE)
    d[sec][key] = value
    text = tomli_w.dumps(d)
    err = _bad(tmp_path, capsys, text, f"[{sec}] {key} must lie in [-360, 360] deg")
    assert PHYSICAL_LIMITS["angle_deg"].reason in err


def test_angles_within_a_turn_are_taken(tmp_path, capsys):
    text = BASE.replace("[orbit]\n", "[orbit]\nraan_deg = -359.5\nmean_anomaly_deg = 360.0\n", 1)
    (tmp_path / "s.toml").write_text(text)
    code, _, err = cli(capsys, "propagate", tmp_path / "s.toml", "--out", tmp_path / "o.nc")
    assert code == 0, err


@pytest.mark.parametrize(
    "args, want",
    [
        (["rate", "--spin-period-s", "1e7"], "n/Omega_perp = 544"),
        (["rate", "--spin-period-s", "1e-9"], "--spin-period-s must lie in [1,"),
        (["period", "--spin-period-max-s", "1e6"], "--spin-period-max-s: a spin period of 1e+06 s"),
        (["rate", "--phi1-deg", "1e3"], "must lie in [-360, 360]"),
    ],
)
def test_precession_takes_the_spin_rule_of_propagate(capsys, args, want):
    code, out, err = cli(capsys, "precession", *args)
    assert code == 2 and out == "", err
    one_line_error(err)
    assert want in err


def test_the_spin_rule_is_the_taut_cable_at_periapsis(tmp_path, capsys):
    """The boundary Omega_perp = sqrt(mu / r_p^3): just faster runs, just slower is refused, in
    both commands (the tension s (Omega^2 - mu / r^3) across the radius, docs/physics.md 4)."""
    import math

    from tetherdyn.environment.bodies import moon

    r_p = 3476.0 * 0.9
    period = 2 * math.pi / math.sqrt(moon().mu_km3_s2 / r_p**3)
    for p, ok in ((period * 0.999, True), (period * 1.001, False)):
        code, _, err = cli(capsys, "precession", "rate", "--spin-period-s", repr(p))
        assert (code == 0) == ok, err


def test_perturber_presets_around_their_own_primaries():
    from tetherdyn.core.errors import InputError
    from tetherdyn.environment.bodies import (
        PERTURBER_PRESETS,
        PERTURBER_PRIMARY,
        perturber_preset,
        primary_preset,
    )

    assert set(PERTURBER_PRIMARY) == set(PERTURBER_PRESETS)
    for name, prim in PERTURBER_PRIMARY.items():
        assert perturber_preset(name, primary_preset(prim)) is not None
        for other in {"moon", "europa", "ganymede", "enceladus", "titan"} - {prim}:
            with pytest.raises(InputError, match="measured around"):
                perturber_preset(name, primary_preset(other))
    assert perturber_preset("jupiter", primary_preset("ganymede")).distance_km == 1070400.0
    assert perturber_preset("saturn", primary_preset("titan")).distance_km == 1221870.0


def test_cli_flags_take_their_ranges_from_the_table():
    from tetherdyn.cli.options import RANGES

    by = {k: (lo, hi) for k, lo, hi, *_ in RANGES}
    lim = PHYSICAL_LIMITS
    assert by["_deg"] == (lim["angle_deg"].low, lim["angle_deg"].high)
    assert by["_kg"][1] == lim["end_mass_kg"].high and by["_days"][1] == lim["duration_days"].high


#: the elastic line's numbers (material, cable, damping): each was accepted or failed late
#: (a 1e300 GPa line "stretched without bound", a 1e-300 mm cable "numerical failure
#: (ZeroDivisionError)", exit 1)
LINE = 'model = "elastic"\ndiameter_mm = 1.5\n'
ELASTIC_NONSENSE = {
    "young_modulus_gpa = 1e300": ("young_modulus_gpa = 1e300\ndensity_kg_m3 = 970.0\n", "young_modulus_gpa"),
    "young_modulus_gpa = 1e-300": ("young_modulus_gpa = 1e-300\ndensity_kg_m3 = 970.0\n", "young_modulus_gpa"),
    "density_kg_m3 = 1e300": ("young_modulus_gpa = 116.0\ndensity_kg_m3 = 1e300\n", "density_kg_m3"),
    "density_kg_m3 = 1e-300": ("young_modulus_gpa = 116.0\ndensity_kg_m3 = 1e-300\n", "density_kg_m3"),
    "diameter_mm = 1e-300": ('material = "dyneema-sk78"\n', "diameter_mm"),
    "damping_ratio = 1e300": ('material = "dyneema-sk78"\ndamping_ratio = 1e300\n', "damping_ratio"),
    "damping_ratio = -1": ('material = "dyneema-sk78"\ndamping_ratio = -1.0\n', "damping_ratio"),
}  # fmt: skip


@pytest.mark.parametrize("case", list(ELASTIC_NONSENSE))
def test_the_elastic_lines_numbers_against_the_table(tmp_path, capsys, case):
    extra, row = ELASTIC_NONSENSE[case]
    line = LINE.replace("1.5", "1e-300") if row == "diameter_mm" else LINE
    text = BASE.replace("[tether]\n", "[tether]\n" + line + extra, 1)
    lim = PHYSICAL_LIMITS[row]
    err = _bad(tmp_path, capsys, text, f"[tether] {row} must lie in [{lim.low:g}, {lim.high:g}]")
    assert lim.reason in err


def test_the_materials_lie_inside_the_table():
    """The named materials' data-sheet numbers are inside the rows a user's numbers must meet."""
    from tetherdyn.tether.materials import MATERIALS

    for m in MATERIALS.values():
        for row in ("young_modulus_gpa", "density_kg_m3"):
            lim = PHYSICAL_LIMITS[row]
            assert lim.low <= getattr(m, row) <= lim.high, (m.name, row)


def test_tether_modes_takes_the_table_too(capsys):
    args = ["--length-km", "40", "--mass1-kg", "500", "--mass2-kg", "500"]
    args += ["--spin-period-s", "600", "--density-kg-m3", "970", "--diameter-mm", "1.5"]
    code, out, err = cli(capsys, "tether", "modes", *args, "--young-modulus-gpa", "1e300")
    assert code == 2 and out == "", err
    one_line_error(err)
    lim = PHYSICAL_LIMITS["young_modulus_gpa"]
    assert f"young_modulus_gpa must lie in [{lim.low:g}, {lim.high:g}] GPa" in err  # not "slack"
