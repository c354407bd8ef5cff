"""The one argument layer: every check and conversion of what a user passes (arrays and
their dtypes and shapes, rotations in their forms, ``workers``, ``errors``, ``degrees``,
``seq``, ``order``, tolerances, trajectories) and the call of a native function."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _native
from ._tolerances import Tolerances
from ._records import _FOLLOW_SCREW, _width


#: The most threads a call uses: the cores available to this process (larger ``workers``
#: values are capped to it).
MAX_WORKERS: int = int(_native.MAX_WORKERS)


def _tol(tolerances: Any) -> Any:
    if tolerances is None:
        return None
    if not isinstance(tolerances, Tolerances):
        raise TypeError(f"tolerances: expected a dual_euler.Tolerances, got {type(tolerances).__name__}")
    return tolerances._fields()


def _optional_positive(x: Any, name: str) -> Any:
    if x is None:
        return None
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name}: expected a number, got {x!r}")
    return float(x)


def _float_array(x: Any, name: str, keep_float32: bool = False) -> np.ndarray:
    """Every array argument's one dtype check: float32 (either byte order) stays float32 with
    ``keep_float32``, other integers and floats become float64 (native byte order)."""
    a = np.asarray(x)
    # Signed and unsigned integers and floats; not bool, complex, strings or objects.
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name}: expected an array of real numbers, got dtype {a.dtype}")
    if a.dtype.kind == "f" and a.dtype.itemsize < 4:
        # float16's rounding (about 5e-4) is beyond every default tolerance: each rotation or
        # rigid motion would be silently "invalid".
        raise TypeError(
            f"{name}: dtype {a.dtype.name} is not accepted (its rounding, about 5e-4, exceeds the"
            " library's tolerances: rotations and rigid motions would be 'invalid'); convert to"
            " float32 or float64 (x.astype(np.float32)), and for values already rounded to"
            " float16 pass tolerances= or normalize them"
        )
    # Compared by kind and size: a big-endian float32 ('>f4') is not == np.float32.
    f32 = a.dtype.kind == "f" and a.dtype.itemsize == 4
    dtype = np.float32 if keep_float32 and f32 else np.float64
    # asarray with order="C" keeps 0-d arrays 0-d (ascontiguousarray would make them 1-d).
    return np.asarray(a, dtype=dtype, order="C")


def _data(x: Any, name: str) -> np.ndarray:
    """A per-item argument: float32 stays float32 (the library's ``f32`` path), every other
    real dtype becomes float64."""
    return _float_array(x, name, keep_float32=True)


def _unify(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """The per-item arguments of one call in one float type: float32 when all are float32
    (as numpy's promotion would give), else float64."""
    if all(a.dtype == np.float32 for a in arrays):
        return arrays
    return tuple(np.asarray(a, dtype=np.float64) for a in arrays)


def _items(a: np.ndarray, name: str, tail: tuple[int, ...]) -> tuple[np.ndarray, tuple[int, ...]]:
    k = len(tail)
    if a.ndim < k or a.shape[a.ndim - k :] != tail:
        want = ", ".join(["..."] + [str(t) for t in tail])
        raise ValueError(f"{name}: expected shape ({want}), got {a.shape}")
    lead = a.shape[: a.ndim - k]
    return a.reshape(-1, math.prod(tail)), lead


def _rotations(
    x: Any, name: str, scalar_first: Any, quaternions: Any = None
) -> tuple[np.ndarray, tuple[int, ...], bool]:
    """Matrices ``(..., 3, 3)``, quaternions ``(..., 4)`` or a SciPy ``Rotation`` (its
    quaternions): ``(flat items, leading shape, scalar_first)``. ``quaternions`` says which of
    the two arrays ``x`` is (``None``: by its shape); a ``(..., 4, 4)`` array could be rigid
    motions or stacks of four quaternions, and is refused unless it says."""
    if quaternions is not None and not isinstance(quaternions, (bool, np.bool_)):
        raise TypeError(f"quaternions: expected None, True or False, got {quaternions!r}")
    sf = bool(scalar_first)
    if hasattr(x, "as_quat") and callable(x.as_quat) and not isinstance(x, np.ndarray):
        x, sf, quaternions = _rotation_quaternions(x), False, True
    a = _data(x, name)
    matrices = a.ndim >= 2 and a.shape[-2:] == (3, 3)
    quats = a.ndim >= 1 and a.shape[-1] == 4
    if quaternions is None and a.ndim >= 2 and a.shape[-2:] == (4, 4):
        raise ValueError(
            f"{name}: shape {a.shape} is ambiguous: (..., 4, 4) homogeneous transforms (rigid"
            " motions) or stacks of four quaternions (..., 4)? For the rotations of rigid motions"
            " pass their rotation part, t[..., :3, :3]; for quaternions pass quaternions=True"
        )
    if quaternions is None:
        quaternions = not matrices and quats
    if quaternions:
        if not quats:
            raise ValueError(f"{name}: expected quaternions (..., 4), got shape {a.shape}")
        flat, lead = _items(a, name, (4,))
    elif matrices:
        flat, lead = _items(a, name, (3, 3))
    elif quats:
        raise ValueError(f"{name}: expected matrices (..., 3, 3) (quaternions=False), got shape {a.shape}")
    else:
        raise ValueError(
            f"{name}: expected shape (..., 3, 3) (matrices) or (..., 4) (quaternions), got {a.shape}"
        )
    return flat, lead, sf


def _rotation_quaternions(r: Any) -> np.ndarray:
    """The quaternions of a SciPy ``Rotation`` (scalar last), read in place where SciPy keeps a
    stack of them as a float64 array ``(N, 4)``: its ``as_quat()`` copies that stack (4.4 ns per
    rotation of 1e6, BENCHMARKS.md), and the values are the same. Anything else (a single
    rotation, whose stored array is ``(1, 4)`` where ``as_quat()`` gives ``(4,)``; another
    SciPy; another class with ``as_quat``) goes through ``as_quat()``."""
    q = getattr(r, "_quat", None)
    if (
        isinstance(q, np.ndarray)
        and getattr(r, "single", True) is False
        and q.dtype == np.float64
        and q.ndim == 2
        and q.shape == (len(r), 4)
    ):
        return q
    return r.as_quat()


def _as_rotation(quaternions: np.ndarray) -> Any:
    """A SciPy ``Rotation`` of quaternions in SciPy's order (SciPy imported here, not when the
    package is)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(quaternions)


def _workers(workers: Any) -> int:
    """The thread count of a ``workers`` argument, in SciPy's convention (``scipy.fft``):
    ``n > 0`` threads, ``-k`` all cores but ``k - 1`` (``-1`` all), clamped to
    ``1..MAX_WORKERS``; ``0`` raises, as in SciPy."""
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)):
        raise ValueError(f"workers: expected an integer, got {workers!r}")
    n = int(workers)
    if n == 0:
        raise ValueError("workers: must not be zero (1 thread, -1 all cores, -k all but k - 1)")
    if n < 0:
        # The cores as the cap counts them (the process's, not os.cpu_count()'s machine).
        n += MAX_WORKERS + 1
    # Clamped here, so that any Python int (2**70 too) fits the native side's i64.
    return min(max(n, 1), MAX_WORKERS)


def _errors(errors: Any) -> bool:
    if errors not in ("nan", "raise"):
        raise ValueError(f"errors: expected 'nan' or 'raise', got {errors!r}")
    return errors == "raise"


#: What a single item of each per-item argument is called in an error message.
_SINGULAR = {
    "rotations": "the rotation",
    "transforms": "the rigid motion",
    "poses": "the pose",
    "angles": "the angles",
}


def _raise_first(failure: Any, name: str, lead: tuple[int, ...]) -> None:
    """Raises the first invalid item's error: ``name[i, j]: ...`` for an item of a stack,
    ``the rotation: ...`` (and so on) for a single item."""
    index, message = failure
    if not lead:
        raise ValueError(f"{_SINGULAR.get(name, name)}: {message}")
    where = ", ".join(str(int(i)) for i in np.unravel_index(index, lead))
    raise ValueError(f"{name}[{where}]: {message}")


def _degrees(degrees: Any) -> bool:
    """``degrees`` as SciPy takes it, but a bool only: a number there is most likely a
    positional argument of the old order (``workers``), not a request for degrees."""
    if isinstance(degrees, (bool, np.bool_)):
        return bool(degrees)
    raise TypeError(
        f"degrees: expected True or False, got {degrees!r} (the options after degrees, such as"
        " both= and workers=, are keyword-only)"
    )


def _seq(seq: Any, function: str) -> str:
    """A convention name (SciPy's ``seq``: ``"ZXZ"`` intrinsic, ``"zxz"`` extrinsic); a 0-d
    string array (as ``xarray.apply_ufunc`` passes one) is its string."""
    if isinstance(seq, np.ndarray) and seq.ndim == 0 and seq.dtype.kind == "U":
        seq = str(seq)
    if isinstance(seq, str):
        return str(seq)
    raise TypeError(
        f"seq: expected a convention name such as 'ZXZ', got {type(seq).__name__} (SciPy's"
        f" argument order: {function})"
    )


#: SciPy's names of the order of a Davenport sequence (``Rotation.from_davenport``'s).
_ORDERS = {"intrinsic": False, "i": False, "extrinsic": True, "e": True}


def _extrinsic(order: Any) -> bool:
    """Whether a Davenport ``order`` (``"intrinsic"``/``"i"`` or ``"extrinsic"``/``"e"``, as in
    SciPy) is extrinsic; a bool (the old ``extrinsic`` argument) raises."""
    if isinstance(order, (bool, np.bool_)):
        raise TypeError(
            f"order: expected 'intrinsic' or 'extrinsic', got the bool {bool(order)!r} (the old"
            " extrinsic flag): pass order='extrinsic' for extrinsic=True, order='intrinsic' for"
            " extrinsic=False"
        )
    if not isinstance(order, str):
        raise TypeError(f"order: expected 'intrinsic' or 'extrinsic', got {type(order).__name__}")
    if order not in _ORDERS:
        raise ValueError(
            f"order: expected 'intrinsic' (or 'i') or 'extrinsic' (or 'e'), got {order!r}"
        )
    return _ORDERS[order]


def _call(fn: Any, name: str, lead: tuple[int, ...], errors: Any, *args: Any) -> Any:
    """Calls a native function; raises on the first invalid item with ``errors="raise"``."""
    raise_ = _errors(errors)
    rec, codes, failure, *rest = fn(*args)
    if raise_ and failure is not None:
        _raise_first(failure, name, lead)
    return (rec, codes, *rest)


def _three_vectors(x: Any, name: str) -> np.ndarray:
    a = _float_array(x, name)
    if a.shape != (3, 3):
        raise ValueError(f"{name}: expected three 3-vectors, shape (3, 3), got {a.shape}")
    return a


def _lines(lines: Any) -> tuple[np.ndarray, np.ndarray]:
    """Three ``(direction, point)`` pairs (or an array ``(3, 2, 3)``): their directions and
    points, ``(3, 3)`` each."""
    try:
        pairs = [(d, p) for d, p in lines]
    except (TypeError, ValueError):
        raise ValueError("lines: expected three (direction, point) pairs") from None
    if len(pairs) != 3:
        raise ValueError(f"lines: expected three (direction, point) pairs, got {len(pairs)}")
    directions = [d for d, _ in pairs]
    points = [p for _, p in pairs]
    return _three_vectors(directions, "lines (directions)"), _three_vectors(points, "lines (points)")


def _pair(a: Any, b: Any, na: str, nb: str) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """Two ``(..., 3)`` arguments of the same shape, flat."""
    x, y = _unify(_data(a, na), _data(b, nb))
    if x.shape != y.shape:
        raise ValueError(f"{na} and {nb} differ in shape: {x.shape} and {y.shape}")
    fx, lead = _items(x, na, (3,))
    fy, _ = _items(y, nb, (3,))
    return fx, fy, lead


def _start(start: Any, size: int) -> Any:
    if start is None:
        return None
    s = _float_array(start, "start").reshape(-1)
    if s.shape != (size,):
        raise ValueError(f"start: expected {size} values, got {s.size}")
    return s.reshape(1, size)


def _seed(seed: Any, lead: tuple[int, ...], size: int) -> Any:
    """A previous result's ``carry``, one row per trajectory."""
    if seed is None:
        return None
    s = _float_array(seed, "seed")
    if s.shape != lead[:-1] + (size,):
        raise ValueError(f"seed: expected shape {lead[:-1] + (size,)} (a carry), got {s.shape}")
    return s.reshape(-1, size)


def _carry(carry: np.ndarray, lead: tuple[int, ...]) -> np.ndarray:
    return carry.reshape(lead[:-1] + carry.shape[-1:])


def _trajectory(lead: tuple[int, ...], name: str) -> int:
    if lead == ():
        raise ValueError(f"{name}: expected a trajectory (..., T, ...), got a single item")
    return max(lead[-1], 1)


def _joint_start(start: Any) -> Any:
    if start is None:
        return None
    try:
        angles, slides = start
    except (TypeError, ValueError):
        raise ValueError("start: expected (angles, slides)") from None
    joints = np.concatenate([_float_array(angles, "start"), _float_array(slides, "start")])
    return _start(joints, _width(_FOLLOW_SCREW))
