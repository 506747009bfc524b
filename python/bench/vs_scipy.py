"""rotkit vs scipy.spatial.transform on the same arrays, in one run.

usage: python3 python/bench/vs_scipy.py [n]   (default n = 10**6)
Prints best-of-5 and median-of-5 seconds for each task and the ratio
scipy / rotkit (on this shared machine timings are noisy: compare the
ratios of one run, not absolute times)."""
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

import rotkit

n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 10 ** 6
rng = np.random.default_rng(0)
keys_n = 1000
kt = np.arange(keys_n, dtype=float)
kq = rotkit.from_rotvec(np.cumsum(rng.normal(0, 0.1, (keys_n, 3)), axis=0))
t_rand = np.sort(rng.uniform(0, keys_n - 1, n))
t_uni = np.linspace(0, keys_n - 1, n)
a = rotkit.from_rotvec(rng.normal(size=(n, 3)))
b = rotkit.from_rotvec(rng.normal(size=(n, 3)))
tt = rng.random(n)
R = Rotation.from_quat(kq)
win = rotkit.from_rotvec(rng.normal(0, 0.05, (1000, 3)))
mats = rotkit.as_matrix(a)
vv = rng.normal(size=(n, 3))


def timeit(f, reps=5):
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return min(ts), float(np.median(ts))


def scipy_pair_slerp():
    # scipy has no batch pairwise slerp: the composition a (a^-1 b)^t
    ra, rb = Rotation.from_quat(a), Rotation.from_quat(b)
    return (ra * Rotation.from_rotvec((ra.inv() * rb).as_rotvec() * tt[:, None])).as_quat()


rk_slerp = rotkit.Curve("slerp", kt, kq)
rk_spline = rotkit.Curve("spline", kt, kq)
sc_slerp = Slerp(kt, R)
sc_spline = RotationSpline(kt, R)
rows = [
    ("slerp of %d pairs" % n, lambda: rotkit.slerp(a, b, tt), scipy_pair_slerp),
    ("slerp curve, random times", lambda: rk_slerp(t_rand), lambda: sc_slerp(t_rand)),
    ("slerp curve, uniform times", lambda: rk_slerp(t_uni), lambda: sc_slerp(t_uni)),
    ("spline curve eval (C2)", lambda: rk_spline(t_uni), lambda: sc_spline(t_uni)),
    ("spline build, %d keys" % keys_n, lambda: rotkit.Curve("spline", kt, kq),
     lambda: RotationSpline(kt, R)),
    ("rotvec -> quat", lambda: rotkit.from_rotvec(a[:, :3]), lambda: Rotation.from_rotvec(a[:, :3]).as_quat()),
    ("quat -> rotvec", lambda: rotkit.as_rotvec(a), lambda: Rotation.from_quat(a).as_rotvec()),
    ("quat -> matrix", lambda: rotkit.as_matrix(a), lambda: Rotation.from_quat(a).as_matrix()),
    ("matrix -> quat", lambda: rotkit.from_matrix(mats), lambda: Rotation.from_matrix(mats).as_quat()),
    ("quat multiply", lambda: rotkit.quat_mul(a, b), lambda: (Rotation.from_quat(a) * Rotation.from_quat(b)).as_quat()),
    ("rotate vectors", lambda: rotkit.quat_apply(a, vv), lambda: Rotation.from_quat(a).apply(vv)),
    ("chordal mean of 1000", lambda: rotkit.mean(win, "svd"), lambda: Rotation.from_quat(win).mean()),
]
print("rotkit %s vs scipy, n = %d (seconds: best / median of 5)" % (rotkit.version(), n))
print("| task | rotkit | scipy | scipy / rotkit (best, median) |")
print("|---|---|---|---|")
for name, f_rk, f_sc in rows:
    rb_, rm = timeit(f_rk)
    sb, sm = timeit(f_sc)
    print("| %s | %.4f / %.4f | %.4f / %.4f | %.1fx, %.1fx |" % (name, rb_, rm, sb, sm, sb / rb_, sm / rm))
