# cli_lib.sh -- the helpers the command's test scripts share (sourced by
# tests/cli_test.sh, cli_io_test.sh and cli_smooth_test.sh; plain POSIX sh).
# Each check prints one line; `fails` counts the failed ones.
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }

# run NAME EXPECTED_STATUS CMD...: runs CMD with stdout in NAME.out and stderr
# in NAME.err, checks the exit status.
run() {
    name=$1
    want=$2
    shift 2
    "$@" >"$name.out" 2>"$name.err"
    got=$?
    if [ "$got" -eq "$want" ]; then
        pass "$name (exit $got)"
        return 0
    fi
    fail "$name: exit $got, expected $want"
    sed 's/^/     | /' "$name.err" | head -5
    return 1
}

# expect_err NAME PATTERN: NAME.err contains PATTERN (a fixed string)
expect_err() {
    if grep -F -q -- "$2" "$1.err"; then pass "$1 says '$2'"; else
        fail "$1: stderr lacks '$2'"
        sed 's/^/     | /' "$1.err" | head -5
    fi
}
