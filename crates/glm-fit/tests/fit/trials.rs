//! Adaptive trials (eq. 2.29).
use super::*;

#[test]
fn adaptive_trial_count_is_eq_2_29() {
    for &(eps, expect) in &[(0.5, 16.007_845_6), (0.3, 6.839_247_7), (0.1, 2.772_977_4)] {
        let m = adaptive_trial_count(0.99, eps, 2);
        let direct = (1.0f64 - 0.99).ln() / (1.0 - (1.0f64 - eps).powi(2)).ln();
        assert!(
            (m - direct).abs() < 1e-12 && (m - expect).abs() < 1e-6,
            "{eps}: {m}"
        );
    }
    assert_eq!(adaptive_trial_count(0.99, 0.0, 2), 0.0);
    assert_eq!(adaptive_trial_count(0.99, 1.0, 2), f64::INFINITY);
    assert!(adaptive_trial_count(0.999, 0.3, 2) > adaptive_trial_count(0.99, 0.3, 2));
}

#[test]
fn adaptive_ransac_stops_at_eq_2_29() {
    // 70 exact inliers and 30 outliers far from the line (and from each other's lines
    // through inliers, with overwhelming probability): the best consensus is 70.
    let line = Line::new(0.4, 1.0);
    let mut pts = line_points(&line, 70, -2.0, 2.0);
    let mut rng = rng_from_seed(5);
    use rand::RngExt;
    while pts.len() < 100 {
        let p = Point2::new(rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0));
        if line.distance(&p) > 1.0 {
            pts.push(p);
        }
    }
    let ransac = Ransac::adaptive();
    let mut state = ();
    let expected = adaptive_trial_count(0.99, 0.3, 2).ceil() as usize; // 7
    assert_eq!(expected, 7);
    for seed in 0..50 {
        let out = ransac
            .search(&pts, None, &mut rng_from_seed(seed), &mut state)
            .unwrap();
        assert!(out.finished);
        let eps = 1.0 - out.evaluation.inliers as f64 / pts.len() as f64;
        let m = adaptive_trial_count(0.99, eps, 2).ceil() as usize;
        assert_eq!(out.trials, m.max(out.best_trial), "seed {seed}: {out:?}");
        if out.evaluation.inliers == 70 {
            assert_eq!(m, expected);
        }
    }
    // min_trials and max_trials bound it.
    let bounded = Ransac {
        trials: Trials::Adaptive {
            probability: 0.99,
            min_trials: 40,
            max_trials: 1000,
        },
        ..Ransac::default()
    };
    assert_eq!(
        bounded
            .search(&pts, None, &mut rng_from_seed(1), &mut state)
            .unwrap()
            .trials,
        40
    );
    let capped = Ransac {
        trials: Trials::Adaptive {
            probability: 0.999_999,
            min_trials: 1,
            max_trials: 3,
        },
        ..Ransac::default()
    };
    let out = capped
        .search(&pts, None, &mut rng_from_seed(1), &mut state)
        .unwrap();
    assert_eq!(out.trials, 3);
    assert!(!out.finished);
}
