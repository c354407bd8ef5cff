"""Jacobians and propagated covariances of the registry's functions (issue 29, the core): from
known answers, against Monte Carlo and central differences; quaternion, matrix and Rotation
inputs; degrees; the lock's conditioning and the adequacy flag; refusals."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de

RNG = np.random.default_rng(29)
ZYX = {"problem": "euler", "convention": "ZYX"}


def _spd(n, sigma):
    a = RNG.normal(size=(n, n)) * sigma
    return a @ a.T


@pytest.mark.parametrize("perturbation", ["right", "left"])
def test_euler_covariance_meets_monte_carlo(perturbation):
    r = Rotation.from_euler("ZYX", [35, -20, 50], degrees=True)
    s = _spd(3, 1e-3)
    res = de.decompose(r, ZYX, covariance=s, perturbation=perturbation)
    assert res.status == "regular" and res.adequate.all()
    d = RNG.multivariate_normal(np.zeros(3), s, 40_000)
    e = Rotation.from_rotvec(d)
    moved = r * e if perturbation == "right" else e * r
    a = moved.as_euler("ZYX")
    x = np.angle(np.exp(1j * (a - res.angles[0])))
    sample = x.T @ x / len(x)
    assert np.max(np.abs(sample - res.covariance[0])) < 0.05 * np.max(np.abs(res.covariance[0]))


def test_quaternion_entries_matrices_and_rotations_give_one_answer():
    r = Rotation.from_euler("ZYX", RNG.uniform(-1, 1, (50, 3)))
    s = _spd(3, 1e-3)
    by_rotation = de.decompose(r, ZYX, covariance=s)
    by_matrix = de.decompose(r.as_matrix(), ZYX, covariance=s)
    assert by_rotation.jacobian.shape == (50, 2, 3, 3)
    assert np.allclose(by_rotation.covariance, by_matrix.covariance, rtol=1e-9, atol=1e-15)
    # A quaternion covariance whose tangent projection is s: S4 = (P^+) s (P^+)^T per item, with
    # P = 2 Im(q* .) for the right perturbation; P P^T = 4 I restricted to the tangent, so
    # P^+ = P^T / 4.
    q = r.as_quat()
    x, y, z, w = q.T
    p = 2 * np.stack([
        np.stack([w, z, -y, -x], -1),
        np.stack([-z, w, x, -y], -1),
        np.stack([y, -x, w, -z], -1),
    ], -2)
    pinv = np.swapaxes(p, -1, -2) / 4
    s4 = pinv @ s @ np.swapaxes(pinv, -1, -2)
    by_quat = de.decompose(q, ZYX, covariance=s4)
    assert by_quat.jacobian.shape == (50, 2, 3, 4)
    assert np.allclose(by_quat.covariance, by_rotation.covariance, rtol=1e-9, atol=1e-15)


def test_degrees_scale_the_angle_rows():
    r = Rotation.from_euler("ZYX", [0.3, 0.2, 0.1])
    s = _spd(3, 1e-3)
    rad = de.decompose(r, ZYX, covariance=s)
    deg = de.decompose(r, ZYX, True, covariance=s)
    assert np.allclose(deg.covariance, rad.covariance * (180 / np.pi) ** 2)
    assert np.allclose(deg.jacobian, rad.jacobian * 180 / np.pi)


def test_screws_covariance_meets_monte_carlo():
    lines = [{"direction": [0, 0, 1], "point": [0, 0, 0]},
             {"direction": [1, 0.2, 0], "point": [0, 0, 0.5]},
             {"direction": [0.1, 0.3, 1], "point": [0.4, 0, 1]}]
    desc = {"problem": "screw", "lines": lines}
    ls = [(l["direction"], l["point"]) for l in lines]
    t = de.from_screw_angles([0.4, 0.9, -0.3], [0.2, -0.1, 0.3], ls)
    s = _spd(6, 1e-3)
    res = de.decompose(t, desc, covariance=s, perturbation="left")
    assert res.status == "regular" and res.covariance.shape == (2, 6, 6)
    d = RNG.multivariate_normal(np.zeros(6), s, 20_000)
    e = np.tile(np.eye(4), (len(d), 1, 1))
    e[:, :3, :3] = Rotation.from_rotvec(d[:, :3]).as_matrix()
    e[:, :3, 3] = d[:, 3:]
    moved = de.decompose(e @ t, desc)
    k = int(np.argmin(np.abs(res.angles[:, 1] - 0.9)))
    # Each sample's slot nearest the set (the two sets are far apart).
    near = np.argmin(np.abs(np.angle(np.exp(1j * (moved.angles[:, :, 1] - res.angles[k, 1])))), axis=1)
    idx = np.arange(len(d))
    a = np.angle(np.exp(1j * (moved.angles[idx, near] - res.angles[k])))
    sl = moved.slides[idx, near] - res.slides[k]
    x = np.concatenate([a, sl], axis=1)
    sample = x.T @ x / len(x)
    assert np.max(np.abs(sample - res.covariance[k])) < 0.06 * np.max(np.abs(res.covariance[k]))


def test_the_lock_is_seen_coming_and_flagged():
    s = np.eye(3) * 1e-8
    for dist in [1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2]:
        r = Rotation.from_euler("ZYX", [0.3, np.pi / 2 - dist, 0.2])
        res = de.decompose(r, ZYX, covariance=s)
        assert np.nanmin(res.conditioning) < 2 * max(dist, 1e-15) + 1e-15
        assert bool(res.adequate[0]) == (1e-4 <= 0.1 * res.conditioning[0])
    locked = de.decompose(Rotation.from_euler("ZYX", [0.3, np.pi / 2, 0.2]), ZYX, jacobian=True)
    assert locked.status == "gimbal_lock"
    assert np.isnan(locked.jacobian[1]).all()  # the lock has one slot
    assert np.isfinite(locked.jacobian[0]).all() and locked.conditioning[0] < 1e-12


def test_refusals_name_the_argument():
    r = Rotation.from_euler("ZYX", [0.3, 0.2, 0.1])
    with pytest.raises(ValueError, match="covariance: expected"):
        de.decompose(r, ZYX, covariance=np.eye(4))
    with pytest.raises(ValueError, match="perturbation"):
        de.decompose(r, ZYX, covariance=np.eye(3), perturbation="body")
    with pytest.raises(ValueError, match="does not broadcast"):
        de.decompose(Rotation.random(3), ZYX, covariance=np.stack([np.eye(3)] * 2))


def test_the_specialized_functions_carry_the_registry_uncertainty_only_when_asked():
    import pickle

    r = Rotation.from_euler("ZYX", RNG.uniform(-1, 1, (20, 3)))
    s = _spd(3, 1e-3)
    plain = de.euler_decomposition(r, "ZYX")
    assert len(plain) == 5  # unpacking the usual call is unchanged
    e = de.euler_decomposition(r, "ZYX", True, covariance=s)
    assert type(e).__name__ == "EulerResultWithUncertainty" and len(e) == 9
    g = de.decompose(r, ZYX, True, covariance=s)
    assert np.allclose(e.covariance, g.covariance) and np.allclose(e.angles, g.angles)
    assert pickle.loads(pickle.dumps(e)).covariance.shape == (20, 2, 3, 3)
    # The yaw's standard deviation, as the issue writes it.
    assert e.covariance[..., 0, 0, 0].shape == (20,)
    d = de.davenport_angles(r, [[0, 0, 1], [0, 1, 0], [1, 0, 0]], "intrinsic", covariance=s)
    assert np.allclose(d.covariance, de.euler_decomposition(r, "ZYX", covariance=s).covariance)
    lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 1, 0]), ([0, 1, 1], [1, 0, 0])]
    t = de.from_screw_angles([0.1, 0.2, 0.3], [1, 2, 3], lines)
    sc = de.screw_angles(t, lines, jacobian=True)
    assert sc.jacobian.shape == (2, 6, 6) and sc.covariance is None
    z = de.dual_zxz_angles(t, covariance=np.eye(6) * 1e-8)
    assert z.covariance.shape == (2, 6, 6) and z.adequate.all()
    robot = de.ThreeC([[-30, 35], [70, 0], [0, 30]], degrees=True)
    pose = robot.forward([45, 100, 10], [1, 2, 3], degrees=True)
    ik = robot.inverse(pose, degrees=True, covariance=np.eye(6) * 1e-8)
    assert ik.status == "regular" and ik.covariance.shape == (2, 6, 6)
    # Through the generic function the same robot gives the same Jacobians.
    g = de.decompose(pose, {"problem": "ik3c", "robot": robot}, True, jacobian=True)
    assert np.allclose(g.jacobian, ik.jacobian)
