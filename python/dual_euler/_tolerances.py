"""The library's tolerances as a Python value (:class:`Tolerances`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _native


class Tolerances:
    """The library's tolerances (``dual_euler::Tolerances``): the input checks, the case
    distinctions a user may change and the exactness bound. A field not given keeps the
    library's default for the call's float type (it depends on the machine epsilon ``eps``:
    ``orthonormality``, ``determinant``, ``unit_norm`` ``max(1e-6, 1024 eps)``; ``parallel``,
    ``rank``, ``dual_gimbal_lock`` ``sqrt(eps)``; ``gimbal_lock``, ``boundary`` ``16 eps``;
    ``exact`` ``4096 eps``). Values are checked by the library (finite, non-negative) when the
    object is made. Pass it as ``tolerances=`` to any decomposition, rate inversion or
    trajectory function, or to :class:`ThreeC`; it pickles, compares and hashes by value.

    >>> import dual_euler
    >>> tol = dual_euler.Tolerances(gimbal_lock=1e-7)
    >>> tol
    Tolerances(gimbal_lock=1e-07)
    >>> tol.values()["gimbal_lock"], tol.values()["exact"]  # given, and the float64 default
    (1e-07, 9.094947017729282e-13)
    >>> dual_euler.Tolerances(rank=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: tolerances: tolerance rank = -1 must be finite and non-negative
    """

    #: The fields, in the library's order.
    FIELDS: tuple[str, ...] = tuple(_native.TOLERANCE_FIELDS)
    __slots__ = ("_given",)

    def __init__(self, **fields: float) -> None:
        unknown = set(fields) - set(self.FIELDS)
        if unknown:
            raise TypeError(f"Tolerances: unknown fields {sorted(unknown)}")
        given = {k: float(fields[k]) for k in self.FIELDS if fields.get(k) is not None}
        object.__setattr__(self, "_given", given)
        _native.resolve_tolerances(self._fields(), "float64")  # the library's check

    @classmethod
    def scipy(cls) -> "Tolerances":
        """SciPy's gimbal-lock threshold (``sin(1e-7)`` on the middle angle), so that results
        near a lock match ``Rotation.as_euler`` (the library's ``Tolerances::scipy``).

        >>> import dual_euler
        >>> dual_euler.Tolerances.scipy()
        Tolerances(gimbal_lock=9.999999999999982e-08)
        """
        g = _native.scipy_tolerances()[cls.FIELDS.index("gimbal_lock")]
        return cls(gimbal_lock=g)

    def _fields(self) -> list:
        return [self._given.get(k) for k in self.FIELDS]

    def given(self) -> dict:
        """The fields given (the others are the defaults of the call's float type).

        >>> import dual_euler
        >>> dual_euler.Tolerances(rank=1e-6).given()
        {'rank': 1e-06}
        """
        return dict(self._given)

    def values(self, dtype: Any = np.float64) -> dict:
        """Every field as the library uses it for ``dtype`` (float64 or float32).

        >>> import numpy as np, dual_euler
        >>> v = dual_euler.Tolerances().values(np.float32)
        >>> v["orthonormality"], v["rank"] == float(np.sqrt(np.float32(np.finfo(np.float32).eps)))
        (0.0001220703125, True)
        """
        name = np.dtype(dtype).name
        return dict(zip(self.FIELDS, _native.resolve_tolerances(self._fields(), name)))

    def __getattr__(self, name: str) -> float:
        if name in Tolerances.FIELDS:
            return self.values()[name]
        raise AttributeError(name)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Tolerances are immutable; make a new one")

    def __reduce__(self) -> tuple:
        return (_tolerances_from, (self.given(),))

    def __eq__(self, other: Any) -> bool:
        return isinstance(other, Tolerances) and other._given == self._given

    def __hash__(self) -> int:
        return hash(tuple(sorted(self._given.items())))

    def __repr__(self) -> str:
        return "Tolerances(" + ", ".join(f"{k}={v!r}" for k, v in self._given.items()) + ")"


def _tolerances_from(given: dict) -> Tolerances:
    return Tolerances(**given)
