"""netCDF writing helpers shared by sweeps and tests: engine choice and atomic writes.

xarray needs a backend to write netCDF: ``netCDF4`` (a dependency, the
reference library's binding), ``h5netcdf`` (which, from h5netcdf 1.8, writes
only when ``h5py`` is installed) or SciPy's netCDF-3 writer.
:func:`netcdf_engine` picks the first that can write here, so results can
always be saved; every engine reads back the same values (tests/test_netcdf.py).
"""

from __future__ import annotations

import importlib.util

from .outputs import atomic_write

__all__ = ["netcdf_engine", "write_dataset"]


def netcdf_engine() -> str:
    """First writable xarray netCDF engine: "netcdf4", "h5netcdf" (with h5py), else "scipy".

    Returns
    -------
    str
        The engine name for ``xarray.Dataset.to_netcdf``.
    """
    if importlib.util.find_spec("netCDF4"):
        return "netcdf4"
    if importlib.util.find_spec("h5netcdf") and importlib.util.find_spec("h5py"):
        return "h5netcdf"
    return "scipy"


def write_dataset(ds, path, engine: str | None = None) -> None:
    """Write an xarray Dataset to ``path`` atomically (temporary file + rename).

    Parameters
    ----------
    ds : xarray.Dataset
        The data.
    path : str or os.PathLike
        Output file.
    engine : str | None
        xarray engine; None: :func:`netcdf_engine`.
    """
    eng = engine or netcdf_engine()
    atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine=eng), text=False, pass_path=True)
