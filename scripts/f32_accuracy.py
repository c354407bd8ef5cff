"""float32 accuracy of the Python surface (issue 31, item 7): the README's **float32.** figures.

    .venv/bin/python scripts/f32_accuracy.py [N] [PER_DECADE]

N random inputs per random row (default 1e6, drawn in chunks of 1e6), PER_DECADE inputs per
decade of the distance to a singular configuration (default 1e5). Deterministic: every random
row uses the generators of `python-tests/test_f32_tolerances_nearest.py`
(`Rotation.random(N, random_state=11)`, `default_rng(3)` angles, `default_rng(4)` slides), so the
test's 2e4 inputs are the first 2e4 of each row here (checked below); the families next to a
singular configuration use `default_rng([2031, row])`.

The quantities are the README's (a float32 call runs the library's `f32` instantiation):

- Euler `angles`: `|a32 - a64|` (mod 2 pi), every angle of both sets, where `a32` is the answer
  to the float32 input (matrix or quaternion) and `a64` the float64 answer to the same float32
  input cast to float64; only where both are `regular`.
- Euler `back s1` / `back s2`: `max_ij |compose32(a32) - compose64(a64)|` for the first / second
  set (the test's "composed back": against the f64 composition of the f64 answer), and
  `vs input`: `max_ij |compose32(a32) - M|` over both sets, `M` the float32 input (as a matrix).
- Davenport (the test's oblique `AXES`, intrinsic) and screws (the test's `LINES`): `back s1` /
  `back s2`: `max_ij |compose32(set) - X|` against the float32 input `X` (3x3 or 4x4); `angles`:
  `|a32 - a64|` for the f64 set nearest each f32 set (the two sets may swap next to a double
  root), only where neither answer is `unreachable` (not in the screw lock rows, where only
  `a2` and `a1 + s a3` are determined).

- Screws also: `back reg`, both sets where the f32 answer is `regular`; `f64 back`, the f64
  answer's first set composed back to the same input where the f32 answer is not `regular`.

Families next to a singular configuration are built from known angles in float64 (composed by
the library in f64), then cast to float32. Each decade `1e-k` holds distances log-uniform in
`[1e-k, 1e-(k-1))`, `k = 7..2` (so `1e-7` to `1e-1`), either side:

- Euler lock: `ZXZ` middle angle `d` or `pi - d`, `xyz` middle angle `+-(pi/2 - d)`; outer
  angles uniform in `(-pi, pi)`; matrices and quaternions. `back/d` is `vs input` divided by
  the distance (a lock's representative, third angle 0, composes back within about `d`).
- Davenport boundary: `AXES`, the middle angle `d` from the one that puts `R_n2(a2) n3` in the
  plane of `n1` and `n2`.
- Screw boundary: `LINES`, the same for their directions. Screw lock: lines whose directions
  admit a lock (`n3 = R_n2(phi) n1`, `phi = 1`, the points of `LINES`; and `n3 = n1`, line 3
  parallel to line 1 through `(0, 1, 1)`), middle angle `d` from the lock, slides in `(-2, 2)`.

Then the lock threshold: `ZXZ` with middle angle `1e-6 .. 2.5e-6` (outer 0.3, 0.5), the status
in f32 and in f64 and what the f32 answer composes back to.
"""

import math
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

import dual_euler as de

LINES = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]
AXES = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]
CHUNK = 1_000_000
DECADES = range(-7, -1)  # 1e-7 .. 1e-2, each up to the next power of ten
ROWS = []


def angle_diff(a, b):
    return np.abs((np.asarray(a, float) - np.asarray(b, float) + np.pi) % (2 * np.pi) - np.pi)


def entry_max(x, y):
    """max_ij |x - y| per item (x, y stacks of matrices)."""
    d = np.abs(np.asarray(x, float) - np.asarray(y, float))
    return d.reshape(len(x), -1).max(axis=1) if len(x) else np.empty(0)


class Acc:
    """Per-item values gathered over chunks: max and 99.99th percentile."""

    def __init__(self):
        self.parts = []

    def add(self, v):
        self.parts.append(np.asarray(v, float).ravel())

    def stats(self):
        v = np.concatenate(self.parts) if self.parts else np.empty(0)
        if v.size == 0:
            return "-", "-"
        return f"{v.max():.2e}", f"{np.quantile(v, 0.9999):.2e}"


def counts(acc, status):
    for s, c in zip(*np.unique(status, return_counts=True)):
        acc[str(s)] = acc.get(str(s), 0) + int(c)


def fmt_counts(c):
    short = {"regular": "reg", "gimbal_lock": "lock", "double_root": "dbl", "unreachable": "unr"}
    return " ".join(f"{short.get(k, k)} {v}" for k, v in sorted(c.items()))


def row(name, n, s32, s64, quantities):
    ROWS.append((name, n, fmt_counts(s32), fmt_counts(s64), {k: q.stats() for k, q in quantities.items()}))


# --- Euler ------------------------------------------------------------------------------------


def euler_measure(x32, conv, q, s32, s64, d=None):
    """Adds one chunk of float32 inputs (matrices or quaternions) to the accumulators q."""
    d32 = de.euler_decomposition(x32, conv)
    d64 = de.euler_decomposition(x32.astype(np.float64), conv)
    counts(s32, d32.status)
    counts(s64, d64.status)
    both = (d32.status == "regular") & (d64.status == "regular")
    q["angles"].add(angle_diff(d32.angles[both], d64.angles[both]).reshape(int(both.sum()), 6).max(axis=1))
    # The float32 input as a matrix (a quaternion's rotation, normalized in f64).
    m = x32 if x32.ndim == 3 else Rotation.from_quat(x32.astype(np.float64)).as_matrix()
    worst = np.zeros(len(x32))
    for k, key in ((0, "back s1"), (1, "back s2")):
        b32 = de.from_euler_angles(conv, d32.angles[:, k])
        assert b32.dtype == np.float32
        b64 = de.from_euler_angles(conv, d64.angles[:, k])
        q[key].add(entry_max(b32, b64))
        worst = np.maximum(worst, entry_max(b32, m))
    q["vs input"].add(worst)
    if d is not None:
        q["back/d"].add(worst / d)


def euler_random(n):
    for kind in ("matrix", "quaternion"):
        for conv in ("ZXZ", "xyz"):
            rs = np.random.RandomState(11)  # Rotation.random(n, random_state=11), in chunks
            q = {k: Acc() for k in ("angles", "back s1", "back s2", "vs input")}
            s32, s64 = {}, {}
            done = 0
            while done < n:
                r = Rotation.random(min(CHUNK, n - done), random_state=rs)
                if done == 0:
                    ref = Rotation.random(min(20000, n), random_state=11).as_quat()
                    assert np.array_equal(r.as_quat()[: len(ref)], ref)  # the test's inputs
                x = (r.as_matrix() if kind == "matrix" else r.as_quat()).astype(np.float32)
                euler_measure(x, conv, q, s32, s64)
                done += len(r)
            row(f"Euler {conv} {kind}, random", n, s32, s64, q)


def euler_lock(per):
    for ri, (kind, conv) in enumerate((a, b) for a in ("matrix", "quaternion") for b in ("ZXZ", "xyz")):
        for k in DECADES:
            rng = np.random.default_rng([2031, ri, -k])
            d = 10.0 ** rng.uniform(k, k + 1, per)
            far = rng.random(per) < 0.5
            if conv == "ZXZ":
                mid = np.where(far, np.pi - d, d)
            else:
                mid = np.where(far, -1.0, 1.0) * (np.pi / 2 - d)
            ang = np.column_stack([rng.uniform(-np.pi, np.pi, per), mid, rng.uniform(-np.pi, np.pi, per)])
            x = de.from_euler_angles(conv, ang, quaternion=kind == "quaternion").astype(np.float32)
            q = {k2: Acc() for k2 in ("angles", "back s1", "back s2", "vs input", "back/d")}
            s32, s64 = {}, {}
            euler_measure(x, conv, q, s32, s64, d)
            row(f"Euler {conv} {kind}, lock 1e{k}", per, s32, s64, q)


# --- Davenport and screws ---------------------------------------------------------------------


def nearest_set_diff(a32, a64):
    """Per item: max over the f32 sets of the angle difference to the nearest f64 set."""
    out = np.zeros(len(a32))
    for i in range(a32.shape[1]):
        out = np.maximum(out, np.min([angle_diff(a32[:, i], a64[:, j]).max(axis=1)
                                      for j in range(a64.shape[1])], axis=0))
    return out


def davenport_measure(rr, q, s32, s64):
    d = de.davenport_angles(rr, AXES)
    d64 = de.davenport_angles(rr.astype(np.float64), AXES)
    counts(s32, d.status)
    counts(s64, d64.status)
    for k, key in ((0, "back s1"), (1, "back s2")):
        b = de.from_davenport_angles(AXES, "intrinsic", d.angles[:, k])
        assert b.dtype == np.float32
        q[key].add(entry_max(b, rr))
    ok = (d.status != "unreachable") & (d64.status != "unreachable")
    q["angles"].add(nearest_set_diff(d.angles[ok], d64.angles[ok]))


def davenport_random(n):
    rng = np.random.default_rng(3)
    q = {k: Acc() for k in ("angles", "back s1", "back s2")}
    s32, s64 = {}, {}
    done = 0
    while done < n:
        a = rng.uniform(-3, 3, (min(CHUNK, n - done), 3))
        davenport_measure(de.from_davenport_angles(AXES, "intrinsic", a).astype(np.float32), q, s32, s64)
        done += len(a)
    row("Davenport AXES, random", n, s32, s64, q)


def coplanar_a2(n):
    """a2 that puts R_n2(a2) n3 in the plane of n1 and n2 (the reachability boundary)."""
    n = [np.asarray(v, float) / np.linalg.norm(v) for v in n]
    m = np.cross(n[0], n[1])
    return math.atan2(-m.dot(n[2]), m.dot(np.cross(n[1], n[2])))


def davenport_boundary(per):
    a2 = coplanar_a2(AXES)
    for k in DECADES:
        rng = np.random.default_rng([2031, 10, -k])
        d = 10.0 ** rng.uniform(k, k + 1, per)
        a = rng.uniform(-np.pi, np.pi, (per, 3))
        a[:, 1] = a2 + np.where(rng.random(per) < 0.5, -1.0, 1.0) * d
        q = {k2: Acc() for k2 in ("angles", "back s1", "back s2")}
        s32, s64 = {}, {}
        davenport_measure(de.from_davenport_angles(AXES, "intrinsic", a).astype(np.float32), q, s32, s64)
        row(f"Davenport AXES, boundary 1e{k}", per, s32, s64, q)


def screw_measure(t, lines, q, s32, s64, angles=True):
    g = de.screw_angles(t, lines)
    g64 = de.screw_angles(t.astype(np.float64), lines)
    counts(s32, g.status)
    counts(s64, g64.status)
    reg = g.status == "regular"
    worst = np.zeros(len(t))
    # A single answer's second slot is its other root, not exact: only the exact slots count.
    exact2 = g.status != "single"
    for k, key in ((0, "back s1"), (1, "back s2")):
        b = de.from_screw_angles(g.angles[:, k], g.slides[:, k], lines)
        assert b.dtype == np.float32
        e = entry_max(b, t)
        if k == 1:
            e = np.where(exact2, e, 0.0)
        q[key].add(e)
        worst = np.maximum(worst, e)
    q["back reg"].add(worst[reg])
    # f64's first set on the same inputs where f32 is not regular (double roots, locks, single).
    q["f64 back"].add(entry_max(de.from_screw_angles(g64.angles[~reg, 0], g64.slides[~reg, 0], lines), t[~reg]))
    if angles:  # not next to a lock, where only a2 and a1 + s a3 are determined
        ok = (g.status != "unreachable") & (g64.status != "unreachable")
        q["angles"].add(nearest_set_diff(g.angles[ok], g64.angles[ok]))


def screw_random(n):
    ra, rs = np.random.default_rng(3), np.random.default_rng(4)
    q = {k: Acc() for k in ("angles", "back s1", "back s2", "back reg", "f64 back")}
    s32, s64 = {}, {}
    done = 0
    while done < n:
        m = min(CHUNK, n - done)
        a, s = ra.uniform(-3, 3, (m, 3)), rs.uniform(-2, 2, (m, 3))
        screw_measure(de.from_screw_angles(a, s, LINES).astype(np.float32), LINES, q, s32, s64)
        done += m
    row("screws LINES, random", n, s32, s64, q)


def rot(axis, angle):
    return Rotation.from_rotvec(np.asarray(axis, float) / np.linalg.norm(axis) * angle).as_matrix()


def screw_singular(per):
    n1, n2 = np.array([0.0, 0, 1]), np.array([1.0, 0, 1]) / math.sqrt(2)
    oblique = [LINES[0], LINES[1], (list(rot(n2, 1.0) @ n1), LINES[2][1])]
    parallel = [LINES[0], LINES[1], ([0, 0, 1], [0, 1, 1])]
    cases = [("screws LINES, boundary", LINES, coplanar_a2([l[0] for l in LINES])),
             ("screws lock (n3 = R_n2(1) n1)", oblique, -1.0),
             ("screws lock (line 3 parallel to line 1)", parallel, 0.0)]
    for ci, (name, lines, a2) in enumerate(cases):
        for k in DECADES:
            rng = np.random.default_rng([2031, 20 + ci, -k])
            d = 10.0 ** rng.uniform(k, k + 1, per)
            a = rng.uniform(-np.pi, np.pi, (per, 3))
            a[:, 1] = a2 + np.where(rng.random(per) < 0.5, -1.0, 1.0) * d
            s = rng.uniform(-2, 2, (per, 3))
            q = {k2: Acc() for k2 in ("angles", "back s1", "back s2", "back reg", "f64 back")}
            s32, s64 = {}, {}
            screw_measure(de.from_screw_angles(a, s, lines).astype(np.float32), lines, q, s32, s64,
                          angles=ci == 0)
            row(f"{name} 1e{k}", per, s32, s64, q)


# --- the lock threshold -----------------------------------------------------------------------


def lock_threshold():
    tol = de.Tolerances().values(np.float32)["gimbal_lock"], de.Tolerances().values()["gimbal_lock"]
    print(f"\ngimbal_lock default: f32 {tol[0]:.3e}, f64 {tol[1]:.3e}")
    print("ZXZ (0.3, b, 0.5) as a float32 matrix:")
    print("| b | f32 status | f32 angles | f32 back vs input | f64 status | f64 angles |")
    print("|---|---|---|---|---|---|")
    for b in (1e-7, 1e-6, 1.5e-6, 1.8e-6, 1.95e-6, 2.5e-6):
        m = de.from_euler_angles("ZXZ", [0.3, b, 0.5]).astype(np.float32)
        r32, r64 = de.euler_decomposition(m, "ZXZ"), de.euler_decomposition(m.astype(float), "ZXZ")
        back = np.abs(de.from_euler_angles("ZXZ", r32.angles[0]).astype(float) - m).max()
        f = lambda a: "(" + ", ".join(f"{v:.7g}" for v in a) + ")"
        print(f"| {b:g} | {r32.status} | {f(r32.angles[0])} | {back:.2e} | {r64.status} | {f(r64.angles[0])} |")


def main():
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    per = int(float(sys.argv[2])) if len(sys.argv) > 2 else 100_000
    t0 = time.time()
    euler_random(n)
    euler_lock(per)
    davenport_random(n)
    davenport_boundary(per)
    screw_random(n)
    screw_singular(per)
    keys = ["angles", "back s1", "back s2", "vs input", "back/d", "back reg", "f64 back"]
    print(f"python scripts/f32_accuracy.py {n:g} {per:g}  (dual_euler {de.__version__})")
    print("max (99.99th percentile); statuses f32 / f64; '-' where not measured\n")
    print("| row | n | f32 status | f64 status | " + " | ".join(keys) + " |")
    print("|---|---|---|---|" + "---|" * len(keys))
    for name, cnt, s32, s64, st in ROWS:
        cells = [f"{st[k][0]} ({st[k][1]})" if k in st and st[k][0] != "-" else "-" for k in keys]
        print(f"| {name} | {cnt:g} | {s32} | {s64} | " + " | ".join(cells) + " |")
    lock_threshold()
    print(f"\nwall time {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
