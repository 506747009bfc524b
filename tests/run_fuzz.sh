#!/bin/sh
# Build the libFuzzer harnesses with clang and run each for a bounded number
# of executions (default 10^6; FUZZ_RUNS overrides, FUZZ_TIME caps seconds,
# FUZZ_SEED picks the random seed, default 1).
# Any crash, sanitizer report or harness assertion fails the script. The
# committed seed corpus in tests/fuzz/corpus/<harness>/ is copied, so runs
# never grow it; crashing inputs land in fuzz-out/ (commit them to
# tests/fuzz/regress/<harness>/ once fixed: the suite replays them).
set -eu
cd "$(dirname "$0")/.."
RUNS=${FUZZ_RUNS:-1000000}
TIME=${FUZZ_TIME:-600}
SEED=${FUZZ_SEED:-1}   # fixed seed: a run is reproducible (given the run count)
BUILD=${FUZZ_BUILD:-build-fuzz}
# clang and its fuzzer/sanitizer runtimes (Debian: clang libclang-rt-dev),
# installed here when missing and we are root on a Debian-like system.
probe=$(mktemp -d)
printf '#include <stdint.h>\n#include <stddef.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' > "$probe/p.c"
if ! ${CC_FUZZ:-clang} -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" 2>/dev/null; then
    if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
        echo "run_fuzz.sh: installing clang and libclang-rt-dev"
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q clang libclang-rt-dev >/dev/null
    else
        echo "run_fuzz.sh: clang with libFuzzer is missing (Debian: apt-get install clang libclang-rt-dev)" >&2
        rm -rf "$probe"; exit 1
    fi
fi
rm -rf "$probe"
CC=${CC_FUZZ:-clang} cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Debug -DROTKIT_FUZZ=ON \
    -DROTKIT_BUILD_TESTS=OFF -DROTKIT_BUILD_EXAMPLES=OFF -DROTKIT_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j2
mkdir -p fuzz-out
status=0
for f in "$BUILD"/tests/fuzz/fuzz_*; do
    [ -x "$f" ] || continue
    name=$(basename "$f")
    work=$(mktemp -d)
    [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/"
    echo "== $name: up to $RUNS runs / ${TIME}s"
    if ! "$f" -seed="$SEED" -runs="$RUNS" -max_total_time="$TIME" -artifact_prefix="fuzz-out/$name-" \
            -print_final_stats=1 -close_fd_mask=2 "$work" > "fuzz-out/$name.log" 2>&1; then
        echo "FAIL: $name (see fuzz-out/$name.log)"; tail -n 30 "fuzz-out/$name.log"; status=1
    else
        grep -E "stat::number_of_executed_units|Done" "fuzz-out/$name.log" | tail -n 2
    fi
    rm -rf "$work"
done
exit $status
