"""Smoothing, streaming smoothers, means and stabilisation (rotations and poses).

Signs: every smoother and mean returns the canonical sign (w >= 0; where
w == 0 the first non-zero of x, y, z positive), as the C library does --
so a smoothed path may jump from q to -q where w crosses 0; use
rotkit.make_continuous() for a continuous sign. stabilize() returns out
with the sign of the smoothed input and the corrections canonical.

Errors: a window that fails (ROT_EDEGENERATE, ROT_ENOCONV, a zero-weight
window) raises with .index = that output sample, as the library reports
it; a NaN/Inf/zero input sample, which the library refuses before any
window without saying where (it leaves its info struct untouched), is
located here: .index = the first such sample. The info struct is set to a
sentinel before each call and only read when the library wrote it.
"""
import ctypes
from typing import Optional, Tuple, Union

import numpy as np

from . import _lib
from ._arrays import bad_rotation_index, first_nonfinite, out_array, poses, quats, times, vecs
from ._lib import (EDOM, EINVAL, SIZE_MAX, RotkitValueError, addr, check, choice, count, fn,
                   real)

__all__ = ["kernel", "smooth", "Smoother", "smooth_timed", "TimedSmoother", "smooth_exp",
           "ExpSmoother", "stabilize", "mean", "pose_smooth", "PoseSmoother",
           "pose_smooth_timed", "pose_smooth_exp", "pose_mean", "SMOOTH_METHODS",
           "MEAN_METHODS", "KERNELS", "TIME_KERNELS"]

MEAN_METHODS = {"karcher": 0, "quat": 1, "svd": 2, "median": 3}
SMOOTH_METHODS = {"karcher": 0, "quat": 1, "svd": 2}
KERNELS = ("box", "binomial", "gaussian")
TIME_KERNELS = {"triweight": 0, "gaussian": 1, "box": 2}
EXP_MODES = {"zero-phase": 0, "causal": 1}


def kernel(width, name: str = "box", sigma: Optional[float] = None) -> np.ndarray:
    """Kernel weights (width,) summing to 1, width odd >= 1: "box",
    "binomial", or "gaussian" with sigma in samples (None: width / 6; any
    other value, 0 included, is passed as given: sigma <= 0 or non-finite
    raises). sigma with another kernel raises (it would be ignored)."""
    w = count(width, "width", 1)
    if w % 2 == 0:
        raise RotkitValueError("width must be odd (a centred window), got %d" % w,
                               status=EINVAL, func="kernel")
    if not isinstance(name, str) or name.lower() not in KERNELS:
        raise _lib.UnknownNameError("kernel", name, KERNELS)
    name = name.lower()
    if sigma is not None and name != "gaussian":
        raise RotkitValueError("sigma applies to the gaussian kernel only (kernel=%r)" % name,
                               status=EINVAL, func="kernel")
    out = np.empty(w)
    if name == "gaussian":
        s = w / 6.0 if sigma is None else real(sigma, "sigma")
        st = fn("rot_smooth_kernel_gaussian")(w, s, out.ctypes.data)
        check("rot_smooth_kernel_gaussian", st,
              detail="sigma must be finite and > 0, got %r" % s if st == EDOM else "")
    else:
        check("rot_smooth_kernel_" + name, fn("rot_smooth_kernel_" + name)(w, out.ctypes.data))
    return out


def _weights(width, kern, sigma) -> Tuple[np.ndarray, int]:
    w = count(width, "width", 1)
    if w % 2 == 0:
        raise RotkitValueError("width must be odd (a centred window), got %d" % w,
                               status=EINVAL, func="smooth")
    if kern is None or isinstance(kern, str):
        return kernel(w, kern or "box", sigma), w
    if sigma is not None:
        raise RotkitValueError("sigma applies to the named gaussian kernel only",
                               status=EINVAL, func="smooth")
    k, _ = times(kern, "kernel", w)
    return k, w


def _smooth_opts(tolerance, max_iterations):
    o = _lib.options(_lib.SmoothOptions, "rot_smooth_options_init", _lib.SMOOTH_OPTIONS_VERSION)
    if tolerance is not None:
        o.tolerance = real(tolerance, "tolerance")
    if max_iterations is not None:
        o.max_iterations = count(max_iterations, "max_iterations")
    return o


def _info():
    info = _lib.SmoothInfo()
    info.index = SIZE_MAX  # sentinel: the library leaves info untouched on input errors
    return info


def _window_index(st, info, q):
    """The failing sample: the library's info.index when it wrote one,
    else the first bad input sample (NaN, Inf, zero), else None."""
    if info.index != SIZE_MAX:
        return int(info.index)
    if st == EDOM and q is not None:
        return bad_rotation_index(q)
    return None


def smooth(q, width, method: str = "quat", kernel: Union[str, np.ndarray, None] = "box",
           sigma: Optional[float] = None, *, tolerance: Optional[float] = None,
           max_iterations: Optional[int] = None, out: Optional[np.ndarray] = None,
           return_info: bool = False):
    """Sliding-window smoothing of q (n, 4): out[k] is the `method`
    ("quat", "svd", "karcher") weighted mean of q[k - width//2 .. k +
    width//2] with the kernel weights ("box", "binomial", "gaussian" with
    sigma, or a (width,) array), windows truncated and renormalised at the
    ends (rot_smooth_ex). width: an odd integer (5 or 5.0). Returns (n, 4)
    with the canonical sign, or (out, max_iterations) with return_info."""
    m = choice("smoothing method", method, SMOOTH_METHODS)
    Q, _ = quats(q, "q")
    w, width = _weights(width, kernel, sigma)
    o = _smooth_opts(tolerance, max_iterations)
    res = out_array(out, Q.shape)
    if np.shares_memory(res, Q):
        raise RotkitValueError("out must not overlap q", status=EINVAL, func="smooth")
    info = _info()
    st = fn("rot_smooth_ex")(m, Q.ctypes.data, Q.shape[0], w.ctypes.data, width, addr(o),
                             res.ctypes.data, addr(info))
    check("rot_smooth_ex", st, _window_index(st, info, Q))
    return (res, int(info.max_iterations)) if return_info else res


class _Stream:
    def close(self) -> None:
        if getattr(self, "_h", None):
            self._free(self._h)
            self._h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass


class Smoother(_Stream):
    """Streaming smoother: push samples, get each output width//2 samples
    later, flush at the end. Outputs are bit for bit smooth()'s on the
    whole sequence. A failing window raises with .index = that output
    sample (the sample is taken; the next push continues); a bad sample
    raises with .index = its position in the stream (not taken)."""

    _free = staticmethod(lambda h: fn("rot_smoother_free")(h))

    def __init__(self, width, method: str = "quat", kernel="box", sigma=None, *,
                 tolerance=None, max_iterations=None):
        m = choice("smoothing method", method, SMOOTH_METHODS)
        w, self.width = _weights(width, kernel, sigma)
        o = _smooth_opts(tolerance, max_iterations)
        h = ctypes.c_void_p()
        check("rot_smoother_create", fn("rot_smoother_create")(m, w.ctypes.data, self.width,
                                                                addr(o), addr(h)))
        self._h = h.value
        self.pushed = 0

    def push(self, q) -> Optional[np.ndarray]:
        """Push one quaternion (4,); returns the (4,) output that became
        ready, or None. (k, 4) pushes k samples and returns the (j, 4)
        outputs that became ready."""
        Q, single = quats(q, "q")
        outs = np.empty((Q.shape[0], 4))
        got = 0
        n = ctypes.c_size_t(0)
        f = fn("rot_smoother_push")
        for r in range(Q.shape[0]):
            info = _info()
            st = f(self._h, Q[r].ctypes.data, outs[got].ctypes.data, addr(n), addr(info))
            if st != 0:
                idx = int(info.index) if info.index != SIZE_MAX else (
                    self.pushed if st == EDOM else None)
                check("rot_smoother_push", st, idx)
            self.pushed += 1
            got += n.value
        if single:
            return outs[0] if got else None
        return outs[:got]

    def flush(self) -> np.ndarray:
        """The remaining outputs (k, 4); the smoother is reset."""
        out = np.empty((self.width // 2 + 1, 4))
        n = ctypes.c_size_t(0)
        info = _info()
        st = fn("rot_smoother_flush")(self._h, out.ctypes.data, addr(n), addr(info))
        self.pushed = 0
        check("rot_smoother_flush", st, int(info.index) if info.index != SIZE_MAX else None)
        return out[: n.value]

    def reset(self) -> None:
        fn("rot_smoother_reset")(self._h)
        self.pushed = 0


def _timed_opts(kernel, sigma, max_gap, tolerance, max_iterations):
    o = _lib.options(_lib.TimedOptions, "rot_timed_options_init", _lib.TIMED_OPTIONS_VERSION)
    o.kernel = choice("time kernel", kernel, TIME_KERNELS)
    if sigma is not None:
        if o.kernel != TIME_KERNELS["gaussian"]:
            raise RotkitValueError("sigma applies to the gaussian kernel only (kernel=%r)"
                                   % kernel, status=EINVAL, func="smooth_timed")
        s = real(sigma, "sigma")
        if not s > 0:
            # the library reads 0 as "H/3": a user's explicit 0 is refused
            # rather than silently replaced
            raise RotkitValueError("sigma must be > 0 (None: half_width / 3), got %r" % s,
                                   status=EDOM, func="smooth_timed")
        o.sigma = s
    if max_gap is not None:
        o.max_gap = real(max_gap, "max_gap")
    if tolerance is not None:
        o.tolerance = real(tolerance, "tolerance")
    if max_iterations is not None:
        o.max_iterations = count(max_iterations, "max_iterations")
    return o


def _timed_fail(func, st, info, T, Q):
    if info.index != SIZE_MAX:
        check(func, st, int(info.index))
    idx = None
    if st == EDOM:
        idx = first_nonfinite(T)
        if idx is None and T.shape[0] > 1:
            back = np.flatnonzero(np.diff(T) < 0)
            idx = int(back[0]) + 1 if back.size else None
        if idx is None:
            idx = bad_rotation_index(Q)
    check(func, st, idx)


def smooth_timed(t, q, half_width: float, method: str = "quat", kernel: str = "triweight",
                 sigma: Optional[float] = None, *, max_gap: Optional[float] = None,
                 tolerance=None, max_iterations=None):
    """Time-window smoothing (rot_smooth_timed): out[k] is the `method`
    mean of the samples within half_width of t[k] (same time unit),
    weighted by the time kernel ("triweight", "gaussian" with sigma in time
    units (None: half_width/3), "box"); windows never cross a step longer
    than max_gap (None: no limit). t non-decreasing. Canonical sign."""
    m = choice("smoothing method", method, SMOOTH_METHODS)
    Q, _ = quats(q, "q")
    T, _ = times(t, "t", Q.shape[0])
    o = _timed_opts(kernel, sigma, max_gap, tolerance, max_iterations)
    out = np.empty_like(Q)
    info = _info()
    st = fn("rot_smooth_timed")(m, T.ctypes.data, Q.ctypes.data, Q.shape[0],
                                real(half_width, "half_width"), addr(o), out.ctypes.data,
                                addr(info))
    if st != 0:
        _timed_fail("rot_smooth_timed", st, info, T, Q)
    return out


class TimedSmoother(_Stream):
    """Streaming counterpart of smooth_timed: push(t, q) returns (t_out
    (k,), q_out (k, 4)) of the outputs that became due; flush() the rest.
    capacity: the most samples a window may hold (ring size)."""

    _free = staticmethod(lambda h: fn("rot_timed_smoother_free")(h))

    def __init__(self, half_width: float, method: str = "quat", kernel: str = "triweight",
                 sigma=None, *, capacity: int = 1024, max_gap=None, tolerance=None,
                 max_iterations=None):
        m = choice("smoothing method", method, SMOOTH_METHODS)
        o = _timed_opts(kernel, sigma, max_gap, tolerance, max_iterations)
        self.capacity = count(capacity, "capacity", 1)
        h = ctypes.c_void_p()
        check("rot_timed_smoother_create",
              fn("rot_timed_smoother_create")(m, real(half_width, "half_width"), self.capacity,
                                              addr(o), addr(h)))
        self._h = h.value
        self.pushed = 0

    def push(self, t, q):
        T, _ = times(t, "t")
        Q, _ = quats(q, "q")
        if T.shape[0] != Q.shape[0]:
            raise RotkitValueError("t and q must have the same length", status=EINVAL)
        to, qo = [], []
        tb, qb = np.empty(self.capacity), np.empty((self.capacity, 4))
        n = ctypes.c_size_t(0)
        f = fn("rot_timed_smoother_push")
        for r in range(Q.shape[0]):
            info = _info()
            n.value = 0
            st = f(self._h, float(T[r]), Q[r].ctypes.data, tb.ctypes.data, qb.ctypes.data,
                   addr(n), addr(info))
            to.append(tb[: n.value].copy())
            qo.append(qb[: n.value].copy())
            if st != 0:
                idx = int(info.index) if info.index != SIZE_MAX else (
                    self.pushed if st == EDOM else None)
                check("rot_timed_smoother_push", st, idx)
            self.pushed += 1
        return np.concatenate(to), np.concatenate(qo).reshape(-1, 4)

    def flush(self):
        tb, qb = np.empty(self.capacity), np.empty((self.capacity, 4))
        n = ctypes.c_size_t(0)
        info = _info()
        st = fn("rot_timed_smoother_flush")(self._h, tb.ctypes.data, qb.ctypes.data, addr(n),
                                            addr(info))
        self.pushed = 0
        check("rot_timed_smoother_flush", st, int(info.index) if info.index != SIZE_MAX else None)
        return tb[: n.value].copy(), qb[: n.value].copy()


def _exp_opts(mode, max_gap):
    o = _lib.options(_lib.ExpOptions, "rot_exp_options_init", _lib.EXP_OPTIONS_VERSION)
    o.mode = choice("exponential smoothing mode", mode, EXP_MODES)
    if max_gap is not None:
        o.max_gap = real(max_gap, "max_gap")
    return o


def smooth_exp(t, q, tau: float, mode: str = "zero-phase", *, max_gap=None) -> np.ndarray:
    """First-order low-pass on SO(3) (rot_smooth_exp): f[k] =
    slerp(f[k-1], q[k], 1 - exp(-(t[k] - t[k-1]) / tau)); mode "causal"
    (forward) or "zero-phase" (forward then backward, the default).
    Canonical sign."""
    Q, _ = quats(q, "q")
    T, _ = times(t, "t", Q.shape[0])
    o = _exp_opts(mode, max_gap)
    out = np.empty_like(Q)
    st = fn("rot_smooth_exp")(T.ctypes.data, Q.ctypes.data, Q.shape[0], real(tau, "tau"),
                              addr(o), out.ctypes.data)
    if st != 0:
        _timed_fail("rot_smooth_exp", st, _info(), T, Q)
    return out


class ExpSmoother(_Stream):
    """The causal exponential filter one sample at a time: push(t, q)
    returns the filtered (4,) (or (k, 4) for k samples) at once."""

    _free = staticmethod(lambda h: fn("rot_exp_smoother_free")(h))

    def __init__(self, tau: float, *, max_gap=None):
        o = _exp_opts("causal", max_gap)
        h = ctypes.c_void_p()
        check("rot_exp_smoother_create",
              fn("rot_exp_smoother_create")(real(tau, "tau"), addr(o), addr(h)))
        self._h = h.value
        self.pushed = 0

    def push(self, t, q):
        T, _ = times(t, "t")
        Q, single = quats(q, "q")
        out = np.empty_like(Q)
        f = fn("rot_exp_smoother_push")
        for r in range(Q.shape[0]):
            st = f(self._h, float(T[r]), Q[r].ctypes.data, out[r].ctypes.data)
            check("rot_exp_smoother_push", st, self.pushed if st != 0 else None)
            self.pushed += 1
        return out[0] if single else out

    def reset(self) -> None:
        fn("rot_exp_smoother_reset")(self._h)
        self.pushed = 0


def stabilize(t, raw, smooth_, theta_max: float, transition: float = 0.0):
    """Bound the correction of a smoothed path (rot_stabilize_bound):
    returns (out (n, 4), correction (n, 4), info dict with max_correction
    (rad), index, n_limited). out has the sign of smooth_, correction the
    canonical sign; out[k] = raw[k] correction[k]."""
    R, _ = quats(raw, "raw")
    S, _ = quats(smooth_, "smooth")
    T, _ = times(t, "t", R.shape[0])
    if S.shape != R.shape:
        raise RotkitValueError("raw and smooth must have the same shape", status=EINVAL)
    out, corr = np.empty_like(R), np.empty_like(R)
    info = _lib.StabilizeInfo()
    st = fn("rot_stabilize_bound")(T.ctypes.data, R.ctypes.data, S.ctypes.data, R.shape[0],
                                   real(theta_max, "theta_max"), real(transition, "transition"),
                                   out.ctypes.data, corr.ctypes.data, addr(info))
    if st != 0:
        idx = None
        if st == EDOM:
            idx = first_nonfinite(T)
            for arr in (R, S):
                if idx is None:
                    idx = bad_rotation_index(arr)
            if idx is None and T.shape[0] > 1:
                back = np.flatnonzero(np.diff(T) < 0)
                idx = int(back[0]) + 1 if back.size else None
        check("rot_stabilize_bound", st, idx)
    return out, corr, {"max_correction": info.max_correction, "index": int(info.index),
                       "n_limited": int(info.n_limited)}


def _mean_opts(tolerance, max_iterations, initial):
    o = _lib.options(_lib.MeanOptions, "rot_mean_options_init", _lib.MEAN_OPTIONS_VERSION)
    if tolerance is not None:
        o.tolerance = real(tolerance, "tolerance")
    if max_iterations is not None:
        o.max_iterations = count(max_iterations, "max_iterations")
    keep = None
    if initial is not None:
        keep, single = quats(initial, "initial")
        if not single:
            raise RotkitValueError("initial must be one quaternion (4,)", status=EINVAL)
        o.initial = keep.ctypes.data
    return o, keep


def mean(q, method: str = "karcher", weights=None, *, tolerance=None, max_iterations=None,
         initial=None, return_info: bool = False):
    """The weighted mean rotation (4,) of q (n, 4) (rot_mean_ex):
    "karcher" (geodesic L2), "quat" (sign-aligned average), "svd"
    (chordal L2), "median" (geodesic L1). weights None (equal) or (n,).
    Canonical sign. With return_info: (mean, iterations, final_step)."""
    m = choice("mean method", method, MEAN_METHODS)
    Q, _ = quats(q, "q")
    W = None if weights is None else times(weights, "weights", Q.shape[0])[0]
    o, _keep = _mean_opts(tolerance, max_iterations, initial)
    res = np.empty(4)
    info = _lib.MeanInfo()
    info.iterations = -1  # sentinel
    st = fn("rot_mean_ex")(m, Q.ctypes.data, addr(W), Q.shape[0], addr(o), res.ctypes.data,
                           addr(info))
    if st != 0:
        check("rot_mean_ex", st, bad_rotation_index(Q) if st == EDOM else None)
    if return_info:
        return res, int(info.iterations), float(info.final_step)
    return res


def _bp(body_point):
    return vecs(body_point, "body_point")[0]


def _split(P):
    return np.ascontiguousarray(P[..., :4]), np.ascontiguousarray(P[..., 4:])


def pose_smooth(q, p, width, method: str = "quat", kernel="box", sigma=None, *,
                body_point=(0.0, 0.0, 0.0), tolerance=None, max_iterations=None):
    """Sliding-window smoothing of poses (rot_pose_smooth): rotations as
    smooth(), the positions of the body point by the same weights.
    Returns (q (n, 4) canonical sign, p (n, 3))."""
    m = choice("smoothing method", method, SMOOTH_METHODS)
    K = poses(q, p)
    w, width = _weights(width, kernel, sigma)
    o = _smooth_opts(tolerance, max_iterations)
    out = np.empty_like(K)
    info = _info()
    st = fn("rot_pose_smooth")(m, K.ctypes.data, K.shape[0], w.ctypes.data, width,
                               _bp(body_point).ctypes.data, addr(o), out.ctypes.data, addr(info))
    if st != 0:
        idx = _window_index(st, info, K[:, :4])
        if idx is None and st == EDOM:
            bad = np.flatnonzero(~np.isfinite(K[:, 4:]).all(axis=1))
            idx = int(bad[0]) if bad.size else None
        check("rot_pose_smooth", st, idx)
    return _split(out)


class PoseSmoother(_Stream):
    """Streaming pose smoother: push(q, p) -> (q_out, p_out) of the
    outputs that became ready; flush() the rest."""

    _free = staticmethod(lambda h: fn("rot_pose_smoother_free")(h))

    def __init__(self, width, method: str = "quat", kernel="box", sigma=None, *,
                 body_point=(0.0, 0.0, 0.0), tolerance=None, max_iterations=None):
        m = choice("smoothing method", method, SMOOTH_METHODS)
        w, self.width = _weights(width, kernel, sigma)
        o = _smooth_opts(tolerance, max_iterations)
        h = ctypes.c_void_p()
        check("rot_pose_smoother_create",
              fn("rot_pose_smoother_create")(m, w.ctypes.data, self.width, addr(o),
                                             _bp(body_point).ctypes.data, addr(h)))
        self._h = h.value
        self.pushed = 0

    def push(self, q, p):
        K = poses(q, p)
        outs = np.empty_like(K)
        got = 0
        n = ctypes.c_size_t(0)
        f = fn("rot_pose_smoother_push")
        for r in range(K.shape[0]):
            info = _info()
            st = f(self._h, K[r].ctypes.data, outs[got].ctypes.data, addr(n), addr(info))
            if st != 0:
                idx = int(info.index) if info.index != SIZE_MAX else (
                    self.pushed if st == EDOM else None)
                check("rot_pose_smoother_push", st, idx)
            self.pushed += 1
            got += n.value
        return _split(outs[:got])

    def flush(self):
        out = np.empty((self.width // 2 + 1, 7))
        n = ctypes.c_size_t(0)
        info = _info()
        st = fn("rot_pose_smoother_flush")(self._h, out.ctypes.data, addr(n), addr(info))
        self.pushed = 0
        check("rot_pose_smoother_flush", st, int(info.index) if info.index != SIZE_MAX else None)
        return _split(out[: n.value])


def pose_smooth_timed(t, q, p, half_width: float, method: str = "quat",
                      kernel: str = "triweight", sigma=None, *, body_point=(0.0, 0.0, 0.0),
                      max_gap=None, tolerance=None, max_iterations=None):
    """smooth_timed() for poses (rot_pose_smooth_timed): (q, p)."""
    m = choice("smoothing method", method, SMOOTH_METHODS)
    K = poses(q, p)
    T, _ = times(t, "t", K.shape[0])
    o = _timed_opts(kernel, sigma, max_gap, tolerance, max_iterations)
    out = np.empty_like(K)
    info = _info()
    st = fn("rot_pose_smooth_timed")(m, T.ctypes.data, K.ctypes.data, K.shape[0],
                                     real(half_width, "half_width"), _bp(body_point).ctypes.data,
                                     addr(o), out.ctypes.data, addr(info))
    if st != 0:
        _timed_fail("rot_pose_smooth_timed", st, info, T, K[:, :4])
    return _split(out)


def pose_smooth_exp(t, q, p, tau: float, mode: str = "zero-phase", *,
                    body_point=(0.0, 0.0, 0.0), max_gap=None):
    """smooth_exp() for poses (rot_pose_smooth_exp): (q, p)."""
    K = poses(q, p)
    T, _ = times(t, "t", K.shape[0])
    o = _exp_opts(mode, max_gap)
    out = np.empty_like(K)
    st = fn("rot_pose_smooth_exp")(T.ctypes.data, K.ctypes.data, K.shape[0], real(tau, "tau"),
                                   _bp(body_point).ctypes.data, addr(o), out.ctypes.data)
    if st != 0:
        _timed_fail("rot_pose_smooth_exp", st, _info(), T, K[:, :4])
    return _split(out)


def pose_mean(q, p, method: str = "karcher", weights=None, *, body_point=(0.0, 0.0, 0.0),
              tolerance=None, max_iterations=None, initial=None, return_info: bool = False):
    """The decoupled mean pose (rot_pose_mean): (q (4,) canonical sign,
    p (3,)); with return_info also iterations and final_step."""
    m = choice("mean method", method, MEAN_METHODS)
    K = poses(q, p)
    W = None if weights is None else times(weights, "weights", K.shape[0])[0]
    o, _keep = _mean_opts(tolerance, max_iterations, initial)
    res = np.empty(7)
    info = _lib.MeanInfo()
    st = fn("rot_pose_mean")(m, K.ctypes.data, addr(W), K.shape[0], _bp(body_point).ctypes.data,
                             addr(o), res.ctypes.data, addr(info))
    if st != 0:
        check("rot_pose_mean", st, bad_rotation_index(K[:, :4]) if st == EDOM else None)
    qo, po = _split(res)
    if return_info:
        return qo, po, int(info.iterations), float(info.final_step)
    return qo, po
