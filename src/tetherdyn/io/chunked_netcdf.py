"""A netCDF file written in slices along one dimension, never held whole (Monte Carlo results).

:func:`write_chunked` creates the dimensions and variables of a CF netCDF file with netCDF4,
then writes the slices a generator yields (one chunk of samples at a time: only one chunk is
in memory), then the provenance attributes (:func:`tetherdyn.core.provenance.netcdf_attributes`),
all into a temporary file renamed at the end (:func:`tetherdyn.io.atomic.atomic_write`): the
file is complete or absent. Variables are compressed (zlib level 1, shuffle), chunked one
record of the sliced dimension at a time.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .atomic import atomic_write

__all__ = ["Variable", "write_chunked"]


@dataclass(frozen=True)
class Variable:
    """One variable of the file.

    Attributes
    ----------
    dims : tuple of str
        Its dimensions (the sliced one first, when it has it).
    dtype : str
        ``"f8"``, ``"i8"`` or ``"str"`` (variable-length text).
    attrs : dict
        CF attributes (``units``, ``long_name``, ...).
    data : numpy.ndarray or None
        The whole variable when it is written at once (coordinates, variables without the
        sliced dimension); None: filled by the slices.
    """

    dims: tuple[str, ...]
    dtype: str = "f8"
    attrs: dict[str, Any] = field(default_factory=dict)
    data: np.ndarray | None = None


def write_chunked(
    path,
    dims: dict[str, int],
    variables: dict[str, Variable],
    slices: Callable[[], Iterable[tuple[int, dict[str, np.ndarray]]]],
    attrs: dict[str, Any],
    sliced: str,
) -> None:
    """Write a netCDF file slice by slice, atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The output file.
    dims : dict[str, int]
        Dimension sizes.
    variables : dict[str, Variable]
        The variables, in file order.
    slices : Callable
        ``slices()`` yields ``(start, {name: values})``: the records ``start .. start + n`` of
        the dimension ``sliced`` of each named variable.
    attrs : dict[str, Any]
        Global attributes (the provenance attributes are added).
    sliced : str
        The dimension the slices run along.

    Raises
    ------
    BaseException
        Whatever a slice or the writer raised (no file left behind).
    """
    import netCDF4

    from ..core.provenance import netcdf_attributes

    def write(tmp: str) -> None:
        with netCDF4.Dataset(tmp, "w", format="NETCDF4") as nc:
            for name, size in dims.items():
                nc.createDimension(name, size)
            out = {}
            for name, var in variables.items():
                kind = str if var.dtype == "str" else var.dtype
                opts: dict[str, Any] = {}
                if var.dtype != "str":
                    opts.update(zlib=True, complevel=1, shuffle=True)
                    if var.dtype == "f8":
                        opts["fill_value"] = np.nan
                    if var.dims and var.dims[0] == sliced:
                        opts["chunksizes"] = tuple(
                            1 if d == sliced else max(1, dims[d]) for d in var.dims
                        )
                v = nc.createVariable(name, kind, var.dims, **opts)
                v.setncatts(var.attrs)
                if var.data is not None:
                    v[...] = var.data
                out[name] = v
            for start, values in slices():
                for name, x in values.items():
                    x = np.asarray(x)
                    if variables[name].dtype == "str":
                        for j, s in enumerate(x):
                            out[name][start + j] = str(s)
                    else:
                        out[name][start : start + len(x)] = x
            nc.setncatts({**attrs, **netcdf_attributes()})

    atomic_write(path, write, text=False, pass_path=True)
