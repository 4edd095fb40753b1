//! Integration tests of glm-fit's single-line estimators (issue 2, item 6): exact
//! recovery on noise-free data, invariances (proptest), robustness to gross outliers,
//! covariance against Monte Carlo, the adaptive trial count, determinism, and
//! degenerate input.
mod common;

use common::{add_noise, all_estimators, errors, line_points, outlier_scene};
use glm_fit::*;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

const DEG: f64 = PI / 180.0;

// ---------------------------------------------------------------------------------
// Noise-free recovery
// ---------------------------------------------------------------------------------

/// Lines of every orientation and distance: vertical, horizontal, through the origin,
/// r ≈ 0, 1 km away.
fn test_lines() -> Vec<Line> {
    let mut v = Vec::new();
    for &alpha in &[
        0.0,
        FRAC_PI_2,
        PI,
        -FRAC_PI_2,
        0.3,
        2.5,
        -2.0,
        -0.7,
        PI - 1e-3,
        -PI + 1e-3,
    ] {
        for &r in &[0.0, 1e-13, 1e-6, 1.0, 7.5, 1000.0] {
            v.push(Line::new(alpha, r));
        }
    }
    v
}

#[test]
fn noise_free_lines_are_recovered_to_1e9() {
    let mut checked = 0;
    for line in test_lines() {
        // Points spread along the line, not centred on its foot.
        let pts = line_points(&line, 25, -1.0, 2.0);
        let weights: Vec<f64> = (0..pts.len()).map(|i| 0.5 + (i % 4) as f64).collect();
        for (name, est) in all_estimators() {
            let mut rng = rng_from_seed(11);
            let w = (name == "wtls").then_some(&weights[..]);
            let fit = est
                .fit(&pts, w, &mut rng)
                .unwrap_or_else(|e| panic!("{name} on {line:?}: {e}"));
            let (da, dr) = errors(&fit.line, &line);
            assert!(
                da < 1e-9 && dr < 1e-9,
                "{name} on {line:?}: got {:?} (Δα {da:e}, Δr {dr:e})",
                fit.line
            );
            assert!(fit.line.r() >= 0.0 && fit.line.alpha() > -PI && fit.line.alpha() <= PI);
            assert!(fit.covariance_unit.iter().all(|c| c.is_finite()), "{name}");
            checked += 1;
        }
        // LS where defined: not within 1° of vertical.
        let vertical = line.alpha().cos().abs() > (1.0 * DEG).cos();
        let ls = Ls::default().fit(&pts, None, &mut rng_from_seed(0));
        if line.alpha().sin().abs() < 1e-9 {
            assert_eq!(ls, Err(FitError::VerticalLine), "LS on vertical {line:?}");
        } else if !vertical {
            let fit = ls.unwrap();
            let (da, dr) = errors(&fit.line, &line);
            assert!(da < 1e-9 && dr < 1e-9, "LS on {line:?}: {:?}", fit.line);
        }
    }
    assert!(checked > 500);
}

#[test]
fn ls_matches_the_slope_intercept_formulas() {
    // y = 2x − 1 with symmetric vertical perturbations.
    let pts = [
        Point2::new(0.0, -1.1),
        Point2::new(1.0, 1.1),
        Point2::new(2.0, 2.9),
        Point2::new(3.0, 5.1),
    ];
    let fit = Ls::default()
        .fit(&pts, None, &mut rng_from_seed(0))
        .unwrap();
    // Hand computation: x̄ = 1.5, ȳ = 2, S_xx = 5, S_xy = 10.2 → m = 2.04, b = −1.06.
    let (m, b) = (2.04, 2.0 - 2.04 * 1.5);
    let expect = Line::new(1.0f64.atan2(-m), b / (1.0 + m * m).sqrt());
    let (da, dr) = errors(&fit.line, &expect);
    assert!(da < 1e-12 && dr < 1e-12, "{:?} vs {expect:?}", fit.line);
    // LS differs from TLS on noisy data (vertical vs orthogonal errors).
    let tls = Tls.fit(&pts, None, &mut rng_from_seed(0)).unwrap();
    assert!(errors(&fit.line, &tls.line).0 > 1e-6);
    // Near-vertical data is an error value, never NaN.
    let near = [
        Point2::new(1.0, 0.0),
        Point2::new(1.0 + 1e-15, 1.0),
        Point2::new(1.0, 2.0),
    ];
    assert_eq!(
        Ls::default().fit(&near, None, &mut rng_from_seed(0)),
        Err(FitError::VerticalLine)
    );
}

// ---------------------------------------------------------------------------------
// Property tests
// ---------------------------------------------------------------------------------

fn noisy_points(seed: u64, n: usize, outliers: usize) -> Vec<Point2> {
    let mut rng = rng_from_seed(seed);
    let line = Line::new(0.2 + seed as f64 * 0.37, 1.0 + (seed % 5) as f64);
    let mut pts = add_noise(&line_points(&line, n, -1.0, 1.5), 0.01, &mut rng);
    use rand::RngExt;
    for _ in 0..outliers {
        pts.push(Point2::new(
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
        ));
    }
    pts
}

/// IRLS converged to its fixed point (tolerance 1e-12), so that two runs that start
/// from different representations of the same line agree to rounding.
fn tight(irls: Irls) -> Irls {
    Irls {
        tolerance: 1e-12,
        max_iterations: 500,
        ..irls
    }
}

fn deterministic() -> Vec<(&'static str, Box<dyn LineEstimator>)> {
    vec![
        ("tls", Box::new(Tls)),
        ("wtls", Box::new(Wtls)),
        ("irls-huber", Box::new(tight(Irls::huber()))),
        ("irls-tukey", Box::new(tight(Irls::tukey()))),
        ("irls-cauchy", Box::new(tight(Irls::cauchy()))),
        (
            "irls-huber-known",
            Box::new(tight(Irls {
                scale: Scale::Known(0.01),
                ..Irls::huber()
            })),
        ),
        (
            "irls-cauchy-mad-each",
            Box::new(tight(Irls {
                scale: Scale::MadEachIteration,
                ..Irls::cauchy()
            })),
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn fit_commutes_with_rigid_transforms(
        seed in 0u64..1000,
        x in -50.0f64..50.0, y in -50.0f64..50.0, theta in -PI..PI,
    ) {
        let pts = noisy_points(seed, 30, 4);
        let weights: Vec<f64> = (0..pts.len()).map(|i| 1.0 + (i % 3) as f64).collect();
        let b_from_a = Pose2::new(x, y, theta);
        let moved: Vec<Point2> = pts.iter().map(|p| b_from_a * *p).collect();
        for (name, est) in deterministic() {
            let w = (name == "wtls").then_some(&weights[..]);
            let fa = est.fit(&pts, w, &mut rng_from_seed(0)).unwrap();
            let fb = est.fit(&moved, w, &mut rng_from_seed(0)).unwrap();
            let (da, dr) = errors(&fb.line, &b_from_a.transform_line(&fa.line));
            prop_assert!(da < 1e-8 && dr < 1e-7, "{} Δα {:e} Δr {:e}", name, da, dr);
            // The α variance does not depend on the frame.
            let (va, vb) = (fa.covariance_unit[(0, 0)], fb.covariance_unit[(0, 0)]);
            prop_assert!((va - vb).abs() <= 1e-6 * va, "{} var α {} vs {}", name, va, vb);
        }
    }

    #[test]
    fn deterministic_estimators_ignore_point_order(seed in 0u64..1000, rot in 1usize..30) {
        let pts = noisy_points(seed, 30, 5);
        let mut perm: Vec<usize> = (0..pts.len()).collect();
        perm.rotate_left(rot % pts.len());
        perm.swap(0, pts.len() - 1);
        let shuffled: Vec<Point2> = perm.iter().map(|&i| pts[i]).collect();
        let mut list = deterministic();
        list.push(("hough", Box::new(Hough { refine_band: Some(0.03), ..Hough::default() })));
        for (name, est) in list {
            let a = est.fit(&pts, None, &mut rng_from_seed(0)).unwrap();
            let b = est.fit(&shuffled, None, &mut rng_from_seed(0)).unwrap();
            let (da, dr) = errors(&a.line, &b.line);
            prop_assert!(da < 1e-9 && dr < 1e-9, "{}", name);
        }
        // LS may refuse (near-)vertical data, but then in either order.
        let a = Ls::default().fit(&pts, None, &mut rng_from_seed(0));
        let b = Ls::default().fit(&shuffled, None, &mut rng_from_seed(0));
        match (a, b) {
            (Ok(a), Ok(b)) => {
                let (da, dr) = errors(&a.line, &b.line);
                prop_assert!(da < 1e-9 && dr < 1e-9, "ls");
            }
            (a, b) => prop_assert_eq!(a, b, "ls: the result depends on the point order"),
        }
    }

    #[test]
    fn normalisation_is_idempotent(alpha in -20.0f64..20.0, r in -1e3f64..1e3) {
        let l = Line::new(alpha, r);
        prop_assert!(l.r() >= 0.0 && l.alpha() > -PI && l.alpha() <= PI);
        prop_assert_eq!(Line::new(l.alpha(), l.r()), l);
        // Both representations are the same line.
        let (fa, fr) = l.flipped_parameters();
        let f = Line::new(fa, fr);
        let (da, dr) = errors(&f, &l);
        prop_assert!(da < 1e-12 && dr < 1e-12);
        prop_assert_eq!(Line::new(f.alpha(), f.r()), f);
    }

    #[test]
    fn similarity_is_symmetric_and_one_for_equal_lines(
        a1 in -PI..PI, r1 in 0.0f64..10.0, a2 in -PI..PI, r2 in 0.0f64..10.0,
        c_alpha in 1.0f64..50.0, c_r in 1.0f64..50.0,
    ) {
        let sim = LineSimilarity { c_alpha, c_r, min_similarity: 0.5 };
        let (l1, l2) = (Line::new(a1, r1), Line::new(a2, r2));
        let (s12, s21) = (sim.similarity(&l1, &l2), sim.similarity(&l2, &l1));
        prop_assert!((s12 - s21).abs() < 1e-12, "{} vs {}", s12, s21);
        prop_assert!(s12 > 0.0 && s12 <= 1.0);
        prop_assert_eq!(sim.similarity(&l1, &l1), 1.0);
        // The flipped representation of the same line (raw, not normalised).
        let flipped = Line::new(a1 + PI, -r1);
        prop_assert!((sim.similarity(&l1, &flipped) - 1.0).abs() < 1e-12);
        prop_assert!(sim.are_similar(&l1, &flipped));
    }
}

// ---------------------------------------------------------------------------------
// Robustness: 200 points on a 3 m segment, σ = 2 cm, 30 % gross outliers
// ---------------------------------------------------------------------------------

#[test]
fn robust_estimators_survive_30_percent_outliers() {
    let robust: Vec<(&str, Box<dyn LineEstimator>)> = vec![
        ("ransac", Box::new(Ransac::default())),
        ("ransac-adaptive", Box::new(Ransac::adaptive())),
        ("msac", Box::new(Msac::default())),
        ("mlesac", Box::new(Mlesac::default())),
        ("minipran", Box::new(Minipran::default())),
        ("lms", Box::new(Lms::default())),
        (
            "hough",
            Box::new(Hough {
                refine_band: Some(0.06), // ≈ 3σ: σ = 2 cm exceeds the 1 cm cell
                ..Hough::default()
            }),
        ),
        (
            "irls-tukey-lms",
            Box::new(Irls {
                start: IrlsStart::lms(),
                ..Irls::tukey()
            }),
        ),
        (
            "ransac-irls",
            Box::new(Ransac {
                refinement: Refinement::Irls(Irls {
                    scale: Scale::Known(0.02),
                    ..Irls::tukey()
                }),
                ..Ransac::default()
            }),
        ),
    ];
    let ok = |line: &Line, truth: &Line| {
        let (da, dr) = errors(line, truth);
        da < 0.5 * DEG && dr < 0.01
    };
    let mut tls_off = 0;
    let mut success = vec![0; robust.len()];
    for seed in 0..100 {
        let (truth, pts) = outlier_scene(seed, 200, 0.3);
        assert_eq!(pts.len(), 286);
        let tls = Tls.fit(&pts, None, &mut rng_from_seed(seed)).unwrap();
        tls_off += !ok(&tls.line, &truth) as usize;
        for (k, (_, est)) in robust.iter().enumerate() {
            let mut rng = rng_from_seed(1000 + seed);
            match est.fit(&pts, None, &mut rng) {
                Ok(fit) if ok(&fit.line, &truth) => success[k] += 1,
                Ok(fit) => eprintln!(
                    "{} seed {seed}: {:?} {:?} inl {}",
                    robust[k].0,
                    errors(&fit.line, &truth),
                    fit.residuals,
                    fit.inliers.as_ref().map_or(0, |v| v.len())
                ),
                Err(e) => eprintln!("{} seed {seed}: {e}", robust[k].0),
            }
        }
    }
    eprintln!(
        "successes: {:?}",
        robust.iter().map(|e| e.0).zip(&success).collect::<Vec<_>>()
    );
    assert!(
        tls_off >= 90,
        "TLS should be far off, was fine in {} seeds",
        100 - tls_off
    );
    for (k, (name, _)) in robust.iter().enumerate() {
        assert!(success[k] >= 95, "{name}: {} of 100", success[k]);
    }
}

#[test]
fn consensus_inliers_are_the_points_near_the_line() {
    let (truth, pts) = outlier_scene(3, 200, 0.3);
    let fit = Msac::default()
        .fit(&pts, None, &mut rng_from_seed(3))
        .unwrap();
    let inl = fit.inliers.as_ref().unwrap();
    // ≈ 99.7 % of the 200 true inliers lie within 3σ; few outliers fall in the band.
    let true_in = inl.iter().filter(|&&i| i < 200).count();
    assert!(true_in >= 190, "{true_in}");
    assert!(
        inl.len() - true_in <= 6,
        "{} outliers accepted",
        inl.len() - true_in
    );
    assert!(inl.iter().all(|&i| fit.line.distance(&pts[i]) < 0.06));
    assert_eq!(fit.residuals.count, inl.len());
    assert!(fit.residuals.rms > 0.01 && fit.residuals.rms < 0.03);
    assert_eq!(fit.iterations, 100);
    assert!(errors(&fit.line, &truth).1 < 0.01);
}

// ---------------------------------------------------------------------------------
// Covariance against Monte Carlo
// ---------------------------------------------------------------------------------

fn empirical_cov(samples: &[(f64, f64)]) -> Matrix2 {
    let n = samples.len() as f64;
    let (ma, mr) = samples
        .iter()
        .fold((0.0, 0.0), |(a, r), s| (a + s.0 / n, r + s.1 / n));
    let mut c = Matrix2::zeros();
    for &(a, r) in samples {
        let d = [a - ma, r - mr];
        for i in 0..2 {
            for j in 0..2 {
                c[(i, j)] += d[i] * d[j] / (n - 1.0);
            }
        }
    }
    c
}

fn assert_cov_close(name: &str, emp: &Matrix2, pred: &Matrix2) {
    for i in 0..2 {
        for j in 0..2 {
            let scale = (pred[(i, i)] * pred[(j, j)]).sqrt();
            assert!(
                (emp[(i, j)] - pred[(i, j)]).abs() <= 0.1 * scale,
                "{name} ({i},{j}): empirical {:e} vs predicted {:e}",
                emp[(i, j)],
                pred[(i, j)]
            );
        }
    }
}

fn monte_carlo(
    est: &dyn LineEstimator,
    truth: &Line,
    clean: &[Point2],
    weights: Option<&[f64]>,
    sigma: f64,
) -> (Matrix2, Matrix2) {
    let mut rng = rng_from_seed(77);
    let pred = est.fit(clean, weights, &mut rng).unwrap().covariance(sigma);
    let samples: Vec<(f64, f64)> = (0..2000)
        .map(|_| {
            let pts = add_noise(clean, sigma, &mut rng);
            let l = est.fit(&pts, weights, &mut rng).unwrap().line;
            let d = LineDifference::between(&l, truth);
            (d.d_alpha, d.d_r)
        })
        .collect();
    (empirical_cov(&samples), pred)
}

#[test]
fn tls_covariance_matches_monte_carlo() {
    // A 2 m segment off-centre from the foot, so (α, r) are correlated.
    let truth = Line::new(0.7, 2.0);
    let clean = line_points(&truth, 40, 0.5, 2.5);
    let (emp, pred) = monte_carlo(&Tls, &truth, &clean, None, 0.02);
    assert!(pred[(0, 1)].abs() > 0.5 * (pred[(0, 0)] * pred[(1, 1)]).sqrt());
    assert_cov_close("tls", &emp, &pred);
    // Weighted: the weights are held fixed, the noise is the same for every point.
    let w: Vec<f64> = (0..clean.len()).map(|i| 1.0 + (i % 5) as f64).collect();
    let (emp, pred) = monte_carlo(&Wtls, &truth, &clean, Some(&w), 0.02);
    assert_cov_close("wtls", &emp, &pred);
    // LS on a non-vertical line (first order: vertical error variance σ²(1 + m²)).
    let (emp, pred) = monte_carlo(&Ls::default(), &truth, &clean, None, 0.02);
    assert_cov_close("ls", &emp, &pred);
}

// ---------------------------------------------------------------------------------
// Adaptive trials (eq. 2.29)
// ---------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------
// Determinism
// ---------------------------------------------------------------------------------

#[test]
fn same_seed_gives_identical_bits() {
    let (_, pts) = outlier_scene(42, 200, 0.3);
    for (name, est) in all_estimators() {
        let a = est.fit(&pts, None, &mut rng_from_seed(9)).unwrap();
        let b = est.fit(&pts, None, &mut rng_from_seed(9)).unwrap();
        assert_eq!(a.line.alpha().to_bits(), b.line.alpha().to_bits(), "{name}");
        assert_eq!(a.line.r().to_bits(), b.line.r().to_bits(), "{name}");
        assert_eq!(a, b, "{name}");
    }
    // Different seeds draw different samples (the raw hypotheses differ).
    let ransac = Ransac::default();
    let a = ransac
        .search(&pts, None, &mut rng_from_seed(1), &mut ())
        .unwrap();
    let b = ransac
        .search(&pts, None, &mut rng_from_seed(2), &mut ())
        .unwrap();
    assert_ne!(a.line, b.line);
}

// ---------------------------------------------------------------------------------
// Degenerate input
// ---------------------------------------------------------------------------------

#[test]
fn degenerate_input_is_an_error_never_a_panic() {
    let p = Point2::new(1.0, 2.0);
    let good: Vec<Point2> = (0..10)
        .map(|i| Point2::new(i as f64, 0.5 * i as f64))
        .collect();
    let mut nan = good.clone();
    nan[3].x = f64::NAN;
    let mut inf = good.clone();
    inf[7].y = f64::INFINITY;
    let mut neg_inf = good.clone();
    neg_inf[0].x = f64::NEG_INFINITY;
    type Case = (&'static str, Vec<Point2>, Option<Vec<f64>>);
    let cases: Vec<Case> = vec![
        ("empty", vec![], None),
        ("one point", vec![p], None),
        ("coincident", vec![p; 6], None),
        ("two coincident", vec![p, p], None),
        ("nan", nan, None),
        ("inf", inf, None),
        ("-inf", neg_inf, None),
        ("zero weights", good.clone(), Some(vec![0.0; 10])),
        (
            "one positive weight",
            good.clone(),
            Some((0..10).map(|i| (i == 4) as u8 as f64).collect()),
        ),
        (
            "negative weight",
            good.clone(),
            Some((0..10).map(|i| if i == 2 { -1.0 } else { 1.0 }).collect()),
        ),
        (
            "nan weight",
            good.clone(),
            Some(
                (0..10)
                    .map(|i| if i == 2 { f64::NAN } else { 1.0 })
                    .collect(),
            ),
        ),
        ("weight count", good.clone(), Some(vec![1.0; 3])),
    ];
    let mut list = all_estimators();
    list.retain(|(name, _)| *name != "tls"); // TLS ignores weights, tested below
    list.push(("ls", Box::new(Ls::default())));
    for (case, pts, w) in &cases {
        for (name, est) in &list {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                est.fit(pts, w.as_deref(), &mut rng_from_seed(0))
            }));
            let r = r.unwrap_or_else(|_| panic!("{name} panicked on {case}"));
            assert!(r.is_err(), "{name} on {case} gave {r:?}");
        }
        if w.is_none() {
            assert!(
                Tls.fit(pts, None, &mut rng_from_seed(0)).is_err(),
                "tls on {case}"
            );
        }
    }
    // Specific error values.
    let mut rng = rng_from_seed(0);
    assert_eq!(
        Ransac::default().fit(&[p], None, &mut rng),
        Err(FitError::TooFewPoints { needed: 2, got: 1 })
    );
    assert!(matches!(
        Hough::default().fit(&[p; 4], None, &mut rng),
        Err(FitError::Degenerate(_))
    ));
    assert_eq!(
        Irls::tukey().fit(&cases[4].1, None, &mut rng),
        Err(FitError::NonFinitePoint { index: 3 })
    );
}

#[test]
fn invalid_options_are_errors() {
    let pts: Vec<Point2> = (0..10).map(|i| Point2::new(i as f64, 1.0)).collect();
    let mut rng = rng_from_seed(0);
    let bad: Vec<(&str, Box<dyn LineEstimator>)> = vec![
        (
            "ransac t=0",
            Box::new(Ransac {
                cost: RansacCost { threshold: 0.0 },
                ..Ransac::default()
            }),
        ),
        (
            "ransac m=0",
            Box::new(Ransac {
                trials: Trials::Fixed(0),
                ..Ransac::default()
            }),
        ),
        (
            "adaptive p=1",
            Box::new(Ransac {
                trials: Trials::Adaptive {
                    probability: 1.0,
                    min_trials: 1,
                    max_trials: 10,
                },
                ..Ransac::default()
            }),
        ),
        (
            "msac t=nan",
            Box::new(Msac {
                cost: MsacCost {
                    threshold: f64::NAN,
                },
                ..Msac::default()
            }),
        ),
        (
            "mlesac σ<0",
            Box::new(Mlesac {
                cost: MlesacCost {
                    sigma: -1.0,
                    ..MlesacCost::default()
                },
                ..Mlesac::default()
            }),
        ),
        (
            "minipran bands=0",
            Box::new(Minipran {
                cost: MinipranCost {
                    bands: 0,
                    ..MinipranCost::default()
                },
                ..Minipran::default()
            }),
        ),
        ("lqs q=0", Box::new(Lqs::with_quantile(0.0))),
        (
            "hough Δr=0",
            Box::new(Hough {
                distance_resolution: 0.0,
                ..Hough::default()
            }),
        ),
        (
            "hough cells",
            Box::new(Hough {
                max_cells: 10,
                ..Hough::default()
            }),
        ),
        (
            "irls σ=0",
            Box::new(Irls {
                scale: Scale::Known(0.0),
                ..Irls::tukey()
            }),
        ),
        (
            "irls k=inf",
            Box::new(Irls {
                loss: RobustLoss::Tukey { k: f64::INFINITY },
                ..Irls::tukey()
            }),
        ),
        (
            "irls iters=0",
            Box::new(Irls {
                max_iterations: 0,
                ..Irls::tukey()
            }),
        ),
    ];
    for (name, est) in bad {
        assert!(
            matches!(
                est.fit(&pts, None, &mut rng),
                Err(FitError::InvalidOption { .. })
            ),
            "{name}"
        );
    }
}

// ---------------------------------------------------------------------------------
// Specific behaviour of the estimators
// ---------------------------------------------------------------------------------

#[test]
fn irls_refine_on_a_subset_equals_fit_on_the_extracted_points() {
    let (_, pts) = outlier_scene(8, 200, 0.3);
    let subset: Vec<usize> = (0..pts.len()).filter(|i| i % 3 != 1).collect();
    let extracted: Vec<Point2> = subset.iter().map(|&i| pts[i]).collect();
    let start = Lms::default()
        .fit(&extracted, None, &mut rng_from_seed(1))
        .unwrap()
        .line;
    let irls = Irls {
        scale: Scale::Known(0.02),
        ..Irls::tukey()
    };
    let mut scratch = Vec::new();
    let a = irls
        .refine(&pts, None, Some(&subset), start, &mut scratch)
        .unwrap();
    let b = irls
        .refine(&extracted, None, None, start, &mut scratch)
        .unwrap();
    let (da, dr) = errors(&a.line, &b.line);
    assert!(da < 1e-12 && dr < 1e-12);
    assert_eq!(a.iterations, b.iterations);
    assert!(a.converged);
    // Weights multiply the robust weights: zero weight = point not in the subset.
    let w: Vec<f64> = (0..pts.len()).map(|i| (i % 3 != 1) as u8 as f64).collect();
    let c = irls
        .refine(&pts, Some(&w), None, start, &mut scratch)
        .unwrap();
    let (da, dr) = errors(&a.line, &c.line);
    assert!(da < 1e-12 && dr < 1e-12);
    assert!(matches!(
        irls.refine(&pts, None, Some(&[0, 999]), start, &mut scratch),
        Err(FitError::InvalidOption { .. })
    ));
}

#[test]
fn irls_losses_downweight_as_tabulated() {
    // A line with one gross outlier: Tukey rejects it entirely, Huber and Cauchy
    // shrink its pull, LS (plain WTLS) does not.
    let mut pts = line_points(&Line::new(FRAC_PI_2, 1.0), 41, -2.0, 2.0);
    let mut rng = rng_from_seed(3);
    pts = add_noise(&pts, 0.01, &mut rng);
    pts.push(Point2::new(0.0, 3.0));
    let tls = Tls.fit(&pts, None, &mut rng).unwrap();
    let off = |l: &Line| (l.r() - 1.0).abs();
    let known = Scale::Known(0.01);
    let tukey = tight(Irls {
        scale: known,
        ..Irls::tukey()
    })
    .fit(&pts, None, &mut rng)
    .unwrap();
    let huber = Irls {
        scale: known,
        ..Irls::huber()
    }
    .fit(&pts, None, &mut rng)
    .unwrap();
    let cauchy = Irls {
        scale: known,
        ..Irls::cauchy()
    }
    .fit(&pts, None, &mut rng)
    .unwrap();
    assert!(off(&tls.line) > 0.04);
    assert!(off(&tukey.line) < 0.005 && off(&huber.line) < 0.01 && off(&cauchy.line) < 0.005);
    assert!(!tukey.inliers.as_ref().unwrap().contains(&41));
    assert!(tukey.converged && tukey.iterations >= 2 && tukey.iterations <= 50);
    // The Tukey line is the WTLS fit with the Tukey weights of its own residuals.
    let w: Vec<f64> = pts
        .iter()
        .map(|p| tukey_weight(tukey.line.signed_distance(p) / 0.01, TUKEY_K))
        .collect();
    let fixed = fit_wtls(&pts, Some(&w)).unwrap();
    let (da, dr) = errors(&fixed.line, &tukey.line);
    assert!(da < 1e-8 && dr < 1e-8);
    // A one-iteration budget does not converge.
    let short = Irls {
        scale: known,
        max_iterations: 1,
        ..Irls::tukey()
    }
    .fit(&pts, None, &mut rng)
    .unwrap();
    assert!(!short.converged && short.iterations == 1);
}

#[test]
fn minipran_rejects_random_points_and_mlesac_estimates_gamma() {
    use rand::RngExt;
    let mut rng = rng_from_seed(4);
    let random: Vec<Point2> = (0..50)
        .map(|_| Point2::new(rng.random_range(0.0..5.0), rng.random_range(0.0..5.0)))
        .collect();
    assert!(matches!(
        Minipran::default().fit(&random, None, &mut rng),
        Err(FitError::NoConsensus(_))
    ));
    // The binomial tail is exact.
    let l = estimators::minipran::log_binomial_tail(10, 3, 0.2);
    let p: f64 = (3..=10)
        .map(|k| {
            let c = (1..=10).product::<u64>() as f64
                / ((1..=k).product::<u64>() as f64 * (1..=10 - k).product::<u64>() as f64);
            c * 0.2f64.powi(k as i32) * 0.8f64.powi(10 - k as i32)
        })
        .sum();
    assert!((l.exp() - p).abs() < 1e-12);
    // MLESAC's γ on the true line is close to the inlier fraction.
    let (truth, pts) = outlier_scene(6, 200, 0.3);
    let cost = MlesacCost::default();
    let mut st = MlesacState::default();
    cost.prepare(&pts, None, &mut st).unwrap();
    let ev = cost.evaluate(&truth, &pts, None, &mut st);
    assert!((st.gamma() - 0.7).abs() < 0.05, "γ = {}", st.gamma());
    assert!(
        ev.inliers >= 180 && ev.band > 0.03 && ev.band < 0.1,
        "{ev:?}"
    );
}

#[test]
fn hough_peak_is_within_one_cell_and_memory_is_bounded() {
    // A line 1 km from the origin: the accumulator spans only the data's extent.
    let truth = Line::new(1.1, 1000.0);
    let pts = line_points(&truth, 100, -1.0, 1.0);
    let h = Hough::default();
    let (peak, votes) = h.peak(&pts, None).unwrap();
    let (da, dr) = errors(&peak, &truth);
    assert!(da <= 0.5 * DEG + 1e-12 && dr < 0.02, "Δα {da} Δr {dr}");
    assert!(votes >= 50.0);
    let fit = h.fit(&pts, None, &mut rng_from_seed(0)).unwrap();
    let (da, dr) = errors(&fit.line, &truth);
    assert!(da < 1e-9 && dr < 1e-9);
    // A huge data extent at a fine resolution is refused, not allocated.
    let far = [
        Point2::new(0.0, 0.0),
        Point2::new(1e5, 1e5),
        Point2::new(5e4, 5e4),
    ];
    assert!(matches!(
        h.fit(&far, None, &mut rng_from_seed(0)),
        Err(FitError::InvalidOption { .. })
    ));
}

#[test]
fn sample_consensus_is_pluggable() {
    // A non-default assembly of the generic engine: the MSAC cost with nearby-pair
    // sampling on an ordered scan and IRLS refinement.
    let (truth, mut pts) = outlier_scene(12, 200, 0.3);
    pts.sort_by(|a, b| truth.coordinate(a).total_cmp(&truth.coordinate(b)));
    let engine = SampleConsensus {
        cost: MsacCost { threshold: 0.06 },
        selector: NearbyPairs { max_offset: 5 },
        trials: Trials::Fixed(200),
        refinement: Refinement::Irls(Irls {
            scale: Scale::Known(0.02),
            ..Irls::tukey()
        }),
    };
    let fit = engine.fit(&pts, None, &mut rng_from_seed(1)).unwrap();
    let (da, dr) = errors(&fit.line, &truth);
    assert!(da < 0.5 * DEG && dr < 0.01);
    // Without refinement the raw hypothesis passes through two of the points.
    let raw = Msac {
        refinement: Refinement::None,
        ..Msac::default()
    };
    let fit = raw.fit(&pts, None, &mut rng_from_seed(1)).unwrap();
    let on_line = pts.iter().filter(|p| fit.line.distance(p) < 1e-9).count();
    assert!(on_line >= 2);
}

#[test]
fn wtls_fast_path_matches_the_moment_accumulator() {
    let pts = noisy_points(17, 40, 3);
    let w: Vec<f64> = (0..pts.len()).map(|i| 0.2 + (i % 7) as f64 * 0.3).collect();
    for weights in [None, Some(&w[..])] {
        let fit = fit_wtls(&pts, weights).unwrap();
        let mut m = Moments::new();
        for (i, p) in pts.iter().enumerate() {
            m.add(p.x, p.y, weights.map_or(1.0, |w| w[i]));
        }
        let line = m.line().unwrap();
        let (da, dr) = errors(&fit.line, &line);
        assert!(da < 1e-12 && dr < 1e-12);
        let (a, b) = (fit.covariance_unit, m.covariance_unit(&line));
        for k in 0..4 {
            assert!(
                (a[k] - b[k]).abs() <= 1e-9 * b[k].abs().max(b[0]),
                "{a} vs {b}"
            );
        }
    }
}
