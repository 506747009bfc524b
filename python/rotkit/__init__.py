"""rotkit -- interpolation and smoothing of 3-D rotations, over numpy arrays.

Pure Python over the C library's ABI (ctypes); the library (librotkit.so)
is bundled inside this package by `pip install ./python`.

Conventions:
  * quaternions are (x, y, z, w), scalar LAST (scipy's Rotation.as_quat(),
    TUM's column order); arrays of them are (n, 4) float64; a single one
    is (4,). Inputs may be anything array-like (lists, float32, strided
    views: converted once to float64 C-contiguous, no copy when they
    already are) or objects with as_quat() (scipy Rotation).
  * times are 1-D float64 arrays in any unit (rates are per that unit).
  * errors: RotkitError subclasses of ValueError / TypeError with
    .status (the rot_status code), .index (the failing sample, key or
    time, when there is one); unknown names raise UnknownNameError
    listing the valid ones; curves raise OutOfRangeError outside their
    domain unless extrapolate= says otherwise (scipy's default).
  * output signs: slerp, curves and B-splines are continuous in t; means,
    smoothers, conversions and alignments return the canonical sign
    (w >= 0). canonical() and
    make_continuous() convert between the two.
"""
from ._lib import (DegenerateError, MissingFunctionError, NotConvergedError, OutOfRangeError,
                   RotkitError, RotkitMemoryError, RotkitTypeError, RotkitValueError,
                   UnknownNameError, library_path, version)
from .core import (as_axis_angle, as_euler, as_matrix, as_rotvec, canonical, distance,
                   from_axis_angle, from_euler, from_matrix, from_rotvec, make_continuous,
                   normalize, quat_apply, quat_inv, quat_mul)
from .interp import Curve, PoseCurve, slerp, tangents
from .smoothing import (ExpSmoother, PoseSmoother, Smoother, TimedSmoother, kernel, mean,
                        pose_mean, pose_smooth, pose_smooth_exp, pose_smooth_timed, smooth,
                        smooth_exp, smooth_timed, stabilize)
from .bspline import BSpline, PoseBSpline, bspline_fit, pose_bspline_fit
from .se3 import (se3_adjoint, se3_jacobian_left, se3_jacobian_left_inverse, se3_jacobian_right,
                  se3_jacobian_right_inverse)
from .align import align_vectors, umeyama
from . import io

__version__ = "0.3.0"
