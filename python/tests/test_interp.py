import ctypes

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

import rotkit
from rotkit import _lib
from conftest import Q, random_quats, walk


def test_slerp_vs_scipy_and_c(rng):
    a, b = random_quats(rng, 200), random_quats(rng, 200)
    t = rng.random(200)
    r = rotkit.slerp(a, b, t)
    for i in range(0, 200, 17):
        ref = Slerp([0, 1], Rotation.from_quat([a[i], b[i]]))([t[i]]).as_quat()[0]
        assert rotkit.distance(r[i], ref) < 1e-12
        out, qa, qb = Q(), Q(*a[i]), Q(*b[i])
        _lib.lib.rot_slerp(ctypes.addressof(qa), ctypes.addressof(qb), t[i], ctypes.addressof(out))
        assert np.array_equal(r[i], [out.x, out.y, out.z, out.w])  # one C path: same bits


def test_slerp_broadcast_and_zero_d_t(rng):
    a, b = random_quats(rng, 2)
    r0 = rotkit.slerp(a, b, np.array(0.5))           # defect: 0-d array t raised IndexError
    assert r0.shape == (4,)
    assert np.allclose(r0, rotkit.slerp(a, b, 0.5))
    many = rotkit.slerp(a, b, np.linspace(0, 1, 5))
    assert many.shape == (5, 4) and np.array_equal(many[0], a)
    # lists, float32 and strided inputs are converted once
    q = random_quats(rng, 20)
    strided = q[::2]
    assert np.allclose(rotkit.slerp(strided, q[1::2], 0.3),
                       rotkit.slerp(np.ascontiguousarray(strided), np.ascontiguousarray(q[1::2]), 0.3))
    assert rotkit.slerp(a.tolist(), b.astype(np.float32), 0.2).dtype == np.float64


def test_spline_vs_scipy_rotation_spline_at_keys_and_continuity(rng):
    t = np.cumsum(rng.uniform(0.5, 1.5, 12))
    q = walk(rng, 12, 0.3)
    c = rotkit.Curve("spline", t, q)
    assert np.allclose(rotkit.distance(c(t), q), 0, atol=1e-12)
    # scipy's RotationSpline is also a C2 cubic through the keys; the two
    # differ in construction (scipy: cubic in rotation vectors) -> close, not equal
    tt = np.linspace(t[0], t[-1], 300)
    sp = RotationSpline(t, Rotation.from_quat(q))
    assert np.max(rotkit.distance(c(tt), sp(tt).as_quat())) < 0.05
    qs, w = c.eval(tt, omega=True)
    # omega against finite differences of q (body rate: 2 q^* dq/dt)
    h = 1e-6
    inner = tt[1:-1]
    dq = (c(inner + h) - c(inner - h)) / (2 * h)
    fd = 2 * rotkit.quat_mul(rotkit.quat_inv(c(inner)), dq)[:, :3]
    assert np.allclose(fd, w[1:-1], atol=1e-6)
    # continuity of sign
    assert (np.einsum("ij,ij->i", qs[1:], qs[:-1]) > 0).all()


@pytest.mark.parametrize("kind", ["slerp", "bezier", "squad", "spline", "spline-recursive", "step"])
def test_every_kind_matches_c_eval(rng, kind):
    t = np.arange(5.0)
    q = walk(rng, 5, 0.2)
    c = rotkit.Curve(kind, t, q)
    f = _lib.lib.rot_curve_eval
    f.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    tt = np.linspace(0, 4, 37)
    qs, w, a = c.eval(tt, omega=True, alpha=True)
    for i, ti in enumerate(tt):
        out, wo, ao = np.empty(4), np.empty(3), np.empty(3)
        assert f(c._h, ti, out.ctypes.data, wo.ctypes.data, ao.ctypes.data) == 0
        assert np.allclose(out, qs[i], atol=4 * np.finfo(float).eps)
        assert np.array_equal(wo, w[i]) and np.array_equal(ao, a[i])


def test_extrapolate_default_raises_like_scipy(rng):
    t = np.arange(4.0)
    c = rotkit.Curve("spline", t, walk(rng, 4))
    with pytest.raises(rotkit.OutOfRangeError) as e:
        c([0.5, 1.0, 3.5, -0.1])
    assert e.value.index == 2 and isinstance(e.value, ValueError)
    with pytest.raises(ValueError):  # scipy raises ValueError too
        Slerp(t, Rotation.from_quat(walk(rng, 4)))([3.5])
    clamp = rotkit.Curve("spline", t, walk(rng, 4), extrapolate="clamp")
    assert np.allclose(clamp(10.0), clamp(3.0))
    ext = rotkit.Curve("slerp", t, walk(rng, 4), extrapolate="extend")
    assert rotkit.distance(ext(3.5), ext(3.0)) > 0
    loop = rotkit.Curve("slerp", t, walk(rng, 4), extrapolate="loop")
    assert np.allclose(rotkit.distance(loop(4.5), loop(1.5)), 0, atol=1e-12)


def test_nan_time_index(rng):
    c = rotkit.Curve("slerp", np.arange(4.0), walk(rng, 4), extrapolate="clamp")
    with pytest.raises(rotkit.RotkitValueError) as e:
        c([0.5, 1.0, np.nan])
    assert e.value.index == 2 and e.value.status == _lib.EDOM


def test_bad_keys_errors(rng):
    q = walk(rng, 5)
    with pytest.raises(rotkit.UnknownNameError) as e:
        rotkit.Curve("cubic", np.arange(5.0), q)
    assert "spline" in str(e.value) and e.value.choices
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.Curve("spline", np.array([0, 1, 1, 2, 3.0]), q)
    assert e.value.status == _lib.EDOM and e.value.index == 2
    bad = q.copy()
    bad[3] = 0
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.Curve("spline", np.arange(5.0), bad)
    assert e.value.index == 3


def test_hermite_from_tangents_equals_bezier(rng):
    t = np.cumsum(rng.uniform(0.5, 1.5, 8))
    q = walk(rng, 8, 0.3)
    ri, ro = rotkit.tangents("bezier", t, q)
    h = rotkit.Curve.hermite(t, q, ro, ri)
    b = rotkit.Curve("bezier", t, q)
    tt = np.linspace(t[0], t[-1], 50)
    assert np.max(rotkit.distance(h(tt), b(tt))) < 1e-12


def test_gltf_linear_is_slerp_and_clamp(rng):
    t = np.arange(4.0)
    q = walk(rng, 4)
    g = rotkit.Curve.gltf("linear", t, q, extrapolate="clamp")
    s = rotkit.Curve("slerp", t, q)
    tt = np.linspace(0, 3, 20)
    assert np.max(rotkit.distance(g(tt), s(tt))) < 1e-14
    assert np.allclose(g(5.0), g(3.0))
    cub = np.stack([np.zeros_like(q), q, np.zeros_like(q)], axis=1)
    gc = rotkit.Curve.gltf("cubicspline", t, cub)
    assert np.allclose(rotkit.distance(gc(t), q), 0, atol=1e-14)


def test_pose_curve(rng):
    t = np.arange(6.0)
    q = walk(rng, 6)
    p = rng.normal(size=(6, 3))
    c = rotkit.PoseCurve("spline", t, q, p)
    qq, pp, v = c.eval(t, velocity=True)
    assert np.allclose(pp, p, atol=1e-12) and np.allclose(rotkit.distance(qq, q), 0, atol=1e-12)
    tt = np.linspace(0.5, 4.5, 9)
    h = 1e-6
    fd = (c(tt + h)[1] - c(tt - h)[1]) / (2 * h)
    assert np.allclose(c.eval(tt, velocity=True)[2], fd, atol=1e-6)
    rot_only = rotkit.Curve("spline", t, q)
    assert np.max(rotkit.distance(c(tt)[0], rot_only(tt))) < 1e-14
    with pytest.raises(rotkit.OutOfRangeError):
        c(6.5)
    screw = rotkit.PoseCurve("slerp", t, q, p, mode="screw")
    assert np.allclose(screw(t)[1], p, atol=1e-12)


needs_bspline = pytest.mark.skipif(not rotkit.bspline.available(),
                                   reason="librotkit without rot_bspline_* (issue 13 not merged)")


@needs_bspline
def test_bspline_eval_and_fit(rng):
    ctrl = walk(rng, 10, 0.2)
    s = rotkit.BSpline(ctrl, t0=0.0, dt=1.0)
    t0, t1 = s.domain
    tt = np.linspace(t0, t1, 40)
    q, w = s.eval(tt, omega=True)
    h = 1e-6
    inner = tt[1:-1]
    dq = (s(inner + h) - s(inner - h)) / (2 * h)
    fd = 2 * rotkit.quat_mul(rotkit.quat_inv(s(inner)), dq)[:, :3]
    assert np.allclose(fd, w[1:-1], atol=1e-6)
    fit, info = rotkit.bspline_fit(tt, q, 1.0)
    assert info["rms_residual"] < 1e-3
