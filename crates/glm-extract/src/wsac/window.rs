//! WSAC, window sample consensus (SPEC §2.5, thesis §4.1, algorithms 9–10).
use super::refine::refine_tukey;
use super::report::{Gates, ReportScratch, finish_report, report_line};
use super::segments::{
    aligned, cut_see_through, cut_segments, flag_steps, piece_ends, precise, tukey_unit,
};
use super::{RefineOptions, RefineScale, WsacOptions};
use crate::OptionsError;
use crate::post::dist;
use crate::{Extractor, LineMap, Scan};
use glm_fit::GlmRng;
use glm_fit::NormalLine;
use rand::RngExt;
use std::cell::RefCell;
use std::ops::Range;

/// WSAC, window sample consensus (SPEC §2.5, thesis algorithms 9–10).
///
/// A window of `window` unassociated points slides (randomly, by up to `max_slide`)
/// from a reference point; the two-point line with the largest Tukey consensus in it
/// is accepted when that consensus reaches `min_consensus`; then all unassociated
/// points of the scan within `band` are gathered, small SLD segments dropped, the line
/// refined by IRLS (Tukey) and its points associated irrevocably.
///
/// ```
/// use glm_extract::{Extractor, Scan, Wsac};
/// use glm_fit::{Point2, rng_from_seed};
/// // A wall 1 m ahead, seen as 60 points.
/// let pts: Vec<_> = (0..60).map(|i| Point2::new(1.0, -0.6 + 0.02 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let map = Wsac::default().extract(&scan, &mut rng_from_seed(1));
/// assert_eq!(map.len(), 1);
/// assert!((map.lines()[0].line.r() - 1.0).abs() < 1e-9);
/// assert!(map.unassociated().is_empty());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Wsac {
    options: WsacOptions,
    name: String,
}

impl Default for Wsac {
    fn default() -> Self {
        Wsac {
            options: WsacOptions::default(),
            name: "wsac".to_string(),
        }
    }
}

#[derive(Default)]
struct WsacScratch {
    free: Vec<usize>,
    assoc: Vec<bool>,
    members: Vec<usize>,
    kept: Vec<usize>,
    prev: Vec<usize>,
    segs: Vec<Range<usize>>,
    kept_segs: Vec<Range<usize>>,
    tmp: Vec<Range<usize>>,
    resid: Vec<f64>,
    report: ReportScratch,
}

thread_local! {
    static WSAC_SCRATCH: RefCell<WsacScratch> = RefCell::new(WsacScratch::default());
}

impl Wsac {
    /// WSAC with the given options, named `"wsac"`.
    ///
    /// ```
    /// let w = glm_extract::Wsac::new(glm_extract::WsacOptions::default()).unwrap();
    /// assert_eq!(w.options().window, 10);
    /// ```
    pub fn new(options: WsacOptions) -> Result<Wsac, OptionsError> {
        Wsac::named("wsac", options)
    }

    /// WSAC with the given options and registry name.
    ///
    /// ```
    /// use glm_extract::{Extractor, Wsac, WsacOptions};
    /// let w = Wsac::named("wsac/t20", WsacOptions { window: 20, ..Default::default() }).unwrap();
    /// assert_eq!(w.name(), "wsac/t20");
    /// ```
    pub fn named(name: &str, options: WsacOptions) -> Result<Wsac, OptionsError> {
        options.validate()?;
        Ok(Wsac {
            options,
            name: name.to_string(),
        })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::Wsac::default().options().max_slide, 2);
    /// ```
    pub fn options(&self) -> &WsacOptions {
        &self.options
    }

    /// Algorithm 9: the best two-point line of the sliding window from position `l`
    /// of the free list, and its consensus.
    fn local_search(
        &self,
        scan: &Scan,
        free: &[usize],
        l: usize,
        rng: &mut GlmRng,
    ) -> Option<(NormalLine, f64)> {
        let o = &self.options;
        let (x, y) = (scan.x(), scan.y());
        let nf = free.len();
        let inv_reach = 1.0 / (o.common.sigma * o.common.tukey_k);
        let sin2_lambda = o.common.min_grazing_angle.max(0.0).sin().powi(2);
        let mut best: Option<(NormalLine, f64)> = None;
        for _ in 0..o.trials {
            let k = rng.random_range(0..=o.max_slide);
            let start = (l + k).min(nf - 2);
            let end = (start + o.window).min(nf);
            let win = &free[start..end];
            let w = win.len();
            let a = rng.random_range(0..w);
            let mut b = rng.random_range(0..w - 1);
            if b >= a {
                b += 1;
            }
            let (ia, ib) = (win[a], win[b]);
            let Some(h) = NormalLine::through(x[ia], y[ia], x[ib], y[ib]) else {
                continue;
            };
            if h.grazing(0.5 * (x[ia] + x[ib]), 0.5 * (y[ia] + y[ib]), sin2_lambda) {
                continue;
            }
            let consensus: f64 = win
                .iter()
                .map(|&i| tukey_unit(h.signed(x[i], y[i]) * inv_reach))
                .sum();
            if consensus > best.map_or(0.0, |b| b.1) {
                best = Some((h, consensus));
            }
        }
        best
    }

    /// Cuts `members` (scan order, near `h`) into segments and keeps in `kept` (with
    /// their ranges in `kept_segs`) those large and dense enough and, when
    /// `check_aligned`, running along `line`.
    #[allow(clippy::too_many_arguments)]
    fn select(
        &self,
        scan: &Scan,
        members: &[usize],
        h: &NormalLine,
        line: &glm_fit::Line,
        check_aligned: bool,
        segs: &mut Vec<Range<usize>>,
        tmp: &mut Vec<Range<usize>>,
        kept: &mut Vec<usize>,
        kept_segs: &mut Vec<Range<usize>>,
    ) {
        let o = &self.options;
        let (x, y) = (scan.x(), scan.y());
        cut_segments(
            scan,
            members,
            &o.common.sld,
            o.common.min_grazing_angle,
            o.common.sigma,
            segs,
        );
        cut_see_through(scan, members, h, o.common.see_through_margin, segs, tmp);
        kept.clear();
        kept_segs.clear();
        for seg in segs.iter() {
            let piece = &members[seg.clone()];
            let (ka, kb, beams) = piece_ends(scan, piece);
            let (first, last) = (piece[ka], piece[kb]);
            let len = dist(x[last] - x[first], y[last] - y[first]);
            let density = seg.len() as f64 / beams as f64;
            if seg.len() >= o.common.min_segment_points.max(2)
                && len >= o.common.min_segment_length
                && density >= o.min_segment_density
                && (!check_aligned
                    || aligned(x, y, piece, line, o.common.sigma, o.max_misalignment))
            {
                let st = kept.len();
                kept.extend_from_slice(piece);
                kept_segs.push(st..kept.len());
            }
        }
    }

    /// Algorithm 10 step 3: gather, prune, refine (repeated `passes` times), then
    /// associate and add to the map. False when fewer than two points survive.
    fn global(
        &self,
        scan: &Scan,
        hyp: NormalLine,
        sc: &mut WsacScratch,
        out: &mut LineMap,
    ) -> bool {
        let o = &self.options;
        let (x, y) = (scan.x(), scan.y());
        let WsacScratch {
            free,
            assoc,
            members,
            kept,
            prev,
            segs,
            kept_segs,
            tmp,
            resid,
            report,
        } = sc;
        let mut line = hyp.line();
        let mut h = hyp;
        let mut refined = false;
        // Passes only need the line roughly: two IRLS iterations at the sensor scale.
        let quick = RefineOptions {
            max_iterations: o.common.refine.max_iterations.min(2),
            scale: RefineScale::Sensor,
            ..o.common.refine
        };
        prev.clear();
        for pass in 0..o.common.passes {
            members.clear();
            members.extend(
                free.iter()
                    .copied()
                    .filter(|&i| h.signed(x[i], y[i]).abs() < o.band),
            );
            self.select(
                scan,
                members,
                &h,
                &line,
                pass > 0,
                segs,
                tmp,
                kept,
                kept_segs,
            );
            if kept.len() < 2 {
                return false;
            }
            let Some(r) = refine_tukey(
                x,
                y,
                kept,
                line,
                o.common.sigma,
                o.common.tukey_k,
                &quick,
                resid,
            ) else {
                return false;
            };
            refined = true;
            line = r.line;
            h = NormalLine::of(&line);
            if kept == prev {
                break;
            }
            prev.clear();
            prev.extend_from_slice(kept);
        }
        if !refined {
            return false;
        }
        // The support is settled: refine to convergence.
        let Some(mut r) = refine_tukey(
            x,
            y,
            kept,
            line,
            o.common.sigma,
            o.common.tukey_k,
            &o.common.refine,
            resid,
        ) else {
            return false;
        };
        if o.common.step_window >= 2 && o.common.step_sigmas.is_finite() {
            // Beyond the thesis: drop the runs of points that sit off the refined line
            // as a group (a door recessed a few cm in its wall, SPEC §3): they stay
            // unassociated, free to make their own line, and the line is refined on
            // the rest.
            let hr = NormalLine::of(&r.line);
            let off = flag_steps(
                scan,
                kept,
                kept_segs,
                &hr,
                o.common.step_window,
                o.common.step_sigmas * o.common.sigma,
                prev,
            );
            if off > 0 {
                members.clear();
                members.extend(
                    kept.iter()
                        .zip(prev.iter())
                        .filter(|p| *p.1 == 0)
                        .map(|p| *p.0),
                );
                let line0 = r.line;
                self.select(scan, members, &hr, &line0, true, segs, tmp, kept, kept_segs);
                if kept.len() < 2 {
                    return false;
                }
                let Some(again) = refine_tukey(
                    x,
                    y,
                    kept,
                    line0,
                    o.common.sigma,
                    o.common.tukey_k,
                    &o.common.refine,
                    resid,
                ) else {
                    return false;
                };
                r = again;
            }
        }
        for &i in kept.iter() {
            assoc[i] = true;
        }
        if !precise(&r.covariance, o.common.max_alpha_std, o.common.max_r_std) {
            return true;
        }
        // Each piece is fitted, cleaned and gated on its own (`report`).
        if !(o.common.split_segments && kept_segs.len() > 1) {
            kept_segs.clear();
            kept_segs.push(0..kept.len());
        }
        let gates = self.report_gates();
        report_line(
            scan,
            out,
            &r,
            kept,
            kept_segs,
            &o.common.sld,
            &gates,
            report,
            |_| true,
        );
        true
    }

    /// The gates of the reporting stage.
    fn report_gates(&self) -> Gates {
        let o = &self.options;
        Gates::of(&o.common, o.band, 0)
    }

    fn run(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap, sc: &mut WsacScratch) {
        let o = &self.options;
        sc.free.clear();
        sc.free.extend_from_slice(scan.valid_indices());
        sc.assoc.clear();
        sc.assoc.resize(scan.len(), false);
        let step = o.max_slide + 1;
        let mut l = 0usize;
        loop {
            let nf = sc.free.len();
            // No window from l can reach c_min (consensus ≤ points in the window).
            if nf < 2 || l + 2 > nf || ((nf - l) as f64) < o.min_consensus {
                break;
            }
            let mut success = false;
            if let Some((h, c)) = self.local_search(scan, &sc.free, l, rng)
                && c >= o.min_consensus
            {
                success = self.global(scan, h, sc, out);
            }
            if success {
                // Next reference: the first unassociated point from the old one on.
                let reference = sc.free[l];
                let assoc = &sc.assoc;
                sc.free.retain(|&i| !assoc[i]);
                l = sc.free.partition_point(|&i| i < reference);
            } else {
                // The (k_s + 2)-th point of the previous window.
                l += step;
            }
        }
    }
}

impl Extractor for Wsac {
    fn name(&self) -> &str {
        &self.name
    }

    fn gates(&self) -> crate::ReportGates {
        self.report_gates().public()
    }

    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap) {
        // Under a per-scan sensor model, a copy with the scan's options runs (an
        // empty name does not allocate).
        let resolved = self.options.for_scan(scan).map(|options| Wsac {
            options,
            name: String::new(),
        });
        let this = resolved.as_ref().unwrap_or(self);
        out.clear();
        let gates = this.report_gates();
        WSAC_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut sc) => {
                this.run(scan, rng, out, &mut sc);
                finish_report(scan, out, &gates, &mut sc.report);
            }
            Err(_) => {
                let mut sc = WsacScratch::default();
                this.run(scan, rng, out, &mut sc);
                finish_report(scan, out, &gates, &mut sc.report);
            }
        });
        out.finish(scan);
    }

    fn gates_for(&self, scan: &Scan) -> crate::ReportGates {
        match self.options.for_scan(scan) {
            Some(options) => Wsac {
                options,
                name: String::new(),
            }
            .gates(),
            None => self.gates(),
        }
    }
}
