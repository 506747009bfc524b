import ctypes

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from rotkit import _lib
from conftest import random_quats


def c_rowwise(name, q, outlen, *extra):
    """The C library's per-element function over rows (reference)."""
    f = getattr(_lib.lib, name)
    out = np.empty((q.shape[0], outlen))
    for i in range(q.shape[0]):
        a = np.ascontiguousarray(q[i])
        f(a.ctypes.data_as(ctypes.c_void_p), *extra, out[i].ctypes.data_as(ctypes.c_void_p))
    return out


def test_rotvec_vs_scipy_and_c(rng):
    q = random_quats(rng, 500)
    q[:5] = [[1e-9, 0, 0, 1], [0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 1e-12, 1e-14], [0.1, 0.2, 0.3, -0.9]]
    q /= np.linalg.norm(q, axis=1)[:, None]
    rv = rotkit.as_rotvec(q)
    assert np.allclose(rv, Rotation.from_quat(q).as_rotvec(), atol=1e-12) or \
        np.allclose(np.abs(rv), np.abs(Rotation.from_quat(q).as_rotvec()), atol=1e-12)
    ref = c_rowwise("rot_quat_to_rotvec", q, 3)
    # angle exactly pi: either direction is the rotation; compare rotations
    assert np.allclose(rotkit.distance(rotkit.from_rotvec(rv), rotkit.from_rotvec(ref)), 0, atol=1e-12)
    back = rotkit.from_rotvec(rv)
    assert np.allclose(rotkit.distance(back, q), 0, atol=1e-12)
    c_back = c_rowwise("rot_quat_from_rotvec", rv, 4)
    assert np.allclose(back, rotkit.canonical(c_back), atol=4e-16)


def test_matrix_vs_scipy_and_c(rng):
    q = random_quats(rng, 300)
    m = rotkit.as_matrix(q)
    assert np.allclose(m, Rotation.from_quat(q).as_matrix(), atol=1e-15)
    assert np.allclose(m.reshape(-1, 9), c_rowwise("rot_quat_to_mat3", q, 9), atol=1e-15)
    back = rotkit.from_matrix(m)
    assert np.allclose(back, rotkit.canonical(q), atol=1e-15)
    assert np.allclose(back, c_rowwise("rot_quat_from_mat3", m.reshape(-1, 9), 4), atol=1e-15)
    bad = m.copy()
    bad[7] *= 2
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.from_matrix(bad)
    assert e.value.index == 7


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "XZX", "yxz", "YZY"])
def test_euler_vs_scipy_and_c(rng, seq):
    q = random_quats(rng, 300)
    ang = rotkit.as_euler(seq, q)
    # scipy's angles for the same convention (upper case intrinsic)
    assert np.allclose(ang, Rotation.from_quat(q).as_euler(seq), atol=1e-12)
    idx = rotkit.core.EULER_SEQS.index(seq.lower())
    frame = 0 if seq.isupper() else 1
    ref = np.empty_like(ang)
    f = _lib.lib.rot_quat_to_euler
    for i in range(q.shape[0]):
        a = np.ascontiguousarray(q[i])
        f(a.ctypes.data_as(ctypes.c_void_p), idx, frame, ref[i].ctypes.data_as(ctypes.c_void_p), None)
    assert np.allclose(ang, ref, atol=1e-12)
    back = rotkit.from_euler(seq, ang)
    assert np.allclose(rotkit.distance(back, q), 0, atol=1e-12)
    assert np.allclose(rotkit.from_euler(seq, ang), rotkit.canonical(Rotation.from_euler(seq, ang).as_quat()), atol=1e-15)


def test_euler_gimbal_lock_uses_c_rule():
    q = rotkit.from_euler("ZYX", [0.3, np.pi / 2, 0.2])
    ang = rotkit.as_euler("ZYX", q)
    assert ang[2] == 0.0
    assert rotkit.distance(rotkit.from_euler("ZYX", ang), q) < 1e-7


def test_unknown_euler_sequence_lists_choices():
    with pytest.raises(rotkit.UnknownNameError) as e:
        rotkit.as_euler("xyy", [0, 0, 0, 1])
    assert "xyz" in str(e.value) and isinstance(e.value, ValueError)


def test_mul_apply_axis_angle(rng):
    a, b = random_quats(rng, 50), random_quats(rng, 50)
    ab = rotkit.quat_mul(a, b)
    assert np.allclose(rotkit.distance(ab, (Rotation.from_quat(a) * Rotation.from_quat(b)).as_quat()), 0, atol=1e-14)
    v = rng.normal(size=(50, 3))
    assert np.allclose(rotkit.quat_apply(a, v), Rotation.from_quat(a).apply(v), atol=1e-14)
    axis, ang = rotkit.as_axis_angle(a)
    assert np.allclose(rotkit.from_axis_angle(axis, ang), rotkit.canonical(a), atol=1e-14)


def test_scipy_rotation_objects_accepted(rng):
    r = Rotation.from_quat(random_quats(rng, 10))
    assert np.allclose(rotkit.as_matrix(r), r.as_matrix(), atol=1e-15)
    m = rotkit.mean(r, "quat")
    assert m.shape == (4,)


def test_canonical_and_continuous():
    q = np.array([[0, 0, 0.6, -0.8], [0, 0, -1.0, 0.0], [0.6, 0, 0, 0.8]])
    c = rotkit.canonical(q)
    assert (c[:, 3] >= 0).all() and c[1, 2] == 1.0
    seq = np.array([[0, 0, 0, 1.0], [0, 0, 0.1, -0.99], [0, 0, 0.2, -0.98]])
    k = rotkit.make_continuous(seq)
    assert (np.einsum("ij,ij->i", k[1:], k[:-1]) > 0).all() and k[0, 3] == 1.0
