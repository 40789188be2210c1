"""The one cost model: how long a run, a sweep or a Monte Carlo batch is about to take.

Said before the work starts, as one note ``tetherdyn: note: ... (~N s|min|h|d of wall time)``
(:func:`say`, a :class:`~tetherdyn.core.validation.CostWarning` that the CLI prints at once);
above :data:`REMEDY_ABOVE_S` the note says how to make the run cheaper. No prompt: scripts run
this. The numbers live in two tables, :data:`MODEL_COSTS` (one row per model) and
:data:`FULL_MODEL_TERMS` (what the environment adds to a full-model step), measured on the
reference machine (one core; the Fig. 7 tether takes 1.6e-5 s a step there) and checked against
measured runs by ``benchmarks/bench_cost_model.py`` (docs/decisions.md, "Hardening, second
pass").

* **Full model**: Taylor steps x seconds per step (the compilation the first time is said
  apart: heyoka keeps compiled models on disk).
  Steps: :attr:`ModelCost.steps_per_period` per shortest period, the spin period or the orbit at
  periapsis, ``2 pi sqrt(a^3 / mu) (1 - e)^1.5``; a whole field shortens the orbit's steps by
  ``(n_eff / d0)^0.6``, where ``n_eff`` is the highest degree whose factor (R / r_p)^n exceeds
  1e-3 (measured: 35, 118, 187 and 214 steps per low lunar orbit at degree 7, 50, 120 and 165).
  Per step: each mass node (a point mass 1, a rod 2, a massive cable 2 + its Gauss nodes; the
  beads of an elastic line) evaluates the field and the tides; the whole field costs
  ``c0 + c1 N^1.45`` per node for N coefficients (measured 2.2e-5, 2.4e-3, 3.5e-2 and 0.1 s at
  degree 7, 50, 120, 165 on a machine under a load of 8-10, 1.6e-2 and 5.3e-2 s at 120 and 165
  under 3-5: the exponent between both, each within a factor of 2); each DE421 body and the Moon's orientation add a fixed part; compact
  mode (massive cables, the whole field) is 1.8 times slower; the Taylor order p (heyoka's
  ``ceil(-ln(rtol) / 2) + 1``, 15 at 1e-12) scales it as (p / 15)^2 while the step count barely
  changes (2637, 2442, 2314 steps at rtol 1e-9, 1e-12, 1e-14). On the DOP853 path (the whole
  field from degree 10 by default) the same steps cost ~22 evaluations of the compiled
  right-hand side each, an evaluation ``c0 + c1 N`` per node (linear in N: no Taylor jet; the
  field summed by order, measured 0.39-0.50, 1.29-1.37 and 4.8-5.0 s of CPU per simulated day of
  the rod at degree 10, 50 and 100, rtol 1e-9).
* **Averaged models**: seconds per simulated day and a fixed set-up (the osculating-to-mean
  start), by averaging order.
* **Batches** (:func:`batch`): sweeps and Monte Carlo, ``items x per-item cost / workers`` plus
  the per-item overhead (validation, the part file).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from typing import Any

from ..core.progress import counted
from ..core.validation import STEPS_PER_SEGMENT_PERIOD, CostWarning

__all__ = [
    "full_model_steps",
    "FULL_MODEL_TERMS",
    "MODEL_COSTS",
    "NOTE_ABOVE_S",
    "REMEDY_ABOVE_S",
    "Cost",
    "ModelCost",
    "batch",
    "estimate_run",
    "mass_nodes",
    "say",
    "taylor_order",
    "wall_text",
]

#: a run estimated longer than this is said before it starts [s]
NOTE_ABOVE_S = 30.0
#: above this the note says how to make the run cheaper [s]
REMEDY_ABOVE_S = 3600.0


@dataclass(frozen=True)
class ModelCost:
    """The cost numbers of one model (a row of :data:`MODEL_COSTS`).

    Attributes
    ----------
    steps_per_period : float
        Full models: Taylor steps per shortest period at rtol 1e-12 (measured 15-17 per spin
        period for 600, 60 and 10 s spins).
    seconds_per_node_step : float
        Full models: wall time per mass node and step with the zonal field, at Taylor order 15 (s).
    seconds_per_day : tuple[float, float]
        Averaged models: wall time per simulated day at averaging order 1 and 2 (s).
    setup_s : tuple[float, float]
        Work besides the steps, by averaging order 1 and 2 (s): the averaged models' start
        (osculating elements to mean ones), the full model's pieces of the output grid.
    compile_s : float
        Compiling the model the first time (heyoka then keeps it on disk) (s).
    cheaper : tuple[str, ...]
        How to make a run of this model cheaper, for the note.
    steps_per_fastest_period : float
        Full models with a motion faster than spin and orbit (the elastic line's highest axial
        mode): Taylor steps per period of it (measured 0.9-1.1 for 8 and 16 beads,
        :data:`tetherdyn.core.validation.STEPS_PER_SEGMENT_PERIOD`).
    quadrupole_seconds_per_day, quadrupole_setup_s : tuple[float, float] or None
        Orbit- and perturber-averaged models with a J2-only field, which fly the closed-form
        quadrupole model (50-100 times cheaper a day than J3 and beyond, measured): as
        ``seconds_per_day`` and ``setup_s``; None: the same as any degree.
    """

    steps_per_period: float = 0.0
    seconds_per_node_step: float = 0.0
    seconds_per_day: tuple[float, float] = (0.0, 0.0)
    setup_s: tuple[float, float] = (0.0, 0.0)
    compile_s: float = 0.0
    cheaper: tuple[str, ...] = ()
    steps_per_fastest_period: float = STEPS_PER_SEGMENT_PERIOD
    quadrupole_seconds_per_day: tuple[float, float] | None = None
    quadrupole_setup_s: tuple[float, float] | None = None

    def averaged(self, averaging_order: int, zonal_degree: int) -> tuple[float, float]:
        """An averaged run's fixed start and its cost per simulated day.

        Parameters
        ----------
        averaging_order : int
            1 or 2.
        zonal_degree : int
            The primary's highest zonal degree (2: J2 only).

        Returns
        -------
        tuple[float, float]
            (setup, seconds per day) (s).
        """
        k = 0 if averaging_order == 1 else 1
        if zonal_degree <= 2 and self.quadrupole_seconds_per_day is not None:
            assert self.quadrupole_setup_s is not None
            return self.quadrupole_setup_s[k], self.quadrupole_seconds_per_day[k]
        return self.setup_s[k], self.seconds_per_day[k]


_SHORTER = "a shorter duration_days"
#: every model's numbers (reference machine, one core); a new model adds its row here
MODEL_COSTS: dict[str, ModelCost] = {
    "full": ModelCost(
        steps_per_period=16.0,
        seconds_per_node_step=8e-6,
        setup_s=(0.02, 0.02),  # a run's ~200 pieces of the output grid (and DE421 segments)
        compile_s=5.0,
        cheaper=(_SHORTER,),
    ),
    # the bead line: its nodes in compact mode, its step set by the highest axial mode
    # (docs/decisions.md, "The elastic tether"): 0.9 steps per period of it in a short run, more
    # as the tide pumps the undamped line (the nominal line, 8 beads: 1.29 over 1 day, 2.03 over
    # 10 days); 1.4 is within a factor 1.5 of both. Per step, measured against the reference
    # rod in the same run (benchmarks/bench_cost_model.py): 8.2e-5 and 9.1e-5 s for 10 nodes
    "elastic": ModelCost(
        steps_per_period=16.0,
        steps_per_fastest_period=1.4,
        seconds_per_node_step=4.8e-6,
        setup_s=(0.02, 0.02),
        compile_s=12.0,
        cheaper=(_SHORTER, "fewer beads", "some damping_ratio (the tide pumps the line)"),
    ),
    "spin-averaged": ModelCost(
        seconds_per_day=(4e-4, 7e-4),
        setup_s=(0.1, 0.1),
        compile_s=5.0,
        cheaper=(_SHORTER, "--model orbit-averaged"),
    ),
    # J2 only: the closed-form quadrupole model (Fig. 7 rod, circular Earth, 30 and 1156 days,
    # best of 3, divided by the reference rod measured beside them)
    "orbit-averaged": ModelCost(
        seconds_per_day=(6e-4, 6e-4),
        setup_s=(0.15, 0.8),
        compile_s=5.0,
        cheaper=(_SHORTER, "--model perturber-averaged"),
        quadrupole_seconds_per_day=(6e-6, 1e-5),
        quadrupole_setup_s=(0.05, 0.26),
    ),
    "perturber-averaged": ModelCost(
        seconds_per_day=(1.3e-3, 1.3e-3),
        setup_s=(0.2, 1.6),
        compile_s=8.0,
        cheaper=(_SHORTER, "averaging_order = 1"),
        quadrupole_seconds_per_day=(4.5e-6, 1e-5),
        quadrupole_setup_s=(0.045, 0.2),
    ),
    "orbit-averaged-de421": ModelCost(
        seconds_per_day=(7e-3, 7e-3),
        setup_s=(0.1, 0.1),
        compile_s=10.0,
        cheaper=(_SHORTER, '"perturber-averaged-de421"'),
    ),
    "perturber-averaged-de421": ModelCost(
        seconds_per_day=(5e-4, 5e-4),
        setup_s=(0.1, 0.1),
        compile_s=10.0,
        cheaper=(_SHORTER,),
    ),
}

#: what the environment adds to a full-model step (reference machine; module docstring)
FULL_MODEL_TERMS: dict[str, float] = {
    "compact_factor": 1.8,  # compact mode (massive cable, whole field) per node-step
    "ephemeris_body_s": 8e-6,  # per DE421 body and node
    "orientation_s": 2.7e-5,  # the Moon's rotation (IAU or DE421 librations), per step
    "field_fixed_s": 1.2e-5,  # the whole field, per node: fixed part ...
    "field_per_coefficient_s": 7.3e-8,  # ... and c1 of c1 N^1.45, N coefficient pairs
    "field_exponent": 1.45,
    "field_step_degree": 1.9,  # d0 of the field's step factor (n_eff / d0)^0.6
    "field_step_exponent": 0.6,
    "field_term_floor": 1e-3,  # n_eff: the highest degree with (R / r_p)^n above this
    "compile_per_coefficient_s": 1e-2,  # compiling the whole field, per coefficient pair
    "taylor_order_exponent": 2.0,  # per-step cost ~ (p / 15)^2
    # the DOP853 path (integrator "dop853", "auto" for the whole field from degree 10): the
    # compiled right-hand side evaluated 12 times a step; per Taylor step of the same run it
    # takes ~22 evaluations (measured 30, 23, 19, 17 at degree 10, 50, 120, 165, 100 km orbit)
    "dop853_evaluations_per_step": 22.0,
    # per node and evaluation, the field summed by order (environment.sh_order_sums): fitted on
    # the CPU times of benchmarks/bench_real_field.py (the rod at degree 10, 50, 100) and of
    # point masses at 50, 120, 165, x 1.22 (the reference machine's estimate over the CPU time of
    # the degree-7 whole field on Taylor in the same run); eq. 3.33 term by term was 1e-5, 1.9e-8
    "dop853_eval_fixed_s": 6e-6,  # per node and evaluation (two DE421 bodies included) ...
    "dop853_eval_per_coefficient_s": 1.5e-8,  # ... and per coefficient pair: linear in N
}

#: what one sweep point or Monte Carlo sample costs besides its run: validation and its part
#: file (measured 1.1 ms a point to validate) [s]
ITEM_OVERHEAD_S = 2e-3
#: a batch's fixed work: the lock, the parts read back, the netCDF assembled and written
#: (measured ~0.1 s for a sweep of 4 to 16 points; 1.0 put the 4-point sweep 2.1x over) [s]
BATCH_FIXED_S = 0.5
#: starting the worker processes (spawn, imports, the compiled model from the disk cache) [s]
WORKER_START_S = 2.0
#: what a Monte Carlo sample costs per output time besides its run: its osculating and
#: orbit-mean series and its share of the netCDF (measured 4 us from 1157 against 117 outputs
#: of 1024 and 2048 doubly averaged samples) [s]
SAMPLE_OUTPUT_S = 5e-6


@dataclass(frozen=True)
class Cost:
    """An estimate of the work ahead.

    Attributes
    ----------
    what : str
        What runs, in the note's words ("the full model (point mass, ...)").
    wall_s : float
        Estimated wall time (s), once the model is compiled.
    steps : float or None
        Taylor steps of a full-model run (the budget check), None otherwise.
    seconds_per_step : float or None
        Wall time per step (s).
    compile_s : float
        Compilation the first time (s), besides ``wall_s`` (heyoka keeps the compiled model
        on disk, so later runs skip it).
    cheaper : tuple[str, ...]
        How to make it cheaper.
    details : dict[str, Any]
        The inputs the estimate used (nodes, coefficients, ...), for tests and benchmarks.
    """

    what: str
    wall_s: float
    steps: float | None = None
    seconds_per_step: float | None = None
    compile_s: float = 0.0
    cheaper: tuple[str, ...] = ()
    details: dict[str, Any] = field(default_factory=dict)

    def note(self) -> str:
        """The note's text: what, how much, how to make it cheaper above an hour, the wall time.

        Returns
        -------
        str
            ``"... (~N unit of wall time)"``.
        """
        parts = [self.what]
        if self.details.get("evaluations"):  # the DOP853 path
            n, t = self.details["evaluations"], self.details["seconds_per_evaluation"]
            parts.append(f"needs ~{_figure(n)} DOP853 evaluations of ~{_figure(t)} s")
        elif self.steps is not None and self.seconds_per_step is not None:
            parts.append(
                f"needs ~{_figure(self.steps)} Taylor steps of ~{_figure(self.seconds_per_step)} s"
            )
        if self.compile_s >= 10.0:
            parts.append(f"the first run compiles for up to {wall_text(self.compile_s)}")
        text = ": ".join(parts[:2]) + "".join(f", {p}" for p in parts[2:])
        if self.wall_s > REMEDY_ABOVE_S and self.cheaper:
            text += "; cheaper: " + ", ".join(self.cheaper)
        return f"{text} (~{wall_text(self.wall_s)} of wall time)"


def _figure(x: float) -> str:
    """Two significant figures, exponents without padding: 2.4e6, 0.11, 1.6e-05 -> 1.6e-5."""
    text = f"{x:.2g}"
    if "e" in text:
        mant, exp = text.split("e")
        text = f"{mant}e{int(exp)}"
    return text


def wall_text(seconds: float) -> str:
    """A duration as ``N s``, ``N min``, ``N h`` or ``N d`` (two significant figures).

    Parameters
    ----------
    seconds : float
        The duration (s).

    Returns
    -------
    str
        E.g. ``"45 s"``, ``"12 min"``, ``"74 h"``, ``"3.1 d"``.
    """
    units = (("s", 1.0, 90.0), ("min", 60.0, 5400.0), ("h", 3600.0, 172800.0))
    unit, div = next(((u, d) for u, d, up_to in units if seconds < up_to), ("d", 86400.0))
    x = seconds / div
    return f"{x:.1f} {unit}" if x < 9.95 else f"{x:.0f} {unit}"


def taylor_order(rtol: float) -> int:
    """heyoka's Taylor order for a tolerance: ``ceil(-ln(rtol) / 2) + 1``.

    Parameters
    ----------
    rtol : float
        The tolerance (-).

    Returns
    -------
    int
        The order (15 at 1e-12).

    References
    ----------
    Biscani and Izzo 2021, MNRAS 504, 2614-2628, sec. 3 (the order from the tolerance).
    """
    return int(math.ceil(-math.log(rtol) / 2.0)) + 1


def mass_nodes(tether, radius_km: float) -> int:
    """Mass nodes a full-model step evaluates the field at: 1, 2, or 2 + the cable's.

    Parameters
    ----------
    tether : Tether or None
        The tether (None: a point mass).
    radius_km : float
        Smallest distance of the rod's centre from the primary's (km), for the cable's nodes.

    Returns
    -------
    int
        The count.
    """
    if tether is None:
        return 1
    s, _ = tether.mass_nodes(r_min_km=radius_km)
    return len(s)


def _field_terms(primary) -> tuple[int, int, int]:
    """(degree, order, coefficient pairs) of the primary's whole field, zeros without one."""
    sh = getattr(primary, "harmonics", None)
    if sh is None:
        return 0, 0, 0
    from ..environment.gravity_field import coefficient_pairs

    return int(sh.degree), int(sh.order), len(coefficient_pairs(sh.degree, sh.order))


def _bodies(system) -> tuple[str, ...]:
    from ..environment.ephemeris import EphemerisPerturber

    pt = system.perturber
    return tuple(pt.bodies) if isinstance(pt, EphemerisPerturber) else ()


def _describe(model: str, system, tether, n_nodes: int, duration_s: float, rtol: float) -> str:
    deg, order, _ = _field_terms(system.primary)
    bits = [f"degree-{deg} order-{order} field" if deg else "zonal field"]
    bits.append(
        "point mass" if tether is None else f"{n_nodes} mass nodes" if n_nodes > 2 else "rod"
    )
    bodies = _bodies(system)
    if bodies:
        bits.append("DE421 " + " and ".join(b.capitalize() for b in bodies))
    elif system.perturber is not None:
        bits.append(f"circular {system.perturber.name.capitalize()}")
    days = duration_s / 86400.0
    bits.append(f"{days:.4g} day{'' if days == 1 else 's'}")
    bits.append(f"rtol {rtol:g}")
    return f"the {model} model ({', '.join(bits)})"


def _full_model(
    row: ModelCost,
    system,
    tether,
    a_km: float,
    e: float,
    duration_s: float,
    rtol: float,
    n_nodes: int | None,
    fastest_period_s: float | None,
    integrator: str = "taylor",
) -> tuple[float, float, float, dict[str, Any]]:
    """(steps, seconds per step, compile s, details) of a full-model run (Taylor steps; on the
    DOP853 path the seconds per Taylor step of its evaluations)."""
    T = FULL_MODEL_TERMS
    pr = system.primary
    nodes = mass_nodes(tether, pr.radius_km) if n_nodes is None else int(n_nodes)
    deg, _, n_coef = _field_terms(pr)
    r_p = a_km * (1.0 - e)
    t_orbit = 2 * math.pi * math.sqrt(a_km**3 / pr.mu_km3_s2) * (1.0 - e) ** 1.5
    n_eff = 0.0
    factor = 1.0
    if deg:
        q = pr.radius_km / r_p
        n_eff = deg if q <= 0 or q >= 1 else min(deg, math.log(T["field_term_floor"]) / math.log(q))
        factor = max(1.0, (n_eff / T["field_step_degree"]) ** T["field_step_exponent"])
    rate = row.steps_per_period * factor / t_orbit  # steps per second of the run
    periods = [t_orbit / factor]
    if tether is not None:
        periods.append(2 * math.pi / tether.spin_rate_rad_s)
        rate = max(rate, row.steps_per_period * tether.spin_rate_rad_s / (2 * math.pi))
    if fastest_period_s:
        periods.append(fastest_period_s)
        rate = max(rate, row.steps_per_fastest_period / fastest_period_s)
    steps = rate * duration_s
    compact = nodes > 2 or deg > 0 or len(pr.zonal) > 12
    per_node = row.seconds_per_node_step * (T["compact_factor"] if compact else 1.0)
    per_node += T["ephemeris_body_s"] * len(_bodies(system))
    if deg:
        per_node += (
            T["field_fixed_s"] + T["field_per_coefficient_s"] * n_coef ** T["field_exponent"]
        )
    per_step = nodes * per_node
    if deg and getattr(pr, "orientation", "mean-equator") != "mean-equator":
        per_step += T["orientation_s"]
    per_step *= (taylor_order(rtol) / 15.0) ** T["taylor_order_exponent"]
    evaluations = per_eval = None
    if integrator == "dop853":  # the compiled right-hand side, evaluated by SciPy's DOP853
        per_eval = nodes * (T["dop853_eval_fixed_s"] + T["dop853_eval_per_coefficient_s"] * n_coef)
        evaluations = steps * T["dop853_evaluations_per_step"]
        per_step = per_eval * T["dop853_evaluations_per_step"]
    compile_s = row.compile_s + T["compile_per_coefficient_s"] * n_coef
    details = {
        "nodes": nodes,
        "field_degree": deg,
        "coefficients": n_coef,
        "effective_degree": n_eff,
        "step_factor": factor,
        "bodies": _bodies(system),
        "taylor_order": taylor_order(rtol),
        "shortest_period_s": min(periods),
        "spin_limited": tether is not None and min(periods) == periods[1],
        "averaged_ok": not deg and not _bodies(system),
        "integrator": integrator,
        "evaluations": evaluations,
        "seconds_per_evaluation": per_eval,
    }
    return steps, per_step, compile_s, details


def full_model_steps(
    system,
    tether,
    a_km: float,
    e: float,
    duration_s: float,
    rtol: float = 1e-12,
    n_nodes: int | None = None,
    fastest_period_s: float | None = None,
) -> float:
    """Taylor steps of a full-model run (the registry's step-budget hook; module docstring).

    Parameters
    ----------
    system : System
        Primary (its zonal list or whole field) and perturber.
    tether : Tether or None
        The tether; None: a point mass.
    a_km : float
        Semi-major axis (km).
    e : float
        Eccentricity (-).
    duration_s : float
        Length of the run (s).
    rtol : float
        The tolerance (-).
    n_nodes : int or None
        Mass nodes, when the model has its own (an elastic line's beads).
    fastest_period_s : float or None
        A motion faster than spin and orbit (an elastic line's highest axial mode) (s).

    Returns
    -------
    float
        Steps (-).
    """
    steps, *_ = _full_model(
        MODEL_COSTS["full"], system, tether, a_km, e, duration_s, rtol, n_nodes, fastest_period_s
    )
    return steps


def estimate_run(
    model: str,
    system,
    tether,
    a_km: float,
    e: float,
    duration_s: float,
    rtol: float = 1e-12,
    averaging_order: int = 1,
    n_nodes: int | None = None,
    fastest_period_s: float | None = None,
    integrator: str = "taylor",
) -> Cost:
    """The cost of one propagation (module docstring for the model).

    Parameters
    ----------
    model : str
        A key of :data:`MODEL_COSTS`.
    system : System
        Primary (its zonal list or whole field) and perturber (circular, DE421 or none).
    tether : Tether or None
        The tether; None: a point mass.
    a_km : float
        Semi-major axis (km).
    e : float
        Eccentricity (-).
    duration_s : float
        Length of the run (s).
    rtol : float
        The integrator's tolerance (-).
    averaging_order : int
        Averaged models: 1 or 2.
    n_nodes : int or None
        Mass nodes per step when the model has its own (an elastic line's beads); None: from
        the tether (:func:`mass_nodes`).
    fastest_period_s : float or None
        A faster motion than spin and orbit the steps must follow (an elastic line's highest
        axial mode) (s).
    integrator : str
        Full model: ``"taylor"`` (heyoka) or ``"dop853"`` (the compiled right-hand side), as
        resolved from ``"auto"`` by the propagator.

    Returns
    -------
    Cost
        The estimate (unknown models: the full model's numbers).
    """
    row = MODEL_COSTS.get(model, MODEL_COSTS["full"])
    what = _describe(model, system, tether, n_nodes or 0, duration_s, rtol)
    if row.steps_per_period:
        if n_nodes is None:
            what = _describe(
                model,
                system,
                tether,
                mass_nodes(tether, system.primary.radius_km),
                duration_s,
                rtol,
            )
        steps, per_step, comp, details = _full_model(
            row, system, tether, a_km, e, duration_s, rtol, n_nodes, fastest_period_s, integrator
        )
        return Cost(
            what,
            row.setup_s[0] + steps * per_step,
            steps,
            per_step,
            comp,
            _cheaper_full(row, details),
            details,
        )
    setup, per_day = row.averaged(averaging_order, system.primary.degree)
    wall = setup + per_day * duration_s / 86400.0
    details = {"averaging_order": 1 if averaging_order == 1 else 2, "setup_s": setup}
    return Cost(what, wall, None, None, row.compile_s, row.cheaper, details)


def _cheaper_full(row: ModelCost, details: dict[str, Any]) -> tuple[str, ...]:
    out = list(row.cheaper)
    deg = details["field_degree"]
    if deg > 20:
        low = max(10, deg // 3)
        out.insert(0, f"a lower [primary] degree (e.g. {low})")
    if deg >= 10 and details["integrator"] == "taylor" and row is MODEL_COSTS["full"]:
        out.append('integrator = "dop853" (or "auto")')
    if details["spin_limited"]:
        out.append("a slower spin")
    if details["nodes"] > 2:
        out.append("a massless cable (cable_mass_kg = 0: 2 nodes)")
    if details["taylor_order"] > 15:
        out.append("rtol = 1e-12")
    if details["averaged_ok"]:
        out.append('an averaged model (model = "orbit-averaged")')
    return tuple(out)


def batch(
    per_item: Cost,
    n_items: int,
    workers: int,
    what: str,
    overhead_s: float = ITEM_OVERHEAD_S,
    noun: str = "items",
    start_s: float | None = None,
) -> Cost:
    """The cost of ``n_items`` runs like ``per_item`` on ``workers`` processes (sweeps, Monte Carlo).

    ``n_items x (per-item wall + overhead) / workers``, plus the batch's fixed work and the
    workers' start (each worker compiles the model once the first time, said apart as for one
    run).

    Parameters
    ----------
    per_item : Cost
        One item's estimate (:func:`estimate_run`; a mean over a few items for a grid).
    n_items : int
        Grid points or samples.
    workers : int
        Processes running them at once (>= 1).
    what : str
        The batch in the note's words ("sweep of 99856 points").
    overhead_s : float
        Per item besides its run: validation and its part file (s).
    noun : str
        What the items are called in the remedy ("points", "samples").
    start_s : float or None
        Starting the workers (s); None: :data:`WORKER_START_S` for more than one worker (a
        single one runs in the process).

    Returns
    -------
    Cost
        The batch's estimate (no step count: each item checks its own budget).
    """
    w = max(1, int(workers))
    if start_s is None:
        start_s = WORKER_START_S if w > 1 else 0.0
    wall = BATCH_FIXED_S + start_s
    wall += n_items * (per_item.wall_s + overhead_s) / w
    cheaper = (f"fewer {noun}", f"more workers (now {w})", *per_item.cheaper)
    text = f"{what} on {counted(w, 'worker')}, each {per_item.what}"
    return replace(
        per_item,
        what=text,
        wall_s=wall,
        steps=None,
        seconds_per_step=None,
        cheaper=cheaper,
        details={**per_item.details, "items": n_items, "workers": w},
    )


def say(cost: Cost, above_s: float = NOTE_ABOVE_S) -> None:
    """Say ``cost`` as a note (:class:`~tetherdyn.core.validation.CostWarning`) when it is long.

    Parameters
    ----------
    cost : Cost
        The estimate.
    above_s : float
        Say nothing below this wall time (s).

    Warns
    -----
    CostWarning
        ``cost.note()``, when ``cost.wall_s > above_s``.
    """
    if cost.wall_s > above_s:
        warnings.warn(cost.note(), CostWarning, stacklevel=2)
