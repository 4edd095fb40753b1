//! Hough transform for a single line (SPEC §1.2, thesis §2.6).
//!
//! Each point votes, for every normal angle α of the accumulator, in the cell of
//! `r = x cos α + y sin α`; the most voted cell gives the line, which is then refined
//! by TLS on the points within one cell width of it. The accumulator spans α ∈ [0, π)
//! and a signed r over the data's extent only: r is measured from the centre of the
//! points' bounding box, so memory depends on the data's size, not on its distance
//! from the origin.
use crate::estimators::consensus::{classify, fit_subset, positive_bounds};
use crate::estimators::tls::validate_positive;
use crate::{
    FitError, GlmRng, Line, LineEstimator, LineFit, Point2, ResidualStats, check_positive,
};
use std::f64::consts::PI;

/// Single-line Hough transform with TLS refinement.
///
/// Votes are the point weights (1 when `None`). Ties between cells go to the first
/// cell in (α, r) order, so the result is deterministic. `iterations` counts the TLS
/// refits.
///
/// ```
/// use glm_fit::{Hough, LineEstimator, Point2};
/// let mut pts: Vec<_> = (0..50).map(|i| Point2::new(0.5 + i as f64 * 0.02, 2.0)).collect();
/// pts.extend([Point2::new(0.0, 0.0), Point2::new(1.0, 0.5), Point2::new(0.3, 1.2)]);
/// let fit = Hough::default().fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert!((fit.line.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
/// assert!((fit.line.r() - 2.0).abs() < 1e-9);
/// assert_eq!(fit.inliers.unwrap().len(), 50);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hough {
    /// Δα_H, radians (rounded so that it divides π). Default 1° = π/180.
    pub angle_resolution: f64,
    /// Δr_H, metres. Default 0.01 m.
    pub distance_resolution: f64,
    /// Half-width of the band about the peak line whose points are refitted, metres;
    /// `None` (default) = one cell width Δr_H. Use ≈ 3σ when the noise σ exceeds the
    /// cell width.
    pub refine_band: Option<f64>,
    /// Number of TLS refits, each on the points within the band of the previous line
    /// (≥ 1). Default 2.
    pub refine_rounds: usize,
    /// Largest accumulator size in cells; beyond it the fit fails with
    /// [`FitError::InvalidOption`] instead of allocating. Default 2²² cells (16 MiB).
    pub max_cells: usize,
}

impl Default for Hough {
    fn default() -> Self {
        Hough {
            angle_resolution: PI / 180.0,
            distance_resolution: 0.01,
            refine_band: None,
            refine_rounds: 2,
            max_cells: 1 << 22,
        }
    }
}

impl Hough {
    /// The peak of the accumulator: the centre line of the most voted cell, and its
    /// votes.
    ///
    /// ```
    /// use glm_fit::{Hough, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, i as f64 * 0.1)).collect();
    /// let (line, votes) = Hough::default().peak(&pts, None).unwrap();
    /// assert!(line.alpha().abs() < 1e-12 && (line.r() - 1.0).abs() <= 0.005 && votes == 10.0);
    /// ```
    pub fn peak(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
    ) -> Result<(Line, f64), FitError> {
        validate_positive(points, weights)?;
        let (da, dr) = (self.angle_resolution, self.distance_resolution);
        if !(da.is_finite() && da > 0.0 && da <= PI) {
            return Err(FitError::InvalidOption {
                name: "angle_resolution",
                reason: "must be in (0, π]",
            });
        }
        check_positive("distance_resolution", dr)?;
        let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
        let (x0, y0, x1, y1) = positive_bounds(points, weights);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let half = 0.5 * (x1 - x0).hypot(y1 - y0);
        if half.is_nan() || half <= 0.0 {
            return Err(FitError::Degenerate("all weighted points coincide"));
        }
        let n_alpha = ((PI / da).round() as usize).max(1);
        let step = PI / n_alpha as f64;
        let n_r_f = (2.0 * half / dr).floor() + 1.0;
        let cells_f = n_r_f * n_alpha as f64;
        if cells_f.is_nan() || cells_f > self.max_cells as f64 {
            return Err(FitError::InvalidOption {
                name: "max_cells",
                reason: "the accumulator for this data extent and resolution is too large",
            });
        }
        let n_r = n_r_f as usize;
        let mut acc = vec![0f32; n_alpha * n_r];
        let inv_dr = 1.0 / dr;
        for k in 0..n_alpha {
            let (s, c) = (k as f64 * step).sin_cos();
            let row = &mut acc[k * n_r..(k + 1) * n_r];
            for (i, p) in points.iter().enumerate() {
                let a = weight(i);
                if a > 0.0 {
                    let rl = (p.x - cx) * c + (p.y - cy) * s + half;
                    let idx = ((rl * inv_dr) as usize).min(n_r - 1);
                    row[idx] += a as f32;
                }
            }
        }
        let mut best = (0usize, f32::NEG_INFINITY);
        for (i, &v) in acc.iter().enumerate() {
            if v > best.1 {
                best = (i, v);
            }
        }
        let (k, ir) = (best.0 / n_r, best.0 % n_r);
        let alpha = k as f64 * step;
        let (s, c) = alpha.sin_cos();
        let r_local = -half + (ir as f64 + 0.5) * dr;
        Ok((Line::new(alpha, r_local + cx * c + cy * s), best.1 as f64))
    }
}

impl LineEstimator for Hough {
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        _rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        let band = self.refine_band.unwrap_or(self.distance_resolution);
        check_positive("refine_band", band)?;
        // `classify` keeps abs(e) < band; "within one cell width" includes it.
        let band = band * (1.0 + 1e-12);
        let (mut line, _) = self.peak(points, weights)?;
        // Invariant: `inliers` are the points within the band of `line`.
        let mut inliers = Vec::new();
        classify(&line, points, weights, band, &mut inliers);
        let mut moments = None;
        let mut rounds = 0;
        for _ in 0..self.refine_rounds.max(1) {
            if inliers.len() < 2 {
                break;
            }
            let Ok((l, m)) = fit_subset(points, weights, &inliers) else {
                break;
            };
            line = l;
            moments = Some(m);
            rounds += 1;
            classify(&line, points, weights, band, &mut inliers);
        }
        let Some(m) = moments else {
            return Err(FitError::NoConsensus(
                "fewer than two distinct points within one cell of the Hough peak",
            ));
        };
        Ok(LineFit {
            line,
            covariance_unit: m.covariance_unit(&line),
            residuals: ResidualStats::of(&line, points, inliers.iter().copied()),
            inliers: Some(inliers),
            iterations: rounds,
            converged: true,
        })
    }
}
