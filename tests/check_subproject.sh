#!/bin/sh
# rotkit as a subproject: a parent project add_subdirectory()s the source
# tree and links a consumer. rotkit must set nothing global there: no
# CMAKE_C_STANDARD/EXTENSIONS, no build type, no directory-wide options; its
# tests, examples and benchmark are not configured and the rotkit command
# is not installed.
# usage: check_subproject.sh SOURCE_DIR CC [GENERATOR]
set -eu
src=$1 cc=$2 gen=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/parent"
cat > "$tmp/parent/app.c" <<'C'
#include <rotkit.h>
int main(void)
{
    rot_quat q = {0, 0, 0, 2}, u;
    return rot_quat_normalize(&q, &u) == ROT_OK && u.w == 1.0 ? 0 : 1;
}
C
cat > "$tmp/parent/CMakeLists.txt" <<CM
cmake_minimum_required(VERSION 3.16)
project(parent C)
add_subdirectory("$src" rotkit)
set(bad "")
foreach(v CMAKE_C_STANDARD CMAKE_C_STANDARD_REQUIRED CMAKE_C_EXTENSIONS CMAKE_BUILD_TYPE)
  if(NOT "\${\${v}}" STREQUAL "")
    list(APPEND bad "\${v}=\${\${v}}")
  endif()
endforeach()
foreach(t stabilize core_tour keyframes rotkit_cli rotkit_bench test_quat test_scale)
  if(TARGET \${t})
    list(APPEND bad "target \${t} configured")
  endif()
endforeach()
foreach(o ROTKIT_BUILD_TESTS ROTKIT_BUILD_EXAMPLES ROTKIT_BUILD_BENCH ROTKIT_INSTALL_CLI)
  if(\${o})
    list(APPEND bad "\${o}=ON")
  endif()
endforeach()
get_directory_property(opts COMPILE_OPTIONS)
get_directory_property(defs COMPILE_DEFINITIONS)
get_directory_property(incs INCLUDE_DIRECTORIES)
if(opts OR defs OR incs)
  list(APPEND bad "directory properties: \${opts} \${defs} \${incs}")
endif()
if(NOT TARGET rotkit::rotkit OR NOT TARGET rotkit::rotkit_static)
  list(APPEND bad "rotkit::rotkit / rotkit::rotkit_static missing")
endif()
if(bad)
  message(FATAL_ERROR "rotkit as a subproject changed the parent: \${bad}")
endif()
add_executable(consumer app.c)
target_link_libraries(consumer PRIVATE rotkit::rotkit_static)
CM
# A clean environment: no build type or flags from outside.
unset CMAKE_BUILD_TYPE CFLAGS 2>/dev/null || true
if [ -n "$gen" ]; then
    CC=$cc cmake -S "$tmp/parent" -B "$tmp/b" -G "$gen" > "$tmp/cfg.log" 2>&1 || { cat "$tmp/cfg.log"; echo "FAIL: parent configure"; exit 1; }
else
    CC=$cc cmake -S "$tmp/parent" -B "$tmp/b" > "$tmp/cfg.log" 2>&1 || { cat "$tmp/cfg.log"; echo "FAIL: parent configure"; exit 1; }
fi
grep 'rotkit' "$tmp/cfg.log" | head -n 3
echo "ok: parent configured; nothing global set, no tests/examples/bench targets"
# Only the consumer (and the static library under it) is built.
cmake --build "$tmp/b" --target consumer > "$tmp/build.log" 2>&1 || { tail -n 40 "$tmp/build.log"; echo "FAIL: consumer build"; exit 1; }
"$tmp/b/consumer" || { echo "FAIL: consumer exits non-zero"; exit 1; }
echo "ok: consumer built against rotkit::rotkit_static and runs"
