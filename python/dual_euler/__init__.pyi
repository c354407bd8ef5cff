from os import PathLike
from typing import Any, Literal, Mapping, NamedTuple, Sequence

import numpy as np
import numpy.typing as npt

__version__: str
KINDS: tuple[str, ...]
STATUSES: tuple[str, ...]
MAX_WORKERS: int
PROBLEMS: tuple[str, ...]

_Errors = Literal["nan", "raise"]
_Order = Literal["intrinsic", "extrinsic", "i", "e"]

class EulerResult(NamedTuple):
    angles: np.ndarray
    status: Any
    residual: Any
    lock_combination: Any
    lock_value: Any

class DavenportResult(NamedTuple):
    angles: np.ndarray
    status: Any
    residual: Any
    lock_combination: Any
    lock_value: Any

class DualZxzResult(NamedTuple):
    angles: np.ndarray
    slides: np.ndarray
    status: Any
    lock_combination: Any
    lock_angle: Any
    lock_slide: Any
    coaxial: Any

class ScrewResult(NamedTuple):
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
    rates: np.ndarray
    status: Any
    residual: Any
    free: np.ndarray

class JointRatesResult(NamedTuple):
    angle_rates: np.ndarray
    slide_rates: np.ndarray
    status: Any
    residual: Any
    free_angle_rates: np.ndarray
    free_slide_rates: np.ndarray

class FollowResult(NamedTuple):
    angles: np.ndarray
    status: Any
    carry: np.ndarray

class FollowScrewResult(NamedTuple):
    angles: np.ndarray
    slides: np.ndarray
    status: Any
    found: Any
    carry: np.ndarray

class PoseFitResult(NamedTuple):
    angles: np.ndarray
    slides: np.ndarray
    status: Any
    residual: Any
    distance: Any
    exact: Any
    at_slide_bound: Any
    orientation_first_distance: Any
    length: Any

class Tolerances:
    FIELDS: tuple[str, ...]
    orthonormality: float
    determinant: float
    unit_norm: float
    parallel: float
    rank: float
    dual_gimbal_lock: float
    gimbal_lock: float
    boundary: float
    exact: float
    def __init__(
        self,
        *,
        orthonormality: float | None = ...,
        determinant: float | None = ...,
        unit_norm: float | None = ...,
        parallel: float | None = ...,
        rank: float | None = ...,
        dual_gimbal_lock: float | None = ...,
        gimbal_lock: float | None = ...,
        boundary: float | None = ...,
        exact: float | None = ...,
    ) -> None: ...
    @classmethod
    def scipy(cls) -> Tolerances: ...
    def given(self) -> dict[str, float]: ...
    def values(self, dtype: npt.DTypeLike = ...) -> dict[str, float]: ...

def euler_angles(
    rotations: Any,
    seq: str,
    degrees: bool = ...,
    *,
    both: bool = ...,
    workers: int = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
) -> np.ndarray: ...
def euler_decomposition(
    rotations: Any,
    seq: str,
    degrees: bool = ...,
    *,
    workers: int = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    covariance: npt.ArrayLike | None = ...,
    perturbation: Literal["right", "left"] = ...,
    jacobian: bool = ...,
) -> EulerResult: ...
def from_euler_angles(
    seq: str,
    angles: npt.ArrayLike,
    degrees: bool = ...,
    *,
    quaternion: bool = ...,
    scalar_first: bool = ...,
    as_rotation: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
) -> Any: ...
def davenport_angles(
    rotations: Any,
    axes: npt.ArrayLike,
    order: _Order = ...,
    degrees: bool = ...,
    *,
    workers: int = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    covariance: npt.ArrayLike | None = ...,
    perturbation: Literal["right", "left"] = ...,
    jacobian: bool = ...,
) -> DavenportResult: ...
def from_davenport_angles(
    axes: npt.ArrayLike,
    order: _Order,
    angles: npt.ArrayLike,
    degrees: bool = ...,
    *,
    quaternion: bool = ...,
    scalar_first: bool = ...,
    as_rotation: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
) -> Any: ...
def dual_zxz_angles(
    transforms: npt.ArrayLike,
    *,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    covariance: npt.ArrayLike | None = ...,
    perturbation: Literal["right", "left"] = ...,
    jacobian: bool = ...,
) -> DualZxzResult: ...
def from_dual_zxz_angles(
    angles: npt.ArrayLike,
    slides: npt.ArrayLike,
    *,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
) -> np.ndarray: ...
def screw_angles(
    transforms: npt.ArrayLike,
    lines: Any,
    *,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    covariance: npt.ArrayLike | None = ...,
    perturbation: Literal["right", "left"] = ...,
    jacobian: bool = ...,
) -> ScrewResult: ...
def from_screw_angles(
    angles: npt.ArrayLike,
    slides: npt.ArrayLike,
    lines: Any,
    *,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
) -> np.ndarray: ...
def nearest_in_pose(
    transforms: npt.ArrayLike,
    lines: Any,
    *,
    length: float | None = ...,
    max_slide: float | None = ...,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
) -> PoseFitResult: ...
def angular_velocity(
    angles: npt.ArrayLike,
    rates: npt.ArrayLike,
    seq: str | None = ...,
    *,
    axes: npt.ArrayLike | None = ...,
    order: _Order | None = ...,
    body: bool = ...,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
) -> np.ndarray: ...
def angle_rates(
    angles: npt.ArrayLike,
    omega: npt.ArrayLike,
    seq: str | None = ...,
    *,
    axes: npt.ArrayLike | None = ...,
    order: _Order | None = ...,
    body: bool = ...,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
) -> RatesResult: ...
def screw_twist(
    angles: npt.ArrayLike,
    slides: npt.ArrayLike,
    angle_rates: npt.ArrayLike,
    slide_rates: npt.ArrayLike,
    lines: Any,
    *,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
) -> tuple[np.ndarray, np.ndarray]: ...
def screw_joint_rates(
    angles: npt.ArrayLike,
    slides: npt.ArrayLike,
    omega: npt.ArrayLike,
    velocity: npt.ArrayLike,
    lines: Any,
    *,
    degrees: bool = ...,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
) -> JointRatesResult: ...
def follow_euler(
    rotations: Any,
    seq: str,
    start: npt.ArrayLike | None = ...,
    *,
    degrees: bool = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    seed: npt.ArrayLike | None = ...,
) -> FollowResult: ...
def follow_davenport(
    rotations: Any,
    axes: npt.ArrayLike,
    order: _Order = ...,
    start: npt.ArrayLike | None = ...,
    *,
    degrees: bool = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    seed: npt.ArrayLike | None = ...,
) -> FollowResult: ...
def follow_screws(
    transforms: npt.ArrayLike,
    lines: Any,
    start: Any = ...,
    *,
    degrees: bool = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    seed: npt.ArrayLike | None = ...,
) -> FollowScrewResult: ...

class ProblemResult(NamedTuple):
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
    jacobian: npt.NDArray[Any] | None
    covariance: npt.NDArray[Any] | None
    conditioning: npt.NDArray[Any] | None
    adequate: npt.NDArray[Any] | None

# The registry's functions (generated from the table in dual_euler/_problems.py).
def decompose(
    inputs: Any,
    description: dict[str, Any] | str,
    degrees: bool = ...,
    *,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    covariance: npt.ArrayLike | None = ...,
    perturbation: Literal["right", "left"] = ...,
    jacobian: bool = ...,
) -> ProblemResult: ...
def kappa_angles(
    inputs: Any,
    alpha: float,
    degrees: bool = ...,
    *,
    workers: int = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    covariance: npt.ArrayLike | None = ...,
    perturbation: Literal["right", "left"] = ...,
    jacobian: bool = ...,
) -> ProblemResult: ...
def follow(
    inputs: Any,
    description: dict[str, Any] | str,
    start: Any = ...,
    *,
    degrees: bool = ...,
    errors: _Errors = ...,
    tolerances: Tolerances | None = ...,
    scalar_first: bool = ...,
    quaternions: bool | None = ...,
    seed: npt.ArrayLike | None = ...,
) -> FollowScrewResult: ...

class ThreeC:
    def __init__(
        self,
        links: npt.ArrayLike,
        base: npt.ArrayLike | None = ...,
        tool: npt.ArrayLike | None = ...,
        offsets: Any = ...,
        limits: Any = ...,
        *,
        degrees: bool = ...,
        tolerances: Tolerances | None = ...,
    ) -> None: ...
    @property
    def tolerances(self) -> Tolerances | None: ...
    def description(self) -> dict[str, Any]: ...
    @classmethod
    def from_description(
        cls, description: dict[str, Any], *, tolerances: Tolerances | None = ...
    ) -> ThreeC: ...
    @classmethod
    def from_file(
        cls, path: str | PathLike[str], *, tolerances: Tolerances | None = ...
    ) -> ThreeC: ...
    def forward(
        self,
        angles: npt.ArrayLike,
        slides: npt.ArrayLike,
        *,
        degrees: bool = ...,
        workers: int = ...,
        errors: _Errors = ...,
    ) -> np.ndarray: ...
    def inverse(
        self,
        poses: npt.ArrayLike,
        *,
        degrees: bool = ...,
        workers: int = ...,
        errors: _Errors = ...,
        covariance: npt.ArrayLike | None = ...,
        perturbation: Literal["right", "left"] = ...,
        jacobian: bool = ...,
    ) -> InverseResult: ...
    def nearest_in_pose(
        self,
        poses: npt.ArrayLike,
        *,
        length: float | None = ...,
        max_slide: float | None = ...,
        degrees: bool = ...,
        workers: int = ...,
        errors: _Errors = ...,
    ) -> PoseFitResult: ...
    def twist(
        self,
        angles: npt.ArrayLike,
        slides: npt.ArrayLike,
        angle_rates: npt.ArrayLike,
        slide_rates: npt.ArrayLike,
        *,
        degrees: bool = ...,
        workers: int = ...,
        errors: _Errors = ...,
    ) -> tuple[np.ndarray, np.ndarray]: ...
    def joint_rates(
        self,
        angles: npt.ArrayLike,
        slides: npt.ArrayLike,
        omega: npt.ArrayLike,
        velocity: npt.ArrayLike,
        *,
        degrees: bool = ...,
        workers: int = ...,
        errors: _Errors = ...,
    ) -> JointRatesResult: ...
    def follow(
        self,
        poses: npt.ArrayLike,
        start: Any = ...,
        *,
        degrees: bool = ...,
        errors: _Errors = ...,
        seed: npt.ArrayLike | None = ...,
    ) -> FollowScrewResult: ...

class JointsResult:
    frames: int
    rate: float
    unit: str
    degrees: bool
    time: np.ndarray
    frame: np.ndarray
    columns: list[str]
    keys: list[tuple[str, str]]
    angle_names: dict[tuple[str, str], tuple[str, ...]]
    angles: dict[tuple[str, str], np.ndarray]
    translations: dict[tuple[str, str], np.ndarray]
    status: dict[tuple[str, str], np.ndarray]
    moments_nonorthogonal: dict[tuple[str, str], np.ndarray]
    moments_orthogonal: dict[tuple[str, str], np.ndarray]
    def __init__(self, raw: Mapping[str, Any], *, degrees: bool) -> None: ...
    @property
    def table(self) -> Any: ...
    def to_dataframe(self) -> Any: ...

def joints(
    capture: Any,
    markers: Any,
    joints: Sequence[str] = ...,
    sides: Sequence[str] = ...,
    *,
    descriptions: Sequence[Any] = ...,
    moments: Mapping[tuple[str, str], npt.ArrayLike] | None = ...,
    degrees: bool = ...,
    errors: _Errors = ...,
) -> JointsResult: ...
