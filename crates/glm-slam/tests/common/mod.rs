//! Test worlds (walls as segments) and scans of them from a 361-beam 180° laser.
#![allow(dead_code)]
use glm_extract::{LineMap, Scan, ScanGeometry, extractor};
use glm_fit::{GlmRng, Point2, Pose2};
use glm_sim::{BeamFan, CastRays, World};
use glm_slam::Keyframe;
use rand_distr::{Distribution, Normal};

pub type Wall = (Point2, Point2);

pub fn wall(ax: f64, ay: f64, bx: f64, by: f64) -> Wall {
    (Point2::new(ax, ay), Point2::new(bx, by))
}

/// An irregular 10 m × 7 m room with a pillar and a recess (no symmetry).
pub fn room() -> Vec<Wall> {
    vec![
        wall(-4.0, -3.0, 6.0, -3.0),
        wall(6.0, -3.0, 6.0, 1.0),
        wall(6.0, 1.0, 5.0, 1.0),
        wall(5.0, 1.0, 5.0, 4.0),
        wall(5.0, 4.0, -4.0, 4.0),
        wall(-4.0, 4.0, -4.0, -3.0),
        // Pillar.
        wall(2.0, 0.5, 2.6, 0.5),
        wall(2.6, 0.5, 2.6, 1.1),
        wall(2.6, 1.1, 2.0, 1.1),
        wall(2.0, 1.1, 2.0, 0.5),
        // A slanted cabinet.
        wall(-2.5, -2.0, -1.5, -2.8),
    ]
}

/// A long featureless corridor along x.
pub fn corridor() -> Vec<Wall> {
    vec![wall(-60.0, -1.0, 60.0, -1.0), wall(-60.0, 1.0, 60.0, 1.0)]
}

pub fn geometry() -> ScanGeometry {
    ScanGeometry::sick_lms()
}

/// Ranges of a 361-beam scan from `world_from_sensor`, noise σ (metres), ray-cast by
/// glm-sim (its own tests check the caster against analytic distances).
pub fn cast(walls: &[Wall], world_from_sensor: Pose2, sigma: f64, rng: &mut GlmRng) -> Scan {
    let g = geometry();
    let world = World::new(
        walls
            .iter()
            .enumerate()
            .map(|(i, (p, q))| glm_sim::Wall::new(i as u32, *p, *q))
            .collect(),
    )
    .unwrap();
    let fan = BeamFan::new(g.angle_min, g.angle_increment, 361).unwrap();
    let noise = Normal::new(0.0, sigma.max(1e-300)).unwrap();
    let ranges = world
        .cast_fan(&world_from_sensor, &fan)
        .into_iter()
        .map(|hit| match hit {
            Some(h) if h.distance > 1e-9 && h.distance < g.range_max => {
                let r = h.distance + if sigma > 0.0 { noise.sample(rng) } else { 0.0 };
                r.min(g.range_max - 1e-6)
            }
            _ => g.range_max,
        })
        .collect();
    Scan::new(g, ranges).unwrap()
}

pub fn lines_of(scan: &Scan) -> LineMap {
    let ex = extractor("iepf").unwrap();
    ex.extract(scan, &mut glm_fit::rng_from_seed(1))
}

pub fn keyframe(scan: &Scan) -> Keyframe {
    Keyframe::new(scan, &lines_of(scan))
}
