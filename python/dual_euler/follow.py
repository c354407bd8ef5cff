"""Trajectories: Euler, Davenport and screw angles followed frame to frame."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _native
from ._records import _FOLLOW_SCREW, _field, _width
from ._results import FollowResult, FollowScrewResult, _status
from ._args import (
    _call,
    _carry,
    _data,
    _degrees,
    _extrinsic,
    _items,
    _joint_start,
    _lines,
    _rotations,
    _seed,
    _seq,
    _start,
    _three_vectors,
    _tol,
    _trajectory,
)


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
