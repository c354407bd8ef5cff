"""Dask: every vectorized function chunk by chunk, bit-identical to the in-memory answer;
xarray.apply_ufunc with dask="parallelized"; following across chunk boundaries; and one run
on a real dask.distributed LocalCluster with two worker processes."""

import doctest

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de

da = pytest.importorskip("dask.array")
import dual_euler.dask as dd  # noqa: E402

LINES = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]
AXES = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]


def same(lazy, ref):
    """Bit for bit, field by field (NaN where NaN), and the same dtypes."""
    lazy = lazy if isinstance(lazy, tuple) else (lazy,)
    ref = ref if isinstance(ref, tuple) else (ref,)
    assert type(lazy) is type(ref) or not isinstance(ref, tuple) or len(lazy) == len(ref)
    for x, y in zip(lazy, ref):
        x = np.asarray(x.compute() if hasattr(x, "compute") else x)
        y = np.asarray(y)
        assert x.dtype == y.dtype and x.shape == y.shape
        if y.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True)
        else:
            assert np.array_equal(x, y)


def robot():
    return de.ThreeC([[40, 3.0], [-70, 1.0], [115, -2.0]], offsets=([10, -20, 5], [0.5, 0.0, -0.25]),
                     limits=[{"angle": (-90, 90)}, None, None], degrees=True)


def test_docstring_examples():
    failed, attempted = doctest.testmod(dd)
    assert attempted >= 8 and failed == 0


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_every_vectorized_function_chunk_by_chunk(dtype):
    rng = np.random.default_rng(3)
    n, c = 700, 200  # uneven chunks
    r = Rotation.random(n, random_state=4)
    m, q = r.as_matrix().astype(dtype), r.as_quat().astype(dtype)
    m[17, 0, 0] = np.nan  # a gap
    a = rng.uniform(-3, 3, (n, 3)).astype(dtype)
    s = rng.uniform(-2, 2, (n, 3)).astype(dtype)
    t = de.from_screw_angles(a, s, LINES)
    rb = robot()
    poses = rb.forward(a, s)
    D = lambda x: da.from_array(x, chunks=(c,) + x.shape[1:])  # noqa: E731
    cases = [
        (dd.euler_angles(D(m), "ZXZ", both=True), de.euler_angles(m, "ZXZ", both=True)),
        (dd.euler_angles(D(q), "xyz", degrees=True), de.euler_angles(q, "xyz", degrees=True)),
        (dd.euler_decomposition(D(m), "ZYX"), de.euler_decomposition(m, "ZYX")),
        (dd.from_euler_angles("ZXZ", D(a), quaternion=True), de.from_euler_angles("ZXZ", a, quaternion=True)),
        (dd.davenport_angles(D(m), AXES), de.davenport_angles(m, AXES)),
        (dd.davenport_angles(D(q), AXES, order="extrinsic"), de.davenport_angles(q, AXES, "extrinsic")),
        (dd.from_davenport_angles(AXES, "intrinsic", D(a)), de.from_davenport_angles(AXES, "intrinsic", a)),
        (dd.dual_zxz_angles(D(t)), de.dual_zxz_angles(t)),
        (dd.from_dual_zxz_angles(D(a), D(s)), de.from_dual_zxz_angles(a, s)),
        (dd.screw_angles(D(t), LINES), de.screw_angles(t, LINES)),
        (dd.from_screw_angles(D(a), D(s), LINES), t),
        (dd.nearest_in_pose(D(t[:40]), LINES), de.nearest_in_pose(t[:40], LINES)),
        (dd.angular_velocity(D(a), D(s), "ZXZ"), de.angular_velocity(a, s, "ZXZ")),
        (dd.angle_rates(D(a), D(s), axes=AXES), de.angle_rates(a, s, axes=AXES)),
        (dd.screw_twist(D(a), D(s), D(s), D(a), LINES), de.screw_twist(a, s, s, a, LINES)),
        (dd.screw_joint_rates(D(a), D(s), D(s), D(a), LINES), de.screw_joint_rates(a, s, s, a, LINES)),
        (dd.forward(rb, D(a), D(s)), poses),
        (dd.inverse(rb, D(poses)), rb.inverse(poses)),
        (dd.twist(rb, D(a), D(s), D(s), D(a)), rb.twist(a, s, s, a)),
        (dd.joint_rates(rb, D(a), D(s), D(s), D(a)), rb.joint_rates(a, s, s, a)),
        (dd.robot_nearest_in_pose(rb, D(poses[:40])), rb.nearest_in_pose(poses[:40])),
    ]
    for lazy, ref in cases:
        same(lazy, ref)
    # Stacks with two leading axes, chunked along both.
    m2 = m[:600].reshape(30, 20, 3, 3)
    same(dd.euler_decomposition(da.from_array(m2, chunks=(7, 6, 3, 3)), "ZXZ"), de.euler_decomposition(m2, "ZXZ"))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_following_across_chunk_boundaries(dtype):
    # Through locks and past pi, with gaps, one of them a whole chunk, and a chunk boundary
    # right after a gap.
    n = 1000
    tt = np.linspace(0, 12, n)
    gen = np.stack([tt, 0.6 * np.sin(tt), -2 * tt], axis=1)
    m = de.from_euler_angles("ZXZ", gen).astype(dtype)
    m[[99, 300, 301]] = np.nan
    m[500:550] = np.nan
    chunks = (100, 100, 102, 98, 100, 50, 50, 100, 200, 100)
    x = da.from_array(m, chunks=(chunks, 3, 3))
    for start in (None, gen[0]):
        same(dd.follow_euler(x, "ZXZ", start=start), de.follow_euler(m, "ZXZ", start=start))
    same(dd.follow_euler(x, "ZXZ", degrees=True), de.follow_euler(m, "ZXZ", degrees=True))
    same(dd.follow_davenport(x, AXES), de.follow_davenport(m, AXES))
    # Several trajectories (..., T, 3, 3), chunked along time.
    m3 = m[:900].reshape(3, 300, 3, 3)
    same(dd.follow_euler(da.from_array(m3, chunks=(1, 70, 3, 3)), "ZXZ"), de.follow_euler(m3, "ZXZ"))
    a = np.stack([tt, 1 - tt / 12, 2.9 + tt], axis=1)[:400]
    s = np.stack([tt / 12, 0.5 + 0 * tt, -tt / 12], axis=1)[:400]
    t = de.from_screw_angles(a, s, LINES).astype(dtype)
    same(dd.follow_screws(da.from_array(t, chunks=(90, 4, 4)), LINES), de.follow_screws(t, LINES))
    rb = robot()
    p = rb.forward(a, s).astype(dtype)
    same(dd.follow(rb, da.from_array(p, chunks=(90, 4, 4))), rb.follow(p))
    # The carry continues a trajectory in memory too.
    whole = de.follow_euler(m, "ZXZ")
    first = de.follow_euler(m[:333], "ZXZ")
    rest = de.follow_euler(m[333:], "ZXZ", seed=first.carry)
    assert np.array_equal(np.concatenate([first.angles, rest.angles]), whole.angles, equal_nan=True)


def test_xarray_apply_ufunc_parallelized():
    xr = pytest.importorskip("xarray")
    m = Rotation.random(1000, random_state=8).as_matrix()
    arr = xr.DataArray(m, dims=("time", "row", "col")).chunk({"time": 300})
    out = xr.apply_ufunc(
        de.euler_angles, arr, "ZXZ",
        input_core_dims=[["row", "col"], []], output_core_dims=[["angle"]],
        dask="parallelized", output_dtypes=[np.float64],
        dask_gufunc_kwargs={"output_sizes": {"angle": 3}},
    )
    assert out.chunks[0] == (300, 300, 300, 100)
    assert np.array_equal(out.values, de.euler_angles(m, "ZXZ"))


@pytest.mark.filterwarnings("ignore:Sending large graph")
def test_local_cluster_two_processes_bit_for_bit():
    distributed = pytest.importorskip("dask.distributed")
    n = 100_000
    rng = np.random.default_rng(15)
    tt = np.linspace(0, 200, n)
    m = de.from_euler_angles("ZXZ", np.stack([tt, 0.8 * np.sin(tt / 7), 0.3 * tt], axis=1))
    m[rng.choice(n, 20, replace=False)] = np.nan
    x = da.from_array(m, chunks=(12_500, 3, 3))
    rb = robot()
    p = rb.forward(rng.uniform(-80, 80, (n, 3)), rng.uniform(-2, 2, (n, 3)), degrees=True)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        dec, fol, ik = client.compute(
            [dd.euler_decomposition(x, "ZXZ"), dd.follow_euler(x, "ZXZ"),
             dd.inverse(rb, da.from_array(p, chunks=(25_000, 4, 4)))],
            sync=True,
        )
    same(dec, de.euler_decomposition(m, "ZXZ"))
    same(fol, de.follow_euler(m, "ZXZ"))
    same(ik, rb.inverse(p))
