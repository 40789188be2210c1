"""Linear covariance of a scenario's injection errors: ``tetherdyn covariance``.

The injection covariance of a dispersion file (or of the OPM start, :mod:`.dispersions`) is put
in the integration frame at t = 0 and carried by the full model's state transition matrix
(:func:`tetherdyn.models.variational.state_transition`): P(t) = Phi(t) P0 Phi(t)^T, written on
the output grid in the inertial frame and in the RTN axes of the nominal state at each time
(:func:`tetherdyn.core.frames.rtn_basis`). Only the injection is linearised; the tether and
field dispersions are the Monte Carlo's (``tetherdyn montecarlo``). tests/workflows/
test_covariance.py checks it against finite differences and against the Monte Carlo's sample
covariance (docs/montecarlo.md shows where the two part as the dispersions grow).
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from ..core.state import output_grid
from .dispersions import DispersionSpec, dispersion_dict, resolve
from .scenario import Scenario

__all__ = ["linear_covariance", "write_covariance"]

_COMPONENTS = ("x", "y", "z", "vx", "vy", "vz")
_RTN = ("r", "t", "n", "vr", "vt", "vn")


def linear_covariance(sc: Scenario, spec: DispersionSpec):
    """The nominal run of ``sc`` in the full model and its injection covariance on the grid.

    Parameters
    ----------
    sc : Scenario
        A full-model scenario.
    spec : DispersionSpec
        The dispersions (their injection part, or the OPM start's covariance).

    Returns
    -------
    xarray.Dataset
        ``covariance_inertial``, ``covariance_rtn`` and ``stm`` (time, row, col), ``state``
        (time, component), ``sigma_inertial`` and ``sigma_rtn`` (time, row), CF attributes.

    Raises
    ------
    InputError
        Another model than the full one, no injection covariance, or a start the model
        refuses.
    """
    import xarray as xr

    from .._version import __version__
    from ..core.frames import rtn_basis
    from ..models.registry import model_start
    from ..models.variational import propagate_covariance, state_transition
    from .runner import scenario_initial_state, scenario_propagator, with_point_mass_rod
    from .scenario import dumps

    p = sc.propagation
    if p.model != "full":
        raise InputError(
            f"tetherdyn covariance flies the full model's variational equations: set "
            f'[propagation] model = "full" (the scenario asks for {p.model!r})'
        )
    sc = with_point_mass_rod(sc)
    s0 = scenario_initial_state(sc)
    if sc.orbit.kind == "mean":
        s0 = model_start(
            "full",
            sc.system,
            sc.make_tether(),
            s0,
            "mean",
            averaging_order=p.averaging_order,
            attitude=p.attitude,
        )
    disp = resolve(spec, sc, s0.r_km, s0.v_km_s)
    if disp.injection is None:
        raise InputError(
            "tetherdyn covariance needs an injection covariance: give [injection] in the "
            "dispersion file (or an OPM start with a covariance block)"
        )
    P0 = disp.injection_covariance
    grid = output_grid(p.duration_days * 86400.0, p.output_step_s)
    tr, stm = state_transition(scenario_propagator(sc), s0, grid)
    n = len(stm)
    t = tr.t_s[:n]
    P = propagate_covariance(stm, P0)
    C = rtn_basis(tr.r_km[:n], tr.v_km_s[:n])
    B = np.zeros((n, 6, 6))
    B[:, :3, :3] = B[:, 3:, 3:] = C
    Prtn = np.einsum("tji,tjk,tkl->til", B, P, B)
    state = np.hstack([tr.r_km[:n], tr.v_km_s[:n]])
    units = "km2, km2 s-1, km2 s-2 (position, velocity rows and columns)"
    ds = xr.Dataset(
        {
            "covariance_inertial": (
                ("time", "row", "col"),
                P,
                {"units": units, "long_name": "CoM state covariance, integration frame"},
            ),
            "covariance_rtn": (
                ("time", "row_rtn", "col_rtn"),
                Prtn,
                {
                    "units": units,
                    "long_name": "CoM state covariance, RTN axes of the nominal state",
                },
            ),
            "sigma_inertial": (
                ("time", "row"),
                np.sqrt(np.clip(np.einsum("tii->ti", P), 0, None)),
                {
                    "units": "km, km s-1",
                    "long_name": "1-sigma of each component, integration frame",
                },
            ),
            "sigma_rtn": (
                ("time", "row_rtn"),
                np.sqrt(np.clip(np.einsum("tii->ti", Prtn), 0, None)),
                {"units": "km, km s-1", "long_name": "1-sigma along R, T, N"},
            ),
            "stm": (
                ("time", "row", "col"),
                stm,
                {
                    "units": "1, s, s-1",
                    "long_name": "state transition matrix d(r, v)(t) / d(r0, v0)",
                },
            ),
            "state": (
                ("time", "row"),
                state,
                {"units": "km, km s-1", "long_name": "nominal CoM state, integration frame"},
            ),
        },
        coords={
            "time": (
                "time",
                t,
                {"units": "s", "long_name": "time since the epoch", "standard_name": "time"},
            ),
            "row": ("row", list(_COMPONENTS)),
            "col": ("col", list(_COMPONENTS)),
            "row_rtn": ("row_rtn", list(_RTN)),
            "col_rtn": ("col_rtn", list(_RTN)),
        },
        attrs={
            "Conventions": "CF-1.10",
            "title": "tetherdyn linear covariance of the injection errors (full model)",
            "source": f"tetherdyn {__version__} covariance",
            "termination": tr.termination,
            "injection_source": disp.injection.source,
            "injection_frame": disp.injection.frame,
            "rtn_convention": "components along the R, T, N axes of the nominal state (no omega x r term)",
            "scenario_toml": dumps(sc),
            "dispersion_file": spec.source,
            "dispersions": str(dispersion_dict(spec)),
            "method": "heyoka variational equations (order 1) of the full model; P = Phi P0 Phi^T",
        },
    )
    return ds


def write_covariance(ds, path) -> None:
    """Write a :func:`linear_covariance` dataset as netCDF, atomically.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or os.PathLike
        The output file.
    """
    from ..io.netcdf import write_dataset

    write_dataset(ds, path)
