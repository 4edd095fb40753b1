"""read_log over every format GLM reads: the real logs, and .dat/JSON/CSV written by
`glm convert`."""

import subprocess

import numpy as np
import pytest

import glm_lines as g
from conftest import DATA


def scans(path, limit=None, **kw):
    out = []
    for s in g.read_log(path, **kw):
        out.append(s)
        if limit and len(out) >= limit:
            break
    return out


def test_carmen(csail):
    r = g.read_log(csail)
    assert r.format == "CARMEN" or "carmen" in r.format.lower()
    ss = scans(csail, 50)
    assert [s.index for s in ss] == list(range(50))
    s = ss[0]
    assert s.ranges.dtype == np.float64 and len(s) == len(s.angles)
    assert s.pose is not None and s.pose.shape == (3,)
    assert s.stamp is not None
    assert np.allclose(s.angles, s.angle_min + s.angle_increment * np.arange(len(s)))


@pytest.mark.parametrize("rel", ["csm/stallo2.log", "rosbag2"])
def test_other_real_formats(rel):
    p = DATA / rel
    if not p.exists():
        pytest.skip(f"{p} absent")
    ss = scans(p, 20)
    assert len(ss) > 0
    assert all(len(s.ranges) == len(s.angles) > 0 for s in ss)


@pytest.mark.parametrize("fmt, ext", [("dat", "dat"), ("json", "jsonl"), ("csv", "csv")])
def test_converted_formats_round_trip(glm_bin, csail, tmp_path, fmt, ext):
    out = tmp_path / f"csail.{ext}"
    subprocess.run([str(glm_bin), "-q", "convert", str(csail), "--to", fmt, "--out", str(out)],
                   check=True, capture_output=True)
    orig = scans(csail, 30)
    back = scans(out, 30)
    assert len(back) == 30
    for a, b in zip(orig, back):
        assert len(a) == len(b)
        ok = a.valid & b.valid
        assert (a.valid == b.valid).mean() > 0.99
        assert np.allclose(a.ranges[ok], b.ranges[ok], atol=1e-3)


def test_missing_and_garbage_files_raise(tmp_path):
    with pytest.raises(OSError):
        g.read_log(tmp_path / "nope.log")
    bad = tmp_path / "bad.csv"
    bad.write_text("not,a,scan\n1,2\n")
    with pytest.raises(OSError):
        list(g.read_log(bad))
