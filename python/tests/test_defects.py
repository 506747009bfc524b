"""The defects of the old examples/python/rotkit.py listed in issue 15."""
import numpy as np
import pytest

import rotkit
from rotkit import _lib
from conftest import walk


def test_gaussian_sigma_zero_is_refused_not_width_over_6():
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.kernel(5, "gaussian", sigma=0)
    assert e.value.status == _lib.EDOM
    q = walk(np.random.default_rng(0), 20)
    with pytest.raises(rotkit.RotkitValueError):
        rotkit.smooth(q, 5, kernel="gaussian", sigma=0)
    # None still means width / 6
    assert np.array_equal(rotkit.kernel(7, "gaussian"), rotkit.kernel(7, "gaussian", sigma=7 / 6))
    with pytest.raises(rotkit.RotkitValueError):
        rotkit.smooth_timed(np.arange(20.0), q, 2.0, kernel="gaussian", sigma=0.0)


def test_sigma_with_box_is_refused():
    q = walk(np.random.default_rng(0), 20)
    with pytest.raises(rotkit.RotkitValueError, match="gaussian"):
        rotkit.smooth(q, 5, kernel="box", sigma=1.0)
    with pytest.raises(rotkit.RotkitValueError):
        rotkit.kernel(5, "binomial", sigma=1.0)
    with pytest.raises(rotkit.RotkitValueError):
        rotkit.smooth_timed(np.arange(20.0), q, 2.0, kernel="box", sigma=1.0)


@pytest.mark.parametrize("method", ["quat", "svd", "karcher"])
def test_nan_at_sample_500_reports_500(method):
    q = walk(np.random.default_rng(1), 1000, 0.01)
    q[500, 1] = np.nan
    with pytest.raises(rotkit.RotkitValueError) as e:
        rotkit.smooth(q, 5, method)
    assert e.value.index == 500 and e.value.status == _lib.EDOM
    assert "500" in str(e.value)


def test_smoother_push_nan_reports_its_position_and_no_stale_info():
    q = walk(np.random.default_rng(1), 20, 0.01)
    s = rotkit.Smoother(5)
    s.push(q[:10])
    bad = q[10].copy()
    bad[0] = np.nan
    with pytest.raises(rotkit.RotkitValueError) as e:
        s.push(bad)
    assert e.value.index == 10
    # the sample was not taken: the stream goes on as without it
    rest = s.push(q[10:])
    ref = rotkit.smooth(q, 5)
    assert np.array_equal(np.vstack([rest, s.flush()]), ref[8:])


def test_window_error_index_is_the_library_one():
    # two rotations pi apart in one window: EDEGENERATE at the window
    q = np.tile([0, 0, 0, 1.0], (9, 1))
    q[6] = [1.0, 0, 0, 0]
    q[5] = [1.0, 0, 0, 0]
    w = np.array([0.0, 1.0, 1.0])
    with pytest.raises(rotkit.DegenerateError) as e:
        rotkit.smooth(q, 3, "quat", kernel=np.array([1.0, 0.0, 1.0]))
    assert e.value.index is not None and 3 <= e.value.index <= 7


def test_slerp_zero_d_array():
    a, b = np.array([0, 0, 0, 1.0]), np.array([0, 0, 1.0, 0])
    r = rotkit.slerp(a, b, np.array(0.5))
    assert r.shape == (4,) and np.allclose(r, [0, 0, np.sqrt(0.5), np.sqrt(0.5)])


def test_integral_float_width_and_bad_width_types():
    q = walk(np.random.default_rng(2), 30)
    assert np.array_equal(rotkit.smooth(q, 5.0), rotkit.smooth(q, 5))
    assert np.array_equal(rotkit.smooth(q, np.int64(5)), rotkit.smooth(q, 5))
    with pytest.raises(rotkit.RotkitTypeError) as e:
        rotkit.smooth(q, 5.5)
    assert isinstance(e.value, TypeError)


def test_unknown_method_lists_choices():
    q = walk(np.random.default_rng(2), 30)
    with pytest.raises(rotkit.UnknownNameError) as e:
        rotkit.smooth(q, 5, method="median")
    assert isinstance(e.value, ValueError) and not isinstance(e.value, KeyError)
    for c in ("quat", "svd", "karcher"):
        assert repr(c) in str(e.value)
    with pytest.raises(rotkit.UnknownNameError, match="median"):
        rotkit.mean(q, method="mode")
    with pytest.raises(rotkit.UnknownNameError, match="binomial"):
        rotkit.smooth(q, 5, kernel="hann")


def test_even_width_message():
    q = walk(np.random.default_rng(2), 30)
    with pytest.raises(rotkit.RotkitValueError, match="odd"):
        rotkit.smooth(q, 4)
    with pytest.raises(rotkit.RotkitValueError, match="odd"):
        rotkit.kernel(4)
    with pytest.raises(rotkit.RotkitValueError, match="odd"):
        rotkit.Smoother(6)


def test_outside_range_raises_by_default():
    c = rotkit.Curve("slerp", [0.0, 1.0], [[0, 0, 0, 1.0], [0, 0, 0.6, 0.8]])
    with pytest.raises(rotkit.OutOfRangeError) as e:
        c(1.5)
    assert e.value.index == 0
    assert np.allclose(rotkit.Curve("slerp", [0.0, 1.0], [[0, 0, 0, 1.0], [0, 0, 0.6, 0.8]],
                                    extrapolate="clamp")(1.5), [0, 0, 0.6, 0.8])


def test_documented_signs():
    rng = np.random.default_rng(3)
    q = walk(rng, 200, 0.1)   # wanders through w = 0
    q[::3] *= -1              # inputs of any sign
    sm = rotkit.smooth(q, 5)
    assert (sm[:, 3] >= 0).all()                                # smoothing: canonical
    assert (rotkit.mean(q[:5])[3] >= 0) and (rotkit.mean(-q[1:4])[3] >= 0)  # mean: canonical
    c = rotkit.Curve("spline", np.arange(200.0), q)
    e = c(np.linspace(0, 199, 2000))
    assert (np.einsum("ij,ij->i", e[1:], e[:-1]) > 0).all()     # curves: continuous
    a, b = np.array([0, 0, 0, 1.0]), np.array([0, 0, -0.1, -0.99])
    assert rotkit.slerp(a, b, 0.0) @ a > 0                      # slerp: from a


def test_errors_are_value_or_type_errors_with_status():
    with pytest.raises(ValueError) as e:
        rotkit.smooth(np.zeros((3, 3)), 3)
    assert isinstance(e.value, rotkit.RotkitError)
    with pytest.raises(TypeError):
        rotkit.smooth([["a", "b", "c", "d"]], 1)
