//! EM-based extractor (SPEC §2.4, thesis §3.5.5; membership model after Liu et al.
//! 2001).
//!
//! Start from many lines: TLS fits of consecutive chunks of `init_points` valid points
//! (a coarse split). Then iterate: **E-step**, the membership of point i in line j is
//! `w_ij = g_ij / (Σ_k g_ik + c)` with `g_ij = exp(−e_ij² / 2σ²) / (σ √(2π))` and a
//! constant outlier class of density `c = 1 / outlier_window`; **M-step**, each line is
//! the WTLS fit with weights `w_·j`. Lines whose total membership falls below
//! `PostOptions::min_points` are dropped, and of two lines that become duplicates
//! (`duplicate` similarity) the weaker is dropped. At convergence every point goes to
//! its most likely line when within `t` of it; SLD cuts each line's members into
//! segments and the shared clean-up follows.
use crate::post::{Cands, finalize, moments_of, with_scratch};
use crate::{Extractor, LineMap, OptionsError, PostOptions, Scan, split_segments};
use glm_fit::NormalLine;
use glm_fit::{GlmRng, Line, LineSimilarity, Moments};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ops::Range;

/// Options of [`EmExtractor`].
///
/// ```
/// let o = glm_extract::EmOptions::default();
/// assert_eq!(o.init_points, 8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EmOptions {
    /// σ of the Gaussian inlier model, metres. Default 0.02 m.
    pub sigma: f64,
    /// ν: the outlier class has constant density 1/ν, metres. Default 0.5 m (a point
    /// 2.15 σ from a line is then as likely an outlier as an inlier).
    pub outlier_window: f64,
    /// Points per chunk of the initial coarse split. Default 8.
    pub init_points: usize,
    /// Largest number of EM iterations. Default 30.
    pub max_iterations: usize,
    /// Convergence: stop when no line moves more than this in α (radians) nor in r
    /// (metres). Default 1e-7.
    pub tolerance: f64,
    /// Two lines this similar are duplicates; the one with less membership is dropped.
    /// Default c_α = 1/1°, c_r = 1/0.02 m, a ≥ 0.5.
    pub duplicate: LineSimilarity,
    /// t: at convergence a point joins its most likely line only within `t`, metres.
    /// Default 0.05 m.
    pub t: f64,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]; its `sld` cuts
    /// each line's members into segments).
    pub post: PostOptions,
}

impl Default for EmOptions {
    fn default() -> Self {
        EmOptions {
            sigma: 0.02,
            outlier_window: 0.5,
            init_points: 8,
            max_iterations: 30,
            tolerance: 1e-7,
            duplicate: LineSimilarity {
                c_alpha: 1.0 / 1f64.to_radians(),
                c_r: 1.0 / 0.02,
                min_similarity: 0.5,
            },
            t: 0.05,
            post: PostOptions::default(),
        }
    }
}

/// The EM-based extractor (registry name `em`).
///
/// ```
/// use glm_extract::{EmExtractor, Extractor, Scan};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=20).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = EmExtractor::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EmExtractor {
    /// The options.
    options: EmOptions,
}

impl EmExtractor {
    /// EmExtractor with `options`, validated ([`EmOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{EmExtractor, EmOptions};
    /// let e = EmExtractor::new(EmOptions::default()).unwrap();
    /// assert_eq!(e.options().sigma, 0.02);
    /// assert!(EmExtractor::new(EmOptions { sigma: 0.0, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: EmOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(EmExtractor { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::EmExtractor::default().options().sigma, 0.02);
    /// ```
    pub fn options(&self) -> &EmOptions {
        &self.options
    }
}

#[derive(Debug, Default)]
struct Scratch {
    lines: Vec<Line>,
    nf: Vec<NormalLine>,
    moments: Vec<Moments>,
    g: Vec<f64>,
    members: Cands,
    segs: Vec<Range<usize>>,
    cands: Cands,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

impl Extractor for EmExtractor {
    fn name(&self) -> &str {
        "em"
    }

    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        let o = &self.options;
        with_scratch(&SCRATCH, |s| {
            s.cands.clear();
            let v = scan.valid_indices();
            let (x, y) = (scan.x(), scan.y());
            let sigma = if o.sigma > 0.0 && o.sigma.is_finite() {
                o.sigma
            } else {
                0.02
            };
            let inv2s2 = 0.5 / (sigma * sigma);
            let norm = 1.0 / (sigma * (std::f64::consts::TAU).sqrt());
            let c_out = if o.outlier_window > 0.0 {
                1.0 / o.outlier_window
            } else {
                0.0
            };
            let cut2 = (8.0 * sigma) * (8.0 * sigma);
            // Initial lines from chunks of consecutive points.
            s.lines.clear();
            let chunk = o.init_points.max(2);
            for c in v.chunks(chunk) {
                if c.len() >= 2
                    && let Ok(l) = moments_of(scan, c).line()
                {
                    s.lines.push(l);
                }
            }
            let min_w = o.post.min_points.max(2) as f64;
            for _ in 0..o.max_iterations {
                let nl = s.lines.len();
                if nl == 0 {
                    break;
                }
                s.moments.clear();
                s.moments.resize(nl, Moments::new());
                s.g.resize(nl, 0.0);
                // E-step and the M-step accumulation in one pass.
                s.nf.clear();
                s.nf.extend(s.lines.iter().map(NormalLine::of));
                for &i in v {
                    let mut sum = c_out;
                    for (g, l) in s.g.iter_mut().zip(&s.nf) {
                        let e = l.signed(x[i], y[i]);
                        let e2 = e * e;
                        *g = if e2 < cut2 {
                            norm * (-e2 * inv2s2).exp()
                        } else {
                            0.0
                        };
                        sum += *g;
                    }
                    if sum <= 0.0 {
                        continue;
                    }
                    for (g, m) in s.g.iter().zip(s.moments.iter_mut()) {
                        let w = g / sum;
                        if w > 1e-9 {
                            m.add(x[i], y[i], w);
                        }
                    }
                }
                // M-step; drop lines that lost their points.
                let mut moved = 0.0f64;
                let mut w = 0;
                let mut dropped = false;
                for k in 0..nl {
                    let m = s.moments[k];
                    let new = if m.weight() >= min_w {
                        m.line().ok()
                    } else {
                        None
                    };
                    match new {
                        Some(l) => {
                            let d = LineSimilarity::default().difference(&l, &s.lines[k]);
                            moved = moved.max(d.d_alpha.abs()).max(d.d_r.abs());
                            s.lines[w] = l;
                            s.moments[w] = m;
                            w += 1;
                        }
                        None => dropped = true,
                    }
                }
                s.lines.truncate(w);
                s.moments.truncate(w);
                // Drop duplicates (keep the one with more membership).
                let mut k = 0;
                while k < s.lines.len() {
                    let dup = (0..s.lines.len()).find(|&j| {
                        j != k
                            && s.moments[j].weight() >= s.moments[k].weight()
                            && o.duplicate.are_similar(&s.lines[j], &s.lines[k])
                    });
                    if dup.is_some() {
                        s.lines.remove(k);
                        s.moments.remove(k);
                        dropped = true;
                    } else {
                        k += 1;
                    }
                }
                if !dropped && moved <= o.tolerance {
                    break;
                }
            }
            // Hard assignment, SLD, candidates.
            let nl = s.lines.len();
            s.members.clear();
            for _ in 0..nl {
                s.members.push_new();
            }
            s.nf.clear();
            s.nf.extend(s.lines.iter().map(NormalLine::of));
            for &i in v {
                let mut best = (usize::MAX, o.t);
                for (k, l) in s.nf.iter().enumerate() {
                    let e = l.distance(x[i], y[i]);
                    if e <= best.1 {
                        best = (k, e);
                    }
                }
                if best.0 != usize::MAX {
                    s.members.sets_mut()[best.0].push(i);
                }
            }
            for set in s.members.sets() {
                s.segs.clear();
                split_segments(scan, set, &o.post.sld, &mut s.segs);
                for r in &s.segs {
                    if r.len() >= o.post.min_points.max(2) {
                        s.cands.push_slice(&set[r.clone()]);
                    }
                }
            }
            finalize(scan, &mut s.cands, &o.post, out);
        });
    }
}
