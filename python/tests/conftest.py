"""The suite runs against the installed package, or in-tree with
PYTHONPATH=python and ROTKIT_LIBRARY=build/librotkit.so (ctest does this)."""
import ctypes
import os

import numpy as np
import pytest

import rotkit
from rotkit import _lib

DATA = os.environ.get("ROTKIT_DATA_FR1") or os.path.join(
    os.path.dirname(__file__), "..", "..", "examples", "data", "tum-fr1-xyz")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_quats(rng, n):
    """Uniform random rotations (Shoemake's subgroup algorithm), w >= 0."""
    u1, u2, u3 = rng.random((3, n))
    q = np.stack([np.sqrt(1 - u1) * np.sin(2 * np.pi * u2), np.sqrt(1 - u1) * np.cos(2 * np.pi * u2),
                  np.sqrt(u1) * np.sin(2 * np.pi * u3), np.sqrt(u1) * np.cos(2 * np.pi * u3)], axis=1)
    return q * np.where(q[:, 3:] < 0, -1, 1)


def walk(rng, n, step=0.05):
    """A smooth-ish random walk of rotations (consecutive steps ~ step rad)."""
    rv = np.cumsum(rng.normal(0, step, (n, 3)), axis=0)
    return rotkit.from_rotvec(rv)


def angle(a, b):
    return rotkit.distance(a, b)


class Q(ctypes.Structure):
    _fields_ = [(c, ctypes.c_double) for c in "xyzw"]


def c_call(name, restype, *args):
    """Call a C function directly (the library's own result per element)."""
    f = getattr(_lib.lib, name)
    f.restype = restype
    return f(*args)
