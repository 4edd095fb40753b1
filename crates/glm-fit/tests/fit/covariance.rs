//! Covariance against Monte Carlo.
use super::*;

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
