//! Shared helpers: noise-free scans of small polygon worlds (glm-sim's ray caster),
//! conversion of glm-sim scans, and the SPEC §4 correspondence rule (glm-eval's
//! scorer).
#![allow(dead_code)]
use glm_eval::{LabelledWall, ScoreOptions, Scorer};
use glm_extract::{LineMap, Scan, ScanGeometry};
use glm_fit::{Line, LineDifference, Point2, Pose2, Segment};
use glm_sim::{CastRays, World};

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

/// A noise-free scan of `walls` from `world_from_sensor`, and the wall hit by each beam.
pub fn cast(
    walls: &[TestWall],
    world_from_sensor: &Pose2,
    g: ScanGeometry,
    n: usize,
) -> (Scan, Vec<Option<usize>>) {
    let o = Point2::new(world_from_sensor.x(), world_from_sensor.y());
    // Wall j has label j: the labels are indices into `walls`.
    let world = World::new(
        walls
            .iter()
            .enumerate()
            .map(|(j, w)| glm_sim::Wall::new(j as u32, w.a, w.b))
            .collect(),
    )
    .expect("test walls have positive lengths");
    let mut ranges = Vec::with_capacity(n);
    let mut labels = Vec::with_capacity(n);
    for k in 0..n {
        let phi = world_from_sensor.theta() + g.angle_min + k as f64 * g.angle_increment;
        let best = world
            .cast_ray(o, phi)
            .map(|h| (h.distance, h.label as usize));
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
/// corresponds to, if any: glm-eval's [`Scorer::correspond`], the rule of the
/// published figures.
pub fn correspondence(seg: &Segment, truth: &[Segment]) -> Option<usize> {
    let scorer = Scorer::new(Vec::new(), ScoreOptions::default()).expect("default options");
    let walls: Vec<LabelledWall> = truth
        .iter()
        .enumerate()
        .map(|(j, w)| LabelledWall::new(j as u32, *w).expect("finite walls"))
        .collect();
    scorer
        .correspond(&walls, seg)
        .map(|(label, _, _)| label as usize)
}

/// A glm-sim scan as a [`Scan`], through glm-eval's adapter (the one the published
/// figures use).
pub fn from_sim(s: &glm_sim::SimScan, laser: &glm_sim::Laser) -> Scan {
    glm_eval::scan_from_sim(s, laser).unwrap()
}
