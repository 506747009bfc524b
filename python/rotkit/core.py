"""Core conversions and quaternion operations, vectorised over (n, 4) arrays.

Each conversion is ONE call of the C library's batch entry point
(rot_quat_from_rotvec_n, rot_quat_to_rotvec_n, rot_quat_to_mat3_n,
rot_quat_from_mat3_n, rot_quat_mul_n, rot_quat_rotate_n: src/convert_n.c),
whose every element is bit for bit the per-element C function's result
(python/tests/test_core.py checks that row by row). Euler angles and
axis-angle pairs are numpy transcriptions of the header's formulas.
Quaternions are (x, y, z, w), scalar last.

Signs: every function returning quaternions from rotation vectors,
matrices, axis-angle pairs or Euler angles returns the canonical sign
(w >= 0; where w == 0 the first non-zero of x, y, z positive) -- for
rotation vectors longer than pi the C function's w < 0 is negated here;
quat_mul and quat_inv keep the signs their inputs imply.
"""
from typing import Tuple

import ctypes
import numpy as np

from . import _lib
from ._arrays import f64, quats, vecs
from ._lib import EINVAL, RotkitValueError

__all__ = ["canonical", "make_continuous", "normalize", "quat_mul", "quat_inv", "quat_apply",
           "from_rotvec", "as_rotvec", "from_matrix", "as_matrix", "from_axis_angle",
           "as_axis_angle", "from_euler", "as_euler", "distance"]


def _ret(a, single):
    return a[0] if single else a


def canonical(q) -> np.ndarray:
    """q with the canonical sign: w >= 0, and where w == 0 the first
    non-zero of x, y, z positive (the sign rotkit's means and smoothers
    return)."""
    a, single = quats(q)
    a = a.copy()
    s = np.sign(a[:, 3])
    for c in (0, 1, 2):
        s = np.where(s == 0, np.sign(a[:, c]), s)
    a *= np.where(s < 0, -1.0, 1.0)[:, None]
    return _ret(a, single)


def make_continuous(q) -> np.ndarray:
    """Flip signs so that consecutive rows have a non-negative dot product
    (the sign rule of curve evaluation and slerp); the first row is kept."""
    a, single = quats(q)
    a = a.copy()
    if a.shape[0] > 1:
        d = np.einsum("ij,ij->i", a[1:], a[:-1]) < 0
        flips = np.concatenate([[False], np.logical_xor.accumulate(d)])
        a[flips] *= -1
    return _ret(a, single)


def normalize(q) -> np.ndarray:
    """Unit quaternions (zero or non-finite rows raise RotkitValueError)."""
    a, single = quats(q)
    n = np.linalg.norm(a, axis=1)
    bad = np.flatnonzero(~np.isfinite(n) | (n == 0))
    if bad.size:
        raise RotkitValueError("normalize: zero or non-finite quaternion at row %d" % bad[0],
                               status=_lib.EDOM, index=int(bad[0]), func="normalize")
    return _ret(a / n[:, None], single)


def _canon_rows(out: np.ndarray) -> np.ndarray:
    """In place: the canonical sign of every row (w < 0 rows negated; the
    rare w == 0 rows by canonical())."""
    neg = out[:, 3] < 0
    if neg.any():
        out[neg] *= -1.0
    zero = out[:, 3] == 0
    if zero.any():
        out[zero] = canonical(out[zero])
    return out


def _pair(A, B, what):
    n = max(A.shape[0], B.shape[0])
    if A.shape[0] not in (1, n) or B.shape[0] not in (1, n):
        raise RotkitValueError("%s: the arrays must have the same length or be single "
                               "(got %d and %d)" % (what, A.shape[0], B.shape[0]),
                               status=EINVAL, func=what)
    if A.shape[0] != n:
        A = np.ascontiguousarray(np.broadcast_to(A, (n, A.shape[1])))
    if B.shape[0] != n:
        B = np.ascontiguousarray(np.broadcast_to(B, (n, B.shape[1])))
    return A, B, n


def quat_mul(a, b) -> np.ndarray:
    """Hamilton product a b (b applied first), row by row, broadcasting a
    single quaternion against an array (rot_quat_mul_n; non-unit inputs
    give the exact product). Signs: as the product gives them."""
    A, sa = quats(a, "a")
    B, sb = quats(b, "b")
    A, B, n = _pair(A, B, "quat_mul")
    out = np.empty((n, 4))
    _lib.check("rot_quat_mul_n", _lib.fn("rot_quat_mul_n")(A.ctypes.data, B.ctypes.data, n,
                                                           out.ctypes.data))
    return out[0] if (sa and sb) else out


def quat_inv(q) -> np.ndarray:
    """Inverse of unit quaternions: the conjugate (-x, -y, -z, w)."""
    a, single = quats(q)
    return _ret(a * np.array([-1.0, -1.0, -1.0, 1.0]), single)


def quat_apply(q, v) -> np.ndarray:
    """Rotate vectors: R(q) v, row by row, broadcasting a single q or v
    (rot_quat_rotate_n: q normalised first; a zero or non-finite q gives a
    NaN row)."""
    Q, sq = quats(q)
    V, sv = vecs(v, "v")
    Q, V, n = _pair(Q, V, "quat_apply")
    out = np.empty((n, 3))
    _lib.check("rot_quat_rotate_n", _lib.fn("rot_quat_rotate_n")(Q.ctypes.data, V.ctypes.data,
                                                                 n, out.ctypes.data))
    return out[0] if (sq and sv) else out


def from_rotvec(v) -> np.ndarray:
    """Quaternions of rotation vectors (axis * angle, radians):
    (sin(theta/2) axis, cos(theta/2)) by rot_quat_from_rotvec_n (exact at 0,
    accurate for tiny angles; a NaN/Inf row gives a NaN row); canonical
    sign (w >= 0)."""
    V, single = vecs(v, "rotvec")
    out = np.empty((V.shape[0], 4))
    _lib.check("rot_quat_from_rotvec_n", _lib.fn("rot_quat_from_rotvec_n")(
        V.ctypes.data, V.shape[0], out.ctypes.data))
    return _ret(_canon_rows(out), single)


def as_rotvec(q) -> np.ndarray:
    """Rotation vectors (|v| in [0, pi]) of quaternions (any non-zero norm)
    by rot_quat_to_rotvec_n: 2 atan2(|u|, |w|) sign(w) u/|u|; q and -q give
    the same vector (except at exactly pi); a zero q gives 0, a non-finite
    one NaN."""
    Q, single = quats(q)
    out = np.empty((Q.shape[0], 3))
    _lib.check("rot_quat_to_rotvec_n", _lib.fn("rot_quat_to_rotvec_n")(
        Q.ctypes.data, Q.shape[0], out.ctypes.data))
    return _ret(out, single)


def as_matrix(q) -> np.ndarray:
    """(n, 3, 3) rotation matrices (row-major, acting on column vectors) by
    rot_quat_to_mat3_n (q normalised first; a zero or non-finite q gives a
    NaN matrix)."""
    Q, single = quats(q)
    m = np.empty((Q.shape[0], 3, 3))
    _lib.check("rot_quat_to_mat3_n", _lib.fn("rot_quat_to_mat3_n")(
        Q.ctypes.data, Q.shape[0], m.ctypes.data))
    return m[0] if single else m


def from_matrix(m) -> np.ndarray:
    """Quaternions of rotation matrices by rot_quat_from_mat3_n (Shepperd's
    method). The matrices must be rotations within ROT_MAT3_TOLERANCE
    (1e-6: |M^T M - I| entries, and det > 0), else RotkitValueError with
    .index the first bad matrix (project estimates with an SVD first).
    Canonical sign."""
    M = f64(m, "matrix")
    single = M.ndim == 2
    if single:
        M = M[None]
    if M.ndim != 3 or M.shape[1:] != (3, 3):
        raise RotkitValueError("matrix must have shape (n, 3, 3) or (3, 3), got %s" % (M.shape,),
                               status=EINVAL, func="from_matrix")
    M = np.ascontiguousarray(M)
    q = np.empty((M.shape[0], 4))
    bad = ctypes.c_size_t()
    st = _lib.fn("rot_quat_from_mat3_n")(M.ctypes.data, M.shape[0], q.ctypes.data,
                                         ctypes.addressof(bad))
    if st != _lib.OK:
        raise _lib.error("rot_quat_from_mat3_n", st, int(bad.value) if st == _lib.EDOM else None,
                         "matrix", "not a rotation within 1e-6" if st == _lib.EDOM else "")
    q = _canon_rows(q)
    return q[0] if single else q


def from_axis_angle(axis, angle) -> np.ndarray:
    """Quaternions of (axis, angle) pairs: the axis (any non-zero length)
    normalised, angle in radians; canonical sign."""
    A, sa = vecs(axis, "axis")
    ang = f64(angle, "angle")
    n = np.linalg.norm(A, axis=1)
    bad = np.flatnonzero(~(n > 0) | ~np.isfinite(n))
    if bad.size:
        raise RotkitValueError("from_axis_angle: zero or non-finite axis at row %d" % bad[0],
                               status=_lib.EDOM, index=int(bad[0]), func="from_axis_angle")
    v = A / n[:, None] * np.reshape(ang, (-1, 1))
    out = from_rotvec(v)
    return out[0] if (sa and np.ndim(angle) == 0) else out


def as_axis_angle(q) -> Tuple[np.ndarray, np.ndarray]:
    """(axis (n, 3) unit, angle (n,) in [0, pi]); the axis of the identity
    is (1, 0, 0)."""
    v = as_rotvec(q)
    V = np.atleast_2d(v)
    ang = np.linalg.norm(V, axis=1)
    axis = np.where(ang[:, None] > 0, V / np.where(ang > 0, ang, 1.0)[:, None],
                    np.array([1.0, 0.0, 0.0]))
    if np.ndim(v) == 1:
        return axis[0], ang[0]
    return axis, ang


def distance(a, b) -> np.ndarray:
    """Geodesic distance (radians, [0, pi]) between rotations, row by row:
    2 atan2(|a - s b|, |a + s b|), s the sign of a . b."""
    A, sa = quats(a, "a")
    B, sb = quats(b, "b")
    A = A / np.linalg.norm(A, axis=1)[:, None]
    B = B / np.linalg.norm(B, axis=1)[:, None]
    s = np.where(np.einsum("ij,ij->i", *np.broadcast_arrays(A, B)) < 0, -1.0, 1.0)[:, None]
    d = 2 * np.arctan2(np.linalg.norm(A - s * B, axis=1), np.linalg.norm(A + s * B, axis=1))
    return d[0] if (sa and sb) else d


# ---- Euler angles ---------------------------------------------------------------
_AXES = {"x": 0, "y": 1, "z": 2}
EULER_SEQS = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]


def _seq(seq: str):
    """scipy's convention: upper case = intrinsic, lower case = extrinsic."""
    if not isinstance(seq, str) or seq.lower() not in EULER_SEQS or \
            not (seq.isupper() or seq.islower()):
        raise _lib.UnknownNameError("Euler sequence", seq,
                                    [s.upper() for s in EULER_SEQS] + EULER_SEQS)
    return EULER_SEQS.index(seq.lower()), (0 if seq.isupper() else 1)


def from_euler(seq: str, angles) -> np.ndarray:
    """Quaternions from Euler angles (radians), scipy's convention for seq:
    "ZYX" (upper case) intrinsic, "xyz" (lower case) extrinsic; angles
    (n, 3) or (3,). Canonical sign (as rot_quat_from_euler)."""
    idx, frame = _seq(seq)
    A, single = vecs(angles, "angles")
    if not np.isfinite(A).all():
        bad = int(np.flatnonzero(~np.isfinite(A).all(axis=1))[0])
        raise RotkitValueError("from_euler: non-finite angle at row %d" % bad, status=_lib.EDOM,
                               index=bad, func="from_euler")
    out = None
    for i, ax in enumerate(seq.lower()):
        e = np.zeros((A.shape[0], 4))
        e[:, _AXES[ax]] = np.sin(A[:, i] / 2)
        e[:, 3] = np.cos(A[:, i] / 2)
        if out is None:
            out = e
        elif frame == 0:   # intrinsic: R = R1 R2 R3
            out = quat_mul(out, e)
        else:              # extrinsic: R = R3 R2 R1
            out = quat_mul(e, out)
    return _ret(canonical(out), single)


def as_euler(seq: str, q) -> np.ndarray:
    """Euler angles (radians) of q in scipy's convention for seq, the
    ranges of rot_quat_to_euler: first and third in (-pi, pi], the middle
    one in [-pi/2, pi/2] (Tait-Bryan) or [0, pi] (proper Euler). Computed
    with atan2 only (Bernardes and Viollet 2022) in numpy; rows within 1e-7
    rad of gimbal lock are handed to rot_quat_to_euler itself (third angle
    0, the first carries the rotation), which is the only per-row C call."""
    idx, frame = _seq(seq)
    Q, single = quats(q)
    bad = np.flatnonzero(~np.isfinite(Q).all(axis=1) | (Q == 0).all(axis=1))
    if bad.size:
        raise RotkitValueError("as_euler: zero or non-finite quaternion at row %d" % bad[0],
                               status=_lib.EDOM, index=int(bad[0]), func="as_euler")
    Q = Q / np.linalg.norm(Q, axis=1)[:, None]
    s = seq.lower()
    ext = s if frame == 1 else s[::-1]   # intrinsic = reversed extrinsic
    i, j, k = (_AXES[c] for c in ext)
    symmetric = i == k
    if symmetric:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2
    if symmetric:
        a, b, c, d = Q[:, 3], Q[:, i], Q[:, j], Q[:, k] * sign
    else:
        a, b = Q[:, 3] - Q[:, j], Q[:, i] + Q[:, k] * sign
        c, d = Q[:, j] + Q[:, 3], Q[:, k] * sign - Q[:, i]
    mid = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    hs, hd = np.arctan2(b, a), np.arctan2(d, c)
    first, third = hs - hd, hs + hd
    if not symmetric:
        third = third * sign
        mid = mid - np.pi / 2
    ang = np.stack([first, mid, third], axis=1)
    if frame == 0:
        ang = ang[:, ::-1]
    ang = np.where(ang <= -np.pi, ang + 2 * np.pi, ang)
    ang = np.where(ang > np.pi, ang - 2 * np.pi, ang)
    # gimbal lock: the middle angle within 1e-7 of its singular values
    m = ang[:, 1]
    lock = (np.abs(m) < 1e-7) | (np.abs(m - np.pi) < 1e-7) if symmetric else \
        (np.abs(np.abs(m) - np.pi / 2) < 1e-7)
    if lock.any():
        f = _lib.fn("rot_quat_to_euler")
        qa = np.empty(4)
        out = np.empty(3)
        for r in np.flatnonzero(lock):
            qa[:] = Q[r]
            _lib.check("rot_quat_to_euler", f(qa.ctypes.data, idx, frame, out.ctypes.data, None),
                       int(r))
            ang[r] = out
    ang = np.ascontiguousarray(ang)
    return _ret(ang, single)
