"""Published uncertainties of gravity fields, and coefficients drawn from them (Monte Carlo).

A field's sigmas come from one small interface: :data:`SIGMA_SOURCES` maps a field name to a
function ``(degree, order) -> (C, S, sigma_C, sigma_S)`` (normalised, indexed ``[n, m]``, zero
above the order). A field without an entry has no sigmas in tetherdyn's data: the shipped
LP165P table (GMAT's LP165P.cof) carries the coefficients only, so dispersing it is refused with
a message naming the field.

What is drawn is what the model flies: the whole field's ``C_nm, S_nm`` (every retained pair,
:func:`tetherdyn.environment.gravity_field.coefficient_pairs`), or, for a primary with a zonal
list, its ``J_2..J_N``, whose sigmas are ``sqrt(2n + 1) sigma(C_n0)`` (``J_n = -sqrt(2n + 1)
C_n0``) of the field the list was taken from (recognised by its values, :func:`zonal_source`).
Each coefficient is drawn independently, ``x + scale * sigma * z`` with ``z`` standard normal:
the published tables give 1-sigma values, not their correlations.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    from .bodies import Primary

__all__ = [
    "SIGMA_SOURCES",
    "KNOWN_FIELDS",
    "GravityDispersion",
    "gravity_dispersion",
    "zonal_source",
]


def _grgm1200a_sigmas(degree: int, order: int) -> tuple:
    """GRGM1200A's coefficients and calibrated sigmas (the PDS SHADR table's columns 5, 6)."""
    from .gravity_field import _sha_table

    t = _sha_table("grgm1200a", degree, order)
    return t.C, t.S, t.sigma_C, t.sigma_S


#: field name -> ``(degree, order) -> (C, S, sigma_C, sigma_S)``; fields with published sigmas
SIGMA_SOURCES: dict[str, Callable[[int, int], tuple]] = {"grgm1200a": _grgm1200a_sigmas}


def _lp165p_coefficients(degree: int, order: int) -> tuple:
    from .gravity_field import lp165p

    f = lp165p(degree, order)
    return f.C, f.S, None, None


#: every field whose zonal list a primary may carry: name -> (degree, order) -> (C, S, ...)
KNOWN_FIELDS: dict[str, Callable[[int, int], tuple]] = {"lp165p": _lp165p_coefficients}

#: a zonal list is a field's when every J_n agrees to this relative difference (presets print
#: seven significant digits)
ZONAL_MATCH_RTOL = 1e-6


@dataclass(frozen=True)
class GravityDispersion:
    """What a Monte Carlo draws of a primary's field: the coefficients, their sigmas, their names.

    Attributes
    ----------
    field : str
        The field the sigmas belong to (``"grgm1200a"``, ...).
    kind : {"whole field", "zonal"}
        Whether the whole field's C_nm, S_nm or the zonal list J_2..J_N is drawn.
    names : tuple of str
        One name per drawn coefficient (``"C2,0"``, ``"S2,1"``, ... or ``"J2"``, ...).
    sigmas : numpy.ndarray
        Their 1-sigma uncertainties (-), in the order of ``names``.
    """

    field: str
    kind: str
    names: tuple[str, ...]
    sigmas: np.ndarray

    @property
    def size(self) -> int:
        """Number of drawn coefficients."""
        return len(self.names)

    def apply(self, primary: Primary, delta: np.ndarray) -> Primary:
        """The primary with its coefficients moved by ``delta`` (one value per name).

        Parameters
        ----------
        primary : Primary
            The nominal primary (the one :func:`gravity_dispersion` was built from).
        delta : numpy.ndarray
            Changes of the coefficients (-), shape (size,).

        Returns
        -------
        Primary
            A new primary (a new whole field, or a new zonal list).
        """
        delta = np.asarray(delta, dtype=float)
        if self.kind == "zonal":
            return primary.with_zonal(np.asarray(primary.zonal) + delta)
        from .gravity_field import coefficient_pairs

        sh = primary.harmonics
        C, S = sh.C.copy(), sh.S.copy()
        pairs = coefficient_pairs(sh.degree, sh.order)
        k = 0
        for n, m in pairs:
            C[n, m] += delta[k]
            k += 1
        for n, m in pairs:
            if m > 0:
                S[n, m] += delta[k]
                k += 1
        field = replace(sh, C=C, S=S)
        return replace(primary, harmonics=field, zonal=field.zonal_J())


def zonal_source(primary: Primary) -> str | None:
    """The field a primary's zonal list was taken from (:data:`KNOWN_FIELDS`), or None.

    Parameters
    ----------
    primary : Primary
        A primary with a zonal list J_2..J_N.

    Returns
    -------
    str | None
        The first field whose J_2..J_N agree with the list to :data:`ZONAL_MATCH_RTOL`.
    """
    J = np.asarray(primary.zonal, dtype=float)
    if primary.name != "moon" or J.size == 0:
        return None
    degree = J.size + 1
    for name, coefficients in {**KNOWN_FIELDS, **SIGMA_SOURCES}.items():
        C = coefficients(degree, 0)[0]
        Jf = np.array([-math.sqrt(2 * n + 1) * C[n, 0] for n in range(2, degree + 1)])
        if np.all(np.abs(J - Jf) <= ZONAL_MATCH_RTOL * np.abs(Jf)):
            return name
    return None


def _no_sigmas(what: str) -> str:
    have = ", ".join(sorted(SIGMA_SOURCES)) or "none yet"
    return (
        f"[gravity] sigma_scale: {what} has no published sigmas in tetherdyn's data "
        f"(fields with sigmas: {have}); drop [gravity] or fly a field that has them"
    )


def gravity_dispersion(primary: Primary) -> GravityDispersion:
    """The coefficients a Monte Carlo draws for ``primary`` and their published sigmas.

    Parameters
    ----------
    primary : Primary
        The nominal primary: a whole field (``harmonics``) or a zonal list.

    Returns
    -------
    GravityDispersion
        Names and 1-sigma values of the whole field's C_nm, S_nm, or of J_2..J_N.

    Raises
    ------
    InputError
        A field without sigmas (LP165P), a zonal list that is no known field's, or no field at
        all; the message names the field.
    """
    sh = primary.harmonics
    if sh is not None:
        source = SIGMA_SOURCES.get(sh.name)
        if source is None:
            raise InputError(_no_sigmas(f'the field "{sh.name}"'))
        from .gravity_field import coefficient_pairs

        _, _, sC, sS = source(sh.degree, sh.order)
        pairs = coefficient_pairs(sh.degree, sh.order)
        names = [f"C{n},{m}" for n, m in pairs] + [f"S{n},{m}" for n, m in pairs if m > 0]
        sig = [sC[n, m] for n, m in pairs] + [sS[n, m] for n, m in pairs if m > 0]
        return GravityDispersion(sh.name, "whole field", tuple(names), np.asarray(sig, float))
    if not primary.zonal:
        raise InputError(f"[gravity] sigma_scale: the {primary.name} has no field to disperse")
    name = zonal_source(primary)
    degree = len(primary.zonal) + 1
    if name is None:
        raise InputError(
            _no_sigmas(
                f"the zonal field J2..J{degree} of the {primary.name} (not that of a known field)"
            )
        )
    source = SIGMA_SOURCES.get(name)
    if source is None:
        raise InputError(
            _no_sigmas(f'the zonal field J2..J{degree} of the {primary.name} (field "{name}")')
        )
    sC = source(degree, 0)[2]
    sig = [math.sqrt(2 * n + 1) * sC[n, 0] for n in range(2, degree + 1)]
    names = tuple(f"J{n}" for n in range(2, degree + 1))
    return GravityDispersion(name, "zonal", names, np.asarray(sig, float))
