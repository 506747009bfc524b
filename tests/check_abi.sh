#!/bin/sh
# ABI hygiene of the built library and its header.
# usage: check_abi.sh LIB.so HEADER_DIR CC [CXX]
#  1. the shared library exports only rot_ symbols (functions and data);
#  2. the header compiles as C11 and (if a C++ compiler is given) as C++;
#  3. the header preprocessed with ROT_API defined empty and ROT_NO_INCLUDES
#     is a plain declaration list (what cffi.cdef() reads): no '#' lines,
#     no function bodies, and it compiles with only size_t predeclared;
#  4. ROT_VERSION_* in the header match rot_version() of the library;
#  5. (when ROTKIT_PROJECT_VERSION is set: the build's project VERSION) they
#     match the version CMake builds and packages (soname, rotkitConfigVersion).
set -eu
lib=$1 inc=$2 cc=$3 cxx=${4:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

bad=$(nm -D --defined-only "$lib" | awk '$2 ~ /^[TDBRVW]$/ {print $3}' | grep -v '^rot_' || true)
if [ -n "$bad" ]; then
    echo "FAIL: exported symbols without the rot_ prefix:"; echo "$bad"; fail=1
else
    echo "ok: $(nm -D --defined-only "$lib" | awk '$2 ~ /^[TDBRVW]$/' | wc -l) exported symbols, all rot_"
fi

printf '#include "rotkit.h"\nint main(void){return rot_version() > 0 ? 0 : 1;}\n' > "$tmp/c.c"
if "$cc" -std=c11 -Wall -Wextra -Wpedantic -Werror -I"$inc" -c "$tmp/c.c" -o "$tmp/c.o"; then
    echo "ok: header compiles as C11"
else
    echo "FAIL: header does not compile as C11"; fail=1
fi
if [ -n "$cxx" ]; then
    printf '#include "rotkit.h"\nint main(){ rot_quat q{0,0,0,1}; rot_quat o; rot_quat_mul(&q,&q,&o); return rot_version() > 0 ? 0 : 1; }\n' > "$tmp/cxx.cpp"
    if "$cxx" -std=c++11 -Wall -Wextra -Wpedantic -Werror -I"$inc" -c "$tmp/cxx.cpp" -o "$tmp/cxx.o"; then
        echo "ok: header compiles as C++11"
    else
        echo "FAIL: header does not compile as C++"; fail=1
    fi
fi

"$cc" -E -P -DROT_API= -DROT_NO_INCLUDES "$inc/rotkit.h" > "$tmp/cdef.h"
if grep -q '^[[:space:]]*#' "$tmp/cdef.h"; then
    echo "FAIL: preprocessed header still has directives"; fail=1
elif grep -q '{[^}]*;[^}]*}[[:space:]]*$' "$tmp/cdef.h" && grep -Eq '\)[[:space:]]*\{' "$tmp/cdef.h"; then
    echo "FAIL: preprocessed header contains function bodies"; fail=1
else
    { printf 'typedef __SIZE_TYPE__ size_t;\n'; cat "$tmp/cdef.h"; } > "$tmp/cdef.c"
    if "$cc" -std=c11 -fsyntax-only -Wall -Werror "$tmp/cdef.c"; then
        echo "ok: cdef-style declaration list ($(grep -c ';' "$tmp/cdef.h") declarations)"
    else
        echo "FAIL: cdef-style declaration list does not compile"; fail=1
    fi
fi

printf '#include <stdio.h>\n#include "rotkit.h"\nint main(void){ int v = rot_version(); printf("%%d\\n", v); return v == ROT_VERSION_NUMBER && v == ROT_VERSION_MAJOR*10000 + ROT_VERSION_MINOR*100 + ROT_VERSION_PATCH ? 0 : 1; }\n' > "$tmp/v.c"
if "$cc" -I"$inc" "$tmp/v.c" "$lib" -o "$tmp/v" -lm && LD_LIBRARY_PATH=$(dirname "$lib") "$tmp/v" >/dev/null; then
    echo "ok: ROT_VERSION_* match rot_version()"
else
    echo "FAIL: version macros and rot_version() disagree"; fail=1
fi
if [ -n "${ROTKIT_PROJECT_VERSION:-}" ] && [ -x "$tmp/v" ]; then
    pmaj=${ROTKIT_PROJECT_VERSION%%.*} rest=${ROTKIT_PROJECT_VERSION#*.}
    pmin=${rest%%.*} ppat=${rest#*.}
    want=$((pmaj * 10000 + pmin * 100 + ppat))
    got=$(LD_LIBRARY_PATH=$(dirname "$lib") "$tmp/v" || true)
    if [ "$got" = "$want" ]; then
        echo "ok: ROT_VERSION_NUMBER $got matches the project version $ROTKIT_PROJECT_VERSION"
    else
        echo "FAIL: header/library version $got, but CMake's project version is $ROTKIT_PROJECT_VERSION ($want)"; fail=1
    fi
fi
exit $fail
