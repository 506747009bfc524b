#!/bin/sh
# The README's Quick start demo writes no file outside build/ (build*/ is
# ignored by git, so the checkout stays clean). Runs the demo command of the
# Quick start (the line that runs build/examples/stabilize, after its last
# '&&') in an empty directory whose build/ is the real build directory, then
# checks that nothing but build/ is there and that the plot it announces was
# written under build/.
# usage: check_quickstart.sh README.md BUILD_DIR WORK_DIR
set -eu
readme=$1 build=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmd=$(awk '/^## / { q = ($0 == "## Quick start") } q && /^```sh/ { b = 1; next }
           b && /^```/ { exit } b && /build\/examples\/stabilize/ { print }' "$readme" |
      sed 's/.*&&[[:space:]]*//')
case "$cmd" in
build/examples/stabilize*) ;;
*) echo "FAIL: no 'build/examples/stabilize ...' command in the README's Quick start ('$cmd')"; exit 1 ;;
esac
echo "ok: the Quick start demo command: $cmd"
ln -s "$build" "$work/build"
if ! (cd "$work" && sh -c "$cmd") > "$work.out" 2>&1; then
    echo "FAIL: '$cmd' failed"
    cat "$work.out"
    exit 1
fi
left=$(ls -A "$work" | grep -v '^build$' || true)
if [ -n "$left" ]; then
    echo "FAIL: '$cmd' left files outside build/: $left"
    exit 1
fi
echo "ok: no file outside build/"
plot=$(sed -n 's/^wrote the plot to //p' "$work.out")
case "$plot" in
build/*) [ -s "$work/$plot" ] && echo "ok: the plot is $plot" ||
    { echo "FAIL: $plot announced but not written"; exit 1; } ;;
*) echo "FAIL: the plot went to '$plot', not under build/"; exit 1 ;;
esac
