"""Loading librotkit, the C structs, the function signatures and the errors.

The library is the one bundled inside the package (librotkit.so next to
this file, put there by `pip install ./python`). ROTKIT_LIBRARY, when set,
names another file instead: it exists for the in-tree test of the
repository (ctest runs the suite against the build tree's library) and is
not needed after an install.
"""
import ctypes
import os
import operator
from typing import Dict, Iterable, Optional

import numpy as np

__all__ = ["RotkitError", "RotkitValueError", "RotkitTypeError", "UnknownNameError",
           "OutOfRangeError", "DegenerateError", "NotConvergedError", "RotkitMemoryError",
           "MissingFunctionError", "library_path", "version"]

# ---- status codes (rot_status in rotkit.h) ----------------------------------
OK, EINVAL, EDOM, ENOMEM, ENOCONV, EDEGENERATE, ERANGE, ENOTINIT = 0, -1, -2, -3, -4, -5, -6, -7
STATUS_NAMES = {OK: "ROT_OK", EINVAL: "ROT_EINVAL", EDOM: "ROT_EDOM", ENOMEM: "ROT_ENOMEM",
                ENOCONV: "ROT_ENOCONV", EDEGENERATE: "ROT_EDEGENERATE", ERANGE: "ROT_ERANGE",
                ENOTINIT: "ROT_ENOTINIT"}
SIZE_MAX = ctypes.c_size_t(-1).value


class RotkitError(Exception):
    """Base of every rotkit error. Attributes: status (the library's
    rot_status code, e.g. -2 for ROT_EDOM; None when the check was made in
    Python before any call), status_name, func (the C function or the
    Python check), index (the failing sample, or None)."""

    def __init__(self, message: str, status: Optional[int] = None,
                 index: Optional[int] = None, func: Optional[str] = None):
        super().__init__(message)
        self.status = status
        self.status_name = STATUS_NAMES.get(status) if status is not None else None
        self.index = index
        self.func = func


class RotkitValueError(RotkitError, ValueError):
    """A value the library (or the wrapper's own check) refused."""


class RotkitTypeError(RotkitError, TypeError):
    """An argument of the wrong type or shape class (e.g. a width of 5.5)."""


class UnknownNameError(RotkitValueError):
    """An unknown method/kind/... name; .choices lists the valid ones."""

    def __init__(self, what: str, value, choices: Iterable[str]):
        self.choices = sorted(choices)
        super().__init__("unknown %s %r: expected one of %s"
                         % (what, value, ", ".join(repr(c) for c in self.choices)),
                         status=EINVAL)


class OutOfRangeError(RotkitValueError):
    """Evaluation outside a curve's time range with extrapolate="raise"
    (scipy's behaviour); .index is the first offending time."""


class DegenerateError(RotkitValueError):
    """ROT_EDEGENERATE: the answer is not unique (e.g. a mean of rotations
    pi apart)."""


class NotConvergedError(RotkitValueError):
    """ROT_ENOCONV: an iteration did not converge."""


class RotkitMemoryError(RotkitError, MemoryError):
    """ROT_ENOMEM."""


class MissingFunctionError(RotkitError, NotImplementedError):
    """The loaded librotkit does not export a function this package binds
    (a library older than the package)."""


def library_path() -> str:
    """The path of the shared library this package loads."""
    env = os.environ.get("ROTKIT_LIBRARY")
    if env:
        return env
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "librotkit.so")


def _load():
    path = library_path()
    if not os.path.isfile(path):
        raise ImportError(
            "rotkit: the bundled C library %s is missing. Install the package with "
            "`pip install --no-index ./python` from the rotkit repository (it builds "
            "librotkit.so with CMake and puts it inside the package); for an in-tree test "
            "only, set ROTKIT_LIBRARY to a built librotkit.so." % path)
    try:
        return ctypes.CDLL(path)
    except OSError as e:
        raise ImportError("rotkit: cannot load %s: %s" % (path, e)) from e


lib = _load()

# ---- C structs -----------------------------------------------------------------
D, I, U, Z, P = ctypes.c_double, ctypes.c_int, ctypes.c_uint, ctypes.c_size_t, ctypes.c_void_p


class Vec3(ctypes.Structure):
    _fields_ = [("x", D), ("y", D), ("z", D)]


class CurveOptions(ctypes.Structure):  # ROT_CURVE_OPTIONS_VERSION 2
    _fields_ = [("version", U), ("end", I), ("omega_start", Vec3), ("omega_end", Vec3),
                ("tangent", I), ("extrapolate", I), ("periodic_tolerance", D),
                ("tension", D), ("continuity", D), ("bias", D), ("tcb", P)]


class PoseCurveOptions(ctypes.Structure):  # ROT_POSE_CURVE_OPTIONS_VERSION 2
    _fields_ = [("version", U), ("mode", I), ("translation", I), ("body_point", Vec3),
                ("rotation", CurveOptions), ("velocity_start", Vec3), ("velocity_end", Vec3)]


class SmoothOptions(ctypes.Structure):
    _fields_ = [("version", U), ("tolerance", D), ("max_iterations", I)]


class SmoothInfo(ctypes.Structure):
    _fields_ = [("index", Z), ("max_iterations", I)]


class MeanOptions(ctypes.Structure):
    _fields_ = [("version", U), ("tolerance", D), ("max_iterations", I), ("initial", P)]


class MeanInfo(ctypes.Structure):
    _fields_ = [("iterations", I), ("final_step", D)]


class TimedOptions(ctypes.Structure):
    _fields_ = [("version", U), ("kernel", I), ("sigma", D), ("max_gap", D),
                ("tolerance", D), ("max_iterations", I)]


class ExpOptions(ctypes.Structure):
    _fields_ = [("version", U), ("mode", I), ("max_gap", D)]


class StabilizeInfo(ctypes.Structure):
    _fields_ = [("max_correction", D), ("index", Z), ("n_limited", Z)]


class BSplineFitOptions(ctypes.Structure):  # ROT_BSPLINE_FIT_OPTIONS_VERSION 1
    _fields_ = [("version", U), ("lambda_", D), ("knots", P), ("n_knots", Z), ("loss", I),
                ("loss_scale", D), ("max_iterations", U), ("tolerance", D),
                ("extrapolate", I)]


class BSplineFitInfo(ctypes.Structure):
    _fields_ = [("iterations", U), ("converged", I), ("cost", D), ("rms_residual", D),
                ("max_residual", D), ("n_samples", Z), ("n_ctrl", Z)]


class PoseBSplineFitOptions(ctypes.Structure):  # ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION 1
    _fields_ = [("version", U), ("rotation", BSplineFitOptions), ("position_weight", D),
                ("position_lambda", D)]


class PoseBSplineFitInfo(ctypes.Structure):
    _fields_ = [("rotation", BSplineFitInfo), ("position_iterations", U),
                ("position_converged", I), ("position_cost", D), ("rms_position", D),
                ("max_position", D), ("cost", D), ("converged", I)]


# Options versions this package was written against (rotkit.h).
CURVE_OPTIONS_VERSION = 2
POSE_CURVE_OPTIONS_VERSION = 2
SMOOTH_OPTIONS_VERSION = 1
MEAN_OPTIONS_VERSION = 1
TIMED_OPTIONS_VERSION = 1
EXP_OPTIONS_VERSION = 1
BSPLINE_FIT_OPTIONS_VERSION = 1
POSE_BSPLINE_FIT_OPTIONS_VERSION = 1

# ---- signatures ----------------------------------------------------------------
# Every pointer is passed as an address (c_void_p): numpy arrays by
# arr.ctypes.data, structs by ctypes.addressof.
_SIGS = {
    "rot_version": (I, []), "rot_version_string": (ctypes.c_char_p, []),
    "rot_strerror": (ctypes.c_char_p, [I]),
    "rot_quat_mul": (None, [P, P, P]),
    "rot_quat_from_euler": (I, [P, I, I, P]), "rot_quat_to_euler": (I, [P, I, I, P, P]),
    "rot_quat_from_rotvec": (None, [P, P]), "rot_quat_to_rotvec": (None, [P, P]),
    "rot_quat_to_mat3": (None, [P, P]), "rot_quat_from_mat3": (I, [P, P]),
    "rot_quat_from_axis_angle": (I, [P, D, P]), "rot_quat_to_axis_angle": (I, [P, P, P]),
    "rot_quat_distance": (D, [P, P]), "rot_quat_rotate": (None, [P, P, P]),
    # batch conversions (src/convert_n.c)
    "rot_quat_from_rotvec_n": (I, [P, Z, P]), "rot_quat_to_rotvec_n": (I, [P, Z, P]),
    "rot_quat_to_mat3_n": (I, [P, Z, P]), "rot_quat_from_mat3_n": (I, [P, Z, P, P]),
    "rot_quat_mul_n": (I, [P, P, Z, P]), "rot_quat_rotate_n": (I, [P, P, Z, P]),
    "rot_slerp": (None, [P, P, D, P]), "rot_slerp_n": (I, [P, P, P, Z, P]),
    "rot_curve_options_init": (I, [P, U]),
    "rot_curve_create_ex": (I, [I, P, P, Z, P, P]),
    "rot_curve_create_hermite": (I, [P, P, P, P, Z, P, P]),
    "rot_curve_create_gltf": (I, [I, P, P, Z, P]),
    "rot_curve_tangents": (I, [I, P, P, Z, P, P, P]),
    "rot_curve_eval": (I, [P, D, P, P, P]),
    "rot_curve_eval_n": (I, [P, P, Z, P, P, P]),
    "rot_curve_free": (None, [P]), "rot_curve_key_count": (Z, [P]),
    "rot_curve_domain": (None, [P, P, P]), "rot_curve_get_kind": (I, [P]),
    "rot_pose_curve_options_init": (I, [P, U]),
    "rot_pose_curve_create_ex": (I, [I, P, P, Z, P, P]),
    "rot_pose_curve_eval_n": (I, [P, P, Z, P, P, P]),
    "rot_pose_curve_free": (None, [P]), "rot_pose_curve_domain": (None, [P, P, P]),
    "rot_pose_curve_key_count": (Z, [P]),
    "rot_smooth_options_init": (I, [P, U]),
    "rot_smooth_ex": (I, [I, P, Z, P, Z, P, P, P]),
    "rot_smooth_kernel_box": (I, [Z, P]), "rot_smooth_kernel_binomial": (I, [Z, P]),
    "rot_smooth_kernel_gaussian": (I, [Z, D, P]),
    "rot_smoother_create": (I, [I, P, Z, P, P]), "rot_smoother_free": (None, [P]),
    "rot_smoother_push": (I, [P, P, P, P, P]), "rot_smoother_flush": (I, [P, P, P, P]),
    "rot_smoother_reset": (None, [P]),
    "rot_timed_options_init": (I, [P, U]),
    "rot_smooth_timed": (I, [I, P, P, Z, D, P, P, P]),
    "rot_timed_smoother_create": (I, [I, D, Z, P, P]), "rot_timed_smoother_free": (None, [P]),
    "rot_timed_smoother_push": (I, [P, D, P, P, P, P, P]),
    "rot_timed_smoother_flush": (I, [P, P, P, P, P]),
    "rot_exp_options_init": (I, [P, U]),
    "rot_smooth_exp": (I, [P, P, Z, D, P, P]),
    "rot_exp_smoother_create": (I, [D, P, P]), "rot_exp_smoother_free": (None, [P]),
    "rot_exp_smoother_push": (I, [P, D, P, P]), "rot_exp_smoother_reset": (None, [P]),
    "rot_stabilize_bound": (I, [P, P, P, Z, D, D, P, P, P]),
    "rot_mean_options_init": (I, [P, U]),
    "rot_mean_ex": (I, [I, P, P, Z, P, P, P]),
    "rot_pose_smooth": (I, [I, P, Z, P, Z, P, P, P, P]),
    "rot_pose_smoother_create": (I, [I, P, Z, P, P, P]), "rot_pose_smoother_free": (None, [P]),
    "rot_pose_smoother_push": (I, [P, P, P, P, P]),
    "rot_pose_smoother_flush": (I, [P, P, P, P]),
    "rot_pose_smooth_timed": (I, [I, P, P, Z, D, P, P, P, P]),
    "rot_pose_smooth_exp": (I, [P, P, Z, D, P, P, P]),
    "rot_pose_mean": (I, [I, P, P, Z, P, P, P, P]),
    # issue 13 (B-splines, fitting); bound when the library exports them
    "rot_bspline_create_uniform": (I, [D, D, P, Z, P]),
    "rot_bspline_create": (I, [P, Z, P, P]),
    "rot_bspline_eval": (I, [P, D, P, P, P]),
    "rot_bspline_eval_n": (I, [P, P, Z, P, P, P]),
    "rot_bspline_jacobian": (I, [P, D, P, P, P, P]),
    "rot_bspline_free": (None, [P]), "rot_bspline_domain": (None, [P, P, P]),
    "rot_bspline_control_count": (Z, [P]),
    "rot_bspline_get_control": (I, [P, P]), "rot_bspline_get_knots": (I, [P, P]),
    "rot_bspline_set_extrapolate": (I, [P, I]),
    "rot_bspline_fit_options_init": (I, [P, U]),
    "rot_bspline_fit": (I, [P, P, P, Z, D, P, P, P]),
    "rot_pose_bspline_create_uniform": (I, [D, D, P, Z, I, P]),
    "rot_pose_bspline_create": (I, [P, Z, P, I, P]),
    "rot_pose_bspline_eval_n": (I, [P, P, Z, P, P]),
    "rot_pose_bspline_jacobian": (I, [P, D, P, P, P, P]),
    "rot_pose_bspline_free": (None, [P]), "rot_pose_bspline_domain": (None, [P, P, P]),
    "rot_pose_bspline_control_count": (Z, [P]), "rot_pose_bspline_get_mode": (I, [P]),
    "rot_pose_bspline_get_control": (I, [P, P]), "rot_pose_bspline_get_knots": (I, [P, P]),
    "rot_pose_bspline_set_extrapolate": (I, [P, I]),
    "rot_pose_bspline_fit_options_init": (I, [P, U]),
    "rot_pose_bspline_fit": (I, [P, P, P, Z, D, I, P, P, P]),
    # SE(3) adjoint and Jacobians (void: NaN matrices for bad input)
    "rot_se3_adjoint": (None, [P, P]),
    "rot_se3_jacobian_left": (None, [P, P]), "rot_se3_jacobian_right": (None, [P, P]),
    "rot_se3_jacobian_left_inverse": (None, [P, P]),
    "rot_se3_jacobian_right_inverse": (None, [P, P]),
    "rot_se3_adjoint_n": (I, [P, Z, P]),
    "rot_se3_jacobian_n": (I, [I, P, Z, P]),
    # alignment
    "rot_align_vectors": (I, [P, P, P, Z, P, P, P]),
    "rot_align_umeyama": (I, [P, P, P, Z, I, P, P, P]),
}

_funcs: Dict[str, object] = {}
for _name, (_res, _args) in _SIGS.items():
    try:
        _f = getattr(lib, _name)
    except AttributeError:
        continue
    _f.restype = _res
    _f.argtypes = _args
    _funcs[_name] = _f


def has(name: str) -> bool:
    """Whether the loaded library exports `name`."""
    return name in _funcs


def fn(name: str):
    """The bound C function, or MissingFunctionError."""
    try:
        return _funcs[name]
    except KeyError:
        raise MissingFunctionError(
            "%s is not exported by the loaded librotkit (%s, version %s): the library is "
            "older than this package" % (name, library_path(), version()),
            func=name) from None


def version() -> str:
    """The C library's version string."""
    return lib.rot_version_string().decode()


def strerror(status: int) -> str:
    return lib.rot_strerror(status).decode()


_STATUS_CLASS = {ENOMEM: RotkitMemoryError, EDEGENERATE: DegenerateError,
                 ENOCONV: NotConvergedError}


def error(func: str, status: int, index: Optional[int] = None, what: str = "sample",
          detail: str = "") -> RotkitError:
    cls = _STATUS_CLASS.get(status, RotkitValueError)
    msg = "%s: %s [%s]" % (func, strerror(status), STATUS_NAMES.get(status, str(status)))
    if index is not None:
        msg += " at %s %d" % (what, index)
    if detail:
        msg += ": " + detail
    return cls(msg, status=status, index=index, func=func)


def check(func: str, status: int, index: Optional[int] = None, what: str = "sample",
          detail: str = "") -> None:
    if status != OK:
        raise error(func, status, index, what, detail)


def addr(obj) -> int:
    """The address of a ctypes object or a numpy array (None -> NULL)."""
    if obj is None:
        return None
    if isinstance(obj, np.ndarray):
        return obj.ctypes.data
    return ctypes.addressof(obj)


def options(cls, init: str, version_: int):
    o = cls()
    check(init, fn(init)(ctypes.addressof(o), version_))
    return o


def choice(what: str, value, table: Dict[str, int]) -> int:
    """table[value] for a name (case-insensitive, '_' same as '-'), else
    UnknownNameError listing the valid names."""
    if isinstance(value, str):
        key = value.lower().replace("_", "-")
        if key in table:
            return table[key]
    raise UnknownNameError(what, value, table.keys())


def count(value, name: str, minimum: int = 0) -> int:
    """An integer argument: ints, numpy integers, and floats with an
    integral value (5.0) are accepted; 5.5 or "5" raise RotkitTypeError."""
    if isinstance(value, (bool, np.bool_)):
        raise RotkitTypeError("%s must be an integer, got %r" % (name, value), func=name)
    try:
        v = operator.index(value)
    except TypeError:
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            v = int(value)
        else:
            raise RotkitTypeError("%s must be an integer, got %r" % (name, value),
                                  func=name) from None
    if v < minimum:
        raise RotkitValueError("%s must be >= %d, got %d" % (name, minimum, v), status=EINVAL,
                               func=name)
    return v


def real(value, name: str) -> float:
    """A real scalar (Python number, numpy scalar or 0-d array)."""
    a = np.asarray(value)
    if a.ndim != 0 or a.dtype.kind not in "biuf":
        raise RotkitTypeError("%s must be a real number, got %r" % (name, value), func=name)
    return float(a)
