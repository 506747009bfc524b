#!/bin/sh
# cli_fit_test.sh -- end-to-end checks of `rotkit fit`. Usage:
#   cli_fit_test.sh ROTKIT DATA_DIR TEST_DATA_DIR WORK_DIR
#   ROTKIT         the rotkit executable
#   DATA_DIR       examples/data/tum-fr1-xyz
#   TEST_DATA_DIR  tests/data (fr1xyz_dups_gap.txt: repeated lines, a 1 s gap)
#   WORK_DIR       a scratch directory (created, emptied)
# References: closed forms (a constant-rate rotation is a B-spline exactly:
# the fit gives it back, its residual 0 and its rate; so is a line of
# positions, which noise and outliers must not move), the recorded data's
# own sample count, and exit codes with OUT untouched on every error.
# Plain POSIX sh + awk; one line per check; exit 1 if any failed.
set -u
R=$1
D=$2
T=$3
W=$4
rm -rf "$W"
mkdir -p "$W" || exit 1
. "$(dirname "$0")/cli_lib.sh" # fails, pass, fail, run, expect_err
cd "$W" || exit 1
GT=$D/groundtruth.txt
EST=$D/rgbdslam-estimate.txt
GAP=$T/fr1xyz_dups_gap.txt
datalines() { grep -v '^[[:space:]]*#' "$1" | grep -c -v '^[[:space:]]*$'; }

# ---- help ----------------------------------------------------------------
run help_fit 0 "$R" fit --help
grep -q 'usage: rotkit fit' help_fit.out && pass "help_fit text" || fail "help_fit text"
run helpcmd_fit 0 "$R" help fit
run help_main_lists_fit 0 "$R" --help
grep -q '^  fit ' help_main_lists_fit.out && pass "main help lists fit" || fail "main help lists fit"

# ---- bad options: exit 2, OUT untouched, one message naming the mistake ---
bad() { # NAME PATTERN ARGS...
    name=$1
    pat=$2
    shift 2
    echo precious > "keep_$name.txt"
    run "$name" 2 "$R" fit "$@" -o "keep_$name.txt" "$GT"
    expect_err "$name" "$pat"
    [ "$(cat "keep_$name.txt")" = precious ] && pass "$name: OUT untouched" || fail "$name: OUT clobbered"
}
bad no_dt "give --dt" --rate 10
bad dt_zero "--dt must be a positive" --dt 0 --rate 10
bad dt_neg "--dt must be a positive" --dt -1 --rate 10
bad dt_text "--dt must be a positive" --dt abc --rate 10
bad dt_inf "--dt must be a positive" --dt inf --rate 10
bad lambda_neg "--lambda must be a number >= 0" --dt 0.05 --lambda -1 --rate 10
bad lambda_nan "--lambda must be a number >= 0" --dt 0.05 --lambda nan --rate 10
bad robust_bad "unknown --robust loss 'l1'" --dt 0.05 --robust l1 --scale 1 --rate 10
bad robust_noscale "--robust huber needs --scale" --dt 0.05 --robust huber --rate 10
bad scale_alone "--scale is for --robust" --dt 0.05 --scale 1 --rate 10
bad scale_zero "--scale must be a positive number of degrees" --dt 0.05 --robust cauchy --scale 0 --rate 10
bad both_times "at most one of --at FILE and --rate HZ" --dt 0.05 --rate 10 --at "$EST"
bad rate_zero "--rate must be a positive" --dt 0.05 --rate 0
bad method "fit has no --method" --dt 0.05 --method spline --rate 10
bad plambda_neg "--position-lambda must be a number >= 0" --dt 0.05 --position-lambda -1 --rate 10
bad plambda_text "--position-lambda must be a number >= 0" --dt 0.05 --position-lambda x --rate 10
bad pscale_alone "--position-scale is for --robust" --dt 0.05 --position-scale 0.1 --rate 10
bad pscale_zero "--position-scale must be a positive length" --dt 0.05 --robust huber --scale 1 --position-scale 0 --rate 10
bad other_opt "unknown option '--width'" --dt 0.05 --width 5 --rate 10
bad omega_value "--omega takes no value" --dt 0.05 --omega=1 --rate 10
bad dt_tiny "too many" --dt 1e-9 --rate 10

# ---- the recorded data ---------------------------------------------------
run gt_rate 0 "$R" fit --dt 0.05 --rate 50 "$GT"
n=$(datalines gt_rate.out)
if [ "$n" -ge 1500 ] && [ "$n" -le 1510 ]; then pass "gt_rate: $n samples"; else fail "gt_rate: $n samples"; fi
# the residual line: rms and max in degrees, the sample and control counts
# (3000 samples; 30.1 s / 0.05 s = 603 segments, 606 controls, or one less)
expect_err gt_rate "rotkit fit: rms residual"
awk '/rms residual/ { for (i = 1; i <= NF; i++) { if ($i == "residual") r = $(i + 1); if ($i == "over") s = $(i + 1); if ($i == "control") c = $(i - 1) } }
     END { exit !(r > 0 && r < 1 && s == 3000 && c >= 604 && c <= 607) }' gt_rate.err &&
    pass "gt_rate: residual line (rms < 1 deg, 3000 samples, ~605 controls)" || fail "gt_rate: residual line"
run gt_at 0 "$R" fit --dt 0.05 --lambda 1e-5 --at "$EST" --omega "$GT"
n=$(datalines gt_at.out)
[ "$n" -gt 700 ] && [ "$n" -le 788 ] && pass "gt_at: $n samples" || fail "gt_at: $n samples"
awk '!/^#/ && NF != 11 { bad = 1 } END { exit bad }' gt_at.out && pass "gt_at: 11 columns" || fail "gt_at: 11 columns"
awk '!/^#/ { print $1 }' gt_at.out > at_times.txt
awk '!/^#/ { print $1 }' "$EST" > est_times.txt
if grep -F -x -f at_times.txt est_times.txt | cmp -s - at_times.txt; then pass "gt_at: timestamps copied"; else fail "gt_at: timestamps copied"; fi
# times outside the input's range are dropped, with a note
printf '# t\n1305031090.0\n1305031100.5\n1305031200.0\n' > at_out.txt
run at_outside 0 "$R" fit --dt 0.05 --at at_out.txt "$GT"
[ "$(datalines at_outside.out)" -eq 1 ] && pass "at_outside: 1 sample" || fail "at_outside: $(datalines at_outside.out) samples"
expect_err at_outside "note: dropped 2 of 3 times"
printf '1305031090.0\n' > at_none.txt
echo precious > keep_none.txt
run at_none 2 "$R" fit --dt 0.05 --at at_none.txt -o keep_none.txt "$GT"
[ "$(cat keep_none.txt)" = precious ] && pass "at_none: OUT untouched" || fail "at_none: OUT clobbered"
# neither --rate nor --at: one row per distinct input time, the input's own
# timestamp texts (the reference: the input file's first column)
run gt_default 0 "$R" fit --dt 0.05 --lambda 1e-5 "$GT"
awk '!/^#/ && NF { print $1 }' "$GT" > gt_times.txt
awk '!/^#/ && NF { print $1 }' gt_default.out > gt_default_times.txt
cmp -s gt_times.txt gt_default_times.txt && pass "gt_default: the input's $(wc -l < gt_times.txt) timestamps, text-identical" ||
    fail "gt_default: timestamps differ from the input's"
awk '!/^#/ && NF != 8 { bad = 1 } END { exit bad }' gt_default.out && pass "gt_default: 8 columns" || fail "gt_default: 8 columns"
# with repeated timestamps: the --duplicates policy applies (error by default;
# with first/last/mean one row per distinct time, in the input's order)
echo precious > keep_dupdef.txt
run gap_default_dups 2 "$R" fit --dt 0.05 --lambda 1e-4 -o keep_dupdef.txt "$GAP"
[ "$(cat keep_dupdef.txt)" = precious ] && pass "gap_default_dups: OUT untouched" || fail "gap_default_dups: OUT clobbered"
awk '!/^#/ && NF && !seen[$1]++ { print $1 }' "$GAP" > gap_times.txt
for pol in first last mean; do
    run "gap_default_$pol" 0 "$R" fit --dt 0.05 --lambda 1e-4 --duplicates "$pol" "$GAP"
    awk '!/^#/ && NF { print $1 }' "gap_default_$pol.out" > "gap_default_$pol.times"
    cmp -s gap_times.txt "gap_default_$pol.times" &&
        pass "gap_default_$pol: one row per distinct time ($(wc -l < gap_times.txt)), text-identical" ||
        fail "gap_default_$pol: times differ from the distinct input times"
done
# both given stays a usage error, with a real output name: OUT untouched
echo precious > keep_both.txt
run both_times_real 2 "$R" fit --dt 0.05 --rate 10 --at "$EST" -o keep_both.txt "$GT"
[ "$(cat keep_both.txt)" = precious ] && pass "both_times_real: OUT untouched" || fail "both_times_real: OUT clobbered"
# unit quaternions out
awk '!/^#/ { n = $5*$5 + $6*$6 + $7*$7 + $8*$8; if (n < 1 - 1e-12 || n > 1 + 1e-12) bad = 1 } END { exit bad }' gt_at.out &&
    pass "gt_at: unit quaternions" || fail "gt_at: unit quaternions"

# ---- closed form: a constant-rate rotation is a B-spline exactly -----------
# q(t) = (0, 0, sin(w t / 2), cos(w t / 2)), w = 0.8 rad/s about z, sampled at
# 100 Hz for 5 s (every third sample stored as -q), positions on a line.
awk 'BEGIN { w = 0.8; for (k = 0; k <= 500; k++) { t = k / 100; s = (k % 3 == 0) ? -1 : 1
      printf "%.2f %.17g 0 0 0 0 %.17g %.17g\n", 100 + t, 0.5 * t, s * sin(w * t / 2), s * cos(w * t / 2) } }' > geo.txt
run geo 0 "$R" fit --dt 0.1 --rate 20 --omega --precision 17 geo.txt
awk '!/^#/ { t = $1 - 100; w = 0.8; s = ($7 * sin(w * t / 2) + $8 * cos(w * t / 2) < 0) ? -1 : 1
      dz = s * $7 - sin(w * t / 2); dw = s * $8 - cos(w * t / 2)
      if (dz > 1e-9 || dz < -1e-9 || dw > 1e-9 || dw < -1e-9 || $5 != 0 && ($5 > 1e-9 || $5 < -1e-9)) bad = 1
      if ($11 - w > 1e-7 || $11 - w < -1e-7 || $9 > 1e-7 || $9 < -1e-7 || $10 > 1e-7 || $10 < -1e-7) bad = 1
      p = $2 - 0.5 * t; if (p > 1e-9 || p < -1e-9) bad = 1; n++ }
     END { exit bad || n != 101 }' geo.out &&
    pass "geo: rotation, omega = (0, 0, 0.8) and position recovered" || fail "geo: not recovered"
# the same at the input's own times (no --rate/--at): 501 rows, the geodesic
run geo_default 0 "$R" fit --dt 0.1 --omega --precision 17 geo.txt
awk '!/^#/ { t = $1 - 100; w = 0.8; s = ($7 * sin(w * t / 2) + $8 * cos(w * t / 2) < 0) ? -1 : 1
      dz = s * $7 - sin(w * t / 2); dw = s * $8 - cos(w * t / 2)
      if (dz > 1e-9 || dz < -1e-9 || dw > 1e-9 || dw < -1e-9) bad = 1
      if ($11 - w > 1e-7 || $11 - w < -1e-7) bad = 1
      p = $2 - 0.5 * t; if (p > 1e-9 || p < -1e-9) bad = 1; n++ }
     END { exit bad || n != 501 }' geo_default.out &&
    pass "geo_default: 501 rows at the sample times, geodesic recovered" || fail "geo_default: not recovered"
awk '!/^#/ && NF { print $1 }' geo.txt > geo.times
awk '!/^#/ && NF { print $1 }' geo_default.out > geo_default.times
cmp -s geo.times geo_default.times &&
    pass "geo_default: timestamps text-identical" || fail "geo_default: timestamps differ"
awk '/rms residual/ { for (i = 1; i <= NF; i++) if ($i == "residual") r = $(i + 1) } END { exit !(r < 1e-6) }' geo.err &&
    pass "geo: rms residual ~ 0" || fail "geo: rms residual not ~ 0"

# ---- robust loss: 30 degree outliers on every 10th sample -----------------
awk '!/^#/ { t = $1 - 100; if (NR % 10 == 5) { a = (0.8 * t + 0.5236) / 2; $7 = sin(a); $8 = cos(a) } print }' geo.txt > outl.txt
run outl_plain 0 "$R" fit --dt 0.1 --rate 20 --precision 17 outl.txt
run outl_cauchy 0 "$R" fit --dt 0.1 --rate 20 --precision 17 --robust cauchy --scale 1 outl.txt
err() { # largest angle (deg) from the truth
    awk '!/^#/ { t = $1 - 100; d = $7 * sin(0.4 * t) + $8 * cos(0.4 * t); if (d < 0) d = -d; if (d > 1) d = 1
          a = 2 * atan2(sqrt(1 - d * d), d) * 57.29577951308232; if (a > m) m = a } END { printf "%.6f\n", m }' "$1"
}
ep=$(err outl_plain.out)
ec=$(err outl_cauchy.out)
awk -v p="$ep" -v c="$ec" 'BEGIN { exit !(p > 1 && c < 0.01) }' &&
    pass "outliers: plain fit off by $ep deg, cauchy by $ec deg" || fail "outliers: plain $ep deg, cauchy $ec deg"

# ---- gaps: lambda 0 cannot bridge a 1 s gap at dt 0.05 (exit 1, OUT kept) --
echo precious > keep_gap.txt
run gap_nolambda 1 "$R" fit --dt 0.05 --rate 50 --duplicates first -o keep_gap.txt "$GAP"
expect_err gap_nolambda "give --lambda > 0"
[ "$(cat keep_gap.txt)" = precious ] && pass "gap_nolambda: OUT untouched" || fail "gap_nolambda: OUT clobbered"
run gap_lambda 0 "$R" fit --dt 0.05 --lambda 1e-4 --rate 50 --duplicates first -o keep_gap.txt "$GAP"
n=$(datalines keep_gap.txt)
[ "$n" -ge 1500 ] && pass "gap_lambda: OUT written ($n samples, the gap filled)" || fail "gap_lambda: $n samples"
run gap_dups 2 "$R" fit --dt 0.05 --lambda 1e-4 --rate 50 "$GAP"
# ---- positions are fitted (smoothed), not interpolated ---------------------
# The geodesic of geo.txt with +-0.01 alternating noise on x (the line
# x = 0.5 t): a natural cubic spline through the samples would keep the
# +-0.01 zigzag at the sample times; the least-squares B-spline with
# dt = 0.1 (10 samples per knot) averages it out.
awk '!/^#/ { s = (NR % 2) ? 0.01 : -0.01; $2 = sprintf("%.17g", $2 + s) } { print }' geo.txt > pnoise.txt
run pnoise 0 "$R" fit --dt 0.1 --at pnoise.txt --precision 17 pnoise.txt
awk '!/^#/ { t = $1 - 100; p = $2 - 0.5 * t; s += p * p; n++ } END { r = sqrt(s / n); printf "%.6g\n", r; exit !(r < 0.002) }' pnoise.out > pnoise.rms &&
    pass "pnoise: position noise 0.01 averaged to rms $(cat pnoise.rms)" || fail "pnoise: position rms error $(cat pnoise.rms)"
awk '/position/ { for (i = 1; i <= NF; i++) if ($i == "position") r = $(i + 1) } END { exit !(r > 0.009 && r < 0.011) }' pnoise.err &&
    pass "pnoise: rms position residual ~ 0.01 reported" || fail "pnoise: rms position residual not reported"
# position outliers (0.5 on every 10th sample): huber with --position-scale
awk '!/^#/ { if (NR % 10 == 5) $2 = sprintf("%.17g", $2 + 0.5) } { print }' geo.txt > poutl.txt
run poutl_plain 0 "$R" fit --dt 0.1 --rate 20 --precision 17 poutl.txt
run poutl_huber 0 "$R" fit --dt 0.1 --rate 20 --precision 17 --robust huber --scale 1 --position-scale 0.001 poutl.txt
perr() { awk '!/^#/ { t = $1 - 100; p = $2 - 0.5 * t; if (p < 0) p = -p; if (p > m) m = p } END { printf "%.6f\n", m }' "$1"; }
pp=$(perr poutl_plain.out)
ph=$(perr poutl_huber.out)
awk -v p="$pp" -v h="$ph" 'BEGIN { exit !(p > 0.03 && h < 0.1 * p) }' &&
    pass "position outliers: plain off by $pp, huber by $ph" || fail "position outliers: plain $pp, huber $ph"
# a gap bridged by --lambda alone (--position-lambda defaults to it): the
# positions across the gap are written, finite
awk '!/^#/ { t = $1 - 100; if (t > 2 && t < 3) next } { print }' geo.txt > pgap.txt
run pgap 0 "$R" fit --dt 0.05 --lambda 1e-4 --rate 20 --precision 17 pgap.txt
awk '!/^#/ { t = $1 - 100; p = $2 - 0.5 * t; if (p < 0) p = -p; if (p > m) m = p } END { exit !(m < 1e-6) }' pgap.out &&
    pass "pgap: the line across the gap" || fail "pgap: line not kept across the gap"
run pgap_nop 1 "$R" fit --dt 0.05 --lambda 1e-4 --position-lambda 0 --rate 20 pgap.txt
expect_err pgap_nop "position-lambda > 0"

# malformed input
printf '1 0 0 0 0 0 0 1\n2 0 0 0 oops 0 0 1\n' > broken.txt
run broken 2 "$R" fit --dt 0.5 --rate 10 broken.txt
expect_err broken "broken.txt:2"
run missing 1 "$R" fit --dt 0.5 --rate 10 no-such-file.txt

echo "$fails failed"
[ "$fails" -eq 0 ]
