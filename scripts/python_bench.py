"""Time per rotation of dual_euler against SciPy and numpy on the same 1e6 random rotations, in one
run (medians of 5 repetitions, ours and the reference alternated): single-threaded, then
dual_euler with workers=-1 (all cores) against SciPy and against itself on one thread (medians
of 9, each timed call after an untimed one), and numpy streaming the same bytes on one and on two
threads.

    .venv/bin/python scripts/python_bench.py 1000000
"""
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor

# One BLAS thread (numpy's stream below is a matrix product; OpenBLAS would thread it), as
# `OMP_NUM_THREADS=1` on the command line does; set before numpy loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from scipy.spatial.transform import Rotation

import dual_euler


def warm_up(*fs, calls=3, seconds=1.0):
    """Runs each of `fs` (in turn) at least `calls` times and for at least `seconds` in all, as
    criterion warms up for a time: after a long one-thread stretch (a SciPy call takes seconds)
    this VM's second vCPU took 10 to 20 two-thread calls of 10 ms to come back to full speed
    (euler_angles with workers=-1: 13.6 to 15.4 ns per rotation, then 10.2 to 12.8), more than
    three calls."""
    t0 = time.perf_counter()
    done = 0
    while done < calls or time.perf_counter() - t0 < seconds:
        for f in fs:
            f()
        done += 1


def median_time(f, repeat=5):
    warm_up(f)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def switched_times(ours, ref, repeat=9):
    """Medians of `ours` and `ref` alternated, each timed call after an untimed one of its own:
    for calls that differ in thread count. On this VM a vCPU idle for more than its halt-poll
    window (200 us) takes milliseconds to wake, so the first two-thread call after a one-thread
    call measures the wake (euler_angles' native call: 10 ns per rotation back to back, 15 to
    18 ns in most calls that follow a one-thread call); alternating still spreads a slow spell
    over both sides."""
    warm_up(ours, ref)
    t_ours, t_ref = [], []
    for _ in range(repeat):
        for f, times in ((ours, t_ours), (ref, t_ref)):
            f()
            t0 = time.perf_counter()
            f()
            times.append(time.perf_counter() - t0)
    return float(np.median(t_ours)), float(np.median(t_ref))


def paired_times(ours, ref, repeat=5):
    """Medians of `ours` and `ref` timed alternately (warm-ups too): on this shared machine a
    slow spell then falls on both sides of a ratio, not on one."""
    warm_up(ours, ref)
    t_ours, t_ref = [], []
    for _ in range(repeat):
        for f, times in ((ours, t_ours), (ref, t_ref)):
            t0 = time.perf_counter()
            f()
            times.append(time.perf_counter() - t0)
    return float(np.median(t_ours)), float(np.median(t_ref))


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    r = Rotation.random(n, random_state=1)
    m = r.as_matrix()
    axes = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])  # n2 _|_ n1, n3 for SciPy
    def numpy_zxz():
        # The whole ZXZ formula as three numpy passes (no lock handling, no check).
        return (np.arctan2(m[:, 0, 2], -m[:, 1, 2]), np.arccos(m[:, 2, 2]),
                np.arctan2(m[:, 2, 0], m[:, 2, 1]))

    rows = [
        ("euler_angles ZXZ", lambda: dual_euler.euler_angles(m, "ZXZ"),
         "numpy three passes ZXZ", numpy_zxz),
        ("euler_angles ZXZ", lambda: dual_euler.euler_angles(m, "ZXZ"),
         "m.copy()", lambda: m.copy()),
        ("euler_angles(Rotation) ZXZ", lambda: dual_euler.euler_angles(r, "ZXZ"),
         "Rotation.as_euler ZXZ", lambda: r.as_euler("ZXZ")),
        ("euler_angles ZXZ", lambda: dual_euler.euler_angles(m, "ZXZ"),
         "from_matrix(...).as_euler ZXZ", lambda: Rotation.from_matrix(m).as_euler("ZXZ")),
        ("euler_angles xyz", lambda: dual_euler.euler_angles(m, "xyz"),
         "from_matrix(...).as_euler xyz", lambda: Rotation.from_matrix(m).as_euler("xyz")),
        ("davenport_angles (both sets)", lambda: dual_euler.davenport_angles(m, axes),
         "from_matrix(...).as_davenport (one set)",
         lambda: Rotation.from_matrix(m).as_davenport(axes, "intrinsic")),
    ]
    # All cores against SciPy, and against one core in the same call (the ratio is the speed-up
    # of workers=-1), by `switched_times`.
    speedups = [
        # All cores (workers=-1) against SciPy's single thread (SciPy has no workers here).
        ("euler_angles ZXZ, workers=-1", lambda: dual_euler.euler_angles(m, "ZXZ", workers=-1),
         "from_matrix(...).as_euler ZXZ", lambda: Rotation.from_matrix(m).as_euler("ZXZ")),
        ("davenport_angles, workers=-1", lambda: dual_euler.davenport_angles(m, axes, workers=-1),
         "from_matrix(...).as_davenport (one set)",
         lambda: Rotation.from_matrix(m).as_davenport(axes, "intrinsic")),
        ("euler_angles ZXZ, workers=-1", lambda: dual_euler.euler_angles(m, "ZXZ", workers=-1),
         "euler_angles ZXZ, workers=1", lambda: dual_euler.euler_angles(m, "ZXZ", workers=1)),
        ("davenport_angles, workers=-1", lambda: dual_euler.davenport_angles(m, axes, workers=-1),
         "davenport_angles, workers=1", lambda: dual_euler.davenport_angles(m, axes, workers=1)),
        # The memory bound of workers=-1: numpy reading the same matrices (72 bytes per
        # rotation) and writing as many bytes as euler_angles (24) and davenport_angles (120)
        # return into fresh arrays (the product (n, 9) @ (9, k), one BLAS thread), on one
        # thread and on two (halves; numpy lets go of the GIL).
        ("stream 72 -> 24 B, two threads", lambda: stream(3, 2),
         "stream 72 -> 24 B, one thread", lambda: stream(3, 1)),
        ("stream 72 -> 120 B, two threads", lambda: stream(15, 2),
         "stream 72 -> 120 B, one thread", lambda: stream(15, 1)),
    ]
    one = m[0]
    pool = ThreadPoolExecutor(2)
    flat = m.reshape(n, 9)
    def stream(columns, threads):
        out = np.empty((n, columns))
        weights = np.ones((9, columns))
        def part(lo, hi):
            np.matmul(flat[lo:hi], weights, out=out[lo:hi])
        if threads == 1:
            part(0, n)
        else:
            list(pool.map(part, (0, n // 2), (n // 2, n)))
        return out
    singles = [
        ("euler_angles, one (3, 3)", lambda: dual_euler.euler_angles(one, "ZXZ"),
         "from_matrix(one).as_euler", lambda: Rotation.from_matrix(one).as_euler("ZXZ")),
        ("davenport_angles, one (3, 3)", lambda: dual_euler.davenport_angles(one, axes),
         "from_matrix(one).as_davenport", lambda: Rotation.from_matrix(one).as_davenport(axes, "intrinsic")),
    ]
    print(f"{n} rotations; numpy {np.__version__}, scipy {__import__('scipy').__version__}")
    timed = [(r, paired_times) for r in rows] + [
        (r, switched_times) for r in speedups
    ]
    for (ours_name, ours, ref_name, ref), times in timed:
        t_ours, t_ref = times(ours, ref)
        print(f"{ours_name:32s} {1e9 * t_ours / n:8.1f} ns/rotation | {ref_name:40s} "
              f"{1e9 * t_ref / n:8.1f} ns/rotation | ratio {t_ref / t_ours:5.1f}x")
    k = 20000
    for ours_name, ours, ref_name, ref in singles:
        t_ours = median_time(lambda: [ours() for _ in range(k)]) / k
        t_ref = median_time(lambda: [ref() for _ in range(k)]) / k
        print(f"{ours_name:32s} {1e6 * t_ours:8.2f} us/call     | {ref_name:40s} "
              f"{1e6 * t_ref:8.2f} us/call     | ratio {t_ref / t_ours:5.1f}x")


if __name__ == "__main__":
    main()
