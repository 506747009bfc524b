"""ctypes smoke test: load the shared library and call rot_quat_mul on plain
data (no numpy). Usage: python3 ffi_smoke.py path/to/librotkit.so"""
import ctypes
import math
import sys


class Quat(ctypes.Structure):
    _fields_ = [("x", ctypes.c_double), ("y", ctypes.c_double),
                ("z", ctypes.c_double), ("w", ctypes.c_double)]


def main():
    lib = ctypes.CDLL(sys.argv[1])
    lib.rot_quat_mul.argtypes = [ctypes.POINTER(Quat)] * 3
    lib.rot_quat_mul.restype = None
    lib.rot_version.restype = ctypes.c_int
    lib.rot_strerror.argtypes = [ctypes.c_int]
    lib.rot_strerror.restype = ctypes.c_char_p

    # 90 degrees about z, then 90 degrees about x: a*b with b applied first.
    h = math.sqrt(0.5)
    a = Quat(h, 0.0, 0.0, h)   # Rx(90)
    b = Quat(0.0, 0.0, h, h)   # Rz(90)
    out = Quat()
    lib.rot_quat_mul(ctypes.byref(a), ctypes.byref(b), ctypes.byref(out))
    # Closed form: Rx(90) Rz(90) = (0.5, -0.5, 0.5, 0.5)
    expect = (0.5, -0.5, 0.5, 0.5)
    got = (out.x, out.y, out.z, out.w)
    err = max(abs(g - e) for g, e in zip(got, expect))
    assert err < 1e-15, (got, expect)
    assert lib.rot_version() >= 100, lib.rot_version()
    assert lib.rot_strerror(0) == b"success"
    print("ffi smoke: rot_quat_mul ok, version", lib.rot_version())


if __name__ == "__main__":
    main()
