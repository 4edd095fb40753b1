//! Property tests.
use super::*;

pub(crate) fn noisy_points(seed: u64, n: usize, outliers: usize) -> Vec<Point2> {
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
pub(crate) fn tight(irls: Irls) -> Irls {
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
