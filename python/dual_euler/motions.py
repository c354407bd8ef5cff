"""Rigid motions: dual ZXZ angles and screws about three lines, both ways, and the nearest
screws in the pose metric."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _native
from ._records import _DUAL_ZXZ, _field
from ._results import (
    DualZxzResult,
    PoseFitResult,
    ScrewResult,
    _combination,
    _flag,
    _pose_fit_result,
    _scalar,
    _screw_result,
    _status,
)
from ._problems import _uncertainty
from ._args import (
    _call,
    _data,
    _degrees,
    _items,
    _lines,
    _optional_positive,
    _pair,
    _tol,
    _workers,
)


def dual_zxz_angles(
    transforms: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
    tolerances: Any = None,
    covariance: Any = None,
    perturbation: str = "right",
    jacobian: bool = False,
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

    result = DualZxzResult(
        f("angles").reshape(lead + (2, 3)),
        f("slides").reshape(lead + (2, 3)),
        _status(codes, lead, workers=_workers(workers)),
        _combination(f("lock_combination"), codes, lead),
        _scalar(f("lock_angle"), lead),
        _scalar(f("lock_slide"), lead),
        _flag(f("coaxial"), lead),
    )
    return _uncertainty(
        result, {"problem": "dual_zxz"}, transforms, flat, False, lead, covariance, perturbation,
        jacobian, _workers(workers), tolerances, degrees,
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


def screw_angles(
    transforms: Any,
    lines: Any,
    *,
    degrees: bool = False,
    workers: int = 1,
    errors: str = "nan",
    tolerances: Any = None,
    covariance: Any = None,
    perturbation: str = "right",
    jacobian: bool = False,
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
    result = ScrewResult(*_screw_result(rec, codes, lead, _workers(workers)))
    description = {"problem": "screw", "lines": [
        {"direction": d[i].tolist(), "point": p[i].tolist()} for i in range(3)]}
    return _uncertainty(
        result, description, transforms, flat, False, lead, covariance, perturbation, jacobian,
        _workers(workers), tolerances, degrees,
    )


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
