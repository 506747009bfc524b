"""B-splines (rot_bspline_*, rot_bspline_fit, rot_pose_bspline_*) against
independent references: a numpy/scipy transcription of the cumulative
formula of the header (Exp/Log by scipy), finite differences of eval for
the rates and Jacobians, and the fit recovering a known spline."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from rotkit import _lib
from conftest import walk

pytestmark = pytest.mark.skipif(not rotkit.bspline.available(), reason="no B-splines in lib")


def cumbasis(u):
    """Uniform cumulative cubic basis Btilde_1..3 (the header's closed form)."""
    return np.array([(5 + 3 * u - 3 * u ** 2 + u ** 3) / 6, (1 + 3 * u + 3 * u ** 2 - 2 * u ** 3) / 6,
                     u ** 3 / 6])


def ref_eval(ctrl, t0, dt, t):
    """R(t) = c_i prod_j Exp(Btilde_j d_j), d_j = Log(c_{i+j-1}^-1 c_{i+j}) (shorter way)."""
    R = Rotation.from_quat(ctrl)
    nseg = len(ctrl) - 3
    i = min(int(np.floor((t - t0) / dt)), nseg - 1)
    u = (t - t0) / dt - i
    B = cumbasis(u)
    out = R[i]
    for j in range(1, 4):
        d = (R[i + j - 1].inv() * R[i + j]).as_rotvec()
        out = out * Rotation.from_rotvec(B[j - 1] * d)
    return out


def rot_diff(a, b):
    """Log(a^-1 b) (rotation vectors) for quaternion arrays a, b."""
    return (Rotation.from_quat(a).inv() * Rotation.from_quat(b)).as_rotvec()


@pytest.fixture
def spline(rng):
    ctrl = walk(rng, 10, 0.4)
    return ctrl, rotkit.BSpline(ctrl, 2.0, 0.5)


def test_eval_matches_independent_formula(spline, rng):
    ctrl, s = spline
    assert s.domain == (2.0, 2.0 + 7 * 0.5) and s.n_ctrl == 10
    assert np.allclose(s.knots, 2.0 + (np.arange(14) - 3) * 0.5, atol=0, rtol=1e-15)
    ts = np.concatenate([rng.uniform(*s.domain, 50), [2.0, 2.5, 5.5]])
    q = s.eval(ts)
    assert q.shape == (53, 4)
    for k, t in enumerate(ts):
        ref = ref_eval(ctrl, 2.0, 0.5, t)
        assert rotkit.distance(q[k], ref.as_quat()) < 1e-13
    # continuous signs (no jumps between close samples)
    qq = s.eval(np.linspace(*s.domain, 500))
    assert (np.einsum("ij,ij->i", qq[1:], qq[:-1]) > 0).all()
    # controls: unit, sign-aligned, the same rotations
    c = s.control
    assert np.allclose(np.linalg.norm(c, axis=1), 1, atol=1e-15)
    assert (np.einsum("ij,ij->i", c[1:], c[:-1]) >= 0).all()
    assert np.all(rotkit.distance(c, ctrl) < 1e-15)
    # scalar in, single out
    assert s.eval(3.0).shape == (4,)


def test_omega_alpha_vs_finite_differences(spline):
    _, s = spline
    h = 1e-5
    for t in (2.3, 3.1, 4.4, 5.2):
        q, w, a = s.eval(t, omega=True, alpha=True)
        qm, qp = s.eval([t - h, t + h])
        w_fd = rot_diff(qm, qp) / (2 * h)   # body frame: R(t-h)^-1 R(t+h)
        assert np.abs(w - w_fd).max() < 1e-7 * (1 + np.abs(w).max())
        _, wm, _ = s.eval(t - h, omega=True, alpha=True)
        _, wp, _ = s.eval(t + h, omega=True, alpha=True)
        assert np.abs(a - (wp - wm) / (2 * h)).max() < 1e-5 * (1 + np.abs(a).max())
        # q the same bits with or without rates
        assert np.array_equal(q, s.eval(t))


def test_jacobian_vs_finite_differences(spline):
    ctrl, s = spline
    t = 3.3
    first, jq, jw, ja = s.jacobian(t)
    assert first == 2 and jq.shape == (3, 12)   # span [3.0, 3.5): m = 5, first = m - 3
    q0, w0, a0 = s.eval(t, omega=True, alpha=True)
    eps = 1e-6
    c = s.control
    for col in range(12):
        k, ax = first + col // 3, col % 3
        d = np.zeros(3)
        d[ax] = eps
        res = []
        for sgn in (1, -1):
            cc = c.copy()
            cc[k] = (Rotation.from_quat(c[k]) * Rotation.from_rotvec(sgn * d)).as_quat()
            sp = rotkit.BSpline(cc, 2.0, 0.5)
            res.append(sp.eval(t, omega=True, alpha=True))
        dq = rot_diff(res[1][0], res[0][0]) / (2 * eps)
        assert np.abs(dq - jq[:, col]).max() < 1e-7
        assert np.abs((res[0][1] - res[1][1]) / (2 * eps) - jw[:, col]).max() < 1e-6
        assert np.abs((res[0][2] - res[1][2]) / (2 * eps) - ja[:, col]).max() < 1e-5


def test_extrapolate_modes(spline):
    ctrl, s = spline
    t0, t1 = s.domain
    with pytest.raises(rotkit.OutOfRangeError) as e:
        s.eval([3.0, t1 + 0.1, t0 - 1])
    assert e.value.index == 1
    c = rotkit.BSpline(ctrl, 2.0, 0.5, extrapolate="clamp")
    q, w = c.eval(t1 + 1.0, omega=True)
    assert np.array_equal(q, c.eval(t1)) and np.array_equal(w, np.zeros(3))
    x = rotkit.BSpline(ctrl, 2.0, 0.5, extrapolate="extend")
    tt = t1 + 0.2   # the end span's cubic continued: u = 1.4
    assert rotkit.distance(x.eval(tt), ref_eval_u(ctrl, 6, 1.4)) < 1e-13
    lp = rotkit.BSpline(ctrl, 2.0, 0.5, extrapolate="loop")
    assert rotkit.distance(lp.eval(t1 + 0.7), lp.eval(t0 + 0.7)) < 1e-12
    with pytest.raises(rotkit.UnknownNameError) as e:
        rotkit.BSpline(ctrl, extrapolate="wrap")
    assert "extend" in e.value.choices


def ref_eval_u(ctrl, i, u):
    R = Rotation.from_quat(ctrl)
    B = cumbasis(u)
    out = R[i]
    for j in range(1, 4):
        out = out * Rotation.from_rotvec(B[j - 1] * (R[i + j - 1].inv() * R[i + j]).as_rotvec())
    return out.as_quat()


def test_from_knots_uniform_equals_uniform(spline, rng):
    ctrl, s = spline
    k = s.knots
    s2 = rotkit.BSpline.from_knots(k, ctrl)
    ts = rng.uniform(*s.domain, 30)
    assert np.abs(s.eval(ts) - s2.eval(ts)).max() < 8 * np.finfo(float).eps
    # repeated interior knot (r = 3): C0, omega jumps there
    kn = np.array([0, 0, 0, 0, 1, 1, 1, 2, 3, 3, 3, 3], float)
    s3 = rotkit.BSpline.from_knots(kn, ctrl[:8])
    _, wl = s3.eval(1 - 1e-9, omega=True)
    _, wr = s3.eval(1 + 1e-9, omega=True)
    assert rotkit.distance(s3.eval(1 - 1e-9), s3.eval(1 + 1e-9)) < 1e-7
    assert np.abs(wl - wr).max() > 1e-3


def test_bad_input_status_and_index(spline):
    ctrl, _ = spline
    bad = ctrl.copy()
    bad[6] = np.nan
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.BSpline(bad)
    assert e.value.status == _lib.EDOM
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.BSpline(ctrl[:3])
    assert e.value.status == _lib.EINVAL
    # a knot vector longer than the controls allow is refused before the
    # library could read past the control array (and a shorter one too)
    for nk in (len(ctrl) + 5, len(ctrl) + 3, 40):
        with pytest.raises(rotkit.RotkitValueError) as e:
            rotkit.BSpline.from_knots(np.arange(float(nk)), ctrl)
        assert e.value.status == _lib.EINVAL and "knots" in str(e.value)
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.BSpline(ctrl, dt=0)
    assert e.value.status == _lib.EDOM
    s = rotkit.BSpline(ctrl, extrapolate="clamp")
    with pytest.raises(rotkit.RotkitValueError) as e:
        s.eval([1.0, 2.0, np.nan, np.inf])
    assert e.value.index == 2 and e.value.status == _lib.EDOM
    x = rotkit.BSpline(ctrl, extrapolate="extend")
    with pytest.raises(rotkit.RotkitValueError) as e:
        x.eval([1.0, 1e12])
    assert e.value.status == _lib.ERANGE and e.value.index == 1


def test_fit_recovers_controls_noiseless(rng):
    ctrl = walk(rng, 12, 0.3)
    s = rotkit.BSpline(ctrl, 1.0, 0.25)
    ts = rng.permutation(np.linspace(*s.domain, 400))   # any order
    q = s.eval(ts)
    q[::3] *= -1                                        # any sign
    fit, info = rotkit.bspline_fit(ts, q, 0.25)
    assert info["converged"] == 1 and info["n_ctrl"] == 12 and info["n_samples"] == 400
    assert fit.domain == s.domain
    assert np.all(rotkit.distance(fit.control, ctrl) < 1e-9)
    assert info["rms_residual"] < 1e-9 and info["max_residual"] < 1e-9
    # extrapolate= of the result
    with pytest.raises(rotkit.OutOfRangeError):
        fit.eval(s.domain[1] + 1)
    f2, _ = rotkit.bspline_fit(ts, q, 0.25, extrapolate="clamp")
    assert np.array_equal(f2.eval(100.0), f2.eval(s.domain[1]))


def test_fit_robust_loss_ignores_outliers(rng):
    ctrl = walk(rng, 12, 0.3)
    s = rotkit.BSpline(ctrl, 0.0, 1.0)
    ts = np.linspace(*s.domain, 600)
    q = s.eval(ts)
    out = rng.choice(600, 30, replace=False)
    ax = rng.normal(size=(30, 3))
    ax /= np.linalg.norm(ax, axis=1)[:, None]
    q[out] = rotkit.quat_mul(q[out], rotkit.from_rotvec(ax * np.radians(30)))
    ev = np.linspace(*s.domain, 200)
    err = {}
    for loss in ("squared", "huber", "cauchy"):
        f, info = rotkit.bspline_fit(ts, q, 1.0, loss=loss, loss_scale=np.radians(1))
        err[loss] = rotkit.distance(f.eval(ev), s.eval(ev)).max()
    # Cauchy's influence at r = 30 deg, c = 1 deg is 2 c^2 / r ~ 1.2e-3 per
    # outlier (vs 2 r per inlier): ~5 outliers against ~50 inliers per
    # span leave a bias of about 6e-5 rad, 100x below squared loss's
    assert err["cauchy"] < 2e-4
    assert err["huber"] < err["squared"] / 3
    assert err["squared"] > np.radians(0.5)
    with pytest.raises(rotkit.UnknownNameError) as e:
        rotkit.bspline_fit(ts, q, 1.0, loss="tukey")
    assert e.value.choices == ["cauchy", "huber", "squared"]


def test_fit_errors(rng):
    ts = np.linspace(0, 10, 50)
    q = walk(rng, 50, 0.05)
    w = np.ones(50)
    w[17] = -1
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.bspline_fit(ts, q, 1.0, weights=w)
    assert e.value.status == _lib.EDOM and e.value.index == 17
    t2 = ts.copy()
    t2[31] = np.nan
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.bspline_fit(t2, q, 1.0)
    assert e.value.index == 31
    gap = np.concatenate([np.linspace(0, 2, 20), np.linspace(8, 10, 20)])
    with pytest.raises(rotkit.DegenerateError):
        rotkit.bspline_fit(gap, q[:40], 0.5)
    f, info = rotkit.bspline_fit(gap, q[:40], 0.5, lambda_=1e-3)   # bridged
    assert info["n_ctrl"] == 23
    with pytest.raises(rotkit.NotConvergedError) as e:
        rotkit.bspline_fit(ts, q, 1.0, loss="cauchy", max_iterations=1)
    assert isinstance(e.value.spline, rotkit.BSpline) and e.value.info["converged"] == 0


def bspline_basis(u):
    """Ordinary uniform cubic B-spline weights of controls i..i+3."""
    return np.array([(1 - u) ** 3, 3 * u ** 3 - 6 * u ** 2 + 4, -3 * u ** 3 + 3 * u ** 2 + 3 * u + 1,
                     u ** 3]) / 6


@pytest.mark.parametrize("mode", ["split", "se3"])
def test_pose_bspline(rng, mode):
    q = walk(rng, 9, 0.3)
    p = np.cumsum(rng.normal(0, 1, (9, 3)), axis=0)
    s = rotkit.PoseBSpline(q, p, 1.0, 0.5, mode=mode)
    assert s.mode == mode and s.domain == (1.0, 4.0) and s.n_ctrl == 9
    rot = rotkit.BSpline(q, 1.0, 0.5)
    ts = rng.uniform(*s.domain, 20)
    qq, pp, r = s.eval(ts, rates=True)
    assert np.all(rotkit.distance(qq, rot.eval(ts)) < 1e-13)   # both modes: the rotation spline
    _, w, a = rot.eval(ts, omega=True, alpha=True)
    assert np.abs(r["body_velocity"][:, 3:] - w).max() < 1e-12
    assert np.abs(r["body_acceleration"][:, 3:] - a).max() < 1e-11
    if mode == "split":
        for k, t in enumerate(ts):
            i = min(int((t - 1.0) / 0.5), 5)
            ref = bspline_basis((t - 1.0) / 0.5 - i) @ p[i:i + 4]
            assert np.abs(pp[k] - ref).max() < 1e-13 * (1 + np.abs(ref).max())
    else:   # SE3: T_i prod exp(B~_j d_j) with scipy's expm/logm (independent)
        from scipy.linalg import expm, logm

        def T(qk, pk):
            M = np.eye(4)
            M[:3, :3] = Rotation.from_quat(qk).as_matrix()
            M[:3, 3] = pk
            return M
        for k, t in enumerate(ts[:5]):
            i = min(int((t - 1.0) / 0.5), 5)
            B = cumbasis((t - 1.0) / 0.5 - i)
            M = T(q[i], p[i])
            for j in range(1, 4):
                D = np.real(logm(np.linalg.solve(T(q[i + j - 1], p[i + j - 1]), T(q[i + j], p[i + j]))))
                M = M @ expm(B[j - 1] * D)
            assert np.abs(M[:3, 3] - pp[k]).max() < 1e-9 * (1 + np.abs(pp[k]).max())
    # world rates vs finite differences of p; body velocity = R^T dp/dt
    h = 1e-5
    for k, t in enumerate(ts[:5]):
        _, pm = s.eval(t - h)
        _, pq = s.eval(t + h)
        v = (pq - pm) / (2 * h)
        assert np.abs(r["world_velocity"][k] - v).max() < 1e-6 * (1 + np.abs(v).max())
        Rm = Rotation.from_quat(qq[k]).as_matrix()
        assert np.abs(Rm.T @ r["world_velocity"][k] - r["body_velocity"][k, :3]).max() < 1e-11
        assert np.abs(Rm @ r["body_velocity"][k, 3:] - r["world_omega"][k]).max() < 1e-12
    # jacobian: the translation column of control first+1 against finite differences
    t = 2.2
    first, jp, jv, ja = s.jacobian(t)
    assert first == 2 and jp.shape == (6, 24)
    eps = 1e-6
    for col in range(24):
        k, c = first + col // 6, col % 6
        res = []
        for sg in (1, -1):
            qc, pc = s.control
            d = np.zeros(6)
            d[c] = sg * eps
            if mode == "split":
                pc[k] += d[:3]
                qc[k] = (Rotation.from_quat(qc[k]) * Rotation.from_rotvec(d[3:])).as_quat()
            else:
                from scipy.linalg import expm
                Tk = T(qc[k], pc[k])
                hat = np.zeros((4, 4))
                hat[:3, :3] = np.array([[0, -d[5], d[4]], [d[5], 0, -d[3]], [-d[4], d[3], 0]])
                hat[:3, 3] = d[:3]
                Tn = Tk @ expm(hat)
                qc[k], pc[k] = Rotation.from_matrix(Tn[:3, :3]).as_quat(), Tn[:3, 3]
            res.append(rotkit.PoseBSpline(qc, pc, 1.0, 0.5, mode=mode).eval(t, rates=True))
        q0, p0 = s.eval(t)
        if mode == "split":
            dpos = (res[0][1] - res[1][1]) / (2 * eps)
            drot = rot_diff(res[1][0], res[0][0]) / (2 * eps)
            dv = (res[0][2]["world_velocity"] - res[1][2]["world_velocity"]) / (2 * eps)
            assert np.abs(dv - jv[:3, col]).max() < 1e-6
        else:
            Tp, Tm = T(*res[0][:2]), T(*res[1][:2])
            L = np.real(logm(np.linalg.solve(Tm, Tp))) / (2 * eps)
            dpos, drot = L[:3, 3], np.array([L[2, 1], L[0, 2], L[1, 0]])
            dv = (res[0][2]["body_velocity"] - res[1][2]["body_velocity"]) / (2 * eps)
            assert np.abs(dv - jv[:, col]).max() < 1e-5
        assert np.abs(dpos - jp[:3, col]).max() < 1e-6
        assert np.abs(drot - jp[3:, col]).max() < 1e-6


def test_pose_bspline_errors(rng):
    q = walk(rng, 6, 0.3)
    p = rng.normal(size=(6, 3))
    p[4, 1] = np.inf
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.PoseBSpline(q, p)
    assert e.value.status == _lib.EDOM and e.value.index == 4
    with pytest.raises(rotkit.UnknownNameError) as e:
        rotkit.PoseBSpline(q, np.zeros((6, 3)), mode="screw")
    assert e.value.choices == ["se3", "split"]
    s = rotkit.PoseBSpline(q, np.zeros((6, 3)))
    with pytest.raises(rotkit.OutOfRangeError) as e:
        s.eval([0.5, 3.5])
    assert e.value.index == 1
    c = rotkit.PoseBSpline(q, np.zeros((6, 3)), extrapolate="clamp")
    _, _, r = c.eval(10.0, rates=True)
    assert all(np.array_equal(v, np.zeros_like(v)) for v in r.values())


def test_pose_bspline_fit_recovers_split_spline(rng):
    q = walk(rng, 10, 0.3)
    p = np.cumsum(rng.normal(0, 1, (10, 3)), axis=0)
    s = rotkit.PoseBSpline(q, p, 0.0, 0.5)
    ts = rng.permutation(np.linspace(*s.domain, 300))
    qs, ps = s.eval(ts)
    f, info = rotkit.pose_bspline_fit(ts, qs, ps, 0.5)
    assert isinstance(f, rotkit.PoseBSpline) and f.mode == "split" and f.domain == s.domain
    assert info["converged"] == 1 and info["rotation"]["n_ctrl"] == 10
    fq, fp = f.control
    assert np.all(rotkit.distance(fq, q) < 1e-9)
    assert np.abs(fp - p).max() < 1e-9
    # rotation part exactly bspline_fit's
    r, _ = rotkit.bspline_fit(ts, qs, 0.5)
    assert np.array_equal(rotkit.canonical(r.control), rotkit.canonical(fq))
    # a position outlier under cauchy: rotations untouched, positions barely moved
    ps2 = ps.copy()
    ps2[10] += [5.0, 0, 0]
    f2, _ = rotkit.pose_bspline_fit(ts, qs, ps2, 0.5, loss="cauchy", loss_scale=0.01,
                                    max_iterations=200)
    assert np.abs(f2.control[1] - p).max() < 1e-4
    bad = ps.copy()
    bad[42, 2] = np.nan
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.pose_bspline_fit(ts, qs, bad, 0.5)
    assert e.value.status == _lib.EDOM and e.value.index == 42
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.pose_bspline_fit(ts, qs, ps, 0.5, mode="se3")
    assert e.value.status == _lib.EINVAL
