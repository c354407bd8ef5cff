#!/usr/bin/env bash
# Regenerates the figures under docs/ with the dual-euler tool itself:
#   docs/paper_3c.svg      the paper's 3C robot in both inverse-kinematics configurations
#   docs/series_zxz.svg    ZXZ angles of a motion through gimbal lock (dual-euler series --plot)
#   docs/series_3c.svg     joint angles and slides of the paper's robot along a motion
# Usage: bash scripts/figures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release --bin dual-euler
bin=target/release/dual-euler
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

$bin render --robot crates/dual-euler/examples/paper_3c.toml --degrees \
  --pose "0,0,-1,-115,0,1,0,25,1,0,0,85,0,0,0,1" --output docs/paper_3c.svg

python3 - "$tmp" <<'PY'
import math, sys
tmp = sys.argv[1]
def qmul(a, b):
    w1, x1, y1, z1 = a; w2, x2, y2, z2 = b
    return (w1*w2 - x1*x2 - y1*y2 - z1*z2, w1*x2 + x1*w2 + y1*z2 - z1*y2,
            w1*y2 - x1*z2 + y1*w2 + z1*x2, w1*z2 + x1*y2 - y1*x2 + z1*w2)
def q_axis(k, a):
    v = [0.0, 0.0, 0.0]; v[k] = math.sin(a / 2)
    return (math.cos(a / 2), *v)
with open(f"{tmp}/zxz.csv", "w") as f:
    # ZXZ angles a = 0.3 + 3t, b = t - 0.5 (gimbal lock at t = 0.5), c = 1 - 2t.
    f.write("t,qw,qx,qy,qz\n")
    for k in range(101):
        t = k / 100
        q = qmul(qmul(q_axis(2, 0.3 + 3 * t), q_axis(0, t - 0.5)), q_axis(2, 1 - 2 * t))
        f.write(",".join(repr(x) for x in (t, *q)) + "\n")
def mm(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
def rz(t): c, s = math.cos(t), math.sin(t); return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
def rx(t): c, s = math.cos(t), math.sin(t); return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]
def tz(d): return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]]
def tx(a): return [[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
links = [(math.radians(-30), 35), (math.radians(70), 0), (0, 30)]
with open(f"{tmp}/3c.csv", "w") as f:
    # The paper's robot (tool T_z(50)) along theta = (0.5 + 2t, -1 + 3t, 2.5 + 2t),
    # d = (10 + 20t, 5 sin 3t, 40 - 10t).
    f.write("t,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23\n")
    for k in range(201):
        t = k / 200
        th = [0.5 + 2 * t, -1 + 3 * t, 2.5 + 2 * t]
        ds = [10 + 20 * t, 5 * math.sin(3 * t), 40 - 10 * t]
        m = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
        for i in range(3):
            m = mm(m, mm(mm(rz(th[i]), tz(ds[i])), mm(rx(links[i][0]), tx(links[i][1]))))
        m = mm(m, tz(50))
        f.write(",".join([repr(t)] + [repr(m[i][j]) for i in range(3) for j in range(4)]) + "\n")
PY

$bin series --convention ZXZ --degrees --start 17.188733853924695,-28.64788975654116,57.29577951308232 \
  --input "$tmp/zxz.csv" --output "$tmp/zxz-angles.csv" --plot docs/series_zxz.svg
$bin series --robot crates/dual-euler/examples/paper_3c.toml --degrees \
  --start 28.64788975654116,-57.29577951308232,143.2394487827058,10,0,40 \
  --input "$tmp/3c.csv" --output "$tmp/3c-joints.csv" --plot docs/series_3c.svg
echo "wrote docs/paper_3c.svg docs/series_zxz.svg docs/series_3c.svg"
