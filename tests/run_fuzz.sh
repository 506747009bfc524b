#!/bin/sh
# Build the libFuzzer harnesses with clang and run each for a bounded number
# of executions (default 10^6; FUZZ_RUNS overrides, FUZZ_TIME caps seconds,
# FUZZ_SEED picks the random seed, default 1), shared out over the SIMD
# dispatch targets (FUZZ_ISAS).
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
# FUZZ_ISAS: the dispatch targets to fuzz under (default: scalar and sse2,
# plus avx2 where the CPU has AVX2 and FMA; on other machines scalar only)
if [ -z "${FUZZ_ISAS:-}" ]; then
    FUZZ_ISAS=scalar
    case "$(uname -m)" in
        x86_64|amd64)
            FUZZ_ISAS="scalar sse2"
            if grep -q ' avx2' /proc/cpuinfo 2>/dev/null && grep -q ' fma' /proc/cpuinfo 2>/dev/null; then
                FUZZ_ISAS="scalar sse2 avx2"
            fi ;;
    esac
fi
ISAS=$FUZZ_ISAS
n_isa=$(echo $ISAS | wc -w)
ISA_RUNS=$(( (RUNS + n_isa - 1) / n_isa ))
ISA_TIME=$(( (TIME + n_isa - 1) / n_isa ))
status=0
for f in "$BUILD"/tests/fuzz/fuzz_*; do
    [ -x "$f" ] || continue
    name=$(basename "$f")
    work=$(mktemp -d)
    [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/"
    # the runs and the time are shared out over the dispatch targets
    # (src/simd/dispatch.h: ROTKIT_ISA forces one; a target the CPU lacks
    # falls back to the best one it has), each target fuzzed in turn
    for isa in $ISAS; do
        echo "== $name (ROTKIT_ISA=$isa): up to $ISA_RUNS runs / ${ISA_TIME}s"
        log="fuzz-out/$name-$isa.log"
        if ! ROTKIT_ISA=$isa "$f" -seed="$SEED" -runs="$ISA_RUNS" -max_total_time="$ISA_TIME" \
                -artifact_prefix="fuzz-out/$name-$isa-" \
                -print_final_stats=1 -close_fd_mask=2 "$work" > "$log" 2>&1; then
            echo "FAIL: $name under ROTKIT_ISA=$isa (see $log)"; tail -n 30 "$log"; status=1
        else
            grep -E "stat::number_of_executed_units|Done" "$log" | tail -n 2
        fi
    done
    rm -rf "$work"
done
exit $status
