//! Tests of ray casting: analytic distances, conventions, the angular sweep against
//! exhaustive casting.
use super::*;
use glm_fit::Vector2;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

fn world(walls: &[(u32, f64, f64, f64, f64)]) -> World {
    World::new(
        walls
            .iter()
            .map(|&(l, a, b, c, d)| Wall::new(l, Point2::new(a, b), Point2::new(c, d)))
            .collect(),
    )
    .unwrap()
}

#[test]
fn axis_aligned_walls_give_analytic_distances() {
    let w = world(&[
        (0, 3.0, -1.0, 3.0, 1.0),
        (1, -2.0, -5.0, -2.0, 5.0),
        (2, -5.0, 4.0, 5.0, 4.0),
    ]);
    let o = Point2::new(0.5, 0.25);
    let h = w.cast_ray(o, 0.0).unwrap();
    assert_eq!(h.label, 0);
    assert!((h.distance - 2.5).abs() < 1e-12);
    let h = w.cast_ray(o, PI).unwrap();
    assert_eq!(h.label, 1);
    assert!((h.distance - 2.5).abs() < 1e-12);
    let h = w.cast_ray(o, FRAC_PI_2).unwrap();
    assert_eq!(h.label, 2);
    assert!((h.distance - 3.75).abs() < 1e-12);
    assert!(w.cast_ray(o, -FRAC_PI_2).is_none());
    // Oblique beam onto an axis-aligned wall: d = Δx / cos φ.
    let phi = 0.2;
    let h = w.cast_ray(o, phi).unwrap();
    assert_eq!(h.label, 0);
    assert!((h.distance - 2.5 / phi.cos()).abs() < 1e-12);
}

#[test]
fn oblique_wall_distance_matches_polar_form() {
    // Wall on the line x cos α + y sin α = r; a beam at angle φ from the origin
    // meets it at distance r / cos(φ − α).
    let alpha: f64 = 0.7;
    let r = 3.0;
    let n = Vector2::new(alpha.cos(), alpha.sin());
    let t = Vector2::new(-alpha.sin(), alpha.cos());
    let a = Point2::from(n * r - t * 4.0);
    let b = Point2::from(n * r + t * 4.0);
    let w = World::new(vec![Wall::new(9, a, b)]).unwrap();
    for phi in [0.0, 0.3, 0.7, 1.1, 1.5] {
        let h = w.cast_ray(Point2::origin(), phi).unwrap();
        let expected = r / (phi - alpha).cos();
        assert!((h.distance - expected).abs() < 1e-12, "{phi}");
    }
    // Pointing away from the wall: no hit.
    assert!(w.cast_ray(Point2::origin(), alpha + PI).is_none());
}

#[test]
fn beams_grazing_endpoints_hit_and_just_past_miss() {
    let w = world(&[(0, 2.0, 0.0, 2.0, 2.0)]);
    let h = w.cast_ray(Point2::origin(), FRAC_PI_4).unwrap();
    assert!((h.distance - 8f64.sqrt()).abs() < 1e-12);
    assert!(w.cast_ray(Point2::origin(), FRAC_PI_4 + 1e-9).is_none());
    let h = w.cast_ray(Point2::origin(), 0.0).unwrap();
    assert!((h.distance - 2.0).abs() < 1e-12);
    assert!(w.cast_ray(Point2::origin(), -1e-9).is_none());
}

#[test]
fn shared_corners_do_not_leak() {
    // A closed square; beams through the corners must hit.
    let w = world(&[
        (0, -1.0, -1.0, 1.0, -1.0),
        (1, 1.0, -1.0, 1.0, 1.0),
        (2, 1.0, 1.0, -1.0, 1.0),
        (3, -1.0, 1.0, -1.0, -1.0),
    ]);
    let o = Point2::new(0.1234, -0.377);
    for c in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
        let phi = (c.1 - o.y).atan2(c.0 - o.x);
        let h = w.cast_ray(o, phi).expect("corner beam hits");
        let expected = ((c.0 - o.x).powi(2) + (c.1 - o.y).powi(2)).sqrt();
        assert!((h.distance - expected).abs() < 1e-9);
    }
    let fan = BeamFan::new(-PI, TAU / 3600.0, 3600).unwrap();
    let hits = w.cast_fan(&Pose2::new(o.x, o.y, 0.4), &fan);
    assert!(hits.iter().all(|h| h.is_some()));
}

#[test]
fn parallel_beams() {
    let w = world(&[(0, 1.0, 1.0, 4.0, 1.0)]);
    // Parallel, offset: no hit.
    assert!(w.cast_ray(Point2::origin(), 0.0).is_none());
    // Along the wall's own line: the nearest endpoint ahead.
    let h = w.cast_ray(Point2::new(0.0, 1.0), 0.0).unwrap();
    assert!((h.distance - 1.0).abs() < 1e-12);
    let h = w.cast_ray(Point2::new(5.0, 1.0), PI).unwrap();
    assert!((h.distance - 1.0).abs() < 1e-12);
    // Along the line but pointing away: no hit.
    assert!(w.cast_ray(Point2::new(0.0, 1.0), PI).is_none());
    // Starting on the wall: distance 0.
    let h = w.cast_ray(Point2::new(2.0, 1.0), 0.3).unwrap();
    assert_eq!(h.distance, 0.0);
    let h = w.cast_ray(Point2::new(2.0, 1.0), 0.0).unwrap();
    assert_eq!(h.distance, 0.0);
}

#[test]
fn nearest_wall_wins_and_ties_go_to_the_first() {
    let w = world(&[
        (5, 4.0, -1.0, 4.0, 1.0),
        (6, 2.0, -1.0, 2.0, 1.0),
        (7, 2.0, -1.0, 2.0, 3.0),
    ]);
    let h = w.cast_ray(Point2::origin(), 0.0).unwrap();
    assert_eq!((h.label, h.wall), (6, 1));
    let fan = BeamFan::new(-0.2, 0.1, 5).unwrap();
    let hits = w.cast_fan(&Pose2::identity(), &fan);
    assert!(hits.iter().all(|h| h.unwrap().label == 6));
}

#[test]
fn validation_errors() {
    let p = Point2::new(0.0, 0.0);
    let q = Point2::new(1.0, 0.0);
    assert_eq!(World::new(vec![]).unwrap_err(), WorldError::Empty);
    assert_eq!(
        World::new(vec![Wall::new(3, p, Point2::new(f64::NAN, 0.0))]).unwrap_err(),
        WorldError::NonFinite { label: 3 }
    );
    assert_eq!(
        World::new(vec![Wall::new(4, Point2::new(f64::INFINITY, 0.0), q)]).unwrap_err(),
        WorldError::NonFinite { label: 4 }
    );
    assert_eq!(
        World::new(vec![Wall::new(1, q, q)]).unwrap_err(),
        WorldError::ZeroLength { label: 1 }
    );
    assert_eq!(
        World::new(vec![
            Wall::new(2, p, q),
            Wall::new(2, q, Point2::new(1.0, 1.0))
        ])
        .unwrap_err(),
        WorldError::DuplicateLabel { label: 2 }
    );
    assert!(matches!(World::from_json("{"), Err(WorldError::Json(_))));
    assert!(matches!(
        World::from_json(r#"{"walls": [{"label": 0, "x0": NaN, "y0": 0, "x1": 1, "y1": 0}]}"#),
        Err(WorldError::Json(_))
    ));
    assert!(matches!(
        World::from_json(r#"{"walls": [{"label": -1, "x0": 0, "y0": 0, "x1": 1, "y1": 0}]}"#),
        Err(WorldError::Json(_))
    ));
    assert_eq!(
        World::from_json(r#"{"walls": [{"label": 0, "x0": 1, "y0": 2, "x1": 1, "y1": 2}]}"#)
            .unwrap_err(),
        WorldError::ZeroLength { label: 0 }
    );
}

#[test]
fn non_finite_pose_casts_nothing() {
    let w = world(&[(0, 1.0, -1.0, 1.0, 1.0)]);
    let fan = BeamFan::new(-0.1, 0.1, 3).unwrap();
    let hits = w.cast_fan(&Pose2::new(f64::NAN, 0.0, 0.0), &fan);
    assert_eq!(hits, vec![None; 3]);
    assert!(w.cast_ray(Point2::new(f64::NAN, 0.0), 0.0).is_none());
}

fn random_world(seed: u64, n: usize) -> World {
    use rand::RngExt;
    let mut rng = glm_fit::rng_from_seed(seed);
    let walls = (0..n)
        .map(|i| {
            let cx: f64 = rng.random_range(-10.0..10.0);
            let cy: f64 = rng.random_range(-10.0..10.0);
            let a: f64 = rng.random_range(0.0..PI);
            let l: f64 = rng.random_range(0.05..4.0);
            let (s, c) = a.sin_cos();
            Wall::new(
                i as u32,
                Point2::new(cx - 0.5 * l * c, cy - 0.5 * l * s),
                Point2::new(cx + 0.5 * l * c, cy + 0.5 * l * s),
            )
        })
        .collect();
    World::new(walls).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn fan_sweep_equals_exhaustive_casting(
        seed in 0u64..1000,
        x in -12.0f64..12.0,
        y in -12.0f64..12.0,
        theta in -4.0f64..4.0,
        amin in -4.0f64..0.0,
        count in 1usize..400,
        span in 0.01f64..TAU,
    ) {
        let w = random_world(seed, 40);
        let res = span / count as f64;
        let fan = BeamFan::new(amin, res, count).unwrap();
        let pose = Pose2::new(x, y, theta);
        let mut fast = Vec::new();
        let mut slow = Vec::new();
        w.cast_fan_into(&pose, &fan, &mut fast);
        w.cast_fan_exhaustive_into(&pose, &fan, &mut slow);
        prop_assert_eq!(fast, slow);
    }
}

#[test]
fn fast_atan2_is_within_its_bound() {
    let mut worst: f64 = 0.0;
    for i in 0..20000 {
        let a = -PI + TAU * i as f64 / 20000.0;
        for r in [1e-6, 0.3, 7.0, 1e5] {
            let (y, x) = (r * a.sin(), r * a.cos());
            let e = glm_fit::wrap_angle(fast_atan2(y, x) - y.atan2(x)).abs();
            worst = worst.max(e);
        }
    }
    assert!(worst < 1e-5, "worst error {worst}");
    assert_eq!(fast_atan2(0.0, 0.0), 0.0);
    assert!((fast_atan2(0.0, -1.0) - PI).abs() < 1e-5);
}

#[test]
fn fan_from_a_point_on_a_wall() {
    let w = world(&[(0, -1.0, 0.0, 1.0, 0.0), (1, -3.0, 2.0, 3.0, 2.0)]);
    let fan = BeamFan::new(-PI, PI / 8.0, 16).unwrap();
    let pose = Pose2::new(0.0, 0.0, 0.2);
    let mut fast = Vec::new();
    let mut slow = Vec::new();
    w.cast_fan_into(&pose, &fan, &mut fast);
    w.cast_fan_exhaustive_into(&pose, &fan, &mut slow);
    assert_eq!(fast, slow);
    assert!(fast.iter().all(|h| h.unwrap().distance == 0.0));
}
