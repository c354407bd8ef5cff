"""Issue 15: gaps as data, answers with their kind, quaternion and Rotation input, degrees,
workers and pickling, and the library's entry points the package did not offer (dual ZXZ,
Davenport composition, extrinsic Davenport, screws both ways, the 3C robot with base, tool,
offsets and limits, rates both ways, trajectory following).

Cases are built from known answers (compose, then decompose); the status is asserted first;
SciPy is the reference where it has the same function."""

import pickle
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de

CONVENTIONS = [a + b + c for a in "XYZ" for b in "XYZ" for c in "XYZ" if a != b and b != c]
CONVENTIONS = CONVENTIONS + [c.lower() for c in CONVENTIONS]
LINES = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]


def angle_diff(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + np.pi) % (2 * np.pi) - np.pi)


def rigid(rng, n):
    t = np.zeros((n, 4, 4))
    t[:, :3, :3] = Rotation.random(n, random_state=int(rng.integers(1 << 30))).as_matrix()
    t[:, :3, 3] = rng.uniform(-5, 5, (n, 3))
    t[:, 3, 3] = 1
    return t


def robot():
    base = np.eye(4)
    base[:3, :3] = Rotation.from_euler("zyx", [0.3, -0.2, 0.1]).as_matrix()
    base[:3, 3] = [1.0, -2.0, 0.5]
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.2, 5.0]
    return de.ThreeC(
        [[40, 3.0], [-70, 1.0], [115, -2.0]],
        base=base,
        tool=tool,
        offsets=([10, -20, 5], [0.5, 0.0, -0.25]),
        degrees=True,
    )


# --- (a) gaps are data ------------------------------------------------------------------------


def gap_cases():
    """(name, function of a stack, a valid stack, a way to spoil item k)."""
    rng = np.random.default_rng(1)
    n = 9000  # more than one parallel chunk
    r = Rotation.random(n, random_state=2)
    m = r.as_matrix()
    q = r.as_quat()
    t = rigid(rng, n)
    a = rng.uniform(-3, 3, (n, 3))
    s = rng.uniform(-2, 2, (n, 3))
    axes = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]
    rb = robot()

    def nan_at(x, k, *where):
        y = x.copy()
        y[(k,) + where] = np.nan
        return y

    return [
        ("euler_angles", lambda x, **kw: de.euler_angles(x, "ZXZ", both=True, **kw), (m,)),
        ("euler_quaternion", lambda x, **kw: de.euler_angles(x, "xyz", **kw), (q,)),
        ("euler_decomposition", lambda x, **kw: de.euler_decomposition(x, "ZYX", **kw), (m,)),
        ("from_euler_angles", lambda x, **kw: de.from_euler_angles("ZXZ", x, **kw), (a,)),
        ("davenport", lambda x, **kw: de.davenport_angles(x, axes, **kw), (m,)),
        ("davenport_extrinsic", lambda x, **kw: de.davenport_angles(x, axes, "extrinsic", **kw), (q,)),
        ("from_davenport", lambda x, **kw: de.from_davenport_angles(axes, "intrinsic", x, **kw), (a,)),
        ("dual_zxz", lambda x, **kw: de.dual_zxz_angles(x, **kw), (t,)),
        ("from_dual_zxz", lambda x, y, **kw: de.from_dual_zxz_angles(x, y, **kw), (a, s)),
        ("screws", lambda x, **kw: de.screw_angles(x, LINES, **kw), (t,)),
        ("from_screws", lambda x, y, **kw: de.from_screw_angles(x, y, LINES, **kw), (a, s)),
        ("3c_forward", lambda x, y, **kw: rb.forward(x, y, **kw), (a, s)),
        ("3c_inverse", lambda x, **kw: rb.inverse(x, **kw), (t,)),
        ("3c_twist", lambda x, y, **kw: rb.twist(x, y, x * 0 + 1, y, **kw), (a, s)),
        ("3c_joint_rates", lambda x, y, **kw: rb.joint_rates(x, y, x * 0 + 1, y, **kw), (a, s)),
        ("angular_velocity", lambda x, y, **kw: de.angular_velocity(x, y, "ZXZ", **kw), (a, s)),
        ("angle_rates", lambda x, y, **kw: de.angle_rates(x, y, axes=axes, **kw), (a, s)),
        ("screw_twist", lambda x, y, **kw: de.screw_twist(x, y, x * 0 + 1, y, LINES, **kw), (a, s)),
        ("screw_joint_rates", lambda x, y, **kw: de.screw_joint_rates(x, y, x * 0 + 1, y, LINES, **kw), (a, s)),
    ], nan_at


def fields(out):
    return list(out) if isinstance(out, tuple) else [out]


# The cases are built once, at collection, so that every case of the list is a test of its own
# (a case added to `gap_cases` runs without touching the parametrization).
GAP_CASES, NAN_AT = gap_cases()


def test_the_gap_cases_are_all_parametrized():
    names = [c[0] for c in GAP_CASES]
    assert len(set(names)) == len(names), names
    assert len(names) >= 19, names


@pytest.mark.parametrize("case", GAP_CASES, ids=[c[0] for c in GAP_CASES])
def test_a_gap_is_one_invalid_item(case):
    nan_at = NAN_AT
    name, f, args = case
    k = 4321
    bad = (nan_at(args[0], k),) + args[1:]
    keep = np.ones(len(args[0]), bool)
    keep[k] = False
    got = f(*bad, workers=2)
    ref = f(*(x[keep] for x in args))
    has_status = isinstance(got, tuple) and hasattr(got, "status")
    if has_status:
        assert got.status[k] == "invalid"
        assert np.array_equal(got.status[keep], ref.status)
    # Every output field is compared: the spoilt call and the reference return as many.
    got_fields, ref_fields = fields(got), fields(ref)
    assert len(got_fields) == len(ref_fields), (name, len(got_fields), len(ref_fields))
    for g, r in zip(got_fields, ref_fields):
        g = np.asarray(g)
        if g.dtype.kind == "f":
            assert np.all(np.isnan(g[k])), name
            assert np.array_equal(g[keep], np.asarray(r), equal_nan=True), name
        elif g.dtype != object:
            assert np.array_equal(g[keep], np.asarray(r)), name
    with pytest.raises(ValueError, match=rf"\[{k}\]: .*non-finite"):
        f(*bad, errors="raise")


def test_the_first_failure_is_reported_whichever_thread_meets_it():
    # Ranges of 4096 items answered in two threads: the error names the lowest failing index.
    m = Rotation.random(20000, random_state=4).as_matrix()
    axes = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.6, 0.8]]
    for first, later in ((100, 9000), (5000, 17000)):
        bad = m.copy()
        bad[later, 1, 1] = np.nan
        bad[first, 2, 0] = np.nan
        for f in (lambda: de.euler_angles(bad, "ZXZ", workers=2, errors="raise"),
                  lambda: de.davenport_angles(bad, axes, workers=2, errors="raise"),
                  lambda: de.euler_decomposition(bad, "xyz", workers=2, errors="raise")):
            with pytest.raises(ValueError, match=rf"\[{first}\]: .*non-finite"):
                f()


def test_status_strings_built_in_threads_are_the_same():
    # From 2**16 items on, workers > 1 builds the status strings in the native threads.
    n = 70000
    m = Rotation.random(n, random_state=9).as_matrix()
    m[5] = de.from_euler_angles("ZXZ", [0.3, 0.0, 0.2])  # a gimbal lock
    m[n - 1, 0, 0] = np.nan  # invalid
    m[n // 2] *= 1.5  # not a rotation
    axes = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.6, 0.8]]
    # Davenport locks (R n3 = n1: a2 = atan2(0.6, 0.8)) in the first and the last range, which
    # the native side reports apart from the sets.
    m[6] = de.from_davenport_angles(axes, "intrinsic", [0.4, np.arctan2(0.6, 0.8), 0.3])
    m[n - 10] = de.from_davenport_angles(axes, "intrinsic", [-0.2, np.arctan2(0.6, 0.8), 0.9])
    for f, kinds in ((lambda **kw: de.euler_decomposition(m, "ZXZ", **kw), {"gimbal_lock"}),
                     (lambda **kw: de.davenport_angles(m, axes, **kw), {"gimbal_lock"})):
        one, two = f(workers=1), f(workers=2)
        assert two.status.dtype == one.status.dtype == np.dtype("<U14")
        assert np.array_equal(two.status, one.status)
        assert np.array_equal(two.lock_combination, one.lock_combination)
        assert np.array_equal(two.lock_value, one.lock_value, equal_nan=True)
        assert {"regular", "invalid"} | kinds <= set(np.unique(one.status))
    dav = de.davenport_angles(m, axes, workers=2)
    assert list(np.flatnonzero(dav.status == "gimbal_lock")) == [6, n - 10]
    assert list(dav.lock_combination[[6, n - 10]]) == ["sum", "sum"]
    assert np.allclose(dav.lock_value[[6, n - 10]], [0.7, 0.7], atol=1e-12)
    assert np.isnan(np.delete(dav.lock_value, [6, n - 10])).all()
    a = np.random.default_rng(1).normal(size=(n, 3))
    w = np.random.default_rng(2).normal(size=(n, 3))
    a[7] = [0.1, 0.0, 0.2]  # singular (ZXZ lock)
    one = de.angle_rates(a, w, "ZXZ", workers=1)
    two = de.angle_rates(a, w, "ZXZ", workers=2)
    assert two.status.dtype == one.status.dtype
    assert np.array_equal(two.status, one.status) and two.status[7] == "singular"


def test_not_a_rotation_is_invalid_and_a_single_item_too():
    r = Rotation.random(5, random_state=3).as_matrix()
    r[1] = np.diag([1.0, 1.0, -1.0])  # a reflection
    r[3] *= 1.01  # not orthonormal
    res = de.euler_decomposition(r, "ZXZ")
    assert list(res.status) == ["regular", "invalid", "regular", "invalid", "regular"]
    assert np.isnan(res.angles[[1, 3]]).all() and np.isnan(res.residual[[1, 3]]).all()
    assert res.lock_combination[1] == ""
    q = Rotation.random(3, random_state=4).as_quat()
    q[2] *= 1.1  # not a unit quaternion
    assert list(de.davenport_angles(q, np.eye(3)).status)[2] == "invalid"
    one = de.euler_decomposition(np.diag([1.0, 1.0, -1.0]), "ZXZ")
    assert one.status == "invalid" and np.isnan(one.angles).all()
    with pytest.raises(ValueError, match=r"^the rotation: .*not a rotation"):
        de.euler_angles(np.diag([1.0, 1.0, -1.0]), "ZXZ", errors="raise")
    with pytest.raises(ValueError, match="errors"):
        de.euler_angles(r, "ZXZ", errors="ignore")
    # Wrong shapes and arguments still raise at once.
    with pytest.raises(ValueError, match="expected shape"):
        de.euler_angles(np.zeros((4, 3)), "ZXZ")
    with pytest.raises(ValueError, match="convention"):
        de.euler_angles(r, "ZZX")


# --- (b) answers with their kind --------------------------------------------------------------


@pytest.mark.parametrize("conv", CONVENTIONS)
def test_euler_decomposition_kinds_and_locks(conv):
    proper = conv[0].lower() == conv[2].lower()
    rng = np.random.default_rng(5)
    n = 300
    a = rng.uniform(-3, 3, (n, 3))
    lock_b = [0.0, np.pi] if proper else [np.pi / 2, -np.pi / 2]
    a[:100, 1] = np.where(np.arange(100) % 2 == 0, lock_b[0], lock_b[1])
    if proper:
        a[100:, 1] = rng.uniform(0.1, 3.0, n - 100)
    else:
        a[100:, 1] = rng.uniform(-1.4, 1.4, n - 100)
    m = de.from_euler_angles(conv, a)
    res = de.euler_decomposition(m, conv)
    assert np.all(res.status[:100] == "gimbal_lock")
    assert np.all(res.status[100:] == "regular")
    assert np.all(res.lock_combination[100:] == "") and np.isnan(res.lock_value[100:]).all()
    # A regular answer reports 0; a lock the residual its representative composes back with.
    assert np.all(res.residual[100:] == 0)
    rep = Rotation.from_euler(conv, res.angles[:100, 0]).as_matrix()
    assert np.allclose(res.residual[:100], np.abs(rep - m[:100]).max(axis=(1, 2)), rtol=0, atol=1e-15)
    assert np.all(res.residual[:100] < 1e-14)
    # The lock's combination of the generating angles is the value reported.
    comb = res.lock_combination[:100]
    assert set(comb) <= {"sum", "difference"}
    s = np.where(comb == "sum", 1.0, -1.0)
    assert np.max(angle_diff(a[:100, 0] + s * a[:100, 2], res.lock_value[:100])) < 1e-9
    # Both sets compose back; SciPy agrees away from the lock, and the plain function is SciPy's.
    for k in range(2):
        back = Rotation.from_euler(conv, res.angles[:, k]).as_matrix()
        assert np.max(np.abs(back - m)) < 1e-14
    ref = Rotation.from_matrix(m[100:]).as_euler(conv)
    assert np.max(angle_diff(res.angles[100:, 0], ref)) < 1e-10
    assert np.array_equal(de.euler_angles(m, conv), res.angles[:, 0])


def test_davenport_result_has_lock_fields():
    axes = [[0, 0, 1], [1, 0.3, 0], [0, 0, 1]]
    r = de.from_davenport_angles(axes, "intrinsic", [[0.4, 0.0, 0.3], [0.1, 0.7, 0.2]])
    res = de.davenport_angles(r, axes)
    assert list(res.status) == ["gimbal_lock", "regular"]
    assert res.lock_combination[0] == "sum" and abs(res.lock_value[0] - 0.7) < 1e-12
    assert np.isnan(res.lock_value[1]) and res.lock_combination[1] == ""


# --- (c) quaternions, Rotation objects, degrees -------------------------------------------------


def test_quaternions_rotations_and_degrees():
    r = Rotation.random(1000, random_state=6)
    m, q = r.as_matrix(), r.as_quat()
    qw = np.roll(q, 1, axis=1)  # [w, x, y, z]
    for conv in ("ZXZ", "xyz", "YZY", "zyx"):
        from_m = de.euler_angles(m, conv)
        from_q = de.euler_angles(q, conv)
        assert np.max(angle_diff(from_m, from_q)) < 1e-12
        assert np.array_equal(de.euler_angles(qw, conv, scalar_first=True), from_q)
        assert np.array_equal(de.euler_angles(r, conv), from_q)
        deg = de.euler_angles(r, conv, degrees=True)
        assert np.max(np.abs(deg - r.as_euler(conv, degrees=True))) < 1e-9
        assert np.array_equal(deg, np.degrees(from_q))
        back = de.from_euler_angles(conv, deg, degrees=True)
        assert np.max(np.abs(back - m)) < 1e-14
        qq = de.from_euler_angles(conv, deg, degrees=True, quaternion=True)
        ref = Rotation.from_euler(conv, deg, degrees=True).as_quat()
        assert np.max(np.minimum(np.abs(qq - ref), np.abs(qq + ref))) < 1e-14
        qs = de.from_euler_angles(conv, deg, degrees=True, quaternion=True, scalar_first=True)
        assert np.array_equal(qs, np.roll(qq, 1, axis=1))
    # A single Rotation, and the Rotation read through as_quat (never as_matrix).
    assert de.euler_angles(r[0], "ZXZ").shape == (3,)
    # A stack is read in place from SciPy's own array, single and N-d ones through as_quat():
    # the same answers, the same shapes, and SciPy's array untouched.
    stored = r._quat.copy()
    assert de._rotation_quaternions(r) is r._quat  # no copy of a stack
    assert de._rotation_quaternions(r[0]).shape == (4,)  # a single one: as_quat()
    stacks = [r, r[0], r[:1]]
    try:
        stacks.append(Rotation.from_quat(q.reshape(10, 100, 4)))  # N-d: SciPy >= 1.16
    except ValueError:
        pass
    for rr in stacks:
        want = de.euler_angles(rr.as_quat(), "zyx", both=True)
        assert np.array_equal(de.euler_angles(rr, "zyx", both=True), want, equal_nan=True)
        ours = de.davenport_angles(rr, [[0, 0, 1], [1, 0, 0], [0, 1, 0]])
        assert np.array_equal(ours.angles, de.davenport_angles(rr.as_quat(), np.eye(3)[[2, 0, 1]]).angles)
    assert np.array_equal(r._quat, stored)
    # Davenport angles of a quaternion stack (the library's quaternion kernels) equal those of
    # the single items, bit for bit: normalized, unit only within the tolerance, not finite.
    qq = q[:300].copy()
    qq[5] *= 1 + 1e-9
    qq[7, 1] = np.nan
    dav_axes = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.6, 0.8]]
    for sf, x in ((False, qq), (True, np.roll(qq, 1, axis=1))):
        stack = de.davenport_angles(x, dav_axes, scalar_first=sf)
        assert stack.status[7] == "invalid" and stack.status[5] != "invalid"
        for i in range(0, 300, 7):
            one = de.davenport_angles(x[i], dav_axes, scalar_first=sf)
            assert one.status == stack.status[i]
            assert np.array_equal(one.angles, stack.angles[i], equal_nan=True), i

    class OnlyQuat:
        def __init__(self, rr):
            self.rr = rr

        def as_quat(self):
            return self.rr.as_quat()

        def as_matrix(self):  # pragma: no cover - must not be called
            raise AssertionError("as_matrix called")

    assert np.array_equal(de.euler_angles(OnlyQuat(r), "ZXZ"), de.euler_angles(q, "ZXZ"))
    # Davenport with quaternions and degrees.
    axes = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]
    a = de.davenport_angles(q, axes, degrees=True)
    b = de.davenport_angles(m, axes)
    assert np.array_equal(a.status, b.status)
    ok = a.status != "unreachable"
    assert np.max(angle_diff(np.radians(a.angles[ok]), b.angles[ok])) < 1e-9


# --- (d) workers and pickling -----------------------------------------------------------------


def test_workers_are_capped_and_pools_reused():
    m = Rotation.random(20000, random_state=7).as_matrix()
    ref = de.euler_angles(m, "ZXZ")
    start = time.perf_counter()
    assert np.array_equal(de.euler_angles(m, "ZXZ", workers=10**6), ref)
    assert time.perf_counter() - start < 10
    assert de.MAX_WORKERS >= 1
    big = Rotation.random(9000, random_state=8).as_matrix()
    for w in (2, 16):
        de.euler_angles(big, "ZXZ", workers=w)  # the pool is built here, once
        start = time.perf_counter()
        for _ in range(50):
            de.euler_angles(big, "ZXZ", workers=w)
        per_call = (time.perf_counter() - start) / 50
        single = time.perf_counter()
        de.euler_angles(big, "ZXZ", workers=1)
        single = time.perf_counter() - single
        # No pool build per call: a cached pool costs at most a few times the work itself.
        assert per_call < 5 * single + 2e-3, (w, per_call, single)


def test_three_c_and_results_pickle():
    rb = de.ThreeC(
        [[40, 3.0], [-70, 1.0], [115, -2.0]],
        offsets=([10, -20, 5], [0.5, 0.0, -0.25]),
        limits=[{"angle": (-90, 90), "slide": (-10, 10)}, None, {"slide": (-5, 5)}],
        degrees=True,
    )
    back = pickle.loads(pickle.dumps(rb))
    assert back.description() == rb.description()
    poses = rb.forward(np.zeros((4, 3)) + [[10.0, 20, 30]], np.ones((4, 3)), degrees=True)
    a, b = rb.inverse(poses), back.inverse(poses)
    assert np.array_equal(a.angles, b.angles) and np.array_equal(a.reasons, b.reasons)
    res = pickle.loads(pickle.dumps(a))
    assert np.array_equal(res.angles, a.angles) and np.array_equal(res.status, a.status)
    e = de.euler_decomposition(Rotation.random(3, random_state=1), "ZXZ")
    assert np.array_equal(pickle.loads(pickle.dumps(e)).angles, e.angles)
    # The description is the robot-file form and builds the same robot.
    same = de.ThreeC.from_description(rb.description())
    assert np.array_equal(same.inverse(poses).slides, a.slides)
    # The library's RobotDescription reads it: its message names the first problem it meets.
    with pytest.raises(ValueError, match="robot description: invalid length 0, expected an array of length 3"):
        de.ThreeC.from_description({"links": [], "colour": "red"})
    with pytest.raises(ValueError, match="robot description: unknown field `colour`"):
        de.ThreeC.from_description(dict(rb.description(), colour="red"))


def test_robot_file(tmp_path):
    import json
    import pathlib
    import sys

    paper = pathlib.Path(__file__).resolve().parent.parent / "crates/dual-euler/examples/paper_3c.toml"
    e = np.array([[0, 0, -1, -115], [0, 1, 0, 25], [1, 0, 0, 85], [0, 0, 0, 1.0]])
    if sys.version_info >= (3, 11):
        rb = de.ThreeC.from_file(paper)
        ik = rb.inverse(e, degrees=True)
        assert ik.status == "regular"
        assert np.max(np.abs(np.sort(ik.angles[:, 0]) - [43.16, 136.84])) < 0.01
    f = tmp_path / "robot.json"
    f.write_text(json.dumps({"degrees": True, "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}],
                             "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]]}))
    assert de.ThreeC.from_file(f).inverse(e).status == "regular"


# --- (e) parity with the library ----------------------------------------------------------------


def test_dual_zxz_round_trip_and_lock():
    rng = np.random.default_rng(9)
    a = rng.uniform(-3, 3, (500, 3))
    a[:, 1] = rng.uniform(0.05, 3.0, 500)
    s = rng.uniform(-4, 4, (500, 3))
    t = de.from_dual_zxz_angles(a, s)
    res = de.dual_zxz_angles(t)
    assert np.all(res.status == "regular")
    assert np.max(angle_diff(res.angles[:, 0], a)) < 1e-9 and np.max(np.abs(res.slides[:, 0] - s)) < 1e-8
    for k in range(2):
        assert np.max(np.abs(de.from_dual_zxz_angles(res.angles[:, k], res.slides[:, k]) - t)) < 1e-12
    # The rotation part's angles are SciPy's ZXZ.
    ref = Rotation.from_matrix(t[:, :3, :3]).as_euler("ZXZ")
    assert np.max(angle_diff(res.angles[:, 0], ref)) < 1e-10
    # g = 0: a lock; b + d and sb + sd are determined.
    lock = de.dual_zxz_angles(de.from_dual_zxz_angles([0.3, 0.0, 0.4], [1.0, 2.0, 0.5]))
    assert lock.status == "gimbal_lock" and lock.lock_combination == "sum"
    assert abs(lock.lock_angle - 0.7) < 1e-12 and abs(lock.lock_slide - 1.5) < 1e-12
    assert not lock.coaxial
    assert np.allclose(de.from_dual_zxz_angles(lock.angles[0], lock.slides[0]),
                       de.from_dual_zxz_angles([0.3, 0.0, 0.4], [1.0, 2.0, 0.5]), atol=1e-12)


@pytest.mark.parametrize("order", ["intrinsic", "extrinsic"])
def test_davenport_composition_and_extrinsic_against_scipy(order):
    rng = np.random.default_rng(10)
    n1 = np.array([0.0, 0.0, 1.0])
    n2 = np.array([1.0, 0.0, 0.0])
    n3 = np.cross(n2, rng.normal(size=3))
    axes = np.array([n1, n2, n3 / np.linalg.norm(n3)])
    a = rng.uniform(-3, 3, (400, 3))
    ext = order == "extrinsic"
    m = de.from_davenport_angles(axes, order, a)
    assert np.max(np.abs(m - Rotation.from_davenport(axes, order, a).as_matrix())) < 1e-14
    deg = de.from_davenport_angles(axes, order, np.degrees(a), degrees=True)
    assert np.max(np.abs(deg - m)) < 1e-14
    res = de.davenport_angles(m, axes, order)
    assert np.all(np.isin(res.status, ["regular", "double_root"]))
    hit = np.minimum(angle_diff(res.angles[:, 0], a).max(axis=1), angle_diff(res.angles[:, 1], a).max(axis=1))
    assert np.max(hit) < 1e-8
    ref = Rotation.from_matrix(m).as_davenport(axes, order)
    hit = np.minimum(angle_diff(res.angles[:, 0], ref).max(axis=1), angle_diff(res.angles[:, 1], ref).max(axis=1))
    assert np.max(hit) < 1e-8


def test_screws_both_ways():
    rng = np.random.default_rng(11)
    a = rng.uniform(-3, 3, (300, 3))
    s = rng.uniform(-3, 3, (300, 3))
    t = de.from_screw_angles(a, s, LINES)
    res = de.screw_angles(t, LINES)
    assert np.all(res.status == "regular")
    for k in range(2):
        assert np.max(np.abs(de.from_screw_angles(res.angles[:, k], res.slides[:, k], LINES) - t)) < 1e-10
    found = [
        min(np.max(angle_diff(res.angles[i, k], a[i])) + np.max(np.abs(res.slides[i, k] - s[i])) for k in range(2))
        for i in range(300)
    ]
    assert max(found) < 1e-6
    assert np.all(res.free_slides == 0) and not res.angle_free.any()
    deg = de.screw_angles(t, LINES, degrees=True)
    assert np.array_equal(deg.angles, np.degrees(res.angles))


def test_three_c_base_tool_offsets_limits():
    rb = robot()
    rng = np.random.default_rng(12)
    a = rng.uniform(-170, 170, (300, 3))
    s = rng.uniform(-3, 3, (300, 3))
    poses = rb.forward(a, s, degrees=True)
    ik = rb.inverse(poses, degrees=True)
    assert np.all(ik.status == "regular") and ik.accepted.all()
    for k in range(2):
        assert np.max(np.abs(rb.forward(ik.angles[:, k], ik.slides[:, k], degrees=True) - poses)) < 1e-9
    found = [min(np.max(np.abs(ik.angles[i, k] - a[i])) for k in range(2)) for i in range(300)]
    assert max(found) < 1e-6
    # Limits: theta1 in [0, 180] deg keeps a solution of each pose at most; the others are
    # dropped with the library's reason.
    limited = de.ThreeC(
        [[40, 3.0], [-70, 1.0], [115, -2.0]],
        base=rb.description()["base"],
        tool=rb.description()["tool"],
        offsets=([10, -20, 5], [0.5, 0.0, -0.25]),
        limits=[{"angle": (0, 180)}, None, None],
        degrees=True,
    )
    lk = limited.inverse(poses, degrees=True)
    # The unlimited kind where a solution is kept, `outside_limits` where both are dropped.
    none_kept = ~lk.accepted.any(axis=-1)
    assert none_kept.any() and not none_kept.all()
    assert np.array_equal(lk.status, np.where(none_kept, "outside_limits", ik.status))
    th1 = lk.angles[..., 0]
    assert np.all((th1[lk.accepted] >= 0) & (th1[lk.accepted] <= 180))
    dropped = ~lk.accepted
    assert dropped.any()
    assert all(r.startswith("theta1 = ") and "outside [0, 180] deg" in r for r in lk.reasons[dropped])
    assert all(r is None for r in lk.reasons[lk.accepted])


def test_rates_both_ways_against_finite_differences():
    rng = np.random.default_rng(13)
    for conv in ("ZXZ", "xyz", "YXY"):
        a = rng.uniform(-2, 2, (200, 3))
        a[:, 1] = rng.uniform(0.3, 1.2, 200)
        rates = rng.normal(size=(200, 3))
        w = de.angular_velocity(a, rates, conv)
        h = 1e-6
        r0 = Rotation.from_euler(conv, a)
        r1 = Rotation.from_euler(conv, a + h * rates)
        fd = (r1 * r0.inv()).as_rotvec() / h
        assert np.max(np.abs(w - fd)) < 1e-5
        wb = de.angular_velocity(a, rates, conv, body=True)
        assert np.max(np.abs(wb - r0.inv().apply(w))) < 1e-12
        back = de.angle_rates(a, w, conv)
        assert np.all(back.status == "regular")
        assert np.max(np.abs(back.rates - rates)) < 1e-9
        d = de.angle_rates(np.degrees(a), np.degrees(w), conv, degrees=True)
        assert np.max(np.abs(d.rates - np.degrees(rates))) < 1e-7
    lock = de.angle_rates([0.2, 0.0, 0.3], [1.0, 0.0, 0.0], "ZXZ")
    assert lock.status == "singular" and abs(np.linalg.norm(lock.free) - 1) < 1e-12
    # Screws and the 3C robot: twists and joint rates both ways.
    ja, js = rng.uniform(-2, 2, (100, 3)), rng.uniform(-2, 2, (100, 3))
    ra, rs = rng.normal(size=(100, 3)), rng.normal(size=(100, 3))
    w, v = de.screw_twist(ja, js, ra, rs, LINES)
    back = de.screw_joint_rates(ja, js, w, v, LINES)
    ok = back.status == "regular"
    assert ok.mean() > 0.9
    assert np.max(np.abs(back.angle_rates[ok] - ra[ok])) < 1e-8
    assert np.max(np.abs(back.slide_rates[ok] - rs[ok])) < 1e-8
    rb = robot()
    w, v = rb.twist(np.degrees(ja), js, np.degrees(ra), rs, degrees=True)
    h = 1e-6
    p0 = rb.forward(ja, js)
    p1 = rb.forward(ja + h * ra, js + h * rs)
    fd_w = Rotation.from_matrix(p1[:, :3, :3] @ np.transpose(p0[:, :3, :3], (0, 2, 1))).as_rotvec() / h
    assert np.max(np.abs(np.radians(w) - fd_w)) < 1e-4
    # v is the velocity of the body point at the origin: p' - omega x p.
    fd_p = (p1[:, :3, 3] - p0[:, :3, 3]) / h
    assert np.max(np.abs(v - (fd_p - np.cross(fd_w, p0[:, :3, 3])))) < 1e-3
    back = rb.joint_rates(np.degrees(ja), js, w, v, degrees=True)
    ok = back.status == "regular"
    assert ok.mean() > 0.9
    assert np.max(np.abs(back.angle_rates[ok] - np.degrees(ra[ok]))) < 1e-6


def test_following_trajectories_through_locks_and_gaps():
    # ZXZ crossing b = 0 (a lock at the middle frame) and a + t past pi: continuous.
    t = np.linspace(-0.2, 0.2, 41)
    gen = np.stack([2.9 + 3 * t, t, 1.0 - t], axis=1)
    m = de.from_euler_angles("ZXZ", gen)
    res = de.follow_euler(m, "ZXZ", start=gen[0])
    assert res.status[20] == "gimbal_lock" and np.all(np.delete(res.status, 20) == "regular")
    assert np.max(np.abs(np.diff(res.angles, axis=0))) < 0.1
    for k in range(41):
        assert np.max(np.abs(de.from_euler_angles("ZXZ", res.angles[k]) - m[k])) < 1e-14
    # A gap: that frame is NaN and invalid, the others as without it.
    bad = m.copy()
    bad[10, 0, 0] = np.nan
    g = de.follow_euler(bad, "ZXZ", start=gen[0])
    assert g.status[10] == "invalid" and np.isnan(g.angles[10]).all()
    without = de.follow_euler(np.delete(m, 10, axis=0), "ZXZ", start=gen[0])
    assert np.array_equal(np.delete(g.angles, 10, axis=0), without.angles)
    # Several trajectories at once: (..., T, 3, 3).
    two = de.follow_euler(np.stack([m, m]), "ZXZ", start=np.degrees(gen[0]), degrees=True)
    assert two.angles.shape == (2, 41, 3) and np.allclose(np.radians(two.angles[1]), res.angles, atol=1e-12)
    with pytest.raises(ValueError, match=r"rotations\[1, 10\]: .*non-finite"):
        de.follow_euler(np.stack([m, bad]), "ZXZ", errors="raise")
    # Davenport, screws, 3C: the generating (continuous) motion is followed.
    axes = [[0, 0, 1], [1, 0.2, 0], [0.1, 1, 0.3]]
    tt = np.linspace(0, 1, 50)[:, None]
    a = np.hstack([4 * tt, 0.5 + 0 * tt, 2.5 + 2 * tt])
    fd = de.follow_davenport(de.from_davenport_angles(axes, "intrinsic", a), axes, start=a[0])
    assert np.max(np.abs(fd.angles - a)) < 1e-9
    s = np.hstack([tt, 0.5 + 0 * tt, -tt])
    fs = de.follow_screws(de.from_screw_angles(a, s, LINES), LINES, start=(a[0], s[0]))
    assert np.all(fs.status == "regular")
    assert np.max(np.abs(fs.angles - a)) < 1e-8 and np.max(np.abs(fs.slides - s)) < 1e-7
    rb = robot()
    deg = np.degrees(a) - [0, 0, 150]
    f3 = rb.follow(rb.forward(deg, s, degrees=True), start=(deg[0], s[0]), degrees=True)
    assert f3.found.all() and np.all(f3.status == "regular")
    assert np.max(np.abs(f3.angles - deg)) < 1e-6 and np.max(np.abs(f3.slides - s)) < 1e-7
