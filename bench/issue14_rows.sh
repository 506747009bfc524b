#!/bin/sh
# The rows of issue 14's target table, in one run: the rotkit_bench modules
# that hold them (ROTKIT_BENCH_ONLY14=1 keeps bench_curve, bench_smooth and
# bench_mean to those rows), the pose curve rows (bench_se3), the SPLINE
# build against scipy's RotationSpline side by side (needs python3 with
# numpy and scipy; skipped otherwise) and, where the test binary is built,
# the SPLINE build's peak memory per key from tests/test_scale (at 10^6 keys).
#
# Usage: sh bench/issue14_rows.sh [BUILD_DIR]   (default: build; configure
# it with -DROTKIT_BUILD_BENCH=ON). Prints to standard output only; writes
# no file. The machines are shared: quote the ratios, which every row
# measures against a baseline timed in the same run.
set -eu
B=${1:-build}
here=$(dirname "$0")
bench="$B/bench/rotkit_bench"
[ -x "$bench" ] || { echo "issue14_rows: no $bench (configure with -DROTKIT_BUILD_BENCH=ON)" >&2; exit 2; }
date -u "+run of %Y-%m-%d %H:%M UTC on $(uname -m), $(nproc 2>/dev/null || echo '?') cores"
for m in =curve =smooth =mean; do
    ROTKIT_BENCH_ONLY14=1 "$bench" --filter "$m"
done
"$bench" --filter =se3
# Context rows of the README's table (other issues' figures, same run).
for m in =smooth_timed =smooth_exp; do
    "$bench" --filter "$m"
done
PY=${PYTHON:-python3}
if "$PY" -c "import numpy, scipy" 2>/dev/null; then
    "$PY" "$here/scipy_spline_build.py" "$B/librotkit.so"
else
    echo "issue14_rows: $PY has no numpy/scipy: SPLINE build vs scipy skipped"
fi
if [ -x "$B/tests/test_scale" ]; then
    ROTKIT_SCALE_MAX=6 CK_RUN_CASE=memory_per_element "$B/tests/test_scale" 2>&1 | grep -E "curve SPLINE" || true
fi
