"""Every vectorized function of :mod:`dual_euler`, chunk by chunk on ``dask.array`` arrays.

Each function here takes the same arguments as its namesake in :mod:`dual_euler` (in its
order: ``from_euler_angles(seq, angles, degrees)``; for the 3C robot, the robot first), with
dask arrays (or anything ``dask.array.asarray`` takes) in place of
the per-item arrays, and returns the same answer (an array or a result of dask arrays) without
computing it. Items are stacked along the leading axes, which may be chunked in any way; the
trailing item axes (``3, 3``, ``4``, ``4, 4``, ``3``) are kept whole. Each chunk is answered by
the in-memory function (:func:`apply` with ``dask.array.apply_gufunc``), so the answers are
bit-identical to the in-memory ones, and float32 chunks stay float32.

Trajectory following (:func:`follow_euler`, :func:`follow_davenport`, :func:`follow_screws`,
:func:`follow` for a robot) runs the chunks along the time axis (the last leading axis) in
order: the last frame of a chunk seeds the next (its ``carry``, see
:class:`dual_euler.FollowResult`), so the answer is bit-identical to following in memory.

Dask is imported when a function is called, not with :mod:`dual_euler`.

>>> import dask.array as da, numpy as np, dual_euler, dual_euler.dask
>>> m = dual_euler.from_euler_angles("ZXZ", np.random.default_rng(0).uniform(-3, 3, (1000, 3)))
>>> x = da.from_array(m, chunks=(250, 3, 3))
>>> lazy = dual_euler.dask.euler_decomposition(x, "ZXZ")
>>> lazy.angles.chunks[0], lazy.status.dtype
((250, 250, 250, 250), dtype('<U14'))
>>> bool(np.array_equal(lazy.angles.compute(), dual_euler.euler_decomposition(m, "ZXZ").angles))
True
"""

from __future__ import annotations

import functools
from typing import Any, Callable, Sequence

import numpy as np

import dual_euler as _de

__all__ = [
    "apply",
    "euler_angles",
    "euler_decomposition",
    "from_euler_angles",
    "davenport_angles",
    "from_davenport_angles",
    "dual_zxz_angles",
    "from_dual_zxz_angles",
    "screw_angles",
    "from_screw_angles",
    "nearest_in_pose",
    "angular_velocity",
    "angle_rates",
    "screw_twist",
    "screw_joint_rates",
    "forward",
    "inverse",
    "twist",
    "joint_rates",
    "robot_nearest_in_pose",
    "follow_euler",
    "follow_davenport",
    "follow_screws",
    "follow",
    "study",
]

#: Item axes of each kind of per-item argument: a rotation (a 3x3 matrix, or a quaternion), a
#: 4x4 rigid motion, a 3-vector.
_ITEM = {"rotation": None, "motion": 2, "vector": 1}


def _item_ndim(x: Any, kind: str) -> int:
    if kind == "rotation":
        return 2 if x.ndim >= 2 and tuple(x.shape[-2:]) == (3, 3) else 1
    return _ITEM[kind]


def _prepare(arrays: Sequence[Any], kinds: Sequence[str]) -> tuple[list, list[int]]:
    import dask.array as da

    xs = [da.asarray(a) for a in arrays]
    cores = [_item_ndim(x, k) for x, k in zip(xs, kinds)]
    xs = [x.rechunk({i: -1 for i in range(x.ndim - c, x.ndim)}) for x, c in zip(xs, cores)]
    return xs, cores


def _probe(fn: Callable, xs: list, cores: list[int]) -> Any:
    """The answer to zero items: the output fields, their dtypes and item shapes."""
    return fn(*[np.zeros((0,) + tuple(x.shape[x.ndim - c :]), dtype=x.dtype) for x, c in zip(xs, cores)])


def _fields(out: Any) -> tuple:
    return tuple(out) if isinstance(out, tuple) else (out,)


def apply(fn: Callable, *arrays: Any, kinds: Sequence[str], **kwargs: Any) -> Any:
    """``fn(*blocks, **kwargs)`` on every chunk of the per-item ``arrays`` (one of
    ``"rotation"``, ``"motion"``, ``"vector"`` per array in ``kinds``) through
    ``dask.array.apply_gufunc``, with a gufunc signature read from ``fn``'s answer to zero
    items. Returns what ``fn`` returns, with dask arrays in place of numpy arrays.

    >>> import dask.array as da, numpy as np, dual_euler, dual_euler.dask
    >>> a = da.zeros((10, 3), chunks=5)
    >>> dual_euler.dask.apply(lambda v: dual_euler.from_euler_angles("xyz", v), a, kinds=["vector"]).shape
    (10, 3, 3)
    >>> m = da.from_array(np.tile(np.eye(3), (10, 1, 1)), chunks=5)
    >>> dual_euler.dask.apply(dual_euler.euler_angles, m, kinds=["rotation"], seq="xyz").shape
    (10, 3)
    """
    import dask.array as da

    xs, cores = _prepare(arrays, kinds)
    call = functools.partial(fn, **kwargs)
    probe = _probe(call, xs, cores)
    fields = _fields(probe)
    ins = ",".join(
        "(" + ",".join(f"i{j}_{d}" for d in range(c)) + ")" for j, c in enumerate(cores)
    )
    outs, sizes = [], {}
    for j, f in enumerate(fields):
        f = np.asarray(f)
        names = [f"o{j}_{d}" for d in range(f.ndim - 1)]
        sizes.update(zip(names, f.shape[1:]))
        outs.append("(" + ",".join(names) + ")")
    signature = f"{ins}->" + ",".join(outs)
    single = not isinstance(probe, tuple)

    def block(*bs: np.ndarray) -> Any:
        out = call(*bs)
        return out if single else tuple(np.asarray(f) for f in out)

    res = da.apply_gufunc(
        block,
        signature,
        *xs,
        output_dtypes=[np.asarray(f).dtype for f in fields] if not single else np.asarray(probe).dtype,
        output_sizes=sizes,
        allow_rechunk=False,
        vectorize=False,
    )
    if single:
        return res
    return tuple(res) if type(probe) is tuple else type(probe)(*res)


def _wrap(fn: Callable, kinds: Sequence[str], n_params: int = 0) -> Callable:
    """The dask version of ``fn``: its first ``len(kinds)`` arguments are per-item arrays, the
    next ``n_params`` positional ones are passed on unchanged."""
    k = len(kinds)

    @functools.wraps(fn)
    def lazy(*args: Any, **kwargs: Any) -> Any:
        arrays, params = args[:k], args[k : k + n_params]
        if len(args) > k + n_params:
            raise TypeError(f"{fn.__name__}: give arguments after the first {k + n_params} by keyword")
        part = (lambda *bs, **kw: fn(*bs, *params, **kw)) if params else fn
        return apply(part, *arrays, kinds=kinds, **kwargs)

    lazy.__doc__ = f"The dask version of :func:`dual_euler.{fn.__name__}` (chunk by chunk)."
    return lazy


_EXAMPLE = """

    >>> import dask.array as da, numpy as np, dual_euler, dual_euler.dask
    >>> v = np.random.default_rng(0).uniform(-1, 1, (8, 3))
    >>> m, t = dual_euler.from_euler_angles("xyz", v), dual_euler.from_dual_zxz_angles(v, v)
    >>> lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 1, 0]), ([0, 1, 1], [1, 0, 0])]
    >>> rb = dual_euler.ThreeC([[0.7, 3.0], [-1.2, 1.0], [2.0, -2.0]])
    >>> d = lambda x: da.from_array(x, chunks=(3,) + x.shape[1:])  # chunks of 3 items
    >>> ref, lazy = {ref}, {lazy}
    >>> first = lambda r: r[0] if isinstance(r, tuple) else r
    >>> bool(np.array_equal(np.asarray(first(lazy)), first(ref), equal_nan=True))
    True
    """


def _example(fn: Callable, ref: str, lazy: str) -> None:
    fn.__doc__ = (fn.__doc__ or "").rstrip() + _EXAMPLE.format(ref=ref, lazy=lazy)


euler_angles = _wrap(_de.euler_angles, ["rotation"], 2)
euler_decomposition = _wrap(_de.euler_decomposition, ["rotation"], 2)
davenport_angles = _wrap(_de.davenport_angles, ["rotation"], 3)
dual_zxz_angles = _wrap(_de.dual_zxz_angles, ["motion"])
from_dual_zxz_angles = _wrap(_de.from_dual_zxz_angles, ["vector"] * 2)
screw_angles = _wrap(_de.screw_angles, ["motion"], 1)
from_screw_angles = _wrap(_de.from_screw_angles, ["vector"] * 2, 1)
nearest_in_pose = _wrap(_de.nearest_in_pose, ["motion"], 1)
angular_velocity = _wrap(_de.angular_velocity, ["vector"] * 2, 1)
angle_rates = _wrap(_de.angle_rates, ["vector"] * 2, 1)
screw_twist = _wrap(_de.screw_twist, ["vector"] * 4, 1)
screw_joint_rates = _wrap(_de.screw_joint_rates, ["vector"] * 4, 1)


def from_euler_angles(seq: str, angles: Any, degrees: bool = False, **kwargs: Any) -> Any:
    """The dask version of :func:`dual_euler.from_euler_angles` (chunk by chunk)."""
    fn = functools.partial(_de.from_euler_angles, seq)
    return apply(fn, angles, kinds=["vector"], degrees=degrees, **kwargs)


def from_davenport_angles(axes: Any, order: str, angles: Any, degrees: bool = False, **kwargs: Any) -> Any:
    """The dask version of :func:`dual_euler.from_davenport_angles` (chunk by chunk)."""
    fn = functools.partial(_de.from_davenport_angles, axes, order)
    return apply(fn, angles, kinds=["vector"], degrees=degrees, **kwargs)


for _name, _args in {
    "euler_angles": ("m, 'ZXZ'", "d(m), 'ZXZ'"),
    "euler_decomposition": ("m, 'ZXZ'", "d(m), 'ZXZ'"),
    "from_euler_angles": ("'ZXZ', v", "'ZXZ', d(v)"),
    "davenport_angles": ("m, np.eye(3)", "d(m), np.eye(3)"),
    "from_davenport_angles": ("np.eye(3), 'i', v", "np.eye(3), 'i', d(v)"),
    "dual_zxz_angles": ("t", "d(t)"),
    "from_dual_zxz_angles": ("v, v", "d(v), d(v)"),
    "screw_angles": ("t, lines", "d(t), lines"),
    "from_screw_angles": ("v, v, lines", "d(v), d(v), lines"),
    "nearest_in_pose": ("t, lines", "d(t), lines"),
    "angular_velocity": ("v, v, 'ZXZ'", "d(v), d(v), 'ZXZ'"),
    "angle_rates": ("v, v, 'ZXZ'", "d(v), d(v), 'ZXZ'"),
    "screw_twist": ("v, v, v, v, lines", "d(v), d(v), d(v), d(v), lines"),
    "screw_joint_rates": ("v, v, v, v, lines", "d(v), d(v), d(v), d(v), lines"),
}.items():
    _example(globals()[_name], f"dual_euler.{_name}({_args[0]})", f"dual_euler.dask.{_name}({_args[1]})")


def forward(robot: Any, angles: Any, slides: Any, **kwargs: Any) -> Any:
    """:meth:`dual_euler.ThreeC.forward` chunk by chunk (the robot pickles to the workers)."""
    return apply(robot.forward, angles, slides, kinds=["vector"] * 2, **kwargs)


def inverse(robot: Any, poses: Any, **kwargs: Any) -> Any:
    """:meth:`dual_euler.ThreeC.inverse` chunk by chunk."""
    return apply(robot.inverse, poses, kinds=["motion"], **kwargs)


def twist(robot: Any, angles: Any, slides: Any, angle_rates: Any, slide_rates: Any, **kwargs: Any) -> Any:
    """:meth:`dual_euler.ThreeC.twist` chunk by chunk."""
    return apply(robot.twist, angles, slides, angle_rates, slide_rates, kinds=["vector"] * 4, **kwargs)


def joint_rates(robot: Any, angles: Any, slides: Any, omega: Any, velocity: Any, **kwargs: Any) -> Any:
    """:meth:`dual_euler.ThreeC.joint_rates` chunk by chunk."""
    return apply(robot.joint_rates, angles, slides, omega, velocity, kinds=["vector"] * 4, **kwargs)


def robot_nearest_in_pose(robot: Any, poses: Any, **kwargs: Any) -> Any:
    """:meth:`dual_euler.ThreeC.nearest_in_pose` chunk by chunk."""
    return apply(robot.nearest_in_pose, poses, kinds=["motion"], **kwargs)


for _name, _method, _args in (
    ("forward", "forward", ("v, v", "d(v), d(v)")),
    ("inverse", "inverse", ("t", "d(t)")),
    ("twist", "twist", ("v, v, v, v", "d(v), d(v), d(v), d(v)")),
    ("joint_rates", "joint_rates", ("v, v, v, v", "d(v), d(v), d(v), d(v)")),
    ("robot_nearest_in_pose", "nearest_in_pose", ("t", "d(t)")),
):
    _example(globals()[_name], f"rb.{_method}({_args[0]})", f"dual_euler.dask.{_name}(rb, {_args[1]})")

# --- following across chunks -------------------------------------------------------------------


def _follow_block(fn: Callable, block: np.ndarray, seed: Any, kwargs: dict) -> Any:
    return fn(block, seed=seed, **kwargs)


def _follow(fn: Callable, x: Any, kind: str, kwargs: dict) -> Any:
    """Follows the trajectories of ``x`` (time: the last leading axis) chunk after chunk along
    time, each chunk seeded by the previous chunk's ``carry``; the other leading axes are
    taken whole."""
    import dask
    import dask.array as da

    if "seed" in kwargs:
        raise TypeError("seed: the dask follower seeds its chunks itself")
    (x,), (core,) = _prepare([x], [kind])
    lead = x.ndim - core
    if lead < 1:
        raise ValueError("expected a trajectory (..., T, ...), got a single item")
    t_axis = lead - 1
    x = x.rechunk({i: -1 for i in range(t_axis)})
    probe = fn(np.zeros((0,) + tuple(x.shape[lead:]), dtype=x.dtype), **kwargs)
    blocks = x.to_delayed().reshape(-1)
    carry = None
    parts = []
    for i, b in enumerate(blocks):
        # The user's start seeds the first chunk only (a NaN seed row falls back to it).
        res = dask.delayed(_follow_block)(fn, b, carry, kwargs)
        carry = res[len(probe) - 1]
        parts.append((res, x.chunks[t_axis][i]))
    fields = []
    for j, f in enumerate(probe[:-1]):
        f = np.asarray(f)
        item = f.shape[1:]
        chunks = [
            da.from_delayed(r[j], shape=tuple(x.shape[:t_axis]) + (n,) + item, dtype=f.dtype)
            for r, n in parts
        ]
        fields.append(da.concatenate(chunks, axis=t_axis))
    c = np.asarray(probe[-1])
    fields.append(da.from_delayed(carry, shape=tuple(x.shape[:t_axis]) + c.shape[-1:], dtype=c.dtype))
    return type(probe)(*fields)


def follow_euler(rotations: Any, seq: str, start: Any = None, **kwargs: Any) -> Any:
    """:func:`dual_euler.follow_euler` across chunks along time: bit-identical to following in
    memory.

    >>> import dask.array as da, numpy as np, dual_euler, dual_euler.dask
    >>> t = np.linspace(0, 8, 400)
    >>> m = dual_euler.from_euler_angles("ZXZ", np.stack([t, 0.5 + 0 * t, -t], axis=1))
    >>> lazy = dual_euler.dask.follow_euler(da.from_array(m, chunks=(64, 3, 3)), "ZXZ")
    >>> bool(np.array_equal(lazy.angles.compute(), dual_euler.follow_euler(m, "ZXZ").angles))
    True
    """
    fn = functools.partial(_de.follow_euler, seq=seq, start=start)
    return _follow(fn, rotations, "rotation", kwargs)


def follow_davenport(
    rotations: Any, axes: Any, order: str = "intrinsic", start: Any = None, **kwargs: Any
) -> Any:
    """:func:`dual_euler.follow_davenport` across chunks along time."""
    fn = functools.partial(_de.follow_davenport, axes=axes, order=order, start=start)
    return _follow(fn, rotations, "rotation", kwargs)


_example(follow_davenport, "dual_euler.follow_davenport(m, np.eye(3))",
         "dual_euler.dask.follow_davenport(d(m), np.eye(3))")


def follow_screws(transforms: Any, lines: Any, start: Any = None, **kwargs: Any) -> Any:
    """:func:`dual_euler.follow_screws` across chunks along time."""
    fn = functools.partial(_de.follow_screws, lines=lines, start=start)
    return _follow(fn, transforms, "motion", kwargs)


_example(follow_screws, "dual_euler.follow_screws(t, lines)", "dual_euler.dask.follow_screws(d(t), lines)")


def follow(robot: Any, poses: Any, start: Any = None, **kwargs: Any) -> Any:
    """:meth:`dual_euler.ThreeC.follow` across chunks along time."""
    fn = functools.partial(robot.follow, start=start)
    return _follow(fn, poses, "motion", kwargs)


_example(follow, "rb.follow(t)", "dual_euler.dask.follow(rb, d(t))")


# --- a whole study: one task per trial ----------------------------------------------------------


def _trial_table(path: str, name: str, markers: Any, joints: Sequence[str], sides: Sequence[str],
                 descriptions: Sequence[Any]) -> Any:
    """One trial's table (:meth:`dual_euler.JointsResult.to_dataframe`) with its ``trial``
    column first."""
    df = _de.joints(path, markers, joints, sides, descriptions=descriptions).to_dataframe()
    df.insert(0, "trial", name)
    return df


def study(
    paths: Any,
    markers: Any,
    joints: Sequence[str] = ("hip", "knee", "ankle"),
    sides: Sequence[str] = ("right", "left"),
    *,
    descriptions: Sequence[Any] = (),
    out: Any = None,
    scheduler: Any = None,
) -> Any:
    """The joint angles of a whole study on Dask: :func:`dual_euler.joints` on every trial,
    one task per trial (on the active ``dask.distributed`` client, else Dask's default
    scheduler), as one pandas DataFrame: a ``trial`` column (the file's name without
    ``.c3d``) and then the CLI's columns, the trials in the order given.

    ``paths``: a folder (its ``*.c3d`` files, sorted) or a list of ``.c3d`` paths; the other
    arguments are :func:`dual_euler.joints`'s; ``scheduler`` is passed to ``dask.compute``
    (``"sync"``, ``"processes"``, a client; by default the active one). With ``out``, the table is also written there:
    Parquet when pyarrow is installed, else CSV (``out``'s suffix is left as given). Returns
    the DataFrame.

    >>> import os, tempfile, numpy as np, dual_euler, dual_euler.dask
    >>> toml = dual_euler._native.EXAMPLE_MAP_TOML
    >>> folder = tempfile.mkdtemp()
    >>> for name, n in (("a", 20), ("b", 30)):
    ...     p, labels, rate, unit, _ = dual_euler._native.synthetic_capture(["knee"], toml, n, 100.0)
    ...     dual_euler._native.write_c3d(os.path.join(folder, name + ".c3d"), labels, rate, unit, p)
    >>> df = dual_euler.dask.study(folder, toml, ["knee"], scheduler="sync")
    >>> df.shape, sorted(set(df["trial"]))
    ((50, 17), ['a', 'b'])
    """
    import os

    import dask
    import pandas as pd

    if isinstance(paths, (str, os.PathLike)) and os.path.isdir(paths):
        folder = os.fspath(paths)
        paths = sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.lower().endswith(".c3d"))
    elif isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    if not paths:
        raise ValueError("paths: no .c3d trial")
    names = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    if isinstance(markers, os.PathLike):
        markers = os.fspath(markers)
    joints, sides = list(joints), list(sides)
    descriptions = [os.fspath(d) for d in descriptions]
    tasks = [
        dask.delayed(_trial_table)(p, n, markers, joints, sides, descriptions)
        for p, n in zip(paths, names)
    ]
    tables = dask.compute(*tasks, **({} if scheduler is None else {"scheduler": scheduler}))
    df = pd.concat(tables, ignore_index=True)
    if out is not None:
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            df.to_csv(out, index=False)
        else:
            df.to_parquet(out, index=False)
    return df
