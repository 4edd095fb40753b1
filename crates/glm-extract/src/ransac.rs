//! Sequential RANSAC with SLD (SPEC §2.4, §1.3 [alg. 4–5]).
//!
//! On the remaining valid points: draw random pairs, keep the line through the pair
//! with the most points within `t` (adaptive number of trials, eq. 2.29: glm-fit's
//! [`SampleConsensus`](glm_fit::SampleConsensus) with
//! [`RansacCost`](glm_fit::RansacCost)); refit the winner by TLS on its inliers and
//! re-collect them; cut them into segments with SLD; accept the segments with enough
//! points; remove the inliers; repeat until the best consensus is below
//! `PostOptions::min_points`.
use crate::post::{Cands, finalize, moments_of, with_scratch};
use crate::{Extractor, LineMap, OptionsError, PostOptions, Scan, split_segments};
use glm_fit::{
    GlmRng, NormalLine, Point2, RansacCost, Refinement, SampleConsensus, Trials, UniformPairs,
};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ops::Range;

/// Options of [`SequentialRansac`].
///
/// ```
/// let o = glm_extract::RansacOptions::default();
/// assert_eq!(o.probability, 0.99);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RansacOptions {
    /// t: inlier band, metres. Default 0.05 m.
    pub t: f64,
    /// p of the adaptive trial count (eq. 2.29). Default 0.99 (SPEC §1.3).
    pub probability: f64,
    /// Upper bound of trials per line. Default 300.
    pub max_trials: usize,
    /// Largest number of lines searched for. Default 60.
    pub max_lines: usize,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]; its `sld` cuts
    /// each line's inliers into segments, its `min_points` is the smallest consensus).
    pub post: PostOptions,
}

impl Default for RansacOptions {
    fn default() -> Self {
        RansacOptions {
            t: 0.05,
            probability: 0.99,
            max_trials: 300,
            max_lines: 60,
            post: PostOptions::default(),
        }
    }
}

/// The sequential RANSAC extractor (registry name `ransac`).
///
/// ```
/// use glm_extract::{Extractor, Scan, SequentialRansac};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=20).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = SequentialRansac::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(3));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SequentialRansac {
    /// The options.
    options: RansacOptions,
}

impl SequentialRansac {
    /// SequentialRansac with `options`, validated ([`RansacOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{SequentialRansac, RansacOptions};
    /// let e = SequentialRansac::new(RansacOptions::default()).unwrap();
    /// assert_eq!(e.options().t, 0.05);
    /// assert!(SequentialRansac::new(RansacOptions { max_trials: 0, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: RansacOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(SequentialRansac { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::SequentialRansac::default().options().t, 0.05);
    /// ```
    pub fn options(&self) -> &RansacOptions {
        &self.options
    }
}

#[derive(Debug, Default)]
struct Scratch {
    rem: Vec<usize>,
    pts: Vec<Point2>,
    members: Vec<usize>,
    segs: Vec<Range<usize>>,
    cands: Cands,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

impl Extractor for SequentialRansac {
    fn name(&self) -> &str {
        "ransac"
    }

    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap) {
        let o = &self.options;
        with_scratch(&SCRATCH, |s| {
            s.cands.clear();
            let (x, y) = (scan.x(), scan.y());
            s.rem.clear();
            s.rem.extend_from_slice(scan.valid_indices());
            let min_points = o.post.min_points.max(2);
            let consensus = SampleConsensus {
                cost: RansacCost { threshold: o.t },
                selector: UniformPairs,
                trials: Trials::Adaptive {
                    probability: o.probability,
                    min_trials: 1,
                    max_trials: o.max_trials,
                },
                refinement: Refinement::None,
            };
            for _ in 0..o.max_lines {
                let n = s.rem.len();
                if n < min_points {
                    break;
                }
                // Every trial scans all remaining points: gathering them once into a
                // contiguous buffer (reused, so no allocation once warmed) costs one
                // pass and halves the search's time against reading them through
                // an index view (`SoaPoints` with a subset) trial after trial.
                s.pts.clear();
                s.pts.extend(s.rem.iter().map(|&i| Point2::new(x[i], y[i])));
                let Ok(best) = consensus.search(&s.pts, None, rng, &mut ()) else {
                    break;
                };
                let mut line = best.line;
                if best.evaluation.inliers < min_points {
                    break;
                }
                for _ in 0..2 {
                    let nf = NormalLine::of(&line);
                    s.members.clear();
                    s.members.extend(
                        s.rem
                            .iter()
                            .copied()
                            .filter(|&i| nf.distance(x[i], y[i]) <= o.t),
                    );
                    match moments_of(scan, &s.members).line() {
                        Ok(l) => line = l,
                        Err(_) => break,
                    }
                }
                let nf = NormalLine::of(&line);
                s.members.retain(|&i| nf.distance(x[i], y[i]) <= o.t);
                if s.members.is_empty() {
                    break;
                }
                s.segs.clear();
                split_segments(scan, &s.members, &o.post.sld, &mut s.segs);
                for r in &s.segs {
                    if r.len() >= min_points {
                        s.cands.push_slice(&s.members[r.clone()]);
                    }
                }
                // Both lists are increasing: remove the members in one pass.
                let mut m = 0;
                let members = &s.members;
                s.rem.retain(|&i| {
                    while m < members.len() && members[m] < i {
                        m += 1;
                    }
                    !(m < members.len() && members[m] == i)
                });
            }
            finalize(scan, &mut s.cands, &o.post, out);
        });
    }
}
