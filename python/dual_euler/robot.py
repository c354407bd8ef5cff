"""The 3C robot (:class:`ThreeC`)."""

from __future__ import annotations

import json
import os
from typing import Any

import numpy as np

from . import _native
from ._problems import _uncertainty
from ._records import _FOLLOW_ROBOT, _INVERSE, _field, _width
from ._results import (
    FollowScrewResult,
    InverseResult,
    JointRatesResult,
    PoseFitResult,
    _joint_rates_result,
    _pose_fit_result,
    _screw_result,
    _status,
    _twist,
)
from ._args import (
    _call,
    _carry,
    _data,
    _degrees,
    _errors,
    _float_array,
    _items,
    _joint_start,
    _optional_positive,
    _pair,
    _raise_first,
    _seed,
    _tol,
    _trajectory,
    _unify,
    _workers,
)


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
        d: dict = {"degrees": _degrees(degrees), "links": [{"alpha": x, "a": y} for x, y in lk.tolist()]}
        for name, m in (("base", base), ("tool", tool)):
            if m is not None:
                d[name] = _float_array(m, name).tolist()
        if offsets is not None:
            if not isinstance(offsets, dict):
                try:
                    angles, slides = offsets
                except (TypeError, ValueError):
                    raise ValueError("offsets: expected (angles, slides)") from None
                offsets = {"angles": angles, "slides": slides}
            d["offsets"] = {
                k: _float_array(offsets.get(k, [0, 0, 0]), f"offsets.{k}").tolist()
                for k in ("angles", "slides")
            } | {k: v for k, v in offsets.items() if k not in ("angles", "slides")}
        if limits is not None:
            # A joint without limits may be None here; the description has {} there.
            d["limits"] = [
                {} if l is None else {
                    k: (v if v is None or isinstance(v, str) else _float_array(v, f"limits.{k}").tolist())
                    for k, v in l.items()
                }
                for l in limits
            ]
        self._init(d, tolerances)

    def _init(self, description: dict, tolerances: Any) -> None:
        # The library reads and builds the description (RobotDescription, serde): the one
        # parser and validator of robot files, its messages naming the field or part.
        try:
            text = json.dumps(description, allow_nan=False)
        except ValueError as e:
            raise ValueError(f"robot description: {e}") from None
        except TypeError as e:
            raise TypeError(f"robot description: {e}") from None
        self._tolerances = tolerances
        self._native = _native.NativeThreeC(text, _tol(tolerances))

    # -- descriptions and pickling

    def description(self) -> dict:
        """The robot's description, in the form of the robot files the CLI reads (JSON-ready).

        >>> import dual_euler
        >>> dual_euler.ThreeC([[-30, 35], [70, 0], [0, 30]], degrees=True).description()
        {'degrees': True, 'links': [{'alpha': -30.0, 'a': 35.0}, {'alpha': 70.0, 'a': 0.0}, {'alpha': 0.0, 'a': 30.0}]}
        """
        d = json.loads(self._native.description_json())
        out = {k: v for k, v in d.items() if v is not None}
        if "limits" in out:
            out["limits"] = [{k: v for k, v in l.items() if v is not None} for l in out["limits"]]
        return out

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
        if not isinstance(description, dict):
            raise TypeError(f"robot description: expected a dict, got {type(description).__name__}")
        robot = cls.__new__(cls)
        robot._init(description, tolerances)
        return robot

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
        self,
        poses: Any,
        *,
        degrees: bool = False,
        workers: int = 1,
        errors: str = "nan",
        covariance: Any = None,
        perturbation: str = "right",
        jacobian: bool = False,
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
        result = InverseResult(
            *_screw_result(rec, codes, lead, _workers(workers), _INVERSE),
            (_field(rec, _INVERSE, "accepted") == 1.0).reshape(lead + (2,)),
            reasons.reshape(lead + (2,)),
        )
        # The Jacobians of the joint values (the robot's unit: degrees rows when it is in
        # degrees and degrees=True) through the registry's ik3c problem.
        description = {"problem": "ik3c", "robot": self.description()}
        return _uncertainty(
            result, description, poses, flat, False, lead, covariance, perturbation, jacobian,
            _workers(workers), self.tolerances, degrees,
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
