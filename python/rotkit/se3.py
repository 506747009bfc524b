"""SE(3) adjoint and Jacobians (rot_se3_adjoint, rot_se3_jacobian_*).

6x6 matrices act on twists as column 6-vectors ordered (rho, phi) =
(translation part, rotation part), as rot_twist, Sophus and manif:
  se3_adjoint(q, p) = [[R, [p]x R], [0, R]]: T exp(xi) = exp(Adj(T) xi) T;
  se3_jacobian_left(xi): exp(xi + d) = exp(J_l(xi) d) exp(xi) to first order;
  se3_jacobian_right(xi) = J_l(-xi): exp(xi + d) = exp(xi) exp(J_r(xi) d);
  the inverses for |phi| < 2 pi.
Input: one (q (4,), p (3,)) pose / one (6,) twist gives (6, 6); arrays
(n, 4) + (n, 3) / (n, 6) give (n, 6, 6). NaN or Inf input gives an all-NaN
matrix for that element (as the per-element C functions). One call of
rot_se3_adjoint_n / rot_se3_jacobian_n per array (no Python loop; bit for
bit the per-element C functions).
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
    out = np.empty((P.shape[0], 6, 6))
    _lib.check("rot_se3_adjoint_n",
               _lib.fn("rot_se3_adjoint_n")(P.ctypes.data, P.shape[0], out.ctypes.data))
    return out[0] if single else out


_KINDS = {"rot_se3_jacobian_left": 0, "rot_se3_jacobian_right": 1,
          "rot_se3_jacobian_left_inverse": 2, "rot_se3_jacobian_right_inverse": 3}


def _twist_fn(name):
    kind = _KINDS[name]

    def g(xi) -> np.ndarray:
        X, single = vecs(xi, "xi", cols=6)
        out = np.empty((X.shape[0], 6, 6))
        _lib.check("rot_se3_jacobian_n",
                   _lib.fn("rot_se3_jacobian_n")(kind, X.ctypes.data, X.shape[0], out.ctypes.data))
        return out[0] if single else out
    g.__name__ = name.replace("rot_", "")
    g.__doc__ = ("%s of twists xi = (rho, phi): (6,) -> (6, 6), (n, 6) -> (n, 6, 6) "
                 "(module notes: conventions)." % name)
    return g


se3_jacobian_left = _twist_fn("rot_se3_jacobian_left")
se3_jacobian_right = _twist_fn("rot_se3_jacobian_right")
se3_jacobian_left_inverse = _twist_fn("rot_se3_jacobian_left_inverse")
se3_jacobian_right_inverse = _twist_fn("rot_se3_jacobian_right_inverse")
