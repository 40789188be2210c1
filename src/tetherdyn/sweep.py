"""Parameter sweeps: the cartesian product of scenario parameters, run and gathered into one netCDF.

A sweep file (TOML) names a base scenario and a grid::

    title = "inclination x tether length"        # optional
    base = "moon_tether.toml"                     # relative to this file, or an inline [scenario]
    [grid]
    "orbit.i_deg" = [40, 50, 60]                  # a list (numbers or strings) ...
    "tether.length_km" = {start = 5, stop = 40, num = 8}   # ... or a linspace
    [outputs]                                     # optional; these are the defaults
    quantities = ["a_km", "e", "i_deg", "argp_deg", "phi1_deg", "phi2_deg"]
    stats = ["final", "mean", "min", "max"]

Every grid point is the base scenario with the point's values set (dotted paths as in
:meth:`Scenario.with_value`), propagated with :func:`tetherdyn.runner.run_scenario` and
reduced by :func:`summarize` to scalars: ``<quantity>_<stat>`` plus ``termination``,
``lifetime_days`` (time of impact, NaN if none), ``t_end_days``, ``nsteps`` and ``wall_s``.

Execution (:func:`run_sweep`): serial, a local process pool, or a Dask distributed scheduler.
Each finished point is written at once, atomically, as ``OUT.parts/<n>-<key>.json``, where
``key`` hashes the point's complete scenario and the outputs; a rerun reuses every part whose
key matches and computes only the rest, so an interrupted sweep resumes without recomputing
or losing finished points. The netCDF is assembled from the parts (:func:`assemble`).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Iterator

import numpy as np

from .errors import InputError, TetherdynError
from .scenario import Scenario, from_dict
from .outputs import atomic_write, progress_bar, require_output_dirs
from .trajectory import Trajectory

__all__ = ["SweepSpec", "Point", "SweepStats", "load_sweep", "loads_sweep", "expand", "summarize",
           "run_point", "run_sweep", "assemble", "parts_dir_for", "QUANTITIES", "STATS"]

PART_FORMAT = 1

#: quantity -> (units, long name); angles in degrees
QUANTITIES: dict[str, tuple[str, str]] = {
    "a_km": ("km", "osculating semi-major axis"),
    "e": ("1", "osculating eccentricity"),
    "i_deg": ("degree", "osculating inclination"),
    "raan_deg": ("degree", "right ascension of the ascending node"),
    "argp_deg": ("degree", "argument of periapsis"),
    "phi1_deg": ("degree", "Tait-Bryan angle phi1 of the spin axis"),
    "phi2_deg": ("degree", "Tait-Bryan angle phi2 of the spin axis"),
    "spin_rate_rad_s": ("rad s-1", "spin rate Omega_perp"),
}
STATS = ("final", "mean", "min", "max")
DEFAULT_QUANTITIES = ("a_km", "e", "i_deg", "argp_deg", "phi1_deg", "phi2_deg")
_WRAPPED = {"raan_deg", "argp_deg", "phi1_deg", "phi2_deg"}  # unwrapped before mean/min/max
_EXTRA = {  # outputs every point has: name -> (units or None, long name)
    "termination": (None, "why the propagation stopped (end, impact, slack, error)"),
    "lifetime_days": ("day", "time of impact on the primary (NaN: no impact)"),
    "t_end_days": ("day", "time of the last state"),
    "nsteps": ("1", "integrator steps"),
    "wall_s": ("s", "wall-clock time of the propagation"),
}
_TOP_KEYS = {"title", "base", "scenario", "grid", "outputs"}


# ----------------------------------------------------------------------------- spec


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep: base scenario (TOML-layout dict), ordered grid, outputs."""

    base: dict[str, Any]
    grid: dict[str, tuple]  # dotted path -> values, in file order
    quantities: tuple[str, ...] = DEFAULT_QUANTITIES
    stats: tuple[str, ...] = STATS
    title: str = "tetherdyn sweep"
    source: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.grid.values())

    @property
    def dims(self) -> tuple[str, ...]:
        return tuple(dim_name(p) for p in self.grid)

    def output_names(self) -> list[str]:
        return [f"{q}_{s}" for q in self.quantities for s in self.stats] + list(_EXTRA)


@dataclass(frozen=True)
class Point:
    """One grid point: its index in the grid, its parameter values, scenario and part key."""

    index: tuple[int, ...]
    values: dict[str, Any]
    scenario: Scenario
    key: str


def dim_name(path: str) -> str:
    """netCDF dimension name of a dotted parameter path: ``orbit.i_deg`` -> ``orbit_i_deg``."""
    return path.replace(".", "_")


def _units_of(path: str, value) -> str | None:
    if isinstance(value, str):
        return None
    key = path.split(".")[-1]
    for suffix, unit in (("_km3_s2", "km3 s-2"), ("_km_s", "km s-1"), ("_rad_s", "rad s-1"), ("_km", "km"),
                         ("_deg", "degree"), ("_days", "day"), ("_kg", "kg"), ("_s", "s")):
        if key.endswith(suffix):
            return unit
    return "1"


def _grid_values(path: str, spec) -> tuple:
    where = f"[grid] {path!r}"
    if isinstance(spec, dict):
        if set(spec) != {"start", "stop", "num"}:
            raise InputError(f"{where}: a range needs exactly start, stop and num, got {sorted(spec)}")
        start, stop, num = spec["start"], spec["stop"], spec["num"]
        for k, v in (("start", start), ("stop", stop)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"{where}: {k} must be a finite number, got {v!r}")
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise InputError(f"{where}: num must be a positive integer, got {num!r}")
        return tuple(float(x) for x in np.linspace(float(start), float(stop), num))
    if not isinstance(spec, list) or not spec:
        raise InputError(f"{where} must be a non-empty list or {{start, stop, num}}, got {spec!r}")
    if all(isinstance(v, str) for v in spec):
        vals = tuple(spec)
    elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec):
        vals = tuple(float(v) for v in spec)
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where}: values must be finite")
    else:
        raise InputError(f"{where}: values must be all numbers or all strings, got {spec!r}")
    if len(set(vals)) != len(vals):
        raise InputError(f"{where}: repeated values {list(vals)}")
    return vals


def loads_sweep(text: str, base_dir: str = ".", source: str = "") -> SweepSpec:
    """Parse sweep TOML text; ``base = "file"`` is resolved against ``base_dir``."""
    from .validation import parse_toml

    d = parse_toml(text)
    unknown = set(d) - _TOP_KEYS
    if unknown:
        raise InputError(f"unknown key(s) in the sweep file: {', '.join(sorted(unknown))}; "
                         f"allowed: {', '.join(sorted(_TOP_KEYS))}")
    if ("base" in d) == ("scenario" in d):
        raise InputError("the sweep file needs exactly one of base = \"scenario.toml\" or a [scenario] table")
    if "base" in d:
        if not isinstance(d["base"], str):
            raise InputError(f"base must be a file name, got {d['base']!r}")
        path = os.path.join(base_dir, d["base"])
        try:
            with open(path, "rb") as fh:
                base = parse_toml(fh.read().decode("utf-8"))
        except OSError as exc:
            raise InputError(f"cannot read base scenario {path}: {exc.strerror}") from None
        except UnicodeDecodeError:
            raise InputError(f"base scenario {path} is not UTF-8 text") from None
        except InputError as exc:
            raise InputError(f"base scenario {path}: {exc}") from None
    else:
        base = d["scenario"]
        if not isinstance(base, dict):
            raise InputError("[scenario] must be a table")
    try:
        from_dict(base)
    except InputError as exc:
        raise InputError(f"base scenario: {exc}") from None
    grid_raw = d.get("grid")
    if not isinstance(grid_raw, dict) or not grid_raw:
        raise InputError("the sweep file needs a non-empty [grid] table of \"section.key\" = [values]")
    grid = {}
    for path, spec in grid_raw.items():
        if isinstance(spec, dict) and set(spec) - {"start", "stop", "num"} and "." not in path:
            raise InputError(f"[grid] keys are quoted dotted paths like \"orbit.i_deg\", got a table {path!r}")
        if path.count(".") != 1:
            raise InputError(f"[grid] keys must look like \"section.key\", got {path!r}")
        grid[path] = _grid_values(path, spec)
    if len({dim_name(p) for p in grid}) != len(grid):
        raise InputError("[grid] parameter names collide")
    outs = d.get("outputs", {})
    if not isinstance(outs, dict) or set(outs) - {"quantities", "stats"}:
        raise InputError("[outputs] takes only quantities = [...] and stats = [...]")
    q = tuple(outs.get("quantities", DEFAULT_QUANTITIES))
    s = tuple(outs.get("stats", STATS))
    bad_q = [x for x in q if x not in QUANTITIES]
    bad_s = [x for x in s if x not in STATS]
    if bad_q or not q:
        raise InputError(f"[outputs] quantities must be a non-empty subset of {list(QUANTITIES)}, got {list(q)}")
    if bad_s or not s:
        raise InputError(f"[outputs] stats must be a non-empty subset of {list(STATS)}, got {list(s)}")
    title = d.get("title", "tetherdyn sweep")
    if not isinstance(title, str):
        raise InputError("title must be a string")
    return SweepSpec(base, grid, q, s, title, source)


def load_sweep(path) -> SweepSpec:
    """Read and validate a sweep file."""
    path = os.fspath(path)
    try:
        with open(path, "rb") as fh:
            text = fh.read().decode("utf-8")
    except OSError as exc:
        raise InputError(f"cannot read sweep file {path}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise InputError(f"sweep file {path} is not UTF-8 text") from None
    try:
        return loads_sweep(text, os.path.dirname(os.path.abspath(path)), source=os.path.basename(path))
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _point_key(sc: Scenario, spec: SweepSpec) -> str:
    blob = json.dumps({"format": PART_FORMAT, "scenario": sc.to_dict(), "quantities": spec.quantities,
                       "stats": spec.stats}, sort_keys=True, default=repr)
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def expand(spec: SweepSpec, check: bool = True) -> list[Point]:
    """All grid points in C order, each validated (scenario and initial state) when ``check``."""
    from .runner import scenario_initial_state

    paths = list(spec.grid)
    points = []
    for idx in itertools.product(*(range(n) for n in spec.shape)):
        values = {p: spec.grid[p][k] for p, k in zip(paths, idx)}
        d = json.loads(json.dumps(spec.base))  # deep copy of plain TOML data
        for p, v in values.items():
            sec, key = p.split(".")
            if sec == "tether" and "tether" not in d:
                raise InputError(f"[grid] {p}: the base scenario has no [tether]")
            if sec not in d:
                d[sec] = {}
            if not isinstance(d[sec], dict):
                raise InputError(f"[grid] {p}: [{sec}] is not a table in the base scenario")
            d[sec][key] = v
        where = ", ".join(f"{p} = {v!r}" for p, v in values.items())
        try:
            sc = from_dict(d)
            if check:
                scenario_initial_state(sc)
                if sc.propagation.model != "full":
                    import importlib.util

                    if importlib.util.find_spec("tetherdyn.averaged") is None:
                        raise InputError(f"model {sc.propagation.model!r} needs tetherdyn.averaged (not installed)")
        except InputError as exc:
            raise InputError(f"grid point ({where}): {exc}") from None
        points.append(Point(idx, values, sc, _point_key(sc, spec)))
    return points


# ----------------------------------------------------------------------------- one point


def _stat(x: np.ndarray, how: str) -> float:
    if len(x) == 0 or np.all(np.isnan(x)):
        return math.nan
    return float({"final": lambda a: a[-1], "mean": np.nanmean, "min": np.nanmin, "max": np.nanmax}[how](x))


def summarize(tr: Trajectory, quantities: Iterable[str] = DEFAULT_QUANTITIES,
              stats: Iterable[str] = STATS) -> dict[str, Any]:
    """Scalar summary of a trajectory (pure): ``<quantity>_<stat>`` and the fixed extras.

    Angles are in degrees; for raan, argp, phi1 and phi2 the time series is unwrapped before
    mean/min/max (so a circulating angle gives its swept range) while ``final`` is the last
    value in [0, 360) (raan, argp) or as returned by the attitude (phi1, phi2).
    """
    el = tr.elements()
    an = tr.angles()
    spin = tr.spin_rate_rad_s if tr.spin_rate_rad_s is not None else np.full(len(tr), np.nan)
    series = {"a_km": el["a"], "e": el["e"], "i_deg": el["i"], "raan_deg": el["raan"], "argp_deg": el["argp"],
              "phi1_deg": an["phi1"], "phi2_deg": an["phi2"], "spin_rate_rad_s": spin}
    out: dict[str, Any] = {}
    for q in quantities:
        x = np.asarray(series[q], dtype=float)
        final = x
        if q.endswith("_deg"):
            if q in _WRAPPED and not np.any(np.isnan(x)):
                x = np.unwrap(x)
            x, final = np.degrees(x), np.degrees(final)
            if q in ("raan_deg", "argp_deg"):
                final = np.mod(final, 360.0)
        for s in stats:
            out[f"{q}_{s}"] = _stat(final if s == "final" else x, s)
    t_end = float(tr.t_s[-1]) if len(tr) else 0.0
    out["termination"] = tr.termination
    out["lifetime_days"] = (tr.t_event_s if tr.t_event_s is not None else t_end) / 86400.0 \
        if tr.termination == "impact" else math.nan
    out["t_end_days"] = t_end / 86400.0
    out["nsteps"] = float(tr.stats.get("nsteps", math.nan))
    return out


def run_point(sc: Scenario, quantities: tuple[str, ...] = DEFAULT_QUANTITIES,
              stats: tuple[str, ...] = STATS) -> dict[str, Any]:
    """Propagate one scenario and summarize it (runs in workers; picklable arguments).

    A numerical failure (:class:`TetherdynError` other than bad input) is recorded as
    ``termination = "error"`` with NaN outputs; an interrupted run raises KeyboardInterrupt.
    """
    from .runner import run_scenario

    t0 = time.perf_counter()
    try:
        tr = run_scenario(sc)
    except InputError:
        raise
    except TetherdynError as exc:
        out = {f"{q}_{s}": math.nan for q in quantities for s in stats}
        out.update(termination="error", lifetime_days=math.nan, t_end_days=math.nan, nsteps=math.nan,
                   wall_s=time.perf_counter() - t0, error=str(exc))
        return out
    if tr.termination == "interrupted":
        raise KeyboardInterrupt
    out = summarize(tr, quantities, stats)
    out["wall_s"] = time.perf_counter() - t0
    return out


# ----------------------------------------------------------------------------- parts


def parts_dir_for(out_path) -> str:
    """Folder of the per-point files of the sweep whose netCDF is ``out_path``."""
    return os.fspath(out_path) + ".parts"


def _part_name(p: Point) -> str:
    return "p" + "-".join(str(i) for i in p.index) + f"_{p.key}.json"


def _write_part(parts: str, p: Point, result: dict[str, Any]) -> None:
    rec = {"format": PART_FORMAT, "key": p.key, "index": list(p.index), "values": p.values, "result": result}
    text = json.dumps(rec, allow_nan=True)
    atomic_write(os.path.join(parts, _part_name(p)), lambda fh: fh.write(text))


def _read_parts(parts: str, points: list[Point]) -> dict[str, dict[str, Any]]:
    """key -> result of every valid part in ``parts`` that belongs to ``points``."""
    wanted = {p.key for p in points}
    found: dict[str, dict[str, Any]] = {}
    if not os.path.isdir(parts):
        return found
    for name in os.listdir(parts):
        if not (name.startswith("p") and name.endswith(".json")):
            continue  # temporary files of interrupted writes and anything else
        try:
            with open(os.path.join(parts, name), encoding="utf-8") as fh:
                rec = json.load(fh)
            if rec.get("format") == PART_FORMAT and rec.get("key") in wanted:
                found[rec["key"]] = rec["result"]
        except (OSError, ValueError, AttributeError):
            continue  # unreadable: recompute that point
    return found


# ----------------------------------------------------------------------------- execution


@dataclass
class SweepStats:
    """What a run of :func:`run_sweep` did."""

    n_points: int = 0
    n_reused: int = 0
    n_computed: int = 0
    n_errors: int = 0
    wall_s: float = 0.0
    executor: str = "serial"
    computed: list[tuple[int, ...]] = field(default_factory=list)


def _worker_init() -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops the pool


def _serial(points, spec) -> Iterator[tuple[Point, dict]]:
    for p in points:
        yield p, run_point(p.scenario, spec.quantities, spec.stats)


def _pool(points, spec, workers: int) -> Iterator[tuple[Point, dict]]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                             initializer=_worker_init)
    futs = {}
    try:
        futs = {ex.submit(run_point, p.scenario, spec.quantities, spec.stats): p for p in points}
        for f in as_completed(futs):
            yield futs[f], f.result()
    except BaseException:
        procs = list((getattr(ex, "_processes", None) or {}).values())  # the pool's own worker processes
        for f in futs:
            f.cancel()
        ex.shutdown(wait=False, cancel_futures=True)
        for pr in procs:  # stop them now rather than after their current point
            if pr.is_alive():
                pr.terminate()
        for pr in procs:
            pr.join(timeout=10)
        raise
    ex.shutdown(wait=True)


def _dask(points, spec, address: str) -> Iterator[tuple[Point, dict]]:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise InputError("--scheduler needs dask.distributed (pip install distributed)") from None
    try:
        client = Client(address, timeout="15s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"cannot connect to the Dask scheduler at {address}: {exc}") from None
    futs = []
    try:
        futs = [client.submit(run_point, p.scenario, spec.quantities, spec.stats, key=f"tetherdyn-{p.key}",
                              pure=False) for p in points]
        owner = {f.key: p for f, p in zip(futs, points)}
        with client.as_current():
            for f in as_completed(futs):
                yield owner[f.key], f.result()
    finally:
        if futs:
            client.cancel(futs)
        client.close()


def run_sweep(spec: SweepSpec, out_path, workers: int | None = None, scheduler: str | None = None,
              progress: bool = False, log: Callable[[str], None] | None = None):
    """Run (or resume) a sweep, persist each point in ``OUT.parts/``, write and return the netCDF.

    ``workers``: 1 runs in this process; None or >1 a local process pool of that size (default:
    CPU count); ``scheduler``: address of a Dask scheduler (``tcp://host:port``), overriding
    ``workers``. Returns ``(dataset, SweepStats)``.
    """
    from .ncio import write_dataset

    t0 = time.perf_counter()
    points = expand(spec)
    parts = parts_dir_for(out_path)
    require_output_dirs(out_path)
    os.makedirs(parts, exist_ok=True)
    done = _read_parts(parts, points)
    todo = [p for p in points if p.key not in done]
    st = SweepStats(n_points=len(points), n_reused=len(points) - len(todo))
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    if scheduler:
        st.executor, it = f"dask {scheduler}", _dask(todo, spec, scheduler)
    else:
        n = min(workers or os.cpu_count() or 1, len(todo))
        if n <= 1:
            st.executor, it = "serial", _serial(todo, spec)
        else:
            st.executor, it = f"process pool ({n} workers)", _pool(todo, spec, n)
    if log:
        log(f"sweep: {len(points)} points, {st.n_reused} already done in {parts}, {len(todo)} to run "
            f"({st.executor})")
    bar = progress_bar(progress, total=len(points), initial=st.n_reused, unit="pt", desc="sweep", leave=False)
    try:
        if todo:
            for p, res in it:
                _write_part(parts, p, res)
                done[p.key] = res
                st.n_computed += 1
                st.computed.append(p.index)
                bar.update(1)
    finally:
        bar.close()
        if hasattr(it, "close"):
            it.close()
    ds = assemble(spec, points, done)
    st.n_errors = int(np.sum(ds["termination"].values == "error"))
    write_dataset(ds, out_path)
    st.wall_s = time.perf_counter() - t0
    return ds, st




# ----------------------------------------------------------------------------- gathering


def assemble(spec: SweepSpec, points: list[Point], results: dict[str, dict[str, Any]]):
    """xarray Dataset of the sweep (dims = grid parameters, CF-style attributes); pure."""
    import xarray as xr

    from . import __version__

    shape, dims = spec.shape, spec.dims
    missing = [p.index for p in points if p.key not in results]
    if missing:
        raise TetherdynError(f"{len(missing)} grid points have no result, e.g. {missing[0]}")
    data_vars = {}
    for name in spec.output_names():
        if name == "termination":
            arr = np.empty(shape, dtype=object)
        else:
            arr = np.full(shape, np.nan)
        for p in points:
            arr[p.index] = results[p.key][name]
        if name in _EXTRA:
            units, long = _EXTRA[name]
        else:
            q, s = name.rsplit("_", 1)
            units, long = QUANTITIES[q][0], f"{s} of the {QUANTITIES[q][1]}"
        attrs = {"long_name": long}
        if units:
            attrs["units"] = units
        data_vars[name] = (dims, arr.astype(str) if name == "termination" else arr, attrs)
    coords = {}
    for path, dim in zip(spec.grid, dims):
        vals = spec.grid[path]
        attrs = {"long_name": f"scenario parameter {path}", "parameter_path": path}
        u = _units_of(path, vals[0])
        if u:
            attrs["units"] = u
        coords[dim] = (dim, np.array(vals), attrs)
    import tomli_w

    attrs = {"Conventions": "CF-1.10", "title": spec.title, "source": f"tetherdyn {__version__} sweep",
             "sweep_file": spec.source, "grid_parameters": " ".join(spec.grid),
             "n_points": len(points), "base_scenario_toml": tomli_w.dumps(spec.base),
             "comment": "angles in degrees; *_final/_mean/_min/_max summarize each propagation"}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)
