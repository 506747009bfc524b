"""rotkit_build -- an in-tree PEP 517 build backend in plain Python.

pip calls build_wheel(); it configures and builds the C library with CMake
(the repository is the parent directory of python/, or $ROTKIT_SOURCE_DIR),
copies the shared library into the package directory of the wheel
(rotkit/librotkit.so) and writes the wheel (a zip with a .dist-info
folder, PEP 427) by hand: no setuptools, no wheel package, nothing
downloaded. Environment: CMAKE (the cmake program, default "cmake"),
CMAKE_BUILD_PARALLEL_LEVEL (default 2), ROTKIT_CMAKE_ARGS (extra -D...).
"""
import base64
import glob
import hashlib
import os
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import zipfile

NAME = "rotkit"
VERSION = "0.3.0"
HERE = os.path.dirname(os.path.abspath(__file__))
PKG_ROOT = os.path.dirname(HERE)  # python/
LIB_NAME = "librotkit.so"

METADATA = """Metadata-Version: 2.1
Name: rotkit
Version: {v}
Summary: Interpolation and smoothing of 3-D rotations (Python bindings of the rotkit C library)
Requires-Python: >=3.8
Requires-Dist: numpy
""".format(v=VERSION)


def _tag():
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "py3-none-" + plat


def _wheel_text():
    return ("Wheel-Version: 1.0\nGenerator: rotkit_build\nRoot-Is-Purelib: false\n"
            "Tag: %s\n" % _tag())


def _source_dir():
    src = os.environ.get("ROTKIT_SOURCE_DIR") or os.path.dirname(PKG_ROOT)
    if not os.path.isfile(os.path.join(src, "CMakeLists.txt")) or \
            not os.path.isfile(os.path.join(src, "include", "rotkit.h")):
        raise RuntimeError(
            "rotkit_build: the rotkit C sources are not at %s (python/ must stay inside the "
            "repository, or set ROTKIT_SOURCE_DIR)" % src)
    return src


def _build_library(tmp):
    cmake = os.environ.get("CMAKE", "cmake")
    build = os.path.join(tmp, "cmake-build")
    args = [cmake, "-S", _source_dir(), "-B", build, "-DCMAKE_BUILD_TYPE=Release",
            "-DROTKIT_BUILD_TESTS=OFF", "-DROTKIT_BUILD_EXAMPLES=OFF",
            "-DROTKIT_BUILD_BENCH=OFF", "-DROTKIT_INSTALL=OFF"]
    args += shlex.split(os.environ.get("ROTKIT_CMAKE_ARGS", ""))
    env = dict(os.environ)
    env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", "2")
    for cmd in (args, [cmake, "--build", build, "--target", "rotkit"]):
        print("rotkit_build: " + " ".join(cmd), file=sys.stderr)
        # CMake's output goes to stderr: pip shows it with -v, and a wheel
        # builder's stdout must stay clean
        subprocess.run(cmd, check=True, env=env, stdout=sys.stderr)
    libs = [p for p in glob.glob(os.path.join(build, "librotkit.so*"))
            if os.path.isfile(p) and not os.path.islink(p)]
    if len(libs) != 1:
        raise RuntimeError("rotkit_build: expected one built librotkit.so, found %r" % libs)
    return libs[0]


def _record_line(arc, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (arc, digest, len(data))


def _dist_info():
    return "%s-%s.dist-info" % (NAME, VERSION)


def _package_files():
    """(archive name, bytes) of the package's Python modules."""
    out = []
    pkg = os.path.join(PKG_ROOT, NAME)
    for name in sorted(os.listdir(pkg)):
        if name.endswith(".py") or name == "py.typed":
            with open(os.path.join(pkg, name), "rb") as f:
                out.append(("%s/%s" % (NAME, name), f.read()))
    return out


# ---- PEP 517 hooks ----------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    d = os.path.join(metadata_directory, _dist_info())
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "METADATA"), "w") as f:
        f.write(METADATA)
    with open(os.path.join(d, "WHEEL"), "w") as f:
        f.write(_wheel_text())
    return _dist_info()


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    tmp = tempfile.mkdtemp(prefix="rotkit-build-")
    try:
        lib = _build_library(tmp)
        files = _package_files()
        with open(lib, "rb") as f:
            files.append(("%s/%s" % (NAME, LIB_NAME), f.read()))
        di = _dist_info()
        files.append((di + "/METADATA", METADATA.encode()))
        files.append((di + "/WHEEL", _wheel_text().encode()))
        files.append((di + "/top_level.txt", (NAME + "\n").encode()))
        record = [_record_line(a, d) for a, d in files] + [di + "/RECORD,,"]
        files.append((di + "/RECORD", ("\n".join(record) + "\n").encode()))
        wheel_name = "%s-%s-%s.whl" % (NAME, VERSION, _tag())
        path = os.path.join(wheel_directory, wheel_name)
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for arc, data in files:
                info = zipfile.ZipInfo(arc, date_time=(2020, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_DEFLATED
                # rw-r--r--, and rwxr-xr-x for the shared library
                mode = 0o755 if arc.endswith(".so") else 0o644
                info.external_attr = (0o100000 | mode) << 16
                z.writestr(info, data)
        return wheel_name
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def build_sdist(sdist_directory, config_settings=None):
    raise RuntimeError("rotkit_build: no sdist; install from the repository with "
                       "`pip install ./python`")
