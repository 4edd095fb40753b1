"""simulate (with truth) and match_scans."""

import json
import math

import numpy as np
import pytest

import glm_lines as g


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def relative(pa, pb):
    """a_from_b of two world poses [x, y, theta]."""
    dx, dy = pb[0] - pa[0], pb[1] - pa[1]
    c, s = math.cos(pa[2]), math.sin(pa[2])
    return np.array([c * dx + s * dy, -s * dx + c * dy, wrap(pb[2] - pa[2])])


def test_simulate_default_is_the_benchmark(sim):
    assert len(sim) == len(sim.scans) > 100 and sim.seed == 7
    import inspect

    assert inspect.signature(g.simulate).parameters["seed"].default == sim.seed
    s = sim.scans[0]
    assert len(s) == 361 and s.range_max == 32.0
    assert set(s.cases) <= set("ABC") and len(s.cases) == 361
    assert s.hits.shape == (361,) and s.true_ranges.shape == (361,)
    c = np.array(list(s.cases))
    assert np.allclose(s.ranges[c == "A"], 32.0)
    hit = s.hits >= 0
    assert np.isnan(s.true_ranges[~hit]).all() and (s.true_ranges[hit] > 0).all()
    assert set(s.hits[hit]) <= set(sim.wall_labels)
    assert sim.walls.shape == (len(sim.wall_labels), 4)
    again = g.simulate(seed=7)
    assert np.array_equal(again.scans[9].ranges, sim.scans[9].ranges)
    assert not np.array_equal(g.simulate(seed=8).scans[9].ranges, sim.scans[9].ranges)


def test_simulate_from_dicts_text_and_paths(tmp_path):
    world = {"walls": [{"label": 1, "x0": 2.0, "y0": -3.0, "x1": 2.0, "y1": 3.0}]}
    traj = {"start": {"x": 0, "y": 0, "theta": 0},
            "path": {"waypoints": [[1.0, 0.0]], "step": 0.25}}
    traj_path = tmp_path / "traj.json"
    traj_path.write_text(json.dumps(traj))
    laser = {"angle_min": -1.0, "angle_max": 1.0, "resolution": 0.01, "sigma": 0.0,
             "max_range": 10.0, "p_a": 0.0, "p_b": 0.0, "p_c": 1.0}
    run = g.simulate(world, traj_path, json.dumps(laser), seed=1)
    assert len(run) == 4
    for s in run.scans:
        assert len(s) == 201 and set(s.cases) == {"C"}
        lines = s.extract(method="iepf")
        assert len(lines) == 1
        # Noise-free: the wall x = 2 seen from x = pose.x, up to odometry drift.
        assert abs(lines.radius[0] - (2.0 - s.pose[0])) < 0.05
    assert np.array_equal(run.wall_labels, [1])


def test_simulate_bad_inputs_raise():
    with pytest.raises(ValueError):
        g.simulate(laser={"sigma": -1.0})
    with pytest.raises(ValueError):
        g.simulate(world={"walls": "no"})
    with pytest.raises(OSError):
        g.simulate(world="/nonexistent/world.json")


@pytest.mark.parametrize("matcher", g.matchers())
def test_match_recovers_the_true_motion(sim, matcher):
    a, b = sim.scans[20], sim.scans[21]
    truth = relative(a.pose, b.pose)
    m = g.match_scans(a, b, matcher=matcher)  # guess: relative odometry
    assert m.pose.shape == (3,) and m.covariance.shape == (3, 3)
    assert 0.0 <= m.fitness <= 1.0 and m.iterations >= 0
    assert np.hypot(*(m.pose[:2] - truth[:2])) < 0.1
    assert abs(wrap(m.pose[2] - truth[2])) < 0.05


def test_match_guess_and_errors(sim):
    a, b = sim.scans[30], sim.scans[31]
    m0 = g.match_scans(a, b, matcher="icp", guess=[0.0, 0.0, 0.0])
    m1 = g.match_scans(a, b, matcher="icp", guess=np.zeros(3))
    assert np.array_equal(m0.pose, m1.pose)
    with pytest.raises(ValueError, match="unknown matcher"):
        g.match_scans(a, b, matcher="nope")
    with pytest.raises(ValueError, match="guess"):
        g.match_scans(a, b, guess=[1.0, 2.0])
    empty = g.Scan(np.full(361, np.nan), a.angle_min, a.angle_increment, 0.0, 32.0)
    with pytest.raises(RuntimeError):
        g.match_scans(a, empty, matcher="icp")
