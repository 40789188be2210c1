"""Monte Carlo over a scenario's dispersions: plan, run on Dask in chunks, write one netCDF.

``tetherdyn montecarlo SCENARIO --dispersions DISP.toml --samples N --out MC.nc`` is
:func:`plan_montecarlo` then :func:`run_montecarlo`:

* **Plan.** The scenario's osculating start (after any mean -> osculating conversion) is the
  nominal; the dispersions (:mod:`.dispersions`) are put in its frame; sample k's draws come
  from its own stream (:mod:`.samples`). A model that takes an osculating start (the full
  model) flies each sample's dispersed state; a model that takes a mean start flies the
  nominal mean start moved by the *linearised* osculating -> mean map, ``mean_k = mean_0 +
  z_k G``, with G's rows the central differences of the registry's own conversion over +-1
  sigma of each dispersed direction (docs/montecarlo.md: the conversion is a full-model run per
  call, 0.1-0.5 s, which would cost more than the averaged runs themselves; its error is
  second order in the dispersions, and checked on sample 0 in every run).
* **Run.** Samples go in fixed chunks (their composition depends on the model only, never on
  the workers), each chunk a task of a Dask cluster: ``--workers K`` starts a local one, a
  ``--scheduler`` address uses an existing one, the same code path
  (:mod:`._sweep_dask`). In a worker a chunk's runs are integrated in heyoka's batch mode
  (:func:`tetherdyn.models.batch.propagate_many`). Each finished chunk is written at once,
  atomically, as ``MC.nc.parts/c<first>-<count>_<key>.npz`` (the key hashes the scenario, the
  dispersions, the seed, the grid and the chunk), so a killed or interrupted run resumes
  without recomputing finished chunks, and Ctrl-C keeps them. The output is locked like a
  sweep's (:mod:`._sweep_lock`).
* **Write.** The netCDF is written from the parts one chunk at a time
  (:func:`tetherdyn.io.chunked_netcdf.write_chunked`), never held whole: dimensions ``sample``
  and ``time``; the elements (sample, time) and their orbit means, ``termination(sample)``, the
  drawn inputs, the nominal run, the seed and the dispersions as attributes.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, NoReturn

import numpy as np

from ..core.errors import InputError, TetherdynError
from ..core.state import InitialState, output_grid
from ..core.validation import MAX_SAMPLES
from ..models.terminations import POINT_TERMINATIONS
from .dispersions import DispersionSpec, ResolvedDispersions, dispersion_dict, resolve
from .samples import (
    N_FIXED_DRAWS,
    Sample,
    dispersed_directions,
    draw_sample,
    sample_from_normals,
    sample_scenario,
)
from .scenario import Scenario

__all__ = [
    "MAX_SAMPLES",
    "SERIES",
    "MonteCarloPlan",
    "MonteCarloStats",
    "BATCH_SPEEDUP",
    "montecarlo_cost",
    "say_cost",
    "parts_dir_for",
    "plan_montecarlo",
    "read_chunk",
    "run_chunk",
    "run_montecarlo",
    "finished_samples",
    "sample_runs",
    "with_start_map",
]

PART_FORMAT = 1
#: batches of heyoka's batch mode per chunk of samples (by the model's kind); a chunk's
#: composition depends on this alone
BATCHES_PER_CHUNK = {"full": 2, "averaged": 8}
#: the (sample, time) series: name -> (units, long name)
SERIES: dict[str, tuple[str, str]] = {
    "a_km": ("km", "semi-major axis"),
    "e": ("1", "eccentricity"),
    "i_deg": ("degree", "inclination"),
    "raan_deg": ("degree", "right ascension of the ascending node"),
    "argp_deg": ("degree", "argument of periapsis"),
    "periapsis_altitude_km": ("km", "periapsis altitude a (1 - e) - R of the CoM"),
    "mean_e": ("1", "orbit-mean eccentricity"),
    "mean_i_deg": ("degree", "orbit-mean inclination"),
    "mean_argp_deg": ("degree", "orbit-mean argument of periapsis"),
    "mean_periapsis_altitude_km": ("km", "orbit-mean periapsis altitude"),
}
#: per-sample results besides the series: name -> (units or None, long name)
SCALARS: dict[str, tuple[str | None, str]] = {
    "termination": (None, f"why the run stopped ({', '.join(POINT_TERMINATIONS)})"),
    "lifetime_days": ("day", "time of impact on the primary (NaN: no impact)"),
    "t_end_days": ("day", "time of the last state"),
    "nsteps": ("1", "integrator steps"),
    "min_periapsis_altitude_km": ("km", "lowest periapsis altitude of the run"),
    "tether_length_km": ("km", "drawn tether length"),
    "spin_period_s": ("s", "drawn spin period"),
    "spin_axis_tilt_deg": ("degree", "drawn tilt of the spin axis"),
}
_COMPONENTS = ("x", "y", "z", "vx", "vy", "vz")


# ----------------------------------------------------------------------------- the plan
@dataclass(frozen=True)
class MonteCarloPlan:
    """Everything a chunk needs (picklable; built by :func:`plan_montecarlo`).

    Attributes
    ----------
    scenario : Scenario
        The nominal scenario (a point mass on the vanishing rod for a spin-axis model).
    model : str
        The registry model the samples fly.
    grid : numpy.ndarray
        Output times (s).
    dispersions : ResolvedDispersions
        The dispersions in the integration frame.
    seed : int
        The seed of every sample's stream.
    n_samples : int
        Samples.
    nominal : InitialState
        The nominal osculating start (what the dispersions apply to).
    model_nominal : InitialState
        The nominal start the model flies (the osculating one, or its mean).
    start_map : numpy.ndarray or None
        G (normals x 12) of the linearised osculating -> mean map; None for an osculating
        model (or before :func:`run_montecarlo` computed it).
    chunk : int
        Samples per chunk.
    mean_window : int or None
        Samples of the one-orbit running mean of the full model's elements (None: the model's
        elements are means).
    key : str
        Fingerprint of what determines the results (scenario, dispersions, seed, grid).
    """

    scenario: Scenario
    model: str
    grid: np.ndarray
    dispersions: ResolvedDispersions
    seed: int
    n_samples: int
    nominal: InitialState
    model_nominal: InitialState
    start_map: np.ndarray | None
    chunk: int
    mean_window: int | None
    key: str

    @property
    def takes_mean(self) -> bool:
        """Whether the model flies a mean start (the linearised map moves it)."""
        from ..models.registry import model_info

        return model_info(self.model).start == "mean"

    @property
    def n_normals(self) -> int:
        """Standard normals each sample draws."""
        return N_FIXED_DRAWS + self.dispersions.n_gravity

    def chunks(self) -> list[tuple[int, int]]:
        """(first, count) of every chunk of samples.

        Returns
        -------
        list[tuple[int, int]]
            Chunks of :attr:`chunk` samples (the last may be shorter), in order.
        """
        return [
            (k, min(self.chunk, self.n_samples - k)) for k in range(0, self.n_samples, self.chunk)
        ]


def _vector(s: InitialState) -> np.ndarray:
    parts = [s.r_km, s.v_km_s, s.u if s.u is not None else np.zeros(3)]
    parts.append(s.w if s.w is not None else np.zeros(3))
    return np.concatenate([np.asarray(p, float) for p in parts])


def _state(x: np.ndarray, rod: bool) -> InitialState:
    if not rod:
        return InitialState(x[0:3], x[3:6])
    u = x[6:9] / np.linalg.norm(x[6:9])
    w = x[9:12] - np.dot(x[9:12], u) * u
    return InitialState(x[0:3], x[3:6], u, w)


def _fingerprint(sc: Scenario, model: str, disp: ResolvedDispersions, seed: int, grid) -> str:
    blob = json.dumps(
        {
            "format": PART_FORMAT,
            "scenario": sc.to_dict(),
            "model": model,
            "dispersions": dispersion_dict(disp.spec),
            "injection": disp.injection_covariance.tolist(),
            "gravity": None if disp.gravity is None else disp.gravity.sigmas.tolist(),
            "seed": int(seed),
            "grid": [float(grid[-1]), len(grid)],
        },
        sort_keys=True,
        default=repr,
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def check_samples(n: Any, where: str = "--samples") -> int:
    """A sample count: an integer in [1, :data:`MAX_SAMPLES`].

    Parameters
    ----------
    n : Any
        The count.
    where : str
        The option, for the message.

    Returns
    -------
    int
        The count.

    Raises
    ------
    InputError
        Not an integer, or out of range.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise InputError(f"{where} must be an integer, got {str(n)[:40]!r}")
    if not 1 <= int(n) <= MAX_SAMPLES:
        raise InputError(f"{where} must lie in [1, {MAX_SAMPLES}], got {int(n):.4g}")
    return int(n)


def plan_montecarlo(
    sc: Scenario, spec: DispersionSpec, n_samples: int, seed: int = 0
) -> MonteCarloPlan:
    """Check a Monte Carlo and fix what every sample needs (no sample is run).

    Parameters
    ----------
    sc : Scenario
        The scenario (its model, grid, start, tether, field).
    spec : DispersionSpec
        The dispersions.
    n_samples : int
        Samples, 1..:data:`MAX_SAMPLES`.
    seed : int
        Seed (>= 0) of every sample's stream.

    Returns
    -------
    MonteCarloPlan
        The plan (for a mean-start model without its start map yet: :func:`run_montecarlo`
        computes it, or :func:`linear_start_map`).

    Raises
    ------
    InputError
        Bad samples or seed, dispersions the scenario cannot take, a nominal start the model
        refuses, or a run beyond the step budget.
    """
    from ..models.registry import model_info, model_start
    from .runner import model_of, scenario_initial_state, with_point_mass_rod

    n_samples = check_samples(n_samples)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {str(seed)[:40]!r}")
    given_sc = sc
    sc = with_point_mass_rod(sc)
    p = sc.propagation
    model = model_of(sc)
    info = model_info(model)
    tether = sc.make_tether()
    given = "mean" if sc.orbit.kind == "mean" else "osculating"
    s_given = scenario_initial_state(sc)
    kw = dict(averaging_order=p.averaging_order, attitude=p.attitude)
    nominal = (
        s_given
        if given == "osculating"
        else model_start("full", sc.system, tether, s_given, "mean", **kw)
    )
    model_nominal = model_start(model, sc.system, tether, s_given, given, **kw)
    disp = resolve(spec, sc, nominal.r_km, nominal.v_km_s)
    _check_budget(given_sc)
    grid = output_grid(p.duration_days * 86400.0, p.output_step_s)
    mean_window = None
    if info.kind == "full":
        a = 1.0 / (
            2.0 / np.linalg.norm(nominal.r_km)
            - nominal.v_km_s @ nominal.v_km_s / sc.primary.mu_km3_s2
        )
        period = 2 * math.pi * math.sqrt(a**3 / sc.primary.mu_km3_s2)
        mean_window = max(1, int(round(period / p.output_step_s)))
    from ..models.batch import BATCH_SIZE

    chunk = BATCHES_PER_CHUNK[info.kind] * BATCH_SIZE
    key = _fingerprint(sc, model, disp, seed, grid)
    return MonteCarloPlan(
        sc,
        model,
        grid,
        disp,
        int(seed),
        n_samples,
        nominal,
        model_nominal,
        None,
        chunk,
        mean_window,
        key,
    )


def linear_start_map(plan: MonteCarloPlan) -> np.ndarray:
    """G of the linearised osculating -> mean start map (module docstring), shape (normals, 12).

    Row j is (M(+e_j) - M(-e_j)) / 2, M(z) the registry's conversion of the sample drawn from
    the normals z (e_j the j-th unit vector); rows of undispersed directions are zero.

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan of a mean-start model.

    Returns
    -------
    numpy.ndarray
        G (km, km/s, -, 1/s per unit normal).

    Raises
    ------
    InputError
        A conversion the registry refuses (the full model stops within its window).
    """
    sc, disp = plan.scenario, plan.dispersions
    G = np.zeros((plan.n_normals, 12))
    for j in np.flatnonzero(dispersed_directions(disp, plan.nominal.u is not None)):
        ends = []
        for sign in (1.0, -1.0):
            z = np.zeros(plan.n_normals)
            z[j] = sign
            s = sample_from_normals(disp, plan.nominal, sc, -1, z)
            ends.append(_vector(_exact_model_start(plan, s)))
        G[j] = 0.5 * (ends[0] - ends[1])
    return G


def _exact_model_start(plan: MonteCarloPlan, s: Sample) -> InitialState:
    """The model's start of sample ``s`` by the registry's own conversion of its osculating
    state (what the linearised start map stands for)."""
    from ..models.registry import model_start

    p = plan.scenario.propagation
    sk = sample_scenario(plan.scenario, plan.dispersions, s)
    return model_start(
        plan.model,
        sk.system,
        sk.make_tether(),
        s.state,
        "osculating",
        averaging_order=p.averaging_order,
        attitude=p.attitude,
    )


# ----------------------------------------------------------------------------- one chunk
def _elements_deg(el: dict[str, np.ndarray], R: float) -> dict[str, np.ndarray]:
    return {
        "a_km": el["a"],
        "e": el["e"],
        "i_deg": np.degrees(el["i"]),
        "raan_deg": np.mod(np.degrees(el["raan"]), 360.0),
        "argp_deg": np.mod(np.degrees(el["argp"]), 360.0),
        "periapsis_altitude_km": el["a"] * (1.0 - el["e"]) - R,
    }


def _reduce(tr, plan: MonteCarloPlan) -> dict[str, Any]:
    """The series (on the grid, NaN after the end) and scalars of one run."""
    from ..models.orbit_mean import mean_elements, running_mean

    T = len(plan.grid)
    R = plan.scenario.primary.radius_km
    n = len(tr) - (1 if tr.t_event_s is not None else 0)
    n = min(n, T)
    out: dict[str, Any] = {k: np.full(T, np.nan) for k in SERIES}
    with np.errstate(invalid="ignore", divide="ignore"):
        osc = _elements_deg(tr.elements(), R)
        if tr.mean_elements is not None:
            me = tr.mean_elements
            mean = _elements_deg(me, R)
        else:
            K = plan.mean_window or 1
            H, ev = tr.milankovitch()
            Hm = running_mean(H[:n], K, centred=True) if n >= K else np.full((n, 3), np.nan)
            em = running_mean(ev[:n], K, centred=True) if n >= K else np.full((n, 3), np.nan)
            m = mean_elements(Hm, em, plan.scenario.primary.mu_km3_s2) if n else None
            mean = (
                {}
                if m is None
                else _elements_deg(
                    {
                        "a": m["a_km"],
                        "e": m["e"],
                        "i": m["i_rad"],
                        "raan": m["raan_rad"],
                        "argp": m["argp_rad"],
                    },
                    R,
                )
            )
    for k in ("a_km", "e", "i_deg", "raan_deg", "argp_deg", "periapsis_altitude_km"):
        out[k][:n] = osc[k][:n]
    for k in ("e", "i_deg", "argp_deg", "periapsis_altitude_km"):
        if k in mean:
            out[f"mean_{k}"][:n] = mean[k][:n]
    hp = osc["periapsis_altitude_km"]
    out["final_state"] = np.full(6, np.nan)
    if n == T:
        out["final_state"] = np.concatenate([tr.r_km[T - 1], tr.v_km_s[T - 1]])
    out["termination"] = tr.termination
    out["lifetime_days"] = (tr.t_event_s / 86400.0) if tr.termination == "impact" else math.nan
    out["t_end_days"] = float(tr.t_s[-1]) / 86400.0 if len(tr) else 0.0
    out["nsteps"] = float(tr.stats.get("nsteps", tr.stats.get("nfev", math.nan)))
    out["min_periapsis_altitude_km"] = float(np.nanmin(hp)) if np.any(np.isfinite(hp)) else math.nan
    return out


def _failed(plan: MonteCarloPlan) -> dict[str, Any]:
    T = len(plan.grid)
    out: dict[str, Any] = {k: np.full(T, np.nan) for k in SERIES}
    out.update(
        final_state=np.full(6, np.nan),
        termination="error",
        lifetime_days=math.nan,
        t_end_days=math.nan,
        nsteps=math.nan,
        min_periapsis_altitude_km=math.nan,
    )
    return out


def sample_runs(plan: MonteCarloPlan, ks: list[int]) -> tuple[list, list, list, list, dict]:
    """The runs of samples ``ks`` (-1: the nominal): their draws, propagators and starts.

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan (with its start map for a mean-start model).
    ks : list[int]
        Sample indices.

    Returns
    -------
    samples : list[Sample]
        The draws, one per index.
    props : list
        The propagators of the samples the model takes.
    starts : list[InitialState]
        Their starts: the dispersed osculating state, or the linearised mean start.
    where : list[int]
        Their positions in ``samples``.
    refused : dict[int, TetherdynError]
        Position -> why the model refuses that sample (a slack cable, ...).
    """
    from .runner import scenario_propagator

    disp, sc = plan.dispersions, plan.scenario
    samples: list[Sample] = [draw_sample(disp, plan.nominal, sc, plan.seed, k) for k in ks]
    props, starts, where = [], [], []
    refused: dict[int, TetherdynError] = {}
    for j, s in enumerate(samples):
        try:
            prop = scenario_propagator(sample_scenario(sc, disp, s))
            if not plan.takes_mean:
                start = s.state
            elif s.k < 0:
                start = plan.model_nominal
            else:
                start = _state(
                    _vector(plan.model_nominal) + s.normals @ plan.start_map, s.state.u is not None
                )
        except TetherdynError as exc:
            refused[j] = exc
            continue
        props.append(prop)
        starts.append(start)
        where.append(j)
    return samples, props, starts, where, refused


def _reraise(exc: Exception) -> NoReturn:
    raise exc


def run_chunk(plan: MonteCarloPlan, first: int, count: int) -> dict[str, np.ndarray]:
    """Draw and run samples ``first .. first + count - 1`` (``first = -1``, ``count = 1``: the
    nominal); runs in the workers.

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan (with its start map for a mean-start model).
    first : int
        First sample.
    count : int
        Samples.

    Returns
    -------
    dict[str, numpy.ndarray]
        The series (count, time), the scalars (count,), ``initial_state`` (count, 6),
        ``spin_axis`` (count, 3), ``gravity_delta`` (count, coefficients), ``errors`` (the
        messages of failed samples).

    Raises
    ------
    KeyboardInterrupt
        A run was interrupted (the chunk is not kept; the completed ones are).
    """
    from ..models.batch import propagate_many

    ks = [-1] if first < 0 else list(range(first, first + count))
    samples, props, starts, where, refused = sample_runs(plan, ks)
    results: list[dict[str, Any] | None] = [None] * len(samples)
    errors: list[str] = []
    for j, exc in refused.items():
        results[j] = _failed(plan)
        errors.append(f"sample {samples[j].k}: {exc}")
    runs = propagate_many(plan.model, props, starts, plan.grid)
    for j, tr in zip(where, runs):
        if isinstance(tr, Exception):
            if first < 0:  # the nominal's own failure is the run's
                _reraise(tr)
            results[j] = _failed(plan)
            errors.append(f"sample {samples[j].k}: {tr}")
        else:
            if tr.termination == "interrupted":
                raise KeyboardInterrupt
            results[j] = _reduce(tr, plan)
    out: dict[str, np.ndarray] = {}
    for name in SERIES:
        out[name] = np.stack([r[name] for r in results])
    for name in ("termination",):
        out[name] = np.array([r[name] for r in results], dtype="U16")
    for name in ("lifetime_days", "t_end_days", "nsteps", "min_periapsis_altitude_km"):
        out[name] = np.array([r[name] for r in results], dtype=float)
    out["initial_state"] = np.stack(
        [np.concatenate([s.state.r_km, s.state.v_km_s]) for s in samples]
    )
    out["final_state"] = np.stack([r["final_state"] for r in results])
    nan = math.nan
    out["tether_length_km"] = np.array(
        [nan if s.length_km is None else s.length_km for s in samples]
    )
    out["spin_period_s"] = np.array(
        [nan if s.spin_period_s is None else s.spin_period_s for s in samples]
    )
    out["spin_axis_tilt_deg"] = np.array(
        [math.degrees(float(np.linalg.norm(s.axis_tilt_rad))) for s in samples]
    )
    out["spin_axis"] = np.stack(
        [s.state.h if s.state.u is not None else np.full(3, nan) for s in samples]
    )
    out["gravity_delta"] = np.stack([s.gravity_delta for s in samples]).reshape(len(samples), -1)
    out["errors"] = np.array(errors, dtype=str)
    return out


# ----------------------------------------------------------------------------- parts
def parts_dir_for(out_path) -> str:
    """Folder of the chunk files of the Monte Carlo whose netCDF is ``out_path``.

    Parameters
    ----------
    out_path : str or os.PathLike
        The netCDF output.

    Returns
    -------
    str
        ``OUT.parts``.
    """
    return os.fspath(out_path) + ".parts"


def finished_samples(plan: MonteCarloPlan, out_path) -> int:
    """Samples whose chunk is kept in ``OUT.parts/`` for this plan (what a rerun reuses).

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan (its key names its chunks).
    out_path : str or os.PathLike
        The netCDF the run writes.

    Returns
    -------
    int
        Samples in the plan's finished chunk files (0 without the folder).
    """
    parts = parts_dir_for(out_path)
    return sum(
        count
        for first, count in plan.chunks()
        if os.path.exists(os.path.join(parts, _part_name(plan, first, count)))
    )


def _part_name(plan: MonteCarloPlan, first: int, count: int) -> str:
    if first < 0:
        return f"nominal_{plan.key}.npz"
    return f"c{first:07d}-{count}_{plan.key}.npz"


def _expected_shapes(plan: MonteCarloPlan, count: int) -> dict[str, tuple[int, ...]]:
    T = len(plan.grid)
    shapes = {k: (count, T) for k in SERIES}
    shapes.update({k: (count,) for k in SCALARS})
    shapes.update(
        initial_state=(count, 6),
        final_state=(count, 6),
        spin_axis=(count, 3),
        gravity_delta=(count, plan.dispersions.n_gravity),
    )
    return shapes


def _write_part(path: str, plan: MonteCarloPlan, first: int, count: int, res: dict) -> None:
    import io

    from ..io.atomic import atomic_write

    meta = json.dumps({"format": PART_FORMAT, "key": plan.key, "first": first, "count": count})
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(meta), **res)
    data = buf.getvalue()
    atomic_write(path, lambda fh: fh.write(data), text=False)


def read_chunk(
    path: str, plan: MonteCarloPlan, first: int, count: int
) -> dict[str, np.ndarray] | None:
    """A chunk file's results, or None when it is not chunk (first, count) of this plan.

    Parameters
    ----------
    path : str
        The file.
    plan : MonteCarloPlan
        The plan.
    first : int
        First sample (-1: the nominal).
    count : int
        Samples.

    Returns
    -------
    dict[str, numpy.ndarray] or None
        The arrays of :func:`run_chunk`, or None for a missing, unreadable or mismatched file.
    """
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if meta != {"format": PART_FORMAT, "key": plan.key, "first": first, "count": count}:
                return None
            out = {k: z[k] for k in z.files if k != "meta"}
    except (OSError, ValueError, KeyError):
        return None
    for k, shape in _expected_shapes(plan, count).items():
        if k not in out or out[k].shape != shape:
            return None
    if not set(out["termination"].tolist()) <= set(POINT_TERMINATIONS):
        return None
    return out


# ----------------------------------------------------------------------------- running
@dataclass
class MonteCarloStats:
    """What a run of :func:`run_montecarlo` did."""

    n_samples: int = 0
    n_reused: int = 0
    n_computed: int = 0
    n_errors: int = 0
    wall_s: float = 0.0
    executor: str = ""
    terminations: dict[str, int] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)


def _check_budget(sc: Scenario) -> None:
    """One sample's run held to the step budget, as :func:`tetherdyn.workflows.runner.run_scenario`
    holds it (the scenario as given: a point mass, not the vanishing rod)."""
    from ..core.validation import check_step_budget
    from ..models.registry import model_info
    from .runner import model_of, scenario_cost, scenario_propagator, with_point_mass_rod

    p = sc.propagation
    info = model_info(model_of(sc))
    prop = scenario_propagator(with_point_mass_rod(sc))
    if hasattr(prop, "check_step_budget"):  # a model that knows its own steps (the elastic line)
        prop.check_step_budget(p.duration_days * 86400.0)
    elif info.step_estimate is not None:
        o = sc.orbit
        steps = info.step_estimate(
            sc.system, sc.make_tether(), o.a_km, o.e, p.duration_days * 86400.0, p.rtol
        )
        check_step_budget(steps, wall_s=scenario_cost(sc).wall_s)


#: measured speed-up of heyoka's batch mode over the scalar integrator per core, by the model's
#: kind (benchmarks/bench_montecarlo.py: 2.71 full, 2.35 doubly averaged, best of 3 under load)
BATCH_SPEEDUP = {"full": 2.7, "averaged": 2.3}


def montecarlo_cost(plan: MonteCarloPlan, workers: int):
    """The cost model's estimate of a Monte Carlo (:func:`tetherdyn.models.cost.batch`).

    One sample is the scenario's run (:func:`tetherdyn.workflows.runner.scenario_cost`) divided
    by the batch mode's measured speed-up for a model that has a batch form
    (:data:`BATCH_SPEEDUP`), without the osculating -> mean start of a mean-start model, which
    the linearised start map replaces: 2 conversions per dispersed direction, once; each
    sample's series cost :data:`tetherdyn.models.cost.SAMPLE_OUTPUT_S` per output time, and
    the Dask cluster starts also for one worker.

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan.
    workers : int
        Workers running at once.

    Returns
    -------
    tetherdyn.models.cost.Cost
        The estimate (the nominal run counted as one more sample).
    """
    from dataclasses import replace as _replace

    from ..models.cost import ITEM_OVERHEAD_S, SAMPLE_OUTPUT_S, WORKER_START_S, batch
    from ..models.registry import model_info
    from .runner import scenario_cost

    info = model_info(plan.model)
    one = scenario_cost(plan.scenario)
    setup = float(one.details.get("setup_s", 0.0)) if plan.takes_mean else 0.0
    speedup = BATCH_SPEEDUP[info.kind] if info.batch is not None else 1.0
    per = _replace(one, wall_s=max(one.wall_s - setup, 0.0) / speedup)
    cost = batch(
        per,
        plan.n_samples + 1,
        workers,
        f"montecarlo of {plan.n_samples} samples of the {plan.model} model",
        overhead_s=ITEM_OVERHEAD_S + SAMPLE_OUTPUT_S * len(plan.grid),
        noun="samples",
        start_s=WORKER_START_S,  # a Dask cluster, also of one worker
    )
    if plan.takes_mean:
        n_dir = int(
            np.count_nonzero(dispersed_directions(plan.dispersions, plan.nominal.u is not None))
        )
        cost = _replace(cost, wall_s=cost.wall_s + 2 * n_dir * setup)
    return cost


def say_cost(plan: MonteCarloPlan, workers: int | None = None) -> float:
    """Say the estimated wall time of a Monte Carlo before it starts (the cost model's note).

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan.
    workers : int | None
        Workers (None: the CPU count).

    Returns
    -------
    float
        The estimate (s), :func:`montecarlo_cost`.

    Warns
    -----
    CostWarning
        The note, when the estimate is long (:func:`tetherdyn.models.cost.say`).
    """
    from ..models.cost import say

    cost = montecarlo_cost(plan, int(workers or os.cpu_count() or 1))
    say(cost)
    return cost.wall_s


def with_start_map(plan: MonteCarloPlan, parts: str | None = None, log=None) -> MonteCarloPlan:
    """The plan with its linearised start map (:func:`linear_start_map`), read from or written
    to the parts folder ``parts`` (None: computed, not kept).

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan.
    parts : str | None
        The parts folder of the run.
    log : Callable[[str], None] | None
        Where messages go.

    Returns
    -------
    MonteCarloPlan
        The plan with its start map (unchanged for a model that takes the osculating start).
    """
    if not plan.takes_mean:
        return plan
    path = None if parts is None else os.path.join(parts, f"startmap_{plan.key}.npy")
    G = None
    if path is not None and os.path.exists(path):
        try:
            G = np.load(path, allow_pickle=False)
            if G.shape != (plan.n_normals, 12) or not np.all(np.isfinite(G)):
                G = None
        except (OSError, ValueError):
            G = None
    if G is None:
        if log:
            log(
                f"montecarlo: linearising the osculating -> mean start over {plan.n_normals} directions"
            )
        G = linear_start_map(plan)
        if path is None:
            return replace(plan, start_map=G)
        import io

        from ..io.atomic import atomic_write

        buf = io.BytesIO()
        np.save(buf, G)
        data = buf.getvalue()
        atomic_write(path, lambda fh: fh.write(data), text=False)
    return replace(plan, start_map=G)


def start_map_check(plan: MonteCarloPlan) -> dict[str, float]:
    """The linearised start of sample 0 against the registry's conversion of it.

    Parameters
    ----------
    plan : MonteCarloPlan
        A mean-start plan with its start map.

    Returns
    -------
    dict[str, float]
        ``da_km``, ``de``, ``di_deg``, ``dargp_deg``: the linearised minus the exact mean
        elements of sample 0.
    """
    from ..core.elements import cartesian_to_kepler

    sc = plan.scenario
    s = draw_sample(plan.dispersions, plan.nominal, sc, plan.seed, 0)
    exact = _exact_model_start(plan, s)
    lin = _state(_vector(plan.model_nominal) + s.normals @ plan.start_map, s.state.u is not None)
    mu = sc.primary.mu_km3_s2
    a1, e1, i1, _, w1, _ = cartesian_to_kepler(lin.r_km, lin.v_km_s, mu)
    a0, e0, i0, _, w0, _ = cartesian_to_kepler(exact.r_km, exact.v_km_s, mu)
    dw = (float(w1 - w0) + math.pi) % (2 * math.pi) - math.pi
    return {
        "da_km": float(a1 - a0),
        "de": float(e1 - e0),
        "di_deg": math.degrees(float(i1 - i0)),
        "dargp_deg": math.degrees(dw),
    }


def _strategy(workers: int | None, scheduler: str | None) -> tuple[str, int]:
    if workers is not None and scheduler is not None:
        raise InputError("give --workers K (a local Dask cluster) or --scheduler ADDRESS, not both")
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise InputError(f"--workers must be at least 1, got {workers!r}")
    if scheduler is None:
        return "local", int(workers or os.cpu_count() or 1)
    if scheduler == "serial":
        return "serial", 1
    from ._sweep_dask import preflight

    preflight(scheduler)
    return "dask", 0


def run_montecarlo(
    plan: MonteCarloPlan,
    out_path,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
) -> MonteCarloStats:
    """Run (or resume) a Monte Carlo, keep each chunk in ``OUT.parts/``, write the netCDF.

    Parameters
    ----------
    plan : MonteCarloPlan
        The plan (:func:`plan_montecarlo`).
    out_path : str or os.PathLike
        The netCDF output.
    workers : int | None
        Workers of a local Dask cluster (default: the CPU count).
    scheduler : str | None
        The address of a running Dask scheduler (``tcp://host:port``), checked before any
        work; ``"serial"``: every chunk in this process (tests, notebooks).
    progress : bool
        Show progress on stderr.
    log : Callable[[str], None] | None
        Where messages go.

    Returns
    -------
    MonteCarloStats
        Chunks reused and computed, terminations, failed samples, wall time.

    Raises
    ------
    InputError
        Bad output path, workers or scheduler.
    TetherdynError
        Another run holds the output, a scheduler cannot be reached, or the nominal fails.
    KeyboardInterrupt
        Ctrl-C or SIGTERM: the finished chunks stay in ``OUT.parts/``.
    """
    from ..core import interrupts
    from ..core.progress import counted, progress_bar
    from ..io.output_paths import check_output_path
    from ._sweep_lock import sweep_lock

    t0 = time.perf_counter()
    check_output_path(out_path, "netcdf")
    strategy, n_workers = _strategy(workers, scheduler)
    parts = parts_dir_for(out_path)
    st = MonteCarloStats(n_samples=plan.n_samples)
    with sweep_lock(parts, out_path, what="Monte Carlo"):
        plan = with_start_map(plan, parts, log)
        tasks = [(-1, 1)] + plan.chunks()
        done: dict[tuple[int, int], str] = {}
        for first, count in tasks:
            path = os.path.join(parts, _part_name(plan, first, count))
            if os.path.exists(path):
                if read_chunk(path, plan, first, count) is not None:
                    done[(first, count)] = path
                else:
                    if log:
                        log(
                            f"montecarlo: part {os.path.basename(path)} is malformed: recomputing it"
                        )
                    os.unlink(path)
        todo = [t for t in tasks if t not in done]
        st.n_reused = sum(c for f, c in done if f >= 0)
        st.executor = {
            "serial": "serial",
            "local": f"local Dask cluster ({counted(n_workers, 'worker')})",
            "dask": f"dask {scheduler}",
        }[strategy]
        if log:
            chunks_todo = sum(1 for first, _ in todo if first >= 0)
            nominal = " and the nominal run" if (-1, 1) in todo else ""
            log(
                f"montecarlo: {plan.n_samples} samples of the {plan.model} model in "
                f"{counted(len(tasks) - 1, 'chunk')}, {st.n_reused} samples already done in "
                f"{parts}, {counted(chunks_todo, 'chunk')}{nominal} to run ({st.executor})"
            )
        bar = progress_bar(
            progress, total=plan.n_samples, initial=st.n_reused, unit="samples", desc="montecarlo"
        )
        try:
            for (first, count), res in _execute(strategy, todo, plan, n_workers, scheduler):
                path = os.path.join(parts, _part_name(plan, first, count))
                _write_part(path, plan, first, count, res)
                done[(first, count)] = path
                if first >= 0:
                    st.n_computed += count
                    bar.update(count)
        finally:
            bar.close()
        attrs = _attributes(plan, n_workers)
        if plan.takes_mean:
            check = start_map_check(plan)
            attrs.update({f"start_map_check_{k}": v for k, v in check.items()})
        with interrupts.deferred():  # a signal now waits until the netCDF is complete
            _assemble(plan, done, out_path, attrs, st)
    st.wall_s = time.perf_counter() - t0
    return st


def _execute(strategy: str, todo, plan: MonteCarloPlan, workers: int, scheduler: str | None):
    tasks = [(j, plan, first, count) for j, (first, count) in enumerate(todo)]
    if not tasks:
        return
    if strategy == "serial":
        for j, *args in tasks:
            yield todo[j], run_chunk(*args)
        return
    from . import _sweep_dask

    keys = [f"tetherdyn-mc-{plan.key}-{f}-{c}" for f, c in todo]
    if strategy == "dask":
        for j, res in _sweep_dask.run(tasks, run_chunk, scheduler, keys):
            yield todo[j], res
        return
    from ._local_cluster import local_cluster

    with local_cluster(workers) as address:
        for j, res in _sweep_dask.run(tasks, run_chunk, address, keys):
            yield todo[j], res


def _attributes(plan: MonteCarloPlan, workers: int) -> dict[str, Any]:
    import tomli_w

    from .._version import __version__
    from .scenario import dumps

    disp = plan.dispersions
    attrs: dict[str, Any] = {
        "Conventions": "CF-1.10",
        "title": f"tetherdyn Monte Carlo: {plan.n_samples} samples of the {plan.model} model",
        "source": f"tetherdyn {__version__} montecarlo",
        "seed": int(plan.seed),
        "samples": int(plan.n_samples),
        "model": plan.model,
        "scenario_toml": dumps(plan.scenario),
        "dispersions_toml": tomli_w.dumps(dispersion_dict(disp.spec))
        if dispersion_dict(disp.spec)
        else "",
        "dispersion_file": disp.spec.source,
        "injection_source": "none" if disp.injection is None else disp.injection.source,
        "injection_frame": "none" if disp.injection is None else disp.injection.frame,
        "gravity_field": "none" if disp.gravity is None else disp.gravity.field,
        "start_map": "linearised osculating -> mean (central differences over +-1 sigma)"
        if plan.takes_mean
        else "the dispersed osculating state",
        "mean_elements": "the model's mean elements"
        if plan.mean_window is None
        else f"running means over {plan.mean_window} output steps (one orbit)",
        "random_streams": "sample k: numpy.random.default_rng(SeedSequence(seed, spawn_key=(k,)))",
        "comment": "angles in degrees; NaN after a run's end; nominal_*: the undispersed run",
    }
    return attrs


def _assemble(plan: MonteCarloPlan, done: dict, out_path, attrs: dict, st: MonteCarloStats) -> None:
    """Write the netCDF from the parts, one chunk in memory at a time."""
    from ..io.chunked_netcdf import Variable, write_chunked

    T, N, G = len(plan.grid), plan.n_samples, plan.dispersions.n_gravity
    dims = {"sample": N, "time": T, "component": 6, "xyz": 3, "coefficient": max(G, 0)}
    v: dict[str, Variable] = {
        "sample": Variable(("sample",), "i8", {"long_name": "sample index"}, np.arange(N)),
        "time": Variable(
            ("time",),
            "f8",
            {"units": "s", "long_name": "time since the epoch", "standard_name": "time"},
            plan.grid,
        ),
        "component": Variable(
            ("component",),
            "str",
            {"long_name": "state component (km, km/s)"},
            np.array(_COMPONENTS, dtype=object),
        ),
    }
    if G:
        v["coefficient"] = Variable(
            ("coefficient",),
            "str",
            {"long_name": "field coefficient"},
            np.array(plan.dispersions.gravity.names, dtype=object),
        )
    for name, (units, long) in SERIES.items():
        v[name] = Variable(("sample", "time"), "f8", {"units": units, "long_name": long})
    for name, (units, long) in SCALARS.items():
        a = {"long_name": long} | ({"units": units} if units else {})
        v[name] = Variable(("sample",), "str" if name == "termination" else "f8", a)
    v["initial_state"] = Variable(
        ("sample", "component"),
        "f8",
        {"long_name": "drawn osculating CoM state at t = 0, integration frame (km, km/s)"},
    )
    v["final_state"] = Variable(
        ("sample", "component"),
        "f8",
        {
            "long_name": "CoM state at the last output time, integration frame (km, km/s); NaN for a run that stopped"
        },
    )
    v["spin_axis"] = Variable(
        ("sample", "xyz"), "f8", {"units": "1", "long_name": "drawn unit spin axis at t = 0"}
    )
    if G:
        v["gravity_delta"] = Variable(
            ("sample", "coefficient"),
            "f8",
            {"units": "1", "long_name": "drawn change of the field coefficient"},
        )
    nominal = read_chunk(done[(-1, 1)], plan, -1, 1)
    assert nominal is not None
    for name, (units, long) in SERIES.items():
        v[f"nominal_{name}"] = Variable(
            ("time",), "f8", {"units": units, "long_name": f"{long}, nominal run"}, nominal[name][0]
        )
    attrs = {**attrs, "nominal_termination": str(nominal["termination"][0])}
    counts: dict[str, int] = {}

    def slices():
        for first, count in plan.chunks():
            res = read_chunk(done[(first, count)], plan, first, count)
            if res is None:
                raise TetherdynError(f"the part of samples {first}..{first + count - 1} vanished")
            for t in res["termination"].tolist():
                counts[t] = counts.get(t, 0) + 1
            st.errors.extend(res["errors"].tolist())
            vals = {k: res[k] for k in v if k in res and v[k].data is None}
            yield first, vals

    write_chunked(out_path, dims, v, slices, attrs, "sample")
    st.terminations = counts
    st.n_errors = counts.get("error", 0)
