"""Issue 15, the rest: float32 through the library's f32 path, Tolerances, nearest_in_pose,
Rotation output and pickling of everything the package returns or takes.

Cases come from known answers (compose, then decompose); the status is asserted first; every
answer is composed back."""

import pickle

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de

LINES = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]
AXES = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]


def angle_diff(a, b):
    return np.abs((np.asarray(a, float) - np.asarray(b, float) + np.pi) % (2 * np.pi) - np.pi)


def robot(**kw):
    return de.ThreeC([[40, 3.0], [-70, 1.0], [115, -2.0]], offsets=([10, -20, 5], [0.5, 0.0, -0.25]),
                     degrees=True, **kw)


# --- float32 ----------------------------------------------------------------------------------


def test_float32_in_float32_out_everywhere():
    rng = np.random.default_rng(5)
    n = 50
    r = Rotation.random(n, random_state=6)
    m, q = r.as_matrix().astype(np.float32), r.as_quat().astype(np.float32)
    a = rng.uniform(-3, 3, (n, 3)).astype(np.float32)
    s = rng.uniform(-2, 2, (n, 3)).astype(np.float32)
    t = de.from_screw_angles(a, s, LINES)
    rb = robot()
    poses = rb.forward(a, s)
    outs = {
        "euler_angles": de.euler_angles(m, "ZXZ"),
        "euler_quat": de.euler_angles(q, "xyz", both=True),
        "euler_decomposition": de.euler_decomposition(m, "ZYX").angles,
        "from_euler": de.from_euler_angles("ZXZ", a),
        "from_euler_quat": de.from_euler_angles("ZXZ", a, quaternion=True),
        "davenport": de.davenport_angles(m, AXES).angles,
        "from_davenport": de.from_davenport_angles(AXES, "extrinsic", a),
        "dual_zxz": de.dual_zxz_angles(de.from_dual_zxz_angles(a, s)).slides,
        "from_dual_zxz": de.from_dual_zxz_angles(a, s),
        "screws": de.screw_angles(t, LINES).slides,
        "from_screws": t,
        "nearest": de.nearest_in_pose(t[:3], LINES).slides,
        "angular_velocity": de.angular_velocity(a, s, "ZXZ"),
        "angle_rates": de.angle_rates(a, s, axes=AXES).rates,
        "screw_twist": de.screw_twist(a, s, a, s, LINES)[1],
        "screw_joint_rates": de.screw_joint_rates(a, s, a, s, LINES).slide_rates,
        "follow_euler": de.follow_euler(m, "ZXZ").angles,
        "follow_davenport": de.follow_davenport(m, AXES).angles,
        "follow_screws": de.follow_screws(t, LINES).slides,
        "3c_forward": poses,
        "3c_inverse": rb.inverse(poses).slides,
        "3c_nearest": rb.nearest_in_pose(poses[:3]).angles,
        "3c_twist": rb.twist(a, s, a, s)[0],
        "3c_joint_rates": rb.joint_rates(a, s, a, s).angle_rates,
        "3c_follow": rb.follow(poses).angles,
    }
    for name, out in outs.items():
        assert out.dtype == np.float32, name
    # Mixed float32 and float64 per-item arguments, integers and lists compute in float64.
    assert de.from_dual_zxz_angles(a, s.astype(np.float64)).dtype == np.float64
    assert de.euler_angles(np.eye(3, dtype=np.int32), "ZXZ").dtype == np.float64
    # float16 is refused (test_surfaces.py), a big-endian float32 is float32.
    assert de.euler_angles(m.astype(">f4"), "ZXZ").dtype == np.float32
    assert de.euler_angles(r, "ZXZ").dtype == np.float64  # a Rotation's quaternions are float64


def entry_max(x, y):
    return np.abs(np.asarray(x, float) - np.asarray(y, float)).reshape(len(x), -1).max(axis=1)


def test_float32_accuracy_against_float64():
    """The README's f32 accuracy: the same float32 input decomposed in f32 and in f64.

    The bounds are the README's, the maxima of `scripts/f32_accuracy.py 1e6 1e5`, whose random
    rows draw from these generators: these 2e4 inputs are their first 2e4, so a bound fails only
    if the f32 path got less accurate on one of them (or the script's figures were not updated)."""
    r = Rotation.random(20000, random_state=11)
    for x in (r.as_matrix().astype(np.float32), r.as_quat().astype(np.float32)):
        for conv in ("ZXZ", "xyz"):
            d32 = de.euler_decomposition(x, conv)
            d64 = de.euler_decomposition(x.astype(np.float64), conv)
            assert np.all(d32.status == "regular") and np.all(d64.status == "regular")
            assert angle_diff(d32.angles, d64.angles).max() < 7.0e-7
            for k, bound in ((0, 7.9e-7), (1, 9.8e-7)):
                back = de.from_euler_angles(conv, d32.angles[:, k])
                assert back.dtype == np.float32
                ref = de.from_euler_angles(conv, d64.angles[:, k])
                assert entry_max(back, ref).max() < bound
    # Davenport and screws: every answer composes back to the f32 input.
    a = np.random.default_rng(3).uniform(-3, 3, (20000, 3))
    rr = de.from_davenport_angles(AXES, "intrinsic", a).astype(np.float32)
    d = de.davenport_angles(rr, AXES)
    assert set(np.unique(d.status)) <= {"regular", "double_root"}
    for k in range(2):
        assert entry_max(de.from_davenport_angles(AXES, "intrinsic", d.angles[:, k]), rr).max() < 1.3e-6
    s = np.random.default_rng(4).uniform(-2, 2, (20000, 3))
    t = de.from_screw_angles(a, s, LINES).astype(np.float32)
    g = de.screw_angles(t, LINES)
    assert set(np.unique(g.status)) <= {"regular", "double_root"}
    regular = g.status == "regular"
    for k in range(2):
        back = entry_max(de.from_screw_angles(g.angles[:, k], g.slides[:, k], LINES), t)
        assert back[regular].max() < 9.8e-6
        assert back.max() < 5.8e-4  # the double roots next to the reachability boundary


def test_float32_lock_threshold():
    """f32's gimbal_lock default is 16 eps = 1.9e-6: a middle angle of 1e-6..1.9e-6 is a lock in
    f32 and regular in f64 (3.6e-15); the lock's representative composes back within 2 sin b."""
    assert de.Tolerances().values(np.float32)["gimbal_lock"] == 16 * np.finfo(np.float32).eps
    for b in (1e-6, 1.5e-6, 1.8e-6):
        m = de.from_euler_angles("ZXZ", [0.3, b, 0.5]).astype(np.float32)
        r32, r64 = de.euler_decomposition(m, "ZXZ"), de.euler_decomposition(m.astype(float), "ZXZ")
        assert r32.status == "gimbal_lock" and r64.status == "regular"
        assert r32.lock_combination == "sum" and abs(r32.lock_value - 0.8) < 1e-6
        assert r32.angles[0, 2] == 0 and abs(r32.angles[0, 0] - 0.8) < 1e-6
        back = np.abs(de.from_euler_angles("ZXZ", r32.angles[0]).astype(float) - m).max()
        assert 0.4 * b < back < 2 * np.sin(0.25) * b + 1e-7  # 2 |sin(c / 2)| b
        # f64's regular answer composes back within the input's float32 rounding.
        assert np.abs(de.from_euler_angles("ZXZ", r64.angles[0]) - m).max() < 6e-8
    m = de.from_euler_angles("ZXZ", [0.3, 2.5e-6, 0.5]).astype(np.float32)
    assert de.euler_decomposition(m, "ZXZ").status == "regular"


def test_float32_gaps_and_defaults():
    m = Rotation.random(10, random_state=1).as_matrix().astype(np.float32)
    m[3, 0, 0] = np.nan
    res = de.euler_decomposition(m, "ZXZ")
    assert res.status[3] == "invalid" and np.isnan(res.angles[3]).all()
    assert np.all(res.status[np.arange(10) != 3] == "regular")
    with pytest.raises(ValueError, match=r"rotations\[3\]"):
        de.euler_angles(m, "ZXZ", errors="raise")
    # f32's own orthonormality default (1.2e-4) accepts what f64's (1e-6) refuses.
    off = np.eye(3) + np.diag([5e-5, 0, 0])
    assert de.euler_decomposition(off.astype(np.float32), "xyz").status == "regular"
    assert de.euler_decomposition(off, "xyz").status == "invalid"


# --- Tolerances -------------------------------------------------------------------------------


def test_tolerances_are_validated_used_and_pickle():
    tol = de.Tolerances(gimbal_lock=1e-3)
    assert tol.gimbal_lock == 1e-3 and tol.values()["parallel"] == np.sqrt(np.finfo(float).eps)
    assert tol.values(np.float32)["exact"] == pytest.approx(4096 * np.finfo(np.float32).eps)
    assert pickle.loads(pickle.dumps(tol)) == tol and hash(tol) == hash(de.Tolerances(gimbal_lock=1e-3))
    for bad in (-1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="tolerances: tolerance gimbal_lock"):
            de.Tolerances(gimbal_lock=bad)
    with pytest.raises(TypeError, match="unknown fields"):
        de.Tolerances(colour=1.0)
    with pytest.raises(TypeError, match="tolerances: expected a dual_euler.Tolerances"):
        de.euler_angles(np.eye(3), "ZXZ", tolerances={"gimbal_lock": 1.0})
    # A middle angle of 1e-4: regular by default, a gimbal lock with gimbal_lock = 1e-3.
    r = de.from_euler_angles("ZXZ", [0.3, 1e-4, 0.5])
    assert de.euler_decomposition(r, "ZXZ").status == "regular"
    locked = de.euler_decomposition(r, "ZXZ", tolerances=tol)
    assert locked.status == "gimbal_lock" and locked.lock_combination == "sum"
    assert abs(locked.lock_value - 0.8) < 1e-12
    # The SciPy threshold is the library's Tolerances::scipy.
    near = de.from_euler_angles("ZXZ", [0.3, 1e-8, 0.5])
    assert de.euler_decomposition(near, "ZXZ").status == "regular"
    assert de.euler_decomposition(near, "ZXZ", tolerances=de.Tolerances.scipy()).status == "gimbal_lock"
    # Orthonormality: a matrix off by 1e-5 is refused by default, accepted with 1e-4.
    off = np.eye(3) + np.diag([1e-5, 0, 0])
    assert de.davenport_angles(off, AXES).status == "invalid"
    loose = de.Tolerances(orthonormality=1e-4, determinant=1e-4)
    assert de.davenport_angles(off, AXES, tolerances=loose).status == "regular"
    t = np.eye(4)
    t[:3, :3] = off
    assert de.screw_angles(t, LINES).status == "invalid"
    assert de.screw_angles(t, LINES, tolerances=loose).status in de.KINDS
    assert de.dual_zxz_angles(t, tolerances=loose).status == "gimbal_lock"
    # Parallel axes: refused at the default sqrt(eps), accepted with parallel = 0.
    close = [[0, 0, 1], [1e-9, 0, 1], [1, 0, 0]]
    with pytest.raises(ValueError, match="parallel"):
        de.davenport_angles(np.eye(3), close)
    assert de.davenport_angles(np.eye(3), close, tolerances=de.Tolerances(parallel=0.0)).status in de.STATUSES
    # A robot keeps its tolerances through pickling.
    rb = robot(tolerances=loose)
    back = pickle.loads(pickle.dumps(rb))
    assert back.tolerances == loose
    pose = rb.forward([1.0, 2, 3], [0.1, 0.2, 0.3])
    pose[:3, :3] = pose[:3, :3] @ off
    assert robot().inverse(pose).status == "invalid"
    assert rb.inverse(pose).status != "invalid" and back.inverse(pose).status == rb.inverse(pose).status


# --- nearest in the pose metric ---------------------------------------------------------------


def test_nearest_in_pose_three_c_known_answer():
    # The library's documented case: links (0.1, 1), (0.2, 1), (0.3, 1) and the identity pose.
    rb = de.ThreeC([[0.1, 1], [0.2, 1], [0.3, 1]])
    ik = rb.inverse(np.eye(4))
    assert ik.status == "unreachable"
    fit = rb.nearest_in_pose(np.eye(4))
    assert fit.status == "unreachable" and not fit.exact and fit.at_slide_bound
    assert fit.length == 4.0
    back = rb.forward(fit.angles, fit.slides)
    assert np.abs(back - np.eye(4)).max() == pytest.approx(fit.residual)
    assert fit.residual < 1e-6 and fit.distance < 1e-6 < 0.2 < fit.orientation_first_distance
    # The orientation-first answer is off by 1.0 in the translation.
    first = rb.forward(ik.angles[0], ik.slides[0])
    assert abs(np.abs(first - np.eye(4)).max() - 1.0) < 1e-9
    # A tighter bound: the distance grows, the slides stay within it.
    tight = rb.nearest_in_pose(np.eye(4), max_slide=100)
    assert tight.at_slide_bound and np.abs(tight.slides).max() <= 100 * (1 + 1e-12)
    assert fit.distance < tight.distance < 1e-2
    # A reachable pose: the exact solution, distance 0 to rounding.
    pose = rb.forward([0.3, -1.0, 2.0], [0.5, 1.0, -0.5])
    exact = rb.nearest_in_pose(pose)
    assert exact.status == "regular" and exact.exact and exact.distance < 1e-12
    assert np.abs(rb.forward(exact.angles, exact.slides) - pose).max() < 1e-12
    with pytest.raises(ValueError, match="pose metric"):
        rb.nearest_in_pose(np.eye(4), length=-1.0)
    with pytest.raises(ValueError, match="pose metric"):
        rb.nearest_in_pose(np.eye(4), max_slide=0.0)


def test_nearest_in_pose_screws_stack_and_gap():
    rng = np.random.default_rng(2)
    a, s = rng.uniform(-3, 3, (20, 3)), rng.uniform(-2, 2, (20, 3))
    t = de.from_screw_angles(a, s, LINES)
    fit = de.nearest_in_pose(t, LINES, workers=2)
    assert np.all(fit.status != "invalid") and fit.exact.all()
    assert np.abs(de.from_screw_angles(fit.angles, fit.slides, LINES) - t).max() < 1e-11
    # Unreachable: perturb the rotation out of the reachable set (a boundary-crossing case is
    # not guaranteed, so only the invariant is checked: never farther than orientation first).
    bad = t.copy()
    bad[5, 0, 0] = np.nan
    g = de.nearest_in_pose(bad, LINES)
    assert g.status[5] == "invalid" and np.isnan(g.angles[5]).all()
    same = np.arange(20) != 5
    assert np.array_equal(g.angles[same], fit.angles[same])
    assert np.all(fit.distance <= fit.orientation_first_distance)
    deg = de.nearest_in_pose(t, LINES, degrees=True)
    assert np.allclose(np.radians(deg.angles), fit.angles, atol=1e-12)


# --- Rotation output --------------------------------------------------------------------------


def test_compositions_as_scipy_rotations():
    ang = np.random.default_rng(1).uniform(-3, 3, (30, 3))
    for conv in ("ZXZ", "xyz", "YXZ"):
        r = de.from_euler_angles(conv, ang, as_rotation=True)
        assert isinstance(r, Rotation) and len(r) == 30
        ref = Rotation.from_euler(conv, ang)
        assert (r.inv() * ref).magnitude().max() < 1e-14
        assert np.allclose(de.euler_angles(r, conv), ref.as_euler(conv), atol=1e-12)
    single = de.from_euler_angles("ZXZ", [10, 20, 30], degrees=True, as_rotation=True)
    assert single.single
    axes = np.eye(3)[[0, 1, 2]]
    rd = de.from_davenport_angles(axes, "intrinsic", ang, as_rotation=True)
    assert (rd.inv() * Rotation.from_davenport(axes, "intrinsic", ang)).magnitude().max() < 1e-14
    with pytest.raises(ValueError, match=r"angles\[1\]: .*non-finite"):
        de.from_euler_angles("ZXZ", [[0, 0, 0], [0, np.nan, 0]], as_rotation=True)


def test_scipy_is_not_imported_with_the_package():
    import subprocess
    import sys

    code = "import sys, dual_euler; print('scipy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# --- pickling ---------------------------------------------------------------------------------


def test_everything_returned_or_taken_pickles():
    rng = np.random.default_rng(9)
    r = Rotation.random(4, random_state=3)
    a, s = rng.uniform(-1, 1, (4, 3)), rng.uniform(-1, 1, (4, 3))
    t = de.from_screw_angles(a, s, LINES)
    rb = robot(tolerances=de.Tolerances(rank=1e-6))
    poses = rb.forward(a, s)
    objects = [
        de.euler_decomposition(r, "ZXZ"),
        de.davenport_angles(r, AXES),
        de.dual_zxz_angles(de.from_dual_zxz_angles(a, s)),
        de.screw_angles(t, LINES),
        de.nearest_in_pose(t[:2], LINES),
        de.angle_rates(a, s, "ZXZ"),
        de.screw_joint_rates(a, s, a, s, LINES),
        de.follow_euler(r.as_matrix(), "ZXZ"),
        de.follow_screws(t, LINES),
        rb.inverse(poses),
        rb.follow(poses),
        rb.nearest_in_pose(poses[:2]),
        rb.joint_rates(a, s, a, s),
        de.Tolerances(exact=1e-9),
        de.Tolerances.scipy(),
        rb,
        de.from_euler_angles("ZXZ", a, as_rotation=True),
    ]
    for obj in objects:
        back = pickle.loads(pickle.dumps(obj))
        assert type(back) is type(obj)
        if isinstance(obj, tuple):
            for x, y in zip(obj, back):
                assert np.array_equal(np.asarray(x), np.asarray(y), equal_nan=np.asarray(x).dtype.kind == "f")
        elif isinstance(obj, de.ThreeC):
            assert back.description() == obj.description() and back.tolerances == obj.tolerances
            assert np.array_equal(back.inverse(poses).angles, obj.inverse(poses).angles)
        elif isinstance(obj, Rotation):
            assert np.array_equal(back.as_quat(), obj.as_quat())
        else:
            assert back == obj
