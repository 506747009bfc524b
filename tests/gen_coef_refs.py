#!/usr/bin/env python3
"""gen_coef_refs.py -- references for the SO(3) coefficient family
(src/so3_coefs.h) on both sides of every threshold; writes
tests/data/coef_family.txt. mpmath at 40 significant digits.

Columns: t, then for each of beta, gamma, d, dbeta, dgamma the value as a
double-double (hi, lo: hi = the double nearest the 40-digit value, lo = the
double nearest the rest), so the test measures its error against the exact
value, not against a rounded one. d is written as nan nan where |t| >= 2 pi
(outside its documented domain).

  beta   = (1 - cos t)/t^2          gamma  = (t - sin t)/t^3
  d      = (1 - (t/2) cot(t/2))/t^2
  dbeta  = beta'(t)/t  = (sinc t - 2 beta)/t^2
  dgamma = gamma'(t)/t = (beta - 3 gamma)/t^2
Near 0 (|t| < 1e-3) the closed forms would need many digits to survive the
cancellation, so the Taylor series (exact rational coefficients from
mpmath's factorials and Bernoulli numbers) are summed instead, 30 terms.

Also checks the series tables in src/so3_coefs.h against mpmath: each table
entry must be the double nearest its exact coefficient (or within 1 ulp of
it), else the script exits non-zero.
"""
import math
import os
import re
import sys

import mpmath as mp

mp.mp.dps = 40
HERE = os.path.dirname(os.path.abspath(__file__))


def ser_gamma(k):
    return mp.mpf(-1) ** k / mp.factorial(2 * k + 3)


def ser_dbeta(j):
    return mp.mpf(-1) ** (j + 1) * 2 * (j + 1) / mp.factorial(2 * j + 4)


def ser_dgamma(j):
    return mp.mpf(-1) ** (j + 1) * 2 * (j + 1) / mp.factorial(2 * j + 5)


def ser_d(k):
    return abs(mp.bernoulli(2 * k + 2)) / mp.factorial(2 * k + 2)


def ser_beta(k):
    return mp.mpf(-1) ** k / mp.factorial(2 * k + 2)


def series(f, t, n=30):
    x = mp.mpf(t) ** 2
    return mp.fsum(f(k) * x ** k for k in range(n))


def refs(t):
    t = abs(mp.mpf(t))
    if t < mp.mpf("1e-3"):
        return (series(ser_beta, t), series(ser_gamma, t), series(ser_d, t),
                series(ser_dbeta, t), series(ser_dgamma, t))
    with mp.workdps(40 + 2 * max(0, int(mp.log10(t))) + 20):
        s, c = mp.sin(t), mp.cos(t)
        beta = (1 - c) / t ** 2
        gamma = (t - s) / t ** 3
        d = (1 - (t / 2) * mp.cot(t / 2)) / t ** 2 if t < 2 * mp.pi else mp.nan
        dbeta = (s / t - 2 * beta) / t ** 2
        dgamma = (beta - 3 * gamma) / t ** 2
        return beta, gamma, d, dbeta, dgamma


def dd(v):
    if mp.isnan(v):
        return "nan nan"
    hi = float(v)
    lo = float(v - mp.mpf(hi))
    return "%r %r" % (hi, lo)


def check_tables():
    src = open(os.path.join(HERE, "..", "src", "so3_coefs.h")).read()
    ok = True
    for name, f in (("gamma", ser_gamma), ("dbeta", ser_dbeta), ("dgamma", ser_dgamma),
                    ("d", ser_d)):
        m = re.search(r"rot_i_so3_%s_ser\[(\d+)\] = \{([^}]*)\}" % name, src)
        vals = [float(x) for x in m.group(2).replace("\n", " ").split(",") if x.strip()]
        assert len(vals) == int(m.group(1))
        for k, v in enumerate(vals):
            exact = f(k)
            if abs(mp.mpf(v) - exact) > math.ulp(abs(float(exact))):
                print("table %s[%d] = %r, exact %s" % (name, k, v, mp.nstr(exact, 20)))
                ok = False
    return ok


def points():
    ts = [0.0, 5e-324, 1e-300, 1e-150, 1e-20, 1e-8, 1e-5, 1e-4, 1e-3, 0.01, 0.1, 0.5,
          1.0, 1.5, 2.0, math.pi / 2, 2.75, math.pi, 3.5, 4.0, 5.0, 6.0,
          2 * math.pi - 1e-3, 2 * math.pi - 1e-6, 7.0, 10.0, 100.0, 1e3, 1e6, 1e10, 1e20,
          1e50, 1e100, 1e149, 1e151, 1e200, 1e300]
    # both sides of every threshold, a few ulps each way: the family's (3,
    # 2.5), the old cut-offs (1, 2) and the regimes' (1e-4 in rot_i_sinc, pi
    # where the half-angle table ends)
    for th in (3.0, 2.5, 1.0, 2.0, 1e-4, math.pi):
        x = th
        for _ in range(4):
            x = math.nextafter(x, 0.0)
            ts.append(x)
        x = th
        for _ in range(4):
            x = math.nextafter(x, math.inf)
            ts.append(x)
    # a grid across (0, 2 pi)
    ts += [0.05 * k for k in range(1, 126)]
    return sorted(set(ts))


def main():
    if not check_tables():
        sys.exit(1)
    out = os.path.join(HERE, "data", "coef_family.txt")
    with open(out, "w") as fh:
        fh.write("# SO(3) coefficient family references (tests/gen_coef_refs.py, mpmath 40 digits)\n")
        fh.write("# columns: t  beta(hi lo)  gamma(hi lo)  d(hi lo)  dbeta(hi lo)  dgamma(hi lo)\n")
        for t in points():
            fh.write("%r %s\n" % (t, " ".join(dd(v) for v in refs(t))))
    print("wrote", out)


if __name__ == "__main__":
    main()
