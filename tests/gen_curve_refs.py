#!/usr/bin/env python3
"""Reference data for tests/test_curve.c (run with /usr/bin/python3, which
has numpy and scipy):

  curve_natural_1axis_keys.txt  key times and angles about one fixed axis
  curve_natural_1axis.txt       t, s(t), s'(t), s''(t) of
                                scipy.interpolate.CubicSpline(bc_type='natural')

A rotation spline through keys on one fixed axis must reproduce the scalar
natural cubic spline of the angle, so these values check rot_curve's
SPLINE kind against an implementation that shares no code with it.
"""
import os
import numpy as np
from scipy.interpolate import CubicSpline

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
t = np.array([0.0, 0.13, 0.2, 0.9, 1.05, 2.5, 2.51, 3.7, 4.0, 6.5])
y = np.array([0.4, 1.9, -0.3, 2.6, 0.1, -2.4, -2.3, 0.6, 3.5, 1.0])
assert np.all(np.abs(np.diff(y)) < np.pi)
cs = CubicSpline(t, y, bc_type="natural")
with open(os.path.join(here, "curve_natural_1axis_keys.txt"), "w") as f:
    f.write("# t angle (keys about the axis (0.48, -0.6, 0.64))\n")
    for a, b in zip(t, y):
        f.write("%.17g %.17g\n" % (a, b))
ts = np.concatenate([np.linspace(t[0], t[-1], 97), t])
with open(os.path.join(here, "curve_natural_1axis.txt"), "w") as f:
    f.write("# scipy %s CubicSpline(bc_type='natural'): t s s' s''\n"
            % __import__("scipy").__version__)
    for x in ts:
        f.write("%.17g %.17g %.17g %.17g\n" % (x, cs(x), cs(x, 1), cs(x, 2)))
