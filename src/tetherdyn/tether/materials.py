"""Tether materials: Young's modulus, density and breaking strength, each with its source.

The values are the fibre (yarn) properties of the manufacturers' data sheets or of a handbook
table; a braided line is less stiff and weaker than its yarn (construction stretch, splices),
which a user gives with ``young_modulus_gpa`` and ``density_kg_m3`` (:func:`custom_material`).
Creep (Dyneema's slow, permanent elongation under sustained load) is not modelled
(docs/decisions.md, "The elastic tether").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..core.errors import InputError

__all__ = ["Material", "MATERIALS", "material", "custom_material"]

_DSM = (
    "DSM Dyneema, fact sheet 'UHMWPE fiber from DSM Dyneema' (ref. CIS YA100, issued "
    "2010-11-15): SK75 and SK78 share one row, tensile strength 3.3-3.9 GPa, tensile modulus "
    "109-132 GPa, elongation at break 3-4 %, density 970-980 kg/m^3; midpoints taken "
    "(SK78 differs from SK75 mainly in creep, which is not modelled)"
)


@dataclass(frozen=True)
class Material:
    """A tether material (yarn properties).

    Attributes
    ----------
    name : str
        Key of :data:`MATERIALS` (or ``"custom"``).
    young_modulus_gpa : float
        Young's modulus E (GPa).
    density_kg_m3 : float
        Density rho (kg/m^3).
    breaking_strength_gpa : float
        Tensile (breaking) strength (GPa); ``inf`` when unknown (a custom material).
    source : str
        Where the numbers come from.
    """

    name: str
    young_modulus_gpa: float
    density_kg_m3: float
    breaking_strength_gpa: float
    source: str

    def __post_init__(self) -> None:
        for key in ("young_modulus_gpa", "density_kg_m3"):
            v = getattr(self, key)
            if (
                isinstance(v, bool)
                or not isinstance(v, (int, float))
                or not (math.isfinite(v) and v > 0)
            ):
                raise InputError(f"tether {key} must be a positive number, got {v!r}")
        if not self.breaking_strength_gpa > 0:
            raise InputError(
                f"tether breaking strength must be positive, got {self.breaking_strength_gpa!r}"
            )

    @property
    def breaking_strain(self) -> float:
        """Strain at break, strength / E (-) (linear to break; ``inf`` when the strength is unknown)."""
        return self.breaking_strength_gpa / self.young_modulus_gpa

    @property
    def wave_speed_km_s(self) -> float:
        """Axial wave speed sqrt(E / rho) (km/s)."""
        return math.sqrt(self.young_modulus_gpa * 1e9 / self.density_kg_m3) * 1e-3


#: the materials table (keys are the scenario's ``[tether] material`` values)
MATERIALS: dict[str, Material] = {
    "dyneema-sk75": Material("dyneema-sk75", 120.0, 975.0, 3.6, _DSM),
    "dyneema-sk78": Material("dyneema-sk78", 120.0, 975.0, 3.6, _DSM),
    "spectra-1000": Material(
        "spectra-1000",
        170.0,
        970.0,
        3.0,
        "Tension Technology International (Deep-Mor), 'Synthetic fibre yarn properties', "
        "Table 1: HMPE (Spectra 1000) specific gravity 0.94-0.97, specific modulus 175 N/tex, "
        "specific strength 3.10 N/tex (approximate yarn values), times rho = 970 kg/m^3",
    ),
    "kevlar-49": Material(
        "kevlar-49",
        135.0,
        1450.0,
        3.62,
        "Kim and Mai, Engineered Interfaces in Fiber Reinforced Composites (Elsevier 1998), "
        "Table 5.10 after Morgan and Allred (1993): Kevlar 49 density 1.45 g/cm^3, tensile "
        "strength 3620 MPa, Young's modulus 135 GPa, elongation at break 2.8 %",
    ),
    "zylon-as": Material(
        "zylon-as",
        180.0,
        1540.0,
        5.8,
        "Toyobo, ZYLON (PBO fiber) Technical Information (revised 2005.6), ZYLON AS: density "
        "1.54 g/cm^3, tensile strength 5.8 GPa (42 cN/dtex), tensile modulus 180 GPa "
        "(1150 cN/dtex), elongation at break 3.5 %",
    ),
}


def material(name: str) -> Material:
    """The material of the table named ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`MATERIALS` (e.g. ``"dyneema-sk78"``).

    Returns
    -------
    Material
        Its row.

    Raises
    ------
    InputError
        For a name not in the table (the message lists them).
    """
    try:
        return MATERIALS[name]
    except (KeyError, TypeError):
        raise InputError(
            f"unknown tether material {name!r}; choose one of {', '.join(MATERIALS)} "
            "(or give young_modulus_gpa and density_kg_m3)"
        ) from None


def custom_material(young_modulus_gpa: float, density_kg_m3: float) -> Material:
    """A material given by its modulus and density (breaking strength unknown).

    Parameters
    ----------
    young_modulus_gpa : float
        Young's modulus E (GPa), > 0.
    density_kg_m3 : float
        Density (kg/m^3), > 0.

    Returns
    -------
    Material
        Named ``"custom"``, with an unknown (infinite) breaking strength.

    Raises
    ------
    InputError
        A modulus or density that is not a positive number.
    """
    return Material(
        "custom", young_modulus_gpa, density_kg_m3, math.inf, "given by the user (E, rho)"
    )
