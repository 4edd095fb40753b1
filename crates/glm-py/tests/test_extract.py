"""extract / extract_batch: shapes, input types, ROS invalid readings, options, errors."""

import math

import numpy as np
import pytest

import glm_lines as g

A0, INC = -math.pi / 2, math.pi / 360


def square_room(n=361, half=3.0):
    """Ranges of a sensor at the centre of a square room (sides at ±half)."""
    a = A0 + INC * np.arange(n)
    c, s = np.abs(np.cos(a)), np.abs(np.sin(a))
    with np.errstate(divide="ignore"):
        return np.minimum(half / np.where(c > 0, c, 1e-300), half / np.where(s > 0, s, 1e-300))


def test_result_arrays(sim):
    s = sim.scans[0]
    lines = g.extract(s.ranges, s.angle_min, s.angle_increment, range_max=s.range_max)
    n = len(lines)
    assert n > 3
    assert lines.radius.shape == (n,) and lines.angle.shape == (n,)
    assert lines.covariance.shape == (n, 2, 2)
    assert np.allclose(lines.covariance, lines.covariance.transpose(0, 2, 1))
    assert lines.start.shape == (n, 2) and lines.end.shape == (n, 2)
    assert lines.n_points.dtype == np.int64 and (lines.n_points > 0).all()
    # Pieces of one line share its id; ids are entry indices, the first of their line.
    ids = lines.line_id
    assert ids.shape == (n,) and (ids >= 0).all() and (ids < n).all()
    assert all(ids[ids[k]] == ids[k] for k in range(n))
    a = lines.assignment
    assert a.shape == (len(s.ranges),)
    # Every line's support is what the assignment says; invalid readings are on none.
    for k in range(n):
        assert (a == k).sum() == lines.n_points[k]
    assert (a[~s.valid] == -1).all()
    assert set(lines.unassociated) == set(np.flatnonzero(s.valid & (a == -1)))
    # The segment end points lie on their lines.
    for p in (lines.start, lines.end):
        d = p[:, 0] * np.cos(lines.angle) + p[:, 1] * np.sin(lines.angle) - lines.radius
        assert np.abs(d).max() < 1e-9


def test_square_room_walls():
    lines = g.extract(square_room(), A0, INC, range_max=32.0, method="iepf")
    assert len(lines) >= 3
    assert np.allclose(np.sort(lines.radius)[-3:], 3.0, atol=1e-6)


def test_float32_list_and_float64_agree(sim):
    s = sim.scans[3]
    r64 = s.ranges
    r32 = r64.astype(np.float32)
    a = g.extract(r32, A0, INC, range_max=32.0, seed=4)
    b = g.extract(r32.astype(np.float64), A0, INC, range_max=32.0, seed=4)
    c = g.extract([float(x) for x in r32], A0, INC, range_max=32.0, seed=4)
    for x in (b, c):
        assert np.array_equal(a.radius, x.radius)
        assert np.array_equal(a.assignment, x.assignment)


def test_nan_and_inf_are_invalid_as_in_ros():
    r = square_room()
    r[10:20] = np.nan  # no measurement
    r[40:45] = np.inf  # no return
    r[60:62] = -np.inf  # too close
    r[80] = 0.0
    lines = g.extract(r, A0, INC, range_max=32.0, method="iepf")
    a = lines.assignment
    for bad in (range(10, 20), range(40, 45), range(60, 62), [80]):
        assert (a[list(bad)] == -1).all()
    s = g.Scan(r, A0, INC, range_max=32.0)
    assert not s.valid[10:20].any() and not s.valid[40:45].any() and not s.valid[80]
    assert np.isnan(s.points[10]).all()
    # range_max itself is "no return", as in ROS.
    r2 = square_room()
    r2[:] = 32.0
    assert len(g.extract(r2, A0, INC, range_max=32.0)) == 0


def test_seed_and_scan_index_select_the_generator(sim):
    s = sim.scans[5]
    args = (s.ranges, A0, INC, 0.0, 32.0)
    a = g.extract(*args, method="ransac", seed=1, scan_index=5)
    b = g.extract(*args, method="ransac", seed=1, scan_index=5)
    c = g.extract(*args, method="ransac", seed=1, scan_index=6)
    assert np.array_equal(a.radius, b.radius) and np.array_equal(a.assignment, b.assignment)
    assert not (len(a) == len(c) and np.array_equal(a.radius, c.radius))
    # Scan.extract uses the scan's own index.
    d = s.extract(method="ransac", seed=1)
    assert d.scan_index == 5 and np.array_equal(a.radius, d.radius)


@pytest.mark.parametrize("method", g.methods())
def test_every_method_runs(sim, method):
    s = sim.scans[10]
    lines = g.extract(s.ranges, A0, INC, range_max=32.0, method=method, seed=2)
    assert lines.method == method
    assert lines.assignment.shape == (361,)


def test_options_set_fields_by_name(sim):
    s = sim.scans[2]
    args = (s.ranges, A0, INC, 0.0, 32.0)
    base = g.extract(*args, seed=3)
    # Setting a field to its default changes nothing (defaults survive the round trip).
    same = g.extract(*args, seed=3, sigma=0.02, max_alpha_std=float("inf"))
    assert np.array_equal(base.radius, same.radius)
    assert np.array_equal(base.assignment, same.assignment)
    # Nested fields by short name, dotted name or dict.
    strict = g.extract(*args, seed=3, min_segment_points=40)
    assert (strict.n_points >= 40).all()
    dotted = g.extract(*args, seed=3, **{"common.min_segment_points": 40})
    nested = g.extract(*args, seed=3, common={"min_segment_points": 40})
    for x in (dotted, nested):
        assert np.array_equal(strict.radius, x.radius)
    # Baselines and +clus variants.
    few = g.extract(*args, method="iepf", min_points=50)
    assert (few.n_points >= 50).all() or len(few) == 0
    assert g.extract(*args, method="lt+clus", clus={}).method == "lt+clus"


@pytest.mark.parametrize("method", g.methods())
def test_default_options_reproduce_the_registry(sim, method):
    """Passing every default explicitly builds the registry's extractor (same name,
    so the same generator, and the same lines)."""
    opts = g.options(method)
    assert isinstance(opts, dict) and opts
    s = sim.scans[7]
    args = (s.ranges, A0, INC, 0.0, 32.0)
    base = g.extract(*args, method=method, seed=11)
    same = g.extract(*args, method=method, seed=11, **opts)
    assert same.method == method
    assert np.array_equal(base.radius, same.radius)
    assert np.array_equal(base.assignment, same.assignment)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"sigma": -1.0}, "sigma"),
        ({"sigma": float("nan")}, "sigma"),
        ({"passes": 0}, "passes"),
        ({"passes": 1.5}, "passes"),
        ({"passes": "three"}, "passes"),
        ({"no_such_field": 1}, "no_such_field"),
        ({"min_segment_points": -3}, "min_segment_points"),
    ],
)
def test_bad_options_raise_value_error_naming_the_field(sim, kwargs, field):
    s = sim.scans[0]
    with pytest.raises(ValueError, match=field):
        g.extract(s.ranges, A0, INC, range_max=32.0, **kwargs)


def test_bad_inputs_raise(sim):
    r = sim.scans[0].ranges
    with pytest.raises(ValueError, match="unknown extractor"):
        g.extract(r, A0, INC, method="nope")
    with pytest.raises(ValueError, match="angle_increment"):
        g.extract(r, A0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        g.extract(r, float("nan"), INC)
    with pytest.raises(ValueError, match="range"):
        g.extract(r, A0, INC, range_min=5.0, range_max=1.0)
    with pytest.raises(ValueError, match="range"):
        g.extract(r, A0, INC, range_min=-1.0)
    with pytest.raises(TypeError):
        g.extract(np.ones((2, 3)), A0, INC)
    with pytest.raises((TypeError, ValueError)):
        g.extract(["a", "b"], A0, INC)
    with pytest.raises(OverflowError):
        g.extract(r, A0, INC, seed=-1)
    with pytest.raises(TypeError):
        g.extract_batch(r, A0, INC)
    with pytest.raises(ValueError, match="unknown extractor"):
        g.extract(r, A0, INC, method="wsac-ge/windo", sigma=0.03)
    with pytest.raises(ValueError, match="clus"):
        g.extract(r, A0, INC, method="lt+clus", clus=3)
    with pytest.raises(ValueError, match="unknown extractor"):
        g.options("nope")


def test_empty_and_tiny_scans():
    assert len(g.extract([], A0, INC)) == 0
    assert len(g.extract([1.0], A0, INC)) == 0
    assert len(g.extract(np.full(361, np.nan), A0, INC)) == 0


def test_batch_equals_loop(sim):
    rows = np.array([s.ranges for s in sim.scans[:40]])
    batch = g.extract_batch(rows, A0, INC, range_max=32.0, seed=9, scan_index=100)
    assert len(batch) == 40
    for i, b in enumerate(batch):
        one = g.extract(rows[i], A0, INC, range_max=32.0, seed=9, scan_index=100 + i)
        assert b.scan_index == 100 + i
        assert np.array_equal(one.radius, b.radius)
        assert np.array_equal(one.covariance, b.covariance)
        assert np.array_equal(one.assignment, b.assignment)
    assert g.extract_batch(np.zeros((0, 361)), A0, INC) == []
    f32 = g.extract_batch(rows.astype(np.float32).tolist(), A0, INC, range_max=32.0)
    assert len(f32) == 40
