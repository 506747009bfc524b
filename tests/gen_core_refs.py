#!/usr/bin/python3
"""Reference values for the quaternion / SO(3) / SVD / Euler core.

Independent of rotkit: every value is computed with mpmath at 50 digits (or
more where a closed form cancels) from the exact double inputs written in
the same row, and cross-checked inside this script against a second method
(mpmath.expm for exp, J J^-1 = I for the Jacobians, Horn's quaternion
eigenvector method for the nearest rotation, scipy for Euler angles).
Deterministic (fixed seed). Run:  /usr/bin/python3 tests/gen_core_refs.py
Writes tests/data/core_{coef,exp,quat,pair,svd,euler_from,euler_to}.txt.
Doubles are printed with repr (shortest string that round-trips exactly).
"""
import math
import os
import random

import mpmath as mp
from mpmath import mpf
import numpy as np
from scipy.spatial.transform import Rotation

mp.mp.dps = 50
rng = random.Random(20261213)
HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
PI = math.pi  # the double just below pi
nb = lambda x: math.nextafter(x, -math.inf)
na = lambda x: math.nextafter(x, math.inf)

# Angles of the spec, and both sides of every series threshold in the code:
# rot_i_sinc 1e-4 (hit at t by coef_a, at t/2 by coef_b, exp and the
# Jacobians, so 2e-4 in t), coef_d 2.5, coef_c 3.0.
ANGLES = [0.0, 5e-324, 1e-300, 1e-10, 1e-8, 2e-8, 1e-7,
          1e-6, 1e-5, nb(1e-4), 1e-4, na(1e-4), nb(2e-4), 2e-4, na(2e-4), 1e-3,
          3e-3, 6e-3, 1e-2, 2e-2, 4e-2, 0.1, 0.3, 1.0,
          2.0, nb(2.5), 2.5, na(2.5), nb(3.0), 3.0, na(3.0),
          PI - 1e-6, PI - 1e-12, PI]


def r(x):
    return repr(float(x))


def write(name, header, rows):
    with open(os.path.join(HERE, name), "w") as f:
        for h in header:
            f.write("# " + h + "\n")
        for row in rows:
            f.write(" ".join(r(x) for x in row) + "\n")
    print(name, len(rows), "rows")


def unit(v):
    n = mp.sqrt(sum(mpf(x) ** 2 for x in v))
    return [mpf(x) / n for x in v]


def rand_axis():
    while True:
        v = [rng.gauss(0, 1) for _ in range(3)]
        if sum(x * x for x in v) > 1e-2:
            return unit(v)


def rand_quat():
    q = [rng.gauss(0, 1) for _ in range(4)]
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def hp(t):
    """A working precision that survives the cancellation of the closed
    forms at t (about 2 log10(1/t) digits are lost)."""
    t = abs(mpf(t))
    extra = 0 if t == 0 or t > 1 else int(-2 * mp.log10(t)) + 10
    return 60 + extra


def coef(t):
    t = mpf(t)
    if t == 0:
        return mpf(1), mpf(1) / 2, mpf(1) / 6, mpf(1) / 12
    with mp.workdps(hp(t)):
        a = mp.sin(t) / t
        b = (1 - mp.cos(t)) / t ** 2
        c = (t - mp.sin(t)) / t ** 3
        h = t / 2
        d = (1 - h * mp.cos(h) / mp.sin(h)) / t ** 2
        return +a, +b, +c, +d


def hat(v):
    x, y, z = [mpf(c) for c in v]
    return mp.matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def flat(m):
    return [m[i, j] for i in range(3) for j in range(3)]


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz]


def qexp(phi):
    with mp.workdps(80):
        p = [mpf(c) for c in phi]
        t = mp.sqrt(sum(c * c for c in p))
        if t == 0:
            return [mpf(0), mpf(0), mpf(0), mpf(1)]
        k = mp.sin(t / 2) / t
        return [+(c * k) for c in p] + [+mp.cos(t / 2)]


def qnormalize(q):
    q = [mpf(c) for c in q]
    n = mp.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def qlog(q):
    q = qnormalize(q)
    if q[3] < 0:
        q = [-c for c in q]
    vn = mp.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2)
    if vn == 0:
        return [mpf(0)] * 3
    th = 2 * mp.atan2(vn, q[3])
    return [c * th / vn for c in q[:3]]


def qmat(q):
    x, y, z, w = qnormalize(q)
    return mp.matrix([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def so3(phi):
    """exp, J_r, J_r^-1 of phi by the closed forms (Barfoot 2017 eqs. 7.14,
    7.77, 7.79), at a precision that does not cancel."""
    p = [mpf(c) for c in phi]
    t0 = mp.sqrt(sum(c * c for c in p))
    with mp.workdps(hp(t0) + 20):
        t = mp.sqrt(sum(c * c for c in p))
        a, b, c, d = coef(t)
        K = hat(p)
        K2 = K * K
        I = mp.eye(3)
        R = I + a * K + b * K2
        Jr = I - b * K + c * K2
        Jri = I + K / 2 + d * K2
        err = mp.mnorm(Jr * Jri - I, 1)
        assert err < mpf(10) ** -40, err
        if 0 < t < 4:
            E = mp.expm(K)
            assert mp.mnorm(E - R, 1) < mpf(10) ** -40
        return R, Jr, Jri


# ---------------------------------------------------------------- coef
def gen_coef():
    ts = list(ANGLES)
    ts += [-1e-5, -2.0, -3.5, 4.0, 5.0, 6.0, 6.28, 7.0, 10.0, 100.0, 1e5, 1e10,
           1e100, 1e103, 1e120, 1e150, 1e155, 1e200, 1e300]
    ts += [rng.uniform(0, 2 * PI) for _ in range(30)]
    rows = []
    for t in ts:
        rows.append([t] + list(coef(t)))
    write("core_coef.txt", [
        "rot_so3_coef_a..d references (mpmath, closed forms at >= 60 digits)",
        "columns: t  A=sin(t)/t  B=(1-cos t)/t^2  C=(t-sin t)/t^3  D=(1-(t/2)cot(t/2))/t^2",
    ], rows)


# ---------------------------------------------------------------- exp
def axes_for_angles():
    s14 = unit([1, 2, 3])
    return [[mpf(1), mpf(0), mpf(0)], [mpf(0), mpf(1), mpf(0)], [mpf(0), mpf(0), mpf(1)],
            s14, rand_axis()]


def gen_exp():
    rows = []
    phis = []
    for t in ANGLES:
        for ax in axes_for_angles():
            phis.append([float(mpf(t) * c) for c in ax])
    for _ in range(40):
        t = rng.uniform(0, PI)
        ax = rand_axis()
        phis.append([float(mpf(t) * c) for c in ax])
    for phi in phis:
        R, Jr, Jri = so3(phi)
        rows.append(phi + qexp(phi) + flat(R) + flat(Jr) + flat(Jri))
    write("core_exp.txt", [
        "exp / Jacobian references (mpmath, closed forms; exp checked against mpmath.expm)",
        "phi is an exact double rotation vector, |phi| in [0, pi]",
        "columns: phi(3) | q=Exp(phi) x y z w (4) | R=exp([phi]x) row-major (9)"
        " | J_r(phi) (9) | J_r^-1(phi) (9)   (J_l = J_r^T, J_l^-1 = J_r^-T)",
    ], rows)


# ---------------------------------------------------------------- quat
def gen_quat():
    qs = []
    for t in ANGLES:
        for ax in [[mpf(1), mpf(0), mpf(0)], unit([1, 2, 3]), rand_axis()]:
            phi = [float(mpf(t) * c) for c in ax]
            qs.append([float(c) for c in qexp(phi)])
    s = [float(c) for c in unit([1, 2, 3])]
    # exactly pi about x, y, z, a skew axis; and w = -0.0
    qs += [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0],
           s + [0.0], s + [-0.0], [-c for c in s] + [0.0]]
    # just past pi (w slightly negative): the log flips to the other side
    qs += [s + [-1e-17], s + [-1e-9]]
    # series threshold of rot_i_atanc (|vec|/w = 1e-4) and the switch
    # |vec| < w (angle pi/2)
    for x in [nb(1e-4), 1e-4, na(1e-4)]:
        qs += [[x, 0.0, 0.0, 1.0], [0.0, 2 * x, 0.0, 2.0]]
    for x in [nb(1.0), 1.0, na(1.0)]:
        qs += [[x, 0.0, 0.0, 1.0], [0.0, 0.0, -x, 1.0]]
    # random unit, random non-unit, and q / -q pairs
    for _ in range(20):
        q = rand_quat()
        qs += [q, [-c for c in q]]
    for _ in range(15):
        qs.append([rng.gauss(0, 3) for _ in range(4)])
    rows = []
    for q in qs:
        qm = [mpf(c) for c in q]
        n = mp.sqrt(sum(c * c for c in qm))
        qn = [c / n for c in qm]
        inv = [-qm[0] / n ** 2, -qm[1] / n ** 2, -qm[2] / n ** 2, qm[3] / n ** 2]
        rows.append(q + qn + qlog(q) + flat(qmat(q)) + [n] + inv)
    write("core_quat.txt", [
        "single-quaternion references (mpmath): q is an exact double, unit or not",
        "Log: |phi| = 2 atan2(|vec q|, |w|) in [0, pi], direction sign(w) vec q (w = +-0: vec q)",
        "columns: q x y z w (4) | q/|q| (4) | Log(q) (3) | R(q/|q|) row-major (9) | |q| (1)"
        " | q^-1 = q^*/|q|^2 (4)",
    ], rows)


# ---------------------------------------------------------------- pairs
def gen_pair():
    pairs = []
    for _ in range(16):
        pairs.append((rand_quat(), rand_quat()))
    for eps in [1e-4, 1e-8, 1e-12, 1e-15]:
        a = rand_quat()
        ax = rand_axis()
        b = [float(c) for c in qmul([mpf(c) for c in a], qexp([eps * float(c) for c in ax]))]
        pairs.append((a, b))
    a = rand_quat()
    pairs.append((a, a))
    pairs.append((a, [-c for c in a]))
    for ang in [PI, PI - 1e-9, PI - 1e-6]:
        a = rand_quat()
        ax = rand_axis()
        b = [float(c) for c in qmul([mpf(c) for c in a], qexp([ang * float(c) for c in ax]))]
        pairs.append((a, b))
        pairs.append((a, [-c for c in b]))
    for _ in range(6):
        pairs.append(([rng.gauss(0, 5) for _ in range(4)], [rng.gauss(0, 0.2) for _ in range(4)]))
    rows = []
    for a, b in pairs:
        am = [mpf(c) for c in a]
        bm = [mpf(c) for c in b]
        ab = qmul(am, bm)
        ua, ub = qnormalize(a), qnormalize(b)
        d = qmul([-ua[0], -ua[1], -ua[2], ua[3]], ub)
        dist = 2 * mp.atan2(mp.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2), abs(d[3]))
        v = [rng.gauss(0, 2) for _ in range(3)]
        Rv = qmat(a) * mp.matrix(v)
        rows.append(list(a) + list(b) + ab + [dist] + v + [Rv[0], Rv[1], Rv[2]])
    write("core_pair.txt", [
        "quaternion pair references (mpmath): a, b exact doubles (unit or not)",
        "columns: a (4) | b (4) | a*b Hamilton (4) | geodesic distance of a/|a|, b/|b| (1)"
        " | v (3) | R(a/|a|) v (3)",
    ], rows)


# ---------------------------------------------------------------- svd
def rand_orth():
    with mp.workdps(60):
        Q = mp.expm(hat([rng.gauss(0, 2) for _ in range(3)]))
        return Q


def horn_rotation(A):
    """Nearest rotation by Horn (1987): R(q) for the top eigenvector q of the
    symmetric 4x4 matrix N(A) that makes tr(R^T A) = q^T N q. An independent
    check of U diag(1,1,d) V^T."""
    S = A  # maximise tr(R^T A) = sum_ij R_ij A_ij
    # tr(R(q)^T A) = q^T N q with q = (w, x, y, z)
    Sxx, Sxy, Sxz = S[0, 0], S[0, 1], S[0, 2]
    Syx, Syy, Syz = S[1, 0], S[1, 1], S[1, 2]
    Szx, Szy, Szz = S[2, 0], S[2, 1], S[2, 2]
    N = mp.matrix([
        [Sxx + Syy + Szz, Szy - Syz, Sxz - Szx, Syx - Sxy],
        [Szy - Syz, Sxx - Syy - Szz, Sxy + Syx, Sxz + Szx],
        [Sxz - Szx, Sxy + Syx, -Sxx + Syy - Szz, Syz + Szy],
        [Syx - Sxy, Sxz + Szx, Syz + Szy, -Sxx - Syy + Szz]])
    E, Q = mp.eigsy(N)
    k = max(range(4), key=lambda i: E[i])
    w, x, y, z = Q[0, k], Q[1, k], Q[2, k], Q[3, k]
    gap = sorted(E)[3] - sorted(E)[2]
    return qmat([x, y, z, w]), gap


def gen_svd():
    mats = []
    for _ in range(16):
        mats.append([rng.gauss(0, 1) for _ in range(9)])

    def usv(s):
        U, V = rand_orth(), rand_orth()
        return [float(x) for x in flat(U * mp.diag(s) * V.T)]

    mats += [usv([1, 1e-6, 1e-12]), usv([1, 1, 1e-12]), usv([1, 1e-12, 1e-12]),
             usv([1, 0.5, 0.5]), usv([2, 1e-8, 0])]
    # graded: B diag(1, 1e-8, 1e-16), B well conditioned (one-sided Jacobi
    # keeps the small singular values to high relative accuracy)
    B = [rng.gauss(0, 1) for _ in range(9)]
    for g in [(1, 1e-8, 1e-16), (1e-16, 1, 1e-8)]:
        mats.append([B[3 * i + j] * g[j] for i in range(3) for j in range(3)])
    mats += [[1, 2, 3, 4, 5, 6, 7, 8, 9],        # rank 2
             [1, 2, 3, 2, 4, 6, -1, -2, -3],     # rank 1
             [0.0] * 9,                          # zero
             [1, 0, 0, 0, 1, 0, 0, 0, -1],       # reflection, s2 = s3: degenerate
             [2, 0, 0, 0, 1, 0, 0, 0, -1],       # s2 = s3, det < 0: degenerate
             [3, 0, 0, 0, 2, 0, 0, 0, -1],       # det < 0 but unique: R = I
             [0, 1, 0, 1, 0, 0, 0, 0, 1],        # swap of two axes (det -1)
             [5, 0, 0, 0, 5, 0, 0, 0, 5],        # scaled identity
             # small integer matrices on which a convergence test at
             # |gamma| <= eps |a_p| |a_q| never succeeded (ROT_ENOCONV)
             [-1, -1, 1, -2, 0, 1, 0, 1, -2],
             [2, 0, -1, -1, -1, 1, 0, -1, 2],
             [-3, -2, -3, -2, -2, 2, -1, 1, 3]]
    R = [float(x) for x in flat(qmat(rand_quat()))]
    mats.append(R)                                                  # rotation
    n = unit([1, -2, 2])
    H = mp.eye(3) - 2 * mp.matrix(n) * mp.matrix(n).T
    mats.append([float(x) for x in flat(H)])                        # Householder
    mats.append([x + rng.gauss(0, 1e-3) for x in R])                 # noisy rotation
    base = [rng.gauss(0, 1) for _ in range(9)]
    for sc in [1e-200, 1e200, 1e-310]:
        mats.append([x * sc for x in base])
    rows = []
    for m in mats:
        A = mp.matrix(3, 3)
        for i in range(9):
            A[i // 3, i % 3] = mpf(m[i])
        if all(x == 0 for x in m):
            rows.append(m + [0, 0, 0] + [0] * 9 + [2])
            continue
        U, S, Vt = mp.svd_r(A)
        s = sorted([S[i] for i in range(3)], reverse=True)
        d = mp.sign(mp.det(U * Vt))
        if d == 0:
            d = 1
        order = sorted(range(3), key=lambda i: -S[i])
        Uo = mp.matrix(3, 3)
        Vo = mp.matrix(3, 3)
        for k, i in enumerate(order):
            for j in range(3):
                Uo[j, k] = U[j, i]
                Vo[j, k] = Vt[i, j]
        dg = mp.diag([1, 1, d])
        Rn = Uo * dg * Vo.T
        degenerate = not (s[1] + d * s[2] > mpf(10) ** -12 * s[0])
        if not degenerate:
            Rh, gap = horn_rotation(A)
            assert mp.mnorm(Rh - Rn, 1) < mpf(10) ** -30, (m, mp.mnorm(Rh - Rn, 1))
        if degenerate:
            Rn = mp.zeros(3, 3)
        rows.append(m + s + flat(Rn) + [1 if degenerate else 0])
    write("core_svd.txt", [
        "3x3 SVD / nearest rotation references (mpmath.svd_r at 50 digits; the",
        "rotation is also checked against Horn's quaternion eigenvector method)",
        "columns: A row-major (9) | s1 >= s2 >= s3 (3) | nearest rotation"
        " U diag(1,1,det UV^T) V^T (9, zeros if not unique) | expect: 0 ok,"
        " 1 ROT_EDEGENERATE, 2 ROT_EDOM",
    ], rows)


# ---------------------------------------------------------------- euler
SEQS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
        "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"]


def axis_q(axis, ang):
    v = [mpf(0)] * 3
    v[axis] = mp.sin(mpf(ang) / 2)
    return v + [mp.cos(mpf(ang) / 2)]


def euler_to_q(seq, frame, ang):
    ax = ["XYZ".index(c) for c in SEQS[seq]]
    q1, q2, q3 = (axis_q(ax[i], ang[i]) for i in range(3))
    if frame == 0:
        return qmul(qmul(q1, q2), q3)
    return qmul(qmul(q3, q2), q1)


def scipy_seq(seq, frame):
    return SEQS[seq] if frame == 0 else SEQS[seq].lower()


def q_to_euler_mp(q, seq, frame):
    """Angles of q by exact formulas in mpmath: from the matrix R of q, the
    middle angle from the entry R[first][last] (Tait-Bryan) or
    R[first][first] (proper), the outer ones from atan2 of two entries each.
    Verified below by rebuilding q."""
    R = qmat(q)
    ax = ["XYZ".index(c) for c in SEQS[seq]]
    if frame == 1:  # extrinsic (i, j, k) = intrinsic (k, j, i), angles reversed
        ax = ax[::-1]
    i, j, k = ax
    if i != k:
        # intrinsic i-j-k Tait-Bryan: R = R_i(a) R_j(b) R_k(c);
        # R[i][k] = e sin b with e the sign of the permutation (i, j, k)
        e = 1 if (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] else -1
        b = mp.asin(max(-1, min(1, e * R[i, k])))
        a = mp.atan2(-e * R[j, k], R[k, k])
        c = mp.atan2(-e * R[i, j], R[i, i])
    else:
        # proper i-j-i: R = R_i(a) R_j(b) R_i(c); m is the third axis
        m = 3 - i - j
        e = 1 if (i, j, m) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] else -1
        b = mp.acos(max(-1, min(1, R[i, i])))
        a = mp.atan2(R[j, i], -e * R[m, i])
        c = mp.atan2(R[i, j], e * R[i, m])
    ang = [a, b, c]
    if frame == 1:
        ang = ang[::-1]
    return ang


def wrap(a):
    while a > mp.pi:
        a -= 2 * mp.pi
    while a <= -mp.pi:
        a += 2 * mp.pi
    return a


def gen_euler():
    rows_from, rows_to = [], []
    for seq in range(12):
        for frame in (0, 1):
            for n in range(6):
                lim = PI if n < 4 else 10.0
                ang = [rng.uniform(-lim, lim) for _ in range(3)]
                q = euler_to_q(seq, frame, ang)
                qs = Rotation.from_euler(scipy_seq(seq, frame), ang).as_quat()
                diff = min(max(abs(float(q[i]) - qs[i]) for i in range(4)),
                           max(abs(float(q[i]) + qs[i]) for i in range(4)))
                assert diff < 1e-14, (seq, frame, ang, diff)
                rows_from.append([seq, frame] + ang + q)
            n = 0
            while n < 8:
                q = rand_quat()
                ang = q_to_euler_mp(q, seq, frame)
                mid = ang[1]
                lock = [0, mp.pi] if SEQS[seq][0] == SEQS[seq][2] else [-mp.pi / 2, mp.pi / 2]
                if min(abs(mid - l) for l in lock) < 1e-2:
                    continue
                ang = [wrap(a) for a in ang]
                qb = euler_to_q(seq, frame, ang)
                qn = qnormalize(q)
                dd = min(max(abs(qb[i] - qn[i]) for i in range(4)),
                         max(abs(qb[i] + qn[i]) for i in range(4)))
                assert dd < mpf(10) ** -40, (seq, frame, dd)
                sa = Rotation.from_quat(q).as_euler(scipy_seq(seq, frame))
                for x, y in zip(ang, sa):
                    assert abs(math.remainder(float(x) - y, 2 * PI)) < 1e-12, (seq, frame, ang, sa)
                rows_to.append([seq, frame] + q + ang)
                n += 1
    hdr = ("seq = rot_euler_seq (0 XYZ, 1 XZY, 2 YXZ, 3 YZX, 4 ZXY, 5 ZYX, 6 XYX, 7 XZX,"
           " 8 YXY, 9 YZY, 10 ZXZ, 11 ZYZ); frame 0 intrinsic (scipy 'XYZ'), 1 extrinsic ('xyz')")
    write("core_euler_from.txt", [
        "Euler angles -> quaternion (mpmath product of axis quaternions; checked"
        " against scipy Rotation.from_euler to 1e-14)", hdr,
        "columns: seq frame a0 a1 a2 | q x y z w (sign as the product gives it)",
    ], rows_from)
    write("core_euler_to.txt", [
        "quaternion -> Euler angles (mpmath, matrix-entry formulas; checked by"
        " rebuilding q to 1e-40 and against scipy as_euler to 1e-12)", hdr,
        "middle angle at least 1e-2 from gimbal lock; a0, a2 in (-pi, pi]",
        "columns: seq frame q x y z w | a0 a1 a2",
    ], rows_to)


if __name__ == "__main__":
    os.makedirs(HERE, exist_ok=True)
    gen_coef()
    gen_exp()
    gen_quat()
    gen_pair()
    gen_svd()
    gen_euler()
