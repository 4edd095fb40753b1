//! The correlative matcher against analytic answers (a known displacement is found
//! within a cell; the covariance is larger along a corridor than across it) and on a
//! slice of a real log.
mod common;
use common::*;
use glm_fit::{Pose2, rng_from_seed};
use glm_slam::{Correlative, CorrelativeOptions, PoseError, ScanMatcher, matcher, relative};
use std::path::PathBuf;

#[test]
fn finds_a_known_displacement_within_a_cell() {
    let o = CorrelativeOptions::default();
    let m = Correlative::new(o).unwrap();
    let mut rng = rng_from_seed(3);
    let world_from_ref = Pose2::new(0.0, 0.0, 0.3);
    let r = keyframe(&cast(&room(), world_from_ref, 0.01, &mut rng));
    // Far from the guess (identity): 1.3 m and 40°, inside the ±2 m × ±90° window.
    for truth in [
        Pose2::new(1.3, -0.6, 40f64.to_radians()),
        Pose2::new(-0.8, 1.1, -65f64.to_radians()),
        Pose2::new(0.02, 0.03, 0.01),
    ] {
        let c = keyframe(&cast(&room(), world_from_ref * truth, 0.01, &mut rng));
        let s = m.search(&r, &c, Pose2::identity()).unwrap();
        let e = PoseError::between(&s.pose, &truth);
        assert!(
            e.translation < o.resolution * 1.5 && e.rotation < 4.0 * s.angular_step,
            "truth {truth:?}: {:?}, error {:.3} m {:.3}°",
            s.pose,
            e.translation,
            e.rotation.to_degrees()
        );
        assert!(s.score > 0.5, "score {}", s.score);
        for name in ["correlative+glm", "correlative+pca-lorentz"] {
            let a = matcher(name)
                .unwrap()
                .align(&r, &c, Pose2::identity())
                .unwrap();
            let e = PoseError::between(&a.pose, &truth);
            assert!(
                e.translation < 0.01 && e.rotation.to_degrees() < 0.2,
                "{name}: {:.4} m {:.3}°",
                e.translation,
                e.rotation.to_degrees()
            );
        }
    }
}

#[test]
fn covariance_is_larger_along_a_corridor_than_across() {
    let m = Correlative::default();
    let mut rng = rng_from_seed(5);
    let r = keyframe(&cast(&corridor(), Pose2::identity(), 0.01, &mut rng));
    let truth = Pose2::new(0.5, 0.2, 0.05);
    let c = keyframe(&cast(&corridor(), truth, 0.01, &mut rng));
    let s = m.search(&r, &c, Pose2::identity()).unwrap();
    let (along, across) = (s.covariance[(0, 0)], s.covariance[(1, 1)]);
    assert!(along > 10.0 * across, "along {along} across {across}");
    assert!(
        (s.pose.y() - 0.2).abs() < 0.06,
        "across-corridor {:?}",
        s.pose
    );
    assert!(across > 0.0 && s.covariance[(2, 2)] > 0.0);
}

#[test]
fn nothing_to_match_is_an_error() {
    let m = Correlative::new(CorrelativeOptions {
        min_score: 0.99,
        ..Default::default()
    })
    .unwrap();
    let mut rng = rng_from_seed(7);
    let r = keyframe(&cast(&room(), Pose2::identity(), 0.05, &mut rng));
    let c = keyframe(&cast(&corridor(), Pose2::identity(), 0.05, &mut rng));
    assert!(m.search(&r, &c, Pose2::identity()).is_err());
}

/// Consecutive pairs of the first 60 scans of intel from no motion: the correlative
/// search alone and refined by `glm` land within 10 cm / 2° on at least 90 %.
#[test]
fn real_log_slice() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/carmen/intel-corrected.log.gz");
    if !p.exists() {
        eprintln!(
            "skipping: {} not found (the shared data folder is absent)",
            p.display()
        );
        return;
    }
    let reader = glm_io::CarmenReader::open(&p, glm_io::CarmenOptions::default()).unwrap();
    let ex = glm_extract::extractor("iepf").unwrap();
    let mut kfs = Vec::new();
    let mut truth = Vec::new();
    for rec in reader.scans().take(60) {
        let rec = rec.unwrap();
        let lines = ex.extract(&rec.scan, &mut rng_from_seed(1));
        kfs.push(glm_slam::Keyframe::new(&rec.scan, &lines));
        truth.push(rec.pose.unwrap());
    }
    let (coarse, refined) = (Correlative::default(), matcher("correlative+glm").unwrap());
    let (mut ok_c, mut ok_r) = (0, 0);
    for i in 1..kfs.len() {
        let t = relative(&truth[i - 1], &truth[i]);
        let good = |p: &Pose2| {
            let e = PoseError::between(p, &t);
            e.translation < 0.10 && e.rotation < 2f64.to_radians()
        };
        if let Ok(a) = coarse.align(&kfs[i - 1], &kfs[i], Pose2::identity()) {
            ok_c += good(&a.pose) as usize;
        }
        if let Ok(a) = refined.align(&kfs[i - 1], &kfs[i], Pose2::identity()) {
            ok_r += good(&a.pose) as usize;
        }
    }
    let n = kfs.len() - 1;
    eprintln!("intel 0..60: correlative {ok_c}/{n}, correlative+glm {ok_r}/{n}");
    // Measured 56/59 for both.
    assert!(ok_c * 100 >= n * 90, "correlative {ok_c}/{n}");
    assert!(ok_r * 100 >= n * 90, "correlative+glm {ok_r}/{n}");
}
