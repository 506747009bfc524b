#!/bin/sh
# cli_smooth_test.sh -- `rotkit smooth` in seconds, across gaps, with the
# exponential smoother and the bounded correction, and the streaming
# `rotkit mean`, on the recorded data.
# Usage: cli_smooth_test.sh ROTKIT REF DATA_DIR DUPS_GAP WORK_DIR
#   ROTKIT    the rotkit executable
#   REF       tests/cli_smooth_ref (the library's batch functions on a file)
#   DATA_DIR  examples/data/tum-fr1-xyz
#   DUPS_GAP  tests/data/fr1xyz_dups_gap.txt (19 repeated lines, a 1 s
#             cut-out at t - t0 = 20 s, the recording's 110 ms gap at 10.17 s)
#   WORK_DIR  a scratch directory (created, emptied)
# Plain POSIX sh + awk; prints one line per check and exits 1 if any failed.
set -u
R=$1
REF=$2
D=$3
DG=$4
W=$5
rm -rf "$W"
mkdir -p "$W" || exit 1
# (sourced before the cd: $0 may be a relative path)
. "$(dirname "$0")/cli_lib.sh" # fails, pass, fail, run, expect_err
cd "$W" || exit 1
GT=$D/groundtruth.txt
ORB=$D/orb-keyframes.txt
EST=$D/rgbdslam-estimate.txt
check() { if [ "$2" -eq 0 ]; then pass "$1"; else fail "$1"; fi; }


# one_error NAME: exactly one line of NAME.err is a message of the command
one_error() {
    n=$(grep -c '^rotkit' "$1.err")
    if [ "$n" -eq 1 ]; then pass "$1: one error line"; else
        fail "$1: $n error lines"
        sed 's/^/     | /' "$1.err" | head -5
    fi
}

# same A B [TOL]: two trajectory files have the same timestamps (as text)
# and poses within TOL (default 0: the same doubles) in every number.
same() {
    awk -v tol="${3:-0}" '
        NR == FNR { if (!/^#/ && NF) { k++; for (i = 1; i <= 8; i++) v[k, i] = $i } next }
        !/^#/ && NF { j++; if ($1 != v[j, 1]) bad = 1
            for (i = 2; i <= 8; i++) { d = $i - v[j, i]; if (d < 0) d = -d; if (d > m) m = d } }
        END { if (j != k) bad = 1; if (m > tol) bad = 1
              if (bad) printf "%d and %d lines, largest difference %.3g\n", k, j, m; exit bad }' "$1" "$2"
}

# ---- data ----------------------------------------------------------------
# the test file without its repeated lines (the first of each run kept)
awk '!/^#/ && NF && $1 == p { next } { print } !/^#/ && NF { p = $1 }' "$DG" > dg.txt
T0=$(awk '!/^#/ && NF { print $1; exit }' dg.txt)
# the two sides of the 1 s cut-out, each a file of its own
awk -v t0="$T0" '/^#/ || !NF || $1 - t0 < 20.5' dg.txt > dg_a.txt
awk -v t0="$T0" '/^#/ || !NF || $1 - t0 > 20.5' dg.txt > dg_b.txt
# 9000 samples whose rate goes from 100 Hz to 2000 Hz after 5000 (the
# timed smoother's ring must grow past what the first 4096 suggest)
awk 'BEGIN { t = 0; srand(7)
    for (i = 0; i < 9000; i++) { t += (i < 5000 ? 0.01 : 0.0005)
        a = 0.3 * sin(t) + 0.01 * (rand() - 0.5); b = 0.2 * cos(1.3 * t) + 0.01 * (rand() - 0.5)
        printf "%.6f %.4f %.4f 0 %.6f %.6f 0 %.6f\n", 100 + t, t, sin(t), a, b, sqrt(1 - a * a - b * b) } }' > dense.txt
# a half turn about z and more: 101 rotations 0 .. 200 deg (unique mean at
# 100 deg, but the last ones lie more than 90 deg from the first), signs
# flipped on every third
awk 'BEGIN { for (i = 0; i <= 100; i++) { a = i * 3.14159265358979 / 180; s = (i % 3 == 0) ? -1 : 1
    printf "%d.0 %d 0 0 0 0 %.9f %.9f\n", i, i, s * sin(a), s * cos(a) } }' > spin.txt

# ---- help ------------------------------------------------------------------
run help_smooth 0 "$R" smooth --help
for o in --window --max-gap --tau --causal --max-correction --correction "in SECONDS"; do
    grep -q -- "$o" help_smooth.out && pass "help mentions $o" || fail "help lacks $o"
done

# ---- usage errors: exit 2, one error line each -------------------------------
i=0
while IFS="|" read -r args msg; do
    i=$((i + 1))
    # shellcheck disable=SC2086 # args is a word list
    run "usage_$i" 2 "$R" smooth $args "$GT" && expect_err "usage_$i" "$msg" && one_error "usage_$i"
done <<'EOF'
--width -3|--width must be an odd positive integer
--width 4|--width must be an odd positive integer
--width 5 --window 0.1|not both
|--window SECONDS
--window 0|--window must be a positive number of seconds
--window -1|--window must be a positive number of seconds
--window abc|--window must be a positive number of seconds
--window 0.1 --kernel binomial|is for --width
--width 5 --kernel triweight|is for --window
--window 0.1 --kernel box --sigma 0.1|--sigma is only for --kernel gaussian
--window 0.1 --kernel gaussian --sigma 0|--sigma must be a positive number of seconds
--method exp|--method exp needs --tau
--method exp --tau 0|--tau must be a positive number of seconds
--method exp --tau 0.1 --width 5|--method exp takes --tau SECONDS
--window 0.1 --tau 0.1|--tau is for --method exp
--window 0.1 --causal|--causal is for --method exp
--window 0.1 --max-gap 0|--max-gap must be a positive number of seconds
--window 0.1 --max-gap -1|--max-gap must be a positive number of seconds
--window 0.1 --max-correction 0|--max-correction must be a positive number of degrees
--window 0.1 --correction=1|--correction takes no value
--method median --width 3|unknown method 'median'
EOF

# bad data: FILE:LINE, exit 2
printf '1.0 0 0 0 0 0 0 1\n2.0 0 0 0 nan 0 0 1\n' > nan.txt
for m in "--window 0.5" "--method exp --tau 0.1" "--window 0.5 --max-correction 1"; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    run "baddata_$i" 2 "$R" smooth $m nan.txt && expect_err "baddata_$i" "nan.txt:2:"
done

# a window spanning more than a half turn has no mean: exit 1, FILE:LINE
for opt in "--window 300" "--width 201" "--method karcher --window 300" "--window 300 --max-correction 1"; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    run "spread_$i" 1 "$R" smooth $opt spin.txt && expect_err "spread_$i" "spin.txt:1: window around sample 0" &&
        one_error "spread_$i"
done

# ---- --window: the library's rot_pose_smooth_timed, bit for bit --------------
# (streaming with a ring that grows, batch in the reference; max-gap 0.05 s
# gives the same segments as the automatic 10 x median step = 0.1 s)
for m in quat svd karcher; do
    for k in triweight gaussian box; do
        run "window_${m}_$k" 0 "$R" smooth --method "$m" --window 0.15 --kernel "$k" dg.txt
        "$REF" timed "$m" "$k" 0.075 0.05 dg.txt > ref.txt
        same "window_${m}_$k.out" ref.txt && pass "window_${m}_$k = rot_pose_smooth_timed" ||
            fail "window_${m}_$k = rot_pose_smooth_timed"
    done
done
# the automatic max-gap is stated, with the largest gap's line
expect_err window_quat_triweight "2 gaps longer than 0.1 s"
expect_err window_quat_triweight "the largest, 1.01 s, before line"
# --sigma is in seconds with --window: window/6 is the default
run window_sigma 0 "$R" smooth --window 0.15 --kernel gaussian --sigma 0.025 dg.txt
# (the default is H/3 = 0.075/3, which differs from 0.025 in its last bit)
same window_sigma.out window_quat_gaussian.out 1e-14 && pass "--sigma 0.025 s = the default for 0.15 s" ||
    fail "--sigma 0.025 s = the default for 0.15 s"
# standard input streams the same
run window_stdin 0 sh -c "cat dg.txt | '$R' smooth --window 0.15 -"
cmp -s window_stdin.out window_quat_triweight.out && pass "window_stdin = file" || fail "window_stdin = file"
# the ring grows when the data get denser (100 Hz, then 2000 Hz)
for mk in quat:triweight svd:gaussian karcher:box; do
    m=${mk%%:*}
    k=${mk#*:}
    run "dense_$m" 0 "$R" smooth --method "$m" --window 0.15 --kernel "$k" --max-gap inf dense.txt
    "$REF" timed "$m" "$k" 0.075 inf dense.txt > ref.txt
    same "dense_$m.out" ref.txt && pass "dense_$m = rot_pose_smooth_timed" || fail "dense_$m = rot_pose_smooth_timed"
done
# seconds for every format: EuRoC nanoseconds give the same windows
run to_euroc 0 "$R" smooth --width 1 --out-format euroc dg.txt
run euroc_window 0 "$R" smooth --format euroc --out-format tum --window 0.15 to_euroc.out
awk '!/^#/ { $1 = sprintf("%.6f", $1) } { print }' window_quat_triweight.out > a.txt
awk '!/^#/ { $1 = sprintf("%.6f", $1) } { print }' euroc_window.out > b.txt
# (TUM seconds near 1.3e9 are doubles 2.4e-7 s apart, EuRoC's relative
# times are exact: the weights differ by ~2e-7 / 0.075 s relative)
same a.txt b.txt 1e-6 && pass "euroc ns = tum s windows" || fail "euroc ns = tum s windows"

# the file as recorded, with its repeated lines: refused by default (both
# lines and the option named), --duplicates first = the deduplicated copy
run dups_refused 2 "$R" smooth --window 0.15 "$DG" && expect_err dups_refused "--duplicates" && one_error dups_refused
run dups_first 0 "$R" smooth --window 0.15 --duplicates first "$DG"
cmp -s dups_first.out window_quat_triweight.out && pass "dups_first = the deduplicated copy" ||
    fail "dups_first = the deduplicated copy"
for p in last mean; do
    run "dups_$p" 0 "$R" smooth --window 0.15 --duplicates "$p" "$DG"
    [ "$(grep -c -v '^#' "dups_$p.out")" -eq "$(grep -c -v '^#' dg.txt)" ] && pass "dups_$p: one pose per time" ||
        fail "dups_$p: one pose per time"
done
run gap_auto_word 0 "$R" smooth --window 0.15 --max-gap auto dg.txt
cmp -s gap_auto_word.out window_quat_triweight.out && pass "--max-gap auto = the default" || fail "--max-gap auto = the default"

# ---- --width and exp: the library's batch functions on each segment ----------
for k in box binomial gaussian; do
    run "width_$k" 0 "$R" smooth --width 15 --kernel "$k" dg.txt
    "$REF" width quat "$k" 15 0.05 dg.txt > ref.txt
    same "width_$k.out" ref.txt && pass "width_$k = rot_pose_smooth per segment" ||
        fail "width_$k = rot_pose_smooth per segment"
done
run exp 0 "$R" smooth --method exp --tau 0.05 dg.txt
"$REF" exp 0.05 0.05 dg.txt > ref.txt
same exp.out ref.txt && pass "exp = rot_pose_smooth_exp" || fail "exp = rot_pose_smooth_exp"
expect_err exp "the filter restarts after them"
run exp_causal 0 "$R" smooth --method exp --tau 0.05 --causal dg.txt
cmp -s exp.out exp_causal.out && fail "--causal changes nothing" || pass "--causal is another filter"

# ---- no window crosses a gap -------------------------------------------------
# (1) each side of the 1 s gap smoothed alone gives the same outputs
for opt in "--window 0.15" "--window 3" "--width 15 --kernel gaussian" "--width 301" "--method exp --tau 0.05"; do
    tag=$(echo "$opt" | tr -c 'a-z0-9' '_')
    # shellcheck disable=SC2086
    "$R" smooth $opt --max-gap 0.5 dg.txt > all.txt 2>/dev/null &&
        "$R" smooth $opt --max-gap 0.5 dg_a.txt > a.txt 2>/dev/null &&
        "$R" smooth $opt --max-gap 0.5 dg_b.txt > b.txt 2>/dev/null
    grep -v '^#' a.txt > ab.txt
    grep -v '^#' b.txt >> ab.txt
    grep -v '^#' all.txt | cmp -s - ab.txt && pass "gap$tag: each side alone gives the same" ||
        fail "gap$tag: each side alone gives the same"
done
# (2) how far smoothing moves the poses beside the 1 s gap (t - t0 within
# 0.6 s of it) and elsewhere: rotation (deg) and position (m)
moved() {
    awk -v t0="$T0" 'NR == FNR { if (!/^#/ && NF) { k++; for (i = 1; i <= 8; i++) v[k, i] = $i } next }
        !/^#/ && NF { j++; d = 0; n1 = 0; n2 = 0
            for (i = 5; i <= 8; i++) { d += $i * v[j, i]; n1 += $i * $i; n2 += v[j, i] * v[j, i] }
            d /= sqrt(n1 * n2); if (d < 0) d = -d; if (d > 1) d = 1
            a = 2 * atan2(sqrt(1 - d * d), d) * 57.29577951308232
            p = sqrt(($2 - v[j, 2]) ^ 2 + ($3 - v[j, 3]) ^ 2 + ($4 - v[j, 4]) ^ 2)
            t = $1 - t0
            if (t > 19.4 && t < 21.6) { if (a > an) an = a; if (p > pn) pn = p }
            else { if (a > ae) ae = a; if (p > pe) pe = p } }
        END { printf "%.6f %.6f %.6f %.6f\n", an, pn, ae, pe }' dg.txt "$1"
}
for opt in "--window 0.15" "--window 0.5" "--width 15 --kernel gaussian" "--width 51"; do
    tag=$(echo "$opt" | tr -c 'a-z0-9' '_')
    # shellcheck disable=SC2086
    "$R" smooth $opt dg.txt > s.txt 2>/dev/null
    set -- $(moved s.txt)
    echo "     $opt: beside the gap $1 deg, $2 m; elsewhere $3 deg, $4 m"
    awk -v a="$1" -v b="$3" 'BEGIN { exit !(a <= b) }' && pass "gap$tag: rotations beside the gap move no more than elsewhere" ||
        fail "gap$tag: rotations beside the gap move more than elsewhere"
    # positions too where the window is in time (the local linear fit has no
    # lag at a window cut by the gap; the sample-count mean does lag)
    case $opt in --window*)
        awk -v a="$2" -v b="$4" 'BEGIN { exit !(a <= b) }' && pass "gap$tag: positions beside the gap move no more than elsewhere" ||
            fail "gap$tag: positions beside the gap move more than elsewhere" ;;
    esac
done
# the sample-count window that crosses the gap (--max-gap inf) does move the
# poses beside it: the measure above sees the crossing
"$R" smooth --width 51 --max-gap inf dg.txt > s.txt 2>/dev/null
set -- $(moved s.txt)
echo "     --width 51 --max-gap inf: beside the gap $1 deg, $2 m; elsewhere $3 deg, $4 m"
awk -v a="$2" -v b="$4" 'BEGIN { exit !(a > 3 * b) }' && pass "crossing the gap moves positions beside it" ||
    fail "crossing the gap does not show"

# ---- --max-correction: the correction never exceeds the bound ----------------
for opt in "--window 0.15" "--width 31 --kernel binomial" "--method exp --tau 0.1" "--method karcher --window 0.3"; do
    for b in 0.05 0.3 2; do
        tag=$(echo "$opt $b" | tr -c 'a-z0-9.' '_')
        # shellcheck disable=SC2086
        run "bound$tag" 0 "$R" smooth $opt --max-correction "$b" dg.txt || continue
        expect_err "bound$tag" "largest correction"
        # rot_quat_distance(raw, out) <= bound (reading the printed output
        # back normalises it again: a few ulps, at most 1e-15 rad)
        worst=$("$REF" bound dg.txt "bound$tag.out" "$b") && pass "bound$tag: within $b deg (largest $worst)" ||
            fail "bound$tag: $worst deg > $b"
        # --correction: raw * correction = the bounded output, angle <= bound
        # (awk's own arithmetic: 1e-12 of rounding), |position| kept
        # shellcheck disable=SC2086
        "$R" smooth $opt --max-correction "$b" --correction dg.txt > corr.txt 2>/dev/null
        awk -v b="$b" 'FILENAME == ARGV[1] { if (!/^#/ && NF) { k++; for (i = 1; i <= 8; i++) r[k, i] = $i } next }
            FILENAME == ARGV[2] { if (!/^#/ && NF) { j++; for (i = 1; i <= 8; i++) s[j, i] = $i } next }
            !/^#/ && NF { m++
                ax = r[m, 5]; ay = r[m, 6]; az = r[m, 7]; aw = r[m, 8]; nn = sqrt(ax*ax + ay*ay + az*az + aw*aw)
                ax /= nn; ay /= nn; az /= nn; aw /= nn
                bx = $5; by = $6; bz = $7; bw = $8
                if (bw < 0) bad = 1
                ang = 2 * atan2(sqrt(bx*bx + by*by + bz*bz), bw) * 57.29577951308232
                if (ang > b * (1 + 1e-12)) bad = 1
                # raw * correction (Hamilton product)
                px = aw*bx + ax*bw + ay*bz - az*by; py = aw*by - ax*bz + ay*bw + az*bx
                pz = aw*bz + ax*by - ay*bx + az*bw; pw = aw*bw - ax*bx - ay*by - az*bz
                d = px*s[m, 5] + py*s[m, 6] + pz*s[m, 7] + pw*s[m, 8]; if (d < 0) d = -d
                if (1 - d > 1e-12) bad = 1
                dp = sqrt((s[m, 2] - r[m, 2])^2 + (s[m, 3] - r[m, 3])^2 + (s[m, 4] - r[m, 4])^2)
                if ((sqrt($2*$2 + $3*$3 + $4*$4) - dp)^2 > 1e-24) bad = 1 }
            END { exit bad || m != k || j != k }' dg.txt "bound$tag.out" corr.txt &&
            pass "bound$tag: --correction = raw^-1 out, within the bound" ||
            fail "bound$tag: --correction = raw^-1 out, within the bound"
    done
done
# a bound that never binds changes nothing
run bound_loose 0 "$R" smooth --window 0.15 --max-correction 90 dg.txt
# (the same rotations, normalised once more: a few ulps)
same bound_loose.out window_quat_triweight.out 1e-15 && pass "bound_loose = unbounded" || fail "bound_loose = unbounded"
expect_err bound_loose "the bound limited 0 of $(grep -c -v '^#' dg.txt) samples"
# --correction without a bound: raw^-1 smoothed
run corr_free 0 "$R" smooth --window 0.15 --correction dg.txt
awk 'NR == FNR { if (!/^#/ && NF) { k++; w[k] = $8 } next } !/^#/ && NF { j++; if ($8 < 0) bad = 1 } END { exit bad || j != k }' dg.txt corr_free.out &&
    pass "corr_free: one canonical correction per sample" || fail "corr_free"

# ---- mean: streaming quat/svd = rot_pose_mean in memory -----------------------
for f in "$GT" "$ORB" "$EST" dg.txt spin.txt; do
    b=$(basename "$f" .txt)
    for m in quat svd; do
        run "mean_${m}_$b" 0 "$R" mean --method "$m" "$f" || continue
        "$REF" mean "$m" "$f" > ref.txt
        # the quaternion to 1e-15, the position exactly; the time (relative
        # in ref.txt; awk subtracts t0 ~ 1.3e9 s in doubles) to 1e-6 s
        awk -v t0="$(awk '!/^#/ && NF { print $1; exit }' "$f")" '
            NR == FNR { if (!/^#/) for (i = 1; i <= 8; i++) v[i] = $i; next }
            !/^#/ { for (i = 2; i <= 4; i++) if ($i != v[i]) bad = 1
                    for (i = 5; i <= 8; i++) { d = $i - v[i]; if (d < 0) d = -d; if (d > 1e-15) bad = 1 }
                    d = $1 - t0 - v[1]; if (d < 0) d = -d; if (d > 1e-6) bad = 1; n++ }
            END { exit bad || n != 1 }' ref.txt "mean_${m}_$b.out" &&
            pass "mean_${m}_$b = rot_pose_mean" || fail "mean_${m}_$b = rot_pose_mean"
    done
done
# spread past 90 deg from the first sample: quat reads the file twice; from a
# pipe it cannot, and says what to do (a seekable stdin is fine)
run mean_pipe 2 sh -c "cat spin.txt | '$R' mean --method quat -" && expect_err mean_pipe "--method svd" && one_error mean_pipe
run mean_redirect 0 sh -c "'$R' mean --method quat - < spin.txt"
cmp -s mean_redirect.out mean_quat_spin.out && pass "mean_redirect = file" || fail "mean_redirect = file"
run mean_pipe_svd 0 sh -c "cat spin.txt | '$R' mean --method svd -"
cmp -s mean_pipe_svd.out mean_svd_spin.out && pass "mean_pipe_svd = file" || fail "mean_pipe_svd = file"
run mean_pipe_gt 0 sh -c "cat '$GT' | '$R' mean --method quat -"
cmp -s mean_pipe_gt.out mean_quat_groundtruth.out && pass "mean_pipe_gt = file (one pass)" || fail "mean_pipe_gt = file"
# Karcher refuses the spread data and suggests quat or svd
run mean_karcher_spread 1 "$R" mean spin.txt && expect_err mean_karcher_spread "not unique" &&
    expect_err mean_karcher_spread "--method quat or --method svd" && one_error mean_karcher_spread
# a half turn apart: no unique mean for any method
printf '1.0 0 0 0 0 0 0 1\n2.0 0 0 0 1 0 0 0\n' > halfturn.txt
for m in quat svd; do
    run "mean_${m}_halfturn" 1 "$R" mean --method "$m" halfturn.txt && expect_err "mean_${m}_halfturn" "not unique"
done
run mean_empty 2 "$R" mean --method svd nan.txt && expect_err mean_empty "nan.txt:2:"
for m in quat svd; do
    run "mean_${m}_missing" 1 "$R" mean --method "$m" does-not-exist.txt && one_error "mean_${m}_missing"
done
run smooth_missing 1 "$R" smooth --window 0.1 does-not-exist.txt && one_error smooth_missing

echo
if [ "$fails" -ne 0 ]; then
    echo "cli_smooth_test: $fails check(s) failed"
    exit 1
fi
echo "cli_smooth_test: all checks passed"
exit 0
