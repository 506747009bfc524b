#!/bin/sh
# Build rotkit and run the whole test suite (the README's second command),
# the slow tests too (label slow: test_scale). CI step 1 runs this.
# Environment: BUILD (build directory, default build), CMAKE_ARGS (extra
# configure arguments, e.g. -DROTKIT_WERROR=ON), CTEST_ARGS (extra ctest
# arguments, e.g. -LE slow).
# On a fresh Debian/Ubuntu machine (as root) it installs the Check framework
# first when it is missing; nothing else is needed beyond a C compiler and
# CMake.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}

have_check() {
    for d in /usr/include /usr/local/include; do
        [ -f "$d/check.h" ] && return 0
    done
    return 1
}

if ! have_check; then
    if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
        echo "tests/run.sh: installing the Check test framework (apt-get install check pkg-config)"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -q >/dev/null
        apt-get install -y -q check pkg-config >/dev/null
    else
        echo "tests/run.sh: the Check framework is missing; install it (Debian: apt-get install check pkg-config)" >&2
        exit 1
    fi
fi

# shellcheck disable=SC2086 # CMAKE_ARGS and CTEST_ARGS are word lists
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
cmake --build "$BUILD" -j "$(nproc 2>/dev/null || echo 2)"
# shellcheck disable=SC2086
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" ${CTEST_ARGS:-}
