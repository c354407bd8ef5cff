"""The Python package: round trips, the paper's examples, SciPy cross-checks and every error
case. Every decomposition is checked by composing it back with numpy or SciPy."""
import doctest

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler

CONVENTIONS = [a + b + c for a in "XYZ" for b in "XYZ" for c in "XYZ" if a != b and b != c]
CONVENTIONS = CONVENTIONS + [c.lower() for c in CONVENTIONS]


def rot(axis, angle):
    """R_axis(angle) by Rodrigues, independent of the package."""
    n = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def angle_diff(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + np.pi) % (2 * np.pi) - np.pi)


def test_docstring_examples():
    failed, attempted = doctest.testmod(dual_euler)
    assert attempted > 10 and failed == 0


@pytest.mark.parametrize("conv", CONVENTIONS)
def test_euler_angles_match_scipy(conv):
    r = Rotation.random(2000, random_state=7)
    ref = r.as_euler(conv)
    # Away from gimbal lock (SciPy warns there and sets the third angle to zero).
    proper = conv[0].lower() == conv[2].lower()
    middle = ref[:, 1]
    dist = np.abs(np.sin(middle)) if proper else np.abs(np.cos(middle))
    keep = dist > 1e-6
    ours = dual_euler.euler_angles(r, conv)
    assert ours.shape == (2000, 3)
    assert np.max(angle_diff(ours[keep], ref[keep])) < 1e-10
    both = dual_euler.euler_angles(r.as_matrix(), conv, both=True)
    for k in range(2):
        back = Rotation.from_euler(conv, both[:, k]).as_matrix()
        assert np.max(np.abs(back - r.as_matrix())) < 1e-14
    m = dual_euler.from_euler_angles(conv, ours)
    assert np.max(np.abs(m - r.as_matrix())) < 1e-14


def test_single_and_stacked_shapes():
    r = Rotation.random(24, random_state=3)
    m = r.as_matrix().reshape(2, 3, 4, 3, 3)
    out = dual_euler.euler_angles(m, "zyx")
    assert out.shape == (2, 3, 4, 3)
    assert dual_euler.euler_angles(m[0, 0, 0], "zyx").shape == (3,)
    assert dual_euler.euler_angles(r[0], "zyx").shape == (3,)
    assert np.allclose(out.reshape(24, 3)[5], dual_euler.euler_angles(m.reshape(24, 3, 3)[5], "zyx"))
    res = dual_euler.davenport_angles(m, np.eye(3))
    assert res.angles.shape == (2, 3, 4, 2, 3) and res.status.shape == (2, 3, 4)
    assert res.residual.shape == (2, 3, 4)


def test_array_kinds_are_computed_or_refused():
    r = Rotation.random(10, random_state=4).as_matrix()
    ref = dual_euler.euler_angles(r, "ZXZ")
    # float32, Fortran order, non-contiguous views and integer arrays are computed.
    assert np.max(np.abs(dual_euler.euler_angles(r.astype(np.float32), "ZXZ") - ref)) < 1e-5
    assert np.array_equal(dual_euler.euler_angles(np.asfortranarray(r), "ZXZ"), ref)
    big = np.zeros((10, 3, 6))
    big[:, :, ::2] = r
    assert np.array_equal(dual_euler.euler_angles(big[:, :, ::2], "ZXZ"), ref)
    assert np.allclose(dual_euler.euler_angles(np.eye(3, dtype=int), "xyz"), 0)
    # Empty stacks give empty answers.
    assert dual_euler.euler_angles(np.zeros((0, 3, 3)), "ZXZ").shape == (0, 3)
    assert dual_euler.davenport_angles(np.zeros((0, 3, 3)), np.eye(3)).angles.shape == (0, 2, 3)
    # 0-d and wrong shapes are refused.
    with pytest.raises(ValueError, match=r"rotations: expected shape \(\.\.\., 3, 3\) \(matrices\) or \(\.\.\., 4\) \(quaternions\), got \(\)"):
        dual_euler.euler_angles(np.float64(1.0), "ZXZ")
    with pytest.raises(ValueError, match="rotations: expected shape"):
        dual_euler.euler_angles(np.zeros((4, 3)), "ZXZ")
    with pytest.raises(TypeError, match="dtype"):
        dual_euler.euler_angles(np.full((3, 3), "a"), "ZXZ")
    with pytest.raises(TypeError, match="dtype complex"):
        dual_euler.euler_angles(np.eye(3) * 1j, "ZXZ")
    with pytest.raises(TypeError, match="dtype bool"):
        dual_euler.euler_angles(np.eye(3, dtype=bool), "ZXZ")


def test_bad_values_name_the_argument_and_index():
    r = Rotation.random(6, random_state=5).as_matrix().reshape(2, 3, 3, 3)
    bad = r.copy()
    bad[1, 2, 0, 1] = np.nan
    with pytest.raises(ValueError, match=r"rotations\[1, 2\]: .*non-finite"):
        dual_euler.euler_angles(bad, "ZXZ", errors="raise")
    bad = r.copy()
    bad[0, 1] *= 2
    with pytest.raises(ValueError, match=r"rotations\[0, 1\]: .*not orthonormal"):
        dual_euler.davenport_angles(bad, np.eye(3), errors="raise")
    with pytest.raises(ValueError, match=r"^the rotation: .*not a rotation"):
        dual_euler.euler_angles(np.diag([1.0, 1.0, -1.0]), "ZXZ", errors="raise")
    with pytest.raises(ValueError, match="convention.*not one of the 24"):
        dual_euler.euler_angles(r, "ZZX")
    with pytest.raises(ValueError, match="axes: axis n2 is zero"):
        dual_euler.davenport_angles(r, [[1, 0, 0], [0, 0, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="axes: axes n2 and n3 are parallel"):
        dual_euler.davenport_angles(r, [[1, 0, 0], [0, 0, 1], [0, 0, -2]])
    with pytest.raises(ValueError, match=r"axes: expected three 3-vectors"):
        dual_euler.davenport_angles(r, [[1, 0, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="axes: .*non-finite"):
        dual_euler.davenport_angles(r, [[1, 0, np.inf], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match=r"angles\[1\]: .*non-finite"):
        dual_euler.from_euler_angles("ZXZ", [[0, 0, 0], [0, np.nan, 0]], errors="raise")


def test_paper_section_2():
    d = np.radians
    n1 = [np.cos(d(80)) * np.cos(d(45)), np.cos(d(80)) * np.sin(d(45)), np.sin(d(80))]
    n2 = [np.sin(d(60)), np.cos(d(60)), 0.0]
    n3 = [1.0, 0.0, 0.0]
    n = [np.cos(d(50)) * np.cos(d(25)), np.cos(d(50)) * np.sin(d(25)), np.sin(d(50))]
    r = rot(n, d(60))
    res = dual_euler.davenport_angles(r, [n1, n2, n3])
    assert res.status == "regular" and res.residual == 0.0
    expected = np.array([[48.64, -4.50, 33.73], [-12.21, 179.27, -139.79]])
    assert np.max(np.abs(np.degrees(res.angles) - expected)) < 0.01
    for a in res.angles:
        back = rot(n1, a[0]) @ rot(n2, a[1]) @ rot(n3, a[2])
        assert np.max(np.abs(back - r)) < 1e-14


def test_davenport_against_scipy_and_composition():
    rng = np.random.default_rng(11)
    reached = 0
    for trial in range(20):
        n1 = rng.normal(size=3)
        n1 /= np.linalg.norm(n1)
        n2 = np.cross(n1, rng.normal(size=3))
        n2 /= np.linalg.norm(n2)
        n3 = np.cross(n2, rng.normal(size=3))
        n3 /= np.linalg.norm(n3)
        axes = np.array([n1, n2, n3])
        r = Rotation.random(200, random_state=trial)
        for order in ("intrinsic", "extrinsic"):
            ours = dual_euler.davenport_angles(r, axes, order)
            ok = ours.status == "regular"
            reached += int(ok.sum())
            ref = r.as_davenport(axes, order)
            # SciPy's set must be one of ours.
            hit = np.minimum(
                angle_diff(ours.angles[:, 0], ref).max(axis=1),
                angle_diff(ours.angles[:, 1], ref).max(axis=1),
            )
            assert np.max(hit[ok]) < 1e-9
            for k in range(2):
                back = Rotation.from_davenport(axes, order, ours.angles[ok, k]).as_matrix()
                assert np.max(np.abs(back - r.as_matrix()[ok])) < 1e-13
            unreachable = ours.status == "unreachable"
            assert np.all(ours.residual[unreachable] > 0)
            assert np.all(ours.residual[~unreachable] == 0)
    assert reached > 1000


def test_davenport_kinds():
    # Proper ZXZ axes: identity is a gimbal lock with the representative composing back.
    res = dual_euler.davenport_angles(np.eye(3), [[0, 0, 1], [1, 0, 0], [0, 0, 1]])
    assert res.status == "gimbal_lock"
    a = res.angles[0]
    assert np.allclose(rot([0, 0, 1], a[0]) @ rot([1, 0, 0], a[1]) @ rot([0, 0, 1], a[2]), np.eye(3))
    # Axes 60 degrees apart cannot reach R n3 = -n1.
    axes = np.array([[0, 0, 1.0], [0, np.sin(1.0), np.cos(1.0)], [0, 0, 1.0]])
    res = dual_euler.davenport_angles(np.diag([1.0, -1.0, -1.0]), axes)
    assert res.status == "unreachable" and res.residual > 0.1


def random_lines(rng):
    while True:
        d = rng.normal(size=(3, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        if min(np.linalg.norm(np.cross(d[0], d[1])), np.linalg.norm(np.cross(d[1], d[2]))) > 0.1:
            return d, rng.uniform(-5, 5, size=(3, 3))


def screw_matrix(d, p, angle, slide):
    m = np.eye(4)
    r = rot(d, angle)
    m[:3, :3] = r
    m[:3, 3] = p - r @ p + slide * np.asarray(d) / np.linalg.norm(d)
    return m


def test_screw_angles_contain_the_known_answer():
    rng = np.random.default_rng(12)
    for _ in range(200):
        d, p = random_lines(rng)
        a = rng.uniform(-np.pi, np.pi, 3)
        s = rng.uniform(-5, 5, 3)
        t = screw_matrix(d[0], p[0], a[0], s[0]) @ screw_matrix(d[1], p[1], a[1], s[1]) @ screw_matrix(
            d[2], p[2], a[2], s[2]
        )
        res = dual_euler.screw_angles(t, list(zip(d, p)))
        assert res.status == "regular"
        for k in range(2):
            aa, ss = res.angles[k], res.slides[k]
            back = screw_matrix(d[0], p[0], aa[0], ss[0]) @ screw_matrix(d[1], p[1], aa[1], ss[1]) @ screw_matrix(
                d[2], p[2], aa[2], ss[2]
            )
            assert np.max(np.abs(back - t)) < 1e-10
        assert any(
            np.max(angle_diff(res.angles[k], a)) < 1e-7 and np.max(np.abs(res.slides[k] - s)) < 1e-6
            for k in range(2)
        )
    lines = np.stack([d, p], axis=1)  # (3, 2, 3)
    assert dual_euler.screw_angles(np.stack([t, t]), lines).angles.shape == (2, 2, 3)


def test_screw_errors():
    lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 1, 0]), ([0, 1, 1], [1, 0, 0])]
    t = np.eye(4)
    t[3, 0] = 1
    with pytest.raises(ValueError, match=r"^the rigid motion: .*not a homogeneous"):
        dual_euler.screw_angles(t, lines, errors="raise")
    with pytest.raises(ValueError, match="lines: axes n1 and n2 are parallel"):
        dual_euler.screw_angles(np.eye(4), [([0, 0, 1], [0, 0, 0]), ([0, 0, 2], [1, 0, 0]), ([1, 0, 0], [0, 0, 0])])
    with pytest.raises(ValueError, match="lines"):
        dual_euler.screw_angles(np.eye(4), lines[:2])
    with pytest.raises(ValueError, match=r"lines\[1\]: axis n1 is zero"):
        dual_euler.screw_angles(np.eye(4), [lines[0], ([0, 0, 0], [0, 0, 0]), lines[2]])


PAPER_E = np.array([[0, 0, -1, -115], [0, 1, 0, 25], [1, 0, 0, 85], [0, 0, 0, 1.0]])


def paper_robot():
    tool = np.eye(4)
    tool[2, 3] = 50
    return dual_euler.ThreeC([[np.radians(-30), 35], [np.radians(70), 0], [0, 30]], tool=tool)


def test_paper_section_4():
    robot = paper_robot()
    ik = robot.inverse(PAPER_E)
    assert ik.status == "regular"
    t = np.degrees(ik.angles)
    order = np.argsort(t[:, 0])
    expected_t = np.array([[43.16, -129.08, 67.16], [136.84, 129.08, 112.84]])
    expected_d = np.array([[52.49, 2.90, 89.54], [57.51, -2.90, 40.46]])
    assert np.max(angle_diff(np.radians(t[order]), np.radians(expected_t))) < np.radians(0.01)
    assert np.max(np.abs(ik.slides[order] - expected_d)) < 0.01
    assert np.max(np.abs(robot.forward(ik.angles, ik.slides) - PAPER_E)) < 1e-12


def test_three_c_round_trip_and_errors():
    rng = np.random.default_rng(13)
    robot = dual_euler.ThreeC([[0.7, 3.0], [-1.2, 1.0], [2.0, -2.0]])
    angles = rng.uniform(-np.pi, np.pi, size=(500, 3))
    slides = rng.uniform(-5, 5, size=(500, 3))
    poses = robot.forward(angles, slides)
    assert poses.shape == (500, 4, 4)
    ik = robot.inverse(poses)
    assert np.all(ik.status == "regular")
    for k in range(2):
        assert np.max(np.abs(robot.forward(ik.angles[:, k], ik.slides[:, k]) - poses)) < 1e-10
    with pytest.raises(ValueError, match="links: axes n1 and n2 are parallel"):
        dual_euler.ThreeC([[0, 1], [1, 1], [1, 1]])
    with pytest.raises(ValueError, match=r"links: expected shape \(3, 2\)"):
        dual_euler.ThreeC([[1, 1], [1, 1]])
    with pytest.raises(ValueError, match="tool: .*not orthonormal"):
        dual_euler.ThreeC([[1, 1], [1, 1], [1, 1]], tool=np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ValueError, match="base: .*not a homogeneous"):
        dual_euler.ThreeC([[1, 1], [1, 1], [1, 1]], base=np.eye(4) * 2)
    with pytest.raises(ValueError, match=r"poses\[3\]: .*non-finite"):
        bad = poses.copy()
        bad[3, 0, 3] = np.nan
        robot.inverse(bad, errors="raise")
    with pytest.raises(ValueError, match="differ in shape"):
        robot.forward(angles, slides[:3])


def test_readme_python_example_runs(monkeypatch):
    import pathlib
    import re

    readme = pathlib.Path(__file__).resolve().parent.parent / "README.md"
    monkeypatch.chdir(readme.parent)  # the examples' paths are the repository's
    blocks = re.findall(r"```python\n(.*?)```", readme.read_text(), re.S)
    assert blocks
    for block in blocks:
        exec(compile(block, "README.md", "exec"), {})


def test_workers_give_the_same_answers_and_bad_counts_are_refused():
    rng = np.random.default_rng(7)
    # More than one chunk of the parallel path (4096 items), so several threads share the work.
    r = Rotation.random(20000, random_state=3).as_matrix()
    axes = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]
    lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]
    t = np.zeros((20000, 4, 4))
    t[:, :3, :3] = r
    t[:, :3, 3] = rng.uniform(-5, 5, (20000, 3))
    t[:, 3, 3] = 1
    one = dual_euler.euler_angles(r, "ZXZ", both=True)
    d1 = dual_euler.davenport_angles(r, axes)
    s1 = dual_euler.screw_angles(t, lines)
    for w in (-1, 2, 3):
        assert np.array_equal(dual_euler.euler_angles(r, "ZXZ", both=True, workers=w), one)
        d = dual_euler.davenport_angles(r, axes, workers=w)
        assert np.array_equal(d.angles, d1.angles) and np.array_equal(d.status, d1.status)
        s = dual_euler.screw_angles(t, lines, workers=w)
        assert np.array_equal(s.angles, s1.angles) and np.array_equal(s.slides, s1.slides)
    # The first bad item is named whichever thread met it.
    bad = r.copy()
    bad[12345, 0, 0] = 2.0
    bad[17000, 0, 0] = 2.0
    for w in (1, -1, 2):
        with pytest.raises(ValueError, match=r"rotations\[12345\]"):
            dual_euler.euler_angles(bad, "ZXZ", workers=w, errors="raise")
    # -2 is SciPy's "all cores but one" (test_surfaces.py).
    for w in (0, True, 1.5, "2"):
        with pytest.raises(ValueError, match="workers"):
            dual_euler.davenport_angles(r[:3], axes, workers=w)
