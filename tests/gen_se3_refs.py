#!/usr/bin/python3
"""Reference values for the SE(3) exponential, independent of rotkit.

Each twist xi = (rho, phi) (exact doubles) is exponentiated as the 4x4
matrix exponential of its hat [[phi]x rho; 0 0 0 0] with mpmath.expm at 60
digits (no Rodrigues formula, no V matrix: the plain series/Pade of the
matrix exponential), and the unit quaternion of the rotation is
(sin(theta/2) phi/theta, cos(theta/2)) evaluated in the same precision.

Output tests/data/se3_exp_refs.txt, one twist a line, 22 columns:
rho(3) phi(3) q(x y z w) R(9, row-major) t(3), printed with 17 significant
digits (each double round-trips). Run:  /usr/bin/python3 tests/gen_se3_refs.py
"""
import os
import mpmath as mp

mp.mp.dps = 60

PI = 3.141592653589793  # the double nearest pi (just below it)


def unit(v):
    n = mp.sqrt(sum(mp.mpf(x) ** 2 for x in v))
    return [float(mp.mpf(x) / n) for x in v]


def axis_angle(axis, angle):
    a = unit(axis)
    return [float(mp.mpf(c) * mp.mpf(angle)) for c in a]


CASES = [
    ((1.0, -2.0, 0.5), (0.0, 0.0, 0.0)),
    ((1.0, -2.0, 0.5), axis_angle((1, 2, 3), 1e-9)),
    ((0.3, 0.1, -0.7), axis_angle((0, 0, 1), 1e-9)),
    ((2.0, 1.0, -1.0), axis_angle((-1, 0.5, 2), 1e-6)),
    ((2.0, 1.0, -1.0), axis_angle((3, -1, 2), 1e-4)),
    ((0.5, 0.5, 0.5), axis_angle((1, 1, 0), 0.01)),
    ((-1.0, 4.0, 2.0), axis_angle((1, 2, 3), 1.0)),
    ((3.0, -1.0, 0.25), axis_angle((0.2, -0.9, 0.4), 2.0)),
    ((1.0, 1.0, 1.0), axis_angle((1, -1, 2), 2.5)),
    ((1.5, -0.5, 2.0), axis_angle((-2, 1, 1), 3.0)),
    ((1.0, -2.0, 0.5), axis_angle((1, 2, 3), PI - 1e-9)),
    ((0.7, 0.2, -1.1), axis_angle((0, 1, 0), PI - 1e-9)),
    ((1.0, -2.0, 0.5), axis_angle((1, 2, 3), PI)),
    ((1.0, 2.0, 3.0), (PI, 0.0, 0.0)),
    ((-0.4, 0.9, 1.3), axis_angle((0.3, 0.4, -0.5), PI - 1e-6)),
    ((2.0, 0.0, -3.0), axis_angle((1, 0, 1), 4.0)),
    ((1e-3, 2e-3, -5e-4), axis_angle((5, -3, 1), 0.7)),
    ((100.0, -250.0, 30.0), axis_angle((1, 1, 1), 1.2)),
]


def hat4(rho, phi):
    x, y, z = (mp.mpf(c) for c in phi)
    r = [mp.mpf(c) for c in rho]
    return mp.matrix([[0, -z, y, r[0]], [z, 0, -x, r[1]], [-y, x, 0, r[2]], [0, 0, 0, 0]])


def fmt(x):
    return repr(float(x))


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "se3_exp_refs.txt")
    lines = ["# SE(3) exp references from tests/gen_se3_refs.py (mpmath expm, 60 digits)",
             "# rho(3) phi(3) q(xyzw) R(9 row-major) t(3)"]
    for rho, phi in CASES:
        T = mp.expm(hat4(rho, phi))
        th = mp.sqrt(sum(mp.mpf(c) ** 2 for c in phi))
        if th == 0:
            q = [0, 0, 0, 1]
        else:
            s = mp.sin(th / 2) / th
            q = [mp.mpf(c) * s for c in phi] + [mp.cos(th / 2)]
        row = list(rho) + list(phi) + q
        row += [T[i, j] for i in range(3) for j in range(3)]
        row += [T[i, 3] for i in range(3)]
        lines.append(" ".join(fmt(v) for v in row))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
