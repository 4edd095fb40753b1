//! The IRLS (Beaton–Tukey) refinement shared by WSAC and WSAC-GE (SPEC §1.2, §2.5 (c),
//! §2.6 step 4; thesis §4.5.4).
//!
//! It runs glm-fit's [`Irls`] on reading indices of a [`Scan`](crate::Scan)'s
//! struct-of-arrays points (a [`SoaPoints`] view), so it never copies them and never
//! allocates once its residual buffer has grown.
use glm_fit::{Irls, Line, Matrix2, RobustLoss, Scale, SoaPoints};
use serde::{Deserialize, Serialize};

/// The scale that divides residuals before the Tukey weight in IRLS.
///
/// ```
/// use glm_extract::RefineScale;
/// assert_eq!(glm_extract::RefineOptions::default().scale, RefineScale::Robust);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RefineScale {
    /// The sensor noise σ of the extractor's options.
    Sensor,
    /// `min(σ, 1.4826 · median |e|)` re-estimated in the first three iterations
    /// (SPEC §1.2's robust scale, capped by the sensor σ so that contamination never
    /// widens the weights), floored at 1 µm: glm-fit's
    /// [`Scale::SensorCapped`](glm_fit::Scale::SensorCapped). On noise-free data this
    /// rejects the few points of a neighbouring wall that fall inside the band near a
    /// corner, so that the fit is exact; on noisy data it behaves like
    /// [`RefineScale::Sensor`].
    Robust,
}

/// Options of the IRLS refinement with Beaton–Tukey weights.
///
/// ```
/// let o = glm_extract::RefineOptions::default();
/// assert_eq!(o.max_iterations, 10);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RefineOptions {
    /// Largest number of IRLS iterations. Default 10.
    pub max_iterations: usize,
    /// Convergence tolerance on both |Δα| (rad) and |Δr| (m) between iterations.
    /// Default 1e-7 (far below the noise; on noise-free data the robust scale makes
    /// the weights 0 or 1 and IRLS stops at the exact fit).
    pub tolerance: f64,
    /// Residual scale. Default [`RefineScale::Robust`].
    pub scale: RefineScale,
    /// The sensor's range noise σ_r (metres) that the refined line's (α, r) covariance
    /// is computed for, and so what the precision gates (`max_alpha_std`, `max_r_std`)
    /// compare against. Default 0.02 m, the benchmark laser's σ_r (SPEC §3, table 5.2).
    ///
    /// It is kept apart from the Tukey scale σ of the weights: σ is a weight width
    /// that may be tuned below the noise (a tighter band), and a covariance computed
    /// for that σ would claim a precision the readings do not have, letting the gates
    /// pass lines that a σ at the sensor's noise rejects.
    #[serde(default = "default_sensor_sigma")]
    pub sensor_sigma: f64,
}

fn default_sensor_sigma() -> f64 {
    0.02
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            max_iterations: 10,
            tolerance: 1e-7,
            scale: RefineScale::Robust,
            sensor_sigma: default_sensor_sigma(),
        }
    }
}

/// Iterations in which the robust scale is re-estimated.
const ROBUST_SCALE_ITERATIONS: usize = 3;

/// Smallest robust scale, metres.
const SCALE_FLOOR: f64 = 1e-6;

/// A refined line and its (α, r) covariance for the sensor noise
/// [`RefineOptions::sensor_sigma`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Refined {
    pub line: Line,
    pub covariance: Matrix2,
}

/// glm-fit's IRLS ([`Irls::refine_points`]) with Tukey weights `w_T(e / scale, k)` on
/// the readings `idx` of the SoA points `x`, `y`, starting from `start`; the covariance
/// is for the noise `options.sensor_sigma`. `None` when
/// fewer than two points keep a positive weight (or they coincide).
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine_tukey(
    x: &[f64],
    y: &[f64],
    idx: &[usize],
    start: Line,
    sigma: f64,
    k: f64,
    options: &RefineOptions,
    resid: &mut Vec<f64>,
) -> Option<Refined> {
    let points = SoaPoints::new(x, y).ok()?.with_subset(idx).ok()?;
    let irls = Irls {
        loss: RobustLoss::Tukey { k },
        scale: match options.scale {
            RefineScale::Sensor => Scale::Known(sigma),
            RefineScale::Robust => Scale::SensorCapped {
                sigma,
                iterations: ROBUST_SCALE_ITERATIONS,
            },
        },
        max_iterations: options.max_iterations.max(1),
        tolerance: options.tolerance,
        min_scale: SCALE_FLOOR,
        ..Irls::tukey()
    };
    let out = irls.refine_points(&points, start, resid).ok()?;
    Some(Refined {
        line: out.line,
        covariance: out.covariance_unit() * (options.sensor_sigma * options.sensor_sigma),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn exact_on_noise_free_line_with_contamination() {
        // 30 points on y = 1 plus 3 points 2–4 cm off (a neighbouring wall).
        let mut x: Vec<f64> = (0..30).map(|i| -1.0 + 0.05 * i as f64).collect();
        let mut y = vec![1.0; 30];
        x.extend([0.5, 0.52, 0.54]);
        y.extend([1.02, 1.03, 1.04]);
        let idx: Vec<usize> = (0..33).collect();
        let start = Line::new(1.55, 1.01);
        let mut buf = Vec::new();
        let o = RefineOptions::default();
        let r = refine_tukey(&x, &y, &idx, start, 0.02, 4.685, &o, &mut buf).unwrap();
        assert!((r.line.alpha() - PI / 2.0).abs() < 1e-9);
        assert!((r.line.r() - 1.0).abs() < 1e-9);
        // With the sensor scale the contamination biases the fit.
        let o = RefineOptions {
            scale: RefineScale::Sensor,
            ..o
        };
        let s = refine_tukey(&x, &y, &idx, start, 0.02, 4.685, &o, &mut buf).unwrap();
        assert!((s.line.r() - 1.0).abs() > 1e-4);
    }

    #[test]
    fn too_few_points() {
        let mut buf = Vec::new();
        let o = RefineOptions::default();
        let l = Line::new(0.0, 1.0);
        assert!(refine_tukey(&[1.0], &[0.0], &[0], l, 0.02, 4.685, &o, &mut buf).is_none());
        // Two points far outside the Tukey support of the start line.
        assert!(
            refine_tukey(
                &[5.0, 5.0],
                &[0.0, 1.0],
                &[0, 1],
                l,
                0.02,
                4.685,
                &o,
                &mut buf
            )
            .is_none()
        );
    }

    #[test]
    fn covariance_is_for_the_sensor_noise_not_the_tukey_scale() {
        // 40 points on x = 2 with a ±1 cm zigzag: every weight stays near 1 for both σ.
        let y: Vec<f64> = (0..40).map(|i| -0.4 + 0.02 * i as f64).collect();
        let x: Vec<f64> = (0..40).map(|i| 2.0 + 0.01 * (i % 2) as f64).collect();
        let idx: Vec<usize> = (0..40).collect();
        let start = Line::new(0.0, 2.0);
        let o = RefineOptions {
            scale: RefineScale::Sensor,
            ..Default::default()
        };
        let std_r = |sigma: f64, o: &RefineOptions| {
            let r = refine_tukey(&x, &y, &idx, start, sigma, 4.685, o, &mut Vec::new()).unwrap();
            r.covariance[(1, 1)].sqrt()
        };
        let (tight, wide) = (std_r(0.01, &o), std_r(0.03, &o));
        // A tighter Tukey scale does not make the line look more precise.
        assert!((tight / wide - 1.0).abs() < 0.05, "{tight} vs {wide}");
        // sqrt(1/n) · σ_r for a line through n equally weighted points.
        let expected = 0.02 / (40f64).sqrt();
        assert!((wide / expected - 1.0).abs() < 0.05, "{wide} vs {expected}");
        let doubled = RefineOptions {
            sensor_sigma: 0.04,
            ..o
        };
        assert!((std_r(0.03, &doubled) / wide - 2.0).abs() < 1e-9);
    }
}
