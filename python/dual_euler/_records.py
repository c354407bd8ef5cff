"""The native records' layouts (field name -> columns, exported by the native module
once per record, next to the code that writes them) and reading a record by name."""

from __future__ import annotations

import numpy as np

from . import _native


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
_PROBLEM = _native.PROBLEM_RECORD  # the library's one record of every registry problem
_PROBLEM_FOLLOW = _native.PROBLEM_FOLLOW_RECORD
_JACOBIAN = _native.JACOBIAN_RECORD  # per item: both slots' Jacobian, covariance, conditioning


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
