#!/bin/sh
# Install the build tree into a scratch prefix and build a consumer against
# it three ways: CMake find_package (shared and static targets) and
# pkg-config (when pkg-config is there). usage: check_install.sh BUILD_DIR
set -eu
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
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
find_package(rotkit 0.1 REQUIRED)
add_executable(app_shared app.c)
target_link_libraries(app_shared PRIVATE rotkit::rotkit)
add_executable(app_static app.c)
target_link_libraries(app_static PRIVATE rotkit::rotkit_static)
CM
cmake -S "$tmp/app" -B "$tmp/app/b" -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/cfg.log"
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
