//! The IRLS loop (SPEC §1.2) on reading indices of struct-of-arrays points at weight 1
//! (the refinement of WSAC and WSAC-GE, SPEC §2.5–2.6): the points are copied once
//! into one record each (x, y and the moment terms about the shift), the residuals
//! about a line are computed once for both the robust scale and the weights, each
//! line's (sin α, cos α) once, and the weights of the last solve are kept for the
//! squared-weight sums of the covariance.
//!
//! Every value is the one [`Irls::refine_points`]'s general loop computes (the same
//! expressions in the same order, summed point by point in the set's order), so the
//! outcome is the same to the last bit; the loop only avoids recomputing.
use crate::estimators::irls::{Irls, IrlsOutcome, Scale};
use crate::estimators::tls::require_two;
use crate::{FitError, Line, LineDifference, Moments, RobustLoss};

/// f64 per point record: x, y, then the terms 1, u, v, u², v², uv of the moment sums
/// (u = x − shift_x, v = y − shift_y).
const REC: usize = 8;

/// The scratch regions of one run over `n` points.
struct Regions<'a> {
    rec: &'a [f64],
    // Signed residuals about the current line (when `fresh`) and their absolute
    // values (reordered by the scale's selection).
    d: &'a mut [f64],
    abs: &'a mut [f64],
    // The weights of the current solve and of the last successful one.
    w: [&'a mut [f64]; 2],
}

impl Irls {
    /// [`Irls::refine_points`]'s loop for `xs[subset[j]]`, `ys[subset[j]]` at weight 1,
    /// after `check` and the start line's validation.
    pub(crate) fn run_soa(
        &self,
        xs: &[f64],
        ys: &[f64],
        subset: &[usize],
        initial: Line,
        scratch: &mut Vec<f64>,
    ) -> Result<IrlsOutcome, FitError> {
        match self.loss {
            RobustLoss::LeastSquares => self.soa_loop(xs, ys, subset, initial, scratch, |_| 1.0),
            // The branch-free forms of `Irls::solve`, the same values.
            RobustLoss::Huber { k } => {
                self.soa_loop(xs, ys, subset, initial, scratch, move |e: f64| {
                    k / e.abs().max(k)
                })
            }
            RobustLoss::Tukey { k } => {
                self.soa_loop(xs, ys, subset, initial, scratch, move |e: f64| {
                    let q = e / k;
                    let u = (1.0 - q * q).max(0.0);
                    u * u
                })
            }
            RobustLoss::Cauchy { k } => {
                let ik = 1.0 / k;
                self.soa_loop(xs, ys, subset, initial, scratch, move |e: f64| {
                    let q = e * ik;
                    1.0 / (1.0 + q * q)
                })
            }
        }
    }

    #[inline(always)]
    fn soa_loop<W: Fn(f64) -> f64>(
        &self,
        xs: &[f64],
        ys: &[f64],
        subset: &[usize],
        initial: Line,
        scratch: &mut Vec<f64>,
        wf: W,
    ) -> Result<IrlsOutcome, FitError> {
        let n = subset.len();
        // Validate (the first non-finite point by position) and copy.
        let mut shift = None;
        for (j, &i) in subset.iter().enumerate() {
            let (x, y) = (xs[i], ys[i]);
            if !(x.is_finite() && y.is_finite()) {
                return Err(FitError::NonFinitePoint { index: j });
            }
            shift.get_or_insert((x, y));
        }
        require_two(n, n)?;
        let (sx, sy) = shift.unwrap_or((0.0, 0.0));
        let need = n * (REC + 4);
        if scratch.len() < need {
            scratch.resize(need, 0.0);
        }
        let (rec, rest) = scratch[..need].split_at_mut(n * REC);
        for (r, &i) in rec.chunks_exact_mut(REC).zip(subset) {
            let (x, y) = (xs[i], ys[i]);
            let (u, v) = (x - sx, y - sy);
            r.copy_from_slice(&[x, y, 1.0, u, v, u * u, v * v, u * v]);
        }
        let (d, rest) = rest.split_at_mut(n);
        let (abs, rest) = rest.split_at_mut(n);
        let (w0, w1) = rest.split_at_mut(n);
        let mut reg = Regions {
            rec,
            d,
            abs,
            w: [w0, w1],
        };
        let mut line = initial;
        let mut trig = line.alpha().sin_cos();
        // Whether `reg.d` holds the residuals about `line`.
        let mut fresh = false;
        let mut sigma = match self.scale {
            Scale::Known(s) => s,
            _ => {
                fresh = true;
                self.soa_scale(&mut reg, &line, trig)
            }
        };
        let mut iterations = 0;
        let mut converged = false;
        let mut last_weights_from = line;
        // The last successful solve: its moments, weight slot and scale.
        let mut last: Option<(Moments, usize, f64)> = None;
        // The weights of the solve in progress go to reg.w[cur].
        let mut cur = 0;
        while iterations < self.max_iterations {
            let again = match self.scale {
                Scale::Known(_) | Scale::Mad => false,
                Scale::MadEachIteration => iterations > 0,
                Scale::SensorCapped { iterations: re, .. } => iterations > 0 && iterations < re,
            };
            if again {
                sigma = self.soa_scale(&mut reg, &line, trig);
                fresh = true;
            }
            let m = soa_solve(
                &mut reg,
                cur,
                &line,
                trig,
                fresh,
                1.0 / sigma,
                (sx, sy),
                &wf,
            );
            fresh = false;
            iterations += 1;
            let (new, new_trig) = match m.line_and_trig() {
                Ok(l) => l,
                // A later iteration left fewer than two points: keep the last line.
                Err(_) if iterations > 1 => break,
                Err(_) if self.loss_k().is_finite() => {
                    return Err(FitError::NoConsensus(
                        "fewer than two distinct points keep a positive robust weight",
                    ));
                }
                Err(e) => return Err(e),
            };
            let diff = LineDifference::between(&new, &line);
            last_weights_from = line;
            last = Some((m, cur, sigma));
            cur = 1 - cur;
            line = new;
            trig = new_trig.unwrap_or_else(|| line.alpha().sin_cos());
            if diff.d_alpha.abs() <= self.tolerance && diff.d_r.abs() <= self.tolerance {
                converged = true;
                break;
            }
        }
        // The squared-weight sums of the last solve's weights (the covariance).
        // As the general loop, they are the weights about that solve's line at the
        // final σ: when a failed solve after a new scale ended the loop, recomputed.
        let moments = match last {
            Some((m, mut k, used)) => {
                // The count of the last solve's own weights (as the general loop).
                let count = positive(reg.w[k]);
                if used.to_bits() != sigma.to_bits() {
                    k = 1 - k;
                    let trig = last_weights_from.alpha().sin_cos();
                    let inv = 1.0 / sigma;
                    soa_solve(
                        &mut reg,
                        k,
                        &last_weights_from,
                        trig,
                        false,
                        inv,
                        (sx, sy),
                        &wf,
                    );
                }
                let mut w2 = [0.0; 6];
                for (r, &w) in reg.rec.chunks_exact(REC).zip(reg.w[k].iter()) {
                    let t = &r[2..REC];
                    for q in 0..6 {
                        w2[q] += w * w * t[q];
                    }
                }
                m.with_squared_sums_of(&Moments::from_sums((sx, sy), 0, [0.0; 6], w2))
                    .with_count(count)
            }
            None => {
                // No solve: the sums of both kinds about the start line.
                let trig = last_weights_from.alpha().sin_cos();
                let m = soa_solve(
                    &mut reg,
                    0,
                    &last_weights_from,
                    trig,
                    false,
                    1.0 / sigma,
                    (sx, sy),
                    &wf,
                );
                let mut w2 = [0.0; 6];
                for (r, &w) in reg.rec.chunks_exact(REC).zip(reg.w[0].iter()) {
                    let t = &r[2..REC];
                    for q in 0..6 {
                        w2[q] += w * w * t[q];
                    }
                }
                m.with_squared_sums_of(&Moments::from_sums((sx, sy), 0, [0.0; 6], w2))
                    .with_count(positive(reg.w[0]))
            }
        };
        Ok(IrlsOutcome {
            line,
            moments,
            scale: sigma,
            iterations,
            converged,
        })
    }

    /// The robust scale about `line` (`trig` its sin, cos), leaving the signed
    /// residuals in `reg.d`.
    #[inline(always)]
    fn soa_scale(&self, reg: &mut Regions<'_>, line: &Line, (s, c): (f64, f64)) -> f64 {
        let r = line.r();
        for ((p, d), a) in reg
            .rec
            .chunks_exact(REC)
            .zip(reg.d.iter_mut())
            .zip(reg.abs.iter_mut())
        {
            let e = p[0] * c + p[1] * s - r;
            *d = e;
            *a = e.abs();
        }
        self.scale_of_abs(reg.abs)
    }
}

/// One reweighting step: the weighted moment sums with the weights `wf(e / σ)` about
/// `line` (the residuals taken from `reg.d` when `fresh`), the weights kept in
/// `reg.w[slot]`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn soa_solve<W: Fn(f64) -> f64>(
    reg: &mut Regions<'_>,
    slot: usize,
    line: &Line,
    (s, c): (f64, f64),
    fresh: bool,
    inv: f64,
    shift: (f64, f64),
    wf: &W,
) -> Moments {
    let r = line.r();
    let mut acc = [0.0f64; 6];
    let weights = &mut *reg.w[slot];
    let mut add = |w: f64, p: &[f64]| {
        let t = &p[2..REC];
        for q in 0..6 {
            acc[q] += w * t[q];
        }
    };
    if fresh {
        for ((p, &d), wo) in reg
            .rec
            .chunks_exact(REC)
            .zip(reg.d.iter())
            .zip(weights.iter_mut())
        {
            let w = wf(d * inv);
            *wo = w;
            add(w, p);
        }
    } else {
        for (p, wo) in reg.rec.chunks_exact(REC).zip(weights.iter_mut()) {
            let w = wf((p[0] * c + p[1] * s - r) * inv);
            *wo = w;
            add(w, p);
        }
    }
    // Only whether two weights are positive matters to the solve (the line needs two
    // points); the count of the final weights is taken once, at the end.
    Moments::from_sums(shift, positive_up_to_two(weights), acc, [0.0; 6])
}

/// The number of positive weights in `w`, counted up to 2.
#[inline(always)]
fn positive_up_to_two(w: &[f64]) -> usize {
    let mut count = 0;
    for &x in w {
        count += (x > 0.0) as usize;
        if count == 2 {
            break;
        }
    }
    count
}

/// The number of positive weights in `w`.
#[inline(always)]
fn positive(w: &[f64]) -> usize {
    w.iter().fold(0, |k, &x| k + (x > 0.0) as usize)
}

#[cfg(test)]
mod tests {
    use crate::{GlmRng, Irls, Line, PointSet, RobustLoss, Scale, SoaPoints, rng_from_seed};
    use rand::RngExt;

    /// The same points without the SoA view: the general loop.
    struct Plain<'a>(SoaPoints<'a>);

    impl PointSet for Plain<'_> {
        fn len(&self) -> usize {
            self.0.len()
        }
        fn xy(&self, j: usize) -> (f64, f64) {
            self.0.xy(j)
        }
    }

    fn noisy_wall(rng: &mut GlmRng, n: usize) -> (Vec<f64>, Vec<f64>) {
        let (a, r) = (rng.random_range(-3.0..3.0), rng.random_range(0.3..6.0));
        let (s, c) = f64::sin_cos(a);
        let mut x = Vec::new();
        let mut y = Vec::new();
        for _ in 0..n {
            let t = rng.random_range(-2.0..2.0);
            let mut e = rng.random_range(-0.03..0.03);
            if rng.random_bool(0.15) {
                e += rng.random_range(-0.3..0.3); // another surface
            }
            if rng.random_bool(0.1) {
                e = 0.0; // noise-free readings
            }
            x.push(c * (r + e) - s * t);
            y.push(s * (r + e) + c * t);
        }
        (x, y)
    }

    #[test]
    fn soa_loop_equals_the_general_loop_to_the_bit() {
        let mut rng = rng_from_seed(13);
        let losses = [
            RobustLoss::tukey(),
            RobustLoss::huber(),
            RobustLoss::cauchy(),
            RobustLoss::LeastSquares,
        ];
        let scales = [
            Scale::Known(0.02),
            Scale::Mad,
            Scale::MadEachIteration,
            Scale::SensorCapped {
                sigma: 0.02,
                iterations: 3,
            },
            Scale::SensorCapped {
                sigma: 0.005,
                iterations: 10,
            },
        ];
        let (mut s1, mut s2) = (Vec::new(), Vec::new());
        let mut compared = 0;
        for case in 0..300 {
            let n = 2 + case % 70;
            let (x, y) = noisy_wall(&mut rng, n + 5);
            // A subset in scan order, skipping some readings.
            let idx: Vec<usize> = (0..n + 5).filter(|i| i % 7 != 3).take(n).collect();
            let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
            let start = Line::new(rng.random_range(-3.0..3.0), rng.random_range(0.0..5.0));
            for loss in losses {
                for scale in scales {
                    let irls = Irls {
                        loss,
                        scale,
                        max_iterations: 1 + case % 12,
                        tolerance: if case % 3 == 0 { 0.0 } else { 1e-7 },
                        min_scale: 1e-6,
                        ..Irls::tukey()
                    };
                    let a = irls.refine_points(&set, start, &mut s1);
                    let b = irls.refine_points(&Plain(set), start, &mut s2);
                    // Debug prints every f64 exactly (and tells −0 from +0).
                    assert_eq!(format!("{a:?}"), format!("{b:?}"), "case {case}");
                    compared += a.is_ok() as usize;
                }
            }
        }
        assert!(compared > 4000, "{compared}");
    }

    #[test]
    fn capped_scale_equals_its_definition() {
        // σ = min(σ_sensor, 1.4826 · upper median) floored, against the sorted residuals.
        let mut rng = rng_from_seed(21);
        for case in 0..3000 {
            let n = 1 + case % 90;
            let sigma = [0.02, 0.005, 1e-7][case % 3];
            let irls = Irls {
                scale: Scale::SensorCapped {
                    sigma,
                    iterations: 3,
                },
                min_scale: 1e-6,
                ..Irls::tukey()
            };
            let spread = [0.003, 0.013, 0.02, 0.1][case % 4];
            let mut abs: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..spread)).collect();
            let mut sorted = abs.clone();
            sorted.sort_by_key(|e| e.to_bits());
            let expected = (1.4826 * sorted[n / 2]).min(sigma).max(1e-6);
            assert_eq!(irls.scale_of_abs(&mut abs).to_bits(), expected.to_bits());
        }
    }

    #[test]
    fn soa_loop_reports_the_general_errors() {
        let x = [0.0, f64::NAN, 1.0];
        let y = [1.0, 1.0, 1.0];
        let irls = Irls::tukey();
        let mut s = Vec::new();
        let set = SoaPoints::new(&x, &y)
            .unwrap()
            .with_subset(&[0, 2, 1])
            .unwrap();
        let a = irls.refine_points(&set, Line::new(1.5, 1.0), &mut s);
        let b = irls.refine_points(&Plain(set), Line::new(1.5, 1.0), &mut s);
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        assert!(a.is_err());
        let one = SoaPoints::new(&x, &y).unwrap().with_subset(&[0]).unwrap();
        let a = irls.refine_points(&one, Line::new(1.5, 1.0), &mut s);
        assert_eq!(
            format!("{a:?}"),
            format!(
                "{:?}",
                irls.refine_points(&Plain(one), Line::new(1.5, 1.0), &mut s)
            )
        );
        // Far from the start line: no point keeps a positive Tukey weight.
        let known = Irls {
            scale: Scale::Known(0.02),
            ..Irls::tukey()
        };
        let two = SoaPoints::new(&x, &y)
            .unwrap()
            .with_subset(&[0, 2])
            .unwrap();
        let far = Line::new(0.0, 9.0);
        let a = known.refine_points(&two, far, &mut s);
        assert!(a.is_err());
        assert_eq!(
            format!("{a:?}"),
            format!("{:?}", known.refine_points(&Plain(two), far, &mut s))
        );
    }
}
