#!/usr/bin/env python3
"""Does the time between kept scans predict the step? (docs/algorithms.md, "A
time-based speed prior is not built").

usage: python3 docs/scripts/speed_prior.py ../shared/data/carmen/aces-corrected.log.gz

Reads the FLASER lines of a CARMEN log (reference pose and ipc timestamp), and for
the tuning pairs (blocks of 25 pairs by the current scan's index, even blocks)
compares two predictions of the reference step's length: the median speed of the
last 9 steps that moved at least 0.1 m times the time step, and the median of
those steps' lengths (the Mapper's cruise guess).
"""
import gzip
import math
import statistics
import sys


def main(path):
    rows = []
    with gzip.open(path, "rt") as f:
        for line in f:
            if not line.startswith("FLASER"):
                continue
            v = line.split()
            n = int(v[1])
            x, y = float(v[2 + n]), float(v[3 + n])
            rows.append((float(v[-3]), x, y))
    steps = [(b[0] - a[0], math.hypot(b[1] - a[1], b[2] - a[2])) for a, b in zip(rows, rows[1:])]
    dts = [s[0] for s in steps]
    ds = [s[1] for s in steps]
    q = lambda v, p: sorted(v)[int(len(v) * p)]
    print(f"time step at 5/50/95 %: {q(dts, .05):.2f} {q(dts, .5):.2f} {q(dts, .95):.2f} s")
    if len(set(dts)) > 1:
        print(f"correlation of time step and step length: {statistics.correlation(dts, ds):.3f}")
    hit_speed = hit_step = count = 0
    err_speed, err_step = [], []
    for i in range(10, len(steps)):
        if ((i + 1) // 25) % 2:
            continue
        recent = steps[i - 9:i]
        speeds = sorted(d / t for t, d in recent if t > 0 and d > 0.1)
        lengths = sorted(d for _, d in recent if d > 0.1)
        if not speeds:
            continue
        by_time = speeds[len(speeds) // 2] * steps[i][0]
        by_step = lengths[len(lengths) // 2]
        count += 1
        hit_speed += abs(by_time - ds[i]) < 0.1
        hit_step += abs(by_step - ds[i]) < 0.1
        err_speed.append(abs(by_time - ds[i]))
        err_step.append(abs(by_step - ds[i]))
    print(f"tuning pairs {count}: within 0.1 m, speed x time step {100 * hit_speed / count:.1f} %, "
          f"median step {100 * hit_step / count:.1f} %")
    print(f"error at 50/75 %: speed x time step {q(err_speed, .5):.2f} {q(err_speed, .75):.2f} m, "
          f"median step {q(err_step, .5):.2f} {q(err_step, .75):.2f} m")


if __name__ == "__main__":
    main(sys.argv[1])
