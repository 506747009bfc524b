/*
 * simd/karcher_kernel.h -- the fast path of the KARCHER window kernel
 * (src/smooth_karcher.c), written once over a lane type and included by
 * each target's file (not installed; no include guard: one instantiation
 * per translation unit). One window per lane: each lane performs the same
 * IEEE operations in the same order whatever its lane count and whatever
 * the other lanes hold, so a window gives the same bits on every target,
 * alone or beside others.
 *
 * Before including, define:
 *   ROT_I_KW_FN          the function's name (it is static)
 *   ROT_I_KW_V, ROT_I_KW_M     the lane type and its mask type; ROT_I_KW_N lanes (2 or 4)
 *   ROT_I_KW_NV          vectors per call at most (np <= ROT_I_KW_NV)
 *   ROT_I_KW_ADD, ROT_I_KW_SUB, ROT_I_KW_MUL, ROT_I_KW_DIV(a, b), ROT_I_KW_SQRT(a), ROT_I_KW_ABS(a), ROT_I_KW_K(c)
 *                  (splat), ROT_I_KW_XORSIGN(a, b) (a with its sign flipped
 *                  where b is negative), ROT_I_KW_GT, ROT_I_KW_LT, ROT_I_KW_LE (masks),
 *                  ROT_I_KW_AND (of masks), ROT_I_KW_TRUE(), ROT_I_KW_SELECT(m, a, b)
 *   ROT_I_KW_LD(p, d)    lanes p[0], p[d], p[2d], ... (d = 0: splat; d = 1: the
 *                  next windows)
 *   ROT_I_KW_BITS(m)     the mask as bits (bit h = lane h)
 *   ROT_I_KW_MASK(b)     bits as a mask
 *   ROT_I_KW_LANE(v, h)  lane h of v
 * and include simd/karcher_lanes.h and kw_common (smooth_karcher.h).
 *
 * The algorithm (Manton 2004; Hartley et al. 2013, Alg. 1, as rot_mean's
 * KARCHER kernel): start m = normalise(sum w_j sign(q_j . c) q_j) (the
 * centre-aligned QUAT mean, c the centre sample), then
 * m <- normalise(m Exp(delta)), delta = sum w_j Log(m^* q_j) / W, Log the
 * rational Log's factor, Exp the series of rot_i_quat_exp (1/40320 and
 * 1/362880 as products), normalise the near-unit series of
 * rot_i_quat_normalize_near_unit; stopped by rot_i_karcher_stop. A lane
 * leaves the fast path (the caller takes the general route) when a sample
 * of non-zero weight is not within pi/8 of c, a Log is outside ROT_I_KW_LOG_T, a
 * step outside the Exp series, the renormalisation outside the near-unit
 * series, or the iterations reach max_iter or ROT_I_KW_FAST_MAX_IT.
 */

static unsigned ROT_I_KW_FN(const rot_i_kw_pair *pr, int np, size_t d, const double *w, size_t m,
                      double wsum, size_t centre, double tol, int max_iter, rot_quat *out,
                      int *it, double *step)
{
    const ROT_I_KW_V zero = ROT_I_KW_K(0.0), one = ROT_I_KW_K(1.0);
    ROT_I_KW_V mx[ROT_I_KW_NV], my[ROT_I_KW_NV], mz[ROT_I_KW_NV], mw[ROT_I_KW_NV];
    const unsigned lane_all = (1u << ROT_I_KW_N) - 1u;
    const unsigned all = (1u << (ROT_I_KW_N * np)) - 1u;
    unsigned active = 0;
    for (int g = 0; g < np; g++) {
        const rot_i_kw_pair q = pr[g];
        ROT_I_KW_V cx = ROT_I_KW_LD(q.x + centre, d), cy = ROT_I_KW_LD(q.y + centre, d);
        ROT_I_KW_V cz = ROT_I_KW_LD(q.z + centre, d), cw = ROT_I_KW_LD(q.w + centre, d);
        ROT_I_KW_V sx = zero, sy = zero, sz = zero, sw = zero;
        ROT_I_KW_M good = ROT_I_KW_TRUE();
        for (size_t j = 0; j < m; j++) {
            double wj = w ? w[j] : 1.0;
            if (!(wj > 0.0))
                continue;
            ROT_I_KW_V bx = ROT_I_KW_LD(q.x + j, d), by = ROT_I_KW_LD(q.y + j, d);
            ROT_I_KW_V bz = ROT_I_KW_LD(q.z + j, d), bw = ROT_I_KW_LD(q.w + j, d);
            ROT_I_KW_V dt = ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_MUL(bx, cx), ROT_I_KW_MUL(by, cy)), ROT_I_KW_MUL(bz, cz)),
                             ROT_I_KW_MUL(bw, cw));
            good = ROT_I_KW_AND(good, ROT_I_KW_GT(ROT_I_KW_ABS(dt), ROT_I_KW_K(ROT_I_KW_COS_FAST)));
            ROT_I_KW_V ws = ROT_I_KW_XORSIGN(ROT_I_KW_K(wj), dt);
            sx = ROT_I_KW_ADD(sx, ROT_I_KW_MUL(ws, bx));
            sy = ROT_I_KW_ADD(sy, ROT_I_KW_MUL(ws, by));
            sz = ROT_I_KW_ADD(sz, ROT_I_KW_MUL(ws, bz));
            sw = ROT_I_KW_ADD(sw, ROT_I_KW_MUL(ws, bw));
        }
        ROT_I_KW_V n2 = ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_MUL(sx, sx), ROT_I_KW_MUL(sy, sy)), ROT_I_KW_MUL(sz, sz)),
                         ROT_I_KW_MUL(sw, sw));
        good = ROT_I_KW_AND(good, ROT_I_KW_AND(ROT_I_KW_GT(n2, ROT_I_KW_K(ROT_SAFE_SQ_MIN)),
                                   ROT_I_KW_LT(n2, ROT_I_KW_K(ROT_SAFE_SQ_MAX))));
        ROT_I_KW_V inv = ROT_I_KW_DIV(one, ROT_I_KW_SQRT(n2));
        mx[g] = ROT_I_KW_MUL(sx, inv);
        my[g] = ROT_I_KW_MUL(sy, inv);
        mz[g] = ROT_I_KW_MUL(sz, inv);
        mw[g] = ROT_I_KW_MUL(sw, inv);
        active |= ROT_I_KW_BITS(good) << (ROT_I_KW_N * g);
    }
    unsigned failed = all & ~active;
    double prev[ROT_I_KW_N * ROT_I_KW_NV];
    for (int l = 0; l < ROT_I_KW_N * np; l++) {
        it[l] = 0;
        prev[l] = HUGE_VAL;
        step[l] = 0.0;
    }
    const ROT_I_KW_V iw = ROT_I_KW_K(1.0 / wsum), neg = ROT_I_KW_K(-1.0);
    while (active) {
        ROT_I_KW_V stp[ROT_I_KW_NV];
        unsigned gbits[ROT_I_KW_NV];
        for (int g = 0; g < np; g++) {
            unsigned act = (active >> (ROT_I_KW_N * g)) & lane_all;
            if (!act) {
                gbits[g] = 0;
                stp[g] = zero;
                continue;
            }
            const rot_i_kw_pair q = pr[g];
            /* m^* (the conjugate: vector part negated) */
            ROT_I_KW_V ax = ROT_I_KW_MUL(mx[g], neg), ay = ROT_I_KW_MUL(my[g], neg);
            ROT_I_KW_V az = ROT_I_KW_MUL(mz[g], neg), aw = mw[g];
            ROT_I_KW_V gx = zero, gy = zero, gz = zero;
            ROT_I_KW_M in_all = ROT_I_KW_TRUE();
            for (size_t j = 0; j < m; j++) {
                double wj = w ? w[j] : 1.0;
                if (!(wj > 0.0))
                    continue;
                ROT_I_KW_V bx = ROT_I_KW_LD(q.x + j, d), by = ROT_I_KW_LD(q.y + j, d);
                ROT_I_KW_V bz = ROT_I_KW_LD(q.z + j, d), bw = ROT_I_KW_LD(q.w + j, d);
                ROT_I_KW_V rx, ry, rz, rw, sv, cv, f;
                ROT_I_KARCHER_QMUL_OPS(ROT_I_KW_ADD, ROT_I_KW_SUB, ROT_I_KW_MUL, ax, ay, az, aw, bx, by, bz, bw, rx,
                                       ry, rz, rw);
                ROT_I_KARCHER_LOGF_OPS(ROT_I_KW_V, ROT_I_KW_ADD, ROT_I_KW_MUL, ROT_I_KW_DIV, ROT_I_KW_K, rx, ry, rz, rw, sv, cv,
                                       f);
                /* w_j theta/|vec|, within ROT_I_KW_LOG_T of the range */
                ROT_I_KW_V fw = ROT_I_KW_MUL(ROT_I_KW_K(wj), f);
                in_all = ROT_I_KW_AND(in_all, ROT_I_KW_LE(sv, ROT_I_KW_MUL(ROT_I_KW_K(ROT_I_KW_LOG_T), cv)));
                gx = ROT_I_KW_ADD(gx, ROT_I_KW_MUL(rx, fw));
                gy = ROT_I_KW_ADD(gy, ROT_I_KW_MUL(ry, fw));
                gz = ROT_I_KW_ADD(gz, ROT_I_KW_MUL(rz, fw));
            }
            /* delta = g / W; Exp(delta) by rot_i_quat_exp's series */
            ROT_I_KW_V dx = ROT_I_KW_MUL(gx, iw), dy = ROT_I_KW_MUL(gy, iw), dz = ROT_I_KW_MUL(gz, iw);
            ROT_I_KW_V dd = ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_MUL(dx, dx), ROT_I_KW_MUL(dy, dy)), ROT_I_KW_MUL(dz, dz));
            stp[g] = ROT_I_KW_SQRT(dd);
            ROT_I_KW_V x2 = ROT_I_KW_MUL(ROT_I_KW_K(0.25), dd);
            ROT_I_KW_V c = ROT_I_KW_SUB(ROT_I_KW_K(1.0 / 720.0), ROT_I_KW_MUL(x2, ROT_I_KW_K(1.0 / 40320.0)));
            c = ROT_I_KW_SUB(ROT_I_KW_K(1.0 / 24.0), ROT_I_KW_MUL(x2, c));
            c = ROT_I_KW_SUB(ROT_I_KW_K(0.5), ROT_I_KW_MUL(x2, c));
            c = ROT_I_KW_SUB(one, ROT_I_KW_MUL(x2, c));
            ROT_I_KW_V k = ROT_I_KW_SUB(ROT_I_KW_K(1.0 / 5040.0), ROT_I_KW_MUL(x2, ROT_I_KW_K(1.0 / 362880.0)));
            k = ROT_I_KW_SUB(ROT_I_KW_K(1.0 / 120.0), ROT_I_KW_MUL(x2, k));
            k = ROT_I_KW_SUB(ROT_I_KW_K(1.0 / 6.0), ROT_I_KW_MUL(x2, k));
            k = ROT_I_KW_MUL(ROT_I_KW_K(0.5), ROT_I_KW_SUB(one, ROT_I_KW_MUL(x2, k)));
            ROT_I_KW_V ex = ROT_I_KW_MUL(dx, k), ey = ROT_I_KW_MUL(dy, k), ez = ROT_I_KW_MUL(dz, k);
            /* m Exp(delta), renormalised by the near-unit series */
            ROT_I_KW_V rx, ry, rz, rw;
            ROT_I_KARCHER_QMUL_OPS(ROT_I_KW_ADD, ROT_I_KW_SUB, ROT_I_KW_MUL, mx[g], my[g], mz[g], mw[g], ex, ey, ez,
                                   c, rx, ry, rz, rw);
            ROT_I_KW_V e = ROT_I_KW_SUB(
                ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_ADD(ROT_I_KW_MUL(rx, rx), ROT_I_KW_MUL(ry, ry)), ROT_I_KW_MUL(rz, rz)),
                       ROT_I_KW_MUL(rw, rw)),
                one);
            ROT_I_KW_V inv = ROT_I_KW_SUB(one, ROT_I_KW_MUL(e, ROT_I_KW_SUB(ROT_I_KW_K(0.5), ROT_I_KW_MUL(ROT_I_KW_K(0.375), e))));
            ROT_I_KW_M good = ROT_I_KW_AND(in_all, ROT_I_KW_AND(ROT_I_KW_LE(dd, ROT_I_KW_K(ROT_I_KW_EXP_SERIES_T2)),
                                              ROT_I_KW_LE(ROT_I_KW_ABS(e), ROT_I_KW_K(ROT_I_NEAR_UNIT))));
            gbits[g] = ROT_I_KW_BITS(good) << (ROT_I_KW_N * g);
            /* lanes already stopped keep their estimate */
            ROT_I_KW_M am = ROT_I_KW_MASK(act);
            mx[g] = ROT_I_KW_SELECT(am, ROT_I_KW_MUL(rx, inv), mx[g]);
            my[g] = ROT_I_KW_SELECT(am, ROT_I_KW_MUL(ry, inv), my[g]);
            mz[g] = ROT_I_KW_SELECT(am, ROT_I_KW_MUL(rz, inv), mz[g]);
            mw[g] = ROT_I_KW_SELECT(am, ROT_I_KW_MUL(rw, inv), mw[g]);
        }
        for (int g = 0; g < np; g++) {
            for (int h = 0; h < ROT_I_KW_N; h++) {
                int l = ROT_I_KW_N * g + h;
                unsigned bit = 1u << l;
                if (!(active & bit))
                    continue;
                if (!(gbits[g] & bit)) {
                    failed |= bit;
                    active &= ~bit;
                    continue;
                }
                double sl = ROT_I_KW_LANE(stp[g], h);
                it[l]++;
                step[l] = sl;
                if (rot_i_karcher_stop(sl, prev[l], tol)) {
                    active &= ~bit;
                } else if (it[l] >= max_iter || it[l] >= ROT_I_KW_FAST_MAX_IT) {
                    failed |= bit; /* the general route decides */
                    active &= ~bit;
                }
                prev[l] = sl;
            }
        }
    }
    unsigned done = all & ~failed;
    for (int g = 0; g < np; g++) {
        for (int h = 0; h < ROT_I_KW_N; h++) {
            int l = ROT_I_KW_N * g + h;
            if (done & (1u << l))
                out[l] = rot_i_quat_canonical(rot_i_quat(ROT_I_KW_LANE(mx[g], h), ROT_I_KW_LANE(my[g], h),
                                                         ROT_I_KW_LANE(mz[g], h), ROT_I_KW_LANE(mw[g], h)));
        }
    }
    return done;
}
