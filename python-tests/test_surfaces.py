"""What the Python surface says (issue 31): the 3C robot's status when the joint limits drop
every solution, SciPy's ``workers`` convention, and the dtypes a call runs in."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de
from dual_euler._args import _workers

# The robot of the ThreeC docstring with every joint limited: angles in [0, 90] deg, slides in
# [0, 5].
LINKS = [[-30, 35], [70, 0], [0, 30]]
LIMITS = [{"angle": (0, 90), "slide": (0, 5)}] * 3
INSIDE = ([45.0, 40.0, 30.0], [1.0, 2.0, 3.0])
# theta1 = -45 deg breaks its limit in one solution; which slides and angles the other solution
# has is checked below against the unlimited robot (both must break a limit).
OUTSIDE = ([-45.0, -40.0, -30.0], [-1.0, -2.0, -3.0])


def robots():
    free = de.ThreeC(LINKS, degrees=True)
    limited = de.ThreeC(LINKS, degrees=True, limits=LIMITS)
    return free, limited


def within(angles, slides):
    a = (np.asarray(angles) + 180) % 360 - 180  # the joint range [-180, 180)
    s = np.asarray(slides)
    return bool(np.all((a >= 0) & (a <= 90)) and np.all((s >= 0) & (s <= 5)))


def test_three_c_inverse_outside_limits():
    free, limited = robots()
    pose = free.forward(*OUTSIDE, degrees=True)
    # The pose is reachable: two exact solutions, each breaking some limit.
    ik_free = free.inverse(pose, degrees=True)
    assert ik_free.status == "regular"
    for k in range(2):
        assert np.allclose(free.forward(ik_free.angles[k], ik_free.slides[k], degrees=True), pose, atol=1e-9)
        assert not within(ik_free.angles[k], ik_free.slides[k])
    ik = limited.inverse(pose, degrees=True)
    assert ik.accepted.tolist() == [False, False]
    assert all(isinstance(r, str) and "outside" in r for r in ik.reasons)
    assert ik.status == "outside_limits"
    assert "outside_limits" in de.STATUSES
    # Stacks say it per item, and float32 as float64.
    stack = np.stack([pose, limited.forward(*INSIDE, degrees=True)])
    assert limited.inverse(stack, degrees=True).status.tolist() == ["outside_limits", "regular"]
    assert limited.inverse(stack.astype(np.float32), degrees=True).status.tolist() == [
        "outside_limits",
        "regular",
    ]


def test_three_c_inverse_inside_limits():
    _, limited = robots()
    pose = limited.forward(*INSIDE, degrees=True)
    ik = limited.inverse(pose, degrees=True)
    assert ik.status == "regular"
    assert ik.accepted.any()
    for k in np.flatnonzero(ik.accepted):
        assert within(ik.angles[k], ik.slides[k])
        back = limited.forward(ik.angles[k], ik.slides[k], degrees=True)
        assert np.abs(back - pose).max() < 1e-9
    # The joints the pose was built from are among the accepted solutions.
    assert any(
        np.allclose(ik.angles[k], INSIDE[0]) and np.allclose(ik.slides[k], INSIDE[1])
        for k in np.flatnonzero(ik.accepted)
    )


def test_three_c_follow_outside_limits():
    _, limited = robots()
    inside = limited.forward(*INSIDE, degrees=True)
    outside = limited.forward(*OUTSIDE, degrees=True)
    res = limited.follow(np.stack([inside, outside, inside]), degrees=True)
    assert res.found.tolist() == [True, False, True]
    assert res.status.tolist() == ["regular", "outside_limits", "regular"]
    assert np.isnan(res.angles[1]).all()
    for i in (0, 2):
        back = limited.forward(res.angles[i], res.slides[i], degrees=True)
        assert np.abs(back - inside).max() < 1e-9


# --- workers ---------------------------------------------------------------------------------

def batch(n=10000):
    # More than one native range (4096 items), so that threads could be used.
    return Rotation.random(n, random_state=5).as_matrix()


def test_workers_negative_is_scipy_convention():
    m = batch()
    one = de.euler_decomposition(m, "ZXZ", workers=1)
    for w in (-1, -2, -3, np.int64(-2), -(2**70)):
        got = de.euler_decomposition(m, "ZXZ", workers=w)
        assert np.array_equal(got.angles, one.angles, equal_nan=True), w
        assert np.array_equal(got.status, one.status), w
    # The counts: -k is all cores but k - 1, at least 1 (as scipy.fft), larger counts capped.
    assert _workers(-1) == de.MAX_WORKERS
    assert _workers(-2) == max(1, de.MAX_WORKERS - 1)
    assert _workers(-de.MAX_WORKERS - 5) == 1
    assert _workers(3) == min(3, de.MAX_WORKERS)


def test_workers_zero_raises():
    m = batch(10)
    with pytest.raises(ValueError, match="zero"):
        de.euler_angles(m, "ZXZ", workers=0)
    _, limited = robots()
    with pytest.raises(ValueError, match="workers.*zero"):
        limited.inverse(limited.forward(*INSIDE, degrees=True), workers=0)


def test_workers_huge_is_capped():
    m = batch()
    one = de.euler_angles(m, "ZXZ", workers=1)
    for w in (2**70, 2**63, 10**6):
        assert np.array_equal(de.euler_angles(m, "ZXZ", workers=w), one, equal_nan=True), w
    assert _workers(2**70) == de.MAX_WORKERS


def test_workers_not_an_integer_raises():
    for w in (1.5, True, "2", None):
        with pytest.raises(ValueError, match="workers: expected an integer"):
            de.euler_angles(batch(3), "ZXZ", workers=w)


# --- dtypes ----------------------------------------------------------------------------------

def test_big_endian_float32_runs_float32():
    m = batch(50).astype(np.float32)
    big = m.astype(">f4")
    assert big.dtype.byteorder == ">"
    ref = de.euler_angles(m, "ZXZ")
    assert ref.dtype == np.float32
    got = de.euler_angles(big, "ZXZ")
    assert got.dtype == np.float32
    assert np.array_equal(got, ref)
    # A two-argument composition and the robot take the same path.
    a, s = ref, ref[:, ::-1].copy()
    ref2 = de.from_dual_zxz_angles(a, s)
    got2 = de.from_dual_zxz_angles(a.astype(">f4"), s.astype(">f4"))
    assert ref2.dtype == got2.dtype == np.float32
    assert np.array_equal(got2, ref2)
    _, limited = robots()
    poses = limited.forward(*INSIDE, degrees=True).astype(np.float32)
    ik_ref = limited.inverse(poses)
    ik = limited.inverse(poses.astype(">f4"))
    assert ik.angles.dtype == np.float32
    assert np.array_equal(ik.angles, ik_ref.angles, equal_nan=True)


def test_big_endian_float64_runs_float64():
    m = batch(50)
    got = de.euler_angles(m.astype(">f8"), "ZXZ")
    assert got.dtype == np.float64
    assert np.array_equal(got, de.euler_angles(m, "ZXZ"))


def test_float16_raises():
    m = batch(5).astype(np.float16)
    with pytest.raises(TypeError, match="rotations: dtype float16") as e:
        de.euler_angles(m, "ZXZ")
    assert "float32 or float64" in str(e.value) and "tolerances=" in str(e.value)
    with pytest.raises(TypeError, match="float16"):
        de.from_euler_angles("ZXZ", np.zeros(3, np.float16))
    with pytest.raises(TypeError, match="links: dtype float16"):
        de.ThreeC(np.array(LINKS, np.float16), degrees=True)


def test_integers_and_longdouble_run_float64():
    # Integers are exact in float64; longdouble is rounded to float64 (within every float64
    # tolerance) and the answer's dtype says float64.
    eye = np.eye(3, dtype=np.int32)
    assert de.euler_decomposition(eye, "ZXZ").status == "gimbal_lock"
    m = batch(20)
    got = de.euler_angles(m.astype(np.longdouble), "ZXZ")
    assert got.dtype == np.float64
    assert np.array_equal(got, de.euler_angles(m, "ZXZ"))


def test_davenport_first_set_is_scipys():
    # Issue 31 item 5: SciPy's set was our second for Tait-Bryan axes (ZXY).
    from scipy.spatial.transform import Rotation

    r = Rotation.from_euler("ZXY", [0.1, 0.2, 0.3])
    axes = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    res = de.davenport_angles(r.as_matrix(), axes)
    assert res.status == "regular"
    np.testing.assert_allclose(res.angles[0], [0.1, 0.2, 0.3], atol=1e-12)
    # Every consecutive-orthogonal axis triple SciPy accepts, both orders: our first set is
    # SciPy's (away from its range's ends, where either is SciPy's up to rounding).
    rng = np.random.default_rng(31)
    compared = 0
    for k in range(400):
        n1 = rng.normal(size=3)
        n1 /= np.linalg.norm(n1)
        n2 = np.cross(n1, rng.normal(size=3))
        n2 /= np.linalg.norm(n2)
        n3 = np.cross(n2, rng.normal(size=3))
        n3 /= np.linalg.norm(n3)
        if k % 4 == 0:
            # Basis axes, proper and Tait-Bryan (random proper axes are SciPy's own noise:
            # its offset's sign is that of a rounded n1.(n1 x n2)).
            e = np.eye(3)
            i, j = rng.choice(3, 2, replace=False)
            n1, n2 = e[i], e[j]
            n3 = n1 if k % 8 == 0 else e[3 - i - j]
        ax = np.array([n1, n2, n3])
        rot = Rotation.random(random_state=k)
        for order in ("intrinsic", "extrinsic"):
            ours = de.davenport_angles(rot.as_matrix(), ax, order)
            assert ours.status == "regular"
            theirs = rot.as_davenport(ax, order)
            gap = np.abs(np.angle(np.exp(1j * (ours.angles[0] - theirs)))).max()
            other = np.abs(np.angle(np.exp(1j * (ours.angles[1] - theirs)))).max()
            if min(gap, other) > 1e-9:
                continue  # SciPy's own middle-angle edge
            assert gap < 1e-9, (k, order, ours.angles, theirs)
            compared += 1
    assert compared > 700
