"""What GRGM1200A's body frame costs: DE430's principal axes against DE421's (and the IAU Moon).

Run:  python benchmarks/grail_frames.py [--degree 50] [--days 1] [--epoch 2030-01-01T00:00:00]

GRGM1200A's coefficients belong to DE430's principal-axis (PA) frame. tetherdyn has DE421's
librations (the ``de421`` package); ``orientation = "de430"`` turns DE421's PA frame by the
constant rotation PA421 -> ME421 <- PA430 of Williams et al. 2013 (0.195 arcsec, 1.6 m on the
surface). This script propagates a point mass on a 100 km orbit (i = 60 deg, e = 0.001) in
GRGM1200A degree x degree with the DE421 Earth and Sun, three times: orientation "de430" (the
field's own frame), "de421" (the field evaluated in DE421's PA frame) and "iau", and prints the
largest position difference of each against "de430" over the run. Full model, heyoka Taylor
integrator at rtol 1e-13 (the exact reference).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time

import numpy as np

from tetherdyn.core.state import initial_state
from tetherdyn.environment.bodies import System, moon
from tetherdyn.environment.ephemeris import EphemerisPerturber
from tetherdyn.environment.gravity_field import grgm1200a
from tetherdyn.models.full_propagator import FullPropagator

DAY = 86400.0


def run(orientation: str, degree: int, days: float, epoch: str, rtol: float = 1e-13):
    pr = dataclasses.replace(
        moon(),
        mu_km3_s2=grgm1200a(degree).mu_km3_s2,
        harmonics=grgm1200a(degree),
        orientation=orientation,
        orientation_epoch=epoch,
    )
    system = System(pr, EphemerisPerturber(epoch=epoch, bodies=("earth", "sun")))
    s0 = initial_state(system, pr.radius_km + 100.0, 0.001, math.radians(60.0), 0.3, 1.0, 0.0)
    t = np.linspace(0.0, days * DAY, int(days * 96) + 1)
    return FullPropagator(system, None, rtol=rtol).propagate(s0, t)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--degree", type=int, default=50)
    ap.add_argument("--days", type=float, default=1.0)
    ap.add_argument("--epoch", default="2030-01-01T00:00:00")
    a = ap.parse_args(argv)
    w0 = time.perf_counter()
    ref = run("de430", a.degree, a.days, a.epoch)
    print(
        f"GRGM1200A {a.degree}x{a.degree}, DE421 Earth + Sun, point mass, 100 km, i = 60 deg, "
        f"{a.days:g} day(s) from {a.epoch} TDB (rtol 1e-13)"
    )
    for other in ("de421", "iau"):
        tr = run(other, a.degree, a.days, a.epoch)
        dr = 1e3 * np.linalg.norm(tr.r_km - ref.r_km, axis=1)
        print(
            f"  orientation {other:6s} vs de430: largest |dr| = {dr.max():9.3f} m "
            f"(at the end {dr[-1]:9.3f} m)"
        )
    print(f"wall {time.perf_counter() - w0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
