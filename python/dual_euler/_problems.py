"""The package's functions over the library's registry of problems, from one table.

Each entry of :data:`_TABLE` says a function's name, the registry problem it solves (or that
the description is an argument), its description arguments and how they make the description
(a dict, sent as JSON to the library's ``problem::Description``), what it decomposes and what it
returns; the functions are generated from the table, with their signature and docstring. A new
problem of the library's registry is already served by :func:`decompose` and :func:`follow`;
a function of its own is one entry here (and its stub in ``__init__.pyi``).

Every answer is the library's one record (``_native.PROBLEM_RECORD``, read by field name; the
fields it marks as angles, ``PROBLEM_ANGLE_FIELDS``, are converted with ``degrees=True``).
"""

from __future__ import annotations

import inspect
import json
from dataclasses import dataclass
from typing import Any, Callable, NamedTuple

import numpy as np

from . import _native
from ._args import (
    _call,
    _carry,
    _data,
    _degrees,
    _float_array,
    _items,
    _rotations,
    _seed,
    _start,
    _tol,
    _trajectory,
    _workers,
)
from ._records import _JACOBIAN, _PROBLEM, _PROBLEM_FOLLOW, _field, _width
from ._results import (
    _UNCERTAINTY_FIELDS,
    _WITH_UNCERTAINTY,
    FollowScrewResult,
    _flag,
    _scalar,
    _status,
)

#: The registry's problems, in the library's order (``problem::Description::NAMES``).
PROBLEMS: tuple[str, ...] = tuple(_native.PROBLEMS)
#: The record fields whose values are angles (``problem::RECORD``'s ``angle`` flag).
_ANGLE_FIELDS: tuple[str, ...] = tuple(_native.PROBLEM_ANGLE_FIELDS)
# The record's lock combination: +1 sum, -1 difference, 0 none.
_COMBINATION_NAMES = np.array(["", "sum", "difference"])


class ProblemResult(NamedTuple):
    """Any registry problem's answer per input, read from the library's one record by field
    name (``_native.PROBLEM_RECORD``).

    ``angles`` and ``slides`` ``(..., 2, 3)``: both solution slots (slides zero for a
    rotation); ``status`` the kind (``"invalid"`` for an item that failed its check: NaN);
    ``residual`` (0 when the answer has none); ``lock_combination`` (``"sum"``,
    ``"difference"`` or ``""``) and ``lock_value`` (NaN without a lock); ``free_slides``
    ``(..., 3)`` (NaN when none); ``other`` ``(..., 2, 3)``: a ``"single"`` answer's other root,
    its angles then its slides (NaN otherwise) and ``other_residual`` its residual;
    ``angle_free`` whether a screw lock's angles are free too; ``exact_count`` the exact
    solutions."""

    angles: np.ndarray
    slides: np.ndarray
    status: Any
    residual: Any
    lock_combination: Any
    lock_value: Any
    free_slides: np.ndarray
    other: np.ndarray
    other_residual: Any
    angle_free: Any
    exact_count: Any
    #: With ``covariance`` (or ``jacobian=True``): ``(..., 2, k, m)`` per solution slot, ``k``
    #: the variables (3 angles, then 3 slides for a rigid motion), ``m`` the input's tangent
    #: (3 for a rotation, 4 for a quaternion's entries in the input's order, 6 for a rigid
    #: motion's twist ``[omega, v]``); NaN for a slot the kind does not have. At a singular
    #: configuration the minimum-norm one (the Jacobian of what is determined).
    jacobian: Any = None
    #: ``J S J^T`` per slot, ``(..., 2, k, k)`` (with ``covariance``).
    covariance: Any = None
    #: The smallest singular value of the map from the angle rates to the tangent, ``(..., 2)``:
    #: 1 for orthogonal axes, about the distance to a singularity near one.
    conditioning: Any = None
    #: Whether first order is adequate, ``(..., 2)``: the input's rotational standard deviation
    #: at most ``0.1 * conditioning`` (with ``covariance``).
    adequate: Any = None


def _description_json(description: Any) -> str:
    """A description (a dict or its JSON text) as JSON; a :class:`ThreeC` where a robot goes
    is its description."""
    if isinstance(description, str):
        return description
    if not isinstance(description, dict):
        raise TypeError(
            f"description: expected a dict or a JSON string, got {type(description).__name__}"
        )
    d = dict(description)
    robot = d.get("robot")
    if robot is not None and hasattr(robot, "description") and callable(robot.description):
        d["robot"] = robot.description()
    try:
        return json.dumps(d, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise type(e)(f"description: {e}") from None


def _inputs(inputs: Any, kind: str, scalar_first: Any, quaternions: Any) -> tuple:
    """``(flat items, leading shape, scalar_first, argument name)`` of a problem's inputs."""
    if kind == "rotation":
        flat, lead, sf = _rotations(inputs, "rotations", scalar_first, quaternions)
        return flat, lead, sf, "rotations"
    flat, lead = _items(_data(inputs, "transforms"), "transforms", (4, 4))
    return flat, lead, False, "transforms"


def _in_degrees(rec: np.ndarray, layout: dict, fields: tuple[str, ...]) -> np.ndarray:
    """The record with the angle fields' columns in degrees."""
    rec = rec.copy()
    for name in fields:
        start, stop = layout[name]
        rec[:, start:stop] = np.degrees(rec[:, start:stop])
    return rec


def _combination(x: np.ndarray, lead: tuple[int, ...]) -> Any:
    names = _COMBINATION_NAMES[np.where(x > 0, 1, np.where(x < 0, 2, 0))]
    return str(names[0]) if lead == () else names.reshape(lead)


def _count(x: np.ndarray, lead: tuple[int, ...]) -> Any:
    n = x.astype(np.int64)
    return int(n[0]) if lead == () else n.reshape(lead)


def _problem_result(rec: np.ndarray, codes: np.ndarray, lead: tuple, workers: int) -> ProblemResult:
    def f(name: str) -> np.ndarray:
        return _field(rec, _PROBLEM, name)

    other = np.stack([f("other_angles"), f("other_slides")], axis=1)
    return ProblemResult(
        f("angles").reshape(lead + (2, 3)),
        f("slides").reshape(lead + (2, 3)),
        _status(codes, lead, workers=workers),
        _scalar(f("residual"), lead),
        _combination(f("lock_combination"), lead),
        _scalar(f("lock_value"), lead),
        f("free_slides").reshape(lead + (3,)),
        other.reshape(lead + (2, 3)),
        _scalar(f("other_residual"), lead),
        _flag(f("angle_free"), lead),
        _count(f("exact_count"), lead),
    )


def _run_decompose(text: str, a: dict, native: Any = None) -> ProblemResult:
    _, kind = _native.problem_input(text)
    flat, lead, sf, name = _inputs(a["inputs"], kind, a["scalar_first"], a["quaternions"])
    workers = _workers(a["workers"])
    tol = _tol(a["tolerances"])
    rec, codes = _call(native or _native.decompose, name, lead, a["errors"], text, flat, sf, workers, tol)
    degrees = _degrees(a["degrees"])
    if degrees:
        rec = _in_degrees(rec, _PROBLEM, _ANGLE_FIELDS)
    result = _problem_result(rec, codes, lead, workers)
    if a["covariance"] is None and not a["jacobian"]:
        return result
    return result._replace(**_jacobians(
        text, flat, sf, lead, kind, a["inputs"], a["covariance"], a["perturbation"], workers,
        tol, degrees,
    ))


_PERTURBATIONS = ("right", "left")


def _uncertainty(
    result: Any, description: dict, inputs: Any, flat: np.ndarray, sf: bool, lead: tuple,
    covariance: Any, perturbation: Any, jacobian: Any, workers: int, tolerances: Any,
    degrees: Any,
) -> Any:
    """``result`` with its uncertainty fields when ``covariance`` or ``jacobian`` asks (the
    specialized functions' results: their sets are the registry problem's, in its order)."""
    if covariance is None and not jacobian:
        return result
    text = _description_json(description)
    _, kind = _native.problem_input(text)
    fields = dict.fromkeys(_UNCERTAINTY_FIELDS)
    fields.update(_jacobians(
        text, flat, sf, lead, kind, inputs, covariance, perturbation, workers, _tol(tolerances),
        _degrees(degrees),
    ))
    return _WITH_UNCERTAINTY[type(result)](*result, **fields)


def _jacobians(
    text: str, flat: np.ndarray, sf: bool, lead: tuple, kind: str, inputs: Any, cov: Any,
    perturbation: Any, workers: int, tol: Any, degrees: bool,
) -> dict:
    """The uncertainty fields of a result (``jacobian``, ``conditioning``, and with ``cov``
    ``covariance`` and ``adequate``), from the registry's ``_native.jacobians`` for the problem
    ``text`` (a description's JSON): every result type that carries them reads them here."""
    if perturbation not in _PERTURBATIONS:
        raise ValueError(f'perturbation: expected "right" or "left", got {perturbation!r}')
    # A SciPy Rotation arrives as quaternions; its covariance is the tangent's (3, 3).
    entries = flat.shape[1] == 4 and not hasattr(inputs, "as_quat")
    m = {9: 3, 4: 4 if entries else 3, 16: 6}[flat.shape[1]]
    k = 3 if kind == "rotation" else 6
    if cov is not None:
        cov = _float_array(cov, "covariance")
        if cov.shape[-2:] != (m, m):
            raise ValueError(
                f"covariance: expected (..., {m}, {m}) for these inputs "
                f"({'quaternions' if m == 4 else 'rigid motions' if m == 6 else 'rotations'}), "
                f"got {cov.shape}"
            )
        try:
            cov = np.broadcast_to(cov, lead + (m, m)) if cov.ndim > 2 else cov
        except ValueError:
            raise ValueError(
                f"covariance: shape {cov.shape} does not broadcast against the inputs' {lead}"
            ) from None
        cov = np.ascontiguousarray(cov.reshape(-1, m * m), dtype=flat.dtype)
    rec, _, _ = _native.jacobians(text, flat, sf, entries, perturbation, cov, workers, tol)
    jac = _field(rec, _JACOBIAN, "jacobian").reshape((-1, 2, 6, 6))[:, :, :k, :m]
    out = _field(rec, _JACOBIAN, "covariance").reshape((-1, 2, 6, 6))[:, :, :k, :k]
    if degrees:
        # The angle rows (and columns of the covariance) in degrees.
        scale = np.ones(k)
        scale[:3] = 180.0 / np.pi
        jac = jac * scale[:, None]
        out = out * scale[:, None] * scale[None, :]
    fields = {
        "jacobian": jac.reshape(lead + (2, k, m)),
        "conditioning": _field(rec, _JACOBIAN, "conditioning").reshape(lead + (2,)),
    }
    if cov is not None:
        fields["covariance"] = out.reshape(lead + (2, k, k))
        adequate = _field(rec, _JACOBIAN, "adequate").reshape(lead + (2,))
        fields["adequate"] = np.where(np.isnan(adequate), False, adequate > 0.5)
    return fields


def _follow_start(start: Any, degrees: bool) -> Any:
    """``start``: angles ``(3,)``, or ``(angles, slides)``; in radians, ``(1, 6)``."""
    if start is None:
        return None
    if isinstance(start, tuple) and len(start) == 2:
        angles, slides = start
    else:
        angles, slides = start, np.zeros(3)
    a = _float_array(angles, "start").reshape(-1)
    s = _float_array(slides, "start").reshape(-1)
    if a.shape != (3,) or s.shape != (3,):
        raise ValueError("start: expected three angles, or (angles, slides) of three each")
    if degrees:
        a = np.radians(a)
    return _start(np.concatenate([a, s]), 6)


def _run_follow(text: str, a: dict, native: Any = None) -> FollowScrewResult:
    _, kind = _native.problem_input(text)
    flat, lead, sf, name = _inputs(a["inputs"], kind, a["scalar_first"], a["quaternions"])
    length = _trajectory(lead, name)
    degrees = _degrees(a["degrees"])
    rec, codes, carry = _call(
        native or _native.follow, name, lead, a["errors"], text, flat, sf, length,
        _follow_start(a["start"], degrees), _tol(a["tolerances"]),
        _seed(a["seed"], lead, _width(_PROBLEM_FOLLOW)),
    )
    angles = _field(rec, _PROBLEM_FOLLOW, "angles")
    return FollowScrewResult(
        (np.degrees(angles) if degrees else angles).reshape(lead + (3,)),
        _field(rec, _PROBLEM_FOLLOW, "slides").reshape(lead + (3,)),
        _status(codes, lead),
        _flag(_field(rec, _PROBLEM_FOLLOW, "found"), lead),
        _carry(carry, lead),
    )


#: What a table entry returns: its runner (description JSON, bound arguments, native function
#: -> result).
_RESULTS: dict[str, Callable[..., Any]] = {
    "record": _run_decompose,
    "follow": _run_follow,
}

_P = inspect.Parameter


def _positional(name: str, default: Any = _P.empty) -> inspect.Parameter:
    return _P(name, _P.POSITIONAL_OR_KEYWORD, default=default)


def _keyword(name: str, default: Any) -> inspect.Parameter:
    return _P(name, _P.KEYWORD_ONLY, default=default)


# SciPy's habits: the inputs, the description's arguments, degrees (below); the options
# keyword-only.
_OPTIONS = {
    "record": [
        _keyword("workers", 1), _keyword("errors", "nan"), _keyword("tolerances", None),
        _keyword("scalar_first", False), _keyword("quaternions", None),
        _keyword("covariance", None), _keyword("perturbation", "right"),
        _keyword("jacobian", False),
    ],
    "follow": [
        _keyword("errors", "nan"), _keyword("tolerances", None),
        _keyword("scalar_first", False), _keyword("quaternions", None), _keyword("seed", None),
    ],
}
# What comes between the description's arguments and degrees.
_AFTER_DESCRIPTION = {"record": [], "follow": [_positional("start", None)]}
# degrees: positional where SciPy has the function (a decomposition, as ``Rotation.as_euler``),
# keyword-only along trajectories (as follow_euler, follow_screws).
_DEGREES = {"record": [_positional("degrees", False)], "follow": [_keyword("degrees", False)]}


@dataclass(frozen=True)
class _Entry:
    """One function of the table."""

    #: The Python function's name.
    name: str
    #: The registry problem (``None``: any, the description is an argument).
    problem: str | None
    #: The description's arguments, after the inputs.
    arguments: tuple[str, ...]
    #: Those arguments -> the description dict (or its JSON text).
    describe: Callable[..., Any]
    #: What it decomposes: ``"rotation"``, ``"motion"`` or ``"described"`` (the description's).
    input: str
    #: Its result: ``"record"`` (:class:`ProblemResult`) or ``"follow"``
    #: (:class:`FollowScrewResult`).
    result: str
    #: Its docstring (with an example).
    doc: str
    #: The native function it calls (``_native.decompose`` or ``_native.follow``, the
    #: registry's generic ones, by default; a specialized one takes the same arguments).
    native: str | None = None
    #: The description's arguments that are angles: in degrees with ``degrees=True`` (SciPy's
    #: habit: ``degrees`` is the unit of every angle in and out), radians to the library.
    angles: tuple[str, ...] = ()


_TABLE: tuple[_Entry, ...] = (
    _Entry(
        name="decompose",
        problem=None,
        arguments=("description",),
        describe=lambda description: description,
        input="described",
        result="record",
        doc='''Decomposes rotations or rigid motions by any problem of the library's registry
        (``PROBLEMS``), given by its description: a dict or its JSON text, tagged by
        ``"problem"`` (``{"problem": "euler", "convention": "ZXZ"}``, ``{"problem":
        "davenport", "axes": [...], "extrinsic": False}``, ``{"problem": "dual_zxz"}``,
        ``{"problem": "screw", "lines": [{"direction": ..., "point": ...}] * 3}``,
        ``{"problem": "ik3c", "robot": <a robot file's contents, or a ThreeC>}``; unknown
        problems and fields are refused, by name). ``inputs`` are rotations (as
        :func:`euler_angles` takes them) or rigid motions ``(..., 4, 4)``, as the problem
        decomposes; the answer is a :class:`ProblemResult`, read from the library's one record.

        >>> import numpy as np, dual_euler
        >>> r = dual_euler.from_euler_angles("ZXZ", [0.1, 0.2, 0.3])
        >>> res = dual_euler.decompose(r, {"problem": "euler", "convention": "ZXZ"})
        >>> res.status, np.round(res.angles[0], 12)
        ('regular', array([0.1, 0.2, 0.3]))
        >>> dual_euler.decompose(r, '{"problem": "euler", "convention": "ZXZ", "seq": 1}')
        Traceback (most recent call last):
        ...
        ValueError: description: unknown field `seq`, expected `convention`
        ''',
    ),
    _Entry(
        name="follow",
        problem=None,
        arguments=("description",),
        describe=lambda description: description,
        input="described",
        result="follow",
        doc='''Follows trajectories ``(..., T, ...)`` of rotations or rigid motions by any
        problem of the registry (its description as in :func:`decompose`): each frame's
        solution nearest the previous frame's, unwrapped, through locks (the library's
        ``Solver::follow``). ``start`` is the angles, or ``(angles, slides)``, before the first
        frame (default: the first frame's first solution). An invalid frame is NaN and the next
        follows the last valid one; where no solution is admitted (a robot's limits) ``found``
        is False and the frame NaN. ``carry`` (radians) seeds a next chunk (``seed=``).

        >>> import numpy as np, dual_euler
        >>> t = np.linspace(0, 4, 5)
        >>> r = dual_euler.from_euler_angles("ZXZ", np.stack([t, 0.5 + 0 * t, 0 * t], axis=1))
        >>> res = dual_euler.follow(r, {"problem": "euler", "convention": "ZXZ"})
        >>> np.round(res.angles[:, 0], 9)  # past pi, unwrapped
        array([0., 1., 2., 3., 4.])
        ''',
    ),
    _Entry(
        name="kappa_angles",
        problem="kappa",
        arguments=("alpha",),
        describe=lambda alpha: {"alpha": alpha},
        input="rotation",
        result="record",
        angles=("alpha",),
        doc='''Kappa goniometer settings ``(omega, kappa, phi)`` of rotations:
        ``R = R_z(omega) R_k(kappa) R_z(phi)``, the kappa axis ``k = (0, sin alpha, cos alpha)``
        inclined by ``alpha`` to the omega axis (50 degrees on most instruments; in degrees with
        ``degrees=True``, as the answer). Both settings when the phi axis is tilted less than
        ``2 alpha`` (``"regular"``), one at ``2 alpha`` (``"double_root"``), the lock at
        ``kappa = 0`` (``"gimbal_lock"``: only ``omega + phi`` is determined), and beyond
        ``2 alpha`` the nearest setting (``"unreachable"``). Returns a :class:`ProblemResult`.

        >>> import numpy as np, dual_euler
        >>> from scipy.spatial.transform import Rotation
        >>> r = Rotation.from_rotvec([60, 0, 0], degrees=True)  # phi axis tilted 60 degrees
        >>> res = dual_euler.kappa_angles(r, 50, True)
        >>> res.status, np.round(res.angles[:, 1], 6)  # kappa = +-2 asin(sin 30 / sin 50)
        ('regular', array([ 81.491513, -81.491513]))
        >>> dual_euler.kappa_angles(Rotation.from_rotvec([120, 0, 0], degrees=True), 50, True).status
        'unreachable'
        ''',
    ),
)


def _make(entry: _Entry) -> Callable[..., Any]:
    params = (
        [_positional("inputs")]
        + [_positional(a) for a in entry.arguments]
        + _AFTER_DESCRIPTION[entry.result]
        + _DEGREES[entry.result]
        + _OPTIONS[entry.result]
    )
    signature = inspect.Signature(params)
    run = _RESULTS[entry.result]
    native = None if entry.native is None else getattr(_native, entry.native)

    def function(*args: Any, **kwargs: Any) -> Any:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        a = bound.arguments
        given = {k: a[k] for k in entry.arguments}
        if _degrees(a["degrees"]):
            given.update({k: np.radians(_float_array(given[k], k)).tolist() for k in entry.angles})
        description = entry.describe(**given)
        if entry.problem is not None and isinstance(description, dict):
            description = {"problem": entry.problem, **description}
        text = _description_json(description)
        if entry.input != "described":
            _, kind = _native.problem_input(text)
            if kind != entry.input:
                raise ValueError(f"internal: {entry.name} decomposes {kind}, not {entry.input}")
        return run(text, a, native)

    function.__name__ = function.__qualname__ = entry.name
    function.__doc__ = inspect.cleandoc(entry.doc)
    function.__signature__ = signature  # type: ignore[attr-defined]
    return function


#: Every function of the table, by name (``dual_euler`` exports them all).
_FUNCTIONS: dict[str, Callable[..., Any]] = {e.name: _make(e) for e in _TABLE}
# Each also a name of this module (pickles and the subject modules' re-exports find it).
globals().update(_FUNCTIONS)
