"""Checked option types for every subcommand: one place for the range of each numeric flag.

Every ``type=float`` or ``type=int`` option added to a tetherdyn parser goes through
:func:`checked_type`: the value must be finite, and its range follows from the unit in the
option's name (the house rule of units in names), e.g. ``--length-km`` >= 0, ``--spin-period-s``
> 0, ``--max-days`` in (0, 1e6], ``--e`` in [0, 1). A value outside is an argparse usage error:
one line ``tetherdyn: error: argument --x: ...`` and exit 2, before anything runs. Options
whose physics needs a narrower range check it where the physics lives.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from ..core.validation import MAX_SAMPLES
from ..core.validation import PHYSICAL_LIMITS as _LIMITS

__all__ = ["INT_RANGES", "RANGES", "HelpFormatter", "checked_type", "epoch_type"]

#: float ranges by option name (exact names first, then unit suffixes; the first match applies):
#: (name or suffix, low, high, low included, high included); masses, durations and angles take
#: the bounds of the one table of physical limits (tetherdyn.core.validation.PHYSICAL_LIMITS)
RANGES: list[tuple[str, float, float, bool, bool]] = [
    ("e", 0.0, 1.0, True, False),
    ("e_target", 0.0, 1.0, True, False),
    ("_km", 0.0, 1e9, True, True),  # lengths, radii, semi-major axes, altitudes
    ("_mm", _LIMITS["diameter_mm"].low, _LIMITS["diameter_mm"].high, True, True),  # cables
    ("_gpa", _LIMITS["young_modulus_gpa"].low, _LIMITS["young_modulus_gpa"].high, True, True),
    ("_kg_m3", _LIMITS["density_kg_m3"].low, _LIMITS["density_kg_m3"].high, True, True),
    ("_kg", 0.0, _LIMITS["end_mass_kg"].high, True, True),  # masses
    ("_days", 0.0, _LIMITS["duration_days"].high, False, True),  # ~ 2700 years
    ("_s", 0.0, 1e12, False, True),  # periods, steps
    ("_deg", _LIMITS["angle_deg"].low, _LIMITS["angle_deg"].high, True, True),  # angles
]

#: int ranges by option name
INT_RANGES: dict[str, tuple[int, int]] = {
    "workers": (1, 1024),
    "samples": (1, MAX_SAMPLES),
    "seed": (0, 2**63 - 1),
    "n": (1, 100000),
    "zonal_degree": (2, 100),
    "beads": (int(_LIMITS["beads"].low), int(_LIMITS["beads"].high)),
}


def _matches(dest: str, key: str) -> bool:
    return dest == key if not key.startswith("_") else dest.endswith(key)


def _float_range(dest: str):
    for key, *rng in RANGES:
        if _matches(dest, key):
            return rng
    return None


def checked_type(dest: str, base: Callable) -> Callable:
    """The argparse ``type`` for option ``dest`` with its range check (:data:`RANGES`,
    :data:`INT_RANGES`).

    Parameters
    ----------
    dest : str
        The option's destination name (its unit suffix selects the range).
    base : Callable
        ``float`` or ``int``.

    Returns
    -------
    Callable
        ``parse(text) -> float | int``, raising ``argparse.ArgumentTypeError`` outside the range.
    """
    if base is float:
        rng = _float_range(dest)

        def parse_float(text: str) -> float:
            try:
                v = float(text)
            except ValueError:
                raise argparse.ArgumentTypeError(f"not a number: {text[:40]!r}") from None
            if not math.isfinite(v):
                raise argparse.ArgumentTypeError(f"must be a finite number, got {text[:40]!r}")
            if rng is not None:
                lo, hi, lo_incl, hi_incl = rng
                if v > hi or v < lo or (v == lo and not lo_incl) or (v == hi and not hi_incl):
                    left, right = "[" if lo_incl else "(", "]" if hi_incl else ")"
                    raise argparse.ArgumentTypeError(
                        f"must lie in {left}{lo:g}, {hi:g}{right}, got {v:g}"
                    )
            return v

        return parse_float
    if base is int:
        lo, hi = INT_RANGES.get(dest, (-(10**9), 10**9))

        def parse_int(text: str) -> int:
            try:
                v = int(text)
            except ValueError:
                raise argparse.ArgumentTypeError(f"not an integer: {text[:40]!r}") from None
            if not lo <= v <= hi:
                raise argparse.ArgumentTypeError(f"must lie in [{lo}, {hi}], got {v}")
            return v

        return parse_int
    return base


def epoch_type(option: str) -> Callable[[str], str]:
    """The argparse ``type`` of an epoch option: TDB as written, or ``Z``/``UTC``/``TT``/``TAI``
    converted to TDB (:func:`tetherdyn.core.epochs.epoch_to_tdb`).

    Parameters
    ----------
    option : str
        The option (``--epoch``), for the message.

    Returns
    -------
    Callable
        ``parse(text) -> str``, raising ``argparse.ArgumentTypeError`` for a bad epoch.
    """

    def parse_epoch_option(text: str) -> str:
        from ..core.epochs import epoch_to_tdb
        from ..core.errors import InputError

        try:
            return epoch_to_tdb(text, option)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse_epoch_option


class HelpFormatter(argparse.HelpFormatter):
    """Shows ``(default: X)`` after every option whose help does not already name its default."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (
            action.default not in (None, False, argparse.SUPPRESS)
            and "default" not in text
            and action.option_strings
            and action.nargs != 0
        ):
            text += " (default: %(default)s)"
        return text
