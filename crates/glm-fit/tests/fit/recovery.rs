//! Noise-free recovery.
use super::*;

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
