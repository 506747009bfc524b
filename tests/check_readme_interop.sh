#!/bin/sh
# Compile, link and run the README's interop snippets of one kind (each
# block is a complete program that exits 0 when the recipe gives the same
# rotation as rotkit): ```cpp blocks (Eigen) or ```c cglm blocks.
# usage: check_readme_interop.sh README.md FENCE INCLUDE_DIR LIBROTKIT.a COMPILER [FLAGS...]
#   FENCE is the text after ``` on the opening line: "cpp" or "c cglm".
set -eu
readme=$1 fence=$2 inc=$3 lib=$4 cc=$5
shift 5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case $fence in cpp) ext=cpp ;; *) ext=c ;; esac
awk -v dir="$tmp" -v fence="$fence" -v ext="$ext" '
    !inblk && $0 == "```" fence { n++; f = sprintf("%s/snippet%02d.%s", dir, n, ext); inblk = 1; next }
    /^```/ && inblk { inblk = 0; close(f); next }
    inblk { print > f }
' "$readme"
count=0
for f in "$tmp"/snippet*."$ext"; do
    [ -e "$f" ] || continue
    count=$((count + 1))
    if ! "$cc" "$@" -I"$inc" "$f" "$lib" -lm -o "${f%.*}"; then
        echo "FAIL: README $fence snippet $(basename "$f") does not compile"; exit 1
    fi
    if ! "${f%.*}"; then
        echo "FAIL: README $fence snippet $(basename "$f") gives a different rotation"; exit 1
    fi
    echo "ok: README $fence snippet $(basename "$f")"
done
[ "$count" -gt 0 ] || { echo "FAIL: no \`\`\`$fence snippets in $readme"; exit 1; }
echo "ok: $count README $fence snippets compile and agree with rotkit"
