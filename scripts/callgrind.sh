#!/usr/bin/env bash
# Instructions per item of each scalar path, from callgrind: the `callgrind` example runs an op
# over 1024 inputs 10 times; the count of the op minus that of `none`, divided by 10240.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p dual-euler --example callgrind
bin=${CARGO_TARGET_DIR:-target}/release/examples/callgrind
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
base=$(count none)
for op in "$@"; do
  n=$(count "$op")
  echo "$op $(( (n - base) / 10240 ))"
done
