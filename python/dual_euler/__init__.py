"""Euler angles in every convention, generalized (Davenport) Euler angles about arbitrary axes,
dual Euler angles, screws about arbitrary lines and 3C robot kinematics, vectorized over numpy
arrays.

Conventions are named as SciPy names them ("ZXZ" intrinsic, "zxz" extrinsic), angles are in
radians (``degrees=True`` wherever angles go in or out) and in SciPy's ranges. Arguments come in
SciPy's order where SciPy has the function (``from_euler_angles(seq, angles, degrees)`` as
``Rotation.from_euler``, ``euler_angles(r, seq, degrees)`` as ``Rotation.as_euler``,
``davenport_angles(r, axes, order, degrees)`` with ``order`` ``"intrinsic"`` or ``"extrinsic"``);
the other options are keyword-only. A value that could mean two things is an error saying so: a
bool where an order goes, a number where ``degrees`` goes, a ``(4, 4)`` array where a rotation
goes (a rigid motion, or four quaternions: pass ``t[..., :3, :3]`` or ``quaternions=True``). Rotations are
``(..., 3, 3)`` matrices, ``(..., 4)`` quaternions in SciPy's order ``[x, y, z, w]``
(``scalar_first=True`` for ``[w, x, y, z]``) or SciPy ``Rotation`` objects (their quaternions:
a stack read in place, else through ``as_quat()``). Every function works on a single input as well
as on any stack of them.

Gaps are data: an item that is non-finite or not a rotation (a rigid motion, ...) gives NaN and
the status ``"invalid"`` for that item only; ``errors="raise"`` raises instead, naming the first
bad index. ``workers=`` is the number of threads in SciPy's convention (``-1``: all cores,
``-k``: all but ``k - 1``, at least one; ``0`` raises), capped at :data:`MAX_WORKERS` (the
cores available to the process); thread pools are kept across calls. float32 input (every
per-item argument, either byte order) runs in float32; integers, float64 and other floats run
in float64; float16 raises (its rounding fails the library's checks).

The mathematics is the Rust library ``dual-euler``; this module checks shapes and dtypes, calls
it (with the GIL released) and maps its answers to numpy arrays and result objects.

>>> import numpy as np, dual_euler
>>> r = dual_euler.from_euler_angles("ZXZ", [0.1, 0.2, 0.3])
>>> np.round(dual_euler.euler_angles(r, "ZXZ"), 12)
array([0.1, 0.2, 0.3])
"""

from __future__ import annotations

import json
import math
import os
from importlib.metadata import PackageNotFoundError, version as _version
from typing import Any, NamedTuple

import numpy as np

from . import _native

try:
    #: The installed distribution's version (the Rust workspace's version, set by maturin).
    __version__: str = _version("dual-euler")
except PackageNotFoundError:  # imported from a folder that was never installed
    __version__ = "0+unknown"

__all__ = [
    "euler_angles",
    "euler_decomposition",
    "from_euler_angles",
    "davenport_angles",
    "from_davenport_angles",
    "dual_zxz_angles",
    "from_dual_zxz_angles",
    "screw_angles",
    "from_screw_angles",
    "angular_velocity",
    "angle_rates",
    "screw_twist",
    "screw_joint_rates",
    "follow_euler",
    "follow_davenport",
    "follow_screws",
    "ThreeC",
    "EulerResult",
    "DavenportResult",
    "DualZxzResult",
    "ScrewResult",
    "InverseResult",
    "RatesResult",
    "JointRatesResult",
    "FollowResult",
    "FollowScrewResult",
    "PoseFitResult",
    "Tolerances",
    "nearest_in_pose",
    "KINDS",
    "STATUSES",
    "MAX_WORKERS",
]

#: The library's kinds of answer (``Kind::name``), in the order of its kind codes.
KINDS: tuple[str, ...] = tuple(k for k in _native.KIND_NAMES if k != "invalid")
#: Every status a decomposition reports: the kinds, then ``"invalid"`` (an item that could not
#: be answered: non-finite, not a rotation or not a rigid motion).
STATUSES: tuple[str, ...] = tuple(_native.KIND_NAMES)
#: The most threads a call uses: the cores available to this process (larger ``workers``
#: values are capped to it).
MAX_WORKERS: int = int(_native.MAX_WORKERS)



class Tolerances:
    """The library's tolerances (``dual_euler::Tolerances``): the input checks, the case
    distinctions a user may change and the exactness bound. A field not given keeps the
    library's default for the call's float type (it depends on the machine epsilon ``eps``:
    ``orthonormality``, ``determinant``, ``unit_norm`` ``max(1e-6, 1024 eps)``; ``parallel``,
    ``rank``, ``dual_gimbal_lock`` ``sqrt(eps)``; ``gimbal_lock``, ``boundary`` ``16 eps``;
    ``exact`` ``4096 eps``). Values are checked by the library (finite, non-negative) when the
    object is made. Pass it as ``tolerances=`` to any decomposition, rate inversion or
    trajectory function, or to :class:`ThreeC`; it pickles, compares and hashes by value.

    >>> import dual_euler
    >>> tol = dual_euler.Tolerances(gimbal_lock=1e-7)
    >>> tol
    Tolerances(gimbal_lock=1e-07)
    >>> tol.values()["gimbal_lock"], tol.values()["exact"]  # given, and the float64 default
    (1e-07, 9.094947017729282e-13)
    >>> dual_euler.Tolerances(rank=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: tolerances: tolerance rank = -1 must be finite and non-negative
    """

    #: The fields, in the library's order.
    FIELDS: tuple[str, ...] = tuple(_native.TOLERANCE_FIELDS)
    __slots__ = ("_given",)

    def __init__(self, **fields: float) -> None:
        unknown = set(fields) - set(self.FIELDS)
        if unknown:
            raise TypeError(f"Tolerances: unknown fields {sorted(unknown)}")
        given = {k: float(fields[k]) for k in self.FIELDS if fields.get(k) is not None}
        object.__setattr__(self, "_given", given)
        _native.resolve_tolerances(self._fields(), "float64")  # the library's check

    @classmethod
    def scipy(cls) -> "Tolerances":
        """SciPy's gimbal-lock threshold (``sin(1e-7)`` on the middle angle), so that results
        near a lock match ``Rotation.as_euler`` (the library's ``Tolerances::scipy``).

        >>> import dual_euler
        >>> dual_euler.Tolerances.scipy()
        Tolerances(gimbal_lock=9.999999999999982e-08)
        """
        g = _native.scipy_tolerances()[cls.FIELDS.index("gimbal_lock")]
        return cls(gimbal_lock=g)

    def _fields(self) -> list:
        return [self._given.get(k) for k in self.FIELDS]

    def given(self) -> dict:
        """The fields given (the others are the defaults of the call's float type).

        >>> import dual_euler
        >>> dual_euler.Tolerances(rank=1e-6).given()
        {'rank': 1e-06}
        """
        return dict(self._given)

    def values(self, dtype: Any = np.float64) -> dict:
        """Every field as the library uses it for ``dtype`` (float64 or float32).

        >>> import numpy as np, dual_euler
        >>> v = dual_euler.Tolerances().values(np.float32)
        >>> v["orthonormality"], v["rank"] == float(np.sqrt(np.float32(np.finfo(np.float32).eps)))
        (0.0001220703125, True)
        """
        name = np.dtype(dtype).name
        return dict(zip(self.FIELDS, _native.resolve_tolerances(self._fields(), name)))

    def __getattr__(self, name: str) -> float:
        if name in Tolerances.FIELDS:
            return self.values()[name]
        raise AttributeError(name)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Tolerances are immutable; make a new one")

    def __reduce__(self) -> tuple:
        return (_tolerances_from, (self.given(),))

    def __eq__(self, other: Any) -> bool:
        return isinstance(other, Tolerances) and other._given == self._given

    def __hash__(self) -> int:
        return hash(tuple(sorted(self._given.items())))

    def __repr__(self) -> str:
        return "Tolerances(" + ", ".join(f"{k}={v!r}" for k, v in self._given.items()) + ")"


def _tolerances_from(given: dict) -> Tolerances:
    return Tolerances(**given)


def _tol(tolerances: Any) -> Any:
    if tolerances is None:
        return None
    if not isinstance(tolerances, Tolerances):
        raise TypeError(f"tolerances: expected a dual_euler.Tolerances, got {type(tolerances).__name__}")
    return tolerances._fields()

_STATUS_ARRAY = np.array(STATUSES)
_RATE_ARRAY = np.array(_native.RATE_NAMES)
_COMBINATIONS = np.array(["", "sum", "difference"])
_GIMBAL_LOCK = STATUSES.index("gimbal_lock")
# From this many items on, the status strings are built natively (in `workers` threads);
# below, by numpy.
_NATIVE_NAMES = 1 << 16

# The native records' layouts, field name -> (start, stop) columns, as python/src writes them.
_ANGLE = _native.ANGLE_RECORD
_RATE = _native.RATE_RECORD
_DUAL_ZXZ = _native.DUAL_ZXZ_RECORD
_SCREW = _native.SCREW_RECORD
_FIT = _native.FIT_RECORD
_TWIST = _native.TWIST_RECORD
_JOINT_RATE = _native.JOINT_RATE_RECORD
_FOLLOW_SCREW = _native.FOLLOW_SCREW_RECORD
_INVERSE = _native.INVERSE_RECORD
_FOLLOW_ROBOT = _native.FOLLOW_ROBOT_RECORD
_LIMIT = _native.LIMIT_RECORD  # a joint's row of the limits ThreeC passes in


def _field(rec: np.ndarray, layout: dict, name: str) -> np.ndarray:
    """A record field's columns ``(N, k)``, or its column ``(N,)`` for a one-value field."""
    start, stop = layout[name]
    return rec[:, start] if stop - start == 1 else rec[:, start:stop]


def _span(rec: np.ndarray, layout: dict, first: str, last: str) -> np.ndarray:
    """The columns of the fields ``first`` through ``last`` of a record."""
    return rec[:, layout[first][0] : layout[last][1]]


def _width(layout: dict) -> int:
    """The values per item of a record."""
    return max(stop for _, stop in layout.values())


class EulerResult(NamedTuple):
    """Euler angles of each rotation, with the kind of the answer.

    Every result type has its fields in one order: the values (angles, slides), the
    ``status``, the residual(s), the lock's fields, the free directions, then what the kind
    adds.

    ``angles`` ``(..., 2, 3)``: both sets, the first in SciPy's ranges (at a gimbal lock the
    representative, third angle zero, twice). ``status``: ``"regular"``, ``"gimbal_lock"`` or
    ``"invalid"`` per rotation. ``residual`` is 0 for a regular answer (every rotation has Euler
    angles), the largest entry of ``R - compose(representative)`` at a gimbal lock (rounding
    with the default tolerances; about the distance to the lock with a looser ``gimbal_lock``,
    such as ``Tolerances.scipy()``'s), NaN for invalid items. ``lock_combination``: ``"sum"``
    (``a + c`` is determined), ``"difference"`` (``a - c``) or ``""`` (no lock); ``lock_value``
    its value (NaN without a lock).
    """

    angles: np.ndarray
    status: Any
    residual: Any
    lock_combination: Any
    lock_value: Any


class DavenportResult(NamedTuple):
    """Generalized Euler angles of each rotation.

    ``angles`` has shape ``(..., 2, 3)``: both solution sets (a single solution, such as a gimbal
    lock's representative or the nearest set of an unreachable rotation, is stored twice).
    ``status`` names the kind per rotation (``"regular"``, ``"double_root"``, ``"gimbal_lock"``,
    ``"unreachable"`` or ``"invalid"``); ``residual`` is the largest entry of
    ``R - compose(angles)`` for unreachable rotations and gimbal locks (rounding with the default
    tolerances; about the distance to the lock with a looser ``gimbal_lock``) and 0 for the
    others.
    ``lock_combination`` and ``lock_value`` as in :class:`EulerResult`.
    """

    angles: np.ndarray
    status: Any
    residual: Any
    lock_combination: Any
    lock_value: Any


class DualZxzResult(NamedTuple):
    """Dual ZXZ Euler angles ``T = Z(b, sb) X(g, sg) Z(d, sd)`` of each rigid motion.

    ``angles`` and ``slides`` ``(..., 2, 3)``: both sets (the first with ``g`` in ``[0, pi]``).
    At a gimbal lock (``status == "gimbal_lock"``: the z axis and its image parallel) both slots
    hold the representative, ``lock_combination`` names ``b +- d`` (and ``sb +- sd``),
    ``lock_angle`` and ``lock_slide`` their values and ``coaxial`` whether the axes coincide.
    """

    angles: np.ndarray
    slides: np.ndarray
    status: Any
    lock_combination: Any
    lock_angle: Any
    lock_slide: Any
    coaxial: Any


class ScrewResult(NamedTuple):
    """Screws about three lines of each rigid motion.

    ``angles`` and ``slides`` have shape ``(..., 2, 3)``: both solutions; a double root's, an
    unreachable motion's nearest solution twice; for ``"single"`` the exact solution, then the
    other root's nearest solution (not exact; as the CLI reports it). ``status`` is
    ``"regular"``, ``"single"``, ``"double_root"``, ``"gimbal_lock"``, ``"unreachable"`` or
    ``"invalid"`` per motion and ``residual`` the residual of the nearest solution of
    unreachable motions, of a gimbal lock's members (about the distance to the lock with a
    looser ``gimbal_lock``), 0 otherwise; ``other_residual`` a single answer's other root's
    residual (NaN for the other kinds). ``lock_combination`` and ``lock_value``: the rotation
    family at a lock; ``free_slides`` ``(..., 3)``: the unit direction the slides are free along
    (double root, lock; zero otherwise); ``angle_free``: at a lock with joint lines 1 and 3
    coincident, the split of the angles is free too.
    """

    angles: np.ndarray
    slides: np.ndarray
    status: Any
    residual: Any
    other_residual: Any
    lock_combination: Any
    lock_value: Any
    free_slides: Any
    angle_free: Any


class InverseResult(NamedTuple):
    """3C inverse kinematics of each pose: the fields of :class:`ScrewResult` (joint angles
    ``theta_i`` in the joint ranges, slides ``d_i``), and per solution slot ``(..., 2)``
    whether it is ``accepted`` by the joint limits and, for a dropped one, the library's
    ``reasons`` (``None`` otherwise), in the robot's units.
    """

    angles: np.ndarray
    slides: np.ndarray
    status: Any
    residual: Any
    other_residual: Any
    lock_combination: Any
    lock_value: Any
    free_slides: Any
    angle_free: Any
    accepted: Any
    reasons: Any


class RatesResult(NamedTuple):
    """Angle rates for angular velocities: ``rates`` ``(..., 3)``, ``status`` ``"regular"``,
    ``"singular"`` (gimbal lock or reachability boundary: minimum-norm least-squares rates) or
    ``"invalid"``, the ``residual`` ``|W rates - omega|`` and the ``free`` unit direction of
    rates producing no rotation (zero when regular)."""

    rates: np.ndarray
    status: Any
    residual: Any
    free: np.ndarray


class JointRatesResult(NamedTuple):
    """Joint rates for twists: ``angle_rates`` and ``slide_rates`` ``(..., 3)``, ``status``
    (``"regular"``, ``"singular"``, ``"invalid"``), the ``residual`` of the twist and the free
    direction ``free_angle_rates``, ``free_slide_rates`` (zero when regular)."""

    angle_rates: np.ndarray
    slide_rates: np.ndarray
    status: Any
    residual: Any
    free_angle_rates: np.ndarray
    free_slide_rates: np.ndarray


class FollowResult(NamedTuple):
    """Angles along trajectories ``(..., T, 3)``, unwrapped, and the status of each frame.
    ``carry`` ``(..., 3)`` is each trajectory's state after its last frame (the last kept
    answer, in radians; NaN when none): pass it as ``seed=`` to continue the trajectories
    with their next frames, exactly as if both parts had been followed in one call."""

    angles: np.ndarray
    status: Any
    carry: np.ndarray


class FollowScrewResult(NamedTuple):
    """Angles and slides along trajectories ``(..., T, 3)`` each, the status of each frame
    and, for a 3C robot, whether a solution within the joint limits was ``found``. ``carry``
    is each trajectory's state after its last frame, to pass as ``seed=`` (as in
    :class:`FollowResult`)."""

    angles: np.ndarray
    slides: np.ndarray
    status: Any
    found: Any
    carry: np.ndarray


class PoseFitResult(NamedTuple):
    """The nearest solution in the pose metric ``d^2 = |R_a - R_b|_F^2 + |t_a - t_b|^2 / L^2``
    (the library's ``PoseFit``): ``angles`` and ``slides`` ``(..., 3)`` (for the 3C robot the
    joint values), ``status`` the kind of the orientation-first answer (:func:`screw_angles`,
    :meth:`ThreeC.inverse`; the fit runs only when it is ``"unreachable"``) or ``"invalid"``,
    the ``residual`` of the solution's motion (largest entry of the difference of the 4x4
    matrices) and its metric ``distance`` from the target, whether it is ``exact``, whether a slide sits ``at_slide_bound`` (longer slides would come nearer), the
    ``orientation_first_distance`` (never smaller than ``distance``) and the metric's
    ``length`` ``L``."""

    angles: np.ndarray
    slides: np.ndarray
    status: Any
    residual: Any
    distance: Any
    exact: Any
    at_slide_bound: Any
    orientation_first_distance: Any
    length: Any


def _pose_fit_result(rec: np.ndarray, codes: np.ndarray, lead: tuple[int, ...]) -> PoseFitResult:
    def f(name: str) -> np.ndarray:
        return _field(rec, _FIT, name)

    return PoseFitResult(
        f("angles").reshape(lead + (3,)),
        f("slides").reshape(lead + (3,)),
        _status(codes, lead),
        _scalar(f("residual"), lead),
        _scalar(f("distance"), lead),
        _flag(f("exact"), lead),
        _flag(f("at_slide_bound"), lead),
        _scalar(f("orientation_first_distance"), lead),
        _scalar(f("length"), lead),
    )


def _optional_positive(x: Any, name: str) -> Any:
    if x is None:
        return None
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name}: expected a number, got {x!r}")
    return float(x)


# --- arguments ------------------------------------------------------------------------------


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


def _status(
    codes: np.ndarray, lead: tuple[int, ...], names: np.ndarray = _STATUS_ARRAY, workers: int = 1
) -> Any:
    if lead == ():
        return str(names[int(codes[0])])
    if codes.size >= _NATIVE_NAMES:
        # The names' rows copied natively, in `workers` threads (numpy's take is one thread, and
        # slower in one too: 13.8 against 10.5 ns per rotation for 1e6 statuses).
        out = np.empty(codes.shape, names.dtype)
        rows = names.view(np.uint32).reshape(len(names), -1)
        _native.fill_names(codes, rows, out.view(np.uint32).reshape(codes.size, -1), workers)
        return out.reshape(lead)
    return names[codes].reshape(lead)


def _scalar(x: np.ndarray, lead: tuple[int, ...]) -> Any:
    return float(x[0]) if lead == () else x.reshape(lead)


def _flag(x: np.ndarray, lead: tuple[int, ...]) -> Any:
    b = x == 1.0
    return bool(b[0]) if lead == () else b.reshape(lead)


def _combination(x: np.ndarray, codes: np.ndarray, lead: tuple[int, ...]) -> Any:
    """The lock combination's names from its record column ``x`` (codes 1, 2), ``""`` for the
    items that are not a gimbal lock (the only kind with a combination). Only the lock items'
    values are read: ``x`` is a column of the whole record, and reading all of it read the
    whole record (16 of 19 ns per rotation for ``davenport_angles``'s combination). ``""`` is
    all zero bytes, so the array starts as ``np.zeros`` (pages the allocator gives zeroed):
    filling it with ``""`` wrote 40 MB for 1e6 rotations (8.1 ns per rotation)."""
    names = np.zeros(codes.shape, dtype=_COMBINATIONS.dtype)
    lock = codes == _GIMBAL_LOCK
    if lock.any():
        names[lock] = _COMBINATIONS[x[lock].astype(np.intp)]
    return str(names[0]) if lead == () else names.reshape(lead)


def _lock_combination(
    index: np.ndarray, code: np.ndarray, shape: tuple[int, ...], lead: tuple[int, ...]
) -> Any:
    """:func:`_combination` from the gimbal locks alone: their indices and combination codes."""
    names = np.zeros(shape, dtype=_COMBINATIONS.dtype)
    names[index] = _COMBINATIONS[code.astype(np.intp)]
    return str(names[0]) if lead == () else names.reshape(lead)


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


# --- rotations ------------------------------------------------------------------------------


def euler_angles(
    rotations: Any,
    seq: str,
    degrees: bool = False,
    *,
    both: bool = False,
    workers: int = 1,
    scalar_first: bool = False,
    quaternions: Any = None,
    errors: str = "nan",
    tolerances: Any = None,
) -> np.ndarray:
    """Euler angles of rotations in one of the 24 conventions: a drop-in for SciPy's
    ``Rotation.as_euler(seq, degrees)`` (the same positional arguments).

    ``rotations`` is ``(..., 3, 3)`` matrices, ``(..., 4)`` quaternions (``[x, y, z, w]``, or
    ``[w, x, y, z]`` with ``scalar_first=True``) or a SciPy ``Rotation``; a ``(..., 4, 4)``
    array is refused as ambiguous (rigid motions, or four quaternions: pass ``t[..., :3, :3]``,
    or ``quaternions=True``). Returns ``(..., 3)`` in SciPy's ranges, equal to
    ``Rotation.as_euler(seq)`` away from gimbal lock; at a lock the third angle is zero, as in
    SciPy (the kind of each answer and the lock's combination: :func:`euler_decomposition`).
    With ``both=True`` returns ``(..., 2, 3)``: the set in SciPy's ranges and the other one.
    Invalid rotations give NaN (``errors="raise"`` raises). ``workers`` is the number of
    threads (``-1``: all cores); the answer does not depend on it.

    >>> import numpy as np, dual_euler
    >>> from scipy.spatial.transform import Rotation
    >>> r = Rotation.from_euler("ZXZ", [10, 20, 30], degrees=True)
    >>> np.round(dual_euler.euler_angles(r, "ZXZ", True), 9)  # degrees, as r.as_euler("ZXZ", True)
    array([10., 20., 30.])
    >>> np.round(r.as_euler("ZXZ", degrees=True), 9)  # SciPy's own
    array([10., 20., 30.])
    >>> m = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])  # R_x(90 deg)
    >>> np.round(dual_euler.euler_angles(m, "ZXZ", degrees=True, both=True), 9)
    array([[  0.,  90.,   0.],
           [180., -90., 180.]])
    >>> dual_euler.euler_angles([[1.0, 0, 0, 0], [0, 0, 0, np.nan]], "xyz")  # a gap
    array([[3.14159265, 0.        , 0.        ],
           [       nan,        nan,        nan]])
    """
    flat, lead, sf = _rotations(rotations, "rotations", scalar_first, quaternions)
    width = _ANGLE["alternate"][1] if both else _ANGLE["primary"][1]
    rec, _ = _call(
        _native.euler, "rotations", lead, errors,
        flat, sf, _seq(seq, "euler_angles(rotations, seq, degrees)"), width, _degrees(degrees),
        _workers(workers), _tol(tolerances)
    )
    return rec.reshape(lead + ((2, 3) if both else (3,)))


def euler_decomposition(
    rotations: Any,
    seq: str,
    degrees: bool = False,
    *,
    workers: int = 1,
    scalar_first: bool = False,
    quaternions: Any = None,
    errors: str = "nan",
    tolerances: Any = None,
) -> EulerResult:
    """Euler angles with the kind of each answer: both sets, the status (``"regular"``,
    ``"gimbal_lock"``, ``"invalid"``), the residual, the lock's combination and value (see
    :class:`EulerResult`). Arguments as in :func:`euler_angles`.

    >>> import numpy as np, dual_euler
    >>> r = dual_euler.from_euler_angles("ZXZ", [[30, 0, 20], [10, 20, 30]], degrees=True)
    >>> res = dual_euler.euler_decomposition(r, "ZXZ", degrees=True)
    >>> res.status
    array(['gimbal_lock', 'regular'], dtype='<U14')
    >>> res.lock_combination, np.round(res.lock_value, 9)
    (array(['sum', ''], dtype='<U10'), array([50., nan]))
    """
    flat, lead, sf = _rotations(rotations, "rotations", scalar_first, quaternions)
    n = _workers(workers)
    rec, codes = _call(
        _native.euler, "rotations", lead, errors,
        flat, sf, _seq(seq, "euler_decomposition(rotations, seq, degrees)"), _width(_ANGLE),
        _degrees(degrees), n, _tol(tolerances)
    )
    return EulerResult(
        _span(rec, _ANGLE, "primary", "alternate").reshape(lead + (2, 3)),
        _status(codes, lead, workers=n),
        _scalar(_field(rec, _ANGLE, "residual"), lead),
        _combination(_field(rec, _ANGLE, "lock_combination"), codes, lead),
        _scalar(_field(rec, _ANGLE, "lock_value"), lead),
    )


def from_euler_angles(
    seq: str,
    angles: Any,
    degrees: bool = False,
    *,
    quaternion: bool = False,
    scalar_first: bool = False,
    as_rotation: bool = False,
    workers: int = 1,
    errors: str = "nan",
) -> Any:
    """Rotation matrices ``(..., 3, 3)`` of Euler angles ``(..., 3)``, or quaternions
    ``(..., 4)`` with ``quaternion=True`` (SciPy's order unless ``scalar_first``): SciPy's
    ``Rotation.from_euler(seq, angles, degrees).as_matrix()``, with SciPy's positional
    arguments. Non-finite angles give NaN.

    >>> import numpy as np, dual_euler
    >>> np.round(dual_euler.from_euler_angles("xyz", [90, 0, 0], True), 12) + 0.0  # degrees
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    >>> np.round(dual_euler.from_euler_angles("xyz", [90, 0, 0], degrees=True, quaternion=True), 12)
    array([0.70710678, 0.        , 0.        , 0.70710678])

    With ``as_rotation=True`` the answer is a SciPy ``Rotation`` (made by
    ``Rotation.from_quat`` from our quaternions; SciPy is imported only then), as
    ``Rotation.from_euler(seq, angles)`` gives; a ``Rotation`` holds no NaN frame, so a
    non-finite angle raises (as with ``errors="raise"``):

    >>> from scipy.spatial.transform import Rotation
    >>> r = dual_euler.from_euler_angles("ZXZ", [[10, 20, 30], [40, 50, 60]], True, as_rotation=True)
    >>> type(r).__name__, len(r)
    ('Rotation', 2)
    >>> s = Rotation.from_euler("ZXZ", [[10, 20, 30], [40, 50, 60]], True)  # SciPy's own
    >>> float(np.abs((r.inv() * s).magnitude()).max()) < 1e-15
    True
    """
    seq = _seq(seq, "from_euler_angles(seq, angles, degrees), as Rotation.from_euler")
    a = _data(angles, "angles")
    flat, lead = _items(a, "angles", (3,))
    quaternion = bool(quaternion) or bool(as_rotation)
    if as_rotation and _errors(errors) is False:
        errors = "raise"  # a Rotation holds no NaN frame: the first invalid one raises
    rec, _ = _call(
        _native.compose_euler, "angles", lead, errors,
        flat, seq, quaternion, bool(scalar_first) and not as_rotation,
        _degrees(degrees), _workers(workers),
    )
    out = rec.reshape(lead + ((4,) if quaternion else (3, 3)))
    return _as_rotation(out) if as_rotation else out


def davenport_angles(
    rotations: Any,
    axes: Any,
    order: str = "intrinsic",
    degrees: bool = False,
    *,
    workers: int = 1,
    scalar_first: bool = False,
    quaternions: Any = None,
    errors: str = "nan",
    tolerances: Any = None,
) -> DavenportResult:
    """Generalized Euler angles about three arbitrary axes, both solution sets.

    Solves ``R = R_n1(a1) R_n2(a2) R_n3(a3)`` (``order="intrinsic"``, or ``"i"``) or
    ``R = R_n3(a3) R_n2(a2) R_n1(a1)`` (``order="extrinsic"``, or ``"e"``) for ``rotations``
    (as in :func:`euler_angles`) and ``axes`` ``(3, 3)`` (one axis per row, any length;
    consecutive axes must not be parallel). The positional arguments are SciPy's
    ``Rotation.as_davenport(axes, order, degrees)`` (one set, orthogonal axes only); a bool
    where the order goes (the old ``extrinsic`` flag) raises ``TypeError``.

    >>> import numpy as np, dual_euler
    >>> d = np.radians
    >>> n1 = [np.cos(d(80)) * np.cos(d(45)), np.cos(d(80)) * np.sin(d(45)), np.sin(d(80))]
    >>> n2 = [np.sin(d(60)), np.cos(d(60)), 0.0]
    >>> n = np.array([np.cos(d(50)) * np.cos(d(25)), np.cos(d(50)) * np.sin(d(25)), np.sin(d(50))])
    >>> k = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    >>> r = np.eye(3) + np.sin(d(60)) * k + (1 - np.cos(d(60))) * k @ k  # R_n(60 deg)
    >>> res = dual_euler.davenport_angles(r, [n1, n2, [1.0, 0, 0]], "intrinsic", True)
    >>> res.status
    'regular'
    >>> np.round(res.angles, 2)
    array([[  48.64,   -4.5 ,   33.73],
           [ -12.21,  179.27, -139.79]])
    """
    extrinsic = _extrinsic(order)
    flat, lead, sf = _rotations(rotations, "rotations", scalar_first, quaternions)
    ax = _three_vectors(axes, "axes")
    n = _workers(workers)
    # Written in place by the library's kernels: the sets, residuals, codes and lock values of
    # every item, and the combination of the few gimbal locks.
    sets, codes, residual, value, lock_index, lock_code = _call(
        _native.davenport, "rotations", lead, errors,
        flat, sf, ax, extrinsic, _degrees(degrees), n, _tol(tolerances)
    )
    return DavenportResult(
        sets.reshape(lead + (2, 3)),
        _status(codes, lead, workers=n),
        _scalar(residual, lead),
        _lock_combination(lock_index, lock_code, codes.shape, lead),
        _scalar(value, lead),
    )


def from_davenport_angles(
    axes: Any,
    order: str,
    angles: Any,
    degrees: bool = False,
    *,
    quaternion: bool = False,
    scalar_first: bool = False,
    as_rotation: bool = False,
    workers: int = 1,
    errors: str = "nan",
) -> Any:
    """Rotations of Davenport angles about any three non-zero axes: matrices ``(..., 3, 3)``
    (quaternions ``(..., 4)`` with ``quaternion=True``, a SciPy ``Rotation`` with
    ``as_rotation=True``), in SciPy's argument order ``Rotation.from_davenport(axes, order,
    angles, degrees)`` (SciPy: orthogonal consecutive axes only); ``order`` is
    ``"intrinsic"``/``"i"`` or ``"extrinsic"``/``"e"``.

    >>> import numpy as np, dual_euler
    >>> r = dual_euler.from_davenport_angles(np.eye(3), "intrinsic", [90, 0, 0], True)
    >>> np.round(r, 12) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    extrinsic = _extrinsic(order)
    ax = _three_vectors(axes, "axes")
    a = _data(angles, "angles")
    flat, lead = _items(a, "angles", (3,))
    quaternion = bool(quaternion) or bool(as_rotation)
    if as_rotation and _errors(errors) is False:
        errors = "raise"  # a Rotation holds no NaN frame: the first invalid one raises
    rec, _ = _call(
        _native.compose_davenport, "angles", lead, errors,
        flat, ax, extrinsic, quaternion,
        bool(scalar_first) and not as_rotation, _degrees(degrees), _workers(workers),
    )
    out = rec.reshape(lead + ((4,) if quaternion else (3, 3)))
    return _as_rotation(out) if as_rotation else out


# --- rigid motions ----------------------------------------------------------------------------


def dual_zxz_angles(
    transforms: Any, *, degrees: bool = False, workers: int = 1, errors: str = "nan", tolerances: Any = None
) -> DualZxzResult:
    """Dual ZXZ Euler angles ``T = Z(b, sb) X(g, sg) Z(d, sd)`` of rigid motions
    ``(..., 4, 4)`` (see :class:`DualZxzResult`).

    >>> import numpy as np, dual_euler
    >>> t = dual_euler.from_dual_zxz_angles([10, 20, 30], [1, 2, 3], degrees=True)
    >>> res = dual_euler.dual_zxz_angles(t, degrees=True)
    >>> res.status, np.round(res.angles[0], 9), np.round(res.slides[0], 9)
    ('regular', array([10., 20., 30.]), array([1., 2., 3.]))
    """
    a = _data(transforms, "transforms")
    flat, lead = _items(a, "transforms", (4, 4))
    rec, codes = _call(
        _native.dual_zxz, "transforms", lead, errors, flat, _degrees(degrees), _workers(workers), _tol(tolerances)
    )

    def f(name: str) -> np.ndarray:
        return _field(rec, _DUAL_ZXZ, name)

    return DualZxzResult(
        f("angles").reshape(lead + (2, 3)),
        f("slides").reshape(lead + (2, 3)),
        _status(codes, lead, workers=_workers(workers)),
        _combination(f("lock_combination"), codes, lead),
        _scalar(f("lock_angle"), lead),
        _scalar(f("lock_slide"), lead),
        _flag(f("coaxial"), lead),
    )


def from_dual_zxz_angles(
    angles: Any,
    slides: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
) -> np.ndarray:
    """Rigid motions ``(..., 4, 4)`` ``Z(b, sb) X(g, sg) Z(d, sd)`` of angles and slides
    ``(..., 3)`` each.

    >>> import numpy as np, dual_euler
    >>> dual_euler.from_dual_zxz_angles([0, 0, 0], [1, 2, 3])[:3, 3]  # (sg, 0, sb + sd)
    array([2., 0., 4.])
    """
    fa, fs, lead = _pair(angles, slides, "angles", "slides")
    rec, _ = _call(
        _native.compose_dual_zxz, "angles", lead, errors, fa, fs, _degrees(degrees),
        _workers(workers),
    )
    return rec.reshape(lead + (4, 4))


def _screw_result(
    rec: np.ndarray, codes: np.ndarray, lead: tuple[int, ...], workers: int = 1,
    layout: dict = _SCREW,
) -> tuple:
    """The fields of :class:`ScrewResult` from a screw record (or an inverse-kinematics
    record, ``layout=_INVERSE``, which has the screw record's fields)."""

    def f(name: str) -> np.ndarray:
        return _field(rec, layout, name)

    return (
        f("angles").reshape(lead + (2, 3)),
        f("slides").reshape(lead + (2, 3)),
        _status(codes, lead, workers=workers),
        _scalar(f("residual"), lead),
        _scalar(f("other_residual"), lead),
        _combination(f("lock_combination"), codes, lead),
        _scalar(f("lock_value"), lead),
        f("free_slides").reshape(lead + (3,)),
        _flag(f("angle_free"), lead),
    )


def screw_angles(
    transforms: Any,
    lines: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
    tolerances: Any = None,
) -> ScrewResult:
    """Generalized dual Euler angles: three screws about three lines.

    Solves ``T = S_L1(a1, d1) S_L2(a2, d2) S_L3(a3, d3)``, where ``S_L(a, d)`` turns by ``a``
    about the line ``L`` and slides by ``d`` along it, for ``transforms`` ``(..., 4, 4)``
    (homogeneous rigid motions) and ``lines`` three ``(direction, point)`` pairs (or an array
    ``(3, 2, 3)``). A ``"single"`` answer's second set is the other root's nearest solution,
    with its ``other_residual`` (see :class:`ScrewResult`).

    >>> import numpy as np, dual_euler
    >>> lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 1, 0]), ([0, 1, 1], [1, 0, 0])]
    >>> t = dual_euler.from_screw_angles([0.1, 0.2, 0.3], [1, 2, 3], lines)
    >>> res = dual_euler.screw_angles(t, lines)
    >>> res.status, res.angles.shape, res.slides.shape
    ('regular', (2, 3), (2, 3))
    >>> bool(np.allclose(dual_euler.from_screw_angles(res.angles, res.slides, lines), t))
    True
    """
    a = _data(transforms, "transforms")
    flat, lead = _items(a, "transforms", (4, 4))
    d, p = _lines(lines)
    rec, codes = _call(
        _native.screw_angles, "transforms", lead, errors,
        flat, d, p, _degrees(degrees), _workers(workers), _tol(tolerances)
    )
    return ScrewResult(*_screw_result(rec, codes, lead, _workers(workers)))


def from_screw_angles(
    angles: Any,
    slides: Any,
    lines: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
) -> np.ndarray:
    """Rigid motions ``(..., 4, 4)`` ``S_L1(a1, d1) S_L2(a2, d2) S_L3(a3, d3)`` of angles and
    slides ``(..., 3)`` each about three lines (any lines).

    >>> import numpy as np, dual_euler
    >>> lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 0, 0]), ([0, 0, 1], [0, 0, 0])]
    >>> dual_euler.from_screw_angles([0, 0, 0], [1, 2, 3], lines)[:3, 3]
    array([2., 0., 4.])
    """
    fa, fs, lead = _pair(angles, slides, "angles", "slides")
    d, p = _lines(lines)
    rec, _ = _call(
        _native.compose_screws, "angles", lead, errors,
        fa, fs, d, p, _degrees(degrees), _workers(workers),
    )
    return rec.reshape(lead + (4, 4))


def nearest_in_pose(
    transforms: Any,
    lines: Any,
    *,
    length: Any = None,
    max_slide: Any = None,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
    tolerances: Any = None,
) -> PoseFitResult:
    """The screws about three lines whose motion is nearest each of ``transforms``
    ``(..., 4, 4)`` in the pose metric (the library's ``GeneralizedDualSolver::
    nearest_in_pose``): the exact solution when there is one, else the nearest fit with slides
    at most ``max_slide`` long (see :class:`PoseFitResult`). ``length`` is the metric's ``L``
    (default: ``1 +`` the problem's lengths, per motion); ``max_slide`` defaults to ``1024 L``.
    :func:`screw_angles` answers an unreachable motion orientation first instead.

    >>> import numpy as np, dual_euler
    >>> lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 1, 0]), ([0, 1, 1], [1, 0, 0])]
    >>> t = dual_euler.from_screw_angles([0.1, 0.2, 0.3], [1, 2, 3], lines)
    >>> fit = dual_euler.nearest_in_pose(t, lines)
    >>> fit.status, fit.exact, fit.distance < 1e-12
    ('regular', True, True)
    >>> bool(np.allclose(dual_euler.from_screw_angles(fit.angles, fit.slides, lines), t))
    True
    """
    a = _data(transforms, "transforms")
    flat, lead = _items(a, "transforms", (4, 4))
    d, p = _lines(lines)
    rec, codes = _call(
        _native.screw_nearest_in_pose, "transforms", lead, errors,
        flat, d, p, _optional_positive(length, "length"),
        _optional_positive(max_slide, "max_slide"), _degrees(degrees), _workers(workers),
        _tol(tolerances),
    )
    return _pose_fit_result(rec, codes, lead)


# --- rates ------------------------------------------------------------------------------------


def _rate_axes(seq: Any, axes: Any, order: Any) -> tuple[Any, Any, bool]:
    """``(seq, axes, extrinsic)`` of a rate function: a convention (whose case names its order)
    or axes with an ``order`` (default intrinsic)."""
    if (seq is None) == (axes is None):
        raise ValueError("expected either a convention (seq) or axes")
    if axes is None:
        if order is not None:
            raise ValueError(
                "order: a convention names its order by its case ('ZXZ' intrinsic, 'zxz'"
                " extrinsic); give order= only with axes="
            )
        return _seq(seq, "(angles, rates, seq)"), None, False
    return None, _three_vectors(axes, "axes"), _extrinsic("intrinsic" if order is None else order)


def angular_velocity(
    angles: Any,
    rates: Any,
    seq: Any = None,
    *,
    axes: Any = None,
    order: Any = None,
    body: bool = False,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
) -> np.ndarray:
    """Angular velocity ``(..., 3)`` (space frame; body frame with ``body=True``) of angles and
    angle rates ``(..., 3)`` in a convention ``seq`` (or about ``axes``, with ``order``
    ``"intrinsic"``, the default, or ``"extrinsic"``). With ``degrees=True`` angles, rates and
    the angular velocity are in degrees (per unit time).

    >>> import numpy as np, dual_euler
    >>> np.round(dual_euler.angular_velocity([0, 0, 0], [1, 0, 0], "ZXZ"), 12)
    array([0., 0., 1.])
    """
    fa, fr, lead = _pair(angles, rates, "angles", "rates")
    conv, ax, extrinsic = _rate_axes(seq, axes, order)
    rec, _ = _call(
        _native.angular_velocity, "angles", lead, errors,
        fa, fr, conv, ax, extrinsic, bool(body), _degrees(degrees), _workers(workers),
    )
    return rec.reshape(lead + (3,))


def angle_rates(
    angles: Any,
    omega: Any,
    seq: Any = None,
    *,
    axes: Any = None,
    order: Any = None,
    body: bool = False,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
    tolerances: Any = None,
) -> RatesResult:
    """Angle rates for angular velocities ``omega`` ``(..., 3)`` at ``angles`` ``(..., 3)``
    (the inverse of :func:`angular_velocity`; see :class:`RatesResult` for singular frames).

    >>> import numpy as np, dual_euler
    >>> res = dual_euler.angle_rates([0.1, 0.5, 0.2], [0.0, 0.0, 1.0], "ZXZ")
    >>> res.status
    'regular'
    >>> np.round(dual_euler.angular_velocity([0.1, 0.5, 0.2], res.rates, "ZXZ"), 12) + 0.0
    array([0., 0., 1.])
    >>> dual_euler.angle_rates([0.1, 0.0, 0.2], [0.0, 0.0, 1.0], "ZXZ").status  # gimbal lock
    'singular'
    """
    fa, fw, lead = _pair(angles, omega, "angles", "omega")
    conv, ax, extrinsic = _rate_axes(seq, axes, order)
    rec, codes = _call(
        _native.angle_rates, "angles", lead, errors,
        fa, fw, conv, ax, extrinsic, bool(body), _degrees(degrees), _workers(workers), _tol(tolerances)
    )
    return RatesResult(
        _field(rec, _RATE, "rates").reshape(lead + (3,)),
        _status(codes, lead, _RATE_ARRAY, _workers(workers)),
        _scalar(_field(rec, _RATE, "residual"), lead),
        _field(rec, _RATE, "free").reshape(lead + (3,)),
    )


def _joint_rates_result(rec: np.ndarray, codes: np.ndarray, lead: tuple[int, ...]) -> JointRatesResult:
    def f(name: str) -> np.ndarray:
        return _field(rec, _JOINT_RATE, name)

    return JointRatesResult(
        f("angle_rates").reshape(lead + (3,)),
        f("slide_rates").reshape(lead + (3,)),
        _status(codes, lead, _RATE_ARRAY),
        _scalar(f("residual"), lead),
        f("free_angle_rates").reshape(lead + (3,)),
        f("free_slide_rates").reshape(lead + (3,)),
    )


def _twist(rec: np.ndarray, lead: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    return (
        _field(rec, _TWIST, "omega").reshape(lead + (3,)),
        _field(rec, _TWIST, "velocity").reshape(lead + (3,)),
    )


def screw_twist(
    angles: Any,
    slides: Any,
    angle_rates: Any,
    slide_rates: Any,
    lines: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
) -> tuple[np.ndarray, np.ndarray]:
    """The twist ``(omega, v)`` ``(..., 3)`` each (space frame; ``v`` is the velocity of the
    body point at the origin) of screws about three lines and their rates.

    >>> import numpy as np, dual_euler
    >>> lines = [([0, 0, 1], [1, 0, 0]), ([1, 0, 0], [0, 0, 0]), ([0, 1, 0], [0, 0, 0])]
    >>> w, v = dual_euler.screw_twist([0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 0, 0], lines)
    >>> w, v + 0.0
    (array([0., 0., 1.]), array([ 0., -1.,  0.]))
    """
    fa, fs, lead = _pair(angles, slides, "angles", "slides")
    fra, frs, lead_r = _pair(angle_rates, slide_rates, "angle_rates", "slide_rates")
    if lead_r != lead:
        raise ValueError(f"joint values and rates differ in shape: {lead} and {lead_r}")
    fa, fs, fra, frs = _unify(fa, fs, fra, frs)
    d, p = _lines(lines)
    rec, _ = _call(
        _native.screw_twist, "angles", lead, errors,
        fa, fs, fra, frs, d, p, _degrees(degrees), _workers(workers),
    )
    return _twist(rec, lead)


def screw_joint_rates(
    angles: Any,
    slides: Any,
    omega: Any,
    velocity: Any,
    lines: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
    tolerances: Any = None,
) -> JointRatesResult:
    """Angle and slide rates of screws about three lines for twists ``(omega, velocity)``
    (the inverse of :func:`screw_twist`).

    >>> import numpy as np, dual_euler
    >>> lines = [([0, 0, 1], [1, 0, 0]), ([1, 0, 0], [0, 0, 0]), ([0, 1, 0], [0, 0, 0])]
    >>> res = dual_euler.screw_joint_rates([0, 0, 0], [0, 0, 0], [0, 0, 1], [0, -1, 0], lines)
    >>> res.status, np.round(res.angle_rates, 12) + 0.0, np.round(res.slide_rates, 12) + 0.0
    ('regular', array([1., 0., 0.]), array([0., 0., 0.]))
    """
    fa, fs, lead = _pair(angles, slides, "angles", "slides")
    fw, fv, lead_t = _pair(omega, velocity, "omega", "velocity")
    if lead_t != lead:
        raise ValueError(f"joint values and twists differ in shape: {lead} and {lead_t}")
    fa, fs, fw, fv = _unify(fa, fs, fw, fv)
    d, p = _lines(lines)
    rec, codes = _call(
        _native.screw_joint_rates, "angles", lead, errors,
        fa, fs, fw, fv, d, p, _degrees(degrees), _workers(workers), _tol(tolerances)
    )
    return _joint_rates_result(rec, codes, lead)


# --- trajectories -----------------------------------------------------------------------------


def follow_euler(
    rotations: Any,
    seq: str,
    start: Any = None,
    *,
    degrees: bool = False,
    scalar_first: bool = False,
    quaternions: Any = None,
    errors: str = "nan",
    tolerances: Any = None,
    seed: Any = None,
) -> FollowResult:
    """Euler angles along trajectories ``(..., T, 3, 3)`` (or ``(..., T, 4)``, a ``Rotation``
    of ``T`` frames): each frame's set nearest the previous frame's, unwrapped (no ``2 pi``
    jumps), through gimbal locks (the family member nearest the previous frame). ``start`` is
    the angles before the first frame (default: the first frame's set in SciPy's ranges). An
    invalid frame is NaN; the next one follows the last valid frame.

    >>> import numpy as np, dual_euler
    >>> t = np.linspace(0, 4, 5)
    >>> r = dual_euler.from_euler_angles("ZXZ", np.stack([t, 0.5 + 0 * t, 0 * t], axis=1))
    >>> np.round(dual_euler.follow_euler(r, "ZXZ").angles[:, 0], 9)  # past pi, unwrapped
    array([0., 1., 2., 3., 4.])
    """
    flat, lead, sf = _rotations(rotations, "rotations", scalar_first, quaternions)
    length = _trajectory(lead, "rotations")
    rec, codes, carry = _call(
        _native.follow_euler_frames, "rotations", lead, errors,
        flat, sf, _seq(seq, "follow_euler(rotations, seq, start)"), length, _start(start, 3),
        _degrees(degrees), _tol(tolerances), _seed(seed, lead, 3),
    )
    return FollowResult(rec.reshape(lead + (3,)), _status(codes, lead), _carry(carry, lead))


def follow_davenport(
    rotations: Any,
    axes: Any,
    order: str = "intrinsic",
    start: Any = None,
    *,
    degrees: bool = False,
    scalar_first: bool = False,
    quaternions: Any = None,
    errors: str = "nan",
    tolerances: Any = None,
    seed: Any = None,
) -> FollowResult:
    """Davenport angles along trajectories, as :func:`follow_euler` (an unreachable frame
    gives its nearest set); ``order`` as in :func:`davenport_angles`.

    >>> import numpy as np, dual_euler
    >>> axes = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    >>> t = np.linspace(0, 4, 5)
    >>> r = dual_euler.from_davenport_angles(axes, "i", np.stack([t, 0.5 + 0 * t, 0.1 + 0 * t], axis=1))
    >>> np.round(dual_euler.follow_davenport(r, axes, start=[0, 0.5, 0.1]).angles[:, 0], 9)
    array([0., 1., 2., 3., 4.])
    """
    extrinsic = _extrinsic(order)
    flat, lead, sf = _rotations(rotations, "rotations", scalar_first, quaternions)
    length = _trajectory(lead, "rotations")
    rec, codes, carry = _call(
        _native.follow_davenport_frames, "rotations", lead, errors,
        flat, sf, _three_vectors(axes, "axes"), extrinsic, length, _start(start, 3),
        _degrees(degrees), _tol(tolerances), _seed(seed, lead, 3),
    )
    return FollowResult(rec.reshape(lead + (3,)), _status(codes, lead), _carry(carry, lead))


def _joint_start(start: Any) -> Any:
    if start is None:
        return None
    try:
        angles, slides = start
    except (TypeError, ValueError):
        raise ValueError("start: expected (angles, slides)") from None
    joints = np.concatenate([_float_array(angles, "start"), _float_array(slides, "start")])
    return _start(joints, _width(_FOLLOW_SCREW))


def follow_screws(
    transforms: Any,
    lines: Any,
    start: Any = None,
    *,
    degrees: bool = False,
    errors: str = "nan",
    tolerances: Any = None,
    seed: Any = None,
) -> FollowScrewResult:
    """Screws about three lines along trajectories ``(..., T, 4, 4)``: angles nearest the
    previous frame's, unwrapped; undetermined slides (double root, lock) nearest the previous
    frame's. ``start`` is ``(angles, slides)`` before the first frame.

    >>> import numpy as np, dual_euler
    >>> lines = [([0, 0, 1], [0, 0, 0]), ([1, 0, 1], [0.5, 0, 0]), ([0, 1, 0], [0, 0, 1])]
    >>> t = np.linspace(0, 1, 11)[:, None]
    >>> a, s = np.hstack([3 * t, 1 - t, 2.9 + t]), np.hstack([t, 0.5 + 0 * t, -t])
    >>> res = dual_euler.follow_screws(dual_euler.from_screw_angles(a, s, lines), lines, (a[0], s[0]))
    >>> bool(np.allclose(res.angles, a) and np.allclose(res.slides, s))
    True
    """
    x = _data(transforms, "transforms")
    flat, lead = _items(x, "transforms", (4, 4))
    length = _trajectory(lead, "transforms")
    d, p = _lines(lines)
    rec, codes, carry = _call(
        _native.follow_screw_frames, "transforms", lead, errors,
        flat, d, p, length, _joint_start(start), _degrees(degrees), _tol(tolerances),
        _seed(seed, lead, _width(_FOLLOW_SCREW)),
    )
    return FollowScrewResult(
        _field(rec, _FOLLOW_SCREW, "angles").reshape(lead + (3,)),
        _field(rec, _FOLLOW_SCREW, "slides").reshape(lead + (3,)),
        _status(codes, lead),
        np.ones(lead, dtype=bool) if lead else True,
        _carry(carry, lead),
    )


# --- the 3C robot -----------------------------------------------------------------------------

_DESCRIPTION_KEYS = {"degrees", "links", "base", "tool", "offsets", "limits"}


def _three_c_from_description(description: dict, tolerances: Any = None) -> "ThreeC":
    return ThreeC.from_description(description, tolerances=tolerances)


class ThreeC:
    """A 3C manipulator (three cylindrical joints) with the chain
    ``E = base @ prod_i [R_z(theta_i) T_z(d_i) R_x(alpha_i) T_x(a_i)] @ tool``, where
    ``theta_i = q_i + angle offset_i`` and ``d_i = s_i + slide offset_i`` for the joint values
    ``q_i``, ``s_i``.

    ``links`` is ``(3, 2)``: ``(alpha_i, a_i)`` per link; ``base`` and ``tool`` are optional
    ``(4, 4)`` rigid motions; ``offsets`` an optional ``(angles, slides)`` pair; ``limits`` an
    optional list of three joint limits, each ``None`` or a dict ``{"angle": (min, max),
    "slide": (min, max)}`` (either key may be missing or ``None``). With ``degrees=True`` the
    alphas, angle offsets and angle limits are in degrees and limit violations are reported in
    degrees, as in the robot files the CLI reads (:meth:`from_description`, :meth:`from_file`).
    A robot pickles through its description.

    >>> import numpy as np, dual_euler
    >>> tool = np.eye(4); tool[2, 3] = 50
    >>> robot = dual_euler.ThreeC([[-30, 35], [70, 0], [0, 30]], tool=tool, degrees=True)
    >>> e = np.array([[0, 0, -1, -115], [0, 1, 0, 25], [1, 0, 0, 85], [0, 0, 0, 1.0]])
    >>> ik = robot.inverse(e, degrees=True)
    >>> ik.status
    'regular'
    >>> np.round(ik.angles, 2)
    array([[ 136.84,  129.08,  112.84],
           [  43.16, -129.08,   67.16]])
    >>> np.round(ik.slides, 2)
    array([[57.51, -2.9 , 40.46],
           [52.49,  2.9 , 89.54]])
    >>> bool(np.allclose(robot.forward(ik.angles, ik.slides, degrees=True), e, atol=1e-12))
    True
    """

    def __init__(
        self,
        links: Any,
        base: Any = None,
        tool: Any = None,
        offsets: Any = None,
        limits: Any = None,
        *,
        degrees: bool = False,
        tolerances: Any = None,
    ) -> None:
        lk = _float_array(links, "links")
        if lk.shape != (3, 2):
            raise ValueError(f"links: expected shape (3, 2) of (alpha, a), got {lk.shape}")
        b = None if base is None else _float_array(base, "base")
        t = None if tool is None else _float_array(tool, "tool")
        for name, m in (("base", b), ("tool", t)):
            if m is not None and m.shape != (4, 4):
                raise ValueError(f"{name}: expected shape (4, 4), got {m.shape}")
        off = None
        if offsets is not None:
            if isinstance(offsets, dict):
                offsets = (offsets.get("angles", [0, 0, 0]), offsets.get("slides", [0, 0, 0]))
            off = _float_array(offsets, "offsets")
            if off.shape != (2, 3):
                raise ValueError(f"offsets: expected (angles, slides), shape (2, 3), got {off.shape}")
        lim = None
        if limits is not None:
            if len(limits) != 3:
                raise ValueError(f"limits: expected one limit per joint (3), got {len(limits)}")
            lim = np.full((3, _width(_LIMIT)), np.nan)
            for i, l in enumerate(limits):
                l = {} if l is None else l
                unknown = set(l) - set(_LIMIT)
                if unknown:
                    raise ValueError(f"limits[{i}]: unknown keys {sorted(unknown)}")
                for key, (start, stop) in _LIMIT.items():
                    if l.get(key) is not None:
                        r = _float_array(l[key], f"limits[{i}].{key}")
                        if r.shape != (stop - start,):
                            raise ValueError(f"limits[{i}].{key}: expected (min, max)")
                        lim[i, start:stop] = r
        self._parts = (lk, b, t, off, lim, _degrees(degrees))
        self._tolerances = tolerances
        self._native = _native.NativeThreeC(lk, b, t, off, lim, _degrees(degrees), _tol(tolerances))

    # -- descriptions and pickling

    def description(self) -> dict:
        """The robot's description, in the form of the robot files the CLI reads (JSON-ready).

        >>> import dual_euler
        >>> dual_euler.ThreeC([[-30, 35], [70, 0], [0, 30]], degrees=True).description()
        {'degrees': True, 'links': [{'alpha': -30.0, 'a': 35.0}, {'alpha': 70.0, 'a': 0.0}, {'alpha': 0.0, 'a': 30.0}]}
        """
        lk, b, t, off, lim, degrees = self._parts
        d: dict = {"degrees": degrees, "links": [{"alpha": float(x), "a": float(y)} for x, y in lk]}
        if b is not None:
            d["base"] = b.tolist()
        if t is not None:
            d["tool"] = t.tolist()
        if off is not None:
            d["offsets"] = {"angles": off[0].tolist(), "slides": off[1].tolist()}
        if lim is not None:
            d["limits"] = [
                {
                    k: row[start:stop].tolist()
                    for k, (start, stop) in _LIMIT.items()
                    if not np.all(np.isnan(row[start:stop]))
                }
                for row in lim
            ]
        return d

    @classmethod
    def from_description(cls, description: dict, *, tolerances: Any = None) -> "ThreeC":
        """A robot from a description (a dict of the robot-file form: ``links`` as
        ``{"alpha", "a"}`` dicts, optional ``degrees``, ``base``, ``tool``, ``offsets``,
        ``limits``); unknown keys are refused, as the CLI refuses them.

        >>> import dual_euler
        >>> robot = dual_euler.ThreeC.from_description(
        ...     {"degrees": True, "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}]})
        >>> robot.forward([0, 0, 0], [0, 0, 0])[:3, 3]
        array([65.,  0.,  0.])
        """
        unknown = set(description) - _DESCRIPTION_KEYS
        if unknown:
            raise ValueError(f"robot description: unknown keys {sorted(unknown)}")
        try:
            links = [(l["alpha"], l["a"]) for l in description["links"]]
        except (KeyError, TypeError):
            raise ValueError("robot description: links must be three {alpha, a} tables") from None
        return cls(
            links,
            base=description.get("base"),
            tool=description.get("tool"),
            offsets=description.get("offsets"),
            limits=description.get("limits"),
            degrees=bool(description.get("degrees", False)),
            tolerances=tolerances,
        )

    @classmethod
    def from_file(cls, path: Any, *, tolerances: Any = None) -> "ThreeC":
        """A robot from a TOML (Python 3.11 or later) or JSON robot file, as the CLI reads.

        >>> import json, os, tempfile, dual_euler
        >>> path = os.path.join(tempfile.mkdtemp(), "robot.json")
        >>> with open(path, "w") as f:
        ...     json.dump({"links": [{"alpha": 0.5, "a": 1}, {"alpha": 0.2, "a": 2}, {"alpha": 0, "a": 0}]}, f)
        >>> dual_euler.ThreeC.from_file(path).forward([0, 0, 0], [0, 0, 0])[:3, 3]
        array([3., 0., 0.])
        """
        path = os.fspath(path)
        if str(path).endswith(".json"):
            with open(path, encoding="utf-8") as f:
                return cls.from_description(json.load(f), tolerances=tolerances)
        import tomllib  # Python 3.11+

        with open(path, "rb") as f:
            return cls.from_description(tomllib.load(f), tolerances=tolerances)

    @property
    def tolerances(self) -> Any:
        """The :class:`Tolerances` the robot was made with (``None``: the defaults)."""
        return self._tolerances

    def __reduce__(self) -> tuple:
        return (_three_c_from_description, (self.description(), self._tolerances))

    def __repr__(self) -> str:
        return f"ThreeC.from_description({self.description()!r})"

    # -- kinematics

    def forward(
        self,
        angles: Any,
        slides: Any,
        *,
        degrees: bool = False,
        workers: int = 1,
        errors: str = "nan",
    ) -> np.ndarray:
        """Poses ``(..., 4, 4)`` for joint angles and slides ``(..., 3)`` each.

        >>> import numpy as np, dual_euler
        >>> robot = dual_euler.ThreeC([[-30, 35], [70, 0], [0, 30]], degrees=True)
        >>> np.round(robot.forward([0, 0, 0], [0, 0, 0]), 12) @ [0, 0, 0, 1]  # a_1 + a_2 + a_3
        array([65.,  0.,  0.,  1.])
        >>> np.round(robot.forward([90, 0, 0], [0, 0, 0], degrees=True)[:3, 3], 12) + 0.0
        array([ 0., 65.,  0.])
        """
        fa, fs, lead = _pair(angles, slides, "angles", "slides")
        rec, _ = _call(
            self._native.forward, "angles", lead, errors, fa, fs, _degrees(degrees), _workers(workers)
        )
        return rec.reshape(lead + (4, 4))

    def inverse(
        self, poses: Any, *, degrees: bool = False, workers: int = 1, errors: str = "nan"
    ) -> InverseResult:
        """Every inverse-kinematics solution of poses ``(..., 4, 4)``: joint angles
        ``theta_i`` (in the joint ranges) and slides ``d_i``, ``(..., 2, 3)`` each, with the
        joint limits' verdict per solution (see :class:`InverseResult`); the status is
        ``"outside_limits"`` where the pose has exact solutions and the limits drop every one
        (the library's ``Inverse::kind``, as the CLI reports it).

        >>> import numpy as np, dual_euler
        >>> robot = dual_euler.ThreeC([[-30, 35], [70, 0], [0, 30]], degrees=True,
        ...                           limits=[{"angle": (0, 90)}, None, None])
        >>> ik = robot.inverse(robot.forward([45, 100, 10], [1, 2, 3], degrees=True), degrees=True)
        >>> ik.accepted
        array([ True, False])
        >>> ik.reasons[1]  # doctest: +ELLIPSIS
        'theta1 = -97.70... deg is outside [0, 90] deg'
        """
        x = _data(poses, "poses")
        flat, lead = _items(x, "poses", (4, 4))
        raise_ = _errors(errors)
        (rec, codes, failure), dropped = self._native.inverse(flat, _degrees(degrees), _workers(workers))
        if raise_ and failure is not None:
            _raise_first(failure, "poses", lead)
        reasons = np.full((len(codes), 2), None, dtype=object)
        for index, slot, message in dropped:
            reasons[index, slot] = message
        return InverseResult(
            *_screw_result(rec, codes, lead, _workers(workers), _INVERSE),
            (_field(rec, _INVERSE, "accepted") == 1.0).reshape(lead + (2,)),
            reasons.reshape(lead + (2,)),
        )

    def nearest_in_pose(
        self,
        poses: Any,
        *,
        length: Any = None,
        max_slide: Any = None,
        degrees: bool = False,
        workers: int = 1,
        errors: str = "nan",
    ) -> PoseFitResult:
        """The joint values whose pose is nearest each of ``poses`` ``(..., 4, 4)`` in the pose
        metric (the library's ``ThreeC::nearest_in_pose``; joint limits are not applied), as
        :func:`nearest_in_pose`. For the robot with links ``(0.1, 1), (0.2, 1), (0.3, 1)`` the
        identity pose is unreachable: orientation first it is off by 1.0 in the translation,
        in the pose metric by less than 1e-6.

        >>> import numpy as np, dual_euler
        >>> robot = dual_euler.ThreeC([[0.1, 1], [0.2, 1], [0.3, 1]])
        >>> fit = robot.nearest_in_pose(np.eye(4))
        >>> fit.status, fit.exact, fit.at_slide_bound
        ('unreachable', False, True)
        >>> bool(fit.distance < 1e-6 < 0.2 < fit.orientation_first_distance), float(fit.length)
        (True, 4.0)
        >>> bool(np.abs(robot.forward(fit.angles, fit.slides) - np.eye(4)).max() < 1e-6)
        True
        """
        x = _data(poses, "poses")
        flat, lead = _items(x, "poses", (4, 4))
        rec, codes = _call(
            self._native.nearest_in_pose, "poses", lead, errors,
            flat, _optional_positive(length, "length"),
            _optional_positive(max_slide, "max_slide"), _degrees(degrees), _workers(workers),
        )
        return _pose_fit_result(rec, codes, lead)

    def twist(
        self,
        angles: Any,
        slides: Any,
        angle_rates: Any,
        slide_rates: Any,
        *,
        degrees: bool = False,
        workers: int = 1,
        errors: str = "nan",
    ) -> tuple[np.ndarray, np.ndarray]:
        """The end effector's twist ``(omega, v)`` for joint values and joint rates.

        >>> import numpy as np, dual_euler
        >>> robot = dual_euler.ThreeC([[-30, 35], [70, 0], [0, 30]], degrees=True)
        >>> w, v = robot.twist([0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 0, 0])
        >>> w, v + 0.0  # turning about the base axis: the origin's body point stays put
        (array([0., 0., 1.]), array([0., 0., 0.]))
        """
        fa, fs, lead = _pair(angles, slides, "angles", "slides")
        fra, frs, lead_r = _pair(angle_rates, slide_rates, "angle_rates", "slide_rates")
        if lead_r != lead:
            raise ValueError(f"joint values and rates differ in shape: {lead} and {lead_r}")
        fa, fs, fra, frs = _unify(fa, fs, fra, frs)
        rec, _ = _call(
            self._native.twist, "angles", lead, errors,
            fa, fs, fra, frs, _degrees(degrees), _workers(workers),
        )
        return _twist(rec, lead)

    def joint_rates(
        self,
        angles: Any,
        slides: Any,
        omega: Any,
        velocity: Any,
        *,
        degrees: bool = False,
        workers: int = 1,
        errors: str = "nan",
    ) -> JointRatesResult:
        """Joint rates for end-effector twists (the inverse of :meth:`twist`).

        >>> import numpy as np, dual_euler
        >>> robot = dual_euler.ThreeC([[0.7, 3.0], [-1.2, 1.0], [2.0, -2.0]])
        >>> w, v = robot.twist([0.1, 0.2, 0.3], [1, 2, 3], [0.5, -0.5, 1.0], [1, 0, 2])
        >>> res = robot.joint_rates([0.1, 0.2, 0.3], [1, 2, 3], w, v)
        >>> res.status, np.round(res.angle_rates, 9) + 0.0, np.round(res.slide_rates, 9) + 0.0
        ('regular', array([ 0.5, -0.5,  1. ]), array([1., 0., 2.]))
        """
        fa, fs, lead = _pair(angles, slides, "angles", "slides")
        fw, fv, lead_t = _pair(omega, velocity, "omega", "velocity")
        if lead_t != lead:
            raise ValueError(f"joint values and twists differ in shape: {lead} and {lead_t}")
        fa, fs, fw, fv = _unify(fa, fs, fw, fv)
        rec, codes = _call(
            self._native.joint_rates, "angles", lead, errors,
            fa, fs, fw, fv, _degrees(degrees), _workers(workers),
        )
        return _joint_rates_result(rec, codes, lead)

    def follow(
        self,
        poses: Any,
        start: Any = None,
        *,
        degrees: bool = False,
        errors: str = "nan",
        seed: Any = None,
    ) -> FollowScrewResult:
        """Joint values along trajectories of poses ``(..., T, 4, 4)``: the solution nearest
        the previous frame's within the joint limits, unwrapped (``found`` is False, and the
        joint values NaN, where no solution is within the limits; the status is the frame's
        as :meth:`inverse` gives it). ``start`` is ``(angles,
        slides)`` before the first frame (default: the first pose's first accepted solution;
        for an unreachable first pose, its nearest solution when it is within the limits).

        >>> import numpy as np, dual_euler
        >>> robot = dual_euler.ThreeC([[0.7, 3.0], [-1.2, 1.0], [2.0, -2.0]])
        >>> t = np.linspace(0, 0.9, 10)[:, None]
        >>> a, s = np.hstack([4 * t, 1 - t, 2.9 + t]), np.hstack([t, 0.5 + 0 * t, -t])
        >>> res = robot.follow(robot.forward(a, s), start=(a[0], s[0]))
        >>> bool(np.allclose(res.angles, a) and np.allclose(res.slides, s)), bool(res.found.all())
        (True, True)
        """
        x = _data(poses, "poses")
        flat, lead = _items(x, "poses", (4, 4))
        length = _trajectory(lead, "poses")
        rec, codes, carry = _call(
            self._native.follow, "poses", lead, errors,
            flat, length, _joint_start(start), _degrees(degrees),
            _seed(seed, lead, _width(_FOLLOW_ROBOT)),
        )
        return FollowScrewResult(
            _field(rec, _FOLLOW_ROBOT, "angles").reshape(lead + (3,)),
            _field(rec, _FOLLOW_ROBOT, "slides").reshape(lead + (3,)),
            _status(codes, lead),
            (_field(rec, _FOLLOW_ROBOT, "found") == 1.0).reshape(lead),
            _carry(carry, lead),
        )
