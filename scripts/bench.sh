#!/usr/bin/env bash
# Every benchmark of BENCHMARKS.md, in one command: criterion (ours, glam, nalgebra, the numerical
# 3C solver and the floors), ik-geo (needs cmake; skipped without it), callgrind instruction
# counts, and Python against SciPy (after `bash scripts/test` has made .venv).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench -p dual-euler --bench decompose -- --warm-up-time 1 --measurement-time 3
if command -v cmake > /dev/null; then
  (cd benches/peers && cargo bench --bench peers -- --warm-up-time 1 --measurement-time 3)
else
  echo "ik-geo skipped: install cmake (apt-get install cmake)"
fi
if command -v valgrind > /dev/null; then
  bash scripts/callgrind.sh zxz_matrix xyz_matrix zxz_quaternion glam_zxz_matrix glam_xyz_matrix \
    glam_zxz_quaternion nalgebra_xyz floor_3_atan2 davenport floor_6_atan2 three_c_inverse
fi
if [ -x .venv/bin/python ]; then
  OMP_NUM_THREADS=1 .venv/bin/python scripts/python_bench.py 1000000
fi
