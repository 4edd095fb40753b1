//! WSAC-GE, window sample consensus with global evaluation (SPEC §2.6, thesis
//! §4.2–4.6, algorithms 11–13).
//!
//! - `options`: [`WsacGeOptions`].
//! - `hypotheses`: [`Hypotheses`], the generators of the addition test.
//! - `penalty`: a hypothesis's row of weights and the segment penalty (alg. 13).
//! - `score`: the incremental map score H.
//! - `search`: the main loop of addition and removal tests (alg. 11).
//! - `finish`: association, refinement and reporting (steps 3–4).
mod finish;
mod hypotheses;
mod options;
mod penalty;
mod score;
mod search;

pub use hypotheses::Hypotheses;
pub use options::WsacGeOptions;

use super::bits::BitSet;
use super::refine::Refined;
use super::report::{ReportScratch, finish_report};
use super::segments::{AdjacentBreaks, Blocks, CutRule};
use crate::OptionsError;
use crate::{Extractor, LineMap, Scan};
use glm_fit::NormalLine;
use glm_fit::{GlmRng, Line};
use score::MapScore;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ops::Range;

/// Which test of algorithm 11 a [`GeTestRecord`] describes.
///
/// ```
/// assert_ne!(glm_extract::GeTestKind::Addition, glm_extract::GeTestKind::Removal);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GeTestKind {
    /// M' = M ∪ {Θ}.
    Addition,
    /// M' = M − {Θ_j}.
    Removal,
}

/// One evaluated test of a WSAC-GE run, as reported by
/// [`WsacGe::extract_observed`] (hypotheses rejected as similar are not evaluated
/// and not reported).
///
/// ```
/// use glm_extract::{Scan, WsacGe, LineMap};
/// use glm_fit::{Point2, rng_from_seed};
/// let pts: Vec<_> = (0..40).map(|i| Point2::new(2.0, -0.4 + 0.02 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut h = Vec::new();
/// WsacGe::default().extract_observed(&scan, &mut rng_from_seed(3), &mut LineMap::new(), &mut |t| h.push(t.h_after));
/// assert!(h.windows(2).all(|w| w[1] >= w[0]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeTestRecord {
    /// Addition or removal.
    pub kind: GeTestKind,
    /// The hypothesis (addition) or the line tested for removal, as it sits in the
    /// map (before the final refinement).
    pub line: Line,
    /// Whether M' replaced M.
    pub accepted: bool,
    /// H(M) before the test (incrementally maintained).
    pub h_before: f64,
    /// H(M'), computed incrementally.
    pub h_candidate: f64,
    /// H of the map after the test.
    pub h_after: f64,
}

/// WSAC-GE (SPEC §2.6, thesis algorithms 11–13): random addition and removal tests
/// of lines that maximise the map score H = Σ_j h_j², then association of each point
/// to its line of largest correspondence and IRLS (Tukey) refinement.
///
/// ```
/// use glm_extract::{Extractor, Scan, WsacGe};
/// use glm_fit::{Point2, rng_from_seed};
/// // Two walls of a corner.
/// let mut pts: Vec<_> = (0..50).map(|i| Point2::new(2.0, -1.0 + 0.04 * i as f64)).collect();
/// pts.extend((1..50).map(|i| Point2::new(2.0 - 0.04 * i as f64, 1.0)));
/// let scan = Scan::from_points(&pts).unwrap();
/// let map = WsacGe::default().extract(&scan, &mut rng_from_seed(5));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WsacGe {
    options: WsacGeOptions,
    name: String,
}

impl Default for WsacGe {
    fn default() -> Self {
        WsacGe {
            options: WsacGeOptions::default(),
            name: "wsac-ge".to_string(),
        }
    }
}

#[derive(Default)]
struct GeScratch {
    // Compact valid points.
    px: Vec<f64>,
    py: Vec<f64>,
    sidx: Vec<usize>,
    // The scan is a full turn (its last reading neighbours its first).
    wraps: bool,
    // The map: its rows and H, and the line of each slot.
    score: MapScore,
    lines: Vec<Line>,
    // Per line slot: the map version of its last removal test and H without it.
    removal: Vec<(u64, f64)>,
    // Candidate row.
    q_idx: Vec<u32>,
    q_w: Vec<f64>,
    members: Vec<usize>,
    segs: Vec<Range<usize>>,
    tmp: Vec<Range<usize>>,
    // The segment cut between consecutive valid points and the discs of their
    // blocks (per scan).
    breaks: AdjacentBreaks,
    blocks: Blocks,
    // Final association: the slot of each valid point's line.
    assign: Vec<u32>,
    // The valid points of each slot (positions), slot j's at
    // by_slot[slot_start[j]..slot_start[j + 1]].
    by_slot: Vec<u32>,
    slot_start: Vec<usize>,
    // The lines that may be within the band of a block's points.
    near: Vec<usize>,
    bucket: Vec<usize>,
    kept: Vec<usize>,
    flags: Vec<usize>,
    resid: Vec<f64>,
    // Refined line of each map slot (final stage), as (cos α, sin α, r) too, and
    // its point count.
    fits: Vec<Option<Refined>>,
    fit_h: Vec<NormalLine>,
    count: Vec<usize>,
    fitted: BitSet,
    pass_lines: BitSet,
    report: ReportScratch,
}

thread_local! {
    static GE_SCRATCH: RefCell<GeScratch> = RefCell::new(GeScratch::default());
}

impl GeScratch {
    fn reset(&mut self, scan: &Scan, options: &WsacGeOptions) {
        self.px.clear();
        self.py.clear();
        self.sidx.clear();
        self.wraps = scan.wraps_around();
        for &i in scan.valid_indices() {
            self.px.push(scan.x()[i]);
            self.py.push(scan.y()[i]);
            self.sidx.push(i);
        }
        self.score.reset(self.sidx.len(), options.t_c);
        let c = &options.common;
        let rule = CutRule::new(scan, &c.sld, c.min_grazing_angle, c.sigma);
        self.breaks.compute(&rule, &self.sidx);
        self.blocks.compute(&self.px, &self.py);
    }
}

impl WsacGe {
    /// WSAC-GE with the given options, named `"wsac-ge"`.
    ///
    /// ```
    /// let g = glm_extract::WsacGe::new(glm_extract::WsacGeOptions::default()).unwrap();
    /// assert!(g.options().penalty);
    /// ```
    pub fn new(options: WsacGeOptions) -> Result<WsacGe, OptionsError> {
        WsacGe::named("wsac-ge", options)
    }

    /// WSAC-GE with the given options and registry name.
    ///
    /// ```
    /// use glm_extract::{Extractor, WsacGe, WsacGeOptions};
    /// let g = WsacGe::named("wsac-ge/no-penalty", WsacGeOptions { penalty: false, ..Default::default() }).unwrap();
    /// assert_eq!(g.name(), "wsac-ge/no-penalty");
    /// ```
    pub fn named(name: &str, options: WsacGeOptions) -> Result<WsacGe, OptionsError> {
        options.validate()?;
        Ok(WsacGe {
            options,
            name: name.to_string(),
        })
    }

    /// The ablation `wsac-ge/window`: static-window hypotheses
    /// ([`Hypotheses::window`]), everything else default.
    ///
    /// ```
    /// use glm_extract::{Extractor, WsacGe};
    /// assert_eq!(WsacGe::window_ablation().name(), "wsac-ge/window");
    /// ```
    pub fn window_ablation() -> WsacGe {
        WsacGe {
            options: WsacGeOptions {
                hypotheses: Hypotheses::window(),
                ..WsacGeOptions::default()
            },
            name: "wsac-ge/window".to_string(),
        }
    }

    /// The ablation `wsac-ge/no-penalty`: no segment penalty.
    ///
    /// ```
    /// assert!(!glm_extract::WsacGe::no_penalty_ablation().options().penalty);
    /// ```
    pub fn no_penalty_ablation() -> WsacGe {
        WsacGe {
            options: WsacGeOptions {
                penalty: false,
                ..WsacGeOptions::default()
            },
            name: "wsac-ge/no-penalty".to_string(),
        }
    }

    /// The ablation `wsac-ge/no-similar`: hypotheses similar to a map line are
    /// evaluated like any other.
    ///
    /// ```
    /// assert!(!glm_extract::WsacGe::no_similar_ablation().options().reject_similar);
    /// ```
    pub fn no_similar_ablation() -> WsacGe {
        WsacGe {
            options: WsacGeOptions {
                reject_similar: false,
                ..WsacGeOptions::default()
            },
            name: "wsac-ge/no-similar".to_string(),
        }
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::WsacGe::default().options().t_c, 1.0);
    /// ```
    pub fn options(&self) -> &WsacGeOptions {
        &self.options
    }

    /// Like [`Extractor::extract_into`], calling `observer` after every evaluated
    /// addition or removal test (for replaying a run, e.g. to check the incremental
    /// score). Same seed, same map as `extract_into`.
    ///
    /// ```
    /// use glm_extract::{GeTestKind, LineMap, Scan, WsacGe};
    /// use glm_fit::{Point2, rng_from_seed};
    /// let pts: Vec<_> = (0..40).map(|i| Point2::new(2.0, -0.4 + 0.02 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut added = 0;
    /// WsacGe::default().extract_observed(&scan, &mut rng_from_seed(3), &mut LineMap::new(),
    ///     &mut |t| if t.accepted && t.kind == GeTestKind::Addition { added += 1 });
    /// assert!(added >= 1);
    /// ```
    pub fn extract_observed(
        &self,
        scan: &Scan,
        rng: &mut GlmRng,
        out: &mut LineMap,
        observer: &mut dyn FnMut(&GeTestRecord),
    ) {
        self.extract_with(scan, rng, out, Some(observer));
    }

    fn extract_with(
        &self,
        scan: &Scan,
        rng: &mut GlmRng,
        out: &mut LineMap,
        observer: Option<&mut dyn FnMut(&GeTestRecord)>,
    ) {
        out.clear();
        let gates = self.report_gates();
        GE_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut sc) => {
                self.run(scan, rng, out, &mut sc, observer);
                finish_report(scan, out, &gates, &mut sc.report);
            }
            Err(_) => {
                let mut sc = GeScratch::default();
                self.run(scan, rng, out, &mut sc, observer);
                finish_report(scan, out, &gates, &mut sc.report);
            }
        });
        out.finish(scan);
    }
}

impl Extractor for WsacGe {
    fn name(&self) -> &str {
        &self.name
    }

    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap) {
        match self.options.for_scan(scan) {
            // The name is not used by the extraction; an empty one does not allocate.
            Some(options) => WsacGe {
                options,
                name: String::new(),
            }
            .extract_with(scan, rng, out, None),
            None => self.extract_with(scan, rng, out, None),
        }
    }

    fn gates(&self) -> crate::ReportGates {
        self.report_gates().public()
    }

    fn gates_for(&self, scan: &Scan) -> crate::ReportGates {
        match self.options.for_scan(scan) {
            Some(options) => WsacGe {
                options,
                name: String::new(),
            }
            .gates(),
            None => self.gates(),
        }
    }
}
