"""Issue 31's singular families through the Python surface: each case composed from known joint
values, its status asserted first, then every answer composed back (the Rust side,
`crates/dual-euler/tests/singular_families.rs`, runs the families at size)."""

import numpy as np
import pytest

import dual_euler as de


def test_three_c_with_two_tiny_twists_is_exact():
    # The reproducer: unreachable, residual 4.9e-5, before the fold starts reached the
    # orientation's own uncertainty.
    robot = de.ThreeC([[-1.0903499929940317e-06, -2.061915568413629],
                       [1.1149670600873825e-06, 1.9147378631842615],
                       [-1.809028883203897, -0.8622771464609302]])
    th = [1.8514099278952614, 3.131497304520626, 0.5270357118664646]
    d = [-0.2554993731530404, -2.2192976431288325, 0.7538658997623742]
    pose = robot.forward(th, d)
    res = robot.inverse(pose)
    assert res.status in ("regular", "single", "double_root"), res.status
    for k in range(2):
        if res.accepted[k]:
            back = robot.forward(res.angles[k], res.slides[k])
            assert np.abs(back - pose).max() < 1e-10
    follow = robot.follow(pose[None], start=(th, d))
    assert follow.status[0] != "unreachable"
    assert np.abs(robot.forward(follow.angles[0], follow.slides[0]) - pose).max() < 1e-10


@pytest.mark.parametrize("middle", [1e-9, 3e-8, 9e-8])
def test_scipy_preset_lock_reports_its_residual(middle):
    # Tolerances.scipy() accepts a lock within 1e-7 of it: the answer is the lock, its residual
    # the one its representative composes back with (it was 0.0).
    r = de.from_euler_angles("ZXZ", [0.3, middle, 0.5])
    res = de.euler_decomposition(r, "ZXZ", tolerances=de.Tolerances.scipy())
    assert res.status == "gimbal_lock"
    back = de.from_euler_angles("ZXZ", res.angles[0])
    measured = np.abs(back - r).max()
    assert measured > 0.0
    assert res.residual == pytest.approx(measured, rel=1e-6, abs=1e-15)
    assert res.residual <= 4 * 1e-7 + 1e-12


def test_loosened_lock_davenport_and_follow_are_never_unreachable():
    axes = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    tol = de.Tolerances(gimbal_lock=1e-7)
    middle = 1e-10 * np.arange(-200, 201) ** 2 / 4
    angles = np.stack([0.3 + 0 * middle, middle, -0.2 + 0 * middle], axis=1)
    r = de.from_davenport_angles(axes, "intrinsic", angles)
    res = de.davenport_angles(r, axes, tolerances=tol)
    assert "unreachable" not in set(res.status)
    assert "gimbal_lock" in set(res.status)
    locks = res.status == "gimbal_lock"
    assert (res.residual[locks & (middle > 1e-12)] > 0).all()
    for a, rot in zip(res.angles[:, 0], r):
        assert np.abs(de.from_davenport_angles(axes, "intrinsic", a) - rot).max() <= 4e-7 + 1e-12
    follow = de.follow_davenport(r, axes, tolerances=tol)
    assert "unreachable" not in set(follow.status)


def test_follow_screws_stays_on_a_path_through_a_near_lock():
    # Lines 1 and 3 parallel through different points: a lock at a2 = 0. The path passes 1e-8
    # from it at frame 100; the follower took slides 0.26 and more off the path there.
    lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0.3], [0.5, 0.2, 0]), ([0, 0, 1], [0.3, -1, 0])]
    s = (np.arange(201) - 100) / 100.0
    angles = np.stack([0.4 + s, 1e-8 + 0.5 * s * s, -1.2 + 0.7 * s], axis=1)
    slides = np.stack([1.0 + 0.5 * s, -0.3 + s, 0.8 - 0.4 * s], axis=1)
    t = de.from_screw_angles(angles, slides, lines)
    res = de.follow_screws(t, lines, (angles[0], slides[0]))
    assert "unreachable" not in set(res.status)
    assert np.abs(res.slides - slides).max() < 0.05
    back = de.from_screw_angles(res.angles, res.slides, lines)
    assert np.abs(back - t).max() < 1e-9
