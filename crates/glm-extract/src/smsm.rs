//! SMSM, split–merge–split–merge after Zhang & Ghosh 2003 (SPEC §2.4, thesis §3.5.3).
//!
//! 1. Split the valid readings into groups with a breakpoint detector.
//! 2. Set aside groups of fewer than `min_group` points (isolated readings, e.g.
//!    short returns from small obstacles; they stay unassociated), then merge
//!    consecutive groups when the distance from the last point of one to the first
//!    point of the next is below `t_m`.
//! 3. Split each group with IEPF (threshold `t`).
//! 4. Drop segments of fewer than `post.min_points` (pieces cut off by clutter
//!    points inside a group), merge consecutive segments whose TLS lines are
//!    similar (app. B) or whose union lies within `max_spread` of its TLS line, and
//!    whose facing ends are closer than `t_m`, and refit.
//! 5. (Clean-up beyond Zhang & Ghosh.) Remove the points farther than
//!    `max_residual` from their segment's TLS line (clutter merged in with a
//!    wall) and refit; then the shared clean-up of [`PostOptions`].
use crate::iepf::{Reference, SplitScratch, merge_similar, reject_outliers, split_run};
use crate::post::{finalize, with_scratch};
use crate::{
    AnyBreakpoints, BreakpointDetector, Extractor, LineMap, OptionsError, PostOptions, Scan,
};
use glm_fit::{GlmRng, LineSimilarity};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Options of [`Smsm`].
///
/// ```
/// let o = glm_extract::SmsmOptions::default();
/// assert_eq!(o.t_m, 0.2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SmsmOptions {
    /// Step 1 detector. Default Borges & Aldon's ABD (λ = 10°, σ_r = 0.02 m).
    pub breakpoints: AnyBreakpoints,
    /// Groups of fewer points are set aside before step 2. Default 2 (a single
    /// reading between breakpoints; tuned on seeds 12345/2024/99).
    pub min_group: usize,
    /// t_m: largest distance between the last point of a group (segment) and the
    /// first of the next for them to merge in steps 2 and 4, metres. Default 0.2 m.
    pub t_m: f64,
    /// t: IEPF split threshold of step 3, metres. Default 0.05 m.
    pub t: f64,
    /// Similarity of step 4 (app. B). Default [`LineSimilarity::default`]
    /// (3°, 5 cm, a ≥ 0.5).
    pub similarity: LineSimilarity,
    /// Step 4 also merges close consecutive segments when every point of their
    /// union is within this distance of the union's TLS line, metres;
    /// `f64::INFINITY` disables. Default 0.06 m (3 σ of the default sensor).
    pub max_spread: f64,
    /// Points of a merged segment farther than this from its TLS line are removed
    /// before the final fit (repeatedly, refitting), metres; `f64::INFINITY`
    /// disables. Default 0.05 m (2.5 σ of the default sensor).
    pub max_residual: f64,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]).
    pub post: PostOptions,
}

impl Default for SmsmOptions {
    fn default() -> Self {
        SmsmOptions {
            breakpoints: AnyBreakpoints::default(),
            min_group: 2,
            t_m: 0.2,
            t: 0.05,
            similarity: LineSimilarity::default(),
            max_spread: 0.06,
            max_residual: 0.05,
            post: PostOptions::default(),
        }
    }
}

/// The SMSM extractor (registry name `smsm`).
///
/// ```
/// use glm_extract::{Extractor, Scan, Smsm};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=20).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = Smsm::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Smsm {
    /// The options.
    options: SmsmOptions,
}

impl Smsm {
    /// Smsm with `options`, validated ([`SmsmOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{Smsm, SmsmOptions};
    /// let e = Smsm::new(SmsmOptions::default()).unwrap();
    /// assert_eq!(e.options().min_group, 2);
    /// assert!(Smsm::new(SmsmOptions { t: f64::NAN, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: SmsmOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(Smsm { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::Smsm::default().options().min_group, 2);
    /// ```
    pub fn options(&self) -> &SmsmOptions {
        &self.options
    }
}

#[derive(Debug, Default)]
struct Scratch {
    breaks: Vec<usize>,
    groups: Vec<(usize, usize)>,
    members: Vec<usize>,
    merged: Vec<(usize, usize)>,
    split: SplitScratch,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

impl Extractor for Smsm {
    fn name(&self) -> &str {
        "smsm"
    }

    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        let o = &self.options;
        with_scratch(&SCRATCH, |s| {
            let v = scan.valid_indices();
            let (x, y) = (scan.x(), scan.y());
            let dist = |i: usize, j: usize| crate::post::dist(x[j] - x[i], y[j] - y[i]);
            // 1. Breakpoints → groups, as ranges of positions in `v`.
            o.breakpoints.breakpoints(scan, &mut s.breaks);
            s.groups.clear();
            let mut start = 0;
            let mut b = s.breaks.iter().peekable();
            for k in 1..=v.len() {
                if k == v.len() || b.next_if(|&&j| j == v[k]).is_some() {
                    s.groups.push((start, k));
                    start = k;
                }
            }
            // 2. Drop tiny groups, merge close consecutive ones (the merged group
            // keeps only the members of its parts).
            s.members.clear();
            s.merged.clear();
            for &(a, b) in &s.groups {
                if b - a < o.min_group.max(1) {
                    continue;
                }
                let close = s.members.last().is_some_and(|&l| dist(l, v[a]) < o.t_m);
                s.members.extend_from_slice(&v[a..b]);
                match s.merged.last_mut() {
                    Some(last) if close => last.1 = s.members.len(),
                    _ => s.merged.push((s.members.len() - (b - a), s.members.len())),
                }
            }
            // 3. IEPF in each group.
            s.split.cands.clear();
            for &(a, b) in &s.merged {
                split_run(scan, &s.members[a..b], o.t, Reference::Chord, &mut s.split);
            }
            // 4. Drop tiny pieces, merge similar consecutive segments.
            let cands = &mut s.split.cands;
            merge_similar(
                scan,
                cands,
                o.post.min_points.max(2),
                o.t_m,
                o.post.sld.max_skipped,
                &o.similarity,
                o.max_spread,
            );
            // 5. Outlying points out, refit.
            reject_outliers(scan, cands, o.max_residual);
            finalize(scan, cands, &o.post, out);
        });
    }
}
