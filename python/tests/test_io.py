import os

import numpy as np
import pytest

import rotkit
from rotkit import io
from conftest import DATA, walk

FR1 = os.path.join(DATA, "groundtruth.txt")


@pytest.mark.skipif(not os.path.exists(FR1), reason="TUM fr1/xyz data missing")
def test_tum_reader_matches_loadtxt():
    tr = io.read_tum(FR1)
    raw = np.loadtxt(FR1)
    assert np.array_equal(tr.t, raw[:, 0])
    assert np.allclose(tr.q, raw[:, 4:8] / np.linalg.norm(raw[:, 4:8], axis=1)[:, None], atol=0)
    assert np.array_equal(tr.p, raw[:, 1:4]) and tr.t_ns is None


@pytest.mark.parametrize("fmt", ["tum", "euroc", "csv"])
def test_round_trip(tmp_path, fmt):
    rng = np.random.default_rng(4)
    q = rotkit.canonical(walk(rng, 50))
    p = rng.normal(size=(50, 3))
    path = str(tmp_path / ("traj." + fmt))
    if fmt == "euroc":
        t_ns = 1403636579763555584 + np.arange(50, dtype=np.int64) * 5000000 + 1
        io.write_euroc(path, t_ns, q, p)
        tr = io.read_euroc(path)
        assert tr.t_ns.dtype == np.int64 and np.array_equal(tr.t_ns, t_ns)  # exact, beyond 2^53
    else:
        t = 1305031102.1 + np.arange(50) * 0.01
        io.write(path, fmt, t, q, p)
        tr = io.read(path, fmt)
        assert np.array_equal(tr.t, t)
    assert np.allclose(tr.q, q, atol=2e-16) and np.array_equal(tr.p, p)


def test_csv_header_by_name_and_errors(tmp_path):
    path = tmp_path / "a.csv"
    path.write_text("# comment\n\n \"Time\", qw, qx, qy, qz, extra\n0.5, 1, 0, 0, 0, 7\n1.5,0,0,0,2,9\n")
    tr = io.read_csv(str(path))
    assert np.array_equal(tr.t, [0.5, 1.5]) and np.array_equal(tr.q, [[0, 0, 0, 1], [0, 0, 1, 0]])
    bad = tmp_path / "b.csv"
    bad.write_text("t,qx,qy,qw\n0,0,0,1\n")
    with pytest.raises(io.TrajectoryFormatError, match="lacks qz"):
        io.read_csv(str(bad))
    nan = tmp_path / "c.csv"
    nan.write_text("0,0,0,0,1\n1,nan,0,0,1\n")
    with pytest.raises(io.TrajectoryFormatError) as e:
        io.read_csv(str(nan))
    assert e.value.line == 2 and "NaN" in str(e.value)
    zero = tmp_path / "d.csv"
    zero.write_text("0,0,0,0,0\n")
    with pytest.raises(io.TrajectoryFormatError, match="zero quaternion"):
        io.read_csv(str(zero))
    back = tmp_path / "e.txt"
    back.write_text("1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n")
    with pytest.raises(io.TrajectoryFormatError, match="not increasing"):
        io.read_tum(str(back))
    sec = tmp_path / "f.csv"
    sec.write_text("1.5,0,0,0,1,0,0,0\n")
    with pytest.raises(io.TrajectoryFormatError, match="seconds"):
        io.read_euroc(str(sec))


def test_duplicates_policy(tmp_path):
    path = tmp_path / "dup.txt"
    path.write_text("0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n1 3 0 0 0 0 0.6 0.8\n2 0 0 0 0 0 0 1\n")
    with pytest.raises(io.TrajectoryFormatError, match="duplicate timestamp 1"):
        io.read_tum(str(path))
    first = io.read_tum(str(path), "first")
    last = io.read_tum(str(path), "last")
    mean = io.read_tum(str(path), "mean")
    assert np.array_equal(first.t, [0, 1, 2]) and first.p[1, 0] == 1 and last.p[1, 0] == 3
    assert mean.p[1, 0] == 2.0
    # the QUAT mean of two rotations: the normalised sum = their slerp midpoint
    path.write_text("0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n1 3 0 0 0 0 0.6 0.8\n")
    m = io.read_tum(str(path), "mean")
    assert rotkit.distance(m.q[1], rotkit.slerp([0, 0, 0, 1.0], [0, 0, 0.6, 0.8], 0.5)) < 1e-15
    with pytest.raises(rotkit.UnknownNameError, match="'last'"):
        io.read_tum(str(path), "median")


@pytest.mark.skipif(not os.path.exists(os.path.join(os.path.dirname(__file__), "..", "..", "tests",
                                                    "data", "fr1xyz_dups_gap.txt")),
                    reason="no dups file")
def test_recorded_file_with_repeated_lines():
    path = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "fr1xyz_dups_gap.txt")
    with pytest.raises(io.TrajectoryFormatError, match="duplicate"):
        io.read_tum(path)
    tr = io.read_tum(path, "first")
    assert (np.diff(tr.t) > 0).all()
