"""``tetherdyn presets [--json]``: the built-in bodies and their constants, with sources."""

from __future__ import annotations

import json
import re


def register(sub) -> None:
    """Add ``tetherdyn presets`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "presets",
        help="list the primary and perturber presets and their constants",
        description="Constants of every preset (mu [km^3/s^2], radius and distance [km], zonal J_n), "
        "the whole fields of the Moon, and where they come from.",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _first_line(fn) -> str:
    """The preset's source: its docstring's summary and its References section, one line."""
    import inspect

    doc = inspect.cleandoc(fn.__doc__ or "")
    summary = doc.split("\n\n", 1)[0]
    refs = re.search(r"^References\n-+\n(.*?)(?:\n\n[A-Z][a-z]+\n-+\n|\Z)", doc, re.S | re.M)
    parts = [summary] + ([refs.group(1)] if refs else [])
    return " ".join(" ".join(parts).split())


def run(args) -> int:
    """Run ``tetherdyn presets`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn presets`` (``tetherdyn presets --help``; units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).
    """
    from ..environment.bodies import DEFAULT_PERTURBER, PERTURBER_PRESETS, PRIMARY_PRESETS

    prim = {}
    for name, fn in PRIMARY_PRESETS.items():
        p = fn()
        prim[name] = {
            "mu_km3_s2": p.mu_km3_s2,
            "radius_km": p.radius_km,
            "zonal": list(p.zonal),
            "default_perturber": DEFAULT_PERTURBER.get(name, "none"),
            "source": _first_line(fn),
        }
    pert = {}
    for name, fn in PERTURBER_PRESETS.items():
        q = fn()
        pert[name] = {
            "mu_km3_s2": q.mu_km3_s2,
            "distance_km": q.distance_km,
            "normal": list(q.normal),
            "source": _first_line(fn),
        }
    from ..environment.gravity_field import FIELDS

    fields = {
        name: {"max_degree": top, "frame": frame, "source": source}
        for name, (top, frame, source) in FIELDS.items()
    }
    if args.json:
        print(json.dumps({"primaries": prim, "perturbers": pert, "moon_fields": fields}))
        return 0
    print("primaries (mu [km^3/s^2], R [km], J2..Jn):")
    for name, d in prim.items():
        js = ", ".join(f"J{k + 2} = {j:.7g}" for k, j in enumerate(d["zonal"]))
        print(
            f"  {name:10s} mu = {d['mu_km3_s2']:.10g}, R = {d['radius_km']:g}, {js}; "
            f"perturber: {d['default_perturber']}"
        )
        print(f"  {'':10s} source: {d['source']}")
    print("perturbers (mu [km^3/s^2], circular orbit radius [km]; 'none' turns the perturber off):")
    for name, d in pert.items():
        print(f"  {name:17s} mu = {d['mu_km3_s2']:.10g}, distance = {d['distance_km']:g}")
        print(f"  {'':17s} source: {d['source']}")
    print('the Earth can also come from JPL DE421: [perturber] ephemeris = "de421" (full model)')
    print(
        "whole fields of the Moon ([primary] field = NAME, degree = N, order = M; full model; "
        'or field_file = "path_sha.tab" for any PDS SHADR table):'
    )
    for name, d in fields.items():
        print(f"  {name:10s} degree and order up to {d['max_degree']}, frame: {d['frame']}")
        print(f"  {'':10s} source: {d['source']}")
    return 0
