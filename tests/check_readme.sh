#!/bin/sh
# Compile, link and run every ```c block of README.md (each is a complete
# program), so the README's C snippets never rot.
# usage: check_readme.sh README.md INCLUDE_DIR LIBROTKIT.a CC
set -eu
readme=$1 inc=$2 lib=$3 cc=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
awk -v dir="$tmp" '
    /^```c[[:space:]]*$/ { n++; f = sprintf("%s/snippet%02d.c", dir, n); inblk = 1; next }
    /^```/ && inblk { inblk = 0; close(f); next }
    inblk { print > f }
' "$readme"
count=0
for f in "$tmp"/snippet*.c; do
    [ -e "$f" ] || continue
    count=$((count + 1))
    if ! "$cc" -std=c11 -Wall -Wextra -Werror -I"$inc" -I"$tmp" "$f" "$lib" -lm -o "${f%.c}"; then
        echo "FAIL: README snippet $(basename "$f") does not compile"; exit 1
    fi
    if ! (cd "$tmp" && "${f%.c}" > "${f%.c}.out"); then
        echo "FAIL: README snippet $(basename "$f") exits non-zero"; cat "${f%.c}.out"; exit 1
    fi
    echo "ok: snippet $(basename "$f"): $(head -c 200 "${f%.c}.out" | tr '\n' ' ')"
done
[ "$count" -gt 0 ] || { echo "FAIL: no C snippets found in $readme"; exit 1; }
echo "ok: $count README C snippets compile and run"
