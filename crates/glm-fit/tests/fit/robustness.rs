//! Robustness: 200 points on a 3 m segment, σ = 2 cm, 30 % gross outliers.
use super::*;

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
