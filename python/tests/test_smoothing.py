import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from rotkit import _lib
from conftest import walk

EPS = np.finfo(float).eps


def noisy_walk(rng, n=400):
    q = walk(rng, n, 0.01)
    noise = rotkit.from_rotvec(rng.normal(0, 0.01, (n, 3)))
    return q, rotkit.quat_mul(q, noise)


def test_smooth_box_quat_vs_independent_numpy(rng):
    """QUAT with a box: align each window to its centre, average, renormalise."""
    _, q = noisy_walk(rng, 50)
    w = 5
    out = rotkit.smooth(q, w, "quat")
    h = w // 2
    for k in range(50):
        win = q[max(0, k - h): k + h + 1]
        s = np.where(win @ q[k] < 0, -1.0, 1.0)[:, None]
        m = (s * win).sum(0)
        m /= np.linalg.norm(m)
        assert rotkit.distance(out[k], m) < 1e-14
    assert (out[:, 3] >= 0).all()  # documented: canonical sign


def test_smooth_svd_vs_scipy_mean(rng):
    """SVD smoothing of a window = the chordal L2 mean = scipy Rotation.mean()."""
    _, q = noisy_walk(rng, 30)
    out = rotkit.smooth(q, 7, "svd")
    k = 15
    ref = Rotation.from_quat(q[k - 3: k + 4]).mean().as_quat()
    assert rotkit.distance(out[k], ref) < 1e-12


def test_mean_vs_scipy_and_karcher_optimality(rng):
    _, q = noisy_walk(rng, 100)
    w = rng.random(100)
    assert rotkit.distance(rotkit.mean(q, "svd", w), Rotation.from_quat(q).mean(w).as_quat()) < 1e-12
    m, iters, step = rotkit.mean(q, return_info=True)
    # The stopping rule (rot_mean_options.tolerance): the distance still to
    # go, predicted from the last two steps, is <= 1e-14 rad; so the last
    # step itself is small but may exceed the tolerance. What the Karcher
    # mean is: the point where the mean of the logs (the Riemannian
    # gradient) vanishes, computed here with scipy.
    assert iters >= 1 and step <= 1e-10
    grad = (Rotation.from_quat(m).inv() * Rotation.from_quat(q)).as_rotvec().mean(axis=0)
    assert np.linalg.norm(grad) <= 1e-13
    cost = lambda r: np.sum(rotkit.distance(q, r) ** 2)
    for d in rotkit.from_rotvec(rng.normal(0, 1e-4, (10, 3))):
        assert cost(m) <= cost(rotkit.quat_mul(m, d))
    assert m[3] >= 0
    with pytest.raises(rotkit.DegenerateError) as e:
        rotkit.mean([[0, 0, 0, 1.0], [1.0, 0, 0, 0]])
    assert e.value.status == _lib.EDEGENERATE and isinstance(e.value, ValueError)


def test_streaming_equals_batch(rng):
    _, q = noisy_walk(rng, 100)
    ref = rotkit.smooth(q, 9, "karcher", "binomial")
    s = rotkit.Smoother(9, "karcher", "binomial")
    got = np.vstack([s.push(q), s.flush()])
    assert np.array_equal(got, ref)
    single = [s.push(x) for x in q]
    assert single[3] is None and single[4] is not None


def test_timed_and_exp_and_stabilize(rng):
    _, q = noisy_walk(rng, 200)
    t = np.cumsum(rng.uniform(0.009, 0.011, 200))
    a = rotkit.smooth_timed(t, q, 0.05)
    s = rotkit.TimedSmoother(0.05)
    t1, q1 = s.push(t, q)
    t2, q2 = s.flush()
    assert np.array_equal(np.vstack([q1, q2]), a) and np.array_equal(np.concatenate([t1, t2]), t)
    # box kernel over time, QUAT: the mean of the samples within H (independent)
    b = rotkit.smooth_timed(t, q, 0.025, kernel="box")
    k = 100
    win = q[np.abs(t - t[k]) <= 0.025]
    sg = np.where(win @ q[k] < 0, -1.0, 1.0)[:, None]
    m = (sg * win).sum(0)
    assert rotkit.distance(b[k], m / np.linalg.norm(m)) < 1e-14
    # exponential: causal filter against an independent recurrence
    c = rotkit.smooth_exp(t, q, 0.1, "causal")
    f = q[0]
    for k in range(1, 200):
        f = rotkit.slerp(f, q[k], 1 - np.exp(-(t[k] - t[k - 1]) / 0.1))
    assert rotkit.distance(c[-1], f) < 1e-12
    e = rotkit.ExpSmoother(0.1)
    assert rotkit.distance(e.push(t, q)[-1], c[-1]) < 1e-15
    out, corr, info = rotkit.stabilize(t, q, a, np.radians(0.2), 0.05)
    assert info["max_correction"] <= np.radians(0.2)
    assert np.all(rotkit.distance(out, q) <= np.radians(0.2) + 1e-15)
    assert np.allclose(rotkit.distance(rotkit.quat_mul(q, corr), out), 0, atol=1e-12)


def test_pose_smoothing_and_mean(rng):
    _, q = noisy_walk(rng, 60)
    p = np.cumsum(rng.normal(size=(60, 3)), axis=0)
    qs, ps = rotkit.pose_smooth(q, p, 5, "quat")
    assert np.allclose(qs, rotkit.smooth(q, 5, "quat"), atol=0)
    assert np.allclose(ps[10], p[8:13].mean(0), atol=1e-12)
    qm, pm = rotkit.pose_mean(q, p, "quat")
    assert np.allclose(pm, p.mean(0), atol=1e-12)
    assert np.allclose(qm, rotkit.mean(q, "quat"), atol=0)
    ps_ = rotkit.PoseSmoother(5)
    a = ps_.push(q, p)
    b = ps_.flush()
    assert np.array_equal(np.vstack([a[0], b[0]]), qs) and np.array_equal(np.vstack([a[1], b[1]]), ps)
    t = np.arange(60) * 0.01
    assert rotkit.pose_smooth_timed(t, q, p, 0.03)[0].shape == (60, 4)
    assert rotkit.pose_smooth_exp(t, q, p, 0.05)[1].shape == (60, 3)
