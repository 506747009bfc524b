"""SE(3) adjoint and Jacobians against scipy.linalg.expm (finite
differences), alignment against scipy's Rotation.align_vectors side by side
and a closed-form similarity recovery."""
import numpy as np
import pytest
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

import rotkit
from rotkit import _lib
from conftest import random_quats


def hat(xi):
    rho, phi = xi[:3], xi[3:]
    M = np.zeros((4, 4))
    M[:3, :3] = [[0, -phi[2], phi[1]], [phi[2], 0, -phi[0]], [-phi[1], phi[0], 0]]
    M[:3, 3] = rho
    return M


def vee(M):
    return np.array([M[0, 3], M[1, 3], M[2, 3], M[2, 1], M[0, 2], M[1, 0]])


def T_of(q, p):
    M = np.eye(4)
    M[:3, :3] = Rotation.from_quat(q).as_matrix()
    M[:3, 3] = p
    return M


TWISTS = [np.array([0.3, -1.0, 2.0, 0.5, -0.2, 0.9]), np.array([1.0, 2.0, 3.0, 0, 0, 0]),
          np.array([0.1, 0.2, -0.3, 1e-9, 0, 2e-9]), np.array([-2.0, 0.5, 1.0, 0, 3.1, 0.01])]


def test_adjoint_conjugation(rng):
    q = random_quats(rng, 5)
    p = rng.normal(size=(5, 3))
    A = rotkit.se3_adjoint(q, p)
    assert A.shape == (5, 6, 6)
    xi = rng.normal(size=6)
    for k in range(5):
        T = T_of(q[k], p[k])
        # (Adj(T) xi)^ = T xi^ T^-1
        assert np.abs(hat(A[k] @ xi) - T @ hat(xi) @ np.linalg.inv(T)).max() < 1e-13
    assert np.array_equal(rotkit.se3_adjoint(q[0], p[0]), A[0])
    assert np.isnan(rotkit.se3_adjoint([0, 0, 0, 0.0], [0, 0, 0.0])).all()


@pytest.mark.parametrize("xi", TWISTS)
def test_jacobians_vs_finite_differences(xi):
    Jl, Jr = rotkit.se3_jacobian_left(xi), rotkit.se3_jacobian_right(xi)
    E0 = expm(hat(xi))
    E0i = np.linalg.inv(E0)
    h = 1e-6
    for k in range(6):
        d = np.zeros(6)
        d[k] = h
        Ep, Em = expm(hat(xi + d)), expm(hat(xi - d))
        # exp(xi + d) exp(xi)^-1 = exp(J_l d): d/dh of the left increment
        left = vee((Ep - Em) @ E0i) / (2 * h)
        right = vee(E0i @ (Ep - Em)) / (2 * h)
        assert np.abs(left - Jl[:, k]).max() < 1e-8 * (1 + np.abs(xi).max())
        assert np.abs(right - Jr[:, k]).max() < 1e-8 * (1 + np.abs(xi).max())
    assert np.abs(rotkit.se3_jacobian_left_inverse(xi) @ Jl - np.eye(6)).max() < 1e-12
    assert np.abs(rotkit.se3_jacobian_right_inverse(xi) @ Jr - np.eye(6)).max() < 1e-12
    # J_l = Adj(exp(xi)) J_r
    q = Rotation.from_matrix(E0[:3, :3]).as_quat()
    assert np.abs(rotkit.se3_adjoint(q, E0[:3, 3]) @ Jr - Jl).max() < 1e-12


def test_jacobians_vectorised_and_bad():
    X = np.stack(TWISTS)
    J = rotkit.se3_jacobian_left(X)
    assert J.shape == (4, 6, 6)
    for k in range(4):
        assert np.array_equal(J[k], rotkit.se3_jacobian_left(TWISTS[k]))
    assert np.isnan(rotkit.se3_jacobian_right([np.nan, 0, 0, 0, 0, 0])).all()
    with pytest.raises(rotkit.RotkitValueError):
        rotkit.se3_jacobian_left(np.zeros((3, 5)))


def same_rotation(q, r):
    return min(np.abs(q - r).max(), np.abs(q + r).max())


def test_align_vectors_vs_scipy(rng):
    for trial in range(5):
        n = 6 + trial
        b = rng.normal(size=(n, 3))
        R = Rotation.from_quat(random_quats(rng, 1)[0])
        a = R.apply(b) + rng.normal(0, 0.05, (n, 3))
        w = rng.uniform(0.2, 2, n)
        q, rssd, S = rotkit.align_vectors(a, b, w, return_sensitivity=True)
        Rs, rssd_s, S_s = Rotation.align_vectors(a, b, w, return_sensitivity=True)
        assert same_rotation(q, Rs.as_quat()) < 1e-12
        assert q[3] >= 0
        assert abs(rssd - rssd_s) < 1e-9 * (1 + rssd_s)
        assert np.abs(S - S_s).max() < 1e-10 * np.abs(S_s).max()
        # rssd is the root SUM of weighted squared distances
        res = a - Rotation.from_quat(q).apply(b)
        assert abs(rssd - np.sqrt((w * (res ** 2).sum(1)).sum())) < 1e-12 * (1 + rssd)
    q2, _ = rotkit.align_vectors(a.tolist(), b.astype(np.float32))   # array-likes accepted
    assert same_rotation(q2, Rotation.align_vectors(a, b.astype(np.float32).astype(float))[0].as_quat()) < 1e-7


def test_align_vectors_rank_one_and_errors():
    q, rssd, S = rotkit.align_vectors([[0, 0, 2.0]], [[1.0, 0, 0]], return_sensitivity=True)
    # the shortest rotation x -> z: 90 deg about -y... i.e. about (x cross z) = -y
    assert np.abs(q - [0, -np.sqrt(0.5), 0, np.sqrt(0.5)]).max() < 1e-15
    assert np.isinf(S).all()
    a = np.eye(3)
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.align_vectors(a, a, [1, -1, 1])
    assert e.value.status == _lib.EDOM and e.value.index == 1
    b = a.copy()
    b[2, 0] = np.nan
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.align_vectors(a, b)
    assert e.value.index == 2
    with pytest.raises(rotkit.DegenerateError):
        rotkit.align_vectors(np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(rotkit.DegenerateError):   # a mirror image of itself
        rotkit.align_vectors(np.diag([-1.0, 1, 1]), np.eye(3))
    with pytest.raises(rotkit.RotkitValueError):
        rotkit.align_vectors(a, a[:2])


def test_umeyama_recovers_similarity(rng):
    x = rng.normal(size=(40, 3))
    qt = random_quats(rng, 1)[0]
    t = np.array([1.0, -2.0, 0.5])
    c = 2.5
    y = c * Rotation.from_quat(qt).apply(x) + t
    q, tt, cc, rmsd = rotkit.umeyama(x, y, with_scale=True)
    assert same_rotation(q, qt) < 1e-13 and q[3] >= 0
    assert np.abs(tt - t).max() < 1e-13 * 10 and abs(cc - c) < 1e-13 * 10 and rmsd < 1e-12
    q1, t1, c1, r1 = rotkit.umeyama(x, Rotation.from_quat(qt).apply(x) + t)
    assert c1 == 1.0 and same_rotation(q1, qt) < 1e-13 and np.abs(t1 - t).max() < 1e-12
    # noisy: rmsd is the weighted RMS of the residuals
    yn = y + rng.normal(0, 0.01, y.shape)
    w = rng.uniform(0.5, 1.5, 40)
    q2, t2, c2, r2 = rotkit.umeyama(x, yn, w, with_scale=True)
    res = yn - (c2 * Rotation.from_quat(q2).apply(x) + t2)
    assert abs(r2 - np.sqrt((w * (res ** 2).sum(1)).sum() / w.sum())) < 1e-12
    with pytest.raises(rotkit.DegenerateError):   # collinear points
        line = np.outer(np.arange(5.0), [1, 2, 3])
        rotkit.umeyama(line, line + 1)
    xb = x.copy()
    xb[7, 2] = np.inf
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.umeyama(xb, y)
    assert e.value.status == _lib.EDOM and e.value.index == 7
