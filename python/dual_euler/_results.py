"""The result types and the mapping of native records and status codes to them."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from . import _native
from ._records import _FIT, _JOINT_RATE, _SCREW, _TWIST, _field


#: The library's kinds of answer (``Kind::name``), in the order of its kind codes.
KINDS: tuple[str, ...] = tuple(k for k in _native.KIND_NAMES if k != "invalid")

#: Every status a decomposition reports: the kinds, then ``"invalid"`` (an item that could not
#: be answered: non-finite, not a rotation or not a rigid motion).
STATUSES: tuple[str, ...] = tuple(_native.KIND_NAMES)
_STATUS_ARRAY = np.array(STATUSES)
_RATE_ARRAY = np.array(_native.RATE_NAMES)
_COMBINATIONS = np.array(["", "sum", "difference"])
_GIMBAL_LOCK = STATUSES.index("gimbal_lock")

# From this many items on, the status strings are built natively (in `workers` threads);
# below, by numpy.
_NATIVE_NAMES = 1 << 16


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


#: The fields a result gains when its call asks for its uncertainty (``covariance=`` or
#: ``jacobian=True``): each solution slot's Jacobian ``(..., 2, k, m)``, ``J S J^T``
#: ``(..., 2, k, k)``, the conditioning ``(..., 2)`` and whether first order is adequate.
_UNCERTAINTY_FIELDS = ("jacobian", "covariance", "conditioning", "adequate")


def _with_uncertainty_type(base: type) -> type:
    """``base`` with the uncertainty fields after its own: returned only when asked, so that
    unpacking a result of the usual call keeps its length."""
    name = base.__name__ + "WithUncertainty"
    cls = NamedTuple(name, [(f, Any) for f in base._fields + _UNCERTAINTY_FIELDS])
    cls.__module__ = __name__
    cls.__doc__ = (
        f"A :class:`{base.__name__}` with its uncertainty: ``jacobian``, ``covariance``, "
        "``conditioning`` and ``adequate`` (see ``ProblemResult``)."
    )
    return cls


EulerResultWithUncertainty = _with_uncertainty_type(EulerResult)
DavenportResultWithUncertainty = _with_uncertainty_type(DavenportResult)
DualZxzResultWithUncertainty = _with_uncertainty_type(DualZxzResult)
ScrewResultWithUncertainty = _with_uncertainty_type(ScrewResult)
InverseResultWithUncertainty = _with_uncertainty_type(InverseResult)
_WITH_UNCERTAINTY = {
    EulerResult: EulerResultWithUncertainty,
    DavenportResult: DavenportResultWithUncertainty,
    DualZxzResult: DualZxzResultWithUncertainty,
    ScrewResult: ScrewResultWithUncertainty,
    InverseResult: InverseResultWithUncertainty,
}
