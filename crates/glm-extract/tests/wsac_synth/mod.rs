//! Scans of small labelled worlds (cast with glm-sim's ray caster, with the SPEC §3
//! reading cases), the SPEC §4 correspondence rule (glm-eval's [`Scorer`]), and scans
//! of glm-sim's benchmark with their truth, for the WSAC tests.
#![allow(dead_code)]
use glm_eval::{LabelledWall, ScoreOptions, Scorer};
use glm_extract::{LineMap, Scan, ScanGeometry};
use glm_fit::{GlmRng, Point2, Pose2, Segment};
use glm_sim::{CastRays, World};
use rand::RngExt;
use rand_distr::{Distribution, Normal};

/// A labelled wall in the world frame.
#[derive(Debug, Clone, Copy)]
pub struct Wall {
    pub label: usize,
    pub a: Point2,
    pub b: Point2,
}

pub fn wall(label: usize, ax: f64, ay: f64, bx: f64, by: f64) -> Wall {
    Wall {
        label,
        a: Point2::new(ax, ay),
        b: Point2::new(bx, by),
    }
}

/// Reading cases (SPEC §3): proportions of case A (no return) and B (short).
#[derive(Debug, Clone, Copy)]
pub struct Noise {
    pub p_a: f64,
    pub p_b: f64,
    pub sigma_r: f64,
}

pub const NOISE_FREE: Noise = Noise {
    p_a: 0.0,
    p_b: 0.0,
    sigma_r: 0.0,
};

/// The thesis benchmark noise (table 5.1–5.2).
pub const THESIS: Noise = Noise {
    p_a: 0.10,
    p_b: 0.25,
    sigma_r: 0.02,
};

pub fn geometry() -> ScanGeometry {
    ScanGeometry::sick_lms()
}

/// The walls as a glm-sim world (labels must be distinct).
fn world(walls: &[Wall]) -> World {
    World::new(
        walls
            .iter()
            .map(|w| glm_sim::Wall::new(w.label as u32, w.a, w.b))
            .collect(),
    )
    .expect("test walls have distinct labels and positive lengths")
}

/// Simulates one scan from `world_from_sensor`; returns the scan and, per beam, the
/// label of the wall hit (None for no hit).
pub fn simulate(
    walls: &[Wall],
    world_from_sensor: &Pose2,
    noise: Noise,
    rng: &mut GlmRng,
) -> (Scan, Vec<Option<usize>>) {
    simulate_with(walls, world_from_sensor, noise, rng, geometry(), 361)
}

/// A full turn of `n` beams from −π (the seam, between the last beam and the first,
/// points backwards).
pub fn full_turn(n: usize) -> ScanGeometry {
    ScanGeometry {
        angle_min: -std::f64::consts::PI,
        angle_increment: std::f64::consts::TAU / n as f64,
        range_min: 0.0,
        range_max: 32.0,
    }
}

/// [`simulate`] with any geometry of `n` beams.
pub fn simulate_with(
    walls: &[Wall],
    world_from_sensor: &Pose2,
    noise: Noise,
    rng: &mut GlmRng,
    g: ScanGeometry,
    n: usize,
) -> (Scan, Vec<Option<usize>>) {
    let mut ranges = Vec::with_capacity(n);
    let mut labels = Vec::with_capacity(n);
    let o = world_from_sensor * &Point2::origin();
    let normal = Normal::new(0.0, noise.sigma_r.max(1e-300)).unwrap();
    let world = world(walls);
    for k in 0..n {
        let phi = g.angle_min + k as f64 * g.angle_increment + world_from_sensor.theta();
        let best = world
            .cast_ray(o, phi)
            .map(|h| (h.distance, h.label as usize));
        let Some((t, label)) = best.filter(|b| b.0 < g.range_max) else {
            ranges.push(g.range_max);
            labels.push(None);
            continue;
        };
        let u: f64 = rng.random();
        if u < noise.p_a {
            ranges.push(g.range_max);
            labels.push(None);
        } else if u < noise.p_a + noise.p_b {
            let v: f64 = rng.random();
            ranges.push(v * t);
            labels.push(None);
        } else {
            let e = if noise.sigma_r > 0.0 {
                normal.sample(rng)
            } else {
                0.0
            };
            ranges.push(t + e);
            labels.push(Some(label));
        }
    }
    (Scan::new(g, ranges).unwrap(), labels)
}

/// The SPEC §4 score of one map.
#[derive(Debug, Default, Clone, Copy)]
pub struct Score {
    pub extracted: usize,
    pub matched: usize,
    pub sum_dr: f64,
    pub sum_da: f64,
}

impl Score {
    pub fn add(&mut self, o: Score) {
        self.extracted += o.extracted;
        self.matched += o.matched;
        self.sum_dr += o.sum_dr;
        self.sum_da += o.sum_da;
    }
    pub fn precision(&self) -> f64 {
        self.matched as f64 / self.extracted.max(1) as f64
    }
    pub fn mean_dr(&self) -> f64 {
        self.sum_dr / self.matched.max(1) as f64
    }
}

/// Walls in the sensor frame.
pub fn walls_in_sensor(walls: &[Wall], world_from_sensor: &Pose2) -> Vec<(usize, Segment)> {
    let sensor_from_world = world_from_sensor.inverse();
    walls
        .iter()
        .map(|w| {
            (
                w.label,
                Segment::from_endpoints(w.a, w.b)
                    .unwrap()
                    .transformed(&sensor_from_world),
            )
        })
        .collect()
}

/// The wall each extracted line corresponds to, with |Δr| and |Δα|: glm-eval's
/// [`Scorer::correspond`], the SPEC §4 rule of the published figures (|Δα| ≤ 5°,
/// |Δr| ≤ 10 cm, ≥ 50 % of the extracted segment overlapping the wall, highest
/// similarity).
pub fn correspond(map: &LineMap, truth: &[(usize, Segment)]) -> Vec<Option<(usize, f64, f64)>> {
    let scorer = Scorer::new(Vec::new(), ScoreOptions::default()).expect("default options");
    let walls: Vec<LabelledWall> = truth
        .iter()
        .map(|(label, w)| LabelledWall::new(*label as u32, *w).expect("finite walls"))
        .collect();
    map.lines()
        .iter()
        .map(|l| {
            scorer
                .correspond(&walls, &l.segment)
                .map(|(label, d, _)| (label as usize, d.d_r.abs(), d.d_alpha.abs()))
        })
        .collect()
}

pub fn score(map: &LineMap, truth: &[(usize, Segment)]) -> Score {
    let mut s = Score {
        extracted: map.len(),
        ..Score::default()
    };
    for c in correspond(map, truth).into_iter().flatten() {
        s.matched += 1;
        s.sum_dr += c.1;
        s.sum_da += c.2;
    }
    s
}

/// An office-like world (12 m × 8 m): two rooms joined by a door gap, a 20 cm
/// square pillar, a door recessed 4 cm, and a 20 cm stub wall.
pub fn office() -> Vec<Wall> {
    vec![
        wall(0, 0.0, 0.0, 12.0, 0.0),
        wall(1, 12.0, 0.0, 12.0, 8.0),
        wall(2, 12.0, 8.0, 3.0, 8.0),
        wall(3, 3.0, 8.04, 2.0, 8.04), // recessed door
        wall(4, 2.0, 8.0, 0.0, 8.0),
        wall(5, 0.0, 8.0, 0.0, 0.0),
        wall(6, 6.0, 0.0, 6.0, 3.5),
        wall(7, 6.0, 4.5, 6.0, 8.0),
        // 20 cm pillar.
        wall(8, 3.0, 5.0, 3.2, 5.0),
        wall(9, 3.2, 5.0, 3.2, 5.2),
        wall(10, 3.2, 5.2, 3.0, 5.2),
        wall(11, 3.0, 5.2, 3.0, 5.0),
        // 20 cm stub on the left wall.
        wall(12, 0.0, 2.0, 0.2, 2.0),
        // Door jambs of the recess (4 cm).
        wall(13, 2.0, 8.0, 2.0, 8.04),
        wall(14, 3.0, 8.0, 3.0, 8.04),
    ]
}

/// Poses in the left room, facing anywhere.
pub fn office_poses(count: usize, rng: &mut GlmRng) -> Vec<Pose2> {
    let mut out = Vec::new();
    while out.len() < count {
        let x = rng.random_range(0.6..5.4);
        let y = rng.random_range(0.6..7.4);
        if (x - 3.1f64).abs() < 0.6 && (y - 5.1f64).abs() < 0.6 {
            continue;
        }
        let th = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        out.push(Pose2::new(x, y, th));
    }
    out
}

/// `count` scans evenly spread over the benchmark trajectory (all of them when
/// `count` ≥ their number), with the walls in the sensor frame and, per beam, the
/// label of the wall a case-C reading hit.
#[allow(clippy::type_complexity)]
pub fn benchmark_scans(
    seed: u64,
    count: usize,
) -> Vec<(Scan, Vec<(usize, glm_fit::Segment)>, Vec<Option<usize>>)> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, seed).unwrap();
    let step = (sim.scans.len() / count.max(1)).max(1);
    let g = ScanGeometry {
        angle_min: b.laser.angle_min,
        angle_increment: b.laser.resolution,
        range_min: 0.0,
        range_max: b.laser.max_range,
    };
    sim.scans
        .iter()
        .step_by(step)
        .take(count)
        .map(|s| {
            let sensor_from_world = s.pose.inverse();
            let truth = b
                .world
                .walls()
                .iter()
                .filter_map(|w| {
                    Some((
                        w.label() as usize,
                        w.segment()?.transformed(&sensor_from_world),
                    ))
                })
                .collect();
            let labels = s
                .hits
                .iter()
                .zip(&s.cases)
                .map(|(h, c)| h.filter(|_| *c == glm_sim::Case::C).map(|l| l as usize))
                .collect();
            (Scan::new(g, s.ranges.clone()).unwrap(), truth, labels)
        })
        .collect()
}
