"""Statistics of a Monte Carlo file (``MC.nc`` of ``tetherdyn montecarlo``): bands, drifts, the
frozen share.

What a reviewer reads off a dispersion study (docs/montecarlo.md, "Statistics"):

* **Bands.** The 5 / 50 / 95 % percentiles over the samples, at each output time, of e, omega,
  i and the periapsis altitude: of the orbit means (``mean_*``) where the file has them, else
  of the osculating elements. Samples that have ended (NaN) drop out of the percentiles.
* **Drifts.** Per sample, the design's own means: the orbit means averaged again over one
  perturber period 2 pi / n_p (the filter of :func:`tetherdyn.frozen.refine.flyable.full_model_means`,
  a centred running mean, NaN where the window runs off the run), and their largest distance
  from the design, max |<e> - e_design| and max |<omega> - omega_design|.
* **Frozen share.** A sample stays frozen when it ran to the end and both drifts are within the
  design's tolerances (:data:`tetherdyn.frozen.refine.flyable.FROZEN_E_TOL`,
  :data:`~tetherdyn.frozen.refine.flyable.FROZEN_ARGP_TOL_DEG`), the criterion the refined
  design is held to in the full model.
* **Validity.** Per sample, the first-order frozen theory's small parameter |dOmega/dt| / n_p
  (docs/frozen.md, "Refined frozen orbits"), from the mean node rate over the run.

The file is read one variable at a time, a block of samples (:data:`BLOCK`) at a time.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError

__all__ = [
    "BAND_PERCENTILES",
    "BLOCK",
    "MonteCarloSummary",
    "is_montecarlo_file",
    "perturber_means",
    "summarise_montecarlo",
]

#: the band percentiles (%)
BAND_PERCENTILES = (5.0, 50.0, 95.0)
#: samples read at a time
BLOCK = 256
#: the banded quantities: key -> (the orbit-mean variable, the osculating variable)
BANDED = {
    "e": ("mean_e", "e"),
    "argp_deg": ("mean_argp_deg", "argp_deg"),
    "i_deg": ("mean_i_deg", "i_deg"),
    "periapsis_altitude_km": ("mean_periapsis_altitude_km", "periapsis_altitude_km"),
}


@dataclass(frozen=True)
class MonteCarloSummary:
    """What :func:`summarise_montecarlo` finds in a Monte Carlo file.

    Attributes
    ----------
    t_days : numpy.ndarray
        Output times (days).
    bands : dict[str, numpy.ndarray]
        Per :data:`BANDED` key, the percentiles :data:`BAND_PERCENTILES`, shape (3, time).
    banded_from : dict[str, str]
        The variable each band was taken from (orbit mean or osculating).
    nominal : dict[str, numpy.ndarray]
        The nominal run's series of the banded variables.
    e_design, argp_design_deg : float
        The design the drifts are measured from.
    max_de, max_dargp_deg : numpy.ndarray
        Per sample, max over the run of |<e> - e_design| and |<omega> - omega_design|
        (perturber-period means; NaN for a sample with no full window).
    lifetime_days : numpy.ndarray
        Per sample, the impact time (NaN: no impact).
    termination : numpy.ndarray
        Per sample, why the run stopped.
    frozen : numpy.ndarray
        Per sample, whether it stayed frozen (module docstring).
    validity_ratio : numpy.ndarray
        Per sample, |mean dOmega/dt| / n_p.
    e_tol, argp_tol_deg : float
        The frozen tolerances.
    perturber_window : int
        Output steps of the perturber-period mean.
    duration_days : float
        The run's length (days).
    model : str
        The model the samples flew.
    """

    t_days: np.ndarray
    bands: dict[str, np.ndarray]
    banded_from: dict[str, str]
    nominal: dict[str, np.ndarray]
    e_design: float
    argp_design_deg: float
    max_de: np.ndarray
    max_dargp_deg: np.ndarray
    lifetime_days: np.ndarray
    termination: np.ndarray
    frozen: np.ndarray
    validity_ratio: np.ndarray
    e_tol: float
    argp_tol_deg: float
    perturber_window: int
    duration_days: float
    model: str

    @property
    def n_samples(self) -> int:
        """Samples in the file."""
        return int(self.termination.size)

    @property
    def frozen_share(self) -> float:
        """Share of the samples that stayed frozen."""
        return float(np.mean(self.frozen)) if self.frozen.size else math.nan


def is_montecarlo_file(ds) -> bool:
    """Whether a dataset is a ``tetherdyn montecarlo`` result.

    Parameters
    ----------
    ds : xarray.Dataset
        An opened netCDF file.

    Returns
    -------
    bool
        It has the ``sample`` dimension, the element series and the seed.
    """
    return "sample" in ds.dims and "e" in ds.variables and "seed" in ds.attrs


def perturber_means(x: np.ndarray, K: int) -> np.ndarray:
    """Centred running means over K output steps along the last axis (NaN where the window
    runs off the run or holds a NaN).

    Parameters
    ----------
    x : numpy.ndarray
        Series, shape (..., time).
    K : int
        Window (output steps), >= 1.

    Returns
    -------
    numpy.ndarray
        Same shape as ``x``.
    """
    from ..models.orbit_mean import running_mean

    x = np.asarray(x, float)
    T = x.shape[-1]
    if K > T:
        return np.full_like(x, np.nan)
    ok = np.isfinite(x)
    moved = np.moveaxis(np.where(ok, x, 0.0), -1, 0)  # a NaN would poison the cumulative sums
    full = np.moveaxis(running_mean(np.moveaxis(ok, -1, 0).astype(float), K, centred=True), 0, -1)
    m = np.moveaxis(running_mean(moved, K, centred=True), 0, -1)
    return np.where(full > 1.0 - 0.5 / K, m, np.nan)


def _unwrap_deg(rows: np.ndarray) -> np.ndarray:
    """Unwrap each row's finite values (deg), NaN kept (numpy's unwrap spreads a NaN)."""
    out = np.array(rows, float, ndmin=2)
    for row in out:
        ok = np.isfinite(row)
        row[ok] = np.degrees(np.unwrap(np.radians(row[ok])))
    return out.reshape(np.shape(rows))


def _wrap_deg(d: np.ndarray) -> np.ndarray:
    return (d + 180.0) % 360.0 - 180.0


def _max_abs(x: np.ndarray) -> np.ndarray:
    finite = np.isfinite(x)
    out = np.full(x.shape[0], np.nan)
    rows = finite.any(axis=1)
    out[rows] = np.nanmax(np.abs(x[rows]), axis=1)
    return out


def _series(ds, key: str) -> str:
    mean, osc = BANDED[key]
    if mean in ds.variables and np.isfinite(ds[f"nominal_{mean}"].values).any():
        return mean
    return osc


def summarise_montecarlo(
    ds,
    e_design: float | None = None,
    argp_design_deg: float | None = None,
) -> MonteCarloSummary:
    """Bands, drifts and the frozen share of a Monte Carlo file (module docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        The opened ``MC.nc`` (lazily: read one variable, :data:`BLOCK` samples, at a time).
    e_design : float | None
        The design's mean eccentricity (None: the nominal run's perturber-period mean e,
        averaged over the run).
    argp_design_deg : float | None
        The design's mean argument of periapsis (deg; None: as for e).

    Returns
    -------
    MonteCarloSummary
        The statistics.

    Raises
    ------
    InputError
        The dataset is not a Monte Carlo result.
    """
    from ..frozen.refine.flyable import FROZEN_ARGP_TOL_DEG, FROZEN_E_TOL
    from .scenario import loads

    if not is_montecarlo_file(ds):
        raise InputError("not a tetherdyn montecarlo file (no sample dimension, elements or seed)")
    sc = loads(str(ds.attrs["scenario_toml"]))
    t = np.asarray(ds["time"].values, float)
    dt = float(t[1] - t[0]) if t.size > 1 else math.inf
    n_p = sc.system.perturber.mean_motion_rad_s if sc.system.perturber is not None else 0.0
    K = max(1, int(round(2 * math.pi / n_p / dt))) if n_p > 0 and math.isfinite(dt) else 1
    src = {k: _series(ds, k) for k in BANDED}
    nominal = {k: np.asarray(ds[f"nominal_{v}"].values, float) for k, v in src.items()}
    nom_e = perturber_means(nominal["e"], K)
    nom_w = perturber_means(_unwrap_deg(nominal["argp_deg"]), K)
    if e_design is None:
        e_design = float(np.nanmean(nom_e)) if np.isfinite(nom_e).any() else math.nan
    if argp_design_deg is None:
        argp_design_deg = float(np.nanmean(nom_w)) if np.isfinite(nom_w).any() else math.nan
    N = int(ds.sizes["sample"])
    max_de, max_dw, validity = (np.full(N, np.nan) for _ in range(3))
    # percentiles need every sample at a time: gathered one variable at a time, a block of
    # samples at a time (4 series of N x time doubles at most)
    bands: dict[str, np.ndarray] = {}
    for key, name in src.items():
        rows = np.empty((N, t.size))
        for a in range(0, N, BLOCK):
            rows[a : a + BLOCK] = ds[name].isel(sample=slice(a, a + BLOCK)).values
        if key == "argp_deg":
            rows = _unwrap_deg(rows)
        with warnings.catch_warnings():  # all-NaN times (every sample ended) give NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            bands[key] = np.nanpercentile(rows, BAND_PERCENTILES, axis=0)
        if key == "e":
            max_de = _max_abs(perturber_means(rows, K) - e_design)
        elif key == "argp_deg":
            max_dw = _max_abs(_wrap_deg(perturber_means(rows, K) - argp_design_deg))
        del rows
    for a in range(0, N, BLOCK):
        node = np.radians(ds["raan_deg"].isel(sample=slice(a, a + BLOCK)).values)
        for j, row in enumerate(node):
            ok = np.isfinite(row)
            if ok.sum() >= 2 and n_p > 0:
                u = np.unwrap(row[ok])  # the finite values only
                rate = (u[-1] - u[0]) / (t[ok][-1] - t[ok][0])
                validity[a + j] = abs(rate) / n_p
    term = np.asarray(ds["termination"].values).astype(str)
    frozen = (term == "end") & (max_de < FROZEN_E_TOL) & (max_dw < FROZEN_ARGP_TOL_DEG)
    return MonteCarloSummary(
        t_days=t / 86400.0,
        bands=bands,
        banded_from=src,
        nominal=nominal,
        e_design=float(e_design),
        argp_design_deg=float(argp_design_deg),
        max_de=max_de,
        max_dargp_deg=max_dw,
        lifetime_days=np.asarray(ds["lifetime_days"].values, float),
        termination=term,
        frozen=frozen,
        validity_ratio=validity,
        e_tol=FROZEN_E_TOL,
        argp_tol_deg=FROZEN_ARGP_TOL_DEG,
        perturber_window=K,
        duration_days=float(t[-1] / 86400.0) if t.size else 0.0,
        model=str(ds.attrs.get("model", "")),
    )
