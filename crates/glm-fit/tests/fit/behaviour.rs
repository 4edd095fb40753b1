//! Specific behaviour of the estimators.
use super::*;
use crate::properties::{noisy_points, tight};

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
