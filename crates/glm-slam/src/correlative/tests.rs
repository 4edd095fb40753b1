//! The pruned branch and bound against the unpruned one: the same pose, score and
//! covariance on random scenes, also where many poses tie (cell-aligned walls).
use super::{Bnb, Correlative, CorrelativeOptions, Scratch};
use crate::Keyframe;
use glm_extract::Scan;
use glm_fit::{Point2, Pose2, rng_from_seed};
use rand::RngExt;

/// Random walls (and, when `aligned`, points exactly on cell centres along the axes,
/// so that shifts by whole cells tie) seen from the origin and from `truth`.
fn scene(seed: u64, aligned: bool) -> (Keyframe, Keyframe, Pose2) {
    let mut rng = rng_from_seed(seed);
    let mut world = Vec::new();
    for _ in 0..rng.random_range(2..6) {
        let (x0, y0) = (rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0));
        let a: f64 = if aligned {
            0.5 * std::f64::consts::PI * rng.random_range(0..4) as f64
        } else {
            rng.random_range(-3.2..3.2)
        };
        let len = rng.random_range(1.0..8.0);
        let step = if aligned { 0.05 } else { 0.03 };
        let (x0, y0) = if aligned {
            (
                (x0 / 0.05f64).floor() * 0.05 + 0.025,
                (y0 / 0.05f64).floor() * 0.05 + 0.025,
            )
        } else {
            (x0, y0)
        };
        for i in 0..(len / step) as usize {
            let t = i as f64 * step;
            world.push(Point2::new(x0 + t * a.cos(), y0 + t * a.sin()));
        }
    }
    let truth = if aligned {
        Pose2::new(
            0.05 * rng.random_range(-20..20) as f64,
            0.05 * rng.random_range(-20..20) as f64,
            0.0,
        )
    } else {
        Pose2::new(
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.0..1.0),
        )
    };
    let noise = if aligned { 0.0 } else { 0.02 };
    let cur: Vec<Point2> = world
        .iter()
        .map(|p| {
            let q = truth.inverse() * *p;
            Point2::new(
                q.x + noise * rng.random_range(-1.0..1.0),
                q.y + noise * rng.random_range(-1.0..1.0),
            )
        })
        .collect();
    let kf = |p: &[Point2]| Keyframe::from_scan(&Scan::from_points(p).expect("finite points"));
    (kf(&world), kf(&cur), truth)
}

#[test]
fn pruning_returns_the_unpruned_search() {
    let mut compared = 0;
    for seed in 0..48u64 {
        let aligned = seed % 3 == 0;
        let (r, c, _) = scene(seed, aligned);
        let o = CorrelativeOptions {
            window_translation: [1.0, 2.0, 4.0][seed as usize % 3],
            window_rotation: [0.3, 1.5, std::f64::consts::PI][(seed as usize / 3) % 3],
            depth: 1 + (seed as usize % 7),
            min_score: [0.0, 0.1, 0.4][(seed as usize / 2) % 3],
            angular_step: if aligned { 0.5 } else { 0.0 },
            ..Default::default()
        };
        let m = Correlative::new(o).unwrap();
        let guess = Pose2::new(0.1, -0.2, 0.05);
        let mut s = Scratch::default();
        let pruned = m.search_with(&r, &c, guess, &mut s, Bnb::Pruned);
        let plain = m.search_with(&r, &c, guess, &mut Scratch::default(), Bnb::Unpruned);
        assert_eq!(pruned, plain, "seed {seed}");
        // The reused scratch gives the same again.
        assert_eq!(m.search_with(&r, &c, guess, &mut s, Bnb::Pruned), plain);
        compared += plain.is_ok() as usize;
    }
    assert!(compared > 30, "{compared} searches found a pose");
}

#[test]
fn concurrent_searches_agree_with_sequential_ones() {
    let m = Correlative::default();
    let scenes: Vec<_> = (0..6).map(|s| scene(100 + s, false)).collect();
    let one: Vec<_> = scenes
        .iter()
        .map(|(r, c, _)| m.search(r, c, Pose2::identity()))
        .collect();
    let many: Vec<_> = std::thread::scope(|t| {
        let hs: Vec<_> = scenes
            .iter()
            .map(|(r, c, _)| t.spawn(|| m.search(r, c, Pose2::identity())))
            .collect();
        hs.into_iter()
            .map(|h| h.join().expect("no panic"))
            .collect()
    });
    assert_eq!(one, many);
}
