#!/bin/sh
# The Python package's install check (issue 15): in a fresh venv with the
# system's packages (numpy from python3-numpy), the README's install command
# with no index (offline), then `import rotkit` from / with no environment
# variable, a call, and the bundled library is the one loaded.
# usage: sh tests/check_python_install.sh [python3]   (from the repository)
set -eu
py=${1:-/usr/bin/python3}
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" -m venv --system-site-packages "$tmp/venv"
(cd "$src" && env -u ROTKIT_LIBRARY PIP_NO_INDEX=1 "$tmp/venv/bin/pip" install --no-index ./python) \
    > "$tmp/pip.log" 2>&1 || { cat "$tmp/pip.log"; echo "FAIL: pip install --no-index ./python"; exit 1; }
cd /
env -u ROTKIT_LIBRARY -u PYTHONPATH "$tmp/venv/bin/python" -c '
import os, rotkit
lib = rotkit.library_path()
assert lib == os.path.join(os.path.dirname(rotkit.__file__), "librotkit.so"), lib
assert lib.startswith(os.environ.get("VIRTUAL_ENV", "") or "'"$tmp"'"), lib
q = rotkit.slerp([0, 0, 0, 1.0], [0, 0, 1.0, 0], 0.5)
assert abs(q[2] - 0.5 ** 0.5) < 1e-15, q
print("ok: import rotkit from / in a fresh venv:", rotkit.version(), lib)
'
