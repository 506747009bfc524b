#!/bin/sh
# Install the build tree into a scratch prefix and build a consumer against
# it three ways: CMake find_package (shared and static targets) and
# pkg-config (when pkg-config is there). The installed CMake files must name
# libraries portably: no absolute paths (e.g. /usr/lib/.../libm.so) in
# rotkitTargets*.cmake, whose only paths are relative to ${_IMPORT_PREFIX}.
# usage: check_install.sh BUILD_DIR [VERSION]
set -eu
build=$1
version=${2:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"

targets=$(find "$tmp/prefix" -name 'rotkitTargets*.cmake')
[ -n "$targets" ] || { echo "FAIL: no rotkitTargets*.cmake installed"; exit 1; }
# In the target properties (INTERFACE_*, IMPORTED_*), a value or list
# element starting with "/" (or a drive letter) is an absolute path; the
# installed files are found through ${_IMPORT_PREFIX}, libraries by name.
# shellcheck disable=SC2086
abs=$(grep -E '^[[:space:]]*(INTERFACE_|IMPORTED_)' $targets | grep -E '("|;)(/|[A-Za-z]:/)' || true)
if [ -n "$abs" ]; then
    echo "FAIL: absolute paths in the installed CMake targets (not relocatable):"; echo "$abs"; exit 1
fi
# shellcheck disable=SC2086
grep -h 'INTERFACE_LINK_LIBRARIES' $targets | sed 's/^ */  /'
# shellcheck disable=SC2086
grep -q 'INTERFACE_COMPILE_DEFINITIONS "ROT_STATIC"' $targets ||
    { echo "FAIL: rotkit::rotkit_static does not carry ROT_STATIC"; exit 1; }
echo "ok: rotkitTargets*.cmake: no absolute paths; rotkit_static carries ROT_STATIC"
if [ -n "$version" ]; then
    so=$(find "$tmp/prefix" -name "librotkit.so.*" | sort | head -n 1)
    if [ -n "$so" ] && command -v objdump >/dev/null 2>&1; then
        soname=$(objdump -p "$so" | awk '$1 == "SONAME" {print $2}')
        major=${version%%.*} rest=${version#*.} minor=${rest%%.*}
        if [ "$major" = 0 ]; then want=librotkit.so.$major.$minor; else want=librotkit.so.$major; fi
        [ "$soname" = "$want" ] || { echo "FAIL: soname $soname, expected $want"; exit 1; }
        echo "ok: soname $soname"
    fi
fi
mkdir "$tmp/app"
cat > "$tmp/app/app.c" <<'C'
#include <stdio.h>
#include <rotkit.h>
int main(void)
{
    rot_quat q = {0, 0, 0, 2}, u;
    if (rot_quat_normalize(&q, &u) != ROT_OK || u.w != 1.0)
        return 1;
    printf("rotkit %s\n", rot_version_string());
    return rot_version() == ROT_VERSION_NUMBER ? 0 : 1;
}
C
cat > "$tmp/app/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.16)
project(consumer C)
find_package(rotkit ${ROTKIT_WANT} REQUIRED)
add_executable(app_shared app.c)
target_link_libraries(app_shared PRIVATE rotkit::rotkit)
add_executable(app_static app.c)
target_link_libraries(app_static PRIVATE rotkit::rotkit_static)
CM
cmake -S "$tmp/app" -B "$tmp/app/b" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DROTKIT_WANT="${version:-0.2}" > "$tmp/cfg.log"
cmake --build "$tmp/app/b" > "$tmp/build.log"
libdir=$(dirname "$(find "$tmp/prefix" -name 'librotkit.so' | head -n 1)")
LD_LIBRARY_PATH=$libdir "$tmp/app/b/app_shared"
"$tmp/app/b/app_static"
echo "ok: find_package(rotkit) shared and static"
if command -v pkg-config >/dev/null 2>&1; then
    pc=$(dirname "$(find "$tmp/prefix" -name rotkit.pc | head -n 1)")
    # shellcheck disable=SC2046
    cc "$tmp/app/app.c" $(PKG_CONFIG_PATH=$pc pkg-config --cflags --libs rotkit) -lm -o "$tmp/app/pc"
    LD_LIBRARY_PATH=$libdir "$tmp/app/pc"
    echo "ok: pkg-config rotkit (relocated prefix)"
fi
