"""Joint angles from motion capture (issue 28): a trial's markers through the ISB joint
coordinate systems, as ``dual-euler joints`` decomposes them.

Everything is the Rust crate ``dual-euler-mocap``'s (the C3D reader, the marker map and its
check, the trial, the moment projections); this module moves arguments in and arrays out.
"""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Sequence

import numpy as np

from . import _native
from ._results import _STATUS_ARRAY

__all__ = ["joints", "JointsResult"]


class JointsResult:
    """The joint angles of a trial (:func:`joints`), one series per joint and side.

    Every per-series field is a dict keyed by ``(side, joint)`` (``("right", "knee")``), in
    the table's order (joints outer, sides inner, as asked):

    - ``angles`` ``(frames, 3)``: the three clinical angles (degrees, or radians with
      ``degrees=False``), named by ``angle_names[(side, joint)]`` (``("flexion", "adduction",
      "internal_rotation")`` for the hip);
    - ``translations`` ``(frames, 3)``: ``e1, e2, e3`` in the capture's length ``unit``;
    - ``status`` ``(frames,)``: the kind of each frame (``"regular"``, ``"gimbal_lock"``,
      ``"invalid"`` for a frame missing a landmark's marker, ...);
    - with ``moments=``: ``moments_nonorthogonal`` and ``moments_orthogonal`` ``(frames, 3)``,
      the net moment in the joint's axes both ways.

    ``time`` and ``frame`` ``(frames,)``, ``rate`` (Hz), ``unit``, ``keys`` (the series in
    order), ``columns`` (the CLI's column names). ``table`` (or :meth:`to_dataframe`) is the
    CLI's table: its columns, angles in degrees whatever ``degrees``.
    """

    def __init__(self, raw: Mapping[str, Any], *, degrees: bool) -> None:
        self.frames: int = raw["frames"]
        self.rate: float = raw["rate"]
        self.unit: str = raw["unit"]
        self.degrees = degrees
        self.time: np.ndarray = raw["time"]
        self.frame: np.ndarray = np.arange(self.frames)
        self.columns: list[str] = list(raw["columns"])
        self.keys: list[tuple[str, str]] = []
        self.angle_names: dict[tuple[str, str], tuple[str, ...]] = {}
        self.angles: dict[tuple[str, str], np.ndarray] = {}
        self.translations: dict[tuple[str, str], np.ndarray] = {}
        self.status: dict[tuple[str, str], np.ndarray] = {}
        self.moments_nonorthogonal: dict[tuple[str, str], np.ndarray] = {}
        self.moments_orthogonal: dict[tuple[str, str], np.ndarray] = {}
        self._degrees: dict[tuple[str, str], np.ndarray] = {}
        self._columns: dict[tuple[str, str], list[str]] = {}
        for s in raw["series"]:
            key = (s["side"], s["joint"])
            self.keys.append(key)
            self.angle_names[key] = tuple(s["angle_names"])
            self._degrees[key] = s["angles_degrees"]
            self.angles[key] = s["angles_degrees"] if degrees else s["angles"]
            self.translations[key] = s["translations"]
            self.status[key] = _STATUS_ARRAY[s["status"]]
            self._columns[key] = list(s["columns"])
            if "moments_orthogonal" in s:
                self.moments_nonorthogonal[key] = s["moments_nonorthogonal"]
                self.moments_orthogonal[key] = s["moments_orthogonal"]

    def __repr__(self) -> str:
        series = ", ".join(f"{s}_{j}" for s, j in self.keys)
        return f"JointsResult({self.frames} frames at {self.rate:g} Hz: {series})"

    def _table(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {"frame": self.frame, "time": self.time}
        for key in self.keys:
            c = self._columns[key]
            for i in range(3):
                out[c[i]] = self._degrees[key][:, i]
            for i in range(3):
                out[c[3 + i]] = self.translations[key][:, i]
            out[c[6]] = self.status[key]
        return out

    @property
    def table(self) -> Any:
        """The CLI's table: a pandas DataFrame when pandas is installed, else a dict of arrays
        (the columns in order).

        >>> import dual_euler
        >>> points, labels, rate, unit, _ = dual_euler._native.synthetic_capture(
        ...     ["knee"], dual_euler._native.EXAMPLE_MAP_TOML, 4, 100.0)
        >>> res = dual_euler.joints((points.reshape(4, -1, 3), labels, rate, unit),
        ...                         dual_euler._native.EXAMPLE_MAP_TOML, ["knee"], ["right"])
        >>> list(res.table)[:4]
        ['frame', 'time', 'right_knee_flexion', 'right_knee_adduction']
        """
        t = self._table()
        try:
            import pandas as pd
        except ImportError:
            return t
        return pd.DataFrame(t, columns=self.columns)

    def to_dataframe(self) -> Any:
        """The CLI's table (:attr:`table`): ``res.to_dataframe().to_csv(path, index=False)``
        writes what ``dual-euler joints --out path`` writes, up to the numbers' formatting.

        >>> import dual_euler
        >>> points, labels, rate, unit, _ = dual_euler._native.synthetic_capture(
        ...     ["hip"], dual_euler._native.EXAMPLE_MAP_TOML, 3, 100.0)
        >>> res = dual_euler.joints((points.reshape(3, -1, 3), labels, rate, unit),
        ...                         dual_euler._native.EXAMPLE_MAP_TOML, ["hip"])
        >>> res.to_dataframe().shape, res.to_dataframe()["left_hip_status"].tolist()
        ((3, 16), ['regular', 'regular', 'regular'])
        """
        return self.table


def _map_toml(markers: Any) -> tuple[str, str]:
    """The marker map's TOML text and its name in errors: a path, TOML text, or a dict
    ``{"body": {...}, "right": {...}, "left": {...}}`` (written as TOML; the crate reads it)."""
    if isinstance(markers, os.PathLike):
        markers = os.fspath(markers)
    if isinstance(markers, Mapping):
        lines = []
        for section, entries in markers.items():
            lines.append(f"[{json.dumps(str(section))}]")
            if not isinstance(entries, Mapping):
                raise TypeError(f"markers[{section!r}]: expected a dict of landmark -> label(s)")
            for name, source in entries.items():
                value = [str(x) for x in source] if isinstance(source, (list, tuple)) else str(source)
                lines.append(f"{json.dumps(str(name))} = {json.dumps(value)}")
        return "\n".join(lines) + "\n", "dict"
    if isinstance(markers, str):
        # A string is a path when such a file exists or it cannot be TOML (no "=", one line).
        if os.path.isfile(markers) or ("=" not in markers and "\n" not in markers):
            try:
                with open(markers, encoding="utf-8") as f:
                    return f.read(), markers
            except OSError as e:
                raise ValueError(f"{markers}: {e.strerror}") from None
        return markers, "text"
    raise TypeError(
        f"markers: expected a marker map's path, TOML text or dict, got {type(markers).__name__}"
    )


def _capture(capture: Any) -> tuple[str | None, Any]:
    """A C3D path, an ``ezc3d.c3d`` object, or ``(points, labels, rate, unit)`` (a tuple, or a
    dict with those keys): ``points`` ``(frames, markers, 3)`` (NaN where missing), or
    ``(4, markers, frames)`` / ``(3, markers, frames)`` as ezc3d's ``data["points"]`` holds
    them when ``layout="ezc3d"``."""
    if isinstance(capture, (str, os.PathLike)):
        return os.fspath(capture), None
    if type(capture).__module__.startswith("ezc3d"):
        p = capture["parameters"]["POINT"]
        labels = [s.strip() for s in p["LABELS"]["value"]]
        rate = float(np.asarray(p["RATE"]["value"]).ravel()[0])
        unit = str(p["UNITS"]["value"][0]).strip()
        pts = np.asarray(capture["data"]["points"], dtype=np.float64)
        xyz = pts[:3].transpose(2, 1, 0)  # (frames, markers, 3)
        if "meta_points" in capture["data"]:
            res = np.asarray(capture["data"]["meta_points"]["residuals"])  # (1, markers, frames)
            xyz = np.where((res[0].T < 0)[..., None], np.nan, xyz)
        return None, ([str(x) for x in labels[: xyz.shape[1]]], rate, unit, xyz)
    if isinstance(capture, Mapping):
        try:
            capture = tuple(capture[k] for k in ("points", "labels", "rate", "unit"))
        except KeyError as e:
            raise TypeError(f"capture: a dict needs points, labels, rate and unit (no {e})") from None
    if not isinstance(capture, (tuple, list)) or len(capture) != 4:
        raise TypeError(
            "capture: expected a C3D path, an ezc3d.c3d object or (points, labels, rate, unit)"
        )
    points, labels, rate, unit = capture
    pts = np.asarray(points, dtype=np.float64)
    labels = [str(x).strip() for x in labels]
    if pts.ndim != 3 or pts.shape[2] != 3 or pts.shape[1] != len(labels):
        raise ValueError(
            f"capture: points must be (frames, markers, 3) with one label per marker, got "
            f"{pts.shape} for {len(labels)} labels"
        )
    return None, (labels, float(rate), str(unit).strip(), pts)


def joints(
    capture: Any,
    markers: Any,
    joints: Sequence[str] = ("hip", "knee", "ankle"),
    sides: Sequence[str] = ("right", "left"),
    *,
    descriptions: Sequence[Any] = (),
    moments: Mapping[tuple[str, str], Any] | None = None,
    degrees: bool = True,
    errors: str = "nan",
) -> JointsResult:
    """Joint angles of a motion-capture trial through the ISB joint coordinate systems: what
    ``dual-euler joints`` computes, from the same reader, as arrays (:class:`JointsResult`).

    ``capture``: a ``.c3d`` path (read by the Rust crate's reader, as the CLI reads it), an
    ``ezc3d.c3d`` object, or ``(points, labels, rate, unit)`` (a tuple or a dict with those
    keys) with ``points`` ``(frames, markers, 3)`` and NaN where a marker is missing.
    ``markers``: the marker map, a TOML file's path, TOML text or a dict ``{"body": {...},
    "right": {...}, "left": {...}}`` of landmark -> label (a list of labels: their midpoint;
    ``HJC = "harrington"``: the regression). ``joints`` and ``sides``: what to decompose (the
    shipped joints: hip, knee, ankle, elbow, shoulder, shoulder_xzy). ``descriptions``:
    description files (TOML) adding to or replacing the shipped ISB set, later over earlier.
    ``moments``: ``{(side, joint): (frames, 3)}`` net joint moments in the lab frame, answered
    in the joint's axes both ways (``moments_nonorthogonal``, ``moments_orthogonal``).
    ``degrees``: the angles' unit in ``angles`` (the table is in degrees). ``errors="raise"``
    raises ``ValueError`` naming the first invalid frame; ``"nan"`` (the default) keeps it as
    NaN with the status ``"invalid"``.

    A map that lacks a landmark a joint needs, or names a label the capture lacks, raises
    ``ValueError`` with the crate's message (the landmark and the joint, or the label) before
    any frame is decomposed.

    >>> import numpy as np, dual_euler
    >>> toml = dual_euler._native.EXAMPLE_MAP_TOML
    >>> points, labels, rate, unit, known = dual_euler._native.synthetic_capture(
    ...     ["hip", "knee", "ankle"], toml, 50, 200.0)
    >>> res = dual_euler.joints((points.reshape(50, len(labels), 3), labels, rate, unit), toml)
    >>> res.angle_names["right", "knee"]
    ('flexion', 'adduction', 'internal_rotation')
    >>> bool(np.all(res.status["left", "ankle"] == "regular"))
    True
    >>> bool(np.abs(res.angles["right", "hip"] - np.degrees(known["right", "hip"][0])).max() < 1e-9)
    True
    """
    if errors not in ("nan", "raise"):
        raise ValueError(f"errors: expected 'nan' or 'raise', got {errors!r}")
    if not isinstance(degrees, (bool, np.bool_)):
        raise TypeError(f"degrees: expected True or False, got {degrees!r}")
    if isinstance(joints, str):
        joints = [joints]
    if isinstance(sides, str):
        sides = [sides]
    joints, sides = [str(j) for j in joints], [str(s) for s in sides]
    path, arrays = _capture(capture)
    if arrays is not None:
        labels, rate, unit, pts = arrays
        arrays = (labels, rate, unit, np.ascontiguousarray(pts).reshape(-1))
    text, what = _map_toml(markers)
    native_moments = None
    if moments is not None:
        keys = [(s.strip().lower(), j.strip()) for j in joints for s in sides]
        unknown = set(moments) - set(keys)
        if unknown:
            raise ValueError(f"moments: {sorted(unknown)} not among the series {keys}")
        native_moments = [
            None if k not in moments else np.ascontiguousarray(moments[k], dtype=np.float64)
            for k in keys
        ]
        for k, m in zip(keys, native_moments):
            if m is not None and (m.ndim != 2 or m.shape[1] != 3):
                raise ValueError(f"moments[{k!r}]: expected (frames, 3), got {m.shape}")
    raw = _native.joints_trial(
        path,
        arrays,
        text,
        what,
        joints,
        sides,
        [os.fspath(d) for d in descriptions],
        native_moments,
        not degrees,
    )
    res = JointsResult(raw, degrees=bool(degrees))
    if errors == "raise":
        for key in res.keys:
            bad = np.flatnonzero(res.status[key] == "invalid")
            if bad.size:
                raise ValueError(
                    f"{key[0]} {key[1]}: frame {bad[0]} is invalid (a marker it reads is missing)"
                )
    return res
