//! The mapper on 50 simulated scans with noisy odometry.
mod common;
use common::*;
use glm_fit::{Pose2, rng_from_seed};
use glm_slam::{Mapper, MapperOptions, MotionModel, PoseError, ate, matcher, relative, rpe};
use rand::RngExt;

/// A loop through the room: true poses and noisy odometry (σ 2 cm and 1° per step,
/// biased, so that dead reckoning drifts).
fn trajectory(n: usize, seed: u64) -> (Vec<Pose2>, Vec<Pose2>) {
    let mut rng = rng_from_seed(seed);
    let (mut truth, mut odom) = (
        vec![Pose2::new(-2.5, -1.5, 0.2)],
        vec![Pose2::new(-2.5, -1.5, 0.2)],
    );
    for i in 1..n {
        let step = Pose2::new(0.12, 0.0, if i % 10 < 5 { 0.09 } else { 0.02 });
        let noisy = Pose2::new(
            step.x() * 1.05 + rng.random_range(-0.02..0.02),
            rng.random_range(-0.02..0.02),
            step.theta() + rng.random_range(-1.0..1.0f64).to_radians(),
        );
        truth.push(truth[i - 1] * step);
        odom.push(odom[i - 1] * noisy);
    }
    (truth, odom)
}

#[test]
fn mapper_on_50_scans_stays_within_5_cm_ate() {
    let walls = room();
    let (truth, odom) = trajectory(50, 3);
    let dead_reckoning = ate(&odom, &truth).unwrap();
    let mut rng = rng_from_seed(9);
    for name in ["glm", "lines+glm"] {
        let mut m = Mapper::new(matcher(name).unwrap(), MapperOptions::default()).unwrap();
        for (t, o) in truth.iter().zip(&odom) {
            let scan = cast(&walls, *t, 0.01, &mut rng);
            m.add(&scan, &lines_of(&scan), Some(*o));
        }
        let e = ate(m.trajectory(), &truth).unwrap();
        assert!(
            e < 0.05,
            "{name}: ATE {e} m (dead reckoning {dead_reckoning})"
        );
        assert!(e < dead_reckoning / 2.0, "{name}: {e} vs {dead_reckoning}");
        assert_eq!(m.failures(), 0);
        let worst = rpe(m.trajectory(), &truth)
            .iter()
            .map(|e| e.translation)
            .fold(0.0, f64::max);
        assert!(worst < 0.02, "{name}: worst RPE {worst}");
        // The global line map merged the walls seen repeatedly.
        assert!(m.lines().len() < 60, "{} global lines", m.lines().len());
        assert!(m.lines().iter().any(|l| l.scans >= 20));
        assert!(!m.points().is_empty());
    }
}

#[test]
fn mapper_without_odometry_uses_constant_velocity() {
    let walls = room();
    let (truth, _) = trajectory(30, 4);
    let mut rng = rng_from_seed(10);
    let opts = MapperOptions {
        motion_model: MotionModel::ConstantVelocity,
        ..MapperOptions::default()
    };
    let mut m = Mapper::new(matcher("glm").unwrap(), opts).unwrap();
    for (i, t) in truth.iter().enumerate() {
        let scan = cast(&walls, *t, 0.01, &mut rng);
        let step = m.add(&scan, &lines_of(&scan), None);
        // The guess is the previous relative motion (none before the second scan).
        if i >= 1 {
            let expected = if i >= 2 {
                relative(&m.trajectory()[i - 2], &m.trajectory()[i - 1])
            } else {
                Pose2::identity()
            };
            let d = PoseError::between(&step.guess, &expected);
            assert!(d.translation < 1e-9 && d.rotation < 1e-9, "scan {i}: {d:?}");
        }
    }
    let e = ate(m.trajectory(), &truth).unwrap();
    assert!(e < 0.05, "ATE {e}");
}

/// A matcher that always reports a 5 m sideways jump, fully "inlying".
struct Jumper;
impl glm_slam::ScanMatcher for Jumper {
    fn name(&self) -> &str {
        "jumper"
    }
    fn align(
        &self,
        _: &glm_slam::Keyframe,
        _: &glm_slam::Keyframe,
        _: Pose2,
    ) -> Result<glm_slam::Alignment, glm_slam::MatchError> {
        let mut a = glm_slam::Alignment::unassessed(Pose2::new(0.0, 5.0, 0.0), 1, 0.0);
        a.inlier_ratio = 1.0;
        Ok(a)
    }
}

#[test]
fn implausible_motion_is_rejected_and_resets_the_prior() {
    let walls = room();
    let mut rng = rng_from_seed(12);
    // Only the matcher's own alignments (the correlative search's pose would be a
    // plausible one).
    let mut opts = MapperOptions::default();
    opts.hypotheses.unrefined_correlative = false;
    let mut m = Mapper::new(Box::new(Jumper), opts).unwrap();
    for i in 0..4 {
        let scan = cast(&walls, Pose2::new(0.1 * i as f64, 0.0, 0.0), 0.01, &mut rng);
        let step = m.add(&scan, &lines_of(&scan), None);
        if i >= 1 {
            assert!(!step.accepted, "scan {i}");
            assert_eq!(step.rejection, Some(glm_slam::Rejection::Implausible));
            // Never the rejected jump as the next guess.
            assert_eq!(step.guess, Pose2::identity(), "scan {i}");
        }
    }
    assert_eq!(m.failures(), 3);
}

#[test]
fn hypotheses_recover_a_large_motion_without_odometry() {
    let walls = room();
    let mut rng = rng_from_seed(13);
    let poses = [
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(1.2, -0.5, 45f64.to_radians()),
        Pose2::new(1.0, 0.6, -20f64.to_radians()),
    ];
    let mut m = Mapper::new(matcher("glm").unwrap(), MapperOptions::default()).unwrap();
    for (i, p) in poses.iter().enumerate() {
        let scan = cast(&walls, *p, 0.01, &mut rng);
        let step = m.add(&scan, &lines_of(&scan), None);
        if i >= 1 {
            assert!(step.accepted, "scan {i}: {:?}", step.rejection);
            assert!(step.hypothesis.is_some() && step.fitness > 0.5);
            let est = relative(&m.trajectory()[i - 1], &m.trajectory()[i]);
            let e = PoseError::between(&est, &relative(&poses[i - 1], p));
            assert!(
                e.translation < 0.02 && e.rotation < 0.01,
                "scan {i}: {e:?} by {:?}",
                step.hypothesis
            );
        }
    }
}

/// A matcher that always ends 0.6 m sideways of where it starts (plausible, wrong).
struct Drifter;
impl glm_slam::ScanMatcher for Drifter {
    fn name(&self) -> &str {
        "drifter"
    }
    fn align(
        &self,
        _: &glm_slam::Keyframe,
        _: &glm_slam::Keyframe,
        start: Pose2,
    ) -> Result<glm_slam::Alignment, glm_slam::MatchError> {
        let p = Pose2::new(start.x(), start.y() + 0.6, start.theta());
        let mut a = glm_slam::Alignment::unassessed(p, 1, 0.0);
        a.inlier_ratio = 1.0;
        Ok(a)
    }
}

#[test]
fn the_correlative_pose_competes_when_the_refinement_leaves_it() {
    let walls = room();
    let mut rng = rng_from_seed(14);
    let truth = [Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.3, -0.1, 0.2)];
    for unrefined in [true, false] {
        let mut opts = MapperOptions::default();
        opts.hypotheses.unrefined_correlative = unrefined;
        let mut m = Mapper::new(Box::new(Drifter), opts).unwrap();
        for t in truth {
            let scan = cast(&walls, t, 0.01, &mut rng);
            m.add(&scan, &lines_of(&scan), None);
        }
        let e = PoseError::between(
            &relative(&m.trajectory()[0], &m.trajectory()[1]),
            &relative(&truth[0], &truth[1]),
        );
        if unrefined {
            assert!(
                e.translation < 0.06 && e.rotation < 1f64.to_radians(),
                "{e:?}"
            );
        } else {
            assert!(e.translation > 0.3, "{e:?}");
        }
    }
}
