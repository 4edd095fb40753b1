//! The final stage of WSAC-GE (SPEC §2.6 steps 3–4): association of each point to
//! its line of largest correspondence, IRLS refinement, then (beyond the thesis)
//! re-association to the refined lines, merging of similar lines, the step test and
//! the reporting of segments (`report`: each piece fitted and gated on its own).
use super::{GeScratch, WsacGe};
use crate::post::dist;
use crate::wsac::refine::refine_tukey;
use crate::wsac::report::{Gates, report_line};
use crate::wsac::segments::{BLOCK, CutRule, cut_see_through, flag_steps, piece_ends, precise};
use crate::{LineMap, Scan};
use glm_fit::Line;
use glm_fit::NormalLine;

/// No line (an unassociated point).
const NONE: u32 = u32::MAX;

impl WsacGe {
    /// Steps 3–4: association by the largest c_ij (= largest W_ij, the normaliser is
    /// per point), IRLS refinement, lines with fewer than `min_points` dropped; then
    /// (passes ≥ 2) re-association to the nearest refined line within
    /// `regather_band`, pruning of unreportable segments and refinement again.
    pub(super) fn finish(&self, scan: &Scan, sc: &mut GeScratch, out: &mut LineMap) {
        let o = &self.options;
        let c = &o.common;
        let n = sc.px.len();
        sc.assign.clear();
        sc.assign
            .extend((0..n).map(|i| sc.score.strongest(i).map_or(NONE, |j| j as u32)));
        sc.index_assign();
        let (x, y) = (scan.x(), scan.y());
        let slots = sc.lines.len();
        sc.fits.clear();
        sc.fits.resize(slots, None);
        sc.fit_h.clear();
        sc.fit_h.resize(slots, NormalLine::of(&Line::new(0.0, 0.0)));
        sc.count.clear();
        sc.count.resize(slots, 0);
        let min_points = o.min_points.max(2);
        sc.fitted.clear();
        for pass in 0..c.passes {
            if pass > 0 && o.merge_similar {
                // Refined lines similar (app. B) to one with more points are dropped:
                // their points go to it on re-association.
                let mut next = sc.fitted.next_from(0);
                while let Some(j) = next {
                    next = sc.fitted.next_from(j + 1);
                    let Some(a) = sc.fits[j] else { continue };
                    let mut rest = next;
                    while let Some(k) = rest {
                        rest = sc.fitted.next_from(k + 1);
                        let Some(b) = sc.fits[k] else { continue };
                        if o.similarity.are_similar(&a.line, &b.line) {
                            if sc.count[k] <= sc.count[j] {
                                sc.fitted.remove(k);
                            } else {
                                sc.fitted.remove(j);
                                break;
                            }
                        }
                    }
                    next = sc.fitted.next_from(j + 1);
                }
            }
            if pass > 0 {
                // Re-associate every valid point to the nearest refined line.
                // Per block of points, only the lines that can be within the band of
                // one of them are compared (in the same order: the same nearest line).
                let mut moved = false;
                for i in 0..n {
                    if i % BLOCK == 0 {
                        sc.near.clear();
                        let b = i / BLOCK;
                        sc.near.extend(
                            sc.fitted
                                .iter()
                                .filter(|&j| !sc.blocks.far(b, &sc.fit_h[j], o.regather_band)),
                        );
                    }
                    let mut best = (NONE, o.regather_band);
                    for &j in &sc.near {
                        let e = sc.fit_h[j].signed(sc.px[i], sc.py[i]).abs();
                        if e < best.1 {
                            best = (j as u32, e);
                        }
                    }
                    moved |= sc.assign[i] != best.0;
                    sc.assign[i] = best.0;
                }
                if !moved {
                    break;
                }
                sc.index_assign();
            }
            if pass == 0 {
                sc.pass_lines.copy_from(sc.score.active());
            } else {
                sc.pass_lines.copy_from(&sc.fitted);
            }
            sc.fitted.clear();
            let mut next = sc.pass_lines.next_from(0);
            while let Some(j) = next {
                next = sc.pass_lines.next_from(j + 1);
                sc.gather(j);
                let previous = sc.fits[j].map(|r| r.line);
                sc.fits[j] = None;
                if sc.bucket.len() < min_points {
                    continue;
                }
                let start = if pass == 0 {
                    sc.lines[j]
                } else {
                    // Fit only the points of segments that can be reported.
                    self.cut_bucket(scan, sc, j);
                    sc.kept.clear();
                    for seg in &sc.segs {
                        let piece = &sc.bucket[seg.clone()];
                        if self.reportable(scan, piece, true) {
                            sc.kept.extend_from_slice(piece);
                        }
                    }
                    if sc.kept.len() < min_points {
                        continue;
                    }
                    std::mem::swap(&mut sc.bucket, &mut sc.kept);
                    match previous {
                        Some(l) => l,
                        None => continue,
                    }
                };
                let Some(r) = refine_tukey(
                    x,
                    y,
                    &sc.bucket,
                    start,
                    c.sigma,
                    c.tukey_k,
                    &c.refine,
                    &mut sc.resid,
                ) else {
                    continue;
                };
                sc.fit_h[j] = NormalLine::of(&r.line);
                sc.fits[j] = Some(r);
                sc.count[j] = sc.bucket.len();
                sc.fitted.insert(j);
            }
        }
        let mut next = sc.fitted.next_from(0);
        while let Some(j) = next {
            next = sc.fitted.next_from(j + 1);
            let Some(r) = sc.fits[j] else {
                continue;
            };
            sc.gather(j);
            if sc.bucket.len() < min_points {
                continue;
            }
            if !precise(&r.covariance, c.max_alpha_std, c.max_r_std) {
                continue;
            }
            let mut r = r;
            if c.step_window >= 2 && c.step_sigmas.is_finite() {
                // Beyond the thesis, as WSAC: runs of points off the refined line as a
                // group (a recessed door) leave it; the line is refined without them.
                self.cut_bucket(scan, sc, j);
                let off = flag_steps(
                    scan,
                    &sc.bucket,
                    &sc.segs,
                    &sc.fit_h[j],
                    c.step_window,
                    c.step_sigmas * c.sigma,
                    &mut sc.flags,
                );
                if off > 0 {
                    sc.kept.clear();
                    sc.kept.extend(
                        sc.bucket
                            .iter()
                            .zip(&sc.flags)
                            .filter(|p| *p.1 == 0)
                            .map(|p| *p.0),
                    );
                    std::mem::swap(&mut sc.bucket, &mut sc.kept);
                    if sc.bucket.len() < min_points {
                        continue;
                    }
                    let Some(again) = refine_tukey(
                        x,
                        y,
                        &sc.bucket,
                        r.line,
                        c.sigma,
                        c.tukey_k,
                        &c.refine,
                        &mut sc.resid,
                    ) else {
                        continue;
                    };
                    if !precise(&again.covariance, c.max_alpha_std, c.max_r_std) {
                        continue;
                    }
                    r = again;
                    sc.fit_h[j] = NormalLine::of(&r.line);
                }
            }
            // Each piece is fitted, cleaned and gated on its own (`report`).
            if c.split_segments {
                self.cut_bucket(scan, sc, j);
            } else {
                sc.segs.clear();
                sc.segs.push(0..sc.bucket.len());
            }
            let gates = self.report_gates();
            let bucket = &sc.bucket;
            report_line(
                scan,
                out,
                &r,
                bucket,
                &sc.segs,
                &c.sld,
                &gates,
                &mut sc.report,
                |seg| self.reportable(scan, &bucket[seg.clone()], false),
            );
        }
    }

    /// The gates of the reporting stage.
    pub(super) fn report_gates(&self) -> Gates {
        let o = &self.options;
        Gates::of(&o.common, o.regather_band, o.min_points)
    }

    /// Cuts `sc.bucket` (the points of line `j`, scan order) into `sc.segs`: SLD
    /// with the incidence bound, then the see-through cut against the refined line.
    fn cut_bucket(&self, scan: &Scan, sc: &mut GeScratch, j: usize) {
        let c = &self.options.common;
        let rule = CutRule::new(scan, &c.sld, c.min_grazing_angle, c.sigma);
        sc.breaks.cut_members(&rule, &sc.bucket, &mut sc.segs);
        cut_see_through(
            scan,
            &sc.bucket,
            &sc.fit_h[j],
            c.see_through_margin,
            &mut sc.segs,
            &mut sc.tmp,
        );
    }

    /// Whether a piece of a line (scan indices, scan order) is large enough to
    /// report: `min_points` and `min_segment_points` points, `min_segment_length`
    /// long and, with `dense`, filling `penalty_min_density` of the beams it spans.
    fn reportable(&self, scan: &Scan, piece: &[usize], dense: bool) -> bool {
        let o = &self.options;
        if piece.len() < o.min_points.max(o.common.min_segment_points).max(2) {
            return false;
        }
        let (ka, kb, beams) = piece_ends(scan, piece);
        let (a, b) = (piece[ka], piece[kb]);
        let (x, y) = (scan.x(), scan.y());
        dist(x[b] - x[a], y[b] - y[a]) >= o.common.min_segment_length
            && (!dense || piece.len() as f64 / beams as f64 >= o.penalty_min_density)
    }
}

impl GeScratch {
    /// Lists the valid points of each line slot from `assign` (a stable counting
    /// sort: each slot's points in increasing order), for [`GeScratch::gather`].
    fn index_assign(&mut self) {
        let slots = self.lines.len();
        self.slot_start.clear();
        self.slot_start.resize(slots + 1, 0);
        for &a in &self.assign {
            if (a as usize) < slots {
                self.slot_start[a as usize + 1] += 1;
            }
        }
        for j in 0..slots {
            self.slot_start[j + 1] += self.slot_start[j];
        }
        self.by_slot.clear();
        self.by_slot.resize(self.slot_start[slots], 0);
        // slot_start[j] runs to the end of slot j's list while filling, then is
        // shifted back.
        for (p, &a) in self.assign.iter().enumerate() {
            if (a as usize) < slots {
                let at = &mut self.slot_start[a as usize];
                self.by_slot[*at] = p as u32;
                *at += 1;
            }
        }
        for j in (1..=slots).rev() {
            self.slot_start[j] = self.slot_start[j - 1];
        }
        self.slot_start[0] = 0;
    }

    /// The points associated with line `j` (scan indices, scan order) into `bucket`,
    /// from the lists of the last [`GeScratch::index_assign`].
    fn gather(&mut self, j: usize) {
        self.bucket.clear();
        let (a, b) = (self.slot_start[j], self.slot_start[j + 1]);
        let sidx = &self.sidx;
        self.bucket
            .extend(self.by_slot[a..b].iter().map(|&p| sidx[p as usize]));
    }
}
