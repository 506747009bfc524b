#!/bin/sh
# Run the example programs and the rotkit command under valgrind memcheck:
# any memory error or any leak (of any kind) fails. Installs valgrind on
# Debian (as root) when it is missing. usage: tests/run_valgrind.sh [BUILD]
set -eu
cd "$(dirname "$0")/.."
B=${1:-build}
if ! command -v valgrind >/dev/null 2>&1; then
    if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q valgrind >/dev/null
    else
        echo "run_valgrind.sh: valgrind is missing" >&2; exit 1
    fi
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
data=examples/data/tum-fr1-xyz
VG="valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=all"
fail=0
run() {
    if $VG "$@" > "$tmp/out" 2> "$tmp/err"; then
        echo "ok: valgrind clean: $*"
    else
        echo "FAIL (status $?): valgrind: $*"; tail -n 40 "$tmp/err"; fail=1
    fi
}
# a short piece of the recorded data keeps the slow karcher runs quick
head -n 400 "$data/groundtruth.txt" > "$tmp/short.txt"
# query times inside the keyframes' range (they start 11.4 s into the
# recording; a query file with no time inside the key range is refused)
sed -n '1300,1700p' "$data/groundtruth.txt" > "$tmp/mid.txt"
run "$B/examples/core_tour"
run "$B/examples/stabilize" --in "$tmp/short.txt" --out "$tmp/s.svg"
run "$B/examples/keyframes" --out "$tmp/k.svg"
for m in slerp bezier squad spline; do
    run "$B/examples/rotkit" resample --method $m --rate 50 --omega -o "$tmp/r-$m.txt" "$data/orb-keyframes.txt"
done
run "$B/examples/rotkit" resample --method spline --at "$tmp/mid.txt" -o "$tmp/r-at.txt" "$data/orb-keyframes.txt"
for m in quat svd karcher; do
    run "$B/examples/rotkit" smooth --method $m --width 9 --kernel gaussian -o "$tmp/s-$m.txt" "$tmp/short.txt"
done
for m in karcher quat svd median; do
    run "$B/examples/rotkit" mean --method $m "$tmp/short.txt"
done
run "$B/examples/rotkit" fit --dt 0.05 --lambda 1e-4 --rate 50 --omega -o "$tmp/f.txt" "$tmp/short.txt"
# the dispatched kernels under each forced target (the default run above
# used the best one; src/simd/dispatch.h)
for isa in scalar sse2; do
    export ROTKIT_ISA=$isa
    run "$B/examples/rotkit" resample --method slerp --rate 200 --omega -o "$tmp/r-$isa.txt" "$data/orb-keyframes.txt"
    run "$B/examples/rotkit" resample --method spline --rate 200 -o "$tmp/r2-$isa.txt" "$data/orb-keyframes.txt"
    for m in quat svd karcher; do
        run "$B/examples/rotkit" smooth --method $m --width 5 -o "$tmp/s-$m-$isa.txt" "$tmp/short.txt"
    done
    run "$B/examples/rotkit" mean --method karcher "$tmp/short.txt"
done
unset ROTKIT_ISA
# error paths must be clean too (exit 2 is expected; only valgrind's 99 fails)
printf '0 0 0 0 0 0 0 1\n1 0 0 0 nan 0 0 1\n' > "$tmp/bad.txt"
if $VG "$B/examples/rotkit" smooth --method quat --width 3 -o "$tmp/never.txt" "$tmp/bad.txt" >/dev/null 2>"$tmp/err"; then
    echo "FAIL: bad input accepted"; fail=1
elif [ $? -eq 99 ]; then
    echo "FAIL: valgrind errors on the error path"; tail -n 40 "$tmp/err"; fail=1
else
    echo "ok: valgrind clean on the error path"
fi
exit $fail
