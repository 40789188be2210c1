"""The elastic bead tether as heyoka expressions (docs/physics.md section 13).

Two end masses and N beads (node i = 0 is m1, i = N + 1 is m2), each a point mass in the
environment the rigid model's mass nodes feel (the same field expressions,
:func:`tetherdyn.models.full_model.build_equations`'s), joined by N + 1 axial Kelvin-Voigt
segments that carry tension only:

    eps_j = |x_{j+1} - x_j| / l0 - 1,   T_j = EA eps_j + eta d(eps_j)/dt  where eps_j > 0 and T_j > 0, else 0
    m_i dv_i/dt = m_i g(x_i, t) + T_i e_i - T_{i-1} e_{i-1}        (e_j: unit vector of segment j)

State: (x_i, v_i) of every node, 6 (N + 2) numbers [km, km/s], plus with damping the work
dissipated per unit total mass D, dD/dt = sum_j (T_j - EA max(eps_j, 0)) l0 d(eps_j)/dt / M
[km^2/s^2], so that the energy lost can be checked against it. Events: every node below the
surface (``impact``, terminal), the centre of mass leaving the Hill sphere (``escape``), and a
segment going slack or taut again (eps_j = 0, with damping also the tension law's switch): these
stop the Taylor step at the switch and flip the segment's switch parameters (:class:`SlackLog`),
so the non-smooth tension law is integrated exactly, are logged and let the run go on. Constants are runtime parameters appended to the
rigid model's field layout, so one compiled integrator serves every line of the same structure.
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass

import heyoka as hy
import numpy as np

from ..environment.bodies import System
from ..tether.elastic import ElasticTether, segment_tension
from .full_model import ModelStructure, ParameterLayout, _escape_event, _field, parameter_values
from .terminations import Event, heyoka_events

__all__ = [
    "ElasticStructure",
    "elastic_event_names",
    "ElasticLayout",
    "SlackLog",
    "build_elastic_equations",
    "elastic_structure",
    "elastic_parameter_values",
    "compiled_elastic_integrator",
]

#: scale of the event functions (see :data:`tetherdyn.models.full_model._ESCAPE_SCALE`): the
#: roots are unchanged, the step-size control is left to the state
_EVENT_SCALE = 1e-9


#: cooldown of the segment switches (s): a segment that only grazes slack comes back taut within
#: heyoka's automatic cooldown (measured: a whole 800 s step then ran untensioned), so the
#: switch is looked for again right after it fired
_SWITCH_COOLDOWN_S = 1e-9


@dataclass(frozen=True)
class ElasticStructure(ModelStructure):
    """The compiled structure of the bead model: the field's structure plus N and damping."""

    beads: int = 1
    damped: bool = False

    @property
    def n_nodes_line(self) -> int:
        """End masses and beads, N + 2."""
        return self.beads + 2

    @property
    def n_state(self) -> int:
        """6 (N + 2), plus 1 (the dissipated work) with damping."""
        return 6 * (self.beads + 2) + (1 if self.damped else 0)


class ElasticLayout(ParameterLayout):
    """Parameter indices: the field's (:class:`ParameterLayout`), then ``inv_mass`` (N + 2, 1/kg),
    ``mass_fraction`` (N + 2), ``rest_length`` (km), ``ea`` (kg km/s^2), ``eta`` (kg km/s), and the
    switches of each segment (N + 1 each, 0 or 1, set by the events): ``stretched`` (eps > 0) and,
    with damping, ``taut`` (eps > 0 and EA eps + eta deps/dt > 0; without damping the same as
    ``stretched``).

    Parameters
    ----------
    st : ElasticStructure
        The structure.
    """

    def __init__(self, st: ElasticStructure):
        super().__init__(st)
        k = self.size
        n = st.beads + 2

        def take(m):
            nonlocal k
            out = list(range(k, k + m))
            k += m
            return out

        self.inv_mass = take(n)
        self.mass_fraction = take(n)
        self.rest_length, self.ea, self.eta = take(3)
        self.stretched = take(n - 1)
        self.taut = take(n - 1) if st.damped else self.stretched
        self.size = k


def elastic_structure(system: System, beads: int, damped: bool) -> ElasticStructure:
    """The structure of the bead model in ``system``.

    Parameters
    ----------
    system : System
        Primary and perturber.
    beads : int
        N.
    damped : bool
        Whether the segments have internal damping (one more state).

    Returns
    -------
    ElasticStructure
        The cache key of the compiled integrator.

    Raises
    ------
    InputError
        From :func:`tetherdyn.models.full_model.structure_of` (e.g. DE421 orientation without
        the DE421 perturber).
    """
    from dataclasses import asdict

    from .full_model import structure_of

    base = structure_of(system, None)
    return ElasticStructure(**asdict(base), beads=int(beads), damped=bool(damped))


def elastic_parameter_values(
    st: ElasticStructure, system: System, line: ElasticTether, damping_n_s: float
) -> np.ndarray:
    """The parameter vector of :func:`build_elastic_equations`.

    Parameters
    ----------
    st : ElasticStructure
        The structure.
    system : System
        Primary and perturber (the field's parameters).
    line : ElasticTether
        The line (node masses from its bead chain, rest length, EA).
    damping_n_s : float
        eta (N s).

    Returns
    -------
    numpy.ndarray
        Values in :class:`ElasticLayout` order.
    """
    lay = ElasticLayout(st)
    p = np.zeros(lay.size)
    base = parameter_values(st, system, None)
    p[: len(base)] = base
    bl = line.beads(st.beads)
    p[lay.inv_mass] = 1.0 / bl.mass_kg
    p[lay.mass_fraction] = bl.mass_kg / bl.mass_kg.sum()
    p[lay.rest_length] = 1e-3 * bl.rest_length_m
    p[lay.ea] = 1e-3 * bl.ea_n
    p[lay.eta] = 1e-3 * damping_n_s
    p[lay.stretched] = 1.0  # the steady line is taut (the propagator sets them from the start)
    p[lay.taut] = 1.0
    return p


class SlackLog:
    """Callback of a segment's switch: sets the segment's switches, logs it, lets the run go on.

    The tension law is switched by runtime parameters (``stretched``, ``taut`` of
    :class:`ElasticLayout`) rather than by a max() inside the equations: a Taylor step then never
    straddles a switch (the event stops it there) and starts on the right side of it, whatever
    the rounding of eps at the root.

    Parameters
    ----------
    segment : int
        The segment (0: at m1).
    kind : str
        ``"strain"`` (eps = 0: the segment goes slack or is stretched again) or ``"law"`` (with
        damping, EA eps + eta deps/dt = 0: the tension reaches zero on a stretched segment).
    i_stretched : int
        Index of the segment's ``stretched`` switch in the parameters.
    i_taut : int
        Index of its ``taut`` switch.
    damped : bool
        Whether the segments are damped.

    Attributes
    ----------
    events : list
        (time [s], direction: -1 going slack, +1 taut again) of each switch.
    """

    def __init__(self, segment: int, kind: str, i_stretched: int, i_taut: int, damped: bool):
        self.segment = segment
        self.kind = kind
        self.i_stretched, self.i_taut, self.damped = i_stretched, i_taut, damped
        self.events: list[tuple[float, int]] = []

    def __call__(self, ta, d_sgn) -> bool:
        up = int(d_sgn) > 0
        if self.kind == "strain":
            ta.pars[self.i_stretched] = 1.0 if up else 0.0
            # stretched again: law = eta deps/dt > 0, so taut; going slack: not taut
            ta.pars[self.i_taut] = 1.0 if up else 0.0
        else:
            ta.pars[self.i_taut] = 1.0 if (up and ta.pars[self.i_stretched] > 0.5) else 0.0
        self.events.append((float(ta.time), 1 if up else -1))
        return True


def _segment_terms(st: ElasticStructure, lay: ElasticLayout, X, Vv):
    """(d, length, strain, strain rate, law, tension) of each segment (heyoka expressions)."""
    par = hy.par
    out = []
    for j in range(st.beads + 1):
        d = [X[j + 1][k] - X[j][k] for k in range(3)]
        dv = [Vv[j + 1][k] - Vv[j][k] for k in range(3)] if st.damped else None
        l, eps, rate, law = segment_tension(
            d, dv, par[lay.rest_length], par[lay.ea], par[lay.eta], hy.sqrt
        )
        out.append((d, l, eps, rate, law, par[lay.taut[j]] * law))
    return out


def build_elastic_equations(st: ElasticStructure):
    """Variables, equations of motion and events of the bead model (module docstring).

    Parameters
    ----------
    st : ElasticStructure
        The structure.

    Returns
    -------
    variables : list
        x_i, y_i, z_i, vx_i, vy_i, vz_i of each node (km, km/s) [, D (km^2/s^2)].
    system : list
        (variable, right-hand side) pairs.
    events : list
        :class:`tetherdyn.models.terminations.Event` rows: N + 2 ``impact``, one ``escape``,
        then the segment switches (``slack``, each with its :class:`SlackLog`).
    """
    lay = ElasticLayout(st)
    par = hy.par
    n = st.beads + 2
    names = [f"{c}{i}" for i in range(n) for c in ("x", "y", "z", "vx", "vy", "vz")]
    if st.damped:
        names.append("dissipated")
    V = hy.make_vars(*names)
    X = [V[6 * i : 6 * i + 3] for i in range(n)]
    Vv = [V[6 * i + 3 : 6 * i + 6] for i in range(n)]
    field = _field(st, lay)
    acc = [list(field(*X[i])) for i in range(n)]
    seg = _segment_terms(st, lay, X, Vv)
    inv_m = [par[k] for k in lay.inv_mass]
    power = []
    for j, (d, l, eps, epsdot, _law, T) in enumerate(seg):
        Tl = T / l
        for k in range(3):
            f = Tl * d[k]
            acc[j][k] = acc[j][k] + f * inv_m[j]
            acc[j + 1][k] = acc[j + 1][k] - f * inv_m[j + 1]
        if st.damped:
            # (T - EA max(eps, 0)) l0 deps/dt: the damping's work, and the elastic energy a
            # stretched segment with zero tension gives up
            elastic = par[lay.ea] * par[lay.stretched[j]] * eps
            power.append((T - elastic) * par[lay.rest_length] * epsdot)
    rhs = []
    for i in range(n):
        rhs += list(Vv[i]) + acc[i]
    if st.damped:
        # per unit total mass: the node masses' inverse sum is M^-1 = f_0 / m_0 (any node)
        inv_M = par[lay.mass_fraction[0]] * inv_m[0]
        rhs.append(hy.sum(power) * inv_M)
    R = par[lay.radius]
    events = [
        Event("impact", _EVENT_SCALE * (X[i][0] ** 2 + X[i][1] ** 2 + X[i][2] ** 2 - R * R))
        for i in range(n)
    ]
    fr = [par[k] for k in lay.mass_fraction]
    com = [hy.sum([fr[i] * X[i][k] for i in range(n)]) for k in range(3)]
    events.append(_escape_event(com[0] ** 2 + com[1] ** 2 + com[2] ** 2, lay))
    for j, (_, _, eps, _, law, _) in enumerate(seg):
        flags = (lay.stretched[j], lay.taut[j], st.damped)
        events.append(
            Event(
                "slack",
                _EVENT_SCALE * eps,
                direction="any",
                callback=SlackLog(j, "strain", *flags),
                cooldown_s=_SWITCH_COOLDOWN_S,
            )
        )
        if st.damped:
            events.append(
                Event(
                    "slack",
                    _EVENT_SCALE * law / par[lay.ea],
                    direction="any",
                    callback=SlackLog(j, "law", *flags),
                    cooldown_s=_SWITCH_COOLDOWN_S,
                )
            )
    return V, list(zip(V, rhs)), events


@functools.lru_cache(maxsize=16)
def _elastic_table(st: ElasticStructure) -> tuple[str, ...]:
    return tuple(ev.name for ev in build_elastic_equations(st)[2])


def elastic_event_names(st: ElasticStructure) -> list[str]:
    """Termination name of each event of :func:`build_elastic_equations`, in heyoka's order.

    Parameters
    ----------
    st : ElasticStructure
        The structure.

    Returns
    -------
    list[str]
        ``"impact"``, ``"escape"`` or ``"slack"`` (slack events never stop a run).
    """
    return list(_elastic_table(st))


@functools.lru_cache(maxsize=8)
def _template(st: ElasticStructure, tol: float):
    _, sys_, ev = build_elastic_equations(st)
    return hy.taylor_adaptive(
        sys_, [0.0] * st.n_state, tol=tol, compact_mode=True, t_events=heyoka_events(ev)
    )


def compiled_elastic_integrator(st: ElasticStructure, tol: float):
    """A fresh heyoka integrator of the bead model (compiled once per structure and tolerance).

    Compact mode always: the right-hand side grows with N, and compact mode compiles in seconds
    where the default mode takes minutes (docs/decisions.md, "The elastic tether").

    Parameters
    ----------
    st : ElasticStructure
        The structure.
    tol : float
        heyoka's tolerance (-).

    Returns
    -------
    heyoka.taylor_adaptive
        An independent deep copy (its slack logs empty), state and parameters to be set.
    """
    return copy.deepcopy(_template(st, float(tol)))
