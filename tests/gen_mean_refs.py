#!/usr/bin/python3
"""Reference means of rotations for tests/test_mean.c, computed with mpmath
at 40 digits, independently of rotkit.

Writes tests/data/mean_refs.txt, one row per line, 7 columns:
    case kind x y z w extra
  kind -1: an input sample (x y z w as printed, extra = its weight)
  kind  m: the reference mean of the case by method m (0 KARCHER, 1 QUAT,
           2 SVD, 3 MEDIAN), extra = the expected status (0 ROT_OK,
           -5 ROT_EDEGENERATE; then x y z w are 0).
Definitions (as in rotkit.h):
  QUAT     normalise(sum w_k s_k q_k), s_k = sign(q_k . e), e the top
           eigenvector of M = sum w_k q_k q_k^T (Markley et al. 2007)
  SVD      U diag(1,1,det U det V) V^T of S = sum w_k R(q_k); cross-checked
           against scipy.spatial.transform.Rotation.mean (Markley's
           eigenvector, the same rotation)
  KARCHER  fixed point of m <- m Exp(sum w_k Log(m^* q_k) / sum w_k),
           iterated to 1e-30
  MEDIAN   Weiszfeld on SO(3) (Hartley, Aftab, Trumpf 2011), to 1e-28
Run: /usr/bin/python3 tests/gen_mean_refs.py  (deterministic: fixed seeds)
"""
import os
import random

import mpmath as mp
import numpy as np
from scipy.spatial.transform import Rotation

mp.mp.dps = 40
PI = mp.pi


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def conj(a):
    return (-a[0], -a[1], -a[2], a[3])


def qnorm(a):
    return mp.sqrt(sum(c * c for c in a))


def normalise(a):
    n = qnorm(a)
    return tuple(c / n for c in a)


def canon(a):
    return a if a[3] >= 0 else tuple(-c for c in a)


def qexp(v):
    t = mp.sqrt(sum(c * c for c in v))
    if t == 0:
        return (mp.mpf(0), mp.mpf(0), mp.mpf(0), mp.mpf(1))
    s = mp.sin(t / 2) / t
    return (v[0] * s, v[1] * s, v[2] * s, mp.cos(t / 2))


def qlog(a):
    a = normalise(a)
    if a[3] < 0:
        a = tuple(-c for c in a)
    vn = mp.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
    if vn == 0:
        return (mp.mpf(0), mp.mpf(0), mp.mpf(0))
    t = 2 * mp.atan2(vn, a[3])
    return tuple(c * t / vn for c in a[:3])


def dist(a, b):
    return mp.sqrt(sum(c * c for c in qlog(qmul(conj(a), b))))


def mat_of(q):
    x, y, z, w = normalise(q)
    return mp.matrix([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def quat_of_mat(m):
    # Shepperd: largest of the four pivots.
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    piv = [tr, m[0, 0], m[1, 1], m[2, 2]]
    i = max(range(4), key=lambda j: piv[j] if j == 0 else 2 * piv[j] - tr)
    if i == 0:
        w = mp.sqrt(1 + tr) / 2
        q = ((m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w),
             (m[1, 0] - m[0, 1]) / (4 * w), w)
    elif i == 1:
        x = mp.sqrt(1 + 2 * m[0, 0] - tr) / 2
        q = (x, (m[0, 1] + m[1, 0]) / (4 * x), (m[0, 2] + m[2, 0]) / (4 * x),
             (m[2, 1] - m[1, 2]) / (4 * x))
    elif i == 2:
        y = mp.sqrt(1 + 2 * m[1, 1] - tr) / 2
        q = ((m[0, 1] + m[1, 0]) / (4 * y), y, (m[1, 2] + m[2, 1]) / (4 * y),
             (m[0, 2] - m[2, 0]) / (4 * y))
    else:
        z = mp.sqrt(1 + 2 * m[2, 2] - tr) / 2
        q = ((m[0, 2] + m[2, 0]) / (4 * z), (m[1, 2] + m[2, 1]) / (4 * z), z,
             (m[1, 0] - m[0, 1]) / (4 * z))
    return canon(normalise(q))


def markley(qs, ws):
    M = mp.matrix(4, 4)
    for q, w in zip(qs, ws):
        u = normalise(q)
        for i in range(4):
            for j in range(4):
                M[i, j] += w * u[i] * u[j]
    E, Q = mp.eigsy(M)
    i = max(range(4), key=lambda j: E[j])
    return tuple(Q[k, i] for k in range(4))


def mean_quat(qs, ws):
    e = markley(qs, ws)
    s = [mp.mpf(0)] * 4
    for q, w in zip(qs, ws):
        u = normalise(q)
        d = sum(a * b for a, b in zip(u, e))
        sg = 1 if d > 0 else -1
        s = [s[i] + sg * w * u[i] for i in range(4)]
    return canon(normalise(tuple(s)))


def mean_svd(qs, ws):
    S = mp.matrix(3, 3)
    for q, w in zip(qs, ws):
        S += w * mat_of(q)
    U, s, V = mp.svd_r(S)  # S = U diag(s) V  (V is already V^T)
    d = mp.sign(mp.det(U) * mp.det(V))
    D = mp.diag([1, 1, d])
    R = U * D * V
    return quat_of_mat(R)


def mean_karcher(qs, ws, start):
    m = normalise(start)
    W = sum(ws)
    for _ in range(500):
        g = [mp.mpf(0)] * 3
        for q, w in zip(qs, ws):
            v = qlog(qmul(conj(m), q))
            g = [g[i] + w * v[i] for i in range(3)]
        g = [c / W for c in g]
        m = normalise(qmul(m, qexp(g)))
        if mp.sqrt(sum(c * c for c in g)) < mp.mpf(10) ** -30:
            break
    else:
        raise RuntimeError("karcher reference did not converge")
    return canon(m)


def mean_median(qs, ws, start):
    """Weiszfeld with the Vardi-Zhang step at a sample; a sample that is the
    median is returned exactly."""
    m = normalise(start)
    for _ in range(20000):
        num = [mp.mpf(0)] * 3
        den = mp.mpf(0)
        w_at, at = mp.mpf(0), None
        near, tn = None, None
        for k, (q, w) in enumerate(zip(qs, ws)):
            v = qlog(qmul(conj(m), q))
            t = mp.sqrt(sum(c * c for c in v))
            if tn is None or t < tn:
                near, tn = k, t
            if t < mp.mpf(10) ** -25:
                w_at += w
                at = k
                continue
            num = [num[i] + w * v[i] / t for i in range(3)]
            den += w / t
        if w_at > 0:
            r = mp.sqrt(sum(c * c for c in num))
            if r <= w_at:
                return canon(normalise(qs[at]))
            d = [c * (1 - w_at / r) / den for c in num]
        else:
            d = [c / den for c in num]
        if tn < mp.mpf(10) ** -8:
            # test the nearby sample exactly next time round
            m = normalise(qs[near])
            continue
        m = normalise(qmul(m, qexp(d)))
        if mp.sqrt(sum(c * c for c in d)) < mp.mpf(10) ** -28:
            break
    else:
        raise RuntimeError("median reference did not converge")
    return canon(m)


def rand_quat(rng):
    v = [rng.gauss(0, 1) for _ in range(4)]
    return normalise(tuple(mp.mpf(c) for c in v))


def rand_rotvec(rng, radius):
    # uniform direction, angle uniform in [0, radius]
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = sum(c * c for c in v) ** 0.5
        if 0.1 < n <= 1:
            break
    a = rng.uniform(0, radius)
    return tuple(mp.mpf(c / n * a) for c in v)


def cluster(rng, n, radius, weighted):
    c = rand_quat(rng)
    qs, ws = [], []
    for _ in range(n):
        q = qmul(c, qexp(rand_rotvec(rng, radius)))
        if rng.random() < 0.5:
            q = tuple(-x for x in q)
        qs.append(q)
        ws.append(mp.mpf(rng.uniform(0.2, 2.0)) if weighted else mp.mpf(1))
    return qs, ws


def to_double(qs, ws):
    """Round the inputs to doubles: the references are for these exact
    doubles."""
    qd = [tuple(mp.mpf(float(c)) for c in q) for q in qs]
    wd = [mp.mpf(float(w)) for w in ws]
    return qd, wd


def ball_ok(qs, ws, m):
    return all(dist(m, q) < PI / 2 for q, w in zip(qs, ws) if w > 0)


def main():
    rng = random.Random(20261213)
    cases = []
    cases.append(cluster(rng, 10, 0.5, True))
    cases.append(cluster(rng, 7, 1.2, False))
    cases.append(cluster(rng, 20, 0.2, True))
    cases.append(cluster(rng, 3, 1.4, True))
    # Samples more than pi/2 from the first one, not pairwise consistent:
    # QUAT takes the eigenvector path; KARCHER's ball rule fails.
    c = rand_quat(rng)
    qs = []
    for deg in (-100, -50, 0, 50, 100):
        off = rand_rotvec(rng, 0.05)
        q = qmul(c, qmul(qexp((0, 0, mp.radians(deg))), qexp(off)))
        qs.append(q)
    cases.append((qs, [mp.mpf(1)] * 5))
    # A cluster with outliers: MEDIAN is fine, KARCHER is degenerate.
    qs, ws = cluster(rng, 8, 0.3, False)
    cc = qs[0]
    for _ in range(3):
        v = rand_rotvec(rng, 0.1)
        axis = rand_rotvec(rng, 1.0)
        an = mp.sqrt(sum(a * a for a in axis))
        out = tuple(a / an * mp.mpf(2.5) for a in axis)
        qs.append(qmul(cc, qexp(tuple(o + b for o, b in zip(out, v)))))
        ws.append(mp.mpf(1))
    cases.append((qs, ws))

    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "data", "mean_refs.txt")
    lines = ["# generated by tests/gen_mean_refs.py (mpmath, 40 digits); do not edit",
             "# case kind x y z w extra   (kind -1: sample, extra = weight;",
             "#   kind 0..3: reference of KARCHER/QUAT/SVD/MEDIAN, extra = status)"]
    for ci, (qs, ws) in enumerate(cases):
        qs, ws = to_double(qs, ws)
        for q, w in zip(qs, ws):
            lines.append("%d -1 %s %s %s %s %s" % ((ci,) + tuple(repr(float(c)) for c in q)
                                                  + (repr(float(w)),)))
        quat = mean_quat(qs, ws)
        svd = mean_svd(qs, ws)
        # scipy: Markley's eigenvector, the same rotation as the SVD mean.
        sp = Rotation.from_quat([[float(c) for c in q] for q in qs]).mean(
            weights=[float(w) for w in ws]).as_quat()
        if sp[3] < 0:
            sp = -sp
        assert np.max(np.abs(sp - np.array([float(c) for c in svd]))) < 1e-12, (ci, sp, svd)
        refs = {1: (quat, 0), 2: (svd, 0)}
        k = mean_karcher(qs, ws, quat)
        refs[0] = (k, 0) if ball_ok(qs, ws, k) else (None, -5)
        med = mean_median(qs, ws, markley(qs, ws))
        refs[3] = (med, 0)
        for m in (0, 1, 2, 3):
            r, st = refs[m]
            if r is None:
                lines.append("%d %d 0 0 0 0 %d" % (ci, m, st))
            else:
                lines.append("%d %d %s %s %s %s %d" % ((ci, m) + tuple(mp.nstr(c, 20) for c in r)
                                                       + (st,)))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
