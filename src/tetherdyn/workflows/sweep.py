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
:meth:`Scenario.with_value`), propagated with :func:`tetherdyn.workflows.runner.run_scenario` and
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
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..core.errors import InputError, TetherdynError
from ..core.input_files import read_input_text
from ..core.progress import counted, progress_bar
from ..io.atomic import atomic_write
from ..models.terminations import POINT_TERMINATIONS
from ..models.trajectory import Trajectory
from .scenario import Scenario, from_dict, set_value

__all__ = [
    "QUANTITIES",
    "STATS",
    "Point",
    "SweepSpec",
    "SweepStats",
    "assemble",
    "expand",
    "load_sweep",
    "loads_sweep",
    "parts_dir_for",
    "run_point",
    "run_sweep",
    "summarize",
    "sweep_cost",
]

PART_FORMAT = 1
#: largest part file read back (one point's summary is ~2 kB) [bytes]
MAX_PART_BYTES = 1 << 20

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
#: what a point's ``termination`` may say (the one table: :mod:`tetherdyn.models.terminations`)
TERMINATIONS = POINT_TERMINATIONS
#: most grid points of one sweep, and most values of one grid axis (checked before expanding)
MAX_POINTS = 100_000
DEFAULT_QUANTITIES = ("a_km", "e", "i_deg", "argp_deg", "phi1_deg", "phi2_deg")
_WRAPPED = {"raan_deg", "argp_deg", "phi1_deg", "phi2_deg"}  # unwrapped before mean/min/max
_EXTRA = {  # outputs every point has: name -> (units or None, long name)
    "termination": (None, f"why the propagation stopped ({', '.join(POINT_TERMINATIONS)})"),
    "lifetime_days": ("day", "time of impact on the primary (NaN: no impact)"),
    "t_end_days": ("day", "time of the last state"),
    "nsteps": ("1", "integrator steps (right-hand-side evaluations for the SciPy engine path)"),
    "wall_s": ("s", "wall-clock time of the propagation"),
}
_TOP_KEYS = {"title", "base", "scenario", "grid", "outputs"}


# ----------------------------------------------------------------------------- spec


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep: base scenario (TOML-layout dict), ordered grid, outputs.

    Attributes
    ----------
    base : dict[str, Any]
        The base scenario in the TOML layout.
    grid : dict[str, tuple]
        Dotted parameter path -> its values (in the key's unit), in file order.
    quantities : tuple[str, ...]
        Summarised quantities (keys of :data:`QUANTITIES`).
    stats : tuple[str, ...]
        Statistics of each (``final``, ``mean``, ``min``, ``max``).
    title : str
        Title of the output dataset.
    source : str
        Name of the sweep file.
    """

    base: dict[str, Any]
    grid: dict[str, tuple]  # dotted path -> values, in file order
    quantities: tuple[str, ...] = DEFAULT_QUANTITIES
    stats: tuple[str, ...] = STATS
    title: str = "tetherdyn sweep"
    source: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of values of each grid parameter."""
        return tuple(len(v) for v in self.grid.values())

    @property
    def dims(self) -> tuple[str, ...]:
        """netCDF dimension name of each grid parameter."""
        return tuple(dim_name(p) for p in self.grid)

    def output_names(self) -> list[str]:
        """Names of the output variables: ``<quantity>_<stat>`` and the fixed extras.

        Returns
        -------
        list[str]
            The names, in dataset order.
        """
        return [f"{q}_{s}" for q in self.quantities for s in self.stats] + list(_EXTRA)


@dataclass(frozen=True)
class Point:
    """One grid point: its index in the grid, its parameter values, scenario and part key."""

    index: tuple[int, ...]
    values: dict[str, Any]
    scenario: Scenario
    key: str


def dim_name(path: str) -> str:
    """netCDF dimension name of a dotted parameter path: ``orbit.i_deg`` -> ``orbit_i_deg``.

    Parameters
    ----------
    path : str
        The dotted path.

    Returns
    -------
    str
        The name.
    """
    return path.replace(".", "_")


def _units_of(path: str, value) -> str | None:
    if isinstance(value, str):
        return None
    key = path.split(".")[-1]
    for suffix, unit in (
        ("_km3_s2", "km3 s-2"),
        ("_km_s", "km s-1"),
        ("_rad_s", "rad s-1"),
        ("_km", "km"),
        ("_deg", "degree"),
        ("_days", "day"),
        ("_kg", "kg"),
        ("_s", "s"),
    ):
        if key.endswith(suffix):
            return unit
    return "1"


def _grid_values(path: str, spec) -> tuple:
    where = f"[grid] {path!r}"
    if isinstance(spec, dict):
        if set(spec) != {"start", "stop", "num"}:
            raise InputError(
                f"{where}: a range needs exactly start, stop and num, got {sorted(spec)}"
            )
        start, stop, num = spec["start"], spec["stop"], spec["num"]
        for k, v in (("start", start), ("stop", stop)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"{where}: {k} must be a finite number, got {v!r}")
        if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= MAX_POINTS:
            raise InputError(
                f"{where}: num must be an integer in [1, {MAX_POINTS}], got {str(num)[:40]}"
            )
        with np.errstate(over="ignore", invalid="ignore"):
            vals = tuple(float(x) for x in np.linspace(float(start), float(stop), num))
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where}: the range overflows")
        return vals
    if not isinstance(spec, list) or not spec:
        raise InputError(
            f"{where} must be a non-empty list or {{start, stop, num}}, got {str(spec)[:80]}"
        )
    if len(spec) > MAX_POINTS:
        raise InputError(f"{where}: more than {MAX_POINTS} values")
    if all(isinstance(v, str) for v in spec):
        vals = tuple(spec)
    elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec):
        vals = tuple(float(v) for v in spec)
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where}: values must be finite")
    else:
        raise InputError(
            f"{where}: values must be all numbers or all strings, got {str(spec)[:80]}"
        )
    if len(set(vals)) != len(vals):
        raise InputError(f"{where}: repeated values {list(vals)}")
    return vals


def loads_sweep(text: str, base_dir: str = ".", source: str = "") -> SweepSpec:
    """Parse sweep TOML text.

    Parameters
    ----------
    text : str
        The sweep document (``base``, ``[grid]``, ``[outputs]``, ``title``).
    base_dir : str
        Folder against which ``base = "file"`` is resolved.
    source : str
        Name of the sweep file, kept in the dataset.

    Returns
    -------
    SweepSpec
        The validated sweep.

    Raises
    ------
    InputError
        An unknown key, a bad base, grid or output entry.
    """
    from ..core.validation import MAX_TOML_CHARS, parse_toml

    d = parse_toml(text)
    unknown = set(d) - _TOP_KEYS
    if unknown:
        raise InputError(
            f"unknown key(s) in the sweep file: {', '.join(sorted(unknown))}; "
            f"allowed: {', '.join(sorted(_TOP_KEYS))}"
        )
    if ("base" in d) == ("scenario" in d):
        raise InputError(
            'the sweep file needs exactly one of base = "scenario.toml" or a [scenario] table'
        )
    if "base" in d:
        if not isinstance(d["base"], str):
            raise InputError(f"base must be a file name, got {d['base']!r}")
        path = os.path.join(base_dir, d["base"])
        try:
            base = parse_toml(read_input_text(path, f"base scenario {path}", MAX_TOML_CHARS))
        except InputError as exc:
            msg = str(exc)
            known = f"base scenario {path}" in msg
            raise InputError(msg if known else f"base scenario {path}: {msg}") from None
    else:
        base = d["scenario"]
        if not isinstance(base, dict):
            raise InputError("[scenario] must be a table")
    try:
        from_dict(base)
    except InputError as exc:
        raise InputError(f"base scenario: {exc}") from None
    from .scenario import _say_assumed

    _say_assumed(base, f"{source or 'the sweep'}: base scenario")
    grid_raw = d.get("grid")
    if not isinstance(grid_raw, dict) or not grid_raw:
        raise InputError(
            'the sweep file needs a non-empty [grid] table of "section.key" = [values]'
        )
    grid = {}
    for path, spec in grid_raw.items():
        if isinstance(spec, dict) and set(spec) - {"start", "stop", "num"} and "." not in path:
            raise InputError(
                f'[grid] keys are quoted dotted paths like "orbit.i_deg", got a table {path!r}'
            )
        if path.count(".") != 1:
            raise InputError(f'[grid] keys must look like "section.key", got {path!r}')
        grid[path] = _grid_values(path, spec)
    if len({dim_name(p) for p in grid}) != len(grid):
        raise InputError("[grid] parameter names collide")
    n_points = math.prod(len(v) for v in grid.values())
    if n_points > MAX_POINTS:
        raise InputError(
            f"the grid has {n_points:.4g} points, more than {MAX_POINTS}: split the sweep"
        )
    outs = d.get("outputs", {})
    if not isinstance(outs, dict) or set(outs) - {"quantities", "stats"}:
        raise InputError("[outputs] takes only quantities = [...] and stats = [...]")
    q, s = outs.get("quantities", list(DEFAULT_QUANTITIES)), outs.get("stats", list(STATS))
    for key, v in (("quantities", q), ("stats", s)):
        if not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
            raise InputError(f"[outputs] {key} must be a list of names, got {str(v)[:80]}")
    q, s = tuple(q), tuple(s)
    bad_q = [x for x in q if x not in QUANTITIES]
    bad_s = [x for x in s if x not in STATS]
    if bad_q or not q:
        raise InputError(
            f"[outputs] quantities must be a non-empty subset of {list(QUANTITIES)}, got {list(q)}"
        )
    if bad_s or not s:
        raise InputError(
            f"[outputs] stats must be a non-empty subset of {list(STATS)}, got {list(s)}"
        )
    title = d.get("title", "tetherdyn sweep")
    if not isinstance(title, str):
        raise InputError("title must be a string")
    return SweepSpec(base, grid, q, s, title, source)


def load_sweep(path) -> SweepSpec:
    """Read and validate a sweep file.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep TOML file.

    Returns
    -------
    SweepSpec
        The validated sweep.

    Raises
    ------
    InputError
        Unreadable file, not UTF-8, or a bad sweep (prefixed with the path).
    """
    from ..core.validation import MAX_TOML_CHARS

    path = os.fspath(path)
    text = read_input_text(path, f"sweep file {path}", MAX_TOML_CHARS)
    try:
        return loads_sweep(
            text, os.path.dirname(os.path.abspath(path)), source=os.path.basename(path)
        )
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _point_key(sc: Scenario, spec: SweepSpec) -> str:
    blob = json.dumps(
        {
            "format": PART_FORMAT,
            "scenario": sc.to_dict(),
            "quantities": spec.quantities,
            "stats": spec.stats,
        },
        sort_keys=True,
        default=repr,
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def expand(spec: SweepSpec, check: bool = True) -> list[Point]:
    """All grid points in C order, each validated (scenario and initial state) when ``check``.

    Every point is the base scenario with its values set by :func:`tetherdyn.workflows.scenario.set_value`
    (the rule of :meth:`Scenario.with_value`).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    check : bool
        Build each point's initial state too (refuses bad points before anything runs).

    Returns
    -------
    list[Point]
        The points, with their scenario and part key.

    Raises
    ------
    InputError
        For the first bad point, named by its parameter values.
    """
    from .runner import scenario_initial_state

    paths = list(spec.grid)
    points = []
    for idx in itertools.product(*(range(n) for n in spec.shape)):
        values = {p: spec.grid[p][k] for p, k in zip(paths, idx)}
        where = ", ".join(f"{p} = {v!r}" for p, v in values.items())
        d = json.loads(json.dumps(spec.base))  # deep copy of plain TOML data
        try:
            for p, v in values.items():
                set_value(d, p, v)
            sc = from_dict(d)
            if check:
                scenario_initial_state(sc)
        except InputError as exc:
            raise InputError(f"grid point ({where}): {exc}") from None
        points.append(Point(idx, values, sc, _point_key(sc, spec)))
    return points


# ----------------------------------------------------------------------------- one point


def _stat(x: np.ndarray, how: str) -> float:
    if len(x) == 0 or np.all(np.isnan(x)):
        return math.nan
    return float(
        {"final": lambda a: a[-1], "mean": np.nanmean, "min": np.nanmin, "max": np.nanmax}[how](x)
    )


def summarize(
    tr: Trajectory, quantities: Iterable[str] = DEFAULT_QUANTITIES, stats: Iterable[str] = STATS
) -> dict[str, Any]:
    """Scalar summary of a trajectory (pure): ``<quantity>_<stat>`` and the fixed extras.

    Angles are in degrees; for raan, argp, phi1 and phi2 the time series is unwrapped before
    mean/min/max (so a circulating angle gives its swept range) while ``final`` is the last
    value in [0, 360) (raan, argp) or as returned by the attitude (phi1, phi2).

    Parameters
    ----------
    tr : Trajectory
        The run.
    quantities : Iterable[str]
        Keys of :data:`QUANTITIES` (a_km, e, i_deg, ..., spin_rate_rad_s).
    stats : Iterable[str]
        ``final``, ``mean``, ``min``, ``max``.

    Returns
    -------
    dict[str, Any]
        The summaries (units of the quantity names), ``termination``, ``lifetime_days`` (days,
        impacts only), ``t_end_days`` (days) and ``nsteps`` (steps, or RHS evaluations of the
        SciPy engine path).
    """
    el = tr.elements()
    an = tr.angles()
    spin = tr.spin_rate_rad_s if tr.spin_rate_rad_s is not None else np.full(len(tr), np.nan)
    series = {
        "a_km": el["a"],
        "e": el["e"],
        "i_deg": el["i"],
        "raan_deg": el["raan"],
        "argp_deg": el["argp"],
        "phi1_deg": an["phi1"],
        "phi2_deg": an["phi2"],
        "spin_rate_rad_s": spin,
    }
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
    out["lifetime_days"] = (
        (tr.t_event_s if tr.t_event_s is not None else t_end) / 86400.0
        if tr.termination == "impact"
        else math.nan
    )
    out["t_end_days"] = t_end / 86400.0
    # the heyoka paths count steps, the SciPy engine path right-hand-side evaluations
    out["nsteps"] = float(tr.stats.get("nsteps", tr.stats.get("nfev", math.nan)))
    return out


def run_point(
    sc: Scenario, quantities: tuple[str, ...] = DEFAULT_QUANTITIES, stats: tuple[str, ...] = STATS
) -> dict[str, Any]:
    """Propagate one scenario and summarize it (runs in workers; picklable arguments).

    A numerical failure (:class:`TetherdynError` other than bad input) is recorded as
    ``termination = "error"`` with NaN outputs.

    Parameters
    ----------
    sc : Scenario
        The grid point's scenario.
    quantities : tuple[str, ...]
        Summarised quantities.
    stats : tuple[str, ...]
        Their statistics.

    Returns
    -------
    dict[str, Any]
        :func:`summarize` of the run plus ``wall_s`` (s) (and ``error`` for a failure, and
        ``warnings``, the texts of the warnings the run gave, if any: a worker process has no
        error policy, the sweep gives them to its own).

    Raises
    ------
    InputError
        Bad input (passed on).
    KeyboardInterrupt
        The run was interrupted.
    """
    from ..core.validation import CostWarning
    from .runner import run_scenario

    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings(record=True) as seen:  # a worker has no error policy:
            warnings.simplefilter("always")  # its warnings go back with the result
            tr = run_scenario(sc)
    except InputError:
        raise
    except TetherdynError as exc:
        out = {f"{q}_{s}": math.nan for q in quantities for s in stats}
        out.update(
            termination="error",
            lifetime_days=math.nan,
            t_end_days=math.nan,
            nsteps=math.nan,
            wall_s=time.perf_counter() - t0,
            error=str(exc),
        )
        return out
    if tr.termination == "interrupted":
        raise KeyboardInterrupt
    out = summarize(tr, quantities, stats)
    out["wall_s"] = time.perf_counter() - t0
    said = sorted(  # the sweep said its cost before it started: the points' notes are dropped
        {
            f"{w.category.__name__}: {w.message}"
            for w in seen
            if not issubclass(w.category, CostWarning)
        }
    )
    if said:
        out["warnings"] = said
    return out


# ----------------------------------------------------------------------------- parts


def parts_dir_for(out_path) -> str:
    """Folder of the per-point files of the sweep whose netCDF is ``out_path``.

    Parameters
    ----------
    out_path : str or os.PathLike
        The sweep's netCDF output.

    Returns
    -------
    str
        ``OUT.parts``.
    """
    return os.fspath(out_path) + ".parts"


def _part_name(p: Point) -> str:
    return "p" + "-".join(str(i) for i in p.index) + f"_{p.key}.json"


def _write_part(parts: str, p: Point, result: dict[str, Any]) -> None:
    rec = {
        "format": PART_FORMAT,
        "key": p.key,
        "index": list(p.index),
        "values": p.values,
        "result": result,
    }
    text = json.dumps(rec, allow_nan=True)
    atomic_write(os.path.join(parts, _part_name(p)), lambda fh: fh.write(text))


def _part_problem(rec, p: Point, names: list[str]) -> str | None:
    """Why a part record does not hold point ``p``'s result (None if it does)."""
    if not isinstance(rec, dict):
        return "not a JSON object"
    if (
        rec.get("format") != PART_FORMAT
        or rec.get("key") != p.key
        or rec.get("index") != list(p.index)
    ):
        return "format, key or index do not match the point"
    res = rec.get("result")
    if not isinstance(res, dict):
        return "no result table"
    missing = [n for n in names if n not in res]
    if missing:
        return f"missing {missing[0]}"
    for n in names:
        v = res[n]
        if n == "termination":
            if not isinstance(v, str) or v not in TERMINATIONS:
                return f"termination {str(v)[:40]!r} unknown"
        elif isinstance(v, bool) or not isinstance(v, (int, float)):
            return f"{n} is not a number"
    return None


def _read_parts(
    parts: str, points: list[Point], names: list[str], log: Callable[[str], None] | None = None
) -> dict[str, dict[str, Any]]:
    """key -> result of every valid part of ``points`` in ``parts``; malformed parts are removed
    (so that they are recomputed) and reported through ``log``."""
    found: dict[str, dict[str, Any]] = {}
    if not os.path.isdir(parts):
        return found
    present = set(os.listdir(parts))
    for p in points:
        name = _part_name(p)
        if name not in present:
            continue
        path = os.path.join(parts, name)
        try:  # bounded: a part replaced by a FIFO or a huge file is malformed, not a hang
            rec = json.loads(read_input_text(path, f"part {name}", MAX_PART_BYTES))
            why = _part_problem(rec, p, names)
        except InputError as exc:
            why = str(exc).removeprefix(f"part {name} ")
        except ValueError as exc:
            why = f"unreadable ({type(exc).__name__})"
        if why is None:
            found[p.key] = rec["result"]
            continue
        if log:
            log(f"sweep: part {name} is malformed ({why}): recomputing that point")
        try:
            os.unlink(path)
        except OSError:
            pass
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


#: ``scheduler=`` values besides a Dask address (one private module per strategy)
SCHEDULERS = ("serial", "processes")


class SweepPointWarning(UserWarning):
    """A warning one grid point's run gave (passed on from its worker; the text names the kind)."""


#: grid corners whose cost is averaged for a sweep's estimate (at most)
COST_SAMPLES = 16


def sweep_cost(spec: SweepSpec, workers: int = 1):
    """The cost model's estimate of a whole sweep, before its points are expanded or validated.

    The per-point cost is the mean estimate over the grid's corners (each parameter at its
    first and last value, at most :data:`COST_SAMPLES`; the base scenario if none is valid),
    times the number of points, over the workers (:func:`tetherdyn.models.cost.batch`).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    workers : int
        Processes that will run the points (a Dask cluster: 1, its size is not known here).

    Returns
    -------
    tetherdyn.models.cost.Cost
        The estimate.
    """
    from dataclasses import replace

    from ..models.cost import Cost, batch
    from .runner import scenario_cost

    paths = list(spec.grid)
    ends = [sorted({0, len(spec.grid[p]) - 1}) for p in paths]
    costs = []
    for idx in itertools.islice(itertools.product(*ends), COST_SAMPLES):
        d = json.loads(json.dumps(spec.base))
        try:
            for p, k in zip(paths, idx):
                set_value(d, p, spec.grid[p][k])
            costs.append(scenario_cost(from_dict(d)))
        except (InputError, ArithmeticError):
            continue  # a bad corner is refused by the validation, with its values
    if not costs:
        try:
            costs = [scenario_cost(from_dict(spec.base))]
        except ArithmeticError:  # nonsense the validation refuses next, with its reason
            costs = [Cost("a grid point", 0.0)]
    one = replace(costs[0], wall_s=sum(c.wall_s for c in costs) / len(costs))
    n = math.prod(spec.shape)
    return batch(one, n, workers, f"the sweep of {n} points", noun="points")


def _strategy(scheduler: str | None, workers: int | None, n_todo: int) -> tuple[str, int]:
    """Validated (strategy, workers): "serial", "processes" or "dask"."""
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise InputError(f"--workers must be at least 1, got {workers!r}")
    if scheduler is None:
        n = min(workers or os.cpu_count() or 1, max(n_todo, 1))
        return ("serial", 1) if n <= 1 else ("processes", n)
    if not isinstance(scheduler, str):
        raise InputError(f"scheduler must be a string, got {scheduler!r}")
    if scheduler == "serial":
        return "serial", 1
    if scheduler == "processes":
        return "processes", max(1, min(workers or os.cpu_count() or 1, max(n_todo, 1)))
    from ._sweep_dask import preflight

    preflight(scheduler)
    return "dask", 0


def _execute(
    strategy: str, todo: list[Point], spec: SweepSpec, workers: int, scheduler: str | None
):
    tasks = [(k, p.scenario, spec.quantities, spec.stats) for k, p in enumerate(todo)]
    if strategy == "serial":
        from . import _sweep_serial

        return _sweep_serial.run(tasks, run_point)
    if strategy == "processes":
        from . import _sweep_pool

        return _sweep_pool.run(tasks, run_point, workers)
    from . import _sweep_dask

    return _sweep_dask.run(tasks, run_point, scheduler, [f"tetherdyn-{p.key}" for p in todo])


def run_sweep(
    spec: SweepSpec,
    out_path,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
):
    """Run (or resume) a sweep, persist each point in ``OUT.parts/``, write and return the netCDF.

    The output is locked (:mod:`tetherdyn.workflows._sweep_lock`): a second sweep on it is refused. Part
    files are validated; a malformed one is recomputed and said through ``log``.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    out_path : str or os.PathLike
        The netCDF output.
    workers : int | None
        1 runs in this process; None or > 1 a local process pool of that size (default: the
        CPU count).
    scheduler : str | None
        None (chosen from ``workers``), ``"serial"``, ``"processes"`` or the address of a Dask
        scheduler (``tcp://host:port``), checked before anything runs.
    progress : bool
        Show a progress bar on the terminal.
    log : Callable[[str], None] | None
        Where messages go (None: nowhere).

    Returns
    -------
    dataset : xarray.Dataset
        The sweep's dataset (:func:`assemble`), also written to ``out_path``.
    stats : SweepStats
        Points reused, computed and failed, wall time (s), executor.

    Raises
    ------
    InputError
        Bad sweep, output path, workers or scheduler.
    TetherdynError
        Another sweep holds the output, or a scheduler cannot be reached.
    """
    from ..core import interrupts
    from ..io.netcdf import write_dataset
    from ..io.output_paths import check_output_path
    from ._sweep_lock import sweep_lock

    t0 = time.perf_counter()
    check_output_path(out_path, "netcdf")
    strategy, n_workers = _strategy(scheduler, workers, 2)  # arguments checked before any work
    from ..models.cost import say

    say(sweep_cost(spec, _strategy(scheduler, workers, math.prod(spec.shape))[1] or 1))
    points = expand(spec)  # validates every point: said above when a large grid takes long
    parts = parts_dir_for(out_path)
    with sweep_lock(parts, out_path):
        done = _read_parts(parts, points, spec.output_names(), log)
        todo = [p for p in points if p.key not in done]
        st = SweepStats(n_points=len(points), n_reused=len(points) - len(todo))
        if strategy != "dask":
            strategy, n_workers = _strategy(scheduler, workers, len(todo))
        st.executor = {
            "serial": "serial",
            "processes": f"process pool ({counted(n_workers, 'worker')})",
            "dask": f"dask {scheduler}",
        }[strategy]
        if log:
            log(
                f"sweep: {len(points)} points, {st.n_reused} already done in {parts}, {len(todo)} to run "
                f"({st.executor})"
            )
        bar = progress_bar(
            progress, total=len(points), initial=st.n_reused, unit="points", desc="sweep"
        )
        it = _execute(strategy, todo, spec, n_workers, scheduler) if todo else iter(())
        try:
            for k, res in it:
                p = todo[k]
                for text in res.pop("warnings", ()):
                    warnings.warn(text, SweepPointWarning, stacklevel=1)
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
        with interrupts.deferred():  # a signal now waits until the netCDF is complete
            write_dataset(ds, out_path)
    st.wall_s = time.perf_counter() - t0
    return ds, st


# ----------------------------------------------------------------------------- gathering


def assemble(spec: SweepSpec, points: list[Point], results: dict[str, dict[str, Any]]):
    """xarray Dataset of the sweep (dims = grid parameters, CF-style attributes); pure.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    points : list[Point]
        Its grid points (:func:`expand`).
    results : dict[str, dict[str, Any]]
        Summary of each point by its part key.

    Returns
    -------
    xarray.Dataset
        One variable per output name with units, coordinates with the parameters' units.

    Raises
    ------
    TetherdynError
        If a grid point has no result.
    """
    import xarray as xr

    from .._version import __version__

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

    attrs = {
        "Conventions": "CF-1.10",
        "title": spec.title,
        "source": f"tetherdyn {__version__} sweep",
        "sweep_file": spec.source,
        "grid_parameters": " ".join(spec.grid),
        "n_points": len(points),
        "base_scenario_toml": tomli_w.dumps(spec.base),
        "comment": "angles in degrees; *_final/_mean/_min/_max summarize each propagation",
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)
