//! The IRLS (Beaton–Tukey) refinement shared by WSAC and WSAC-GE (SPEC §1.2, §2.5 (c),
//! §2.6 step 4; thesis §4.5.4).
//!
//! It runs glm-fit's [`Irls`] on reading indices of a [`Scan`](crate::Scan)'s
//! struct-of-arrays points (a [`SoaPoints`] view), so it never copies them and never
//! allocates once its residual buffer has grown. With
//! [`RefineOptions::along_beam`] the IRLS line is then refitted under the laser's
//! along-beam error model (SPEC §3, case C).
use glm_fit::{Irls, Line, Matrix2, NormalLine, RobustLoss, Scale, SoaPoints, tukey_weight};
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
    /// Beyond the thesis: the laser's error model in the fit (SPEC §3: case-C noise
    /// N(0, σ_r²) along the beam). A reading at incidence β (between its beam and the
    /// line's normal) then lies off the line by σ_r·|cos β| in standard deviation, so
    /// after the IRLS above, the line is refitted by weighted TLS with weights
    /// `w_T(e / (s·c), k) / c²`, c = max(|cos β|, [`MIN_BEAM_COS`]), s the scale of
    /// [`RefineOptions::scale`] on the residuals `e / c`, iterated to the
    /// same tolerance: the maximum-likelihood line of that model, with Tukey's
    /// rejection measured in each reading's own standard deviation. The readings must
    /// be in the sensor frame (the sensor at the origin). The covariance stays the
    /// isotropic one of the IRLS (what the precision gates were set for). Default
    /// false: on the simulator's tuning seeds it lowers WSAC-GE's mean |Δr| from 4.77
    /// to 4.51 mm, but it runs in every refinement and makes WSAC-GE 50–70 % slower
    /// on real scans (docs/algorithms.md, "The laser's error model in the fit").
    #[serde(default = "default_along_beam")]
    pub along_beam: bool,
}

/// Smallest |cos β| of [`RefineOptions::along_beam`] (incidence 84°): it bounds a
/// reading's weight at 100 times a head-on one's.
pub const MIN_BEAM_COS: f64 = 0.1;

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
            along_beam: false,
        }
    }
}

fn default_along_beam() -> bool {
    false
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
    let line = if options.along_beam {
        along_beam_fit(x, y, idx, out.line, sigma, k, options, resid)
    } else {
        out.line
    };
    Some(Refined {
        line,
        covariance: out.covariance_unit() * (options.sensor_sigma * options.sensor_sigma),
    })
}

/// |cos β| of the reading (x, y) seen from the origin against the normal of `h`,
/// at least [`MIN_BEAM_COS`].
fn beam_cos(h: &NormalLine, x: f64, y: f64) -> f64 {
    cos_at(h, x, y, x.hypot(y))
}

/// [`beam_cos`] with the reading's range `rho` given.
fn cos_at(h: &NormalLine, x: f64, y: f64, rho: f64) -> f64 {
    if rho > 0.0 {
        ((x * h.cos() + y * h.sin()) / rho).abs().max(MIN_BEAM_COS)
    } else {
        1.0
    }
}

/// The weighted TLS iteration of [`RefineOptions::along_beam`] from `start`; `start`
/// itself when fewer than two readings keep a positive weight. The scale of the
/// standardised residuals `e / c` is `min(σ, 1.4826 · median |e / c|)` about
/// `start`, floored at [`SCALE_FLOOR`], as [`RefineScale::Robust`] (with
/// [`RefineScale::Sensor`], σ).
#[allow(clippy::too_many_arguments)]
fn along_beam_fit(
    x: &[f64],
    y: &[f64],
    idx: &[usize],
    start: Line,
    sigma: f64,
    k: f64,
    options: &RefineOptions,
    buf: &mut Vec<f64>,
) -> Line {
    let scale = match options.scale {
        RefineScale::Sensor => sigma,
        RefineScale::Robust => {
            let h = NormalLine::of(&start);
            buf.clear();
            buf.extend(
                idx.iter()
                    .map(|&i| (h.signed(x[i], y[i]) / beam_cos(&h, x[i], y[i])).abs()),
            );
            if buf.is_empty() {
                return start;
            }
            let mid = buf.len() / 2;
            let median = *buf.select_nth_unstable_by(mid, f64::total_cmp).1;
            (glm_fit::MAD_TO_SIGMA * median).min(sigma).max(SCALE_FLOOR)
        }
    };
    // buf[..n]: the readings' ranges; buf[n..]: their weights in this iteration.
    let n = idx.len();
    buf.clear();
    buf.extend(idx.iter().map(|&i| x[i].hypot(y[i])));
    buf.resize(2 * n, 0.0);
    let (ranges, weights) = buf.split_at_mut(n);
    let mut line = start;
    for _ in 0..options.max_iterations.max(1) {
        let h = NormalLine::of(&line);
        for ((w, &rho), &i) in weights.iter_mut().zip(ranges.iter()).zip(idx) {
            let c = cos_at(&h, x[i], y[i], rho);
            *w = tukey_weight(h.signed(x[i], y[i]) / (scale * c), k) / (c * c);
        }
        // Two passes: the weighted mean, then the moments about it.
        let (mut sw, mut sx, mut sy, mut used) = (0.0, 0.0, 0.0, 0usize);
        for (&w, &i) in weights.iter().zip(idx) {
            if w > 0.0 {
                sw += w;
                sx += w * x[i];
                sy += w * y[i];
                used += 1;
            }
        }
        if used < 2 || sw <= 0.0 {
            return line;
        }
        let (mx, my) = (sx / sw, sy / sw);
        let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
        for (&w, &i) in weights.iter().zip(idx) {
            let (dx, dy) = (x[i] - mx, y[i] - my);
            sxx += w * dx * dx;
            syy += w * dy * dy;
            sxy += w * dx * dy;
        }
        // The normal of the weighted TLS line: the eigenvector of the smaller
        // eigenvalue of the scatter matrix.
        let alpha = 0.5 * (-2.0 * sxy).atan2(syy - sxx);
        let next = Line::new(alpha, mx * alpha.cos() + my * alpha.sin());
        if !next.is_finite() {
            return line;
        }
        let d = glm_fit::LineSimilarity::default().difference(&next, &line);
        line = next;
        if d.d_alpha.abs() < options.tolerance && d.d_r.abs() < options.tolerance {
            break;
        }
    }
    line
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

    /// Readings of the wall y = 2 seen from the origin over beams 15°…165°, the
    /// noise N(0, σ_r²) along each beam (SPEC §3's case C).
    fn wall_readings(rng: &mut glm_fit::GlmRng, noise: f64) -> (Vec<f64>, Vec<f64>) {
        use rand_distr::{Distribution, StandardNormal};
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for k in 0..=300 {
            let phi = (15.0 + 0.5 * k as f64).to_radians();
            let e: f64 = StandardNormal.sample(rng);
            let rho = 2.0 / phi.sin() + noise * e;
            x.push(rho * phi.cos());
            y.push(rho * phi.sin());
        }
        (x, y)
    }

    #[test]
    fn along_beam_fit_is_exact_without_noise_and_beats_the_isotropic_one_with_it() {
        let mut rng = glm_fit::rng_from_seed(5);
        let start = Line::new(PI / 2.0 + 0.01, 2.01);
        let beam = RefineOptions {
            along_beam: true,
            ..RefineOptions::default()
        };
        let iso = RefineOptions {
            along_beam: false,
            ..beam
        };
        let mut buf = Vec::new();
        let (x, y) = wall_readings(&mut rng, 0.0);
        let idx: Vec<usize> = (0..x.len()).collect();
        let r = refine_tukey(&x, &y, &idx, start, 0.02, 4.685, &beam, &mut buf).unwrap();
        assert!((r.line.r() - 2.0).abs() < 1e-9 && (r.line.alpha() - PI / 2.0).abs() < 1e-9);
        let (mut e_beam, mut e_iso) = (0.0, 0.0);
        for _ in 0..200 {
            let (x, y) = wall_readings(&mut rng, 0.02);
            let b = refine_tukey(&x, &y, &idx, start, 0.02, 4.685, &beam, &mut buf).unwrap();
            let i = refine_tukey(&x, &y, &idx, start, 0.02, 4.685, &iso, &mut buf).unwrap();
            e_beam += (b.line.r() - 2.0).abs();
            e_iso += (i.line.r() - 2.0).abs();
            // The covariance is the isotropic one in both.
            assert_eq!(b.covariance, i.covariance);
        }
        // Most readings are far from head-on, where the along-beam noise is mostly
        // along the wall: the model's weights use that.
        assert!(e_beam < 0.8 * e_iso, "{e_beam} vs {e_iso}");
    }
}
