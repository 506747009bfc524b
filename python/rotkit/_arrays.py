"""Array conversion: anything array-like in, C-contiguous float64 out.

Inputs are converted ONCE with np.require(x, float64, C-contiguous): a
float64 C-contiguous array is used in place (no copy), anything else
(lists, float32, strided views, integer arrays) is copied once. Objects
with an as_quat() method (scipy.spatial.transform.Rotation) are read
through it (scalar-last, scipy's default)."""
from typing import Tuple

import numpy as np

from ._lib import EINVAL, RotkitTypeError, RotkitValueError


def f64(x, name: str) -> np.ndarray:
    try:
        a = np.asarray(x)
    except Exception as e:  # ragged lists etc.
        raise RotkitTypeError("%s: cannot be read as an array (%s)" % (name, e),
                              func=name) from None
    if a.dtype.kind not in "biuf":
        raise RotkitTypeError("%s must hold real numbers, got dtype %s" % (name, a.dtype),
                              func=name)
    return np.require(a, dtype=np.float64, requirements="C")


def quats(x, name: str = "q") -> Tuple[np.ndarray, bool]:
    """(n, 4) float64 C-contiguous array, and whether a single (4,) was given."""
    if not isinstance(x, np.ndarray) and hasattr(x, "as_quat"):
        x = x.as_quat()
    a = f64(x, name)
    if a.ndim == 1 and a.shape[0] == 4:
        return a.reshape(1, 4), True
    if a.ndim != 2 or a.shape[1] != 4:
        raise RotkitValueError("%s must have shape (n, 4) or (4,) (x, y, z, w), got %s"
                               % (name, a.shape), status=EINVAL, func=name)
    return a, False


def vecs(x, name: str, n=None, cols: int = 3) -> Tuple[np.ndarray, bool]:
    a = f64(x, name)
    single = False
    if a.ndim == 1 and a.shape[0] == cols:
        a, single = a.reshape(1, cols), True
    if a.ndim != 2 or a.shape[1] != cols:
        raise RotkitValueError("%s must have shape (n, %d) or (%d,), got %s"
                               % (name, cols, cols, a.shape), status=EINVAL, func=name)
    if n is not None and a.shape[0] != n:
        if single:
            a = np.ascontiguousarray(np.broadcast_to(a, (n, cols)))
        else:
            raise RotkitValueError("%s must have %d rows, got %d" % (name, n, a.shape[0]),
                                   status=EINVAL, func=name)
    return a, single


def times(x, name: str = "t", n=None) -> Tuple[np.ndarray, bool]:
    """1-D float64 array, and whether a scalar (or 0-d array) was given."""
    a = f64(x, name)
    scalar = a.ndim == 0
    if scalar:
        a = a.reshape(1)
    if a.ndim != 1:
        raise RotkitValueError("%s must be a number or 1-D, got shape %s" % (name, a.shape),
                               status=EINVAL, func=name)
    if n is not None and a.shape[0] != n:
        raise RotkitValueError("%s must have length %d, got %d" % (name, n, a.shape[0]),
                               status=EINVAL, func=name)
    return a, scalar


def out_array(out, shape, name: str = "out") -> np.ndarray:
    if out is None:
        return np.empty(shape)
    if not isinstance(out, np.ndarray) or out.dtype != np.float64 or \
            not out.flags.c_contiguous or not out.flags.writeable:
        raise RotkitTypeError("%s must be a writeable C-contiguous float64 ndarray" % name,
                              func=name)
    if out.size != int(np.prod(shape)):
        raise RotkitValueError("%s must have shape %s, got %s" % (name, shape, out.shape),
                               status=EINVAL, func=name)
    return out


def bad_rotation_index(q: np.ndarray):
    """The first row that is non-finite or zero (what the library refuses
    with ROT_EDOM without saying where), or None."""
    bad = ~np.isfinite(q).all(axis=1) | (q == 0).all(axis=1)
    idx = np.flatnonzero(bad)
    return int(idx[0]) if idx.size else None


def first_nonfinite(t: np.ndarray):
    idx = np.flatnonzero(~np.isfinite(t))
    return int(idx[0]) if idx.size else None


def poses(q, p, name: str = "poses") -> np.ndarray:
    """An (n, 7) rot_pose array (q x y z w, t x y z) from q (n, 4), p (n, 3)."""
    qq, _ = quats(q, "q")
    pp, _ = vecs(p, "p", qq.shape[0])
    out = np.empty((qq.shape[0], 7))
    out[:, :4] = qq
    out[:, 4:] = pp
    return out
