#!/bin/sh
# cli_io_test.sh -- the rotkit command's file handling and resample on real
# recorded files (issue 11): -o on devices, FIFOs, symlinks, modes and
# signals; --at in any order and either unit; --duplicates; --max-gap;
# CSV headers; TUM extra columns; exact decimal --rate times; exit codes,
# one-line errors, the output cap and the progress line.
# Usage: cli_io_test.sh ROTKIT DATA_DIR TEST_DATA_DIR WORK_DIR
#   ROTKIT         the rotkit executable
#   DATA_DIR       examples/data/tum-fr1-xyz
#   TEST_DATA_DIR  tests/data (fr1xyz_dups_gap.txt)
#   WORK_DIR       a scratch directory (created, emptied)
# Plain POSIX sh + awk (python3 only to give SIGINT/SIGHUP back their
# default action in a background job; `script` for a terminal). Reference
# values are computed here from the input text (integer arithmetic on the
# decimal digits, closed forms), never by rotkit. Prints one line per check
# and exits 1 if any failed.
set -u
R=$1
D=$2
TD=$3
W=$4
abs() { case $1 in /*) echo "$1" ;; *) echo "$(pwd)/$1" ;; esac; }
R=$(abs "$R")
D=$(abs "$D")
TD=$(abs "$TD")
rm -rf "$W"
mkdir -p "$W" || exit 1
# (sourced before the cd: $0 may be a relative path)
. "$(dirname "$0")/cli_lib.sh" # fails, pass, fail, run, expect_err
cd "$W" || exit 1
GT=$D/groundtruth.txt
EST=$D/rgbdslam-estimate.txt
ORB=$D/orb-keyframes.txt
DUPS=$TD/fr1xyz_dups_gap.txt
check() { # check NAME CONDITION-COMMAND...
    name=$1
    shift
    if "$@"; then pass "$name"; else fail "$name"; fi
}

datalines() { grep -v '^[[:space:]]*#' "$1" | grep -c -v '^[[:space:]]*$'; }

expect_no_err() {
    if grep -F -q -- "$2" "$1.err"; then
        fail "$1: stderr has '$2'"
        sed 's/^/     | /' "$1.err" | head -5
    else pass "$1 does not say '$2'"; fi
}
one_line() {
    n=$(wc -l <"$1.err")
    [ "$n" -eq 1 ] && pass "$1: one error line" || {
        fail "$1: $n error lines"
        sed 's/^/     | /' "$1.err" | head -5
    }
}
no_tmp() { # no_tmp NAME DIR...: no temporary file left in the directories
    name=$1
    shift
    left=$(ls -a "$@" | grep -c '\.tmp-')
    [ "$left" -eq 0 ] && pass "$name: no temporary left" || fail "$name: $left temporaries left"
}
modes() { ls -ln "$1" | awk '{ print $1 }' | cut -c1-10; }
owner() { ls -ln "$1" | awk '{ print $3 ":" $4 }'; }

# the reference output every -o target must receive
"$R" resample --rate 20 "$GT" >ref.out 2>/dev/null
[ -s ref.out ] && pass "reference output" || fail "reference output"

# ---- -o: devices, FIFOs, descriptors, symlinks, modes ---------------------
if [ "$(id -u)" -eq 0 ] && mknod "$W/null" c 1 3 2>/dev/null; then
    run o_chardev 0 "$R" resample --rate 20 -o "$W/null" "$GT"
    check "o_chardev: still a character device" test -c "$W/null"
    check "o_chardev: nothing readable from it" test ! -s "$W/null"
    no_tmp o_chardev "$W"
else
    echo "skip o_chardev: needs root to mknod a character device"
fi
mkfifo fifo || fail "mkfifo"
# (a time limit, so that a command that never opens the FIFO fails the
# check instead of hanging the test)
if command -v timeout >/dev/null 2>&1; then timeout 60 cat fifo >fifo.got & else cat fifo >fifo.got & fi
reader=$!
run o_fifo 0 "$R" resample --rate 20 -o fifo "$GT"
wait "$reader"
check "o_fifo: still a FIFO" test -p fifo
check "o_fifo: the reader got the output" cmp -s fifo.got ref.out
no_tmp o_fifo .

run o_stdout 0 "$R" resample --rate 20 -o /dev/stdout "$GT"
check "o_stdout: to a file" cmp -s o_stdout.out ref.out
"$R" resample --rate 20 -o /dev/stdout "$GT" 2>/dev/null | cat >o_stdout_pipe.out
check "o_stdout: to a pipe" cmp -s o_stdout_pipe.out ref.out
echo first >o_append.out
"$R" resample --rate 20 -o /dev/stdout "$GT" >>o_append.out 2>/dev/null
{ echo first; cat ref.out; } >o_append.want
check "o_stdout: >> keeps appending" cmp -s o_append.out o_append.want
"$R" resample --rate 20 -o /dev/fd/3 "$GT" 3>o_fd3.out 2>/dev/null
check "o_fd: /dev/fd/3" cmp -s o_fd3.out ref.out
no_tmp o_stdout . /dev

echo old >target.txt
ln -s target.txt link.txt
run o_symlink 0 "$R" resample --rate 20 -o link.txt "$GT"
check "o_symlink: the link stays a link" test -L link.txt
check "o_symlink: to the same target" test "$(ls -l link.txt | sed 's/.* -> //')" = target.txt
check "o_symlink: the target has the output" cmp -s target.txt ref.out
ln -s link.txt link2.txt
echo old >target.txt
run o_symlink_chain 0 "$R" resample --rate 20 -o link2.txt "$GT"
check "o_symlink_chain: links stay" test -L link2.txt -a -L link.txt
check "o_symlink_chain: the final target has the output" cmp -s target.txt ref.out
mkdir sub
echo old >sub/t.txt
ln -s t.txt sub/rel.txt
ln -s sub/rel.txt up.txt
run o_symlink_dir 0 "$R" resample --rate 20 -o up.txt "$GT"
check "o_symlink_dir: relative links resolved from their directory" cmp -s sub/t.txt ref.out
check "o_symlink_dir: links stay" test -L up.txt -a -L sub/rel.txt
ln -s new-target.txt dangling.txt
run o_dangling 0 "$R" resample --rate 20 -o dangling.txt "$GT"
check "o_dangling: the link stays" test -L dangling.txt
check "o_dangling: its target is created" cmp -s new-target.txt ref.out
no_tmp o_symlink . sub

echo old >m600.txt
chmod 600 m600.txt
run o_mode600 0 "$R" resample --rate 20 -o m600.txt "$GT"
check "o_mode600: mode stays 600 ($(modes m600.txt))" test "$(modes m600.txt)" = "-rw-------"
check "o_mode600: replaced" cmp -s m600.txt ref.out
echo old >m751.txt
chmod 751 m751.txt
run o_mode751 0 "$R" resample --rate 20 -o m751.txt "$GT"
check "o_mode751: mode stays 751 ($(modes m751.txt))" test "$(modes m751.txt)" = "-rwxr-x--x"
(umask 027 && "$R" resample --rate 20 -o new027.txt "$GT" 2>/dev/null)
check "o_new: 0666 & ~umask 027 ($(modes new027.txt))" test "$(modes new027.txt)" = "-rw-r-----"
(umask 022 && "$R" resample --rate 20 -o new022.txt "$GT" 2>/dev/null)
check "o_new: 0666 & ~umask 022 ($(modes new022.txt))" test "$(modes new022.txt)" = "-rw-r--r--"
if [ "$(id -u)" -eq 0 ]; then
    echo old >owned.txt
    chown 65534:65534 owned.txt && chmod 640 owned.txt
    run o_owner 0 "$R" resample --rate 20 -o owned.txt "$GT"
    check "o_owner: owner kept ($(owner owned.txt))" test "$(owner owned.txt)" = "65534:65534"
    check "o_owner: mode kept" test "$(modes owned.txt)" = "-rw-r-----"
else
    echo "skip o_owner: needs root to give a file to another user"
fi
mkdir adir
run o_dir 1 "$R" resample --rate 20 -o adir "$GT" && expect_err o_dir "adir"
check "o_dir: still a directory" test -d adir
no_tmp o_mode .

# ---- -o: SIGTERM, SIGINT, SIGHUP remove the temporary ---------------------
# A long run (--rate 2e5 over 30 s: 6e6 samples, many seconds) into an
# existing file, signalled once its temporary exists.
sigdfl() { # run CMD with SIGINT and SIGHUP at their default action (exec:
    # the background job's pid is the command's)
    exec python3 -c 'import os, signal, sys
for s in (signal.SIGINT, signal.SIGHUP, signal.SIGTERM):
    signal.signal(s, signal.SIG_DFL)
os.execv(sys.argv[1], sys.argv[1:])' "$@"
}
have_py=0
python3 -c 'import os, signal' 2>/dev/null && have_py=1
for sig in TERM INT HUP; do
    if [ $have_py -eq 0 ] && [ $sig != TERM ]; then
        echo "skip signal_$sig: needs python3 to reset the signal in a background job"
        continue
    fi
    echo precious >"sig_$sig.txt"
    if [ $have_py -eq 1 ]; then
        sigdfl "$R" resample --rate 2e5 --max-gap inf -o "sig_$sig.txt" "$GT" 2>/dev/null &
    else
        "$R" resample --rate 2e5 --max-gap inf -o "sig_$sig.txt" "$GT" 2>/dev/null &
    fi
    pid=$!
    k=0
    while [ $k -lt 50 ] && ! ls | grep -q "^sig_$sig.txt.tmp-"; do
        sleep 0.1
        k=$((k + 1))
    done
    sleep 0.3
    ls | grep -q "^sig_$sig.txt.tmp-" && pass "signal_$sig: the temporary exists while running" ||
        fail "signal_$sig: no temporary seen while running"
    kill -s $sig $pid
    k=0
    while [ $k -lt 50 ] && kill -0 $pid 2>/dev/null; do
        sleep 0.1
        k=$((k + 1))
    done
    kill -0 $pid 2>/dev/null && kill -s KILL $pid # (ignored the signal: a failure below)
    wait $pid
    st=$?
    case $sig in TERM) want=143 ;; INT) want=130 ;; HUP) want=129 ;; esac
    [ $st -eq $want ] && pass "signal_$sig: died of the signal (status $st)" ||
        fail "signal_$sig: status $st, expected $want"
    [ "$(cat "sig_$sig.txt")" = precious ] && pass "signal_$sig: OUT untouched" ||
        fail "signal_$sig: OUT changed"
    no_tmp "signal_$sig" .
done

# ---- --at: the file's order, repeats, either unit ------------------------
# three ground-truth times, unsorted and one repeated; each answer must be
# the one of a query of that time alone
awk '!/^#/ { n++; if (n == 1500 || n == 700 || n == 2100) print $1 }' "$GT" >at3.txt
t700=$(sed -n 1p at3.txt)
t1500=$(sed -n 2p at3.txt)
t2100=$(sed -n 3p at3.txt)
printf '%s\n%s\n%s\n%s\n' "$t2100" "$t700" "$t2100" "$t1500" >at_unsorted.txt
run at_unsorted 0 "$R" resample --at at_unsorted.txt "$EST"
for t in "$t700" "$t1500" "$t2100"; do
    echo "$t" >"at_one.txt"
    "$R" resample --at at_one.txt "$EST" 2>/dev/null | grep -v '^#' >"at_one_$t.out"
done
cat "at_one_$t2100.out" "at_one_$t700.out" "at_one_$t2100.out" "at_one_$t1500.out" >at_unsorted.want
grep -v '^#' at_unsorted.out >at_unsorted.got
check "at_unsorted: answered in the file's order, repeats repeated" cmp -s at_unsorted.got at_unsorted.want
# a query file with duplicate and cut-out times (the issue's first job)
run at_dups 0 "$R" resample --at "$DUPS" "$GT"
awk '!/^#/ { print $1 }' "$DUPS" >at_dups.want
awk '!/^#/ { print $1 }' at_dups.out >at_dups.got
check "at_dups: every query time answered, in order, repeats kept" cmp -s at_dups.got at_dups.want

# EuRoC nanoseconds made from the TUM text by string operations (exact)
tum2ns() {
    awk '/^#/ { next } { split($1, p, "."); f = p[2]; while (length(f) < 9) f = f "0"
         printf "%s%s,%s,%s,%s,%s,%s,%s,%s\n", p[1], f, $2, $3, $4, $8, $5, $6, $7 }' "$1"
}
tum2ns "$GT" >gt_ns.csv
tum2ns "$EST" >est_ns.csv
# TUM keys, nanosecond queries = TUM keys, second queries (times printed as
# nanoseconds in both, so the texts compare)
run at_ns 0 "$R" resample --at gt_ns.csv --at-format euroc --out-format euroc "$EST"
run at_s 0 "$R" resample --at "$GT" --out-format euroc "$EST"
check "at_ns: ns queries against TUM keys = second queries" cmp -s at_ns.out at_s.out
[ "$(datalines at_ns.out)" -gt 2000 ] && pass "at_ns: $(datalines at_ns.out) samples" || fail "at_ns: $(datalines at_ns.out) samples"
# EuRoC keys, second queries = EuRoC keys, nanosecond queries
run at_s_ns 0 "$R" resample --format euroc --at "$GT" --at-format tum est_ns.csv
run at_ns_ns 0 "$R" resample --format euroc --at gt_ns.csv est_ns.csv
check "at_s_ns: second queries against EuRoC keys = ns queries" cmp -s at_s_ns.out at_ns_ns.out
# the same poses as with TUM keys (the keys are the same numbers)
# (to the rounding of the key times: TUM seconds are doubles near 1.3e9,
# 0.2 us apart, EuRoC keys exact nanosecond differences)
awk -F, 'NR == FNR { if (!/^#/) { k++; for (i = 1; i <= 8; i++) v[k, i] = $i } next }
     !/^#/ { j++; if ($1 != v[j, 1]) bad = 1
             for (i = 2; i <= 8; i++) { d = $i - v[j, i]; if (d > 1e-6 || d < -1e-6) bad = 1 } }
     END { exit bad || j != k || k == 0 }' at_s.out at_ns_ns.out &&
    pass "at_units: EuRoC keys give the poses TUM keys give" || fail "at_units: EuRoC keys give the poses TUM keys give"
# nanoseconds read as seconds: no overlap, exit 2 with the unit hint
run at_unit_hint 2 "$R" resample --at gt_ns.csv "$EST" && expect_err at_unit_hint "10^9" &&
    expect_err at_unit_hint "nanoseconds" && one_line at_unit_hint
run at_unit_clamp 2 "$R" resample --at gt_ns.csv --outside clamp "$EST"
check "at_unit_clamp: no output" test ! -s at_unit_clamp.out
# a second file in seconds read as nanoseconds (integer seconds)
awk '!/^#/ { split($1, p, "."); print p[1] }' "$GT" | uniq >gt_int_s.txt
run at_unit_hint2 2 "$R" resample --format euroc --at gt_int_s.txt est_ns.csv &&
    expect_err at_unit_hint2 "10^9"
# no overlap without a unit factor: no hint
awk '!/^#/ { printf "%.4f\n", $1 + 1000 }' "$GT" >gt_later.txt
run at_no_overlap 2 "$R" resample --at gt_later.txt "$EST" && expect_err at_no_overlap "none of the" &&
    expect_no_err at_no_overlap "10^9"
run at_missing 1 "$R" resample --at no-such-file.txt "$EST"

# ---- --duplicates -----------------------------------------------------------
# the first repeated time of the test file, found here from the text
awk '!/^#/ { if ($1 == prev) { print pl; print NR; exit } prev = $1; pl = NR }' "$DUPS" >dupline.txt
l1=$(sed -n 1p dupline.txt)
l2=$(sed -n 2p dupline.txt)
run dup_default 2 "$R" resample --rate 10 "$DUPS" &&
    expect_err dup_default "fr1xyz_dups_gap.txt:$l2: duplicate" &&
    expect_err dup_default "fr1xyz_dups_gap.txt:$l1" && expect_err dup_default "--duplicates" &&
    one_line dup_default
run dup_error 2 "$R" resample --rate 10 --duplicates error "$DUPS"
for p in first last mean; do
    run "dup_$p" 0 "$R" resample --rate 10 --duplicates "$p" "$DUPS" && expect_err "dup_$p" "19 lines"
done
run dup_bad 2 "$R" resample --rate 10 --duplicates some "$DUPS" && one_line dup_bad
# what each policy keeps, on two poses at t = 1 (the second written 1.00):
# rotations about z by 0.2 and 0.4 rad at x = 1 and 3. first: the first;
# last: the second (and its timestamp text); mean: the QUAT mean, for two
# rotations about one axis the rotation by the mean angle 0.3 rad (the
# normalised sum of q(0.2) and q(0.4) is q(0.3): sin, cos sums), x = 2.
awk 'BEGIN { printf "0.0 0 0 0 0 0 0 1\n1.0 1 0 0 0 0 %.17g %.17g\n1.00 3 0 0 0 0 %.17g %.17g\n2.0 0 0 0 0 0 0 1\n",
             sin(0.1), cos(0.1), sin(0.2), cos(0.2) }' >dup2.txt
echo 1 >at1.txt
for p in first last mean; do
    run "dup2_$p" 0 "$R" resample --method slerp --rate 1 --max-gap inf --duplicates "$p" dup2.txt
done
# --rate 1 prints the grid times 0.0, 1.0, 2.0 (the first key's decimals)
chk_dup2() { # NAME X ANGLE TIME
    awk -v x="$2" -v a="$3" -v tt="$4" '!/^#/ && $1 == tt {
        found = 1; s = sin(a / 2); c = cos(a / 2)
        if ($8 < 0) { s = -s; c = -c }
        d = ($2 - x) ^ 2 + $3 ^ 2 + $4 ^ 2 + $5 ^ 2 + $6 ^ 2 + ($7 - s) ^ 2 + ($8 - c) ^ 2
        if (d > 1e-24) bad = 1 } END { exit bad || !found }' "$1.out"
}
check "dup2_first: the first pose at t = 1" chk_dup2 dup2_first 1 0.2 1.0
check "dup2_last: the last pose at t = 1" chk_dup2 dup2_last 3 0.4 1.0
check "dup2_mean: the mean pose at t = 1 (angle 0.3, x = 2)" chk_dup2 dup2_mean 2 0.3 1.0
[ "$(datalines dup2_mean.out)" -eq 3 ] && pass "dup2_mean: 3 samples" || fail "dup2_mean: $(datalines dup2_mean.out) samples"
# a query file may repeat the merged time (1.0 and 1.00): both answered
run dup2_at_last 0 "$R" resample --method slerp --at dup2.txt --max-gap inf --duplicates last dup2.txt
awk '!/^#/ { print $1 }' dup2_at_last.out | tr '\n' ' ' | grep -q '^0.0 1.0 1.00 2.0 $' &&
    pass "dup2_at_last: the --at file's repeated times all answered" || fail "dup2_at_last: times"
# three at one time, mean: rotations by 0.1, 0.2, 0.6 about z -> the
# normalised sum (0, 0, sum sin, sum cos) of the half angles
awk 'BEGIN { printf "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 %.17g %.17g\n1 0 0 0 0 0 %.17g %.17g\n1 3 0 0 0 0 %.17g %.17g\n2 0 0 0 0 0 0 1\n",
             sin(0.05), cos(0.05), sin(0.1), cos(0.1), sin(0.3), cos(0.3) }' >dup3.txt
run dup3_mean 0 "$R" resample --method slerp --rate 1 --max-gap inf --duplicates mean dup3.txt
awk '!/^#/ && $1 == 1 { found = 1; s = sin(0.05) + sin(0.1) + sin(0.3); c = cos(0.05) + cos(0.1) + cos(0.3)
     n = sqrt(s * s + c * c); s /= n; c /= n; if ($8 < 0) { s = -s; c = -c }
     d = ($2 - 1) ^ 2 + ($7 - s) ^ 2 + ($8 - c) ^ 2 + $5 ^ 2 + $6 ^ 2
     if (d > 1e-24) bad = 1 } END { exit bad || !found }' dup3_mean.out &&
    pass "dup3_mean: the normalised quaternion sum of three, mean position" || fail "dup3_mean"
# duplicates never excuse going back in time
printf '1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n' >dupback.txt
run dup_back 2 "$R" resample --rate 10 --duplicates first dupback.txt && expect_err dup_back "dupback.txt:4:"

# ---- --max-gap --------------------------------------------------------------
# Reference (integer arithmetic on the 4-decimal times, in 1e-4 s): the key
# steps, their median (sorted here), the grid of --rate 100 (step 100).
# (printf %.0f: awk may print large integers as %.6g; these are below 2^53)
awk '!/^#/ { split($1, p, "."); t = p[1] * 10000 + p[2]; if (t != prev) printf "%.0f\n", t; prev = t }' "$DUPS" >keys_i.txt
awk 'NR > 1 { printf "%.0f\n", $1 - prev } { prev = $1 }' keys_i.txt | sort -n >steps_i.txt
nsteps=$(wc -l <steps_i.txt)
median=$(awk -v n="$nsteps" '{ v[NR] = $1 } END { if (n % 2) m = v[(n + 1) / 2]; else m = (v[n / 2] + v[n / 2 + 1]) / 2; printf "%.1f\n", m }' steps_i.txt)
# grid points strictly inside the steps longer than G (1e-4 s units)
inside() { # inside G: count of grid times t0 + 100 k strictly inside long steps
    awk -v g="$1" 'NR == 1 { t0 = $1 } { t[NR] = $1 } END {
        for (i = 1; i < NR; i++) if (t[i + 1] - t[i] > g)
            for (v = t0 + 100 * int((t[i] - t0) / 100); v < t[i + 1]; v += 100) if (v > t[i]) c++
        print c + 0 }' keys_i.txt
}
gauto=$(awk -v m="$median" 'BEGIN { printf "%.0f\n", 10 * m }')
n_auto=$(inside $gauto)
n_half=$(inside 5000)
first_i=$(head -1 keys_i.txt)
last_i=$(tail -1 keys_i.txt)
ngrid=$(( (last_i - first_i) / 100 + 1 ))
echo "     (reference: median step $median e-4 s, grid $ngrid, $n_auto inside gaps > $gauto, $n_half inside gaps > 5000)"
run gap_auto 0 "$R" resample --rate 100 --duplicates first "$DUPS" &&
    expect_err gap_auto "dropped $n_auto of $ngrid times inside 2 gaps" && expect_err gap_auto "automatic" &&
    expect_err gap_auto "--max-gap inf"
[ "$(datalines gap_auto.out)" -eq $((ngrid - n_auto)) ] && pass "gap_auto: $((ngrid - n_auto)) samples" ||
    fail "gap_auto: $(datalines gap_auto.out) samples, expected $((ngrid - n_auto))"
# no output time strictly inside a long key step
awk -v g="$gauto" 'NR == FNR { t[++n] = $1; next } /^#/ { next } { split($1, p, "."); v = p[1] * 10000 + p[2]
     while (j < n && t[j + 1] <= v) j++
     if (j < n && v > t[j] && t[j + 1] - t[j] > g) bad = 1 } END { exit bad }' keys_i.txt gap_auto.out &&
    pass "gap_auto: no sample inside a gap" || fail "gap_auto: samples inside a gap"
run gap_inf 0 "$R" resample --rate 100 --duplicates first --max-gap inf "$DUPS" && expect_no_err gap_inf "dropped"
[ "$(datalines gap_inf.out)" -eq "$ngrid" ] && pass "gap_inf: all $ngrid grid samples" || fail "gap_inf: $(datalines gap_inf.out) samples, expected $ngrid"
run gap_half 0 "$R" resample --rate 100 --duplicates first --max-gap 0.5 "$DUPS" &&
    expect_err gap_half "dropped $n_half of $ngrid times inside 1 gap" && expect_no_err gap_half "automatic"
# with --at: the ground truth's own times inside the cut-out second
awk '!/^#/ { split($1, p, "."); printf "%.0f\n", p[1] * 10000 + p[2] }' "$GT" >gt_i.txt
n_at=$(awk -v g=5000 'NR == FNR { t[++n] = $1; next } { v = $1
     while (j < n && t[j + 1] <= v) j++
     if (j < n && v > t[j] && t[j + 1] - t[j] > g) c++ } END { print c + 0 }' keys_i.txt gt_i.txt)
run gap_at 0 "$R" resample --at "$GT" --duplicates first --max-gap 0.5 "$DUPS" &&
    expect_err gap_at "dropped $n_at of 3000 times inside 1 gap"
[ "$(datalines gap_at.out)" -eq $((3000 - n_at)) ] && pass "gap_at: $((3000 - n_at)) samples" || fail "gap_at: $(datalines gap_at.out) samples"
# no gap: no note
run gap_quiet 0 "$R" resample --at "$ORB" "$ORB"
check "gap_quiet: nothing on stderr" test ! -s gap_quiet.err
for v in -1 0 abc; do
    run "gap_bad_$v" 2 "$R" resample --rate 100 --max-gap "$v" "$GT" && one_line "gap_bad_$v"
done

# ---- CSV headers, TUM extra columns -------------------------------------
# the ground truth as CSV with named columns in other orders: the same
# poses as the TUM file
awk 'BEGIN { print " Timestamp , QW,qx , qy,qz, p_z, p_x, p_y " } !/^#/ { print $1 "," $8 "," $5 "," $6 "," $7 "," $4 "," $2 "," $3 }' "$GT" >gt_sf.csv
awk 'BEGIN { print "t,tx,ty,tz,qx,qy,qz,qw,extra" } !/^#/ { print $1 "," $2 "," $3 "," $4 "," $5 "," $6 "," $7 "," $8 ",9" }' "$GT" >gt_t.csv
awk 'BEGIN { print "\"time\",\"q_z\",\"q_y\",\"q_x\",\"q_w\"" } !/^#/ { print $1 "," $7 "," $6 "," $5 "," $8 }' "$GT" >gt_norot.csv
"$R" resample --at "$EST" "$GT" >tum_ref.out 2>/dev/null
run csv_scalar_first 0 "$R" resample --format csv --out-format tum --at "$EST" --at-format tum gt_sf.csv
check "csv_scalar_first: the TUM file's poses" cmp -s csv_scalar_first.out tum_ref.out
run csv_tx 0 "$R" resample --format csv --out-format tum --at "$EST" --at-format tum gt_t.csv &&
    expect_err csv_tx "1 CSV column ignored: 'extra'"
check "csv_tx: the TUM file's poses" cmp -s csv_tx.out tum_ref.out
run csv_norot 0 "$R" resample --format csv --out-format tum --at "$EST" --at-format tum gt_norot.csv
awk '!/^#/ { print $1, $5, $6, $7, $8 }' tum_ref.out >tum_ref_q.txt
awk '!/^#/ { if ($2 != 0 || $3 != 0 || $4 != 0) bad = 1; print $1, $5, $6, $7, $8 } END { exit bad }' csv_norot.out >csv_norot_q.txt &&
    pass "csv_norot: no position columns: zero positions" || fail "csv_norot: positions"
check "csv_norot: q_z q_y q_x q_w order: the TUM rotations" cmp -s csv_norot_q.txt tum_ref_q.txt
# headerless: t,qx,qy,qz,qw as before; the same as that header
awk '!/^#/ { print $1 "," $5 "," $6 "," $7 "," $8 }' "$GT" >gt_plain.csv
{ echo "t,qx,qy,qz,qw"; cat gt_plain.csv; } >gt_plainh.csv
run csv_plain 0 "$R" resample --format csv --rate 20 gt_plain.csv
run csv_plainh 0 "$R" resample --format csv --rate 20 gt_plainh.csv
check "csv_plain: headerless = t,qx,qy,qz,qw" cmp -s csv_plain.out csv_plainh.out
printf 'time,x,y,z,w\n0,0,0,0,1\n1,0,0,0,1\n' >csv_bad.csv
run csv_bad 2 "$R" resample --format csv --rate 1 csv_bad.csv && expect_err csv_bad "csv_bad.csv:1:" &&
    expect_err csv_bad "qx" && expect_err csv_bad "expected" && one_line csv_bad
printf 't,qx,qy,qz,qw,x,y\n0,0,0,0,1,0,0\n' >csv_bad2.csv
run csv_bad2 2 "$R" resample --format csv --rate 1 csv_bad2.csv && expect_err csv_bad2 "csv_bad2.csv:1:"
printf 't,qw,qx,qw,qz\n0,1,0,0,0\n' >csv_twice.csv
run csv_twice 2 "$R" resample --format csv --rate 1 csv_twice.csv && expect_err csv_twice "csv_twice.csv:1:"
printf 't,qw,qx,qy,qz\n0,1,0,0,0\n1,1,0,0\n' >csv_short.csv
run csv_short 2 "$R" resample --format csv --rate 1 csv_short.csv && expect_err csv_short "csv_short.csv:3:"
# --omega output reads back (TUM: 11 columns, one note per file; CSV: the
# header names wx wy wz, ignored)
"$R" resample --rate 20 --omega "$GT" >omega.txt 2>/dev/null
run omega_tum 0 "$R" resample --at "$EST" omega.txt
n=$(grep -c "note: omega.txt:.*columns" omega_tum.err)
[ "$n" -eq 1 ] && pass "omega_tum: one note" || fail "omega_tum: $n notes"
awk '{ print $1, $2, $3, $4, $5, $6, $7, $8 }' omega.txt >plain20.txt
"$R" resample --at "$EST" plain20.txt >plain20_at.out 2>/dev/null
check "omega_tum: the same poses as without the extra columns" cmp -s omega_tum.out plain20_at.out
"$R" resample --rate 20 --omega --out-format csv "$GT" >omega.csv 2>/dev/null
run omega_csv 0 "$R" resample --format csv --rate 10 omega.csv && expect_err omega_csv "'wx', 'wy', 'wz'"

# ---- --rate: exact decimal times ------------------------------------------
# 4-decimal TUM times at 100 Hz: every time is t0 + k * 0.01 exactly,
# printed with 4 decimals
gt_first=$(head -1 gt_i.txt)
gt_last=$(tail -1 gt_i.txt)
ngt=$(( (gt_last - gt_first) / 100 + 1 ))
run rate_tum 0 "$R" resample --rate 100 --max-gap inf "$GT"
awk -v n="$ngt" '!/^#/ { split($1, p, "."); if (length(p[2]) != 4) bad = 1; v = p[1] * 10000 + p[2]
     if (k == 0) t0 = v; if (v != t0 + 100 * k) bad = 1; k++ } END { exit bad || k != n }' rate_tum.out &&
    pass "rate_tum: $ngt times on the decimal grid, 4 decimals" || fail "rate_tum: decimal grid"
# 6-decimal times (as fr2/desk): t0 = .160407 and steps of .01
run rate_tum6 0 "$R" resample --rate 100 --max-gap inf "$EST"
awk '!/^#/ { split($1, p, "."); if (length(p[2]) != 6) bad = 1; v = p[1] * 1000000 + p[2]
     if (k == 0) t0 = v; if (v != t0 + 10000 * k) bad = 1; k++ } END { exit bad || k < 2600 }' rate_tum6.out &&
    pass "rate_tum6: 6-decimal grid" || fail "rate_tum6: decimal grid"
printf '1311868164.368181 0 0 0 0 0 0 1\n1311868164.4 0 0 0 0 0 0 1\n1311868164.53 0 0 0 0 0 0 1\n' >desk.txt
run rate_desk 0 "$R" resample --rate 100 desk.txt
awk '!/^#/ { print $1 }' rate_desk.out | tr '\n' ' ' >rate_desk.got
printf '%s' "1311868164.368181 1311868164.378181 1311868164.388181 1311868164.398181 1311868164.408181 1311868164.418181 1311868164.428181 1311868164.438181 1311868164.448181 1311868164.458181 1311868164.468181 1311868164.478181 1311868164.488181 1311868164.498181 1311868164.508181 1311868164.518181 1311868164.528181 " >rate_desk.want
check "rate_desk: .368181 + k/100 exactly" cmp -s rate_desk.got rate_desk.want
# a step with more decimals than the input: 1/3200 s = 0.0003125
printf '1305031098.6659 0 0 0 0 0 0 1\n1305031098.6669 0 0 0 0 0 0 1\n' >short2.txt
run rate_3200 0 "$R" resample --rate 3200 short2.txt
awk '!/^#/ { print $1 }' rate_3200.out | tr '\n' ' ' | grep -q '^1305031098.6659000 1305031098.6662125 1305031098.6665250 1305031098.6668375 $' &&
    pass "rate_3200: 7 decimals" || fail "rate_3200: $(awk '!/^#/ { print $1 }' rate_3200.out | tr '\n' ' ')"
# TUM in, EuRoC out: t0_ns + k * 10^7
run rate_ns 0 "$R" resample --rate 100 --max-gap inf --out-format euroc "$GT"
# (the last 5 digits are zeros: t0 has 4 decimals; the rest, below 2^53,
# is t0 + 100 k)
awk -F, -v n="$ngt" '!/^#/ { if ($1 !~ /^1305031[0-9]*00000$/) bad = 1; v = substr($1, 1, length($1) - 5) + 0
     if (k == 0) t0 = v; if (v != t0 + 100 * k) bad = 1; k++ } END { exit bad || k != n }' rate_ns.out &&
    pass "rate_ns: nanoseconds t0 + k 10^7" || fail "rate_ns: nanosecond grid"

# ---- exit codes, one line per mistake, the cap, progress ------------------
run missing_resample 1 "$R" resample --rate 10 no-such-file.txt && one_line missing_resample
run missing_mean 1 "$R" mean no-such-file.txt
run bad_width 2 "$R" smooth --width -3 "$GT" && one_line bad_width
run bad_rate 2 "$R" resample --rate -3 "$GT" && one_line bad_rate
run bad_precision 2 "$R" resample --rate 3 --precision 0 "$GT" && one_line bad_precision
run bad_outside 2 "$R" resample --at "$EST" --outside maybe "$GT" && one_line bad_outside
run bad_option 2 "$R" resample --rate 3 --frobnicate "$GT" && one_line bad_option
run bad_force 2 "$R" resample --rate 3 --force=yes "$GT" && one_line bad_force
run malformed 2 "$R" resample --at "$EST" "$DUPS" && one_line malformed
printf '0 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n' >two_s.txt
echo precious >cap.txt
# (a time limit: without the cap this would write 2e9 lines)
tl=
command -v timeout >/dev/null 2>&1 && tl="timeout 20"
run cap 2 $tl "$R" resample --rate 1e9 -o cap.txt two_s.txt && expect_err cap "2e9 samples" &&
    expect_err cap "--force" && expect_err cap "Hz" && one_line cap
[ "$(cat cap.txt)" = precious ] && pass "cap: OUT untouched" || fail "cap: OUT changed"
# --force lifts the cap: the run starts writing (stopped after 100 kB)
"$R" resample --rate 1e9 --force two_s.txt 2>/dev/null | head -c 100000 >force.out
[ "$(wc -c <force.out)" -eq 100000 ] && pass "force: writes past the cap" || fail "force: $(wc -c <force.out) bytes"
# progress: on a terminal only, after a second
if script -qec true /dev/null >/dev/null 2>&1; then
    script -qec "'$R' resample --rate 1e5 --precision 3 --max-gap inf -o big.txt '$GT'" /dev/null >tty.log 2>&1
    tr '\r' '\n' <tty.log | grep -q "samples (" && pass "progress: shown on a terminal" ||
        fail "progress: not shown on a terminal"
    grep -q "$(printf '\r')rotkit resample" tty.log && pass "progress: rewritten with CR" || fail "progress: no CR"
    rm -f big.txt
else
    echo "skip progress: no script(1) to give the command a terminal"
fi
"$R" resample --rate 4e4 --precision 3 --max-gap inf -o big.txt "$GT" 2>notty.err
check "progress: not on a file" test ! -s notty.err
rm -f big.txt
no_tmp final .

echo
if [ "$fails" -ne 0 ]; then
    echo "cli_io_test: $fails check(s) failed"
    exit 1
fi
echo "cli_io_test: all checks passed"
exit 0
