"""Joint angles from a C3D file to CSV (issue 28): hip, knee and ankle on both sides of a
synthetic trial of known angles (the mocap crate's synthetic capture, written by ezc3d), by

- the CLI, ``dual-euler joints trial.c3d --markers map.toml --out t.csv`` (a subprocess; when
  built: ``$DUAL_EULER_CLI``, ``dual-euler`` on the PATH, or ``$CARGO_TARGET_DIR/release``);
- ``dual_euler.joints(path, map).to_dataframe().to_csv(...)``;
- the same decomposition as a numpy/SciPy script: ezc3d reads the file, segment frames from the
  markers with numpy cross products (the ISB constructions of the shipped descriptions),
  ``Rotation.from_matrix(P^T D).as_euler("ZXY")``, the translations by ``np.linalg.solve`` on
  the JCS basis ``[e1 e2 e3]``, the clinical signs and the left side's mirroring, pandas'
  ``to_csv`` with the same columns.

All three in one run, alternated, medians of ``repeat``, on the trial as two files written by
ezc3d (which writes at most 65535 frames per file); the CLI and ``dual_euler.joints`` also on
the whole trial in one file (the mocap crate's writer, which neither ezc3d nor py-c3d parse);
the in-memory parts (arrays in, arrays out) are timed too. The script checks that the three agree (the reference has no follower: on
these motions no angle leaves SciPy's ranges).

    .venv/bin/python scripts/joints_bench.py 120000 5
"""

import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import ezc3d
import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

import dual_euler

TOML = dual_euler._native.EXAMPLE_MAP_TOML
JOINTS = ["hip", "knee", "ankle"]
SIDES = ["right", "left"]
RATE = 200.0

# --- the numpy/SciPy reference ---------------------------------------------------------------

#: Labels of the example map (maps/example.toml) per side.
LABELS = {
    "right": dict(HJC="RHJC", LE="RKNE", ME="RKNM", MC="RMTC", LC="RLTC", MM="RMMA", LM="RANK",
                  CA="RHEE", FM1="RTOE", FM5="RMT5"),
    "left": dict(HJC="LHJC", LE="LKNE", ME="LKNM", MC="LMTC", LC="LLTC", MM="LMMA", LM="LANK",
                 CA="LHEE", FM1="LTOE", FM5="LMT5"),
}
BODY = dict(ASIS_right="RASI", ASIS_left="LASI", PSIS_right="RPSI", PSIS_left="LPSI")
NAMES = {
    "hip": ("flexion", "adduction", "internal_rotation"),
    "knee": ("flexion", "adduction", "internal_rotation"),
    "ankle": ("dorsiflexion", "inversion", "internal_rotation"),
}
SIGNS = {"hip": (1, 1, 1), "knee": (-1, 1, 1), "ankle": (1, 1, 1)}
SEGMENTS = {"hip": ("pelvis", "femur"), "knee": ("femur", "tibia"), "ankle": ("tibia", "foot")}


def frame(primary, p_axis, secondary, s_axis):
    """(frames, 3, 3) rotations, columns X, Y, Z: the primary axis along `primary`, the
    secondary along `secondary` made orthogonal, the third right-handed."""
    ep = primary / np.linalg.norm(primary, axis=1, keepdims=True)
    s = secondary - ep * np.sum(ep * secondary, axis=1, keepdims=True)
    es = s / np.linalg.norm(s, axis=1, keepdims=True)
    third = 3 - p_axis - s_axis
    et = np.cross(ep, es) if (p_axis + 1) % 3 == s_axis else np.cross(es, ep)
    m = np.empty(primary.shape[:1] + (3, 3))
    m[:, :, p_axis], m[:, :, s_axis], m[:, :, third] = ep, es, et
    return m


def segments(pts, index, side):
    """The segment rotations and the landmarks of one side (the shipped ISB constructions)."""
    g = lambda name: pts[:, index[LABELS[side][name] if name in LABELS[side] else BODY[name]]]
    mid = lambda a, b: (g(a) + g(b)) / 2
    m = -1.0 if side == "left" else 1.0  # a `mirror = true` direction, negated on the left
    x, y, z = 0, 1, 2
    asis, psis = mid("ASIS_right", "ASIS_left"), mid("PSIS_right", "PSIS_left")
    mm, lm, ic = g("MM"), g("LM"), mid("MC", "LC")
    rot = {
        "pelvis": frame(g("ASIS_right") - g("ASIS_left"), z, asis - psis, x),
        "femur": frame(g("HJC") - mid("LE", "ME"), y, m * (g("LE") - g("ME")), z),
        "tibia": frame(m * (lm - mm), z, m * np.cross(ic - mm, lm - mm), x),
        "foot": frame(mid("FM1", "FM5") - g("CA"), x, m * (g("FM5") - g("FM1")), z),
    }
    points = {
        "hip": (g("HJC"), g("HJC")),
        "knee": (mid("LE", "ME"), ic),
        "ankle": ((mm + lm) / 2, g("CA")),
    }
    return rot, points


def reference(pts, labels, rate):
    """The table from (frames, markers, 3) points."""
    index = {lab: i for i, lab in enumerate(labels)}
    n = pts.shape[0]
    out = {"frame": np.arange(n), "time": np.arange(n) / rate}
    per_side = {s: segments(pts, index, s) for s in SIDES}
    for j in JOINTS:
        for s in SIDES:
            rot, points = per_side[s]
            p, d = (rot[k] for k in SEGMENTS[j])
            raw = Rotation.from_matrix(np.matmul(p.transpose(0, 2, 1), d)).as_euler("ZXY")
            e1, e3 = p[:, :, 2], d[:, :, 1]
            e2 = np.cross(e3, e1)
            e2 /= np.linalg.norm(e2, axis=1, keepdims=True)
            h = points[j][1] - points[j][0]
            t = np.linalg.solve(np.stack([e1, e2, e3], axis=2), h[:, :, None])[:, :, 0]
            # Mirroring (left): angles about X and Y change sign, the translation along Z.
            fa = np.array([1, -1, -1]) if s == "left" else np.ones(3)
            ft = np.array([-1, 1, 1]) if s == "left" else np.ones(3)
            ang = np.degrees(raw) * np.array(SIGNS[j]) * fa
            t = t * ft
            ok = np.isfinite(ang).all(axis=1) & np.isfinite(t).all(axis=1)
            for k, name in enumerate(NAMES[j]):
                out[f"{s}_{j}_{name}"] = ang[:, k]
            for k in range(3):
                out[f"{s}_{j}_e{k + 1}"] = t[:, k]
            out[f"{s}_{j}_status"] = np.where(ok, "regular", "invalid")
    return pd.DataFrame(out)


def read_ezc3d(path):
    c = ezc3d.c3d(str(path))
    p = c["parameters"]["POINT"]
    labels = [x.strip() for x in p["LABELS"]["value"]]
    pts = c["data"]["points"][:3].transpose(2, 1, 0)
    return np.ascontiguousarray(pts), labels, float(p["RATE"]["value"][0])


def reference_file(path, out):
    pts, labels, rate = read_ezc3d(path)
    reference(pts, labels, rate).to_csv(out, index=False)


# --- the run ---------------------------------------------------------------------------------


def cli():
    for c in (os.environ.get("DUAL_EULER_CLI"), shutil.which("dual-euler")):
        if c and os.path.exists(c):
            return c
    root = pathlib.Path(__file__).resolve().parent.parent
    for t in (os.environ.get("CARGO_TARGET_DIR"), root / "target"):
        if t and (pathlib.Path(t) / "release" / "dual-euler").exists():
            return str(pathlib.Path(t) / "release" / "dual-euler")
    return None


def write_ezc3d(path, pts, labels, rate, unit):
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = list(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = [unit]
    data = np.ones((4, len(labels), pts.shape[0]))
    data[:3] = pts.transpose(2, 1, 0)
    c["data"]["points"] = data
    c.write(str(path))


def medians(runs, repeat):
    """Medians of each run, the runs alternated, after one untimed call of each."""
    times = {k: [] for k in runs}
    for f in runs.values():
        f()
    for _ in range(repeat):
        for k, f in runs.items():
            t0 = time.perf_counter()
            f()
            times[k].append(time.perf_counter() - t0)
    return {k: float(np.median(ts)) for k, ts in times.items()}


def show(title, meds, frames):
    print(title)
    width = max(map(len, meds))
    for k, med in meds.items():
        print(f"  {k:<{width}}  {med:8.3f} s   {med / frames * 1e6:7.2f} us/frame")


def max_gap(a, b):
    return max(np.abs(a[c].to_numpy(float) - b[c].to_numpy(float)).max()
               for c in a.columns if not c.endswith("_status"))


def main():
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 120_000
    repeat = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    tmp = pathlib.Path(tempfile.mkdtemp())
    mp = tmp / "map.toml"
    mp.write_text(TOML)
    flat, labels, rate, unit, known = dual_euler._native.synthetic_capture(JOINTS, TOML, frames, RATE)
    pts = flat.reshape(frames, len(labels), 3)
    # The whole trial in one file: the mocap crate's writer (c3dio). ezc3d (1.6) writes at most
    # 65535 frames and neither ezc3d nor py-c3d parse c3dio's parameter section, so the
    # comparison with the numpy/SciPy script reads the same trial as two halves written by ezc3d.
    whole = tmp / "trial.c3d"
    dual_euler._native.write_c3d(str(whole), labels, rate, unit, flat)
    cut = frames // 2
    halves = [tmp / "first.c3d", tmp / "second.c3d"]
    write_ezc3d(halves[0], pts[:cut], labels, rate, unit)
    write_ezc3d(halves[1], pts[cut:], labels, rate, unit)
    exe = cli()
    print(f"{frames} frames at {RATE:g} Hz ({frames / RATE / 60:g} min), hip, knee, ankle x 2 sides "
          f"({len(labels)} markers); medians of {repeat}")

    def cli_run(src, out):
        subprocess.run([exe, "joints", str(src), "--markers", str(mp), "--out", str(out)], check=True)

    def ours(src, out):
        dual_euler.joints(src, str(mp)).to_dataframe().to_csv(out, index=False)

    both = {}
    if exe:
        both["dual-euler joints (CLI, subprocess)"] = lambda: [cli_run(h, tmp / f"cli{i}.csv") for i, h in enumerate(halves)]
    else:
        print("(the CLI is not built: cargo build --release -p dual-euler-cli)")
    both["dual_euler.joints + to_dataframe().to_csv"] = lambda: [ours(h, tmp / f"py{i}.csv") for i, h in enumerate(halves)]
    both["numpy/SciPy script (ezc3d, as_euler, solve, to_csv)"] = lambda: [
        reference_file(h, tmp / f"ref{i}.csv") for i, h in enumerate(halves)]
    both["ezc3d read alone"] = lambda: [read_ezc3d(h) for h in halves]
    show(f"C3D to CSV, the trial as two ezc3d files of {cut} and {frames - cut} frames:",
         medians(both, repeat), frames)

    one = {}
    if exe:
        one["dual-euler joints (CLI, subprocess)"] = lambda: cli_run(whole, tmp / "cli.csv")
    one["dual_euler.joints + to_dataframe().to_csv"] = lambda: ours(whole, tmp / "py.csv")
    one["dual_euler.joints alone (read + decompose)"] = lambda: dual_euler.joints(whole, TOML)
    show(f"C3D to CSV, the trial as one file of {frames} frames (the mocap crate's writer):",
         medians(one, repeat), frames)

    f32 = pts.astype(np.float32).astype(np.float64)
    memory = {
        "dual_euler.joints, arrays in": lambda: dual_euler.joints((f32, labels, rate, "mm"), TOML),
        "numpy/SciPy, arrays in": lambda: reference(f32, labels, rate),
    }
    show("In memory (no file, no CSV):", medians(memory, repeat), frames)

    # They agree: ours with the known angles (float32 storage), the reference and the CLI with ours.
    py = pd.concat([pd.read_csv(tmp / f"py{i}.csv") for i in range(2)], ignore_index=True)
    ref = pd.concat([pd.read_csv(tmp / f"ref{i}.csv") for i in range(2)], ignore_index=True)
    whole_py = pd.read_csv(tmp / "py.csv")
    worst = 0.0
    for j in JOINTS:
        for s in SIDES:
            for table in (py, whole_py):
                a = table[[f"{s}_{j}_{n}" for n in NAMES[j]]].to_numpy()
                worst = max(worst, np.abs(a - np.degrees(known[s, j][0])).max())
    gap = max_gap(py, ref)
    print(f"largest error from the known angles: {worst:.2e} deg; largest gap dual_euler - numpy/SciPy: {gap:.2e}")
    assert worst < 1e-3 and gap < 1e-6
    if exe:
        for theirs, mine in ((pd.read_csv(tmp / "cli.csv"), whole_py),
                             (pd.concat([pd.read_csv(tmp / f"cli{i}.csv") for i in range(2)], ignore_index=True), py)):
            assert list(theirs.columns) == list(mine.columns)
            assert all(np.array_equal(theirs[c], mine[c]) for c in mine.columns if c.endswith("_status"))
            print(f"largest gap CLI - dual_euler.joints: {max_gap(theirs, mine):.2e}")
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
