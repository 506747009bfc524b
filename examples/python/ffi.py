"""ffi.py -- rotkit from Python: the package in python/ (ctypes and numpy).

usage: python3 ffi.py [path/to/librotkit.so] [path/to/tum-fr1-xyz]

With a library path it runs the package from the source tree against that
library (ROTKIT_LIBRARY, the in-tree test); without one it uses the
installed package (`pip install ./python`).

Reads the recorded camera trajectory, then: slerps between poses, builds a
spline through sparse keyframes and resamples it with angular velocity,
smooths a noisy copy with the three smoothers, and averages rotations. It
checks each result against what it must be, so it doubles as a test (exit 0
when all checks pass, 1 otherwise, 77 when numpy is missing).
"""
import os
import sys

try:
    import numpy as np
except ImportError:
    print("SKIP: numpy is not importable by %s" % sys.executable)
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
lib_path = sys.argv[1] if len(sys.argv) > 1 else None
if lib_path:
    os.environ["ROTKIT_LIBRARY"] = os.path.abspath(lib_path)
    sys.path.insert(0, os.path.join(here, "..", "..", "python"))
import rotkit  # noqa: E402

data = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "data", "tum-fr1-xyz")
print("rotkit", rotkit.version())

failures = 0


def check(what, ok):
    global failures
    print("%-4s %s" % ("ok" if ok else "FAIL", what))
    failures += not ok


def angle(a, b):
    """Rotation angle between unit quaternions, row by row (radians), as
    2 atan2(|a - b|, |a + b|) after sign alignment (accurate near 0, where
    arccos of the dot product is not)."""
    s = np.where(np.sum(a * b, axis=-1) < 0, -1.0, 1.0)[..., None]
    return 2 * np.arctan2(np.linalg.norm(a - s * b, axis=-1), np.linalg.norm(a + s * b, axis=-1))


# TUM format: timestamp tx ty tz qx qy qz qw -- the quaternion columns are
# already in rotkit's (x, y, z, w) order, so a slice is all it takes.
gt = np.loadtxt(os.path.join(data, "groundtruth.txt"))
t = gt[:, 0] - gt[0, 0]
q = np.ascontiguousarray(gt[:, 4:8])
q /= np.linalg.norm(q, axis=1)[:, None]
print("%d poses over %.1f s" % (len(t), t[-1]))

# ---- slerp: n pairs at once, a pointer to each array ------------------------
a, b = q[:-1], q[1:]  # row slices of a C-contiguous array stay contiguous
mid = rotkit.slerp(a, b, 0.5)
check("slerp: midpoint is half-way", np.allclose(angle(a, mid), angle(a, b) / 2, atol=1e-12))
check("slerp: t = 0 gives a", np.allclose(rotkit.slerp(a, b, 0.0), a, atol=1e-15))
check("slerp: a strided view is converted once, same result",
      np.array_equal(rotkit.slerp(q[::2][:-1], q[1::2][:len(q[::2]) - 1], 0.5),
                     rotkit.slerp(np.ascontiguousarray(q[::2][:-1]),
                                  np.ascontiguousarray(q[1::2][:len(q[::2]) - 1]), 0.5)))

# ---- curves: a C2 spline through sparse keyframes ----------------------------
orb = np.loadtxt(os.path.join(data, "orb-keyframes.txt"))
kt = orb[:, 0] - orb[0, 0]
kq = np.ascontiguousarray(orb[:, 4:8])
tt = np.linspace(kt[0], kt[-1], 1000)
speeds = {}
for kind in ("slerp", "bezier", "squad", "spline"):
    with rotkit.Curve(kind, kt, kq) as c:
        qs, w = c.eval(tt, omega=True)
        back = c.eval(kt)
        speeds[kind] = np.linalg.norm(w, axis=1)
        check("%-6s curve through %d keyframes passes through them (%.1e rad)"
              % (kind, len(kt), angle(back, kq / np.linalg.norm(kq, axis=1)[:, None]).max()),
              angle(back, kq / np.linalg.norm(kq, axis=1)[:, None]).max() < 1e-9)
print("peak angular speed over the keyframes (deg/s): " +
      ", ".join("%s %.1f" % (k, np.degrees(v.max())) for k, v in speeds.items()))
try:
    rotkit.Curve("spline", kt[::-1].copy(), kq)
    check("curve: unsorted times refused", False)
except rotkit.RotkitError as e:
    check("curve: unsorted times refused (%s)" % e, True)

# ---- smoothing a noisy copy ---------------------------------------------------
rng = np.random.default_rng(7)
sigma = np.radians(0.5)
noise = rng.normal(0, sigma / np.sqrt(3), (len(q), 3))
half = np.linalg.norm(noise, axis=1) / 2
dq = np.empty((len(q), 4))
dq[:, :3] = noise * (np.sinc(half / np.pi) / 2)[:, None]
dq[:, 3] = np.cos(half)
# noisy = q * dq (Hamilton product, scalar last)
x1, y1, z1, w1 = q.T
x2, y2, z2, w2 = dq.T
noisy = np.ascontiguousarray(np.stack([
    w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
    w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
    w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2], axis=1))
err_before = np.sqrt(np.mean(angle(noisy, q) ** 2))
for method in ("quat", "svd", "karcher"):
    sm = rotkit.smooth(noisy, 15, method=method, kernel="gaussian")
    err_after = np.sqrt(np.mean(angle(sm, q) ** 2))
    check("smooth %-7s: error vs clean %.3f -> %.3f deg" % (method, np.degrees(err_before),
                                                          np.degrees(err_after)),
          err_after < 0.5 * err_before)
buf = np.empty_like(noisy)
res = rotkit.smooth(noisy, 5, out=buf)
check("smooth writes into the out= array given (no copy back)",
      res is buf and np.shares_memory(res, buf) and np.all(np.isfinite(buf)))
ref = rotkit.smooth(noisy, 9, kernel="binomial")
s = rotkit.Smoother(9, kernel="binomial")
streamed = [o for o in (s.push(np.ascontiguousarray(x)) for x in noisy) if o is not None]
streamed = np.vstack(streamed + [s.flush()])
check("streaming smoother equals batch smoothing", np.array_equal(streamed, ref))

# ---- means -----------------------------------------------------------------
window = q[:200]
means = {m: rotkit.mean(window, method=m) for m in ("karcher", "quat", "svd", "median")}
for method, m in means.items():
    print("     mean %-7s of 2 s of poses: %.4f deg from the Karcher mean"
          % (method, np.degrees(angle(m, means["karcher"]))))
# Each mean minimises its own cost: the Karcher mean the sum of squared
# geodesic distances, the median the sum of distances.
cost2 = {k: np.sum(angle(window, m[None, :]) ** 2) for k, m in means.items()}
cost1 = {k: np.sum(angle(window, m[None, :])) for k, m in means.items()}
check("karcher mean has the least sum of squared distances",
      all(cost2["karcher"] <= c * (1 + 1e-12) for c in cost2.values()))
check("median has the least sum of distances",
      all(cost1["median"] <= c * (1 + 1e-12) for c in cost1.values()))
check("quat and svd means within 0.1 deg of the Karcher mean",
      max(angle(means["quat"], means["karcher"]), angle(means["svd"], means["karcher"]))
      < np.radians(0.1))
m, iters, step = rotkit.mean(window, return_info=True)
check("karcher mean converged in %d iterations (last step %.1e rad)" % (iters, step),
      step <= 1e-10 and iters >= 1)  # the predicted remaining distance is <= 1e-14
flipped = window.copy()
flipped[::2] *= -1
check("mean: q and -q are the same rotation",
      angle(rotkit.mean(flipped), rotkit.mean(window)) < 1e-12)
try:
    rotkit.mean(np.array([[0, 0, 0, 1.0], [1.0, 0, 0, 0]]))
    check("mean of two rotations pi apart refused", False)
except rotkit.RotkitError as e:
    check("mean of two rotations pi apart refused (%s)" % e, True)

print("ffi.py: %s" % ("all checks passed" if not failures else "%d checks FAILED" % failures))
sys.exit(1 if failures else 0)
