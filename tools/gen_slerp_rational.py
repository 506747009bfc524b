#!/usr/bin/python3
"""Fit the (6,6) rational of rot_slerp's shorter chain (src/slerp.c):

    F(q) = atan(sqrt q)/sqrt q  ~  P(q)/Q(q),  0 <= q <= 1,
    P(q) = sum p_k q^k,  Q(q) = sum q_k q^k,  q_0 = 1,

minimising the maximum relative error (Sanathanan-Koerner iteration of
weighted linear least squares, then a few Lawson reweightings towards the
minimax, all in 50-digit mpmath). Prints the coefficients rounded to
double, checks they are all positive, and the relative error of the
double-rounded coefficients against mpmath's atan on a fine grid.

Run: /usr/bin/python3 tools/gen_slerp_rational.py
"""
import mpmath as mp

mp.mp.dps = 50
N = 6
M = 400
# Chebyshev points on [0, 1], plus the ends
xs = [mp.mpf(0), mp.mpf(1)] + [(1 - mp.cos(mp.pi * (k + mp.mpf(0.5)) / M)) / 2 for k in range(M)]


def F(q):
    if q == 0:
        return mp.mpf(1)
    s = mp.sqrt(q)
    return mp.atan(s) / s


fx = [F(x) for x in xs]


def solve(wts, den):
    # unknowns p_0..p_N, q_1..q_N:  (P(x) - F(x) Q(x)) / (F(x) den(x)) ~ 0
    rows, rhs = [], []
    for x, f, w, d in zip(xs, fx, wts, den):
        s = w / (f * d)
        row = [s * x ** k for k in range(N + 1)] + [-s * f * x ** k for k in range(1, N + 1)]
        rows.append(row)
        rhs.append(s * f)
    A = mp.matrix(rows)
    b = mp.matrix(rhs)
    sol, _ = mp.qr_solve(A, b)
    p = [sol[k] for k in range(N + 1)]
    qq = [mp.mpf(1)] + [sol[N + k] for k in range(1, N + 1)]
    return p, qq


def ev(c, x):
    r = mp.mpf(0)
    for a in reversed(c):
        r = r * x + a
    return r


wts = [mp.mpf(1)] * len(xs)
den = [mp.mpf(1)] * len(xs)
for it in range(40):
    p, qq = solve(wts, den)
    den = [ev(qq, x) for x in xs]
    err = [(ev(p, x) / ev(qq, x) - f) / f for x, f in zip(xs, fx)]
    e = max(abs(v) for v in err)
    if it >= 8:  # Lawson: weight by the error to move towards equioscillation
        wts = [w * (abs(v) / e) ** mp.mpf(0.5) + mp.mpf(10) ** -30 for w, v in zip(wts, err)]
print("# max relative error (exact coefficients): %s" % mp.nstr(e, 5))
pd = [float(v) for v in p]
qd = [float(v) for v in qq]
assert all(v > 0 for v in pd[1:]) and pd[0] > 0, pd
assert all(v > 0 for v in qd), qd
worst = mp.mpf(0)
for k in range(4001):
    x = mp.mpf(k) / 4000
    f = F(x)
    r = ev([mp.mpf(v) for v in pd], x) / ev([mp.mpf(v) for v in qd], x)
    worst = max(worst, abs(r / f - 1))
print("# max relative error (double coefficients, exact evaluation): %s" % mp.nstr(worst, 5))
print("P (q^0 .. q^6):")
for v in pd:
    print("    %r," % v)
print("Q (q^0 .. q^6):")
for v in qd:
    print("    %r," % v)
