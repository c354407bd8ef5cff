"""Rates both ways: angular velocity and angle rates, twists and joint rates of screws."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _native
from ._records import _RATE, _field
from ._results import (
    JointRatesResult,
    RatesResult,
    _RATE_ARRAY,
    _joint_rates_result,
    _scalar,
    _status,
    _twist,
)
from ._args import (
    _call,
    _degrees,
    _extrinsic,
    _lines,
    _pair,
    _seq,
    _three_vectors,
    _tol,
    _unify,
    _workers,
)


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
