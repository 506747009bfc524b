"""SE(3) adjoint and Jacobians (rot_se3_adjoint, rot_se3_jacobian_*).

6x6 matrices act on twists as column 6-vectors ordered (rho, phi) =
(translation part, rotation part), as rot_twist, Sophus and manif:
  se3_adjoint(q, p) = [[R, [p]x R], [0, R]]: T exp(xi) = exp(Adj(T) xi) T;
  se3_jacobian_left(xi): exp(xi + d) = exp(J_l(xi) d) exp(xi) to first order;
  se3_jacobian_right(xi) = J_l(-xi): exp(xi + d) = exp(xi) exp(J_r(xi) d);
  the inverses for |phi| < 2 pi.
Input: one (q (4,), p (3,)) pose / one (6,) twist gives (6, 6); arrays
(n, 4) + (n, 3) / (n, 6) give (n, 6, 6). NaN or Inf input gives an all-NaN
matrix (the C functions are void). The C functions take one element per
call, so arrays are a loop of C calls (no numpy transcription of the
formulas: one copy of each in the library).
"""
import numpy as np

from . import _lib
from ._arrays import poses, vecs

__all__ = ["se3_adjoint", "se3_jacobian_left", "se3_jacobian_right",
           "se3_jacobian_left_inverse", "se3_jacobian_right_inverse"]


def se3_adjoint(q, p) -> np.ndarray:
    """Adj(T) of the poses (q, p) (q normalised first)."""
    P = poses(q, p)
    single = np.ndim(q) == 1 or (hasattr(q, "as_quat") and np.ndim(q.as_quat()) == 1)
    f = _lib.fn("rot_se3_adjoint")
    out = np.empty((P.shape[0], 6, 6))
    base, so, sp = out.ctypes.data, 36 * 8, 7 * 8
    pb = P.ctypes.data
    for i in range(P.shape[0]):
        f(pb + i * sp, base + i * so)
    return out[0] if single else out


def _twist_fn(name):
    def g(xi) -> np.ndarray:
        X, single = vecs(xi, "xi", cols=6)
        f = _lib.fn(name)
        out = np.empty((X.shape[0], 6, 6))
        base, xb = out.ctypes.data, X.ctypes.data
        for i in range(X.shape[0]):
            f(xb + i * 48, base + i * 288)
        return out[0] if single else out
    g.__name__ = name.replace("rot_", "")
    g.__doc__ = ("%s of twists xi = (rho, phi): (6,) -> (6, 6), (n, 6) -> (n, 6, 6) "
                 "(module notes: conventions)." % name)
    return g


se3_jacobian_left = _twist_fn("rot_se3_jacobian_left")
se3_jacobian_right = _twist_fn("rot_se3_jacobian_right")
se3_jacobian_left_inverse = _twist_fn("rot_se3_jacobian_left_inverse")
se3_jacobian_right_inverse = _twist_fn("rot_se3_jacobian_right_inverse")
