//! Shared helpers of the glm-fit integration tests: synthetic scenes and errors.
#![allow(dead_code)]
use glm_fit::{GlmRng, Line, LineDifference, LineEstimator, Point2};
use rand::RngExt;
use rand_distr::{Distribution, Normal};

/// `n` noise-free points of `line` at coordinates evenly spread over [t0, t1].
pub fn line_points(line: &Line, n: usize, t0: f64, t1: f64) -> Vec<Point2> {
    (0..n)
        .map(|i| line.point_at(t0 + (t1 - t0) * i as f64 / (n - 1) as f64))
        .collect()
}

/// Adds isotropic Gaussian noise σ to each coordinate.
pub fn add_noise(points: &[Point2], sigma: f64, rng: &mut GlmRng) -> Vec<Point2> {
    let normal = Normal::new(0.0, sigma).unwrap();
    points
        .iter()
        .map(|p| Point2::new(p.x + normal.sample(rng), p.y + normal.sample(rng)))
        .collect()
}

/// The robustness scene of issue 2: `inliers` points on a 3 m segment with σ = 2 cm
/// plus gross outliers uniform in the 5 m × 5 m box [−2.5, 2.5]², making up
/// `outlier_fraction` of all points. Segment centre uniform in [−0.5, 0.5]²,
/// direction uniform. Returns the true line and the points (inliers first).
///
/// The segment sits near the origin because r is measured there: the noise-limited
/// (Cramér–Rao) spread of r is σ_r² ≈ σ²/n + t_c² σ²/Σt², t_c the distance along the
/// line from the foot to the data; near the origin it is ≈ 2 mm, far below the 1 cm
/// tolerance, so a miss means the estimator was not robust rather than unlucky noise.
/// (With the segment 3 m from the origin even the optimal estimator misses 1 cm in
/// ≈ 5 % of draws.)
pub fn outlier_scene(seed: u64, inliers: usize, outlier_fraction: f64) -> (Line, Vec<Point2>) {
    let mut rng = glm_fit::rng_from_seed(seed);
    let cx = rng.random_range(-0.5..0.5);
    let cy = rng.random_range(-0.5..0.5);
    let phi: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let line = Line::from_normal_and_point(
        glm_fit::Vector2::new(phi.cos(), phi.sin()),
        Point2::new(cx, cy),
    )
    .unwrap();
    let t_c = line.coordinate(&Point2::new(cx, cy));
    let clean: Vec<Point2> = (0..inliers)
        .map(|_| line.point_at(t_c + rng.random_range(-1.5..1.5)))
        .collect();
    let mut pts = add_noise(&clean, 0.02, &mut rng);
    let n_out = (inliers as f64 * outlier_fraction / (1.0 - outlier_fraction)).round() as usize;
    for _ in 0..n_out {
        pts.push(Point2::new(
            rng.random_range(-2.5..2.5),
            rng.random_range(-2.5..2.5),
        ));
    }
    (line, pts)
}

/// abs(Δα) in radians and abs(Δr) in metres, in the closer representation.
pub fn errors(a: &Line, b: &Line) -> (f64, f64) {
    let d = LineDifference::between(a, b);
    (d.d_alpha.abs(), d.d_r.abs())
}

/// Every estimator of the crate with its name, default options.
pub fn all_estimators() -> Vec<(&'static str, Box<dyn LineEstimator>)> {
    use glm_fit::*;
    vec![
        ("tls", Box::new(Tls)),
        ("wtls", Box::new(Wtls)),
        ("irls-huber", Box::new(Irls::huber())),
        ("irls-tukey", Box::new(Irls::tukey())),
        ("irls-cauchy", Box::new(Irls::cauchy())),
        (
            "irls-tukey-lms",
            Box::new(Irls {
                start: IrlsStart::lms(),
                ..Irls::tukey()
            }),
        ),
        ("lms", Box::new(Lms::default())),
        ("lqs-0.7", Box::new(Lqs::with_quantile(0.7))),
        ("hough", Box::new(Hough::default())),
        ("ransac", Box::new(Ransac::default())),
        ("ransac-adaptive", Box::new(Ransac::adaptive())),
        ("msac", Box::new(Msac::default())),
        ("mlesac", Box::new(Mlesac::default())),
        ("minipran", Box::new(Minipran::default())),
    ]
}
