#!/usr/bin/python3
"""SPLINE build vs scipy's RotationSpline, measured side by side in one run.

Usage: /usr/bin/python3 bench/scipy_spline_build.py build/librotkit.so

Same keys (a smooth random walk, unit spacing) for both; per size, rounds
that alternate scipy and rot_curve_create, and the ratio rotkit/scipy of
each round: prints the best and the median ratio.
"""
import ctypes, sys, time
import numpy as np
from scipy.spatial.transform import Rotation, RotationSpline

lib = ctypes.CDLL(sys.argv[1] if len(sys.argv) > 1 else "build/librotkit.so")
lib.rot_curve_create.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t,
                                 ctypes.POINTER(ctypes.c_void_p)]
lib.rot_curve_free.argtypes = [ctypes.c_void_p]
ROT_CURVE_SPLINE = 3
rng = np.random.default_rng(1)
for n in (1000, 10000, 100000):
    rv = np.cumsum(rng.normal(scale=0.05, size=(n, 3)), axis=0)
    R = Rotation.from_rotvec(rv)
    q = np.ascontiguousarray(R.as_quat())  # x, y, z, w: rotkit's order
    t = np.arange(n, dtype=float)
    ratios, ts, tr = [], [], []
    for _ in range(5):
        a = time.perf_counter(); RotationSpline(t, R); s = time.perf_counter() - a
        c = ctypes.c_void_p()
        a = time.perf_counter()
        st = lib.rot_curve_create(ROT_CURVE_SPLINE, t.ctypes.data, q.ctypes.data, n, ctypes.byref(c))
        r = time.perf_counter() - a
        assert st == 0
        lib.rot_curve_free(c)
        ts.append(s); tr.append(r); ratios.append(r / s)
    ratios.sort(); ts.sort(); tr.sort()
    print("SPLINE build n=%-6d rotkit %7.1f ns/key  scipy %8.1f ns/key  ratio best %.4f median %.4f"
          % (n, tr[2] / n * 1e9, ts[2] / n * 1e9, ratios[0], ratios[2]))
