"""Design helper: the tether length as the analyst's knob (paper section V).

For a family and a given (a, i): the frozen eccentricity as a function of L
(:func:`.families.solve` for e on an L grid, then the exact L of a required e by
the closed form for L), the length that minimises e, and the lengths that keep
the periapsis altitude a (1 - e) - R above h. Units: km, rad.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .families import SecularModel, solve

__all__ = ["eccentricity_vs_length", "design_length"]


def eccentricity_vs_length(
    family: str, model: SecularModel, a_km: float, i_rad: float, lengths_km
) -> np.ndarray:
    """Frozen e (low-e root) for each L [km]; NaN where the family has no orbit."""
    e = solve(family, model, a_km=a_km, i_rad=i_rad, length_km=np.asarray(lengths_km, float))
    return e[..., 0]


def design_length(
    family: str,
    model: SecularModel,
    a_km: float,
    i_rad: float,
    *,
    e_target: float | None = None,
    min_periapsis_alt_km: float | None = None,
    length_max_km: float = 500.0,
    n: int = 5001,
) -> dict:
    """Answer "for this a and i, what tether length gives the lowest (or a required) e,
    or keeps periapsis above h km".

    Returns a dict: ``lowest`` (min e over 0 <= L <= length_max and the L achieving it),
    ``for_e_target`` (every L with exactly e = e_target, closed form),
    ``periapsis_ok_km`` (intervals of L in which the frozen orbit exists with periapsis
    altitude >= h), and the sampled curve.
    """
    R = model.radius_km
    if not a_km > R:
        raise InputError(f"a = {a_km} km must exceed the radius {R} km")
    L = np.linspace(0.0, length_max_km, n)
    e = eccentricity_vs_length(family, model, a_km, i_rad, L)
    out: dict = {
        "family": family,
        "a_km": a_km,
        "i_deg": math.degrees(i_rad),
        "length_max_km": length_max_km,
    }
    f = np.isfinite(e)
    if f.any():
        k = int(np.nanargmin(e))
        out["lowest"] = {"e": float(e[k]), "length_km": float(L[k])}
        # refine: where e reaches 0, the exact length follows from the closed form
        L0 = solve(family, model, a_km=a_km, e=0.0, i_rad=i_rad)[0]
        if np.isfinite(L0) and L0 <= length_max_km:
            out["lowest"] = {"e": 0.0, "length_km": float(L0)}
    else:
        out["lowest"] = None
    if e_target is not None:
        if not 0 <= e_target < 1:
            raise InputError(f"e_target must be in [0, 1), got {e_target}")
        Lt = solve(family, model, a_km=a_km, e=e_target, i_rad=i_rad)[0]
        out["for_e_target"] = {"e": e_target, "length_km": [float(Lt)] if np.isfinite(Lt) else []}
    if min_periapsis_alt_km is not None:
        alt = a_km * (1 - e) - R
        good = f & (alt >= min_periapsis_alt_km)
        intervals = []
        k = 0
        while k < n:
            if good[k]:
                j = k
                while j + 1 < n and good[j + 1]:
                    j += 1
                intervals.append([float(L[k]), float(L[j])])
                k = j + 1
            else:
                k += 1
        out["periapsis_ok_km"] = {
            "min_periapsis_alt_km": min_periapsis_alt_km,
            "length_intervals_km": intervals,
        }
    out["curve"] = {
        "length_km": L[:: max(1, n // 200)].tolist(),
        "e": e[:: max(1, n // 200)].tolist(),
    }
    return out
