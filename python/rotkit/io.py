"""Trajectory files: TUM, EuRoC and CSV, with the rules of the rotkit command
(examples/rotkit/trajio.h).

  TUM    "timestamp tx ty tz qx qy qz qw", whitespace separated, seconds;
         further columns are ignored.
  EuRoC  "timestamp_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z, ..." (comma
         separated, scalar FIRST, integer nanoseconds kept as int64).
  CSV    comma separated, seconds: "t,qx,qy,qz,qw" without a header; with
         one (a first data line whose first field is not a number) the
         columns are found by name, case-insensitive, quotes and spaces
         ignored: t | time | timestamp, qx qy qz qw | q_x ..., optionally
         x y z | tx ty tz | px py pz | p_x p_y p_z; other columns ignored.
Empty lines and lines starting with '#' are skipped. A malformed line (wrong
field count, a non-number, NaN/Inf, a zero quaternion, a timestamp before
the previous one) raises TrajectoryFormatError("FILE:LINE: what"). A
timestamp equal to the previous one follows duplicates=: "error" (default),
"first", "last", or "mean" (the sign-aligned quaternion mean and mean
position of the run, rot_pose_mean QUAT, at the run's first time).
Quaternions are returned normalised, in (x, y, z, w) order whatever the
file's order.
"""
import re
from typing import NamedTuple, Optional

import numpy as np

from ._lib import EDOM, RotkitValueError

__all__ = ["Trajectory", "TrajectoryFormatError", "read_tum", "read_euroc", "read_csv",
           "read", "write_tum", "write_euroc", "write_csv", "write"]

FORMATS = ("tum", "euroc", "csv")
DUPLICATES = ("error", "first", "last", "mean")
# strtod's decimal syntax (what the command accepts), without hex floats
_NUM = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\Z")
_NONFINITE = re.compile(r"[+-]?(?:nan(?:\(\w*\))?|inf(?:inity)?)\Z", re.I)
_NS = re.compile(r"\+?\d+\Z")
_ROLES = {"t": 0, "time": 0, "timestamp": 0, "qx": 1, "q_x": 1, "qy": 2, "q_y": 2, "qz": 3,
          "q_z": 3, "qw": 4, "q_w": 4, "x": 5, "tx": 5, "px": 5, "p_x": 5, "y": 6, "ty": 6,
          "py": 6, "p_y": 6, "z": 7, "tz": 7, "pz": 7, "p_z": 7}
_ROLE_NAMES = ["t", "qx", "qy", "qz", "qw", "x", "y", "z"]
_CSV_EXPECTED = ("t (or time, timestamp), qx, qy, qz, qw (or q_x ... q_w; any order), "
                 "optionally x, y, z (or tx ty tz, px py pz, p_x p_y p_z)")


class TrajectoryFormatError(RotkitValueError):
    """A malformed trajectory file; .path and .line say where."""

    def __init__(self, path, line, what):
        self.path, self.line = path, line
        super().__init__("%s:%d: %s" % (path, line, what), status=EDOM, index=line)


class Trajectory(NamedTuple):
    """t: (n,) float64 seconds as in the file (EuRoC: t_ns * 1e-9);
    t_ns: (n,) int64 nanoseconds for EuRoC files, else None; q: (n, 4)
    unit quaternions (x, y, z, w); p: (n, 3) positions (zeros for CSV
    files without them)."""
    t: np.ndarray
    q: np.ndarray
    p: np.ndarray
    t_ns: Optional[np.ndarray] = None


def _number(tok, what, path, line):
    if _NUM.match(tok):
        return float(tok)
    if _NONFINITE.match(tok):
        raise TrajectoryFormatError(path, line, "%s is NaN or infinite: '%s'" % (what, tok))
    raise TrajectoryFormatError(path, line, "%s is not a number: '%s'" % (what, tok[:40]))


def _csv_header(fields, path, line):
    col = [-1] * 8
    for i, f in enumerate(fields):
        s = f
        if len(s) >= 2 and s[0] == '"' and s[-1] == '"':
            s = s[1:-1].strip()
        role = _ROLES.get(s.lower())
        if role is None:
            continue
        if col[role] >= 0:
            raise TrajectoryFormatError(path, line, "CSV header names the column %s twice "
                                        "(columns %d and %d)" % (_ROLE_NAMES[role],
                                                                 col[role] + 1, i + 1))
        col[role] = i
    npos = sum(c >= 0 for c in col[5:])
    missing = [_ROLE_NAMES[k] for k in range(8) if col[k] < 0 and (k <= 4 or npos)]
    if missing and (any(col[k] < 0 for k in range(5)) or npos not in (0, 3)):
        raise TrajectoryFormatError(path, line, "CSV header '%s' lacks %s; expected the "
                                    "columns %s" % (",".join(fields)[:200], " ".join(missing),
                                                    _CSV_EXPECTED))
    return col


def read(path, fmt: str, duplicates: str = "error") -> Trajectory:
    """Read a trajectory file (fmt "tum", "euroc" or "csv"); see the module
    notes for the rules. A file with no samples raises."""
    from ._lib import UnknownNameError
    if fmt not in FORMATS:
        raise UnknownNameError("trajectory format", fmt, FORMATS)
    if duplicates not in DUPLICATES:
        raise UnknownNameError("duplicates policy", duplicates, DUPLICATES)
    ts, tns, qs, ps, lines = [], [], [], [], []
    header = None
    seen_data = False
    with open(path, "r", encoding="utf-8", errors="surrogateescape") as f:
        for ln, raw in enumerate(f, 1):
            s = raw.rstrip("\r\n").strip(" \t\v\f")
            if not s or s[0] == "#":
                continue
            fields = s.split() if fmt == "tum" else [x.strip(" \t\v\f") for x in s.split(",")]
            if not seen_data and fmt == "csv" and not (_NUM.match(fields[0]) or
                                                       _NONFINITE.match(fields[0])):
                seen_data = True
                header = _csv_header(fields, path, ln)
                hdr_n, hdr_line = len(fields), ln
                continue
            seen_data = True
            if fmt == "csv":
                need = hdr_n if header else 5
                if len(fields) != need:
                    where = ("as the header on line %d" % hdr_line) if header else "t,qx,qy,qz,qw"
                    raise TrajectoryFormatError(path, ln, "expected %d fields (%s), found %d"
                                                % (need, where, len(fields)))
                cols = header or [0, 1, 2, 3, 4, -1, -1, -1]
            else:
                if len(fields) < 8:
                    layout = ("timestamp tx ty tz qx qy qz qw" if fmt == "tum" else
                              "timestamp_ns,p_x,p_y,p_z,q_w,q_x,q_y,q_z,...")
                    hint = (" (comma-separated: try the euroc or csv format)"
                            if fmt == "tum" and "," in s else "")
                    raise TrajectoryFormatError(path, ln, "expected at least 8 fields (%s), "
                                                "found %d%s" % (layout, len(fields), hint))
                cols = ([0, 4, 5, 6, 7, 1, 2, 3] if fmt == "tum" else [0, 5, 6, 7, 4, 1, 2, 3])
            tok = fields[cols[0]]
            if fmt == "euroc":
                if not _NS.match(tok) or int(tok) > 2 ** 63 - 1:
                    seconds = " (seconds? the tum and csv formats read seconds)" \
                        if _NUM.match(tok) else ""
                    raise TrajectoryFormatError(path, ln, "timestamp is not a non-negative "
                                                "integer number of nanoseconds: '%s'%s"
                                                % (tok[:40], seconds))
                tv = int(tok)
            else:
                tv = _number(tok, "timestamp", path, ln)
            names = (_ROLE_NAMES[1:5] if fmt == "csv" else
                     ["qx", "qy", "qz", "qw"] if fmt == "tum" else ["q_x", "q_y", "q_z", "q_w"])
            q = [_number(fields[cols[1 + k]], names[k], path, ln) for k in range(4)]
            pnames = ["tx", "ty", "tz"] if fmt == "tum" else ["p_x", "p_y", "p_z"] \
                if fmt == "euroc" else ["x", "y", "z"]
            p = [_number(fields[cols[5 + k]], pnames[k], path, ln) if cols[5 + k] >= 0 else 0.0
                 for k in range(3)]
            nq = float(np.linalg.norm(q))
            if nq == 0:
                raise TrajectoryFormatError(path, ln, "zero quaternion (not a rotation)")
            prev = (tns if fmt == "euroc" else ts)
            if prev:
                if tv < prev[-1]:
                    raise TrajectoryFormatError(path, ln, "timestamps not increasing: %s comes "
                                                "after a later one (line %d)" % (tok, lines[-1]))
                if tv == prev[-1] and duplicates == "error":
                    raise TrajectoryFormatError(path, ln, "duplicate timestamp %s (also on %s:%d)"
                                                "; duplicates='first', 'last' or 'mean' keeps "
                                                "one pose per time" % (tok, path, lines[-1]))
            (tns if fmt == "euroc" else ts).append(tv)
            qs.append(q)
            ps.append(p)
            lines.append(ln)
    if not lines:
        raise TrajectoryFormatError(path, 0, "no samples")
    q = np.array(qs)
    q /= np.linalg.norm(q, axis=1)[:, None]
    p = np.array(ps, dtype=np.float64).reshape(-1, 3)
    if fmt == "euroc":
        t_ns = np.array(tns, dtype=np.int64)
        key = t_ns
    else:
        t_ns = None
        key = np.array(ts, dtype=np.float64)
    if duplicates != "error" and key.shape[0] > 1:
        starts = np.flatnonzero(np.concatenate([[True], key[1:] != key[:-1]]))
        if starts.shape[0] != key.shape[0]:
            ends = np.concatenate([starts[1:], [key.shape[0]]])
            if duplicates == "first":
                pick = starts
            elif duplicates == "last":
                pick = ends - 1
            else:
                from .smoothing import pose_mean
                pick = starts
                q, p = q.copy(), p.copy()
                for s0, e0 in zip(starts, ends):
                    if e0 - s0 > 1:
                        q[s0], p[s0] = pose_mean(q[s0:e0], p[s0:e0], "quat")
            key, q, p = key[pick], q[pick], p[pick]
            if t_ns is not None:
                t_ns = key
    t = t_ns * 1e-9 if t_ns is not None else key
    return Trajectory(np.asarray(t, dtype=np.float64), np.ascontiguousarray(q),
                      np.ascontiguousarray(p), t_ns)


def read_tum(path, duplicates: str = "error") -> Trajectory:
    return read(path, "tum", duplicates)


def read_euroc(path, duplicates: str = "error") -> Trajectory:
    return read(path, "euroc", duplicates)


def read_csv(path, duplicates: str = "error") -> Trajectory:
    return read(path, "csv", duplicates)


def _g(x: float) -> str:
    """Shortest text that reads back to the same double (no "-0")."""
    x = float(x)
    if x == 0:
        return "0"
    return repr(x) if "e" in repr(x) or len(repr(x)) <= len("%.17g" % x) else "%.17g" % x


def write(path, fmt: str, t, q, p=None, t_ns=None) -> None:
    """Write a trajectory in the command's output layout: TUM with a '#'
    header comment, EuRoC and CSV with a header line. EuRoC timestamps are
    t_ns (int64, written exactly) or round(t * 1e9); CSV files get x, y, z
    columns only when p is given. Numbers are written with the fewest
    digits that read back to the same double."""
    from ._arrays import quats, times, vecs
    from ._lib import UnknownNameError
    if fmt not in FORMATS:
        raise UnknownNameError("trajectory format", fmt, FORMATS)
    Q, _ = quats(q, "q")
    n = Q.shape[0]
    P = np.zeros((n, 3)) if p is None else vecs(p, "p", n)[0]
    if fmt == "euroc":
        if t_ns is None:
            T, _ = times(t, "t", n)
            t_ns = np.round(T * 1e9).astype(np.int64)
        stamps = [str(int(v)) for v in np.asarray(t_ns, dtype=np.int64)]
    else:
        T, _ = times(t, "t", n)
        stamps = [_g(v) for v in T]
    with open(path, "w") as f:
        if fmt == "tum":
            f.write("# timestamp tx ty tz qx qy qz qw\n")
        elif fmt == "euroc":
            f.write("#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w [],q_x [],q_y [],q_z []\n")
        else:
            f.write("t,x,y,z,qx,qy,qz,qw\n" if p is not None else "t,qx,qy,qz,qw\n")
        for i in range(n):
            x, y, z, w = (_g(v) for v in Q[i])
            px, py, pz = (_g(v) for v in P[i])
            if fmt == "tum":
                row = [stamps[i], px, py, pz, x, y, z, w]
            elif fmt == "euroc":
                row = [stamps[i], px, py, pz, w, x, y, z]
            else:
                row = [stamps[i]] + ([px, py, pz] if p is not None else []) + [x, y, z, w]
            f.write((" " if fmt == "tum" else ",").join(row) + "\n")


def write_tum(path, t, q, p=None) -> None:
    write(path, "tum", t, q, p)


def write_euroc(path, t_ns, q, p=None) -> None:
    write(path, "euroc", None, q, p, t_ns=t_ns)


def write_csv(path, t, q, p=None) -> None:
    write(path, "csv", t, q, p)
