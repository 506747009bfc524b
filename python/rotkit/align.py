"""Alignment: Wahba's problem with scipy's Rotation.align_vectors semantics
(rot_align_vectors) and Umeyama's similarity (rot_align_umeyama).

Signs: both return the rotation as a unit quaternion with w >= 0 (at
w = 0 the first non-zero of x, y, z positive) -- scipy makes no such
choice, so compare with its as_quat() up to sign.
"""
import ctypes
from typing import Optional

import numpy as np

from . import _lib
from ._arrays import f64, vecs
from ._lib import EINVAL, RotkitValueError, addr

__all__ = ["align_vectors", "umeyama"]


def _weights(weights, n):
    if weights is None:
        return None
    W = f64(weights, "weights")
    if W.shape != (n,):
        raise RotkitValueError("weights must have shape (%d,), got %s" % (n, W.shape),
                               status=EINVAL, func="weights")
    return W


def _edom_index(arrs, W):
    cands = []
    for A in arrs:
        bad = np.flatnonzero(~np.isfinite(A).all(axis=1))
        if bad.size:
            cands.append(int(bad[0]))
    if W is not None:
        bad = np.flatnonzero(~(np.isfinite(W) & (W >= 0)))
        if bad.size:
            cands.append(int(bad[0]))
    return min(cands) if cands else None


def align_vectors(a, b, weights=None, return_sensitivity: bool = False):
    """The rotation R minimising 1/2 sum w_i |a_i - R b_i|^2 (a_i ~ R b_i),
    scipy's Rotation.align_vectors(a, b, weights) with the rotation as a
    quaternion: returns (q (4,), rssd) or (q, rssd, sensitivity (3, 3)).
    rssd = sqrt(sum w_i |a_i - R b_i|^2) (root SUM of squares, scipy's).
    Vector lengths weight them (as scipy); weights None = all 1, else
    finite >= 0 with one > 0 (scipy's infinite "primary" weight is
    refused). A rank-one problem (one pair, or both sets on a line) gives
    the shortest rotation mapping b's direction to a's, with an all-Inf
    sensitivity. Errors: RotkitValueError (.index: the first non-finite
    vector or bad weight), DegenerateError (all vectors zero; a set that is
    a mirror image of itself)."""
    A, _ = vecs(a, "a")
    B, _ = vecs(b, "b", A.shape[0])
    n = A.shape[0]
    W = _weights(weights, n)
    q = np.empty(4)
    rssd = ctypes.c_double()
    sens = np.empty((3, 3)) if return_sensitivity else None
    st = _lib.fn("rot_align_vectors")(A.ctypes.data, B.ctypes.data, addr(W), n, q.ctypes.data,
                                      addr(rssd), addr(sens))
    if st != 0:
        _lib.check("rot_align_vectors", st, _edom_index((A, B), W) if st == _lib.EDOM else None,
                   "vector")
    if return_sensitivity:
        return q, rssd.value, sens
    return q, rssd.value


def umeyama(x, y, weights=None, with_scale: bool = False):
    """Umeyama's similarity (1991, eq. 40-42): R, t and (with_scale) c > 0
    minimising sum w_i |y_i - (c R x_i + t)|^2. Returns (q (4,) w >= 0,
    t (3,), c (1.0 without scale), rmsd) with rmsd = sqrt(sum w_i |resid|^2
    / sum w_i). R is always a proper rotation (reflection corrected).
    Errors: RotkitValueError (.index as align_vectors), DegenerateError
    (fewer than three non-collinear points, all x equal, an improper
    tie)."""
    X, _ = vecs(x, "x")
    Y, _ = vecs(y, "y", X.shape[0])
    n = X.shape[0]
    W = _weights(weights, n)
    out = np.empty(7)
    c, rmsd = ctypes.c_double(), ctypes.c_double()
    st = _lib.fn("rot_align_umeyama")(X.ctypes.data, Y.ctypes.data, addr(W), n,
                                      1 if with_scale else 0, out.ctypes.data, addr(c),
                                      addr(rmsd))
    if st != 0:
        _lib.check("rot_align_umeyama", st,
                   _edom_index((X, Y), W) if st == _lib.EDOM else None, "point")
    return out[:4].copy(), out[4:].copy(), c.value, rmsd.value
