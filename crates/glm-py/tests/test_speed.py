"""A 1000-scan extract_batch is at least 1.5x faster than a Python loop over extract.

The batch's gain is parallelism (both cores, GIL released), so the test first checks
that this machine can run two CPU-bound processes side by side; on a machine whose
cores are busy with other work it skips, saying so, rather than measure the load.
"""

import multiprocessing as mp
import os
import time

import numpy as np
import pytest

import glm_lines as g


def _spin(n):
    x = 0
    for i in range(n):
        x += i * i
    return x


def _two_core_ratio(n=3_000_000):
    """Wall time of two CPU-bound processes run together over one run alone."""
    ctx = mp.get_context("fork")
    with ctx.Pool(2) as pool:
        pool.map(_spin, [1000, 1000])  # warm the workers up
        t = time.perf_counter()
        pool.map(_spin, [n])
        one = time.perf_counter() - t
        t = time.perf_counter()
        pool.map(_spin, [n, n])
        two = time.perf_counter() - t
    return two / one


def best_of(k, f):
    best = float("inf")
    for _ in range(k):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def test_batch_of_1000_is_1_5x_faster_than_a_loop(sim):
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if (cpus or 1) < 2:
        pytest.skip("one CPU: no parallel speed-up to measure")
    ratio = _two_core_ratio()
    if ratio > 1.3:
        pytest.skip(f"machine busy: two CPU-bound processes take {ratio:.2f}x one, "
                    "so a parallel speed-up cannot be measured now")
    rows = np.array([s.ranges for s in sim.scans])
    rows = np.concatenate([rows] * (1000 // len(rows) + 1))[:1000]
    s0 = sim.scans[0]
    args = (s0.angle_min, s0.angle_increment, 0.0, s0.range_max)

    def loop():
        return [g.extract(r, *args, scan_index=i) for i, r in enumerate(rows)]

    def batch():
        return g.extract_batch(rows, *args)

    t_loop = best_of(3, loop)
    t_batch = best_of(3, batch)
    speedup = t_loop / t_batch
    print(f"1000 scans (wsac-ge): loop {t_loop:.3f} s, batch {t_batch:.3f} s, "
          f"speed-up {speedup:.2f}x (two-process ratio {ratio:.2f})")
    assert speedup >= 1.5, f"batch {t_batch:.3f} s vs loop {t_loop:.3f} s: {speedup:.2f}x"


def test_batch_releases_the_gil(sim):
    """Python threads keep running while extract_batch works."""
    import threading

    rows = np.array([s.ranges for s in sim.scans])
    s0 = sim.scans[0]
    done = threading.Event()
    ticks = []

    def work():
        g.extract_batch(rows, s0.angle_min, s0.angle_increment, 0.0, s0.range_max)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    assert len(ticks) >= 5, f"the main thread ran only {len(ticks)} times during the batch"
