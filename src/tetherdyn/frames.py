"""Body mean-equator frames and their orientation in ICRF (IAU/WGCCRE constant pole terms).

The models integrate in an inertial frame whose z axis is the primary's mean pole. For export
to ICRF-based tools (Orekit, GMAT) its x axis is taken as the IAU node: the ascending node of
the body's mean equator on the ICRF equator, ``Q = z_ICRF x pole``. Poles: constant terms of the
IAU Working Group on Cartographic Coordinates and Rotational Elements (Archinal et al. 2011,
Celest. Mech. Dyn. Astr. 109, 101-135; the periodic terms are dropped: the frame is inertial).
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError

__all__ = ["IAU_POLES_DEG", "pole_rotation", "mean_equator_to_icrf"]

#: (right ascension, declination) of the mean pole in ICRF [deg]
IAU_POLES_DEG = {
    "moon": (269.9949, 66.5392),
    "europa": (268.08, 64.51),
    "ganymede": (268.20, 64.57),
    "enceladus": (40.66, 83.52),
    "titan": (39.4827, 83.4279),
}


def pole_rotation(pole_ra_deg: float, pole_dec_deg: float) -> np.ndarray:
    """3x3 matrix from body mean-equator axes to ICRF axes, x along the IAU node.

    Columns are the body axes expressed in ICRF: ``r_icrf = R @ r_body``.
    """
    a, d = math.radians(pole_ra_deg), math.radians(pole_dec_deg)
    z = np.array([math.cos(d) * math.cos(a), math.cos(d) * math.sin(a), math.sin(d)])
    x = np.array([-math.sin(a), math.cos(a), 0.0])  # = z_ICRF x pole / |.| (alpha + 90 deg on the equator)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def mean_equator_to_icrf(body: str) -> np.ndarray:
    """:func:`pole_rotation` of a preset body by name (e.g. ``"moon"``)."""
    try:
        return pole_rotation(*IAU_POLES_DEG[body.lower()])
    except KeyError:
        raise InputError(f"no IAU pole for {body!r}; known: {sorted(IAU_POLES_DEG)} (give the rotation)") from None
