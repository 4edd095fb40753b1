//! Degenerate input.
use super::*;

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

/// Every fallible constructor refuses one invalid value, naming the field.
#[test]
fn constructors_reject_invalid_options() {
    fn field<T: std::fmt::Debug>(r: Result<T, FitError>) -> &'static str {
        match r {
            Err(FitError::InvalidOption { name, .. }) => name,
            other => panic!("expected an invalid option, got {other:?}"),
        }
    }
    let (u, r) = (UniformPairs, Refinement::default());
    let fixed = Trials::Fixed(10);
    assert_eq!(field(Ls::new(-1.0)), "vertical_tolerance");
    assert_eq!(
        field(Irls::new(RobustLoss::tukey(), Scale::Known(0.0))),
        "scale"
    );
    assert_eq!(field(Hough::new(0.0, 0.01)), "angle_resolution");
    assert_eq!(field(Hough::new(0.01, -0.01)), "distance_resolution");
    assert_eq!(
        field(Ransac::new(RansacCost { threshold: 0.0 }, u, fixed, r)),
        "threshold"
    );
    assert_eq!(
        field(Msac::new(
            MsacCost { threshold: 0.05 },
            u,
            Trials::Fixed(0),
            r
        )),
        "trials"
    );
    let mlesac = MlesacCost {
        sigma: -0.02,
        ..MlesacCost::default()
    };
    assert_eq!(field(Mlesac::new(mlesac, u, fixed, r)), "sigma");
    let minipran = MinipranCost {
        bands: 0,
        ..MinipranCost::default()
    };
    assert_eq!(field(Minipran::new(minipran, u, fixed, r)), "bands");
    let lqs = LqsCost {
        quantile: 1.5,
        ..LqsCost::default()
    };
    assert_eq!(field(Lqs::new(lqs, u, fixed, r)), "quantile");
    let tls_rounds = Refinement::Tls { max_rounds: 0 };
    assert_eq!(
        field(Lms::new(LqsCost::default(), u, fixed, tls_rounds)),
        "refinement.max_rounds"
    );
    let nearby = SampleConsensus::new(RansacCost::default(), NearbyPairs::default(), fixed, r);
    assert!(nearby.is_ok());
    // Valid options construct what the struct literal gives.
    assert_eq!(Ls::new(1e-12).unwrap(), Ls::default());
    assert_eq!(Hough::new(PI / 180.0, 0.01).unwrap(), Hough::default());
    assert_eq!(
        Irls::new(RobustLoss::tukey(), Scale::Mad).unwrap(),
        Irls::default()
    );
    assert_eq!((Tls::new(), Wtls::new()), (Tls, Wtls));
}
