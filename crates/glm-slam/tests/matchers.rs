//! Every matcher recovers a known transform; degenerate and tiny inputs are handled.
mod common;
use common::*;
use glm_extract::Scan;
use glm_fit::{Point2, Pose2, rng_from_seed};
use glm_slam::{Alignment, Keyframe, MATCHER_NAMES, MatchError, PoseError, matcher};

/// A reference and a current keyframe ray-cast in `walls` from `world_from_ref` and
/// `world_from_ref * truth` (`truth` is `reference_from_current`), noise σ metres.
fn pair(
    walls: &[Wall],
    world_from_ref: Pose2,
    truth: Pose2,
    sigma: f64,
    seed: u64,
) -> (Keyframe, Keyframe) {
    let mut rng = rng_from_seed(seed);
    let r = keyframe(&cast(walls, world_from_ref, sigma, &mut rng));
    let c = keyframe(&cast(walls, world_from_ref * truth, sigma, &mut rng));
    (r, c)
}

/// The alignment of `c` to `r` by the matcher `name` from `initial`, and its error
/// against `truth`.
fn align(
    name: &str,
    r: &Keyframe,
    c: &Keyframe,
    initial: Pose2,
    truth: &Pose2,
) -> (Alignment, PoseError) {
    let a = matcher(name)
        .unwrap()
        .align(r, c, initial)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let e = PoseError::between(&a.pose, truth);
    (a, e)
}

/// Every matcher, from a 20 cm / 5° initial error, on a noise-free pair of real
/// ray casts (the current scan sampled from its own pose). Point-to-point `icp` is
/// held to 1 cm here: with different samplings of the walls its closed-form step
/// converges with a bias of a few millimetres (measured 2.6–8 mm over gates and
/// trims), the known limitation point-to-line matching removes; its 1 mm / 0.05°
/// check is on identically sampled points below.
#[test]
fn every_matcher_recovers_a_known_transform() {
    let truth = Pose2::new(0.35, -0.12, 4f64.to_radians()); // ref_from_cur
    let (r, c) = pair(&room(), Pose2::new(0.0, 0.0, 0.3), truth, 0.0, 11);
    // 20 cm / 5° initial error.
    let initial = truth * Pose2::new(0.16, -0.12, -5f64.to_radians());
    for name in MATCHER_NAMES {
        let (a, e) = align(name, &r, &c, initial, &truth);
        let (tol_t, tol_r) = if name.ends_with("icp") {
            (1e-2, 0.15)
        } else if *name == "correlative" {
            // Within a cell of its 5 cm raster and a few rotation steps.
            (0.075, 1.0)
        } else {
            (1e-3, 0.05)
        };
        assert!(
            e.translation < tol_t && e.rotation.to_degrees() < tol_r,
            "{name}: error {:.5} m {:.4}° after {} it (pose {:?})",
            e.translation,
            e.rotation.to_degrees(),
            a.iterations,
            a.pose
        );
        assert!(a.inlier_ratio > 0.8, "{name}: inliers {}", a.inlier_ratio);
        assert!(!a.is_degenerate(), "{name}: a room is not degenerate");
        assert!(a.covariance[(0, 0)].is_finite() && a.covariance[(0, 0)] >= 0.0);
    }
}

#[test]
fn icp_recovers_a_known_transform_of_the_same_points() {
    let walls = room();
    let mut rng = rng_from_seed(11);
    let scan = cast(&walls, Pose2::new(0.0, 0.0, 0.3), 0.0, &mut rng);
    let truth = Pose2::new(0.35, -0.12, 4f64.to_radians());
    let cur_pts: Vec<Point2> = scan.points_in(&truth.inverse());
    let r = keyframe(&scan);
    let c = Keyframe::from_scan(&Scan::from_points(&cur_pts).unwrap());
    let initial = truth * Pose2::new(0.16, -0.12, -5f64.to_radians());
    for name in ["icp", "lines+icp"] {
        let (a, e) = align(name, &r, &c, initial, &truth);
        assert!(
            e.translation < 1e-3 && e.rotation.to_degrees() < 0.05,
            "{name}: {e:?} it {}",
            a.iterations
        );
    }
}

#[test]
fn noisy_pair_is_recovered_closely() {
    let truth = Pose2::new(0.25, 0.1, -3f64.to_radians());
    let (r, c) = pair(&room(), Pose2::new(-1.0, 0.5, -0.2), truth, 0.01, 5);
    for name in ["tangent", "pca-lorentz", "glm"] {
        let (_, e) = align(name, &r, &c, Pose2::identity(), &truth);
        assert!(
            e.translation < 0.01 && e.rotation.to_degrees() < 0.2,
            "{name}: {e:?}"
        );
    }
}

#[test]
fn large_motion_needs_the_line_initialisation() {
    let truth = Pose2::new(1.2, 0.4, 35f64.to_radians());
    let (r, c) = pair(&room(), Pose2::new(0.0, -0.5, 0.0), truth, 0.01, 8);
    for name in [
        "lines+glm",
        "lines+icp",
        "lines+tangent",
        "lines+pca-lorentz",
    ] {
        let (_, e) = align(name, &r, &c, Pose2::identity(), &truth);
        assert!(
            e.translation < 0.02 && e.rotation.to_degrees() < 0.3,
            "{name}: {e:?}"
        );
    }
}

#[test]
fn corridor_is_flagged_degenerate_along_its_axis() {
    let truth = Pose2::new(0.4, 0.05, 2f64.to_radians());
    let (r, c) = pair(&corridor(), Pose2::identity(), truth, 0.005, 2);
    for name in ["icp", "tangent", "pca-lorentz", "glm"] {
        let (a, _) = align(name, &r, &c, Pose2::identity(), &truth);
        let u = a
            .weak_direction
            .unwrap_or_else(|| panic!("{name}: corridor not flagged ({})", a.observability));
        assert!(u.x.abs() > 0.99, "{name}: weak direction {u:?}");
        // The constrained components are still right.
        assert!(
            (a.pose.y() - truth.y()).abs() < 0.02,
            "{name}: y {}",
            a.pose.y()
        );
        assert!(
            a.covariance[(0, 0)] > 100.0 * a.covariance[(1, 1)],
            "{name}: cov {}",
            a.covariance
        );
    }
}

#[test]
fn empty_tiny_and_bad_inputs_are_errors() {
    let walls = room();
    let mut rng = rng_from_seed(4);
    let good = keyframe(&cast(&walls, Pose2::identity(), 0.0, &mut rng));
    let empty = Keyframe::from_scan(&Scan::from_points(&[]).unwrap());
    let tiny = Keyframe::from_scan(
        &Scan::from_points(&[Point2::new(1.0, 0.0), Point2::new(1.0, 0.1)]).unwrap(),
    );
    let all_max = Keyframe::from_scan(&Scan::new(geometry(), vec![32.0; 361]).unwrap());
    let nan = Keyframe::from_scan(&Scan::new(geometry(), vec![f64::NAN; 361]).unwrap());
    let far = Keyframe::from_scan(
        &Scan::from_points(
            &(0..50)
                .map(|i| Point2::new(100.0, i as f64))
                .collect::<Vec<_>>(),
        )
        .unwrap(),
    );
    for name in MATCHER_NAMES {
        let m = matcher(name).unwrap();
        for (a, b) in [
            (&empty, &good),
            (&good, &empty),
            (&tiny, &good),
            (&good, &tiny),
            (&all_max, &good),
            (&nan, &nan),
        ] {
            assert!(m.align(a, b, Pose2::identity()).is_err(), "{name}");
        }
        let r = m.align(&good, &far, Pose2::identity());
        assert!(
            matches!(
                r,
                Err(MatchError::TooFewCorrespondences { .. } | MatchError::NoMatch { .. })
            ),
            "{name}: far current scan gave {r:?}"
        );
        assert!(
            m.align(&far, &good, Pose2::identity()).is_err(),
            "{name}: far"
        );
        assert!(
            m.align(&good, &good, Pose2::new(f64::NAN, 0.0, 0.0))
                .is_err(),
            "{name}: NaN guess"
        );
    }
    // The GLM matcher needs lines.
    let no_lines = Keyframe::from_scan(&cast(&walls, Pose2::identity(), 0.0, &mut rng));
    assert_eq!(
        matcher("glm")
            .unwrap()
            .align(&no_lines, &good, Pose2::identity()),
        Err(MatchError::NoLines)
    );
}
