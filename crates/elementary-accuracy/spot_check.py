"""Spot check of the worst f64 cases with mpmath at 50 digits.

Usage: cargo run --release -p elementary-accuracy -- 1e8 f64 | python spot_check.py
Reads the `y x ours ulps` lines after "worst" and prints, for each, the error of `ours` against
mpmath's atan2 in ulps of the result's binade next to the tool's figure.
"""
import sys
import mpmath as mp

mp.mp.dps = 50
rows = False
for line in sys.stdin:
    if line.startswith("worst"):
        rows = True
        continue
    if not rows or not line.strip():
        if rows and line.startswith("atan2f"):
            break
        continue
    if line.startswith("atan2f"):
        break
    y, x, ours, tool = line.split()
    exact = mp.atan2(mp.mpf(float(y)), mp.mpf(float(x)))
    e = max(int(mp.floor(mp.log(abs(exact), 2))), -1022)
    ulp = mp.mpf(2) ** (e - 52)
    err = abs(mp.mpf(float(ours)) - exact) / ulp
    print(f"{y} {x}: mpmath {mp.nstr(err, 6)} ulps, tool {tool}")
