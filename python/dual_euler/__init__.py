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

The mathematics is the Rust library ``dual-euler``; this package checks shapes and dtypes (one
argument layer, ``dual_euler._args``), calls it (with the GIL released) and maps its answers to
numpy arrays and result objects (``_records``: the native records read by field name;
``_results``). The functions live by subject in ``dual_euler.rotations``, ``.motions``,
``.rates``, ``.follow``, ``.robot`` and ``.joints`` (joint angles from motion capture), the registry's generic functions in ``._problems``
(one table: :func:`decompose`, :func:`follow`) (:class:`Tolerances` in ``._tolerances``); the API is
this module's, every public name is importable from ``dual_euler``.

>>> import numpy as np, dual_euler
>>> r = dual_euler.from_euler_angles("ZXZ", [0.1, 0.2, 0.3])
>>> np.round(dual_euler.euler_angles(r, "ZXZ"), 12)
array([0.1, 0.2, 0.3])
"""

from __future__ import annotations

import inspect
from importlib.metadata import PackageNotFoundError, version as _version

from . import _native  # noqa: F401  (the native half; ``dual_euler._native``)
from ._tolerances import Tolerances, _tolerances_from  # noqa: F401  (pickles of older versions)
from ._results import (
    EulerResult,
    DavenportResult,
    DualZxzResult,
    ScrewResult,
    InverseResult,
    RatesResult,
    JointRatesResult,
    FollowResult,
    FollowScrewResult,
    PoseFitResult,
    KINDS,
    STATUSES,
)
from ._args import MAX_WORKERS
from ._args import _rotation_quaternions  # noqa: F401  (python-tests/test_parity.py reads it here)
from .rotations import (
    euler_angles,
    euler_decomposition,
    from_euler_angles,
    davenport_angles,
    from_davenport_angles,
)
from .motions import (
    dual_zxz_angles,
    from_dual_zxz_angles,
    screw_angles,
    from_screw_angles,
    nearest_in_pose,
)
from .rates import angular_velocity, angle_rates, screw_twist, screw_joint_rates
from .follow import follow_euler, follow_davenport, follow_screws
from ._problems import ProblemResult, PROBLEMS, _FUNCTIONS

# The table's functions (dual_euler/_problems.py): decompose, follow and one per problem entry.
globals().update(_FUNCTIONS)
from .robot import ThreeC, _three_c_from_description  # noqa: F401  (pickles of older versions)
from .joints import joints, JointsResult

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
    "ProblemResult",
    "PROBLEMS",
    *_FUNCTIONS,
    "joints",
    "JointsResult",
]


def _public(obj: object) -> None:
    """Names a public function or class (and its methods) as ``dual_euler``'s, where the API
    lives: reprs, pickles (by reference) and doctest see ``dual_euler.name`` whichever module
    defines it."""
    obj.__module__ = __name__
    if inspect.isclass(obj):
        for value in vars(obj).values():
            f = getattr(value, "__func__", getattr(value, "fget", value))
            if inspect.isfunction(f) and f.__module__.startswith(__name__ + "."):
                f.__module__ = __name__


for _name in __all__:
    if not isinstance(globals()[_name], (tuple, int)):
        _public(globals()[_name])
del _name
