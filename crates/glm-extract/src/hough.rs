//! Hough-transform extractor (SPEC §2.4, thesis §3.5.4).
//!
//! Every valid point votes along `r = x cos α + y sin α` in an (α, r) accumulator
//! (α over a full turn, r ≥ 0). Repeatedly: take the strongest cell; collect the
//! remaining points within `Δr_H` of its line, fit TLS, re-collect the points within
//! `t` of the fit and refit (twice); cut the members into segments with SLD; accept
//! the segments with enough points; remove the members (and their votes); stop when
//! the strongest cell has fewer than `min_votes` votes.
use crate::post::{Cands, finalize, moments_of, with_scratch};
use crate::{Extractor, LineMap, OptionsError, PostOptions, Scan, split_segments};
use glm_fit::{GlmRng, HoughAccumulator, NormalLine};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ops::Range;

/// Options of [`HoughExtractor`].
///
/// ```
/// let o = glm_extract::HoughOptions::default();
/// assert_eq!(o.min_votes, 8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HoughOptions {
    /// Δα_H: angular resolution of the accumulator, radians. Default 1° (SPEC §1.2).
    pub alpha_resolution: f64,
    /// Δr_H: distance resolution of the accumulator, metres. Default 0.02 m (one
    /// σ_r of the default sensor; SPEC §1.2's 1 cm spreads noisy votes too thin).
    pub r_resolution: f64,
    /// Stop when the strongest cell has fewer votes (points). Default 8.
    pub min_votes: u32,
    /// t: members of a line are the points within `t` of its refined fit, metres.
    /// Default 0.05 m.
    pub t: f64,
    /// Largest number of peaks examined. Default 100.
    pub max_peaks: usize,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]; its `sld` cuts
    /// the members of each peak into segments).
    pub post: PostOptions,
}

impl Default for HoughOptions {
    fn default() -> Self {
        HoughOptions {
            alpha_resolution: 1f64.to_radians(),
            r_resolution: 0.02,
            min_votes: 8,
            t: 0.05,
            max_peaks: 100,
            post: PostOptions::default(),
        }
    }
}

/// The Hough-based extractor (registry name `ht`).
///
/// ```
/// use glm_extract::{Extractor, HoughExtractor, Scan};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=20).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = HoughExtractor::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HoughExtractor {
    /// The options.
    options: HoughOptions,
}

impl HoughExtractor {
    /// HoughExtractor with `options`, validated ([`HoughOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{HoughExtractor, HoughOptions};
    /// let e = HoughExtractor::new(HoughOptions::default()).unwrap();
    /// assert_eq!(e.options().t, 0.05);
    /// assert!(HoughExtractor::new(HoughOptions { r_resolution: 0.0, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: HoughOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(HoughExtractor { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::HoughExtractor::default().options().t, 0.05);
    /// ```
    pub fn options(&self) -> &HoughOptions {
        &self.options
    }
}

#[derive(Debug, Default)]
struct Scratch {
    acc: HoughAccumulator,
    alive: Vec<bool>,
    members: Vec<usize>,
    segs: Vec<Range<usize>>,
    cands: Cands,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// Adds `delta` (±1) to the cells point (x, y) votes for.
impl Extractor for HoughExtractor {
    fn name(&self) -> &str {
        "ht"
    }

    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        let o = &self.options;
        with_scratch(&SCRATCH, |s| {
            s.cands.clear();
            let v = scan.valid_indices();
            let (x, y) = (scan.x(), scan.y());
            let r_max = v
                .iter()
                .map(|&i| (x[i] * x[i] + y[i] * y[i]).sqrt())
                .fold(0.0, f64::max);
            let ok = s
                .acc
                .reset(o.alpha_resolution, o.r_resolution, r_max)
                .is_ok();
            if v.len() < 2 || !ok {
                finalize(scan, &mut s.cands, &o.post, out);
                return;
            }
            s.alive.clear();
            s.alive.resize(scan.len(), false);
            for &i in v {
                s.alive[i] = true;
                s.acc.vote(x[i], y[i]);
            }
            for _ in 0..o.max_peaks {
                let (best, votes) = s.acc.peak();
                if u32::from(votes) < o.min_votes.max(2) {
                    break;
                }
                let mut line = s.acc.cell_line(best);
                let mut band = o.r_resolution;
                // Collect, refit, re-collect.
                for _ in 0..3 {
                    let nf = NormalLine::of(&line);
                    s.members.clear();
                    s.members.extend(
                        v.iter()
                            .copied()
                            .filter(|&i| s.alive[i] && nf.distance(x[i], y[i]) <= band),
                    );
                    match moments_of(scan, &s.members).line() {
                        Ok(l) => line = l,
                        Err(_) => break,
                    }
                    band = o.t;
                }
                let nf = NormalLine::of(&line);
                s.members.retain(|&i| nf.distance(x[i], y[i]) <= o.t);
                if s.members.is_empty() {
                    s.acc.clear_cell(best);
                    continue;
                }
                s.segs.clear();
                split_segments(scan, &s.members, &o.post.sld, &mut s.segs);
                for r in &s.segs {
                    if r.len() >= o.post.min_points.max(2) {
                        s.cands.push_slice(&s.members[r.clone()]);
                    }
                }
                for &i in &s.members {
                    s.alive[i] = false;
                    s.acc.unvote(x[i], y[i]);
                }
                if s.acc.votes(best) >= votes {
                    // The peak's own voters were not members: never revisit it.
                    s.acc.clear_cell(best);
                }
            }
            finalize(scan, &mut s.cands, &o.post, out);
        });
    }
}
