//! Shared helpers: exact ray casting of small polygon worlds, conversion of glm-sim
//! scans, and the SPEC §4 correspondence rule.
#![allow(dead_code)]
use glm_extract::{LineMap, Scan, ScanGeometry};
use glm_fit::{Line, LineDifference, Point2, Pose2, Segment};

/// Every registered baseline name.
pub const BASELINES: &[&str] = &[
    "lt",
    "lt+clus",
    "iepf",
    "rlf",
    "smsm",
    "ht",
    "ht+clus",
    "em",
    "em+clus",
    "ransac",
    "ransac+clus",
];

/// A wall of a test world (world frame, metres).
#[derive(Debug, Clone, Copy)]
pub struct TestWall {
    pub a: Point2,
    pub b: Point2,
}

pub fn wall(ax: f64, ay: f64, bx: f64, by: f64) -> TestWall {
    TestWall {
        a: Point2::new(ax, ay),
        b: Point2::new(bx, by),
    }
}

/// Distance along the ray from `o` in direction `d` to segment `w`, if hit.
fn intersect(o: Point2, d: (f64, f64), w: &TestWall) -> Option<f64> {
    let (ex, ey) = (w.b.x - w.a.x, w.b.y - w.a.y);
    let den = d.0 * ey - d.1 * ex;
    if den.abs() < 1e-15 {
        return None;
    }
    let (px, py) = (w.a.x - o.x, w.a.y - o.y);
    let t = (px * ey - py * ex) / den;
    let u = (px * d.1 - py * d.0) / den;
    (t > 1e-9 && (-1e-12..=1.0 + 1e-12).contains(&u)).then_some(t)
}

/// A noise-free scan of `walls` from `world_from_sensor`, and the wall hit by each beam.
pub fn cast(
    walls: &[TestWall],
    world_from_sensor: &Pose2,
    g: ScanGeometry,
    n: usize,
) -> (Scan, Vec<Option<usize>>) {
    let o = Point2::new(world_from_sensor.x(), world_from_sensor.y());
    let mut ranges = Vec::with_capacity(n);
    let mut labels = Vec::with_capacity(n);
    for k in 0..n {
        let phi = world_from_sensor.theta() + g.angle_min + k as f64 * g.angle_increment;
        let d = (phi.cos(), phi.sin());
        let mut best: Option<(f64, usize)> = None;
        for (j, w) in walls.iter().enumerate() {
            if let Some(t) = intersect(o, d, w)
                && best.is_none_or(|b| t < b.0)
            {
                best = Some((t, j));
            }
        }
        match best {
            Some((t, j)) if t < g.range_max => {
                ranges.push(t);
                labels.push(Some(j));
            }
            _ => {
                ranges.push(g.range_max);
                labels.push(None);
            }
        }
    }
    (Scan::new(g, ranges).unwrap(), labels)
}

/// The SICK geometry over a full turn at `step` radians, starting at −π.
pub fn full_turn(step: f64) -> (ScanGeometry, usize) {
    let n = (std::f64::consts::TAU / step).round() as usize;
    (
        ScanGeometry {
            angle_min: -std::f64::consts::PI,
            angle_increment: step,
            range_min: 0.0,
            range_max: 32.0,
        },
        n,
    )
}

/// The wall segments in the sensor frame.
pub fn walls_in_sensor(walls: &[TestWall], world_from_sensor: &Pose2) -> Vec<Segment> {
    let s = world_from_sensor.inverse();
    walls
        .iter()
        .map(|w| Segment::from_endpoints(s * w.a, s * w.b).unwrap())
        .collect()
}

/// Labels hit by at least `min` beams.
pub fn visible(labels: &[Option<usize>], min: usize) -> Vec<usize> {
    let mut counts = std::collections::BTreeMap::new();
    for l in labels.iter().flatten() {
        *counts.entry(*l).or_insert(0usize) += 1;
    }
    counts
        .into_iter()
        .filter(|&(_, c)| c >= min)
        .map(|(l, _)| l)
        .collect()
}

/// |Δα| (radians) and |Δr| (metres) of two lines.
pub fn diff(a: &Line, b: &Line) -> (f64, f64) {
    let d = LineDifference::between(a, b);
    (d.d_alpha.abs(), d.d_r.abs())
}

/// Asserts that the map has exactly one line per visible wall, each within
/// `max_da` radians and `max_dr` metres of its wall, and no other line.
pub fn assert_exact(
    name: &str,
    map: &LineMap,
    truth: &[Segment],
    visible: &[usize],
    max_da: f64,
    max_dr: f64,
) {
    let mut found = vec![0usize; truth.len()];
    for l in map.lines() {
        let m = truth
            .iter()
            .enumerate()
            .filter(|(_, w)| {
                let (da, dr) = diff(&l.line, w.line());
                da < max_da && dr < max_dr && l.segment.overlap_on(w) > 0.5 * l.segment.length()
            })
            .map(|(j, _)| j)
            .next();
        let Some(j) = m else {
            panic!(
                "{name}: extra line {:?} (α {:.4}°, r {:.5}), {} points; map has {} lines",
                l.segment,
                l.line.alpha().to_degrees(),
                l.line.r(),
                l.n_points(),
                map.len()
            );
        };
        found[j] += 1;
    }
    for &j in visible {
        assert_eq!(
            found[j],
            1,
            "{name}: wall {j} found {} times (map has {} lines: {:?})",
            found[j],
            map.len(),
            map.lines()
                .iter()
                .map(|l| (l.line.alpha().to_degrees(), l.line.r(), l.n_points()))
                .collect::<Vec<_>>()
        );
    }
}

/// SPEC §4: the wall (index into `truth`, sensor frame) an extracted segment
/// corresponds to, if any: the most similar among those within 5° and 10 cm whose
/// segment overlaps the extracted one by at least 50 % of its length.
pub fn correspondence(seg: &Segment, truth: &[Segment]) -> Option<usize> {
    let sim = glm_fit::LineSimilarity::default();
    let mut best: Option<(usize, f64)> = None;
    for (j, w) in truth.iter().enumerate() {
        let (da, dr) = diff(seg.line(), w.line());
        if da > 5f64.to_radians() || dr > 0.10 {
            continue;
        }
        if seg.overlap_on(w) < 0.5 * seg.length() {
            continue;
        }
        let a = sim.similarity(seg.line(), w.line());
        if best.is_none_or(|b| a > b.1) {
            best = Some((j, a));
        }
    }
    best.map(|b| b.0)
}

/// A glm-sim scan as a [`Scan`] (beam k at `laser.angle_min + k · resolution`,
/// readings at the maximum range are "no return").
pub fn from_sim(s: &glm_sim::SimScan, laser: &glm_sim::Laser) -> Scan {
    let g = ScanGeometry {
        angle_min: laser.angle_min,
        angle_increment: laser.resolution,
        range_min: 0.0,
        range_max: laser.max_range,
    };
    Scan::new(g, s.ranges.clone()).unwrap()
}
