//! Correlative scan matching (SPEC §5; Olson 2009, "Real-time correlative scan
//! matching"; Hess et al. 2016, Cartographer's fast correlative matcher): the current
//! scan is scored against a likelihood field of the reference scan at every pose of a
//! translation × rotation window, exhaustively but pruned by branch and bound over
//! max-pooled rasters of the field. The covariance comes from the score surface
//! around the best pose (Olson §IV).
pub use crate::correlative_options::CorrelativeOptions;
use crate::matcher::{assess, check_inputs, nearest_pairs};
use crate::options::OptionsError;
use crate::{Alignment, Keyframe, MatchError, ScanMatcher};
use bnb::{Candidate, Node, Tree, score};
use glm_fit::Pose2;
use nalgebra::{Matrix3, Vector3};
use raster::Raster;
use std::collections::BinaryHeap;
use std::sync::Mutex;

mod bnb;
mod raster;
#[cfg(test)]
mod tests;

/// The best pose of a correlative search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrelativeMatch {
    /// `reference_from_current`.
    pub pose: Pose2,
    /// Mean likelihood-field value of the current points at `pose`, in [0, 1].
    pub score: f64,
    /// Covariance of (x, y, θ) [m², m·rad; …; rad²] from the score surface around
    /// `pose` (Olson §IV, with `exp(N · (score − best))` as the probability of a
    /// pose), plus the variance of the discretisation. Bounded by the evaluated
    /// neighbourhood ([`CorrelativeOptions::covariance_steps`]) along directions the
    /// scans do not constrain.
    pub covariance: Matrix3<f64>,
    /// Rotation step used (radians).
    pub angular_step: f64,
}

/// The correlative matcher (`correlative`): the best pose by likelihood-field score
/// within the window around the guess, found exactly by branch and bound.
///
/// ```
/// use glm_slam::{Correlative, CorrelativeOptions, ScanMatcher};
/// let m = Correlative::new(CorrelativeOptions::default()).unwrap();
/// assert_eq!(m.name(), "correlative");
/// ```
pub struct Correlative {
    /// The options.
    pub options: CorrelativeOptions,
    /// Buffers reused across alignments, one per concurrent call.
    scratch: Mutex<Vec<Scratch>>,
}

impl Default for Correlative {
    fn default() -> Self {
        Correlative::build(CorrelativeOptions::default())
    }
}

#[derive(Default)]
struct Scratch {
    /// Raster pyramid, row-major `w × h`, level by level.
    levels: Vec<Vec<u8>>,
    /// Row-pass temporary of the pyramid.
    tmp: Vec<u8>,
    /// The pyramid with a zero margin on every side wide enough for every shift of
    /// the window: scoring needs no bounds test per point.
    padded: Vec<Vec<u8>>,
    /// The current points within range, sensor frame.
    pts: Vec<[f64; 2]>,
    /// Per rotation, the padded-raster indices of the cells of the rotated,
    /// guess-translated current points (a zero cell for points that stay off the
    /// raster at every shift).
    cells: Vec<u32>,
    /// Top-level candidates.
    top: Vec<Candidate>,
    /// Open nodes of the branch and bound: top-level blocks, and their descendants.
    heaps: [BinaryHeap<Node>; 2],
    /// Ranges of the current points (for the automatic angular step).
    ranges: Vec<f64>,
}

impl Correlative {
    /// A correlative matcher, after [`CorrelativeOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{Correlative, CorrelativeOptions};
    /// let bad = CorrelativeOptions { sigma: -1.0, ..Default::default() };
    /// assert_eq!(Correlative::new(bad).err().unwrap().field, "sigma");
    /// ```
    pub fn new(options: CorrelativeOptions) -> Result<Correlative, OptionsError> {
        options.validate()?;
        Ok(Correlative::build(options))
    }

    pub(crate) fn build(options: CorrelativeOptions) -> Correlative {
        Correlative {
            options,
            scratch: Mutex::new(Vec::new()),
        }
    }

    /// The best pose within the window around `initial`, its score and covariance.
    ///
    /// ```
    /// use glm_extract::Scan;
    /// use glm_fit::{Point2, Pose2};
    /// use glm_slam::{Correlative, Keyframe};
    /// // An L-shaped corner seen from two poses 0.4 m apart.
    /// let corner: Vec<Point2> = (0..80).map(|i| Point2::new(3.0, -2.0 + 0.05 * i as f64))
    ///     .chain((0..80).map(|i| Point2::new(3.0 - 0.05 * i as f64, 2.0))).collect();
    /// let truth = Pose2::new(0.4, -0.2, 0.1);
    /// let cur: Vec<Point2> = corner.iter().map(|p| truth.inverse() * *p).collect();
    /// let r = Keyframe::from_scan(&Scan::from_points(&corner).unwrap());
    /// let c = Keyframe::from_scan(&Scan::from_points(&cur).unwrap());
    /// let m = Correlative::default().search(&r, &c, Pose2::identity()).unwrap();
    /// assert!((m.pose.x() - 0.4).abs() < 0.06 && (m.pose.y() + 0.2).abs() < 0.06);
    /// ```
    pub fn search(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<CorrelativeMatch, MatchError> {
        check_inputs(reference, current, &initial, &self.options.local)?;
        let pooled = self.scratch.lock().ok().and_then(|mut p| p.pop());
        let mut s = pooled.unwrap_or_default();
        let found = self.search_with(reference, current, initial, &mut s, Bnb::Pruned);
        if let Ok(mut p) = self.scratch.lock() {
            p.push(s);
        }
        found
    }

    fn search_with(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
        s: &mut Scratch,
        bnb: Bnb,
    ) -> Result<CorrelativeMatch, MatchError> {
        let o = &self.options;
        let res = o.resolution;
        let no_match = MatchError::NoMatch {
            min_score: o.min_score,
        };
        // Shifts stay within ±(wmax + covariance_steps) cells: the padded levels'
        // margin of twice that (+1) keeps every shifted index in bounds.
        let wmax = (o.window_translation / res).ceil() as i32;
        let reach = wmax as i64 + o.covariance_steps as i64;
        let margin = (2 * reach + 1) as usize;
        // No reference point within range: nothing can score.
        let raster = self
            .rasterise(reference, s, margin)
            .ok_or(no_match.clone())?;
        // Current points within range.
        let r2 = o.max_range * o.max_range;
        s.pts.clear();
        s.ranges.clear();
        let sp2 = o.point_spacing * o.point_spacing;
        let mut last = [f64::INFINITY; 2];
        for (&x, &y) in current.x().iter().zip(current.y()) {
            let d2 = x * x + y * y;
            if d2 <= r2 && (x - last[0]).powi(2) + (y - last[1]).powi(2) >= sp2 {
                s.pts.push([x, y]);
                s.ranges.push(d2.sqrt());
                last = [x, y];
            }
        }
        let n = s.pts.len();
        if n < 3 {
            return Err(no_match);
        }
        let step = if o.angular_step > 0.0 {
            o.angular_step
        } else {
            let i = ((n as f64 * 0.9) as usize).min(n - 1);
            let (_, r90, _) = s.ranges.select_nth_unstable_by(i, |a, b| a.total_cmp(b));
            (res / r90.max(res)).clamp(0.1f64.to_radians(), 1f64.to_radians())
        };
        let kmax = (o.window_rotation / step).floor() as i32;
        let nk = (2 * kmax + 1) as usize;
        // Rotated and guess-translated current points, in cells.
        s.cells.clear();
        s.cells.reserve(nk * n);
        let inv_res = 1.0 / res;
        let (w, h, m, stride) = (
            raster.w as i64,
            raster.h as i64,
            margin as i64,
            raster.stride() as i64,
        );
        // Off the raster at every shift: scores 0, like the zero cell at (reach, reach)
        // of the margin, whose shifts all stay in the margin.
        let zero = (reach * stride + reach) as u32;
        for k in -kmax..=kmax {
            let (sn, cs) = (initial.theta() + k as f64 * step).sin_cos();
            for &[x, y] in &s.pts {
                let qx = cs * x - sn * y + initial.x();
                let qy = sn * x + cs * y + initial.y();
                let i = floor_i32((qx - raster.ox) * inv_res) as i64;
                let j = floor_i32((qy - raster.oy) * inv_res) as i64;
                let on = i >= -reach && i < w + reach && j >= -reach && j < h + reach;
                s.cells.push(if on {
                    ((j + m) * stride + i + m) as u32
                } else {
                    zero
                });
            }
        }
        let top_level = o.depth - 1;
        // Scores are sums of u8 field values: the threshold in the same units.
        let min = (o.min_score * 255.0 * n as f64).ceil() as u32;
        let tree = Tree {
            levels: &s.padded,
            cells: &s.cells,
            n,
            kmax,
            wmax,
            raster: &raster,
        };
        tree.top(top_level, &mut s.top);
        let best = match bnb {
            Bnb::Pruned => tree.best(&s.top, top_level, min, &mut s.heaps),
            #[cfg(test)]
            Bnb::Unpruned => tree.best_unpruned(&s.top, top_level, min),
        };
        let Some(best) = best else {
            return Err(no_match);
        };
        let theta = initial.theta() + (best.k - kmax) as f64 * step;
        let pose = Pose2::new(
            initial.x() + best.dx as f64 * res,
            initial.y() + best.dy as f64 * res,
            glm_fit::wrap_angle(theta),
        );
        let covariance = self.surface_covariance(s, &raster, n, kmax, best, step);
        Ok(CorrelativeMatch {
            pose,
            score: best.score as f64 / (255.0 * n as f64),
            covariance,
            angular_step: step,
        })
    }

    /// Olson §IV: the moments of the pose distribution over the neighbourhood of the
    /// best pose, `p ∝ exp(N · (score − best))`.
    fn surface_covariance(
        &self,
        s: &Scratch,
        raster: &Raster,
        n: usize,
        kmax: i32,
        best: Candidate,
        step: f64,
    ) -> Matrix3<f64> {
        let c = self.options.covariance_steps as i32;
        let res = self.options.resolution;
        let nk = 2 * kmax + 1;
        let best_s = best.score as f64 / 255.0;
        let (mut sw, mut su, mut sk) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for dk in -c..=c {
            let k = best.k + dk;
            if k < 0 || k >= nk {
                continue;
            }
            for dx in -c..=c {
                for dy in -c..=c {
                    let v = score(
                        &s.padded[0],
                        cells_of(s, k, n),
                        raster.offset(best.dx + dx, best.dy + dy),
                    ) as f64
                        / 255.0;
                    // N · (mean − best mean) = sum − best sum.
                    let p = (v - best_s).min(0.0).exp();
                    let u = Vector3::new(dx as f64 * res, dy as f64 * res, dk as f64 * step);
                    sw += p;
                    su += p * u;
                    sk += p * u * u.transpose();
                }
            }
        }
        let mean = su / sw;
        let mut cov = sk / sw - mean * mean.transpose();
        cov[(0, 0)] += res * res / 12.0;
        cov[(1, 1)] += res * res / 12.0;
        cov[(2, 2)] += step * step / 12.0;
        cov
    }
}

/// `⌊v⌋` as i32 (saturating), without the libm call `f64::floor` is on baseline x86-64.
#[inline]
fn floor_i32(v: f64) -> i32 {
    let t = v as i32;
    t - ((t as f64) > v) as i32
}

fn cells_of(s: &Scratch, k: i32, n: usize) -> &[u32] {
    &s.cells[k as usize * n..(k as usize + 1) * n]
}

/// Which branch and bound a search runs.
#[derive(Debug, Clone, Copy)]
enum Bnb {
    /// Nodes bounded below an exact score already found are never queued.
    Pruned,
    /// Every node scoring at least the minimum is queued (the reference).
    #[cfg(test)]
    Unpruned,
}

impl ScanMatcher for Correlative {
    fn name(&self) -> &str {
        "correlative"
    }

    /// The search's best pose, assessed like every matcher (inlier ratio and
    /// degeneracy from the point-to-line information), with the covariance of the
    /// score surface; `residual` is the RMS nearest-point distance of the inliers.
    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        let m = self.search(reference, current, initial)?;
        let o = &self.options.local;
        let (mut sum, mut cnt) = (0.0, 0usize);
        for (_, _, d2) in nearest_pairs(reference, current, &m.pose, o.inlier_distance) {
            sum += d2;
            cnt += 1;
        }
        let residual = if cnt > 0 {
            (sum / cnt as f64).sqrt()
        } else {
            0.0
        };
        let mut a = assess(reference, current, m.pose, 1, residual, o);
        a.covariance = m.covariance;
        Ok(a)
    }
}
