"""rotkit.py -- ctypes bindings of the rotkit C library over numpy arrays.

One small module, no compilation: load the shared library (librotkit.so,
librotkit.dylib or rotkit.dll) and call slerp, curves, smoothing and means on
numpy arrays.

Arrays of rotations are n x 4 float64 arrays in rotkit's order (x, y, z, w:
scalar LAST, as scipy's Rotation.as_quat()). They are passed to C as
pointers, without copies: an input must already be float64 and C-contiguous
(np.ascontiguousarray(a, dtype=np.float64) makes one), otherwise TypeError
is raised rather than copying behind your back. Outputs are new arrays, or
the `out=` array you pass (same rules).

    import numpy as np, rotkit
    lib = rotkit.load("build/librotkit.so")   # or set ROTKIT_LIB
    q = rotkit.slerp(a, b, 0.5)                # a, b: (n, 4) or (4,)
    c = rotkit.Curve("spline", times, keys)    # keys: (n, 4)
    qs, omega, alpha = c.eval(np.linspace(t0, t1, 100), omega=True, alpha=True)
    sm = rotkit.smooth(q, width=9, method="quat", kernel="gaussian")
    m = rotkit.mean(q, method="karcher")

Errors of the library raise rotkit.RotkitError (with .status, the rot_status
code, and .index for smoothing: the sample whose window failed).
"""
import ctypes
import ctypes.util
import os

import numpy as np

__all__ = ["load", "RotkitError", "slerp", "Curve", "smooth", "mean", "kernel",
           "Smoother", "version"]

_c_double_p = ctypes.POINTER(ctypes.c_double)


class _Vec3(ctypes.Structure):
    _fields_ = [("x", ctypes.c_double), ("y", ctypes.c_double), ("z", ctypes.c_double)]


class _CurveOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("end", ctypes.c_int),
                ("omega_start", _Vec3), ("omega_end", _Vec3),
                ("tangent", ctypes.c_int), ("extrapolate", ctypes.c_int)]


class _SmoothOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("tolerance", ctypes.c_double),
                ("max_iterations", ctypes.c_int)]


class _SmoothInfo(ctypes.Structure):
    _fields_ = [("index", ctypes.c_size_t), ("max_iterations", ctypes.c_int)]


class _MeanOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("tolerance", ctypes.c_double),
                ("max_iterations", ctypes.c_int), ("initial", _c_double_p)]


class _MeanInfo(ctypes.Structure):
    _fields_ = [("iterations", ctypes.c_int), ("final_step", ctypes.c_double)]


# The options structs' versions this module was written against
# (ROT_X_OPTIONS_VERSION in rotkit.h).
CURVE_OPTIONS_VERSION = 1
SMOOTH_OPTIONS_VERSION = 1
MEAN_OPTIONS_VERSION = 1

CURVE_KINDS = {"slerp": 0, "bezier": 1, "squad": 2, "spline": 3, "spline-recursive": 4, "step": 5}
CURVE_ENDS = {"natural": 0, "clamped": 1, "periodic": 2}
CURVE_TANGENTS = {"catmull-rom": 0, "shoemake": 1}
CURVE_EXTRAPOLATE = {"clamp": 0, "extend": 1, "error": 2}
MEAN_METHODS = {"karcher": 0, "quat": 1, "svd": 2, "median": 3}
SMOOTH_METHODS = {"karcher": 0, "quat": 1, "svd": 2}  # numbered as MEAN_METHODS

_lib = None


class RotkitError(RuntimeError):
    """A rot_status error from the library."""

    def __init__(self, func, status, index=None):
        self.status = status
        self.index = index
        name = _lib.rot_strerror(status).decode() if _lib is not None else str(status)
        where = "" if index is None else " (at sample %d)" % index
        super().__init__("%s: %s [status %d]%s" % (func, name, status, where))


def _check(func, status, index=None):
    if status != 0:
        raise RotkitError(func, status, index)


def _candidates(path):
    if path:
        yield path
    env = os.environ.get("ROTKIT_LIB")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    for build in ("build", "build-release"):
        for name in ("librotkit.so", "librotkit.dylib", "rotkit.dll"):
            yield os.path.join(here, "..", "..", build, name)
    found = ctypes.util.find_library("rotkit")
    if found:
        yield found


def load(path=None):
    """Load the shared library (path, else $ROTKIT_LIB, else ../../build/,
    else the system's). Returns the ctypes.CDLL; later calls reuse it."""
    global _lib
    if _lib is not None and path is None:
        return _lib
    errors = []
    for cand in _candidates(path):
        try:
            lib = ctypes.CDLL(cand)
            break
        except OSError as e:
            errors.append("%s: %s" % (cand, e))
    else:
        raise OSError("cannot load librotkit: " + "; ".join(errors or ["not found"]))
    P, I, D, Z, V = _c_double_p, ctypes.c_int, ctypes.c_double, ctypes.c_size_t, ctypes.c_void_p
    sigs = {
        "rot_version": (I, []),
        "rot_version_string": (ctypes.c_char_p, []),
        "rot_strerror": (ctypes.c_char_p, [I]),
        "rot_slerp": (None, [P, P, D, P]),
        "rot_slerp_n": (I, [P, P, P, Z, P]),
        "rot_curve_options_init": (I, [ctypes.POINTER(_CurveOptions), ctypes.c_uint]),
        "rot_curve_create_ex": (I, [I, P, P, Z, ctypes.POINTER(_CurveOptions),
                                    ctypes.POINTER(V)]),
        "rot_curve_eval_n": (I, [V, P, Z, P, P, P]),
        "rot_curve_free": (None, [V]),
        "rot_curve_key_count": (Z, [V]),
        "rot_smooth_options_init": (I, [ctypes.POINTER(_SmoothOptions), ctypes.c_uint]),
        "rot_smooth_ex": (I, [I, P, Z, P, Z, ctypes.POINTER(_SmoothOptions), P,
                              ctypes.POINTER(_SmoothInfo)]),
        "rot_smooth_kernel_box": (I, [Z, P]),
        "rot_smooth_kernel_binomial": (I, [Z, P]),
        "rot_smooth_kernel_gaussian": (I, [Z, D, P]),
        "rot_smoother_create": (I, [I, P, Z, ctypes.POINTER(_SmoothOptions),
                                    ctypes.POINTER(V)]),
        "rot_smoother_free": (None, [V]),
        "rot_smoother_push": (I, [V, P, P, ctypes.POINTER(Z), ctypes.POINTER(_SmoothInfo)]),
        "rot_smoother_flush": (I, [V, P, ctypes.POINTER(Z), ctypes.POINTER(_SmoothInfo)]),
        "rot_mean_options_init": (I, [ctypes.POINTER(_MeanOptions), ctypes.c_uint]),
        "rot_mean_ex": (I, [I, P, P, Z, ctypes.POINTER(_MeanOptions), P,
                            ctypes.POINTER(_MeanInfo)]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(lib, name)
        f.restype = res
        f.argtypes = args
    _lib = lib
    return lib


def version():
    """The library's version string."""
    return load().rot_version_string().decode()


# ---- array checks: pointers into the caller's memory, never copies ----------

def _ptr(a):
    return a.ctypes.data_as(_c_double_p)


def _need(a, name, shape_tail, allow_1d_quat=False):
    """a must be a float64 C-contiguous ndarray with the given trailing shape."""
    if not isinstance(a, np.ndarray):
        raise TypeError("%s must be a numpy array (got %s)" % (name, type(a).__name__))
    if a.dtype != np.float64:
        raise TypeError("%s must be float64, got %s: use np.ascontiguousarray(%s, "
                        "dtype=np.float64)" % (name, a.dtype, name))
    if not a.flags.c_contiguous:
        raise TypeError("%s must be C-contiguous (it is a strided view): use "
                        "np.ascontiguousarray(%s)" % (name, name))
    if shape_tail == (4,):
        if a.ndim == 1 and allow_1d_quat and a.shape[0] == 4:
            return a
        if a.ndim != 2 or a.shape[1] != 4:
            raise ValueError("%s must have shape (n, 4) (x, y, z, w), got %s" % (name, a.shape))
    elif shape_tail == ():
        if a.ndim != 1:
            raise ValueError("%s must be 1-D, got shape %s" % (name, a.shape))
    return a


def _out(out, shape, name="out"):
    if out is None:
        return np.empty(shape, dtype=np.float64)
    _need(out, name, shape[1:] if len(shape) > 1 else ())
    if out.shape != shape:
        raise ValueError("%s must have shape %s, got %s" % (name, shape, out.shape))
    return out


# ---- SLERP -----------------------------------------------------------------

def slerp(a, b, t, out=None):
    """Spherical linear interpolation a (a^-1 b)^t along the shortest path.

    a, b: (n, 4) or (4,) float64 arrays (x, y, z, w); t: a number or an (n,)
    float64 array. Returns an (n, 4) array (or (4,) when a, b are (4,) and t
    a number). t outside [0, 1] extrapolates on the same geodesic."""
    lib = load()
    _need(a, "a", (4,), allow_1d_quat=True)
    _need(b, "b", (4,), allow_1d_quat=True)
    if a.ndim == 1 and b.ndim == 1 and np.isscalar(t):
        res = _out(out, (4,))
        lib.rot_slerp(_ptr(a), _ptr(b), float(t), _ptr(res))
        return res
    n = max(a.shape[0] if a.ndim == 2 else 1, b.shape[0] if b.ndim == 2 else 1,
            1 if np.isscalar(t) else np.shape(t)[0])
    # A single quaternion or a scalar t is repeated (these small arrays are
    # the only ones made here; (n, 4) inputs are used in place).
    if a.ndim == 1:
        a = np.tile(a, (n, 1))
    if b.ndim == 1:
        b = np.tile(b, (n, 1))
    if np.isscalar(t):
        t = np.full(n, float(t))
    _need(t, "t", ())
    if a.shape[0] != n or b.shape[0] != n or t.shape[0] != n:
        raise ValueError("a, b and t must have the same length")
    res = _out(out, (n, 4))
    _check("rot_slerp_n", lib.rot_slerp_n(_ptr(a), _ptr(b), _ptr(t), n, _ptr(res)))
    return res


# ---- curves -----------------------------------------------------------------

class Curve:
    """A rotation curve through keys (n, 4) at strictly increasing times (n,).

    kind: "slerp" (C0), "bezier", "squad" (C1), "spline" (C2, default),
    "spline-recursive", "step" (piecewise constant); end: "natural", "periodic" or "clamped" (with
    omega_start, omega_end); tangent: "catmull-rom" or "shoemake";
    extrapolate: "clamp", "extend" or "error". The times and keys are copied
    by the library, so the arrays may change afterwards."""

    def __init__(self, kind, times, keys, end="natural", tangent="catmull-rom",
                 extrapolate="clamp", omega_start=(0, 0, 0), omega_end=(0, 0, 0)):
        lib = load()
        _need(times, "times", ())
        _need(keys, "keys", (4,))
        if times.shape[0] != keys.shape[0]:
            raise ValueError("times and keys must have the same length")
        opt = _CurveOptions()
        _check("rot_curve_options_init",
               lib.rot_curve_options_init(ctypes.byref(opt), CURVE_OPTIONS_VERSION))
        opt.end = CURVE_ENDS[end]
        opt.tangent = CURVE_TANGENTS[tangent]
        opt.extrapolate = CURVE_EXTRAPOLATE[extrapolate]
        opt.omega_start = _Vec3(*map(float, omega_start))
        opt.omega_end = _Vec3(*map(float, omega_end))
        h = ctypes.c_void_p()
        _check("rot_curve_create_ex",
               lib.rot_curve_create_ex(CURVE_KINDS[kind], _ptr(times), _ptr(keys),
                                       keys.shape[0], ctypes.byref(opt), ctypes.byref(h)))
        self._h = h
        self._lib = lib
        self.kind = kind
        self.n = keys.shape[0]

    def eval(self, t, omega=False, alpha=False, out=None):
        """Evaluate at times t ((m,) float64 array, best sorted; or a number).
        Returns q (m, 4), or a tuple (q, omega (m, 3), alpha (m, 3)) with the
        ones asked for: body angular velocity and acceleration."""
        if self._h is None:
            raise ValueError("curve is closed")
        scalar = np.isscalar(t)
        if scalar:
            t = np.array([float(t)])
        _need(t, "t", ())
        m = t.shape[0]
        q = _out(out, (m, 4))
        w = np.empty((m, 3)) if omega else None
        a = np.empty((m, 3)) if alpha else None
        _check("rot_curve_eval_n",
               self._lib.rot_curve_eval_n(self._h, _ptr(t), m, _ptr(q),
                                          _ptr(w) if omega else None,
                                          _ptr(a) if alpha else None))
        if scalar:
            q = q[0]
            w = w[0] if omega else None
            a = a[0] if alpha else None
        if not omega and not alpha:
            return q
        return (q,) + ((w,) if omega else ()) + ((a,) if alpha else ())

    __call__ = eval

    def close(self):
        if getattr(self, "_h", None) is not None:
            self._lib.rot_curve_free(self._h)
            self._h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()


# ---- smoothing ---------------------------------------------------------------

def kernel(width, name="box", sigma=None):
    """Kernel weights (width,) summing to 1: "box", "binomial", or
    "gaussian" (sigma in samples, default width / 6)."""
    lib = load()
    w = np.empty(int(width))
    if name == "box":
        st = lib.rot_smooth_kernel_box(width, _ptr(w))
    elif name == "binomial":
        st = lib.rot_smooth_kernel_binomial(width, _ptr(w))
    elif name == "gaussian":
        st = lib.rot_smooth_kernel_gaussian(width, float(sigma if sigma else width / 6.0), _ptr(w))
    else:
        raise ValueError("kernel must be box, binomial or gaussian")
    _check("rot_smooth_kernel_" + name, st)
    return w


def _weights(width, kernel_, sigma):
    if kernel_ is None or isinstance(kernel_, str):
        return kernel(width, kernel_ or "box", sigma)
    _need(kernel_, "kernel", ())
    if kernel_.shape[0] != width:
        raise ValueError("kernel weights must have length width")
    return kernel_


def smooth(q, width, method="quat", kernel="box", sigma=None, out=None):
    """Sliding-window smoothing of q (n, 4): out[k] is the `method` ("quat",
    "svd", "karcher") mean of q[k - width//2 .. k + width//2] with the kernel
    weights ("box", "binomial", "gaussian" or a (width,) array); windows are
    truncated and renormalised at the ends. out must not be q."""
    lib = load()
    _need(q, "q", (4,))
    w = _weights(width, kernel, sigma)
    res = _out(out, q.shape)
    if res is q or (res.ctypes.data == q.ctypes.data):
        raise ValueError("out must not be q (the library refuses overlapping arrays)")
    info = _SmoothInfo()
    st = lib.rot_smooth_ex(SMOOTH_METHODS[method], _ptr(q), q.shape[0], _ptr(w), width, None,
                           _ptr(res), ctypes.byref(info))
    _check("rot_smooth_ex", st, info.index if st != 0 and info.index < q.shape[0] else None)
    return res


class Smoother:
    """Streaming smoother: push samples one at a time, get each output
    width//2 samples later, flush at the end. The outputs are exactly those
    of smooth() on the whole sequence."""

    def __init__(self, width, method="quat", kernel="box", sigma=None):
        lib = load()
        w = _weights(width, kernel, sigma)
        h = ctypes.c_void_p()
        _check("rot_smoother_create",
               lib.rot_smoother_create(SMOOTH_METHODS[method], _ptr(w), width, None,
                                       ctypes.byref(h)))
        self._h, self._lib, self.width = h, lib, width

    def push(self, q):
        """Push one quaternion ((4,) float64); returns the (4,) output that
        became ready, or None."""
        _need(q, "q", (4,), allow_1d_quat=True)
        out = np.empty(4)
        n = ctypes.c_size_t(0)
        info = _SmoothInfo()
        _check("rot_smoother_push", self._lib.rot_smoother_push(
            self._h, _ptr(q), _ptr(out), ctypes.byref(n), ctypes.byref(info)), info.index)
        return out if n.value else None

    def flush(self):
        """The remaining outputs as a (k, 4) array; the smoother is reset."""
        out = np.empty((self.width // 2 + 1, 4))
        n = ctypes.c_size_t(0)
        info = _SmoothInfo()
        _check("rot_smoother_flush", self._lib.rot_smoother_flush(
            self._h, _ptr(out), ctypes.byref(n), ctypes.byref(info)), info.index)
        return out[: n.value]

    def close(self):
        if getattr(self, "_h", None) is not None:
            self._lib.rot_smoother_free(self._h)
            self._h = None

    def __del__(self):
        self.close()


# ---- means -----------------------------------------------------------------------

def mean(q, method="karcher", weights=None, tolerance=None, max_iterations=None,
         return_info=False):
    """The weighted mean rotation (4,) of q (n, 4): "karcher" (geodesic L2),
    "quat", "svd" (chordal), or "median" (geodesic L1). weights: None (equal)
    or an (n,) float64 array. With return_info, returns (mean, iterations,
    final_step)."""
    lib = load()
    _need(q, "q", (4,))
    if weights is not None:
        _need(weights, "weights", ())
        if weights.shape[0] != q.shape[0]:
            raise ValueError("weights must have length n")
    opt = _MeanOptions()
    _check("rot_mean_options_init",
           lib.rot_mean_options_init(ctypes.byref(opt), MEAN_OPTIONS_VERSION))
    if tolerance is not None:
        opt.tolerance = float(tolerance)
    if max_iterations is not None:
        opt.max_iterations = int(max_iterations)
    res = np.empty(4)
    info = _MeanInfo()
    _check("rot_mean_ex", lib.rot_mean_ex(MEAN_METHODS[method], _ptr(q),
                                          None if weights is None else _ptr(weights),
                                          q.shape[0], ctypes.byref(opt), _ptr(res),
                                          ctypes.byref(info)))
    if return_info:
        return res, info.iterations, info.final_step
    return res
