"""``tetherdyn tether modes``: the linear modes of the spinning elastic line.

    tetherdyn tether modes --length-km L --mass1-kg M1 --mass2-kg M2 --spin-period-s P
        (--material NAME | --young-modulus-gpa E --density-kg-m3 RHO) --diameter-mm D
        [--beads N] [--a-km A [--preset P]] [--json]

In the frame rotating with the spin, gravity-free (the tide shifts the frequencies by
O(n^2 / Omega^2), :mod:`tetherdyn.tether.modes`): the continuum's first modes (Chebyshev
collocation), or with ``--beads`` every mode of the bead chain the elastic model integrates.
With ``--a-km`` the flexible modes within 10 % of n, 2n or 2 (Omega - n) are reported.
"""

from __future__ import annotations

import json
import math

from ..core.errors import InputError


def register(sub) -> None:
    """Add ``tetherdyn tether`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    from ..tether.materials import MATERIALS

    p = sub.add_parser(
        "tether",
        help="the elastic line: its linear modes",
        description="The elastic tether: linear modes of the spinning line.",
    )
    ts = p.add_subparsers(dest="tether_command", metavar="ACTION")
    m = ts.add_parser(
        "modes",
        help="linear modes of the spinning line in the spin frame (gravity-free)",
        description="Linear modes of the steady spinning line in the frame rotating with the "
        "spin, gravity-free (the tidal terms are O(n^2/Omega^2)): out of the spin plane, in "
        "the plane (lateral) and axial; the continuum by default, the bead chain with --beads.",
    )
    m.add_argument("--length-km", type=float, required=True, help="cut (unstretched) length [km]")
    m.add_argument("--mass1-kg", type=float, required=True, help="end mass m1 [kg]")
    m.add_argument("--mass2-kg", type=float, required=True, help="end mass m2 [kg]")
    m.add_argument("--spin-period-s", type=float, required=True, help="spin period [s]")
    g = m.add_mutually_exclusive_group(required=True)
    g.add_argument("--material", help=f"material: {', '.join(MATERIALS)}")
    g.add_argument("--young-modulus-gpa", type=float, help="Young's modulus E [GPa]")
    m.add_argument(
        "--density-kg-m3", type=float, help="density [kg/m^3] (with --young-modulus-gpa)"
    )
    m.add_argument("--diameter-mm", type=float, required=True, help="cable diameter [mm]")
    m.add_argument(
        "--beads", type=int, help="the modes of the bead chain of N beads (default: the continuum)"
    )
    m.add_argument("--a-km", type=float, help="orbit semi-major axis [km]: report resonances")
    m.add_argument("--preset", default="moon", help="primary of the orbit (default moon)")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.set_defaults(func=run_modes)
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])


def modes_result(args) -> dict:
    """The JSON object of ``tether modes`` (keys exactly as documented).

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn tether modes``.

    Returns
    -------
    dict
        ``spin_rate_rad_s``, ``cable_mass_kg``, ``stretched_length_km``, ``max_tension_n``,
        ``max_strain``, ``out_of_plane_rad_s``, ``in_plane_rad_s``, ``axial_rad_s`` and
        ``resonances`` (a list, or None without ``--a-km``).

    Raises
    ------
    InputError
        A bad line (unknown material, non-positive size or mass, a strain past breaking: the
        message says by how much), or an orbit below the surface.
    """
    from ..environment.bodies import primary_preset
    from ..tether.elastic import ElasticTether, cable_from
    from ..tether.modes import bead_modes, continuum_modes, resonances

    if args.material is not None:
        if args.density_kg_m3 is not None:
            raise InputError("--density-kg-m3 goes with --young-modulus-gpa, not --material")
    elif args.density_kg_m3 is None:
        raise InputError("--young-modulus-gpa needs --density-kg-m3")
    # the one rule of what gives a line, the table of physical limits with it
    cable = cable_from(args.material, args.young_modulus_gpa, args.density_kg_m3, args.diameter_mm)
    assert cable is not None  # --diameter-mm is required
    for name in ("length_km", "mass1_kg", "mass2_kg"):
        if not getattr(args, name) > 0:
            raise InputError(
                f"--{name.replace('_', '-')} must be positive, got {getattr(args, name):g}"
            )
    line = ElasticTether(
        args.length_km,
        args.mass1_kg,
        args.mass2_kg,
        2 * math.pi / args.spin_period_s,
        cable,
    )
    st = line.steady()  # refuses a strain past breaking, saying by how much
    if args.beads is not None:
        modes = bead_modes(line, args.beads)
        max_tension = float(line.beads(args.beads).tension_n.max())
    else:
        modes = continuum_modes(line)
        max_tension = st.max_tension_n
    hits = None
    if args.a_km is not None:
        pr = primary_preset(args.preset)
        if not args.a_km > pr.radius_km:
            raise InputError(f"--a-km must exceed the radius of {pr.name} ({pr.radius_km} km)")
        hits = resonances(modes, math.sqrt(pr.mu_km3_s2 / args.a_km**3))
    return {
        "spin_rate_rad_s": line.spin_rate_rad_s,
        "cable_mass_kg": line.cable_mass_kg,
        "stretched_length_km": st.stretched_length_m * 1e-3,
        "max_tension_n": max_tension,
        "max_strain": max_tension / line.cable.axial_stiffness_n,
        "out_of_plane_rad_s": modes.out_of_plane_rad_s.tolist(),
        "in_plane_rad_s": modes.in_plane_rad_s.tolist(),
        "axial_rad_s": modes.axial_rad_s.tolist(),
        "resonances": hits,
    }


def run_modes(args) -> int:
    """Run ``tetherdyn tether modes``.

    Parameters
    ----------
    args : argparse.Namespace
        Its options.

    Returns
    -------
    int
        Exit code (0).
    """
    out = modes_result(args)
    if args.json:
        print(json.dumps(out))
        return 0
    W = out["spin_rate_rad_s"]
    what = f"{args.beads}-bead chain" if args.beads is not None else "continuum"
    print(
        f"spinning line ({what}): cut {args.length_km:g} km -> stretched "
        f"{out['stretched_length_km']:.6g} km, cable {out['cable_mass_kg']:.4g} kg, "
        f"max tension {out['max_tension_n']:.4g} N (strain {100 * out['max_strain']:.3g} %), "
        f"Omega = {W:.6g} rad/s"
    )
    tide = "O((n/Omega)^2)"
    if args.a_km is not None:
        from ..environment.bodies import primary_preset

        pr = primary_preset(args.preset)
        tide += f" = {pr.mu_km3_s2 / args.a_km**3 / W**2:.2g} at a = {args.a_km:g} km"
    print(f"modes in the spin frame, gravity-free (the tide's terms, {tide}, left out):")
    print("  rad/s (and / Omega)")
    rows = [
        ("out of plane", out["out_of_plane_rad_s"], "element 0: the rigid tilt"),
        ("in plane", out["in_plane_rad_s"], "lateral"),
        ("axial", out["axial_rad_s"], "along the line"),
    ]
    for name, ws, note in rows:
        shown = ws[:6]
        more = f" ... ({len(ws)} in all)" if len(ws) > 6 else ""
        cells = ", ".join(f"{w:.5g} ({w / W:.3f})" for w in shown)
        print(f"  {name:<13} {cells}{more}   [{note}]")
    hits = out["resonances"]
    if hits is None:
        print("  resonances: not checked (give --a-km for the orbit)")
    elif not hits:
        print(f"  resonances: none within 10 % of n, 2n or 2(Omega - n) at a = {args.a_km:g} km")
    else:
        for h in hits:
            print(
                f"  warning: the {h['family'].replace('_', '-')} mode {h['index']} at "
                f"{h['mode_rad_s']:.5g} rad/s is within {100 * abs(h['ratio'] - 1):.2g} % of the "
                f"tidal forcing {h['forcing']} = {h['forcing_rad_s']:.5g} rad/s: the tide will "
                "pump it (change the spin, the end masses or the line)"
            )
    return 0


def add_cable_options(p) -> None:
    """Add the line's options (``--material`` or ``--young-modulus-gpa`` + ``--density-kg-m3``,
    and ``--diameter-mm``) to a frozen-design parser: with them the tools fly the stretched line.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The parser.
    """
    from ..tether.materials import MATERIALS

    p.add_argument(
        "--material",
        help=f"an elastic line ({', '.join(MATERIALS)}): --length-km is then the cut length, the "
        "design flies the line stretched at the spin rate and reports the length to cut",
    )
    p.add_argument("--young-modulus-gpa", type=float, help="or the line's Young's modulus [GPa]")
    p.add_argument("--density-kg-m3", type=float, help="and its density [kg/m^3]")
    p.add_argument("--diameter-mm", type=float, help="the line's diameter [mm] (with a material)")


def cable_of(args):
    """The cable of :func:`add_cable_options`' options, or None when none is given.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    Cable | None
        The cable (:func:`tetherdyn.tether.elastic.cable_from`).
    """
    from ..tether.elastic import cable_from

    return cable_from(args.material, args.young_modulus_gpa, args.density_kg_m3, args.diameter_mm)
