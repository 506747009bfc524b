"""Core conversions and quaternion operations, vectorised over (n, 4) arrays.

The C library converts one rotation per call (rot_quat_from_rotvec, ...);
calling it once per row from Python would cost a Python loop per rotation,
so these are numpy transcriptions of the same formulas (the header's
rot_quat_* contracts), checked against the C functions row by row in
python/tests/test_core.py. Quaternions are (x, y, z, w), scalar last.

Signs: every function returning quaternions from rotation vectors,
matrices, axis-angle pairs or Euler angles returns the canonical sign
(w >= 0; where w == 0 the first non-zero of x, y, z positive), as the C
functions do; quat_mul and quat_inv keep the signs their inputs imply.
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


def quat_mul(a, b) -> np.ndarray:
    """Hamilton product a b (b applied first), row by row, broadcasting a
    single quaternion against an array."""
    A, sa = quats(a, "a")
    B, sb = quats(b, "b")
    x1, y1, z1, w1 = A.T
    x2, y2, z2, w2 = B.T
    out = np.stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                    w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                    w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
                    w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2], axis=-1)
    return out[0] if (sa and sb) else out


def quat_inv(q) -> np.ndarray:
    """Inverse of unit quaternions: the conjugate (-x, -y, -z, w)."""
    a, single = quats(q)
    return _ret(a * np.array([-1.0, -1.0, -1.0, 1.0]), single)


def quat_apply(q, v) -> np.ndarray:
    """Rotate vectors: R(q) v, row by row (q normalised first)."""
    Q, sq = quats(q)
    V, sv = vecs(v, "v")
    Q = Q / np.linalg.norm(Q, axis=1)[:, None]
    u, w = Q[:, :3], Q[:, 3:4]
    t = 2.0 * np.cross(u, V)
    out = V + w * t + np.cross(u, t)
    return out[0] if (sq and sv) else out


def from_rotvec(v) -> np.ndarray:
    """Quaternions of rotation vectors (axis * angle, radians):
    (sin(theta/2) axis, cos(theta/2)), computed as v sinc-ratio so small
    angles are exact; canonical sign."""
    V, single = vecs(v, "rotvec")
    theta = np.linalg.norm(V, axis=1)
    # sin(theta/2)/theta = sinc(theta / (2 pi)) / 2 (np.sinc is normalised)
    k = 0.5 * np.sinc(theta / (2 * np.pi))
    out = np.empty((V.shape[0], 4))
    out[:, :3] = V * k[:, None]
    out[:, 3] = np.cos(theta / 2)
    return _ret(canonical(out), single)


def as_rotvec(q) -> np.ndarray:
    """Rotation vectors (|v| in [0, pi]) of quaternions (any norm):
    2 atan2(|u|, w) u/|u| after taking w >= 0."""
    Q, single = quats(q)
    Q = canonical(Q)
    u = Q[:, :3]
    s = np.linalg.norm(u, axis=1)
    ang = 2 * np.arctan2(s, Q[:, 3])
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(s > 0, ang / np.where(s > 0, s, 1.0), 2.0 / Q[:, 3])
    return _ret(u * k[:, None], single)


def as_matrix(q) -> np.ndarray:
    """(n, 3, 3) rotation matrices (row-major, acting on column vectors)."""
    Q, single = quats(q)
    Q = Q / np.linalg.norm(Q, axis=1)[:, None]
    x, y, z, w = Q.T
    m = np.empty((Q.shape[0], 3, 3))
    m[:, 0, 0] = 1 - 2 * (y * y + z * z)
    m[:, 0, 1] = 2 * (x * y - z * w)
    m[:, 0, 2] = 2 * (x * z + y * w)
    m[:, 1, 0] = 2 * (x * y + z * w)
    m[:, 1, 1] = 1 - 2 * (x * x + z * z)
    m[:, 1, 2] = 2 * (y * z - x * w)
    m[:, 2, 0] = 2 * (x * z - y * w)
    m[:, 2, 1] = 2 * (y * z + x * w)
    m[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return m[0] if single else m


def from_matrix(m) -> np.ndarray:
    """Quaternions of rotation matrices (Shepperd's method: the largest of
    w, x, y, z is taken from the diagonal). The matrices must be rotations
    within ROT_MAT3_TOLERANCE (1e-6: |M^T M - I| entries and det > 0), as
    rot_quat_from_mat3 requires, else RotkitValueError with the index;
    project estimates with an SVD first. Canonical sign."""
    M = f64(m, "matrix")
    single = M.ndim == 2
    if single:
        M = M[None]
    if M.ndim != 3 or M.shape[1:] != (3, 3):
        raise RotkitValueError("matrix must have shape (n, 3, 3) or (3, 3), got %s" % (M.shape,),
                               status=EINVAL, func="from_matrix")
    err = np.abs(np.einsum("nki,nkj->nij", M, M) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(M)
    bad = np.flatnonzero(~(err <= 1e-6) | ~(det > 0))
    if bad.size:
        raise RotkitValueError("from_matrix: matrix %d is not a rotation (within 1e-6)"
                               % bad[0], status=_lib.EDOM, index=int(bad[0]),
                               func="from_matrix")
    tr = np.trace(M, axis1=1, axis2=2)
    d = np.stack([M[:, 0, 0], M[:, 1, 1], M[:, 2, 2], tr], axis=1)
    k = np.argmax(d, axis=1)
    q = np.empty((M.shape[0], 4))
    for case in range(4):
        sel = k == case
        if not sel.any():
            continue
        A = M[sel]
        if case == 3:
            r = np.sqrt(1 + tr[sel])
            s = 0.5 / r
            q[sel] = np.stack([(A[:, 2, 1] - A[:, 1, 2]) * s, (A[:, 0, 2] - A[:, 2, 0]) * s,
                               (A[:, 1, 0] - A[:, 0, 1]) * s, 0.5 * r], axis=1)
        else:
            i, j, kk = case, (case + 1) % 3, (case + 2) % 3
            r = np.sqrt(1 + A[:, i, i] - A[:, j, j] - A[:, kk, kk])
            s = 0.5 / r
            comp = np.empty((A.shape[0], 4))
            comp[:, i] = 0.5 * r
            comp[:, j] = (A[:, j, i] + A[:, i, j]) * s
            comp[:, kk] = (A[:, kk, i] + A[:, i, kk]) * s
            comp[:, 3] = (A[:, kk, j] - A[:, j, kk]) * s
            q[sel] = comp
    q /= np.linalg.norm(q, axis=1)[:, None]
    q = canonical(q)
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
