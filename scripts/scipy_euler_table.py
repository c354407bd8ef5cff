"""Writes the SciPy reference tables that the Rust tests compare the 24 conventions against.

    python scripts/scipy_euler_table.py [OUTDIR]

- scipy_grid.csv.gz: every convention on the grid -180..180 degrees in steps of 15 (25^3 angle
  triples). Columns: convention, the three input angles in degrees (integers), SciPy's
  ``Rotation.from_euler(conv, angles, degrees=True).as_euler(conv)`` in radians, and 1 when SciPy
  reported gimbal lock for that row (it then sets the third angle to zero).
- scipy_random.csv.gz: 500 uniformly random rotations (normalized Gaussian quaternions, seed
  2026), one row each: the quaternion (w, x, y, z), the matrix SciPy builds from it (row-major),
  then SciPy's ``as_euler`` angles (radians) for each of the 24 conventions in turn.
"""

import csv
import gzip
import io
import os
import sys
import warnings

import numpy as np
from scipy.spatial.transform import Rotation

CONVENTIONS = [a + b + c for a in "XYZ" for b in "XYZ" for c in "XYZ" if a != b and b != c]
CONVENTIONS = CONVENTIONS + [c.lower() for c in CONVENTIONS]


def as_euler_with_lock(rot, conv):
    """SciPy's angles, and per rotation whether SciPy warned about gimbal lock."""
    out = np.empty((len(rot), 3))
    lock = np.zeros(len(rot), dtype=int)
    for k in range(len(rot)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            out[k] = rot[k].as_euler(conv)
        lock[k] = int(any("Gimbal lock" in str(w.message) for w in caught))
    return out, lock


def grid_table():
    steps = np.arange(-180, 181, 15)
    grid = np.array(np.meshgrid(steps, steps, steps, indexing="ij")).reshape(3, -1).T
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["convention", "a_deg", "b_deg", "c_deg", "a", "b", "c", "lock"])
    for conv in CONVENTIONS:
        rot = Rotation.from_euler(conv, grid, degrees=True)
        # Vectorized angles; the lock flag needs the per-rotation warning, so only for rows
        # whose middle angle is at a singular value.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            angles = rot.as_euler(conv)
        proper = conv[0].lower() == conv[2].lower()
        mid = grid[:, 1] % 180 == 0 if proper else np.abs(grid[:, 1]) == 90
        lock = np.zeros(len(grid), dtype=int)
        idx = np.nonzero(mid)[0]
        if len(idx):
            a2, l2 = as_euler_with_lock(rot[idx], conv)
            angles[idx] = a2
            lock[idx] = l2
        for g, a, lk in zip(grid, angles, lock):
            w.writerow([conv, *map(int, g), *(repr(float(x)) for x in a), int(lk)])
    return buf.getvalue()


def random_table():
    rng = np.random.default_rng(2026)
    q = rng.standard_normal((500, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    rot = Rotation.from_quat(q, scalar_first=True)
    mats = rot.as_matrix()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        angles = [rot.as_euler(conv) for conv in CONVENTIONS]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    header = ["qw", "qx", "qy", "qz"] + [f"m{i}{j}" for i in range(3) for j in range(3)]
    header += [f"{conv}_{k}" for conv in CONVENTIONS for k in range(3)]
    w.writerow(header)
    for n in range(len(rot)):
        row = list(rot[n].as_quat(scalar_first=True)) + list(mats[n].ravel())
        row += [x for a in angles for x in a[n]]
        w.writerow([repr(float(x)) for x in row])
    return buf.getvalue()


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "crates", "dual-euler", "tests", "data")
    os.makedirs(out, exist_ok=True)
    with gzip.GzipFile(os.path.join(out, "scipy_grid.csv.gz"), "wb", mtime=0) as f:
        f.write(grid_table().encode())
    with gzip.GzipFile(os.path.join(out, "scipy_random.csv.gz"), "wb", mtime=0) as f:
        f.write(random_table().encode())


if __name__ == "__main__":
    main()
