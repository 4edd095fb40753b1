//! The point-set views (struct of arrays, index subset, weights) and the cached-normal
//! line, on the layout the extractors hold: a scan's x/y arrays with one line's
//! support as an index subset among other readings.
mod common;

use common::{add_noise, line_points, outlier_scene};
use glm_fit::{
    Irls, Line, LineDifference, Matrix2, Moments, NormalLine, Point2, PointSet, Scale, SoaPoints,
    rng_from_seed,
};

/// The empirical covariance of (Δα, Δr) samples is within `tol` (relative to the
/// predicted standard deviations) of `pred`.
fn assert_cov_close(samples: &[(f64, f64)], pred: &Matrix2, tol: f64) {
    let n = samples.len() as f64;
    let (ma, mr) = samples
        .iter()
        .fold((0.0, 0.0), |(a, r), s| (a + s.0 / n, r + s.1 / n));
    let mut emp = Matrix2::zeros();
    for &(a, r) in samples {
        let d = [a - ma, r - mr];
        for i in 0..2 {
            for j in 0..2 {
                emp[(i, j)] += d[i] * d[j] / (n - 1.0);
            }
        }
    }
    for i in 0..2 {
        for j in 0..2 {
            let scale = (pred[(i, i)] * pred[(j, j)]).sqrt();
            assert!(
                (emp[(i, j)] - pred[(i, j)]).abs() <= tol * scale,
                "({i},{j}): empirical {:e} vs predicted {:e}",
                emp[(i, j)],
                pred[(i, j)]
            );
        }
    }
}

/// A "scan": the clean points of `truth` interleaved with far clutter; the support
/// is every other reading.
fn interleaved(points: &[Point2]) -> (Vec<f64>, Vec<f64>, Vec<usize>) {
    let (mut x, mut y, mut idx) = (Vec::new(), Vec::new(), Vec::new());
    for (k, p) in points.iter().enumerate() {
        idx.push(x.len());
        x.push(p.x);
        y.push(p.y);
        x.push(9.0 + k as f64);
        y.push(-7.0);
    }
    (x, y, idx)
}

#[test]
fn soa_subset_moments_equal_the_gathered_points_bit_for_bit() {
    let truth = Line::new(0.7, 2.0);
    let pts = add_noise(
        &line_points(&truth, 40, 0.5, 2.5),
        0.02,
        &mut rng_from_seed(3),
    );
    let (x, y, idx) = interleaved(&pts);
    let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
    assert_eq!(set.len(), pts.len());
    let a = Moments::of(&set);
    let b = Moments::of(&pts[..]);
    assert_eq!(a, b);
    assert_eq!(a.line().unwrap(), b.line().unwrap());
    // Weights are indexed by reading, like the coordinates.
    let w: Vec<f64> = (0..x.len()).map(|i| 1.0 + (i % 7) as f64).collect();
    let weighted = set.with_weights(&w).unwrap();
    let mut c = Moments::new();
    for (j, p) in pts.iter().enumerate() {
        c.add(p.x, p.y, w[idx[j]]);
    }
    assert_eq!(Moments::of(&weighted), c);
}

#[test]
fn soa_subset_covariance_matches_monte_carlo() {
    // As glm-fit's TLS Monte-Carlo test, through the view the extractors use.
    let truth = Line::new(0.7, 2.0);
    let clean = line_points(&truth, 40, 0.5, 2.5);
    let sigma = 0.02;
    let (x0, y0, idx) = interleaved(&clean);
    let set = SoaPoints::new(&x0, &y0).unwrap().with_subset(&idx).unwrap();
    let m = Moments::of(&set);
    let pred = m.covariance_unit(&m.line().unwrap()) * (sigma * sigma);
    let mut rng = rng_from_seed(77);
    let samples: Vec<(f64, f64)> = (0..2000)
        .map(|_| {
            let noisy = add_noise(&clean, sigma, &mut rng);
            let (x, y, idx) = interleaved(&noisy);
            let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
            let l = Moments::of(&set).line().unwrap();
            let d = LineDifference::between(&l, &truth);
            (d.d_alpha, d.d_r)
        })
        .collect();
    assert_cov_close(&samples, &pred, 0.1);
}

#[test]
fn invalid_views_are_errors() {
    let (x, y) = ([0.0, 1.0], [0.0, 1.0]);
    assert!(SoaPoints::new(&x, &y[..1]).is_err());
    let s = SoaPoints::new(&x, &y).unwrap();
    assert!(s.with_subset(&[0, 2]).is_err());
    assert!(s.with_weights(&[1.0, f64::NAN]).is_err());
    assert!(s.with_weights(&[1.0]).is_err());
}

#[test]
fn normal_line_agrees_with_line() {
    let mut rng = rng_from_seed(5);
    for k in 0..200 {
        let l = Line::new(-3.1 + 0.031 * k as f64, 0.01 * k as f64);
        let n = NormalLine::of(&l);
        let p = add_noise(&[l.point_at(0.3 * k as f64 - 30.0)], 0.5, &mut rng)[0];
        assert!((n.signed(p.x, p.y) - l.signed_distance(&p)).abs() < 1e-12);
        let back = n.line();
        assert!((back.alpha() - l.alpha()).abs() < 1e-12 && (back.r() - l.r()).abs() < 1e-12);
        let (a, b) = (l.point_at(-1.0), l.point_at(2.0));
        let t = NormalLine::through(a.x, a.y, b.x, b.y).unwrap();
        let d = LineDifference::between(&t.line(), &l);
        assert!(d.d_alpha.abs() < 1e-9 && d.d_r.abs() < 1e-9, "{k}: {d:?}");
    }
}

/// The IRLS the extractors run: Tukey, the sensor-capped robust scale, on a SoA
/// index subset.
fn extractor_irls() -> Irls {
    Irls {
        scale: Scale::SensorCapped {
            sigma: 0.02,
            iterations: 3,
        },
        max_iterations: 10,
        tolerance: 1e-7,
        min_scale: 1e-6,
        ..Irls::tukey()
    }
}

#[test]
fn soa_irls_covariance_matches_monte_carlo() {
    let truth = Line::new(0.7, 2.0);
    let clean = line_points(&truth, 40, 0.5, 2.5);
    let sigma = 0.02;
    let irls = extractor_irls();
    let mut scratch = Vec::new();
    let (x0, y0, idx) = interleaved(&clean);
    let set = SoaPoints::new(&x0, &y0).unwrap().with_subset(&idx).unwrap();
    // The prediction at the noise-free points is degenerate (scale at the floor):
    // predict from one noisy draw instead, the weights are then ≈ 1.
    let noisy = add_noise(&clean, sigma, &mut rng_from_seed(1));
    let (x1, y1, _) = interleaved(&noisy);
    let set1 = SoaPoints::new(&x1, &y1).unwrap().with_subset(&idx).unwrap();
    let pred = irls
        .refine_points(&set1, truth, &mut scratch)
        .unwrap()
        .covariance_unit()
        * (sigma * sigma);
    assert!(irls.refine_points(&set, truth, &mut scratch).is_ok());
    let mut rng = rng_from_seed(78);
    let samples: Vec<(f64, f64)> = (0..2000)
        .map(|_| {
            let noisy = add_noise(&clean, sigma, &mut rng);
            let (x, y, idx) = interleaved(&noisy);
            let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
            let l = irls.refine_points(&set, truth, &mut scratch).unwrap().line;
            let d = LineDifference::between(&l, &truth);
            (d.d_alpha, d.d_r)
        })
        .collect();
    assert_cov_close(&samples, &pred, 0.15);
}

#[test]
fn soa_irls_survives_30_percent_outliers() {
    let irls = extractor_irls();
    let mut scratch = Vec::new();
    let mut misses = 0;
    for seed in 0..200 {
        let (truth, pts) = outlier_scene(seed, 100, 0.3);
        let x: Vec<f64> = pts.iter().map(|p| p.x).collect();
        let y: Vec<f64> = pts.iter().map(|p| p.y).collect();
        let all: Vec<usize> = (0..pts.len()).collect();
        let set = SoaPoints::new(&x, &y).unwrap().with_subset(&all).unwrap();
        // From a start within the Tukey reach, as the extractors' hypotheses are.
        let start = Line::new(truth.alpha() + 0.01, truth.r() + 0.03);
        let out = irls.refine_points(&set, start, &mut scratch).unwrap();
        let d = LineDifference::between(&out.line, &truth);
        misses += (d.d_r.abs() > 0.01 || d.d_alpha.abs() > 1f64.to_radians()) as usize;
    }
    assert!(
        misses <= 2,
        "{misses} of 200 fits missed by more than 1 cm / 1°"
    );
}

#[test]
fn soa_and_slice_irls_agree() {
    // The two entry points run the same loop; only the summation order differs.
    let truth = Line::new(-1.2, 1.5);
    let pts = add_noise(
        &line_points(&truth, 60, -1.0, 1.0),
        0.02,
        &mut rng_from_seed(9),
    );
    let (x, y, idx) = interleaved(&pts);
    let irls = extractor_irls();
    let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
    let a = irls.refine_points(&set, truth, &mut Vec::new()).unwrap();
    let b = irls
        .refine(&pts, None, None, truth, &mut Vec::new())
        .unwrap();
    let d = LineDifference::between(&a.line, &b.line);
    assert!(d.d_alpha.abs() < 1e-12 && d.d_r.abs() < 1e-12, "{d:?}");
    assert_eq!(a.iterations, b.iterations);
}

#[test]
fn msac_cost_on_a_view_equals_the_engine_cost() {
    use glm_fit::{ConsensusCost, MsacCost};
    let (truth, pts) = outlier_scene(4, 60, 0.3);
    let (x, y, idx) = interleaved(&pts);
    let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
    let msac = MsacCost { threshold: 0.06 };
    let on_view = msac.cost_of(&NormalLine::of(&truth), &set);
    let engine = msac.evaluate(&truth, &pts, None, &mut ()).cost;
    assert!(
        (on_view - engine).abs() <= 1e-12 * engine,
        "{on_view} vs {engine}"
    );
}
