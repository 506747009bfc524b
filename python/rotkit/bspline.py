"""Cumulative cubic B-splines on SO(3) and SE(3), and fitting them to
samples (issue 13: rot_bspline_*, rot_bspline_fit, rot_pose_bspline_*).

Knots: a uniform spline of n_ctrl controls, start t0 and spacing dt has
the knots t0 + (k - 3) dt, k = 0 .. n_ctrl + 3, and the domain
[t0, t0 + (n_ctrl - 3) dt]; from_knots takes n_ctrl + 4 non-decreasing
knots (domain [knots[3], knots[n_ctrl]]).

Signs: the returned quaternions are CONTINUOUS in t (the stored controls
are sign-aligned, c_k . c_{k+1} >= 0, with c_0's sign as given), not
canonical; rotkit.canonical() gives w >= 0.
Rates: omega and alpha are BODY-frame (dR/dt = R [omega]x), per time
unit. Jacobians are with respect to right perturbations c_k Exp(delta_k)
of the four controls first .. first + 3 acting at t.
Out of range: extrapolate="raise" (default, scipy's rule: OutOfRangeError
with the first bad time's index), "clamp", "extend", "loop".
"""
import ctypes
from typing import Optional

import numpy as np

from . import _lib
from ._arrays import first_nonfinite, poses, quats, times
from ._lib import EINVAL, RotkitValueError, addr, check, choice, count, fn, real
from .interp import _Evaluator

__all__ = ["BSpline", "bspline_fit", "PoseBSpline", "pose_bspline_fit", "available", "LOSSES", "POSE_BSPLINE_MODES"]

LOSSES = {"squared": 0, "huber": 1, "cauchy": 2}
_EXTRAP = {"raise": 0, "clamp": 0, "extend": 1, "loop": 3}
POSE_BSPLINE_MODES = {"split": 0, "se3": 1}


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
        if K.shape[0] != C.shape[0] + 4:
            # the C function reads n_knots - 4 controls: never past the array
            raise RotkitValueError("rot_bspline_create: %d control rotations need %d knots, got %d"
                                   % (C.shape[0], C.shape[0] + 4, K.shape[0]), status=EINVAL)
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
        """(first, jq, jomega, jalpha) at the scalar time t: jq (3, 12) with
        R(t; delta) = R(t) Exp(jq delta), delta the stacked right
        perturbations (3 per control, controls first .. first + 3);
        jomega, jalpha (3, 12) the derivatives of omega and alpha."""
        h = self._handle()
        tt = real(t, "t")
        self._check_times(np.array([tt]))
        first = ctypes.c_size_t()
        jq, jw, ja = (np.empty((3, 12)) for _ in range(3))
        st = fn("rot_bspline_jacobian")(h, tt, addr(first), jq.ctypes.data, jw.ctypes.data,
                                        ja.ctypes.data)
        if st != 0:
            self._fail("rot_bspline_jacobian", st, np.array([tt]))
        return int(first.value), jq, jw, ja


def bspline_fit(times_, samples, dt: float, weights=None, *, lambda_: float = 0.0,
                knots=None, loss: str = "squared", loss_scale: Optional[float] = None,
                max_iterations: Optional[int] = None, tolerance: Optional[float] = None,
                extrapolate: str = "raise"):
    """Fit a B-spline to timestamped rotations (rot_bspline_fit): uniform
    knots of spacing dt (or the given knot vector), smoothness weight
    lambda_, robust loss "squared", "huber" or "cauchy" (scale in rad).
    Uniform knots start at the earliest sample time (t0 = min t) with
    N = max(1, ceil((max t - t0) / dt)) segments (N + 3 controls). Samples
    in any order, any sign; weights None = all 1, else finite >= 0.
    Returns (BSpline, info dict: iterations, converged, cost, rms_residual,
    max_residual, n_samples, n_ctrl). Errors: RotkitValueError (.index =
    the first bad sample for ROT_EDOM); DegenerateError when lambda_ = 0
    leaves a control with no sample (pass lambda_ > 0 to bridge gaps);
    NotConvergedError when max_iterations ran out, with .spline and .info
    (the last accepted spline, usable)."""
    T, _ = times(times_, "times")
    Q, _ = quats(samples, "samples")
    if T.shape[0] != Q.shape[0]:
        raise RotkitValueError("times and samples must have the same length", status=EINVAL)
    W = None if weights is None else times(weights, "weights", Q.shape[0])[0]
    o = _lib.options(_lib.BSplineFitOptions, "rot_bspline_fit_options_init",
                     _lib.BSPLINE_FIT_OPTIONS_VERSION)
    K = _fill_fit_options(o, lambda_, knots, loss, loss_scale, max_iterations, tolerance,
                          extrapolate)
    h = ctypes.c_void_p()
    info = _lib.BSplineFitInfo()
    st = fn("rot_bspline_fit")(T.ctypes.data, Q.ctypes.data, addr(W), Q.shape[0],
                               real(dt, "dt"), addr(o), addr(h), addr(info))
    return _fit_result("rot_bspline_fit", st, h, info, T, Q, W, BSpline, extrapolate)


def _fill_fit_options(o, lambda_, knots, loss, loss_scale, max_iterations, tolerance,
                      extrapolate):
    """Fill a rot_bspline_fit_options; returns the knot array to keep alive."""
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
    o.extrapolate = choice("extrapolate mode", extrapolate, _EXTRAP)
    return K


def _info_dict(info):
    d = {}
    for f, _ in type(info)._fields_:
        v = getattr(info, f)
        d[f] = _info_dict(v) if isinstance(v, ctypes.Structure) else v
    return d


def _bad_sample(T, Q, W):
    """The first sample the library would refuse with ROT_EDOM (a
    non-finite time, a zero or non-finite rotation, a bad weight), or None."""
    from ._arrays import bad_rotation_index
    cands = [first_nonfinite(T), bad_rotation_index(Q)]
    if W is not None:
        bad = np.flatnonzero(~(np.isfinite(W) & (W >= 0)))
        cands.append(int(bad[0]) if bad.size else None)
    cands = [c for c in cands if c is not None]
    return min(cands) if cands else None


def _fit_result(func, st, h, info, T, Q, W, cls, extrapolate):
    if st == _lib.ENOCONV:
        spl = cls._wrap(h.value, extrapolate)
        d = _info_dict(info)
        e = _lib.error(func, st, detail="max_iterations used up; .spline and .info hold the "
                       "last accepted spline (never worse than the initial one)")
        e.spline, e.info = spl, d
        raise e
    if st != 0:
        idx = _bad_sample(T, Q, W) if st == _lib.EDOM else None
        check(func, st, idx)
    spl = cls._wrap(h.value, extrapolate)
    return spl, _info_dict(info)


_RATES = (("body_velocity", 0, 6), ("body_acceleration", 6, 12), ("world_velocity", 12, 15),
          ("world_acceleration", 15, 18), ("world_omega", 18, 21), ("world_alpha", 21, 24))


class PoseBSpline(_Evaluator):
    """A cumulative cubic B-spline of poses (rot_pose_bspline).

    PoseBSpline(q, p, t0=, dt=, mode="split" | "se3"): control rotations q
    (n, 4) and translations p (n, 3), uniform knots (as BSpline);
    PoseBSpline.from_knots(knots, q, p, mode=). mode "split": the rotation
    is the BSpline of q and the position the cubic B-spline of p; "se3":
    T(t) = T_i prod_j exp(B~_j(t) log(T_{i+j-1}^-1 T_{i+j})) (screw motion
    per factor; the same rotation as "split").

    eval(t, rates=False) -> (q (m, 4), p (m, 3)) or (q, p, rates) with
    rates a dict of (m, 6) "body_velocity" (v_b, omega_b), (m, 6)
    "body_acceleration" (d v_b/dt, alpha_b), and (m, 3) "world_velocity"
    (dp/dt), "world_acceleration", "world_omega" (R omega_b),
    "world_alpha". Quaternion signs: continuous in t, as BSpline."""

    _free = staticmethod(lambda h: fn("rot_pose_bspline_free")(h))

    def __init__(self, q, p, t0: float = 0.0, dt: float = 1.0, *, mode: str = "split",
                 extrapolate: str = "raise"):
        P = poses(q, p)
        h = ctypes.c_void_p()
        st = fn("rot_pose_bspline_create_uniform")(real(t0, "t0"), real(dt, "dt"),
                                                    P.ctypes.data, P.shape[0],
                                                    choice("pose B-spline mode", mode,
                                                           POSE_BSPLINE_MODES), addr(h))
        self._setup(st, "rot_pose_bspline_create_uniform", h, extrapolate, P)

    @classmethod
    def from_knots(cls, knots, q, p, *, mode: str = "split",
                   extrapolate: str = "raise") -> "PoseBSpline":
        self = cls.__new__(cls)
        K, _ = times(knots, "knots")
        P = poses(q, p)
        if K.shape[0] != P.shape[0] + 4:
            raise RotkitValueError("from_knots: %d controls need %d knots, got %d"
                                   % (P.shape[0], P.shape[0] + 4, K.shape[0]), status=EINVAL)
        h = ctypes.c_void_p()
        st = fn("rot_pose_bspline_create")(K.ctypes.data, K.shape[0], P.ctypes.data,
                                           choice("pose B-spline mode", mode,
                                                  POSE_BSPLINE_MODES), addr(h))
        self._setup(st, "rot_pose_bspline_create", h, extrapolate, P)
        return self

    @classmethod
    def _wrap(cls, handle, extrapolate) -> "PoseBSpline":
        self = cls.__new__(cls)
        self._setup(0, "", ctypes.c_void_p(handle), extrapolate, None)
        return self

    def _setup(self, st, func, h, extrapolate, P):
        if st != 0:
            idx = None
            if st == _lib.EDOM and P is not None:
                from ._arrays import bad_rotation_index
                bad = np.flatnonzero(~np.isfinite(P[:, 4:]).all(axis=1))
                cands = [c for c in (bad_rotation_index(P[:, :4]),
                                     int(bad[0]) if bad.size else None) if c is not None]
                idx = min(cands) if cands else None
            check(func, st, idx, "control")
        self._h = h.value
        mode = choice("extrapolate mode", extrapolate, _EXTRAP)
        self.extrapolate = extrapolate.lower()
        check("rot_pose_bspline_set_extrapolate",
              fn("rot_pose_bspline_set_extrapolate")(self._h, mode))
        t0, t1 = ctypes.c_double(), ctypes.c_double()
        fn("rot_pose_bspline_domain")(self._h, addr(t0), addr(t1))
        self.domain = (t0.value, t1.value)
        self.n_ctrl = int(fn("rot_pose_bspline_control_count")(self._h))
        self.mode = "se3" if fn("rot_pose_bspline_get_mode")(self._h) == 1 else "split"

    @property
    def control(self):
        """(q (n, 4) normalised, p (n, 3)) of the stored control poses."""
        out = np.empty((self.n_ctrl, 7))
        check("rot_pose_bspline_get_control",
              fn("rot_pose_bspline_get_control")(self._handle(), out.ctypes.data))
        return out[:, :4].copy(), out[:, 4:].copy()

    @property
    def knots(self) -> np.ndarray:
        out = np.empty(self.n_ctrl + 4)
        check("rot_pose_bspline_get_knots",
              fn("rot_pose_bspline_get_knots")(self._handle(), out.ctypes.data))
        return out

    def eval(self, t, rates: bool = False):
        h = self._handle()
        T, scalar = times(t, "t")
        self._check_times(T)
        m = T.shape[0]
        P = np.empty((m, 7))
        R = np.empty((m, 24)) if rates else None
        st = fn("rot_pose_bspline_eval_n")(h, T.ctypes.data, m, P.ctypes.data, addr(R))
        if st != 0:
            self._fail("rot_pose_bspline_eval_n", st, T)
        q, p = P[:, :4].copy(), P[:, 4:].copy()
        if scalar:
            q, p = q[0], p[0]
        if not rates:
            return q, p
        d = {name: (R[0, a:b].copy() if scalar else R[:, a:b].copy()) for name, a, b in _RATES}
        return q, p, d

    __call__ = eval

    def jacobian(self, t: float):
        """(first, jpose, jvel, jacc) at the scalar time t, each (6, 24):
        6 columns per control pose first .. first + 3, (delta_rho or
        delta_p, delta_phi). "se3": right perturbations T_k exp(delta_k),
        rows a twist of T(t) exp(.), body_velocity, body_acceleration.
        "split": (q_k Exp(delta_phi), t_k + delta_p); jpose rows (dp world,
        right rotation), jvel rows (world_velocity, omega_b), jacc rows
        (world_acceleration, alpha_b)."""
        h = self._handle()
        tt = real(t, "t")
        self._check_times(np.array([tt]))
        first = ctypes.c_size_t()
        jp, jv, ja = (np.empty((6, 24)) for _ in range(3))
        st = fn("rot_pose_bspline_jacobian")(h, tt, addr(first), jp.ctypes.data, jv.ctypes.data,
                                             ja.ctypes.data)
        if st != 0:
            self._fail("rot_pose_bspline_jacobian", st, np.array([tt]))
        return int(first.value), jp, jv, ja


def pose_bspline_fit(times_, q, p, dt: float, weights=None, *, mode: str = "split",
                     lambda_: float = 0.0, position_weight: float = 1.0,
                     position_lambda: float = 0.0, knots=None, loss: str = "squared",
                     loss_scale: Optional[float] = None, max_iterations: Optional[int] = None,
                     tolerance: Optional[float] = None, extrapolate: str = "raise"):
    """Fit a pose B-spline to timestamped poses (rot_pose_bspline_fit):
    rotations q (n, 4) exactly as bspline_fit, positions p (n, 3) by
    (robust, iteratively reweighted) least squares with weight
    position_weight (per length unit^2 against rad^2) and smoothness
    position_lambda * integral |p''|^2. The robust loss applies separately
    to the rotation residual and to sqrt(position_weight) times the
    position residual. mode "split" only ("se3" is refused by this
    library version). Returns (PoseBSpline, info dict: rotation (bspline_fit's
    info), position_iterations, position_converged, position_cost,
    rms_position, max_position, cost, converged). Errors as bspline_fit
    (.index: the first bad sample, including a non-finite position)."""
    T, _ = times(times_, "times")
    P = poses(q, p)
    if T.shape[0] != P.shape[0]:
        raise RotkitValueError("times and poses must have the same length", status=EINVAL)
    W = None if weights is None else times(weights, "weights", P.shape[0])[0]
    o = _lib.options(_lib.PoseBSplineFitOptions, "rot_pose_bspline_fit_options_init",
                     _lib.POSE_BSPLINE_FIT_OPTIONS_VERSION)
    K = _fill_fit_options(o.rotation, lambda_, knots, loss, loss_scale, max_iterations,
                          tolerance, extrapolate)
    o.position_weight = real(position_weight, "position_weight")
    o.position_lambda = real(position_lambda, "position_lambda")
    m = choice("pose B-spline mode", mode, POSE_BSPLINE_MODES)
    h = ctypes.c_void_p()
    info = _lib.PoseBSplineFitInfo()
    st = fn("rot_pose_bspline_fit")(T.ctypes.data, P.ctypes.data, addr(W), P.shape[0],
                                    real(dt, "dt"), m, addr(o), addr(h), addr(info))
    del K
    if st == _lib.EDOM:
        bad = np.flatnonzero(~np.isfinite(P[:, 4:]).all(axis=1))
        c = [i for i in (_bad_sample(T, P[:, :4], W), int(bad[0]) if bad.size else None)
             if i is not None]
        check("rot_pose_bspline_fit", st, min(c) if c else None)
    return _fit_result("rot_pose_bspline_fit", st, h, info, T, P[:, :4], W, PoseBSpline,
                       extrapolate)
