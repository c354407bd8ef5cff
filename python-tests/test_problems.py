"""The registry's functions (dual_euler/_problems.py, python/src/problems.rs): known answers
(random angles and slides composed with the package's compose functions, then decomposed by
description: the kind first, then composed back and compared with the input), invalid items,
bad descriptions, trajectories, and the table's generated functions."""

import doctest
import inspect
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de
from dual_euler import _native, _problems

RNG = np.random.default_rng(27)
LINES = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]
LINE_DESCRIPTION = [{"direction": d, "point": p} for d, p in LINES]
LINKS = [[0.7, 3.0], [-1.2, 1.0], [2.0, -2.0]]


def angles(n, middle=(0.3, 2.8)):
    a = RNG.uniform(-3.0, 3.0, (n, 3))
    a[:, 1] = RNG.uniform(*middle, n)
    return a


def test_every_registry_problem_is_listed_and_the_record_is_named():
    assert de.PROBLEMS == ("euler", "davenport", "dual_zxz", "screw", "ik3c", "kappa")
    layout = _native.PROBLEM_RECORD
    for f in ("angles", "slides", "residual", "lock_combination", "lock_value", "free_slides",
              "other_angles", "other_slides", "other_residual", "angle_free", "exact_count"):
        assert f in layout
    assert set(_native.PROBLEM_ANGLE_FIELDS) == {"angles", "lock_value", "other_angles"}
    # The record's fields; the Jacobian's come from their own record (test_jacobians.py).
    jacobian = {"jacobian", "covariance", "conditioning", "adequate"}
    assert set(de.ProblemResult._fields) - {"status", "other"} - jacobian <= set(layout)


@pytest.mark.parametrize("seq", ["ZXZ", "XYZ", "zyx", "yxy"])
def test_euler_known_answers(seq):
    a = angles(500)
    r = de.from_euler_angles(seq, a)
    res = de.decompose(r, {"problem": "euler", "convention": seq})
    assert np.all(res.status == "regular")
    assert res.angles.shape == (500, 2, 3) and np.all(res.slides == 0)
    assert np.all(res.exact_count == 2)
    for k in range(2):
        assert np.max(np.abs(de.from_euler_angles(seq, res.angles[:, k]) - r)) < 1e-13
    # The same answers as the specialized function (its vector kernels: to rounding).
    both = de.euler_angles(r, seq, both=True)
    assert np.max(np.abs(both - res.angles)) < 1e-12
    # Quaternions, scalar first or last, and SciPy rotations are inputs too.
    q = Rotation.from_matrix(r)
    assert np.all(de.decompose(q, {"problem": "euler", "convention": seq}).status == "regular")
    wxyz = np.roll(q.as_quat(), 1, axis=-1)
    again = de.decompose(wxyz, {"problem": "euler", "convention": seq}, scalar_first=True)
    assert np.max(np.abs(again.angles - res.angles)) < 1e-12


def test_euler_gimbal_lock_and_degrees():
    r = de.from_euler_angles("ZXZ", [0.4, 0.0, 0.3])
    res = de.decompose(r, {"problem": "euler", "convention": "ZXZ"})
    assert res.status == "gimbal_lock" and res.lock_combination == "sum"
    assert abs(res.lock_value - 0.7) < 1e-12
    deg = de.decompose(r, {"problem": "euler", "convention": "ZXZ"}, True)
    assert np.allclose(deg.angles, np.degrees(res.angles), rtol=0, atol=1e-12)
    assert abs(deg.lock_value - np.degrees(0.7)) < 1e-10
    assert deg.residual == res.residual  # not an angle: unchanged


@pytest.mark.parametrize("order", ["intrinsic", "extrinsic"])
def test_davenport_known_answers(order):
    axes = [[0, 0, 1], [1, 0.3, 0], [0.2, 1, 0.4]]
    a = angles(300, (0.5, 2.0))
    r = de.from_davenport_angles(axes, order, a)
    d = {"problem": "davenport", "axes": axes, "extrinsic": order == "extrinsic"}
    res = de.decompose(r, d)
    assert np.all(np.isin(res.status, ["regular", "unreachable"]))
    ok = res.status == "regular"
    assert ok.mean() > 0.9
    for k in range(2):
        back = de.from_davenport_angles(axes, order, res.angles[ok, k])
        assert np.max(np.abs(back - r[ok])) < 1e-12
    ref = de.davenport_angles(r, axes, order)
    assert np.array_equal(ref.status, res.status)
    assert np.max(np.abs(ref.angles - res.angles)) < 1e-12


def test_dual_zxz_known_answers():
    a, s = angles(300), RNG.uniform(-2, 2, (300, 3))
    t = de.from_dual_zxz_angles(a, s)
    res = de.decompose(t, {"problem": "dual_zxz"})
    assert np.all(res.status == "regular")
    for k in range(2):
        assert np.max(np.abs(de.from_dual_zxz_angles(res.angles[:, k], res.slides[:, k]) - t)) < 1e-12


def test_screw_known_answers():
    a, s = angles(300), RNG.uniform(-2, 2, (300, 3))
    t = de.from_screw_angles(a, s, LINES)
    res = de.decompose(t, {"problem": "screw", "lines": LINE_DESCRIPTION})
    assert np.all(np.isin(res.status, ["regular", "single"]))
    assert np.max(np.abs(de.from_screw_angles(res.angles[:, 0], res.slides[:, 0], LINES) - t)) < 1e-9
    # The specialized function's answers (its second slot is a single answer's other root).
    ref = de.screw_angles(t, LINES)
    assert np.array_equal(ref.status, res.status)
    assert np.max(np.abs(ref.angles[:, 0] - res.angles[:, 0])) < 1e-12


def test_ik3c_known_answers_from_a_robot_or_its_description():
    robot = de.ThreeC(LINKS)
    a, s = angles(200), RNG.uniform(-2, 2, (200, 3))
    poses = robot.forward(a, s)
    for described in (robot, robot.description()):
        res = de.decompose(poses, {"problem": "ik3c", "robot": described})
        assert np.all(res.status == "regular")
        for k in range(2):
            assert np.max(np.abs(robot.forward(res.angles[:, k], res.slides[:, k]) - poses)) < 1e-9
    ref = robot.inverse(poses)
    assert np.max(np.abs(ref.angles - res.angles)) < 1e-12


def test_float32_runs_in_float32():
    a = angles(50)
    r = de.from_euler_angles("ZXZ", a).astype(np.float32)
    res = de.decompose(r, {"problem": "euler", "convention": "ZXZ"})
    assert res.angles.dtype == np.float32 and np.all(res.status == "regular")
    assert np.max(np.abs(de.from_euler_angles("ZXZ", res.angles[:, 0]) - r)) < 1e-5


def test_invalid_items_are_nan_and_raise_names_the_first():
    r = de.from_euler_angles("ZXZ", angles(5))
    r[2, 0, 0] = np.nan
    r[4] *= 2
    d = {"problem": "euler", "convention": "ZXZ"}
    res = de.decompose(r, d, workers=2)
    assert list(res.status) == ["regular", "regular", "invalid", "regular", "invalid"]
    assert np.all(np.isnan(res.angles[2])) and res.lock_combination[2] == ""
    with pytest.raises(ValueError, match=r"^rotations\[2\]: .*non-finite"):
        de.decompose(r, d, errors="raise")
    with pytest.raises(ValueError, match=r"^the rigid motion: .*homogeneous"):
        de.decompose(np.eye(4) * 2, {"problem": "dual_zxz"}, errors="raise")


def test_many_items_in_threads_as_in_one():
    a, s = angles(10000), RNG.uniform(-2, 2, (10000, 3))
    t = de.from_screw_angles(a, s, LINES)
    d = {"problem": "screw", "lines": LINE_DESCRIPTION}
    one, many = de.decompose(t, d), de.decompose(t, d, workers=-1)
    assert np.array_equal(one.angles, many.angles) and np.array_equal(one.status, many.status)


def test_bad_descriptions_are_refused_by_name():
    r = np.eye(3)
    with pytest.raises(ValueError, match="unknown variant `eulr`"):
        de.decompose(r, {"problem": "eulr", "convention": "ZXZ"})
    with pytest.raises(ValueError, match="unknown field `order`"):
        de.decompose(r, {"problem": "euler", "convention": "ZXZ", "order": "i"})
    with pytest.raises(ValueError, match="missing field `convention`"):
        de.decompose(r, {"problem": "euler"})
    with pytest.raises(ValueError, match=r"description \(euler\)|convention"):
        de.decompose(r, {"problem": "euler", "convention": "ZZX"})
    with pytest.raises(ValueError, match="unknown field `colour`"):
        robot = dict(de.ThreeC(LINKS).description(), colour="red")
        de.decompose(np.eye(4), {"problem": "ik3c", "robot": robot})
    with pytest.raises(ValueError, match="description.*parallel"):
        de.decompose(np.eye(3), {"problem": "davenport", "axes": [[0, 0, 1], [0, 0, 1], [1, 0, 0]]})
    with pytest.raises(TypeError, match="description: expected a dict"):
        de.decompose(r, ["euler"])
    # A rotation problem reads rotations: a rigid motion is refused as its shape is.
    with pytest.raises(ValueError, match="ambiguous"):
        de.decompose(np.eye(4), {"problem": "euler", "convention": "ZXZ"})
    # The JSON text of a description is a description too.
    text = json.dumps({"problem": "euler", "convention": "ZXZ"})
    assert de.decompose(r, text).status == "gimbal_lock"


def test_follow_euler_and_screws_as_the_specialized_followers():
    t = np.linspace(0, 6, 40)
    a = np.stack([t, 0.5 + 0 * t, -t], axis=1)
    r = de.from_euler_angles("ZXZ", a)
    res = de.follow(r, {"problem": "euler", "convention": "ZXZ"})
    ref = de.follow_euler(r, "ZXZ")
    assert np.allclose(res.angles, ref.angles, rtol=0, atol=1e-12)
    assert np.allclose(res.angles, a, atol=1e-9) and np.all(res.found)
    deg = de.follow(r, {"problem": "euler", "convention": "ZXZ"}, degrees=True)
    assert np.allclose(deg.angles, np.degrees(res.angles), atol=1e-9)

    tt = np.linspace(0, 1, 11)[:, None]
    a, s = np.hstack([3 * tt, 1 - tt, 2.9 + tt]), np.hstack([tt, 0.5 + 0 * tt, -tt])
    m = de.from_screw_angles(a, s, LINES)
    d = {"problem": "screw", "lines": LINE_DESCRIPTION}
    res = de.follow(m, d, (a[0], s[0]))
    ref = de.follow_screws(m, LINES, (a[0], s[0]))
    assert np.allclose(res.angles, a) and np.allclose(res.slides, s)
    assert np.allclose(res.angles, ref.angles, atol=1e-12)
    # An invalid frame is NaN; the next follows the last valid one.
    bad = m.copy()
    bad[4, 0, 0] = np.nan
    res = de.follow(bad, d, (a[0], s[0]))
    assert res.status[4] == "invalid" and np.all(np.isnan(res.angles[4]))
    assert np.allclose(np.delete(res.angles, 4, axis=0), np.delete(a, 4, axis=0))
    # Chunks: the carry seeds the next chunk.
    first = de.follow(m[:5], d, (a[0], s[0]))
    rest = de.follow(m[5:], d, seed=first.carry)
    assert np.allclose(np.concatenate([first.angles, rest.angles]), a)


def test_follow_a_robot_within_its_limits():
    robot = de.ThreeC(LINKS, limits=[{"angle": (-1.0, 1.0)}, None, None])
    t = np.linspace(0, 0.9, 10)[:, None]
    a, s = np.hstack([4 * t - 2, 1 - t, 2.9 + t]), np.hstack([t, 0.5 + 0 * t, -t])
    poses = robot.forward(a, s)
    res = de.follow(poses, {"problem": "ik3c", "robot": robot})
    ref = robot.follow(poses)
    assert np.array_equal(res.found, ref.found) and not res.found.all()
    assert np.array_equal(res.status, ref.status)
    assert np.allclose(res.angles, ref.angles, equal_nan=True, atol=1e-12)


def test_the_table_generates_the_functions_with_signatures_and_examples():
    for entry in _problems._TABLE:
        f = getattr(de, entry.name)
        assert f.__module__ == "dual_euler" and f.__name__ == entry.name
        params = inspect.signature(f).parameters
        assert list(params)[: 1 + len(entry.arguments)] == ["inputs", *entry.arguments]
        for name in ("errors", "tolerances", "scalar_first"):
            assert params[name].kind is inspect.Parameter.KEYWORD_ONLY
        tests = doctest.DocTestFinder().find(f, entry.name, globs={})
        runner = doctest.DocTestRunner()
        for t in tests:
            runner.run(t)
        failed, attempted = runner.summarize(verbose=False)
        assert attempted >= 3 and failed == 0, entry.name
    with pytest.raises(TypeError):
        de.decompose(np.eye(3), {"problem": "dual_zxz"}, False, 1)  # options are keyword-only


def test_a_table_entry_of_one_problem_makes_its_description_from_its_arguments():
    entry = _problems._Entry(
        name="screws_about",
        problem="screw",
        arguments=("lines",),
        describe=lambda lines: {"lines": [{"direction": d, "point": p} for d, p in lines]},
        input="motion",
        result="record",
        doc=">>> 1\n1",
        native="decompose",
    )
    f = _problems._make(entry)
    assert list(inspect.signature(f).parameters)[:3] == ["inputs", "lines", "degrees"]
    a, s = angles(20), RNG.uniform(-2, 2, (20, 3))
    t = de.from_screw_angles(a, s, LINES)
    res = f(t, LINES, True)
    ref = de.decompose(t, {"problem": "screw", "lines": LINE_DESCRIPTION}, degrees=True)
    assert np.array_equal(res.angles, ref.angles) and np.array_equal(res.status, ref.status)
    wrong = _problems._make(entry._replace(input="rotation") if hasattr(entry, "_replace")
                            else _problems._Entry(**{**entry.__dict__, "input": "rotation"}))
    with pytest.raises(ValueError, match="internal: screws_about decomposes motion"):
        wrong(t, LINES)


def _kappa_compose(settings, alpha):
    """R_z(omega) R_k(kappa) R_z(phi), k = (0, sin alpha, cos alpha): SciPy's rotations."""
    k = np.array([0.0, np.sin(alpha), np.cos(alpha)])
    om, ka, ph = settings.T
    return (Rotation.from_rotvec(om[:, None] * [0, 0, 1]) * Rotation.from_rotvec(ka[:, None] * k)
            * Rotation.from_rotvec(ph[:, None] * [0, 0, 1]))


@pytest.mark.parametrize("alpha_deg", [50.0, 30.0, 75.0])
def test_kappa_known_answers_and_the_closed_form(alpha_deg):
    alpha = np.radians(alpha_deg)
    s = RNG.uniform(-3.0, 3.0, (400, 3))
    r = _kappa_compose(s, alpha)
    res = de.kappa_angles(r, alpha)
    assert np.all(res.status == "regular")
    # |kappa| from the phi axis's tilt alone: 2 asin(sin(chi / 2) / sin alpha).
    chi = np.arccos(np.clip(r.apply([0, 0, 1])[:, 2], -1, 1))
    oracle = 2 * np.arcsin(np.minimum(np.sin(chi / 2) / np.sin(alpha), 1))
    assert np.max(np.abs(np.abs(res.angles[:, :, 1]) - oracle[:, None])) < 1e-6
    for k in range(2):
        back = _kappa_compose(res.angles[:, k], alpha)
        assert np.max(np.abs(back.as_matrix() - r.as_matrix())) < 1e-12
    # The known settings are one of the two.
    d = np.abs(np.angle(np.exp(1j * (res.angles - s[:, None, :])))).max(axis=2).min(axis=1)
    assert np.max(d) < 1e-9
    # degrees=True: alpha in degrees in, the settings in degrees out (SciPy's habit).
    deg = de.kappa_angles(r, alpha_deg, True)
    assert np.max(np.abs(deg.angles - np.degrees(res.angles))) < 1e-9


def test_kappa_lock_reach_and_a_bad_alpha():
    alpha = np.radians(50)
    lock = _kappa_compose(np.array([[0.4, 0.0, 0.7]]), alpha)
    res = de.kappa_angles(lock, alpha)
    assert res.status[0] == "gimbal_lock" and res.lock_combination[0] == "sum"
    assert abs(res.lock_value[0] - 1.1) < 1e-12
    far = Rotation.from_rotvec([[np.radians(101), 0, 0], [np.radians(130), 0, 0]])
    res = de.kappa_angles(far, alpha)
    assert list(res.status) == ["unreachable", "unreachable"]
    assert np.all(res.residual > 0)
    with pytest.raises(ValueError, match="kappa alpha = 0 is outside"):
        de.kappa_angles(lock, 0.0)
