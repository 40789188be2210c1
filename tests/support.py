"""Helpers shared by the CLI-level tests: run ``tetherdyn`` in-process, check one-line errors."""

from __future__ import annotations

from pathlib import Path

from tetherdyn.cli import main

ROOT = Path(__file__).resolve().parents[1]

BASE = """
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
length_km = 10.0
spin_period_s = 600.0
[propagation]
model = "full"
duration_days = 0.2
output_step_s = 3600.0
"""


def cli(capsys, *args) -> tuple[int, str, str]:
    """Run ``tetherdyn ARGS`` in this process: (exit code, stdout, stderr); never a traceback."""
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return code, out, err


def one_line_error(err: str) -> None:
    """``err`` is exactly one ``tetherdyn: error: ...`` line."""
    assert err.startswith("tetherdyn: error: ") and err.count("\n") == 1, err


def files_in(d: Path) -> set[str]:
    """Every path below ``d``, relative to it."""
    return {str(p.relative_to(d)) for p in d.rglob("*")}


def write_scenario(tmp_path: Path, days: float = 0.2) -> Path:
    """The :data:`BASE` scenario for ``days`` days, written to ``tmp_path/s.toml``."""
    p = tmp_path / "s.toml"
    p.write_text(BASE.replace("duration_days = 0.2", f"duration_days = {days}"))
    return p


#: the dispersions of the Monte Carlo and covariance tests (as the worked case's, a tenth)
DISPERSIONS = """
[injection]
position_sigma_km = [0.1, 0.1, 0.1]
velocity_sigma_km_s = [1e-4, 1e-4, 1e-4]
[tether]
length_sigma_km = 0.1
spin_period_sigma_s = 1.0
spin_axis_sigma_deg = 0.5
"""


def design_toml(
    days: float,
    step_s: float = 1800.0,
    model: str = "full",
    rtol: float | None = None,
    e: float = 0.1,
    i_deg: float = 51.8,
    spin_period_s: float = 600.0,
    extra: str = "",
) -> str:
    """The nominal design's scenario as TOML (J2 + the Earth, a = 2R, omega = 90 deg, the 40 km
    tether with its plane held): the Monte Carlo and covariance tests' case."""
    tol = "" if rtol is None else f"rtol = {rtol}\n"
    return f"""
[primary]
preset = "moon"
zonal = [2.032366e-4]
[perturber]
preset = "earth"
[orbit]
a_km = 3476.0
e = {e}
i_deg = {i_deg}
argp_deg = 90.0
[tether]
length_km = 40.0
spin_period_s = {spin_period_s}
[propagation]
model = "{model}"
attitude = "held"
duration_days = {days}
output_step_s = {step_s}
{tol}{extra}"""
