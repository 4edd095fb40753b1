//! Line tracking (incremental), SPEC §2.4, thesis alg. 7.
//!
//! Walks the valid readings in scan order and grows a line point by point: the next
//! point joins while it is within `t` of the TLS line fitted so far (and no farther
//! than `max_gap` from the previous point); otherwise the line is closed and a new one
//! starts at that point. Optionally (`max_outliers`) a few outlying points are
//! skipped before the line is closed. The shared clean-up of [`PostOptions`] follows.
use crate::post::{Acc, Cands, finalize, with_scratch};
use crate::{Extractor, LineMap, OptionsError, PostOptions, Scan};
use glm_fit::GlmRng;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Options of [`LineTracking`].
///
/// ```
/// let o = glm_extract::LtOptions::default();
/// assert_eq!(o.t, 0.05);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LtOptions {
    /// t: largest distance of the next point to the line fitted so far, metres.
    /// Default 0.05 m (2.5 σ of the default sensor).
    pub t: f64,
    /// Points accepted into a new line before the distance test starts (a line
    /// through fewer points is too uncertain to test against), ≥ 2. Default 3.
    pub seed_points: usize,
    /// Largest distance between consecutive points of one line, metres. Default
    /// 0.25 m (the SLD t_b).
    pub max_gap: f64,
    /// Consecutive points farther than `t` (or than `max_gap`) that are skipped (left unassociated)
    /// before the line is closed; 0 is the plain alg. 7. Short returns from small
    /// obstacles (the simulator's case B) would otherwise cut every wall into
    /// pieces of a few points. Default 2.
    pub max_outliers: usize,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]).
    pub post: PostOptions,
}

impl Default for LtOptions {
    fn default() -> Self {
        LtOptions {
            t: 0.05,
            seed_points: 3,
            max_gap: 0.25,
            max_outliers: 2,
            post: PostOptions::default(),
        }
    }
}

/// The line tracking extractor (registry name `lt`).
///
/// ```
/// use glm_extract::{Extractor, LineTracking, Scan};
/// use glm_fit::Point2;
/// // An L corner: 20 points on y = 1, then 20 points on x = 2.
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=20).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = LineTracking::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LineTracking {
    /// The options.
    options: LtOptions,
}

impl LineTracking {
    /// LineTracking with `options`, validated ([`LtOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{LineTracking, LtOptions};
    /// let lt = LineTracking::new(LtOptions { t: 0.03, ..Default::default() }).unwrap();
    /// assert_eq!(lt.options().t, 0.03);
    /// assert!(LineTracking::new(LtOptions { t: -1.0, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: LtOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(LineTracking { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::LineTracking::default().options().t, 0.05);
    /// ```
    pub fn options(&self) -> &LtOptions {
        &self.options
    }
}

thread_local! {
    static SCRATCH: RefCell<Cands> = RefCell::default();
}

/// Appends the line-tracking runs of `valid` (reading indices in scan order) to `cands`.
pub(crate) fn track(scan: &Scan, valid: &[usize], o: &LtOptions, cands: &mut Cands) {
    let (x, y) = (scan.x(), scan.y());
    let seed = o.seed_points.max(2);
    let mut start = 0;
    while start < valid.len() {
        let set = cands.push_new();
        let mut m = Acc::default();
        let p0 = valid[start];
        m.add(x[p0], y[p0]);
        set.push(p0);
        let (mut last, mut fails) = (start, 0);
        for (k, &q) in valid.iter().enumerate().skip(start + 1) {
            let p = valid[last];
            let gap = crate::post::dist(x[q] - x[p], y[q] - y[p]);
            let close = gap <= o.max_gap;
            let near = m.count() < seed || m.nf().is_some_and(|l| l.distance(x[q], y[q]) <= o.t);
            if !(close && near) {
                fails += 1;
                if fails > o.max_outliers {
                    break;
                }
                continue;
            }
            m.add(x[q], y[q]);
            set.push(q);
            (last, fails) = (k, 0);
        }
        // Skipped points after the last accepted one start the next line.
        start = last + 1;
    }
}

impl Extractor for LineTracking {
    fn name(&self) -> &str {
        "lt"
    }

    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        with_scratch(&SCRATCH, |cands| {
            cands.clear();
            track(scan, scan.valid_indices(), &self.options, cands);
            finalize(scan, cands, &self.options.post, out);
        });
    }
}
