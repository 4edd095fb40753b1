//! Noise-free polygons: every baseline recovers every wall with |Δα| < 0.1° and
//! |Δr| < 1 mm, and nothing else (issue 4, item 7).
use crate::common::*;
use glm_extract::{ScanGeometry, extractor};
use glm_fit::{Pose2, rng_from_seed};

const MAX_DA: f64 = 0.1 * std::f64::consts::PI / 180.0;
const MAX_DR: f64 = 1e-3;

fn check_scene(scene: &str, walls: &[TestWall], pose: Pose2, g: ScanGeometry, n: usize) {
    let (scan, labels) = cast(walls, &pose, g, n);
    let truth = walls_in_sensor(walls, &pose);
    let vis = visible(&labels, 8);
    assert!(!vis.is_empty());
    for name in BASELINES {
        let ex = extractor(name).unwrap();
        let map = ex.extract(&scan, &mut rng_from_seed(5));
        assert_exact(
            &format!("{scene}/{name}"),
            &map,
            &truth,
            &vis,
            MAX_DA,
            MAX_DR,
        );
        // The GPLM partitions the valid readings: supports and unassociated.
        let used: usize = (0..map.len()).map(|k| map.support(k).len()).sum();
        assert!(
            used + map.unassociated().len() >= scan.num_valid(),
            "{scene}/{name}"
        );
    }
}

fn sick() -> (ScanGeometry, usize) {
    (ScanGeometry::sick_lms(), 361)
}

pub fn square_room() -> Vec<TestWall> {
    vec![
        wall(0.0, 0.0, 4.0, 0.0),
        wall(4.0, 0.0, 4.0, 4.0),
        wall(4.0, 4.0, 0.0, 4.0),
        wall(0.0, 4.0, 0.0, 0.0),
    ]
}

#[test]
fn square_room_full_turn_from_inside() {
    // 360° at 0.5°: the seam (beam 0 at −π) falls in the middle of the west wall.
    let (g, n) = full_turn(0.5f64.to_radians());
    check_scene("square360", &square_room(), Pose2::new(1.7, 2.2, 0.0), g, n);
}

#[test]
fn square_room_half_turn() {
    let (g, n) = sick();
    check_scene("square180", &square_room(), Pose2::new(1.2, 1.5, 0.3), g, n);
}

#[test]
fn l_corner() {
    let walls = [wall(3.0, -4.0, 3.0, 1.0), wall(3.0, 1.0, -1.0, 1.0)];
    let (g, n) = sick();
    check_scene("L", &walls, Pose2::identity(), g, n);
}

#[test]
fn corridor_with_door_gap() {
    // A corridor 3 m wide, a 0.9 m door gap in the right wall, an end wall.
    let walls = [
        wall(-1.0, 1.5, 5.0, 1.5),
        wall(-1.0, -1.5, 2.0, -1.5),
        wall(2.9, -1.5, 5.0, -1.5),
        wall(5.0, -1.5, 5.0, 1.5),
    ];
    let (g, n) = sick();
    check_scene("corridor", &walls, Pose2::identity(), g, n);
}

#[test]
fn wall_at_80_degrees_incidence() {
    // The central beam meets the wall 80° from its normal.
    let a = 80f64.to_radians();
    let (c, d) = (
        glm_fit::Point2::new(2.0, 0.0),
        glm_fit::Vector2::new(-a.sin(), a.cos()),
    );
    let (p, q) = (c - 1.5 * d, c + 1.5 * d);
    let walls = [wall(p.x, p.y, q.x, q.y)];
    let (g, n) = sick();
    check_scene("incidence80", &walls, Pose2::identity(), g, n);
}
