"""Euler angles (SciPy's 24 conventions) and Davenport angles about any axes, both ways."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _native
from ._records import _ANGLE, _field, _span, _width
from ._results import (
    DavenportResult,
    EulerResult,
    _combination,
    _lock_combination,
    _scalar,
    _status,
)
from ._problems import _uncertainty
from ._args import (
    _as_rotation,
    _call,
    _data,
    _degrees,
    _errors,
    _extrinsic,
    _items,
    _rotations,
    _seq,
    _three_vectors,
    _tol,
    _workers,
)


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
    covariance: Any = None,
    perturbation: str = "right",
    jacobian: bool = False,
) -> EulerResult:
    """Euler angles with the kind of each answer: both sets, the status (``"regular"``,
    ``"gimbal_lock"``, ``"invalid"``), the residual, the lock's combination and value (see
    :class:`EulerResult`). Arguments as in :func:`euler_angles`. With ``covariance`` (the
    rotations' ``(..., 3, 3)`` in the tangent space, or ``(..., 4, 4)`` of quaternion inputs'
    entries; radians; ``perturbation="right"``: ``R Exp(d)``, or ``"left"``) the result also has
    each set's ``jacobian``, ``covariance`` (``J S J^T``, in degrees with ``degrees=True``),
    ``conditioning`` and ``adequate`` (``jacobian=True``: without a covariance); the yaw's
    standard deviation of ``"ZYX"`` is ``res.covariance[..., 0, 0, 0] ** 0.5``.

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
    result = EulerResult(
        _span(rec, _ANGLE, "primary", "alternate").reshape(lead + (2, 3)),
        _status(codes, lead, workers=n),
        _scalar(_field(rec, _ANGLE, "residual"), lead),
        _combination(_field(rec, _ANGLE, "lock_combination"), codes, lead),
        _scalar(_field(rec, _ANGLE, "lock_value"), lead),
    )
    return _uncertainty(
        result, {"problem": "euler", "convention": seq}, rotations, flat, sf, lead, covariance,
        perturbation, jacobian, n, tolerances, degrees,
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
    covariance: Any = None,
    perturbation: str = "right",
    jacobian: bool = False,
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
    result = DavenportResult(
        sets.reshape(lead + (2, 3)),
        _status(codes, lead, workers=n),
        _scalar(residual, lead),
        _lock_combination(lock_index, lock_code, codes.shape, lead),
        _scalar(value, lead),
    )
    description = {"problem": "davenport", "axes": ax.tolist(), "extrinsic": extrinsic}
    return _uncertainty(
        result, description, rotations, flat, sf, lead, covariance, perturbation, jacobian, n,
        tolerances, degrees,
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
