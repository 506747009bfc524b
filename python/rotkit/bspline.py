"""Cumulative cubic B-splines on SO(3) and fitting them to samples
(issue 13: rot_bspline_*, rot_bspline_fit).

These bind functions the C library declares in rotkit.h; a library built
before they were implemented raises MissingFunctionError on use
(rotkit.bspline.available() says whether they are there). Signs: the
returned quaternions are continuous in t.
"""
import ctypes
from typing import Optional

import numpy as np

from . import _lib
from ._arrays import first_nonfinite, quats, times
from ._lib import EINVAL, RotkitValueError, addr, check, choice, count, fn, real
from .interp import _Evaluator

__all__ = ["BSpline", "bspline_fit", "available", "LOSSES"]

LOSSES = {"squared": 0, "huber": 1, "cauchy": 2}
_EXTRAP = {"raise": 0, "clamp": 0, "extend": 1, "loop": 3}


def available() -> bool:
    """Whether the loaded library implements the B-spline functions."""
    return _lib.has("rot_bspline_eval_n") and _lib.has("rot_bspline_create_uniform")


class BSpline(_Evaluator):
    """A cumulative cubic B-spline on SO(3). BSpline(ctrl, t0=, dt=): uniform
    knots; BSpline.from_knots(knots, ctrl): a knot vector as
    rot_bspline_create's. eval(t, omega=, alpha=) as Curve.eval;
    jacobian(t) -> (first, jq, jomega, jalpha) with (3, 12) blocks (the
    derivatives with respect to the 4 control rotations first..first+3)."""

    _free = staticmethod(lambda h: fn("rot_bspline_free")(h))

    def __init__(self, ctrl, t0: float = 0.0, dt: float = 1.0, *, extrapolate: str = "raise"):
        C, _ = quats(ctrl, "ctrl")
        h = ctypes.c_void_p()
        st = fn("rot_bspline_create_uniform")(real(t0, "t0"), real(dt, "dt"), C.ctypes.data,
                                               C.shape[0], addr(h))
        self._setup(st, "rot_bspline_create_uniform", h, extrapolate)

    @classmethod
    def from_knots(cls, knots, ctrl, *, extrapolate: str = "raise") -> "BSpline":
        self = cls.__new__(cls)
        K, _ = times(knots, "knots")
        C, _ = quats(ctrl, "ctrl")
        h = ctypes.c_void_p()
        st = fn("rot_bspline_create")(K.ctypes.data, K.shape[0], C.ctypes.data, addr(h))
        self._setup(st, "rot_bspline_create", h, extrapolate)
        return self

    @classmethod
    def _wrap(cls, handle, extrapolate) -> "BSpline":
        self = cls.__new__(cls)
        self._setup(0, "", handle, extrapolate)
        return self

    def _setup(self, st, func, h, extrapolate):
        check(func, st)
        self._h = h.value if isinstance(h, ctypes.c_void_p) else h
        mode = choice("extrapolate mode", extrapolate, _EXTRAP)
        self.extrapolate = extrapolate.lower()
        check("rot_bspline_set_extrapolate", fn("rot_bspline_set_extrapolate")(self._h, mode))
        t0, t1 = ctypes.c_double(), ctypes.c_double()
        fn("rot_bspline_domain")(self._h, addr(t0), addr(t1))
        self.domain = (t0.value, t1.value)
        self.n_ctrl = int(fn("rot_bspline_control_count")(self._h))

    @property
    def control(self) -> np.ndarray:
        out = np.empty((self.n_ctrl, 4))
        check("rot_bspline_get_control", fn("rot_bspline_get_control")(self._h, out.ctypes.data))
        return out

    @property
    def knots(self) -> np.ndarray:
        out = np.empty(self.n_ctrl + 4)
        check("rot_bspline_get_knots", fn("rot_bspline_get_knots")(self._h, out.ctypes.data))
        return out

    def eval(self, t, omega: bool = False, alpha: bool = False):
        h = self._handle()
        T, scalar = times(t, "t")
        self._check_times(T)
        m = T.shape[0]
        q = np.empty((m, 4))
        w = np.empty((m, 3)) if omega else None
        a = np.empty((m, 3)) if alpha else None
        st = fn("rot_bspline_eval_n")(h, T.ctypes.data, m, q.ctypes.data, addr(w), addr(a))
        if st != 0:
            self._fail("rot_bspline_eval_n", st, T)
        res = [q] + ([w] if omega else []) + ([a] if alpha else [])
        if scalar:
            res = [r[0] for r in res]
        return res[0] if len(res) == 1 else tuple(res)

    __call__ = eval

    def jacobian(self, t: float):
        h = self._handle()
        T, _ = times(t, "t")
        self._check_times(T)
        first = ctypes.c_size_t()
        jq, jw, ja = (np.empty((3, 12)) for _ in range(3))
        check("rot_bspline_jacobian", fn("rot_bspline_jacobian")(
            h, float(T[0]), addr(first), jq.ctypes.data, jw.ctypes.data, ja.ctypes.data))
        return int(first.value), jq, jw, ja


def bspline_fit(times_, samples, dt: float, weights=None, *, lambda_: float = 0.0,
                knots=None, loss: str = "squared", loss_scale: Optional[float] = None,
                max_iterations: Optional[int] = None, tolerance: Optional[float] = None,
                extrapolate: str = "raise"):
    """Fit a B-spline to timestamped rotations (rot_bspline_fit): uniform
    knots of spacing dt (or the given knot vector), smoothness weight
    lambda_, robust loss "squared", "huber" or "cauchy" (scale in rad).
    Returns (BSpline, info dict: iterations, converged, cost, rms_residual,
    max_residual, n_samples, n_ctrl)."""
    T, _ = times(times_, "times")
    Q, _ = quats(samples, "samples")
    if T.shape[0] != Q.shape[0]:
        raise RotkitValueError("times and samples must have the same length", status=EINVAL)
    W = None if weights is None else times(weights, "weights", Q.shape[0])[0]
    o = _lib.options(_lib.BSplineFitOptions, "rot_bspline_fit_options_init",
                     _lib.BSPLINE_FIT_OPTIONS_VERSION)
    o.lambda_ = real(lambda_, "lambda_")
    K = None
    if knots is not None:
        K, _ = times(knots, "knots")
        o.knots, o.n_knots = K.ctypes.data, K.shape[0]
    o.loss = choice("robust loss", loss, LOSSES)
    if loss_scale is not None:
        o.loss_scale = real(loss_scale, "loss_scale")
    if max_iterations is not None:
        o.max_iterations = count(max_iterations, "max_iterations", 1)
    if tolerance is not None:
        o.tolerance = real(tolerance, "tolerance")
    mode = choice("extrapolate mode", extrapolate, _EXTRAP)
    o.extrapolate = mode
    h = ctypes.c_void_p()
    info = _lib.BSplineFitInfo()
    st = fn("rot_bspline_fit")(T.ctypes.data, Q.ctypes.data, addr(W), Q.shape[0],
                               real(dt, "dt"), addr(o), addr(h), addr(info))
    if st != 0:
        from ._arrays import bad_rotation_index
        idx = (first_nonfinite(T) if first_nonfinite(T) is not None
               else bad_rotation_index(Q)) if st == _lib.EDOM else None
        check("rot_bspline_fit", st, idx)
    spl = BSpline._wrap(h.value, extrapolate)
    return spl, {f: getattr(info, f) for f, _ in _lib.BSplineFitInfo._fields_}
