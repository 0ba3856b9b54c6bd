#!/bin/sh
# Peak resident memory of long headless runs, reported (not asserted).
#
#   benches/peak_memory.sh [TRIALS]      (default 10000)
#
# Builds the release CLI without graphics and runs, under /usr/bin/time -v (Debian package
# `time`):
#   run --trials TRIALS --json FILE
#   run --trials TRIALS --csv DIR       (≈ 0.8 MB of CSV per trial at dt = 1 ms, removed after)
#   run --dt 1.44e-6 --trials 3         (the finest step the memory check accepts at T = 2 s)
#   variability --cases 8 --trials TRIALS  (each case keeps only its first and last records)
# and prints the maximum resident set size of each. The targets: ≤ 100 MB for the first two,
# ≤ 1 GB for the third, ≤ 200 MB for variability.
set -eu

trials=${1:-10000}
root=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -x /usr/bin/time ]; then
    echo "needs /usr/bin/time (apt-get install time)" >&2
    exit 1
fi

cargo build --release --no-default-features --manifest-path "$root/Cargo.toml" >&2
target_dir=${CARGO_TARGET_DIR:-$root/target}
bin="$target_dir/release/bernstein"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

peak() {
    label=$1
    shift
    /usr/bin/time -v "$bin" "$@" >/dev/null 2>"$work/time.txt" || {
        tail -n 30 "$work/time.txt" >&2
        exit 1
    }
    kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/time.txt")
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/time.txt")
    awk -v l="$label" -v kb="$kb" -v w="$wall" \
        'BEGIN { printf "%-36s peak RSS %7.1f MiB  wall %s\n", l, kb / 1024, w }'
}

peak "run --trials $trials --json" run --trials "$trials" --json "$work/out.json"
peak "run --trials $trials --csv" run --trials "$trials" --csv "$work/csv"
rm -rf "$work/csv"
peak "run --dt 1.44e-6 --trials 3" run --dt 1.44e-6 --trials 3
peak "variability --cases 8 --trials $trials" variability --cases 8 --trials "$trials" --json "$work/var.json"
