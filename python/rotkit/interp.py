"""Slerp, rotation curves, pose curves and B-splines over numpy arrays.

Signs: slerp(a, b, t) follows the short arc from a (the result at t = 0
is a with its own sign; b may come back negated at t = 1). Curves return
quaternions CONTINUOUS in t (consecutive samples have a positive dot
product; each key up to sign) -- not canonical; use rotkit.canonical()
for w >= 0. glTF CUBICSPLINE curves keep the sampler's own signs.

Out-of-range evaluation follows extrapolate=: "raise" (the default, as
scipy's Slerp and RotationSpline: OutOfRangeError naming the first bad
time), "clamp" (hold the end keys, zero rates), "extend" (continue the end
segments), "loop" (wrap t into the period).
"""
import ctypes
from typing import Optional, Tuple, Union

import numpy as np

from . import _lib
from ._arrays import bad_rotation_index, first_nonfinite, out_array, poses, quats, times, vecs
from ._lib import EDOM, EINVAL, OutOfRangeError, RotkitValueError, addr, check, choice, fn

__all__ = ["slerp", "Curve", "PoseCurve", "tangents", "CURVE_KINDS", "EXTRAPOLATE"]

CURVE_KINDS = {"slerp": 0, "bezier": 1, "squad": 2, "spline": 3, "spline-recursive": 4,
               "step": 5}
CURVE_ENDS = {"natural": 0, "clamped": 1, "periodic": 2}
CURVE_TANGENTS = {"catmull-rom": 0, "shoemake": 1, "tcb": 2}
# "raise" is checked here (the curve itself clamps inside its domain)
EXTRAPOLATE = {"raise": 0, "clamp": 0, "extend": 1, "loop": 3}
GLTF = {"linear": 0, "step": 1, "cubicspline": 2}
POSE_MODES = {"decoupled": 0, "screw": 1}
POSE_TRANSLATIONS = {"auto": 0, "linear": 1, "hermite": 2, "spline": 3}


def slerp(a, b, t, out: Optional[np.ndarray] = None) -> np.ndarray:
    """Spherical linear interpolation a (a^-1 b)^t along the shortest path
    (b is negated when a . b < 0), for every finite t (outside [0, 1] it
    continues on the same geodesic). a, b: (n, 4) or (4,); t: a number, a
    0-d array or (n,); single quaternions and scalar t broadcast. Returns
    (n, 4), or (4,) when a, b are single and t a scalar. One C call
    (rot_slerp_n). Sign: continuous from a (see the module notes)."""
    A, sa = quats(a, "a")
    B, sb = quats(b, "b")
    T, st = times(t, "t")
    n = max(A.shape[0], B.shape[0], T.shape[0])
    for arr, name in ((A, "a"), (B, "b"), (T, "t")):
        if arr.shape[0] not in (1, n):
            raise RotkitValueError("slerp: a, b and t must have the same length or be single "
                                   "(got %s of length %d, expected %d)" % (name, arr.shape[0], n),
                                   status=EINVAL, func="slerp")
    A = np.ascontiguousarray(np.broadcast_to(A, (n, 4))) if A.shape[0] != n else A
    B = np.ascontiguousarray(np.broadcast_to(B, (n, 4))) if B.shape[0] != n else B
    T = np.full(n, T[0]) if T.shape[0] != n else T
    single = sa and sb and st
    res = out_array(out, (4,) if single else (n, 4))
    check("rot_slerp_n", fn("rot_slerp_n")(A.ctypes.data, B.ctypes.data, T.ctypes.data, n,
                                            res.ctypes.data))
    return res


def _curve_options(end, tangent, extrapolate, omega_start, omega_end, periodic_tolerance,
                   tension, continuity, bias, tcb, n):
    o = _lib.options(_lib.CurveOptions, "rot_curve_options_init", _lib.CURVE_OPTIONS_VERSION)
    o.end = choice("end condition", end, CURVE_ENDS)
    o.tangent = choice("tangent rule", tangent, CURVE_TANGENTS)
    o.extrapolate = choice("extrapolate mode", extrapolate, EXTRAPOLATE)
    ws, _ = vecs(omega_start, "omega_start")
    we, _ = vecs(omega_end, "omega_end")
    o.omega_start = _lib.Vec3(*ws[0])
    o.omega_end = _lib.Vec3(*we[0])
    if periodic_tolerance is not None:
        o.periodic_tolerance = _lib.real(periodic_tolerance, "periodic_tolerance")
    o.tension = _lib.real(tension, "tension")
    o.continuity = _lib.real(continuity, "continuity")
    o.bias = _lib.real(bias, "bias")
    keep = None
    if tcb is not None:
        keep, _ = vecs(tcb, "tcb", n)
        o.tcb = keep.ctypes.data
    return o, keep


class _Evaluator:
    """Shared evaluation plumbing: domain check for extrapolate="raise",
    the failing index on a refusal."""
    _h = None

    def _check_times(self, T):
        if self.extrapolate == "raise":
            t0, t1 = self.domain
            bad = np.flatnonzero(~((T >= t0) & (T <= t1)))
            if bad.size:
                i = int(bad[0])
                raise OutOfRangeError(
                    "%s: time %r (index %d) is outside the domain [%r, %r]; pass "
                    "extrapolate='clamp', 'extend' or 'loop' to evaluate there"
                    % (type(self).__name__, float(T[i]), i, t0, t1),
                    status=EDOM, index=i, func="eval")

    def _fail(self, func, st, T):
        idx = first_nonfinite(T) if st == EDOM else None
        if idx is None and st == _lib.ERANGE:
            t0, t1 = self.domain
            far = np.flatnonzero(np.abs(T - 0.5 * (t0 + t1)) > 0.5 * (t1 - t0))
            idx = int(far[np.argmax(np.abs(T[far]))]) if far.size else None
            if idx is not None:
                raise _lib.error(func, st, idx, "time",
                                 "beyond the extension limit (first such time may be earlier)")
        check(func, st, idx, "time")

    def close(self) -> None:
        """Release the C object (also done when garbage collected)."""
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

    def _handle(self):
        if not self._h:
            raise RotkitValueError("%s is closed" % type(self).__name__, status=EINVAL)
        return self._h


class Curve(_Evaluator):
    """A rotation curve through keys (n, 4) at strictly increasing times (n,).

    kind: "slerp" (C0), "bezier", "squad" (C1), "spline" (C2, the default;
    Park-Ravani, globally solved), "spline-recursive", "step"; Hermite
    curves come from Curve.hermite, glTF samplers from Curve.gltf.
    end: "natural", "clamped" (with omega_start, omega_end: body rates),
    "periodic"; tangent: "catmull-rom", "shoemake", "tcb" (tension,
    continuity, bias, or per-key tcb (n, 3)); extrapolate: "raise"
    (default), "clamp", "extend", "loop". Times and keys are copied by the
    library. Evaluation: curve(t) or curve.eval(t, omega=True, alpha=True):
    q (m, 4) continuous in t, omega and alpha (m, 3) the body angular
    velocity and acceleration (rad per time unit)."""

    _free = staticmethod(lambda h: fn("rot_curve_free")(h))

    def __init__(self, kind: str, times_, keys, *, end: str = "natural",
                 tangent: str = "catmull-rom", extrapolate: str = "raise",
                 omega_start=(0.0, 0.0, 0.0), omega_end=(0.0, 0.0, 0.0),
                 periodic_tolerance: Optional[float] = None, tension: float = 0.0,
                 continuity: float = 0.0, bias: float = 0.0, tcb=None):
        k = choice("curve kind", kind, CURVE_KINDS)
        T, _ = times(times_, "times")
        Q, _ = quats(keys, "keys")
        if T.shape[0] != Q.shape[0]:
            raise RotkitValueError("times and keys must have the same length (%d, %d)"
                                   % (T.shape[0], Q.shape[0]), status=EINVAL, func="Curve")
        o, _keep = _curve_options(end, tangent, extrapolate, omega_start, omega_end,
                                  periodic_tolerance, tension, continuity, bias, tcb,
                                  Q.shape[0])
        h = ctypes.c_void_p()
        st = fn("rot_curve_create_ex")(k, T.ctypes.data, Q.ctypes.data, Q.shape[0], addr(o),
                                       addr(h))
        self._init(st, "rot_curve_create_ex", h, kind, extrapolate, T, Q)

    def _init(self, st, func, h, kind, extrapolate, T, Q):
        if st != 0:
            idx = None
            if st == EDOM:
                idx = first_nonfinite(T)
                if idx is None and Q is not None:
                    idx = bad_rotation_index(Q)
                if idx is None and T.shape[0] > 1:
                    nd = np.flatnonzero(~(np.diff(T) > 0))
                    idx = int(nd[0]) + 1 if nd.size else None
            check(func, st, idx, "key")
        self._h = h.value
        self.kind = kind
        self.extrapolate = extrapolate.lower() if isinstance(extrapolate, str) else extrapolate
        t0, t1 = ctypes.c_double(), ctypes.c_double()
        fn("rot_curve_domain")(self._h, addr(t0), addr(t1))
        self.domain: Tuple[float, float] = (t0.value, t1.value)
        self.n_keys = int(fn("rot_curve_key_count")(self._h))

    @classmethod
    def hermite(cls, times_, keys, rate_out, rate_in=None, *,
                extrapolate: str = "raise") -> "Curve":
        """A HERMITE curve: BEZIER's segments with the caller's body rates
        at the keys (rate_out[i] leaving key i, rate_in[i] arriving; rate_in
        None: the same as rate_out, C1). Rates from a tangent rule:
        rotkit.tangents()."""
        self = cls.__new__(cls)
        T, _ = times(times_, "times")
        Q, _ = quats(keys, "keys")
        n = Q.shape[0]
        if T.shape[0] != n:
            raise RotkitValueError("times and keys must have the same length", status=EINVAL)
        ro, _ = vecs(rate_out, "rate_out", n)
        ri = None if rate_in is None else vecs(rate_in, "rate_in", n)[0]
        o, _ = _curve_options("natural", "catmull-rom", extrapolate, (0, 0, 0), (0, 0, 0),
                              None, 0, 0, 0, None, n)
        h = ctypes.c_void_p()
        st = fn("rot_curve_create_hermite")(T.ctypes.data, Q.ctypes.data, addr(ri),
                                            ro.ctypes.data, n, addr(o), addr(h))
        if st == EDOM:
            bad = ~np.isfinite(ro).all(axis=1)
            if ri is not None:
                bad |= ~np.isfinite(ri).all(axis=1)
            if bad.any():
                check("rot_curve_create_hermite", st, int(np.flatnonzero(bad)[0]), "key")
        self._init(st, "rot_curve_create_hermite", h, "hermite", extrapolate, T, Q)
        return self

    @classmethod
    def gltf(cls, interpolation: str, times_, values, *, extrapolate: str = "raise") -> "Curve":
        """A glTF 2.0 rotation sampler: interpolation "linear", "step" or
        "cubicspline"; values (n, 4) for LINEAR/STEP, (n, 3, 4) or (3n, 4)
        (in-tangent, value, out-tangent per key) for CUBICSPLINE. The spec
        holds the end values outside the input range: extrapolate "clamp"
        does that, "raise" (default) refuses such times."""
        self = cls.__new__(cls)
        k = choice("glTF interpolation", interpolation, GLTF)
        if extrapolate not in ("raise", "clamp"):
            raise _lib.UnknownNameError("glTF extrapolate mode", extrapolate, ["raise", "clamp"])
        T, _ = times(times_, "times")
        V = np.require(np.asarray(values, dtype=np.float64), requirements="C")
        per = 12 if k == 2 else 4
        if V.size != per * T.shape[0]:
            raise RotkitValueError("values must hold %d numbers per key (%d keys), got %d"
                                   % (per, T.shape[0], V.size), status=EINVAL,
                                   func="Curve.gltf")
        h = ctypes.c_void_p()
        st = fn("rot_curve_create_gltf")(k, T.ctypes.data, V.ctypes.data, T.shape[0], addr(h))
        self._init(st, "rot_curve_create_gltf", h, "gltf-" + interpolation.lower(),
                   extrapolate, T, None)
        return self

    def eval(self, t, omega: bool = False, alpha: bool = False,
             out: Optional[np.ndarray] = None):
        """q at times t (a number or (m,)); with omega/alpha, a tuple
        (q, omega, alpha) of the ones asked for. One C call (rot_curve_eval_n)."""
        h = self._handle()
        T, scalar = times(t, "t")
        self._check_times(T)
        m = T.shape[0]
        q = out_array(out, (m, 4))
        w = np.empty((m, 3)) if omega else None
        a = np.empty((m, 3)) if alpha else None
        st = fn("rot_curve_eval_n")(h, T.ctypes.data, m, q.ctypes.data, addr(w), addr(a))
        if st != 0:
            self._fail("rot_curve_eval_n", st, T)
        res = [q.reshape(m, 4)] + ([w] if omega else []) + ([a] if alpha else [])
        if scalar:
            res = [r[0] for r in res]
        return res[0] if len(res) == 1 else tuple(res)

    __call__ = eval


def tangents(kind: str, times_, keys, *, end: str = "natural", tangent: str = "catmull-rom",
             omega_start=(0.0, 0.0, 0.0), omega_end=(0.0, 0.0, 0.0),
             periodic_tolerance: Optional[float] = None, tension: float = 0.0,
             continuity: float = 0.0, bias: float = 0.0, tcb=None):
    """The knot rates (rate_in, rate_out), each (n, 3), body frame per time
    unit, that a "bezier" or "squad" curve with these options uses
    (rot_curve_tangents); Curve.hermite(times, keys, rate_out, rate_in)
    then rebuilds the BEZIER curve."""
    k = choice("curve kind", kind, {"bezier": 1, "squad": 2})
    T, _ = times(times_, "times")
    Q, _ = quats(keys, "keys")
    n = Q.shape[0]
    o, _keep = _curve_options(end, tangent, "clamp", omega_start, omega_end, periodic_tolerance,
                              tension, continuity, bias, tcb, n)
    ri, ro = np.empty((n, 3)), np.empty((n, 3))
    check("rot_curve_tangents", fn("rot_curve_tangents")(k, T.ctypes.data, Q.ctypes.data, n,
                                                          addr(o), ri.ctypes.data,
                                                          ro.ctypes.data))
    return ri, ro


class PoseCurve(_Evaluator):
    """A pose curve through key poses: rotations q (n, 4) and positions p
    (n, 3) at times (n,). mode "decoupled" (a rotation curve of `kind` and
    a position curve of the body point; translation "auto", "linear",
    "hermite", "spline") or "screw" (piecewise SE(3) geodesic, kind
    "slerp" only). Curve options as Curve (end, tangent, extrapolate,
    omega_start/omega_end and velocity_start/velocity_end for "clamped").
    eval(t, velocity=True, omega=True) returns (q, p[, velocity][, omega]):
    q continuous in t, p (m, 3), velocity the world-frame dp/dt, omega
    the body angular velocity."""

    _free = staticmethod(lambda h: fn("rot_pose_curve_free")(h))

    def __init__(self, kind: str, times_, q, p, *, mode: str = "decoupled",
                 translation: str = "auto", body_point=(0.0, 0.0, 0.0), end: str = "natural",
                 tangent: str = "catmull-rom", extrapolate: str = "raise",
                 omega_start=(0.0, 0.0, 0.0), omega_end=(0.0, 0.0, 0.0),
                 velocity_start=(0.0, 0.0, 0.0), velocity_end=(0.0, 0.0, 0.0),
                 periodic_tolerance: Optional[float] = None, tension: float = 0.0,
                 continuity: float = 0.0, bias: float = 0.0, tcb=None):
        k = choice("curve kind", kind, CURVE_KINDS)
        T, _ = times(times_, "times")
        K = poses(q, p)
        n = K.shape[0]
        if T.shape[0] != n:
            raise RotkitValueError("times and poses must have the same length", status=EINVAL)
        o = _lib.options(_lib.PoseCurveOptions, "rot_pose_curve_options_init",
                         _lib.POSE_CURVE_OPTIONS_VERSION)
        o.mode = choice("pose mode", mode, POSE_MODES)
        o.translation = choice("translation rule", translation, POSE_TRANSLATIONS)
        bp, _ = vecs(body_point, "body_point")
        o.body_point = _lib.Vec3(*bp[0])
        ro, _keep = _curve_options(end, tangent, extrapolate, omega_start, omega_end,
                                   periodic_tolerance, tension, continuity, bias, tcb, n)
        o.rotation = ro
        vs, _ = vecs(velocity_start, "velocity_start")
        ve, _ = vecs(velocity_end, "velocity_end")
        o.velocity_start = _lib.Vec3(*vs[0])
        o.velocity_end = _lib.Vec3(*ve[0])
        h = ctypes.c_void_p()
        st = fn("rot_pose_curve_create_ex")(k, T.ctypes.data, K.ctypes.data, n, addr(o),
                                            addr(h))
        if st != 0:
            idx = None
            if st == EDOM:
                idx = first_nonfinite(T)
                if idx is None:
                    idx = bad_rotation_index(K[:, :4])
                if idx is None:
                    bad = np.flatnonzero(~np.isfinite(K[:, 4:]).all(axis=1))
                    idx = int(bad[0]) if bad.size else None
                if idx is None and n > 1:
                    nd = np.flatnonzero(~(np.diff(T) > 0))
                    idx = int(nd[0]) + 1 if nd.size else None
            check("rot_pose_curve_create_ex", st, idx, "key")
        self._h = h.value
        self.kind, self.mode = kind, mode
        self.extrapolate = extrapolate.lower()
        t0, t1 = ctypes.c_double(), ctypes.c_double()
        fn("rot_pose_curve_domain")(self._h, addr(t0), addr(t1))
        self.domain = (t0.value, t1.value)
        self.n_keys = n

    def eval(self, t, velocity: bool = False, omega: bool = False):
        h = self._handle()
        T, scalar = times(t, "t")
        self._check_times(T)
        m = T.shape[0]
        P = np.empty((m, 7))
        v = np.empty((m, 3)) if velocity else None
        w = np.empty((m, 3)) if omega else None
        st = fn("rot_pose_curve_eval_n")(h, T.ctypes.data, m, P.ctypes.data, addr(v), addr(w))
        if st != 0:
            self._fail("rot_pose_curve_eval_n", st, T)
        res = [np.ascontiguousarray(P[:, :4]), np.ascontiguousarray(P[:, 4:])]
        res += ([v] if velocity else []) + ([w] if omega else [])
        if scalar:
            res = [r[0] for r in res]
        return tuple(res)

    __call__ = eval
