"""Low lunar orbits in the real Moon: the frozen inclinations near 27, 50, 76, 86 deg.

Run:  python benchmarks/real_moon_frozen_llo.py [--days 90] [--degree 20] [--alt-km 100]

Published fact (Ely 2005, J. Astronaut. Sci. 53; Folta & Quinn 2006, AIAA 2006-6749; Ramanan &
Adimurthy 2005): low lunar orbits keep their mean eccentricity and argument of periapsis nearly
constant for months near i = 27, 50, 76 and 86 deg, and at other inclinations (e.g. 40 deg) the
eccentricity grows until the orbit hits the surface within weeks to months. Here: point mass in
LP165P (degree x degree, IAU Moon) + DE421 Earth and Sun, full model, start e = 0.01,
argp = 90 deg, a = R + alt; prints per inclination the range of the one-orbit mean e and argp
and the lifetime.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time

import numpy as np

from tetherdyn.bodies import System, moon
from tetherdyn.ephemeris import EphemerisPerturber
from tetherdyn.gravity_field import lp165p
from tetherdyn.propagator import FullPropagator, initial_state

DAY = 86400.0


def run(i_deg: float, days: float, degree: int, alt_km: float, rtol: float = 1e-10):
    epoch = "2030-01-01T00:00:00"
    pr = dataclasses.replace(
        moon(), harmonics=lp165p(degree, degree), orientation="iau", orientation_epoch=epoch
    )
    system = System(pr, EphemerisPerturber(epoch=epoch, bodies=("earth", "sun")))
    a = pr.radius_km + alt_km
    s0 = initial_state(system, a, 0.01, math.radians(i_deg), 0.0, math.radians(90.0), 0.0)
    period = 2 * math.pi * math.sqrt(a**3 / pr.mu_km3_s2)
    k = 16  # samples per orbit: the one-orbit mean is the mean of 16 equally spaced samples
    t = np.arange(0.0, days * DAY, period / k)
    tr = FullPropagator(system, None, rtol=rtol).propagate(s0, t)
    el = tr.elements()
    n = (len(tr.t_s) // k) * k
    e = el["e"][:n].reshape(-1, k).mean(axis=1)
    # mean argp from the mean eccentricity vector in the orbit plane
    ev = np.stack([el["e"][:n] * np.cos(el["argp"][:n]), el["e"][:n] * np.sin(el["argp"][:n])], -1)
    ev = ev.reshape(-1, k, 2).mean(axis=1)
    w = np.degrees(np.unwrap(np.arctan2(ev[:, 1], ev[:, 0])))
    life = tr.t_event_s / DAY if tr.termination == "impact" else float("nan")
    return e, w, life, tr


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--days", type=float, default=90.0)
    ap.add_argument("--degree", type=int, default=20)
    ap.add_argument("--alt-km", type=float, default=100.0)
    ap.add_argument(
        "--inclinations", type=float, nargs="+", default=[27.0, 40.0, 50.0, 60.0, 76.0, 86.0]
    )
    a = ap.parse_args(argv)
    print(
        f"point mass, LP165P {a.degree}x{a.degree} (IAU Moon) + DE421 Earth, Sun; alt {a.alt_km} km, "
        f"e0 = 0.01, argp0 = 90 deg, {a.days} days from 2030-01-01 TDB"
    )
    print(" i [deg]  mean e min..max    mean argp min..max [deg]  lifetime [d]  wall [s]")
    for i in a.inclinations:
        w0 = time.perf_counter()
        e, w, life, _ = run(i, a.days, a.degree, a.alt_km)
        print(
            f"  {i:5.1f}  {e.min():.4f}..{e.max():.4f}   {w.min():8.1f}..{w.max():8.1f}       "
            f"{life:8.1f}   {time.perf_counter() - w0:7.1f}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
