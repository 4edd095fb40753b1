"""Results equal the `glm` CLI's for the same scan and seed (CARMEN csail log)."""

import json
import subprocess

import numpy as np
import pytest

import glm_lines as g


def cli_lines(glm_bin, log, tmp_path, method, seed, k):
    out = tmp_path / f"{method.replace('/', '_')}-{seed}-{k}.json"
    subprocess.run(
        [str(glm_bin), "-q", "extract", str(log), "--method", method, "--seed", str(seed),
         "--scan", str(k), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    doc = json.loads(out.read_text())
    (scan,) = doc["scans"]
    assert scan["index"] == k
    return scan


def nth_scan(log, k):
    for s in g.read_log(log):
        if s.index == k:
            return s
    raise AssertionError(f"no scan {k}")


@pytest.mark.parametrize(
    "method, seed, k",
    [("wsac-ge", 1, 0), ("wsac-ge", 7, 123), ("ransac", 3, 40), ("iepf", 0, 250), ("wsac", 2, 77)],
)
def test_extract_equals_cli(glm_bin, csail, tmp_path, method, seed, k):
    cli = cli_lines(glm_bin, csail, tmp_path, method, seed, k)
    s = nth_scan(csail, k)
    py = g.extract(s.ranges, s.angle_min, s.angle_increment, s.range_min, s.range_max,
                   method=method, seed=seed, scan_index=k)
    via_scan = s.extract(method=method, seed=seed)
    lines = cli["lines"]
    assert len(lines) > 0
    for res in (py, via_scan):
        assert len(res) == len(lines)
        assert np.array_equal(res.radius, [l["radius"] for l in lines])
        assert np.array_equal(res.angle, [l["angle"] for l in lines])
        assert np.array_equal(res.covariance.reshape(-1, 4), [l["covariance"] for l in lines])
        assert np.array_equal(res.start, [l["start"] for l in lines])
        assert np.array_equal(res.end, [l["end"] for l in lines])
        assert np.array_equal(res.n_points, [l["n_points"] for l in lines])
        assert len(res.unassociated) == cli["n_unassociated"]
    assert int(s.valid.sum()) == cli["n_valid"]
    assert s.stamp == cli["timestamp"]
    assert np.array_equal(s.pose, [cli["pose"]["x"], cli["pose"]["y"], cli["pose"]["theta"]])


def test_batch_equals_cli_all(glm_bin, csail, tmp_path):
    out = tmp_path / "all.json"
    subprocess.run([str(glm_bin), "-q", "extract", str(csail), "--all", "--seed", "5",
                    "--out", str(out)], check=True, capture_output=True)
    cli = json.loads(out.read_text())["scans"][:200]
    scans = [s for _, s in zip(range(200), g.read_log(csail))]
    s0 = scans[0]
    assert all(len(s) == len(s0) and s.angle_min == s0.angle_min for s in scans)
    rows = np.array([s.ranges for s in scans])
    batch = g.extract_batch(rows, s0.angle_min, s0.angle_increment, s0.range_min,
                            s0.range_max, seed=5)
    for c, b in zip(cli, batch):
        assert np.array_equal(b.radius, [l["radius"] for l in c["lines"]])
        assert np.array_equal(b.n_points, [l["n_points"] for l in c["lines"]])
