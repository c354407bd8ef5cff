"""Accuracy study against a 50-digit reference (mpmath).

For each operation, cases are built from known answers in 50-digit arithmetic: random axes or
lines and random angles (and slides), or angles placed within 1e-4..1e-12 of a singular
configuration (gimbal lock, the reachability boundary) or lines within 1e-4..1e-7 of parallel (the solver refuses 1.5e-8).
The lock families of the generalized dual and of 3C put the middle joint at an exact lock (one case
in ten) or 1e-12..1e-4 from it.
The input is the 50-digit rotation or motion rounded to float64, decomposed by `dual_euler`. Three
errors are measured in 50 digits:

- angle error: the largest angle difference (mod 2 pi) between the known answer and the nearest
  returned set. This is the forward error. It includes the conditioning of the problem, since
  rounding the input to float64 already moves the exact answer by about eps / sin(b) next to a
  lock;
- slide error: the same for slides, relative to 1 + |slide|;
- residual: the largest entry of compose(returned set) - input, over every returned set, with
  compose evaluated in 50 digits. This is the backward error, and it is what the docs promise.

    .venv/bin/python scripts/accuracy.py 100000 > accuracy.json

prints a JSON summary (max and 99.9th percentile per operation and family). Each family also
gets `exactness`: the answers judged against the library's exactness bound, `4096 eps` times the
problem's scale (`Tolerances::is_exact` with `rotation_scale` / `motion_scale`, as the solvers'
`scale()` methods compute it), with the residual evaluated in 50 digits: how many answers are
unreachable, how many of those have a residual above the bound, how many exact answers (not
unreachable) return a set above the bound, the largest residual / bound, and the first few
offending inputs. Families placed next to a singular configuration also get `bands`: the kinds
and the largest residual / bound per decade of the distance (`"exact"` for distance 0).
"""

import json
import math
from collections import namedtuple
import random
import sys

import mpmath as mp
import numpy as np

import dual_euler

mp.mp.dps = 50
TAU = 2 * math.pi
EPS = 2.0**-52
# The exactness bound relative to the problem's scale (`Tolerances::exact`, 4096 eps).
EXACT = 4096 * EPS

# One case: the forward errors, the residual (all as before), the kind, the exactness bound of
# the problem (`EXACT * scale`), the distance to the singular configuration (None where the
# family has none) and the input (for reporting offending cases).
Case = namedtuple("Case", "angle slide residual kind bound distance input")


def amax(v):
    return max(abs(float(x)) for x in v)


def min_sine(n):
    """The smallest sine of consecutive unit axes, `DavenportSolver::scale`'s `min_sine`."""
    u = [np.asarray(x, dtype=float) / np.linalg.norm(x) for x in n]
    return min(np.linalg.norm(np.cross(u[0], u[1])), np.linalg.norm(np.cross(u[1], u[2])))


def foot(d, p):
    """The point of a line closest to the origin, as `Line::new` stores it."""
    d = np.asarray(d, dtype=float) / np.linalg.norm(d)
    p = np.asarray(p, dtype=float)
    return p - d * d.dot(p)


def m_rot(axis, angle):
    """R_axis(angle) in 50 digits (axis normalized in 50 digits)."""
    x, y, z = (mp.mpf(v) for v in axis)
    n = mp.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    c, s = mp.cos(angle), mp.sin(angle)
    t = 1 - c
    return [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]


def m_mul(a, b):
    n = len(a)
    return [[sum(a[i][k] * b[k][j] for k in range(n)) for j in range(n)] for i in range(n)]


def m_screw(d, p, angle, slide):
    """4x4 screw motion about the line through p along d, in 50 digits."""
    r = m_rot(d, angle)
    dn = [mp.mpf(v) for v in d]
    nn = mp.sqrt(sum(v * v for v in dn))
    dn = [v / nn for v in dn]
    pm = [mp.mpf(v) for v in p]
    rp = [sum(r[i][k] * pm[k] for k in range(3)) for i in range(3)]
    t = [pm[i] - rp[i] + dn[i] * slide for i in range(3)]
    return [r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [mp.mpf(0)] * 3 + [mp.mpf(1)]]


def to_f64(m):
    return np.array([[float(v) for v in row] for row in m])


def residual(exact, given):
    """max |exact - given| with exact in 50 digits and given float64 (exact in mp)."""
    return max(
        abs(exact[i][j] - mp.mpf(float(given[i, j])))
        for i in range(len(exact))
        for j in range(len(exact[0]))
    )


def angle_err(a, b):
    d = (float(a) - float(b)) % TAU
    return min(d, TAU - d)


CONVENTION_AXES = {"ZXZ": [(0, 0, 1), (1, 0, 0), (0, 0, 1)]}


def euler_case(rng, family):
    """ZXZ Euler angles; for `lock`, the middle angle within 1e-4..1e-12 of 0 or pi."""
    a, c = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
    if family == "random":
        b = math.acos(rng.uniform(-1, 1))
    else:
        off = 10 ** rng.uniform(-12, -4)
        b = off if rng.random() < 0.5 else math.pi - off
    ax = CONVENTION_AXES["ZXZ"]
    exact = m_mul(m_mul(m_rot(ax[0], a), m_rot(ax[1], b)), m_rot(ax[2], c))
    m = to_f64(exact)
    sets = dual_euler.euler_angles(m, "ZXZ", both=True)
    known = (a, b, c)
    res = 0.0
    for s in sets:
        comp = m_mul(m_mul(m_rot(ax[0], s[0]), m_rot(ax[1], s[1])), m_rot(ax[2], s[2]))
        res = max(res, float(residual(comp, m)))
    # Next to a lock only a + c (b = 0) or a - c (b = pi) is determined: compare it and b.
    errs = []
    for s in sets:
        if family == "lock":
            comb = (s[0] + s[2], a + c) if b < 1 else (s[0] - s[2], a - c)
            errs.append(max(angle_err(*comb), angle_err(s[1], b)))
        else:
            errs.append(max(angle_err(s[k], known[k]) for k in range(3)))
    off = None if family == "random" else off
    return Case(min(errs), 0.0, res, "n/a", EXACT, off, None)


def random_unit(rng):
    while True:
        v = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if n > 1e-3:
            return [x / n for x in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def random_axes(rng):
    while True:
        n = [random_unit(rng) for _ in range(3)]
        if min(math.sqrt(dot(cross(n[0], n[1]), cross(n[0], n[1]))),
               math.sqrt(dot(cross(n[1], n[2]), cross(n[1], n[2])))) > 0.05:
            return n


def coplanar_a2(n):
    """a2 that puts R_n2(a2) n3 in the plane of n1 and n2 (the reachability boundary)."""
    m = cross(n[0], n[1])
    return math.atan2(-dot(m, n[2]), dot(m, cross(n[1], n[2])))


def davenport_case(rng, family):
    n = random_axes(rng)
    a = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    off = None
    if family == "boundary":
        sign = 1 if rng.random() < 0.5 else -1
        off = 10 ** rng.uniform(-12, -4)
        a[1] = coplanar_a2(n) + sign * off
    elif family == "lock":
        # n3 = n1 rotated about n2, and a2 undoing it up to 1e-4..1e-12: R n3 next to n1.
        phi = rng.uniform(0.3, 2.8)
        n[2] = [float(v) for v in (np.array(to_f64(m_rot(n[1], phi))) @ np.array(n[0]))]
        sign = 1 if rng.random() < 0.5 else -1
        off = 10 ** rng.uniform(-12, -4)
        a[1] = -phi + sign * off
    exact = m_mul(m_mul(m_rot(n[0], a[0]), m_rot(n[1], a[1])), m_rot(n[2], a[2]))
    m = to_f64(exact)
    out = dual_euler.davenport_angles(m, n)
    res, errs = 0.0, []
    for s in out.angles:
        comp = m_mul(m_mul(m_rot(n[0], s[0]), m_rot(n[1], s[1])), m_rot(n[2], s[2]))
        res = max(res, float(residual(comp, m)))
        errs.append(max(angle_err(s[k], a[k]) for k in range(3)))
    if family == "lock":
        # Next to the lock only a2 and a1 + a3 are well determined (R n3 = +n1 here).
        errs = [max(angle_err(s[1], a[1]), angle_err(s[0] + s[2], a[0] + a[2])) for s in out.angles]
    bound = EXACT / min_sine(n)
    return Case(min(errs), 0.0, res, out.status, bound, off, {"matrix": m.tolist(), "axes": n})


def random_lines(rng, family):
    n = random_axes(rng)
    if family == "parallel":
        off = 10 ** rng.uniform(-7, -4)  # the parallel tolerance is 1.5e-8
        k = rng.randrange(2)
        v = random_unit(rng)
        # Perpendicular to n[k], so that |n[k] x n[k+1]| is off to first order.
        vn = dot(v, n[k])
        v = [v[i] - vn * n[k][i] for i in range(3)]
        nv = math.sqrt(dot(v, v))
        v = [x / nv for x in v]
        w = [n[k][i] + off * v[i] for i in range(3)]
        nw = math.sqrt(dot(w, w))
        n[k + 1] = [x / nw for x in w]
    p = [[rng.uniform(-10, 10) for _ in range(3)] for _ in range(3)]
    return n, p


def screw_scale(n, p, t):
    """`GeneralizedDualSolver::scale`: (1 + |t| + sum |p_i|) / min_sine, max-abs sizes."""
    return (1 + amax(t[:3, 3]) + sum(amax(foot(n[i], p[i])) for i in range(3))) / min_sine(n)


def screw_case(rng, family):
    if family == "lock":
        return screw_lock_case(rng)
    n, p = random_lines(rng, family)
    a = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    d = [rng.uniform(-10, 10) for _ in range(3)]
    off = None
    if family == "boundary":
        sign = 1 if rng.random() < 0.5 else -1
        off = 10 ** rng.uniform(-12, -4)
        a[1] = coplanar_a2(n) + sign * off
    exact = m_mul(m_mul(m_screw(n[0], p[0], a[0], d[0]), m_screw(n[1], p[1], a[1], d[1])),
                  m_screw(n[2], p[2], a[2], d[2]))
    t = to_f64(exact)
    out = dual_euler.screw_angles(t, list(zip(n, p)))
    res, errs, serrs = 0.0, [], []
    for s, sl in list(zip(out.angles, out.slides))[: 1 if out.status == "single" else 2]:
        comp = m_mul(m_mul(m_screw(n[0], p[0], s[0], sl[0]), m_screw(n[1], p[1], s[1], sl[1])),
                     m_screw(n[2], p[2], s[2], sl[2]))
        res = max(res, float(residual(comp, t)))
        errs.append(max(angle_err(s[k], a[k]) for k in range(3)))
        serrs.append(max(abs(sl[k] - d[k]) / (1 + abs(d[k])) for k in range(3)))
    best = int(np.argmin(errs))
    return Case(errs[best], serrs[best], res, out.status, EXACT * screw_scale(n, p, t), off,
                {"transform": t.tolist(), "lines": [[n[i], p[i]] for i in range(3)]})


def lock_offset(rng):
    """The middle joint's distance to the lock: exact in one case of ten, else 1e-12..1e-4."""
    return 0.0 if rng.random() < 0.1 else 10 ** rng.uniform(-12, -4)


def screw_lock_case(rng):
    """Lines whose directions admit a lock, `n3 = R_n2(phi) (s n1)` locked at `a2 = -phi`: half
    of them with line 3 parallel to line 1 (`phi = 0`), the others with `phi` in `0.3..2.8`
    either way; the middle angle at the lock or 1e-12..1e-4 from it. Points and slides up to 10.
    Next to a lock only `a2`, `a1 + s a3`, `d2` and `d1 + s d3` are compared, for the returned
    set nearest the known answer in every angle."""
    while True:
        n = [random_unit(rng), random_unit(rng), None]
        s = 1 if rng.random() < 0.5 else -1
        if rng.random() < 0.5:
            phi = 0.0
            n[2] = [s * x for x in n[0]]
        else:
            phi = rng.uniform(0.3, 2.8) * (1 if rng.random() < 0.5 else -1)
            n[2] = [float(v) for v in (to_f64(m_rot(n[1], phi)) @ (s * np.array(n[0])))]
        if min_sine(n) > 0.05:
            break
    p = [[rng.uniform(-10, 10) for _ in range(3)] for _ in range(3)]
    a = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    d = [rng.uniform(-10, 10) for _ in range(3)]
    off = lock_offset(rng)
    a2 = mp.mpf(-phi) + (1 if rng.random() < 0.5 else -1) * mp.mpf(off)
    exact = m_mul(m_mul(m_screw(n[0], p[0], a[0], d[0]), m_screw(n[1], p[1], a2, d[1])),
                  m_screw(n[2], p[2], a[2], d[2]))
    t = to_f64(exact)
    out = dual_euler.screw_angles(t, list(zip(n, p)))
    res, errs, serrs, near = 0.0, [], [], []
    for sa, sl in list(zip(out.angles, out.slides))[: 1 if out.status == "single" else 2]:
        comp = m_mul(m_mul(m_screw(n[0], p[0], sa[0], sl[0]), m_screw(n[1], p[1], sa[1], sl[1])),
                     m_screw(n[2], p[2], sa[2], sl[2]))
        res = max(res, float(residual(comp, t)))
        near.append(max(angle_err(sa[k], ak) for k, ak in enumerate((a[0], a2, a[2]))))
        errs.append(max(angle_err(sa[1], a2), angle_err(sa[0] + s * sa[2], a[0] + s * a[2])))
        dc = d[0] + s * d[2]
        serrs.append(max(abs(sl[1] - d[1]) / (1 + abs(d[1])),
                         abs(sl[0] + s * sl[2] - dc) / (1 + abs(dc))))
    # The set nearest the known answer in every angle (at a lock the two returned members of
    # the family differ in a1), compared on what the lock determines.
    best = int(np.argmin(near))
    return Case(errs[best], serrs[best], res, out.status, EXACT * screw_scale(n, p, t), off,
                {"transform": t.tolist(), "lines": [[n[i], p[i]] for i in range(3)]})


def three_c_scale(links, pose):
    """`ThreeC::scale` (identity base and tool, zero offsets): (1 + |t| + sum |a_i|) over the
    smallest sine of adjacent joint axes, min |sin alpha_1|, |sin alpha_2|."""
    length = amax(pose[:3, 3]) + sum(abs(l[1]) for l in links)
    return (1 + length) / min(abs(math.sin(links[0][0])), abs(math.sin(links[1][0])))


def three_c_case(rng, family):
    """3C IK: random robot (|sin alpha| > 0.1), random joints; `boundary` puts theta2 next to
    the coplanar configuration of the joint axes."""
    if family == "lock":
        return three_c_lock_case(rng)
    while True:
        alpha = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
        if min(abs(math.sin(x)) for x in alpha[:2]) > 0.1:
            break
    links = [[alpha[i], rng.uniform(-10, 10)] for i in range(3)]
    th = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    dd = [rng.uniform(-10, 10) for _ in range(3)]

    def chain(th, dd):
        e = [[mp.mpf(int(i == j)) for j in range(4)] for i in range(4)]
        for i in range(3):
            z = m_screw((0, 0, 1), (0, 0, 0), th[i], dd[i])
            x = m_screw((1, 0, 0), (0, 0, 0), links[i][0], links[i][1])
            e = m_mul(m_mul(e, z), x)
        return e

    off = None
    if family == "boundary":
        # Joint axes 1, 2, 3 coplanar: n3 rotated about n2 into the plane of n1 and n2; with
        # the DH axes z, R_x(a1) z, R_x(a1) R_z(t2) R_x(a2) z this is sin(t2) = 0.
        base = 0 if rng.random() < 0.5 else math.pi
        sign = 1 if rng.random() < 0.5 else -1
        off = 10 ** rng.uniform(-12, -4)
        th[1] = base + sign * off
    exact = chain(th, dd)
    pose = to_f64(exact)
    robot = dual_euler.ThreeC(links)
    out = robot.inverse(pose)
    res, errs, serrs = 0.0, [], []
    for s, sl in list(zip(out.angles, out.slides))[: 1 if out.status == "single" else 2]:
        res = max(res, float(residual(chain(list(s), list(sl)), pose)))
        errs.append(max(angle_err(s[k], th[k]) for k in range(3)))
        serrs.append(max(abs(sl[k] - dd[k]) / (1 + abs(dd[k])) for k in range(3)))
    best = int(np.argmin(errs))
    return Case(errs[best], serrs[best], res, out.status, EXACT * three_c_scale(links, pose), off,
                {"pose": pose.tolist(), "links": links})


def three_c_chain(links, th, dd):
    e = [[mp.mpf(int(i == j)) for j in range(4)] for i in range(4)]
    for i in range(3):
        z = m_screw((0, 0, 1), (0, 0, 0), th[i], dd[i])
        x = m_screw((1, 0, 0), (0, 0, 0), links[i][0], links[i][1])
        e = m_mul(m_mul(e, z), x)
    return e


def three_c_lock_case(rng):
    """3C IK at or next to gimbal lock: `alpha_2 = alpha_1` (joint axes 1 and 3 line up at
    `theta_2 = pi`) or `alpha_2 = -alpha_1` (at `theta_2 = 0`), `|sin alpha_1| > 0.1`, lengths
    up to 10; `theta_2` at the lock or 1e-12..1e-4 from it. Only `theta_2`,
    `theta_1 + s theta_3`, `d_2` and `d_1 + s d_3` are compared (`s = z_1 . z_3`, here +1)."""
    while True:
        alpha1 = rng.uniform(-math.pi, math.pi)
        if abs(math.sin(alpha1)) > 0.1:
            break
    same = rng.random() < 0.5
    alpha = [alpha1, alpha1 if same else -alpha1, rng.uniform(-math.pi, math.pi)]
    links = [[alpha[i], rng.uniform(-10, 10)] for i in range(3)]
    th = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    dd = [rng.uniform(-10, 10) for _ in range(3)]
    off = lock_offset(rng)
    th[1] = (mp.pi if same else mp.mpf(0)) + (1 if rng.random() < 0.5 else -1) * mp.mpf(off)
    # Joint axis 3 against joint axis 1 at the generating configuration.
    z3 = (to_f64(m_rot((1, 0, 0), alpha[0])) @ to_f64(m_rot((0, 0, 1), th[1]))
          @ to_f64(m_rot((1, 0, 0), alpha[1])))[:, 2]
    s = 1 if z3[2] > 0 else -1
    pose = to_f64(three_c_chain(links, th, dd))
    out = dual_euler.ThreeC(links).inverse(pose)
    res, errs, serrs, near = 0.0, [], [], []
    for sa, sl in list(zip(out.angles, out.slides))[: 1 if out.status == "single" else 2]:
        res = max(res, float(residual(three_c_chain(links, list(sa), list(sl)), pose)))
        near.append(max(angle_err(sa[k], th[k]) for k in range(3)))
        errs.append(max(angle_err(sa[1], th[1]), angle_err(sa[0] + s * sa[2], th[0] + s * th[2])))
        dc = dd[0] + s * dd[2]
        serrs.append(max(abs(sl[1] - dd[1]) / (1 + abs(dd[1])),
                         abs(sl[0] + s * sl[2] - dc) / (1 + abs(dc))))
    best = int(np.argmin(near))  # as in screw_lock_case
    return Case(errs[best], serrs[best], res, out.status, EXACT * three_c_scale(links, pose), off,
                {"pose": pose.tolist(), "links": links})


OPERATIONS = {
    "euler ZXZ": (euler_case, {"random": 0.5, "lock": 0.5}),
    "davenport": (davenport_case, {"random": 0.4, "lock": 0.3, "boundary": 0.3}),
    # Families run in this order from one seed: new ones go last, so that the others keep their
    # cases.
    "generalized dual": (screw_case, {"random": 0.4, "boundary": 0.3, "parallel": 0.3,
                                      "lock": 0.3}),
    "3C inverse": (three_c_case, {"random": 0.5, "boundary": 0.5, "lock": 0.5}),
}


def summarize(values):
    v = np.sort(np.asarray(values, dtype=float))
    return {"max": float(v[-1]), "p99.9": float(v[int(0.999 * (len(v) - 1))]), "n": int(len(v))}


def band(distance):
    """The decade of a distance to a singular configuration: "exact" or "1e-7" for 1e-7..1e-6."""
    return "exact" if distance == 0 else f"1e{math.floor(math.log10(distance))}"


def exactness(cases, keep=5):
    """The answers against the exactness bound: unreachable ones (and those above the bound),
    exact ones with a set above the bound, the largest residual / bound, offending inputs."""
    unreachable = [c for c in cases if c.kind == "unreachable"]
    above = [c for c in unreachable if c.residual > c.bound]
    not_exact = [c for c in cases if c.kind != "unreachable" and c.residual > c.bound]
    worst = lambda cs: max((c.residual / c.bound for c in cs), default=0.0)
    examples = sorted(above + not_exact, key=lambda c: -c.residual / c.bound)[:keep]
    return {
        "bound": {"min": min(c.bound for c in cases), "max": max(c.bound for c in cases)},
        "residual_over_bound": worst(cases),
        "unreachable": len(unreachable),
        "unreachable_residual_max": max((c.residual for c in unreachable), default=0.0),
        "unreachable_above_bound": len(above),
        "unreachable_above_bound_residual_max": max((c.residual for c in above), default=0.0),
        "unreachable_over_bound": worst(unreachable),
        "exact_answers_above_bound": len(not_exact),
        "examples": [dict(c.input, kind=c.kind, residual=c.residual, bound=c.bound,
                          distance=c.distance) for c in examples],
    }


def bands(cases):
    """Kinds and the largest residual / bound per decade of the distance to the singularity."""
    out = {}
    for c in sorted(cases, key=lambda c: c.distance):
        b = out.setdefault(band(c.distance), {"cases": 0, "kinds": {}, "residual_over_bound": 0.0})
        b["cases"] += 1
        b["kinds"][c.kind] = b["kinds"].get(c.kind, 0) + 1
        b["residual_over_bound"] = max(b["residual_over_bound"], c.residual / c.bound)
    return out


def run(n, seed=2026, operations=None):
    out = {}
    for name, (case, families) in OPERATIONS.items():
        if operations and name not in operations:
            continue
        rng = random.Random(seed)
        for family, share in families.items():
            cases, kinds = [], {}
            for _ in range(max(1, int(n * share))):
                c = case(rng, family)
                cases.append(c)
                kinds[c.kind] = kinds.get(c.kind, 0) + 1
            key = f"{name} / {family}"
            out[key] = {
                "angle": summarize([c.angle for c in cases]),
                "slide": summarize([c.slide for c in cases]),
                "residual": summarize([c.residual for c in cases]),
                "kinds": kinds,
                "exactness": exactness(cases),
            }
            if cases[0].distance is not None:
                out[key]["bands"] = bands(cases)
    return out


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    ops = sys.argv[2:] or None
    print(json.dumps(run(n, operations=ops), indent=1))
