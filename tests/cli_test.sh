#!/bin/sh
# cli_test.sh -- end-to-end checks of the `rotkit` command on the recorded
# data and on broken inputs. Usage: cli_test.sh ROTKIT DATA_DIR WORK_DIR
#   ROTKIT    the rotkit executable
#   DATA_DIR  examples/data/tum-fr1-xyz
#   WORK_DIR  a scratch directory (created, emptied)
# Plain POSIX sh + awk; prints one line per check and exits 1 if any failed.
set -u
R=$1
D=$2
W=$3
rm -rf "$W"
mkdir -p "$W" || exit 1
# (sourced before the cd: $0 may be a relative path)
. "$(dirname "$0")/cli_lib.sh" # fails, pass, fail, run, expect_err
cd "$W" || exit 1
GT=$D/groundtruth.txt
ORB=$D/orb-keyframes.txt
EST=$D/rgbdslam-estimate.txt

# data lines of a trajectory file (no comments, no blank lines)
datalines() { grep -v '^[[:space:]]*#' "$1" | grep -c -v '^[[:space:]]*$'; }


# ---- --help ------------------------------------------------------------
run help_main 0 "$R" --help && grep -q 'usage: rotkit' help_main.out && pass "help_main text"
for c in resample smooth mean; do
    run "help_$c" 0 "$R" "$c" --help
    grep -q "usage: rotkit $c" "help_$c.out" && pass "help_$c text" || fail "help_$c text"
    run "helpcmd_$c" 0 "$R" help "$c"
done
run no_args 2 "$R"
run bad_cmd 2 "$R" frobnicate "$GT"
run bad_opt 2 "$R" smooth --width 5 --bogus "$GT"
run even_width 2 "$R" smooth --width 4 "$GT"
run no_rate 2 "$R" resample "$GT"

# ---- the recorded data -------------------------------------------------
n_gt=$(datalines "$GT")
for m in slerp bezier squad spline; do
    run "resample_$m" 0 "$R" resample --method "$m" --rate 50 "$GT"
    n=$(datalines "resample_$m.out")
    # 30.1 s at 50 Hz: 1505 or 1506 samples
    if [ "$n" -ge 1500 ] && [ "$n" -le 1510 ]; then pass "resample_$m: $n samples"; else fail "resample_$m: $n samples"; fi
done
run resample_at 0 "$R" resample --at "$EST" --omega "$GT"
n=$(datalines resample_at.out)
[ "$n" -gt 700 ] && pass "resample_at: $n samples" || fail "resample_at: $n samples"
# --omega: 11 columns
awk '!/^#/ && NF != 11 { bad = 1 } END { exit bad }' resample_at.out && pass "resample_at: 11 columns" || fail "resample_at: 11 columns"
# timestamps of --at are reproduced as written
awk '!/^#/ { print $1 }' resample_at.out > at_times.txt
awk '!/^#/ { print $1 }' "$EST" > est_times.txt
if grep -F -x -f at_times.txt est_times.txt | cmp -s - at_times.txt; then pass "resample_at: timestamps copied"; else fail "resample_at: timestamps copied"; fi
# resampling at the keys themselves gives the keys back
run resample_self 0 "$R" resample --method spline --at "$ORB" --precision 9 "$ORB"
awk 'NR == FNR { if (!/^#/) { k++; for (i = 1; i <= 8; i++) v[k, i] = $i } next }
     !/^#/ { j++; s = ($5 * v[j, 5] + $6 * v[j, 6] + $7 * v[j, 7] + $8 * v[j, 8] < 0) ? -1 : 1
             if ($1 != v[j, 1]) bad = 1
             for (i = 2; i <= 4; i++) { d = $i - v[j, i]; if (d > 1e-6 || d < -1e-6) bad = 1 }
             for (i = 5; i <= 8; i++) { d = $i - s * v[j, i]; if (d > 1e-6 || d < -1e-6) bad = 1 } }
     END { exit bad || j != k }' "$ORB" resample_self.out &&
    pass "resample_self: keys reproduced" || fail "resample_self: keys reproduced"
# step: at times between the keys (a quarter of the way to the next), each
# pose is exactly the key before it, positions included
awk '!/^#/ { n++; t[n] = $1 } END { for (i = 1; i < n; i++) printf "%.9f\n", t[i] + 0.25 * (t[i + 1] - t[i]) }' \
    "$ORB" > step_at.txt
run resample_step 0 "$R" resample --method step --at step_at.txt --max-gap inf --precision 9 "$ORB"
awk 'NR == FNR { if (!/^#/) { k++; for (i = 1; i <= 8; i++) v[k, i] = $i } next }
     !/^#/ { j++; s = ($5 * v[j, 5] + $6 * v[j, 6] + $7 * v[j, 7] + $8 * v[j, 8] < 0) ? -1 : 1
             if (!($1 > v[j, 1] && $1 < v[j + 1, 1])) bad = 1
             for (i = 2; i <= 4; i++) { d = $i - v[j, i]; if (d > 1e-6 || d < -1e-6) bad = 1 }
             for (i = 5; i <= 8; i++) { d = $i - s * v[j, i]; if (d > 1e-6 || d < -1e-6) bad = 1 } }
     END { exit bad || j != k - 1 }' "$ORB" resample_step.out &&
    pass "resample_step: the key before each time, held" || fail "resample_step: the key before each time, held"
run resample_recursive 1 "$R" resample --method spline-recursive --rate 10 "$GT"
expect_err resample_recursive "spline"

for m in quat svd karcher; do
    run "smooth_$m" 0 "$R" smooth --method "$m" --width 9 --kernel gaussian "$GT"
    n=$(datalines "smooth_$m.out")
    [ "$n" -eq "$n_gt" ] && pass "smooth_$m: $n samples" || fail "smooth_$m: $n samples, input $n_gt"
done
# width 1 changes nothing (up to normalisation of the 4-decimal input)
run smooth_w1 0 "$R" smooth --width 1 --precision 6 "$GT"
awk 'NR == FNR { if (!/^#/) { k++; l[k] = $0 } next } !/^#/ { j++; split(l[j], v, " ")
     if ($1 != v[1]) bad = 1
     for (i = 2; i <= 4; i++) if ($i != v[i] + 0) bad = 1 } END { exit bad || j != k }' "$GT" smooth_w1.out &&
    pass "smooth_w1: timestamps and positions unchanged" || fail "smooth_w1: timestamps and positions unchanged"
# stdin, and the stream gives what the file gives
run smooth_stdin 0 sh -c "cat '$GT' | '$R' smooth --width 9 --kernel gaussian -"
cmp -s smooth_stdin.out smooth_quat.out && pass "smooth_stdin = smooth of the file" || fail "smooth_stdin = smooth of the file"

for m in karcher quat svd median; do
    run "mean_$m" 0 "$R" mean --method "$m" "$GT"
    n=$(datalines "mean_$m.out")
    [ "$n" -eq 1 ] && pass "mean_$m: one pose" || fail "mean_$m: $n lines"
done

# ---- formats -----------------------------------------------------------
run to_euroc 0 "$R" smooth --width 1 --out-format euroc "$GT"
head -1 to_euroc.out | grep -q '^#timestamp \[ns\]' && pass "to_euroc header" || fail "to_euroc header"
awk -F, '!/^#/ && $1 !~ /^[0-9]+$/ { bad = 1 } END { exit bad }' to_euroc.out && pass "to_euroc: integer ns" || fail "to_euroc: integer ns"
run from_euroc 0 "$R" smooth --width 1 --format euroc --out-format tum to_euroc.out
# exact decimal ns <-> s: the timestamps come back equal as numbers
awk 'NR == FNR { if (!/^#/) t[++k] = $1; next } !/^#/ { j++; if ($1 + 0 != t[j] + 0) bad = 1 } END { exit bad || j != k }' "$GT" from_euroc.out &&
    pass "tum -> euroc -> tum timestamps" || fail "tum -> euroc -> tum timestamps"
run euroc_resample 0 "$R" resample --format euroc --rate 20 --method squad to_euroc.out
run to_csv 0 "$R" resample --rate 5 --out-format csv "$GT"
head -1 to_csv.out | grep -q '^t,qx,qy,qz,qw$' && pass "to_csv header" || fail "to_csv header"
run from_csv 0 "$R" mean --format csv to_csv.out
# large EuRoC nanosecond values keep every digit
printf '#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n1403636579758555392,1,2,3,1,0,0,0\n1403636579758555393,1,2,3,1,0,0,0\n1403636579763555584,1,2,3,1,0,0,0\n' > ns.csv
run euroc_ns 0 "$R" smooth --format euroc --width 1 ns.csv
grep -q '^1403636579758555393,' euroc_ns.out && pass "euroc_ns: 1 ns apart kept" || fail "euroc_ns: 1 ns apart kept"

# Windows line ends and a UTF-8 byte order mark are accepted
printf '\357\273\2771.0 0 0 0 0 0 0 1\r\n# c\r\n2.0 1 0 0 0 0 0 1\r\n' > crlf.txt
run crlf 0 "$R" smooth --width 3 crlf.txt
[ "$(datalines crlf.out)" -eq 2 ] && pass "crlf: 2 samples" || fail "crlf: $(datalines crlf.out) samples"
# --at with a one-column file with a header
printf 'time\n1305031100.5\n1305031101\n' > times.csv
run at_times 0 "$R" resample --at times.csv "$GT"
[ "$(datalines at_times.out)" -eq 2 ] && pass "at_times: 2 samples" || fail "at_times: $(datalines at_times.out) samples"
awk '!/^#/ { print $1 }' at_times.out | tr '\n' ' ' | grep -q '^1305031100.5 1305031101 $' && pass "at_times: timestamps as written" || fail "at_times: timestamps as written"
# times far outside the nanosecond range still convert without overflow
printf '1e12 0 0 0 0 0 0 1\n2e12 0 0 0 0 0 0 1\n' > huge.txt
run huge_to_euroc 0 "$R" resample --rate 1e-12 --out-format euroc huge.txt
# in place: OUT may be IN (the temporary file is renamed at the end)
cp "$ORB" inplace.txt
run inplace 0 "$R" smooth --width 3 -o inplace.txt inplace.txt
[ "$(datalines inplace.txt)" -eq "$(datalines "$ORB")" ] && pass "inplace: OUT = IN smoothed" || fail "inplace"

# ---- bad input: exit 2 and FILE:LINE -----------------------------------
printf '# header\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n' > short.txt
printf '1.0 0 0 0 0 0 0 1\n2.0 0 0 0 nan 0 0 1\n' > nan.txt
printf '1.0 0 0 0 0 0 0 1\n2.0 0 inf 0 0 0 0 1\n' > inf.txt
printf '1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 0\n' > zero.txt
printf '1.0 0 0 0 0 0 0 1\n\n3.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n' > unsorted.txt
printf '1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n2.00 0 0 0 0 0 0 1\n' > dup.txt
printf '1.0 0 0 0 0 0 0 1\n2.0 0 0 0 x 0 0 1\n' > word.txt
printf '' > empty.txt
for cmd in "resample --rate 10" "smooth --width 3" "mean"; do
    c=${cmd%% *}
    run "${c}_short" 2 "$R" $cmd short.txt && expect_err "${c}_short" "short.txt:3:"
    run "${c}_nan" 2 "$R" $cmd nan.txt && expect_err "${c}_nan" "nan.txt:2:"
    run "${c}_inf" 2 "$R" $cmd inf.txt && expect_err "${c}_inf" "inf.txt:2:"
    run "${c}_zero" 2 "$R" $cmd zero.txt && expect_err "${c}_zero" "zero.txt:2: zero quaternion"
    run "${c}_unsorted" 2 "$R" $cmd unsorted.txt && expect_err "${c}_unsorted" "unsorted.txt:4:"
    run "${c}_dup" 2 "$R" $cmd dup.txt && expect_err "${c}_dup" "dup.txt:3: duplicate"
    run "${c}_word" 2 "$R" $cmd word.txt && expect_err "${c}_word" "word.txt:2:"
    run "${c}_empty" 2 "$R" $cmd empty.txt
    # a file that cannot be opened is an I/O error (exit 1)
    run "${c}_missing" 1 "$R" $cmd does-not-exist.txt
done
# the --at reader applies no key-file rules (unsorted times are answered in
# order: tests/cli_io_test.sh), but a malformed time is still FILE:LINE
printf '1305031100.5\n1305031100.x\n' > badat.txt
run at_bad 2 "$R" resample --at badat.txt "$GT" && expect_err at_bad "badat.txt:2:"
printf '#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n100,0,0,0,1,0,0,0\n-5,0,0,0,1,0,0,0\n' > negns.csv
run euroc_negative 2 "$R" smooth --format euroc --width 3 negns.csv && expect_err euroc_negative "negns.csv:3:"
printf '#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n100.5,0,0,0,1,0,0,0\n' > fracns.csv
run euroc_fraction 2 "$R" mean --format euroc fracns.csv && expect_err euroc_fraction "fracns.csv:2:"
run stdin_bad 2 sh -c "cat nan.txt | '$R' smooth --width 3 -" && expect_err stdin_bad "<stdin>:2:"

# ---- -o never clobbers on failure, replaces on success -------------------
for cmd in "resample --rate 10" "smooth --width 3" "mean"; do
    c=${cmd%% *}
    echo precious > "keep_$c.txt"
    run "${c}_o_fail" 2 "$R" $cmd -o "keep_$c.txt" nan.txt
    [ "$(cat "keep_$c.txt")" = precious ] && pass "${c}_o_fail: OUT untouched" || fail "${c}_o_fail: OUT clobbered"
    run "${c}_o_ok" 0 "$R" $cmd -o "keep_$c.txt" "$GT"
    [ "$(cat "keep_$c.txt")" != precious ] && [ -s "keep_$c.txt" ] && pass "${c}_o_ok: OUT replaced" || fail "${c}_o_ok: OUT not replaced"
done
# a failure late in a long stream (the last line) leaves OUT untouched too
cp "$GT" late.txt
echo '9999999999.0 0 0 0 0 0 0 0' >> late.txt
echo precious > keep_late.txt
run smooth_late 2 "$R" smooth --width 5 -o keep_late.txt late.txt && expect_err smooth_late "late.txt:$(wc -l < late.txt):"
[ "$(cat keep_late.txt)" = precious ] && pass "smooth_late: OUT untouched" || fail "smooth_late: OUT clobbered"
# no temporary files left behind
left=$(ls | grep -c '\.tmp-')
[ "$left" -eq 0 ] && pass "no temporary files left" || fail "$left temporary files left"
# an unwritable OUT directory is an I/O error (exit 1), not a crash
run o_nodir 1 "$R" mean -o no/such/dir/out.txt "$GT"

echo
if [ "$fails" -ne 0 ]; then
    echo "cli_test: $fails check(s) failed"
    exit 1
fi
echo "cli_test: all checks passed"
exit 0
