#!/bin/sh
# The library refuses -ffast-math (src/fpenv.h): compiling a library source
# with it must FAIL, with an error that names fast-math. The same for
# -ffinite-math-only. A control compile without the flag must succeed (so
# a failure is the #error, not a broken command line).
# usage: check_fastmath.sh CC SOURCE_DIR
set -eu
cc=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
compile() { "$cc" -std=c11 -I"$src/include" -I"$src/src" "$@" -c "$src/src/quat.c" -o "$tmp/quat.o"; }

if compile > "$tmp/ctl.log" 2>&1; then
    echo "ok: src/quat.c compiles without -ffast-math"
else
    echo "FAIL: control compile of src/quat.c fails:"; cat "$tmp/ctl.log"; exit 1
fi
for flag in -ffast-math -ffinite-math-only; do
    if compile "$flag" > "$tmp/fm.log" 2>&1; then
        echo "FAIL: src/quat.c compiles with $flag (it must be refused)"; fail=1
    elif grep -q 'fast-math' "$tmp/fm.log"; then
        echo "ok: $flag refused: $(grep -m 1 'error' "$tmp/fm.log" | cut -c 1-160)"
    else
        echo "FAIL: $flag fails, but not with the fast-math #error:"; cat "$tmp/fm.log"; fail=1
    fi
done
exit $fail
