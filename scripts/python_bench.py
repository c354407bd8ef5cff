"""Time per rotation of dual_euler against SciPy on the same 1e6 random rotations, in one run
(medians of 5 repetitions): single-threaded, then dual_euler with workers=-1 (all cores).

    .venv/bin/python scripts/python_bench.py 1000000
"""
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

import dual_euler


def median_time(f, repeat=5, warmup=3):
    # Warm-up calls first, as criterion does: the first calls after a change of thread count ran
    # up to 2x slower on this machine (a process's two-thread phase took 10 to 20 calls to reach
    # its steady 20 ns per rotation for davenport_angles' native call).
    for _ in range(warmup):
        f()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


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
        # All cores (workers=-1) against SciPy's single thread (SciPy has no workers here).
        ("euler_angles ZXZ, workers=-1", lambda: dual_euler.euler_angles(m, "ZXZ", workers=-1),
         "from_matrix(...).as_euler ZXZ", lambda: Rotation.from_matrix(m).as_euler("ZXZ")),
        ("davenport_angles, workers=-1", lambda: dual_euler.davenport_angles(m, axes, workers=-1),
         "from_matrix(...).as_davenport (one set)",
         lambda: Rotation.from_matrix(m).as_davenport(axes, "intrinsic")),
        # All cores against one, the same call: the ratio is the speed-up of workers=-1.
        ("euler_angles ZXZ, workers=-1", lambda: dual_euler.euler_angles(m, "ZXZ", workers=-1),
         "euler_angles ZXZ, workers=1", lambda: dual_euler.euler_angles(m, "ZXZ", workers=1)),
        ("davenport_angles, workers=-1", lambda: dual_euler.davenport_angles(m, axes, workers=-1),
         "davenport_angles, workers=1", lambda: dual_euler.davenport_angles(m, axes, workers=1)),
    ]
    one = m[0]
    singles = [
        ("euler_angles, one (3, 3)", lambda: dual_euler.euler_angles(one, "ZXZ"),
         "from_matrix(one).as_euler", lambda: Rotation.from_matrix(one).as_euler("ZXZ")),
        ("davenport_angles, one (3, 3)", lambda: dual_euler.davenport_angles(one, axes),
         "from_matrix(one).as_davenport", lambda: Rotation.from_matrix(one).as_davenport(axes, "intrinsic")),
    ]
    print(f"{n} rotations; numpy {np.__version__}, scipy {__import__('scipy').__version__}")
    for ours_name, ours, ref_name, ref in rows:
        t_ours, t_ref = median_time(ours), median_time(ref)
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
