"""Low lunar orbits in GRAIL's field against LP165P: frozen points, e and omega excursions, lifetime.

Run:  python benchmarks/grail_llo.py [--degrees 50,100] [--full-days 365,60]
      [--rtol 1e-10] [--cases 11,27,28,50,76,86] [--fields lp165p,grgm1200a]

Part 1 (averaged, seconds): the triply averaged frozen points (mean e @ omega, 100 km) of
:func:`tetherdyn.frozen.real.llo.frozen_llo` with the zonals of LP165P and of GRGM1200A at each
degree. Part 2 (full field, the cost of the study): a point mass in the whole field degree x
degree (IAU Moon for both fields, DE421 Earth and Sun, from 2030-01-01 TDB, DOP853 on the
compiled right-hand side at ``--rtol``), started on the averaged frozen point of its own field
and degree (families 27, 50, 76, 86 deg) or on the analogue of a subsatellite's orbit (11 deg:
PFS-2, 89 x 122 km; 28 deg: PFS-1, 102 x 141 km; omega 90 deg, our epoch, not theirs), run for
the ``--full-days`` of its degree or until impact. Printed per case: lifetime, the range of the
one-orbit mean e and of omega (unwrapped, where the mean e > 0.003: centre +- half range), and the
wall time.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

from tetherdyn.frozen.real.llo import frozen_llo, llo_full_model

FIELDS = ("lp165p", "grgm1200a")
#: PFS analogues: (i [deg], perilune and apolune altitudes [km])
PFS = {11: ("PFS-2", 89.0, 122.0), 28: ("PFS-1", 102.0, 141.0)}


def start_of(i_deg: int, field: str, degree: int) -> tuple[float, float, float, str]:
    """(altitude of a [km], e, omega [deg], label) of the start."""
    if i_deg in PFS:
        name, hp, ha = PFS[i_deg]
        a = 1738.0 + 0.5 * (hp + ha)
        return a - 1738.0, (ha - hp) / (2 * a), 90.0, f"{name} analogue"
    fr = frozen_llo(i_deg, degree=degree, field=field)
    if not fr:
        return 100.0, 0.001, 90.0, "circular (no frozen point)"
    return 100.0, fr[0].e, fr[0].argp_deg, f"frozen {fr[0].e:.4f}@{fr[0].argp_deg:.0f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--degrees", default="50,100")
    ap.add_argument("--full-days", default="365,60", help="full-field run length per degree")
    ap.add_argument("--rtol", type=float, default=1e-10)
    ap.add_argument("--cases", default="11,27,28,50,76,86")
    ap.add_argument("--fields", default=",".join(FIELDS), help="full-field runs of these fields")
    ap.add_argument("--skip-full", action="store_true")
    a = ap.parse_args(argv)
    fields = [f for f in a.fields.split(",") if f]
    degrees = [int(v) for v in a.degrees.split(",")]
    days = [float(v) for v in a.full_days.split(",")]
    cases = [int(v) for v in a.cases.split(",")]
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs (shared machine)")
    print("part 1: triply averaged frozen points, 100 km, mean e @ omega [deg]")
    print("| i [deg] | " + " | ".join(f"{f} {N}" for N in degrees for f in FIELDS) + " |")
    print("| --- |" + " --- |" * (2 * len(degrees)))
    for i in (11, 27, 28, 50, 76, 86):
        cells = []
        for N in degrees:
            for f in FIELDS:
                fr = frozen_llo(i, degree=N, field=f)
                cells.append(", ".join(f"{x.e:.4f}@{x.argp_deg:.0f}" for x in fr) or "none")
        print(f"| {i} | " + " | ".join(cells) + " |", flush=True)
    if a.skip_full:
        return 0
    print(f"part 2: full field, point mass, DOP853 rtol {a.rtol:g}")
    print(
        "| i [deg] | field | degree | start | lifetime [d] | mean e min..max "
        "| mean omega [deg] (centre +- half range) | wall [s] |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for N, D in zip(degrees, days):
        for i in cases:
            for f in fields:
                alt, e0, w0, label = start_of(i, f, N)
                w_0 = time.perf_counter()
                res = llo_full_model(
                    float(i), e0, w0, D, degree=N, alt_km=alt, rtol=a.rtol, field=f
                )
                wall = time.perf_counter() - w_0
                life = (
                    f"**{res['lifetime_d']:.1f}**"
                    if math.isfinite(res["lifetime_d"])
                    else f"> {D:g}"
                )
                e = res["e"]
                big = e > 0.003
                w = res["argp_deg"][big]  # unwrapped
                ws = (
                    f"{np.mean(w) % 360.0:.0f} +- {0.5 * (w.max() - w.min()):.0f}"
                    if len(w)
                    else "(e ~ 0)"
                )
                print(
                    f"| {i} | {f} | {N} | {label} | {life} | {e.min():.4f}..{e.max():.4f} | "
                    f"{ws} | {wall:.0f} |",
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
