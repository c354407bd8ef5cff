"""The committed SciPy tables are what SciPy computes: regenerate them and compare."""

import gzip
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "crates", "dual-euler", "tests", "data")


def load(path):
    with gzip.open(path, "rt") as f:
        lines = f.read().splitlines()
    return lines[0], [line.split(",") for line in lines[1:]]


def test_tables_regenerate(tmp_path):
    subprocess.run(
        [sys.executable, os.path.join(ROOT, "scripts", "scipy_euler_table.py"), str(tmp_path)],
        check=True,
    )
    for name in ["scipy_grid.csv.gz", "scipy_random.csv.gz"]:
        head_a, rows_a = load(os.path.join(DATA, name))
        head_b, rows_b = load(os.path.join(tmp_path, name))
        assert head_a == head_b
        assert len(rows_a) == len(rows_b)
        # Text columns (the convention name) must match exactly, numbers to rounding: another
        # SciPy version may differ in the last bits, and at +-pi in the sign.
        for ra, rb in zip(rows_a, rows_b):
            for a, b in zip(ra, rb):
                try:
                    x, y = float(a), float(b)
                except ValueError:
                    assert a == b
                    continue
                d = abs(x - y)
                assert d < 1e-12 or abs(d - 2 * np.pi) < 1e-12, (name, ra, rb)


def test_reachable_fraction_matches_paper_notes():
    """About 60% of random rotations are reachable about random axes (PAPER-NOTES.md),
    computed here independently of the Rust code with numpy."""
    rng = np.random.default_rng(1)
    n = 200_000
    axes = rng.standard_normal((n, 3, 3))
    axes /= np.linalg.norm(axes, axis=2, keepdims=True)
    n1, n2, n3 = axes[:, 0], axes[:, 1], axes[:, 2]
    v = rng.standard_normal((n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)  # R n3 is uniform on the sphere
    lhs = np.abs(np.sum(n1 * v, axis=1) - np.sum(n1 * n2, axis=1) * np.sum(n2 * n3, axis=1))
    rhs = np.linalg.norm(np.cross(n1, n2), axis=1) * np.linalg.norm(np.cross(n2, n3), axis=1)
    frac = np.mean(lhs <= rhs)
    assert 0.55 < frac < 0.65, frac
