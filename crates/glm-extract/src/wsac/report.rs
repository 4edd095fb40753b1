//! The reporting stage WSAC and WSAC-GE share (SPEC §2.5–2.6, beyond the thesis):
//! the pieces of one refined line become map entries that each mean what they say.
//!
//! A line's points are cut into pieces (SLD segments, see `segments`). The pieces
//! first try the fit they share: the line's refined fit when one piece holds all its
//! points, else the IRLS refit of their union. A piece keeps that fit only when all
//! its points lie within the association band of it and no run of them sits off it
//! (the step test, window `min(step_window, points)`); otherwise, or with
//! `own_piece_fits`, it is fitted on its own points, and then, until nothing changes,
//! points beyond the band of its own line leave it, runs off the line as a group
//! leave it, and it is fitted again. A piece is reported when it then passes every
//! gate on what is reported: its points, the length between the projections of its
//! end points, and the precision of its fit. Pieces whose ends lie within the band of
//! the line they came from share that line's [`line_id`](crate::MapLine::line_id).
use super::WsacCommon;
use super::polish::{GrowScratch, grow_ends};
use super::refine::{RefineOptions, Refined, refine_tukey};
use super::segments::{flag_steps, piece_ends, precise};
use crate::{LineMap, Scan, SldOptions};
use glm_fit::{Line, NormalLine, Segment};
use std::ops::Range;

/// Rounds of drop-and-refit per piece; a piece still changing after them is not
/// reported (each round removes at least one point, so this bounds the work).
const MAX_ROUNDS: usize = 6;

/// What a reported segment must satisfy, and how pieces are refitted.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Gates {
    pub band: f64,
    pub min_points: usize,
    pub min_length: f64,
    pub step_window: usize,
    pub step_sigmas: f64,
    pub sigma: f64,
    pub tukey_k: f64,
    pub max_alpha_std: f64,
    pub max_r_std: f64,
    pub refine: RefineOptions,
    pub own_piece_fits: bool,
    pub grow_ends: bool,
    pub sld: SldOptions,
}

impl Gates {
    /// The gates of `common` with the extractor's own association `band` and point
    /// minimum (raised to `common.min_segment_points` and 2).
    pub(crate) fn of(common: &WsacCommon, band: f64, min_points: usize) -> Gates {
        let c = common;
        Gates {
            band,
            min_points: min_points.max(c.min_segment_points).max(2),
            min_length: c.min_segment_length,
            step_window: c.step_window,
            step_sigmas: c.step_sigmas,
            sigma: c.sigma,
            tukey_k: c.tukey_k,
            max_alpha_std: c.max_alpha_std,
            max_r_std: c.max_r_std,
            refine: c.refine,
            own_piece_fits: c.own_piece_fits,
            grow_ends: c.grow_ends,
            sld: c.sld,
        }
    }

    /// The public form, for checking a map ([`crate::ReportGates`]).
    pub(crate) fn public(&self) -> crate::ReportGates {
        crate::ReportGates {
            band: self.band,
            min_points: self.min_points.max(2),
            min_length: self.min_length,
            step_window: self.step_window,
            step_limit: self.step_sigmas * self.sigma,
        }
    }
}

/// Buffers of the reporting stage, reused scan after scan.
#[derive(Debug, Default)]
pub(crate) struct ReportScratch {
    piece: Vec<usize>,
    kept: Vec<usize>,
    flags: Vec<usize>,
    resid: Vec<f64>,
    one: Vec<Range<usize>>,
    pieces: Vec<Vec<usize>>,
    grow: GrowScratch,
}

/// The end of reporting, once every line of the scan is in `out`: grows the
/// segments over the free in-band readings next to their ends when
/// `g.grow_ends` ([`grow_ends`]).
pub(crate) fn finish_report(scan: &Scan, out: &mut LineMap, g: &Gates, rs: &mut ReportScratch) {
    if g.grow_ends {
        grow_ends(scan, out, g, &g.sld, &mut rs.grow);
    }
}

/// Reports the pieces `segs` of `members` (scan order) of the refined line `fit`:
/// each piece that `keep` accepts goes through [`report_piece`]. On a 360° scan the
/// last kept piece and the first are one piece when SLD (SPEC §2.3) would not break
/// between them across the seam.
#[allow(clippy::too_many_arguments)]
pub(crate) fn report_line(
    scan: &Scan,
    out: &mut LineMap,
    fit: &Refined,
    members: &[usize],
    segs: &[Range<usize>],
    sld: &SldOptions,
    g: &Gates,
    rs: &mut ReportScratch,
    keep: impl Fn(&Range<usize>) -> bool,
) {
    let first = segs.iter().position(&keep);
    let last = segs.iter().rposition(&keep);
    let seam = match (first, last) {
        (Some(f), Some(l)) if f != l && scan.wraps_around() => {
            let (i, j) = (members[segs[l].end - 1], members[segs[f].start]);
            crate::sld::joined(scan, i, j, (scan.len() - 1 - i) + j, sld).then_some((f, l))
        }
        _ => None,
    };
    // The kept pieces, in scan order (the seam piece: the earlier indices first).
    let mut n = 0;
    for (k, seg) in segs.iter().enumerate() {
        if !keep(seg) || seam.is_some_and(|(_, l)| k == l) {
            continue;
        }
        if n == rs.pieces.len() {
            rs.pieces.push(Vec::new());
        }
        let p = &mut rs.pieces[n];
        p.clear();
        p.extend_from_slice(&members[seg.clone()]);
        if let Some((f, l)) = seam
            && k == f
        {
            p.extend_from_slice(&members[segs[l].clone()]);
        }
        n += 1;
    }
    if n == 0 {
        return;
    }
    // The fit the pieces share: the line's own when one piece holds all its points,
    // else the refit of their union.
    let whole = n == 1 && rs.pieces[0].len() == members.len();
    let shared = if whole || n == 1 {
        Some(*fit).filter(|_| whole)
    } else {
        rs.kept.clear();
        for p in &rs.pieces[..n] {
            rs.kept.extend_from_slice(p);
        }
        rs.kept.sort_unstable();
        let (x, y) = (scan.x(), scan.y());
        refine_tukey(
            x,
            y,
            &rs.kept,
            fit.line,
            g.sigma,
            g.tukey_k,
            &g.refine,
            &mut rs.resid,
        )
    };
    let shared = if g.own_piece_fits && !whole {
        None
    } else {
        shared
    };
    let parent = NormalLine::of(&fit.line);
    let mut id = None;
    for k in 0..n {
        std::mem::swap(&mut rs.piece, &mut rs.pieces[k]);
        let pushed = report_piece(scan, out, fit.line, shared.as_ref(), g, rs);
        std::mem::swap(&mut rs.piece, &mut rs.pieces[k]);
        if let Some(pushed) = pushed {
            let seg = out.lines()[pushed].segment;
            let on_parent = |p: glm_fit::Point2| parent.distance(p.x, p.y) <= g.band;
            if on_parent(seg.start()) && on_parent(seg.end()) {
                match id {
                    None => id = Some(out.lines()[pushed].line_id),
                    Some(id) => out.set_line_id(pushed, id),
                }
            }
        }
    }
}

/// Fits, cleans and gates the piece in `rs.piece` (scan order; see the module docs)
/// and pushes it; returns its index in `out`. `given` is the piece's own fit when
/// it is already known (a line of one piece), else the piece is fitted from `start`.
fn report_piece(
    scan: &Scan,
    out: &mut LineMap,
    start: Line,
    given: Option<&Refined>,
    g: &Gates,
    rs: &mut ReportScratch,
) -> Option<usize> {
    let (x, y) = (scan.x(), scan.y());
    let min_points = g.min_points.max(2);
    let mut fit = given.copied();
    let mut clean = false;
    for _ in 0..MAX_ROUNDS {
        if rs.piece.len() < min_points {
            return None;
        }
        let r = match fit {
            Some(r) => r,
            None => refine_tukey(
                x,
                y,
                &rs.piece,
                start,
                g.sigma,
                g.tukey_k,
                &g.refine,
                &mut rs.resid,
            )?,
        };
        fit = Some(r);
        let h = NormalLine::of(&r.line);
        let before = rs.piece.len();
        rs.piece.retain(|&i| h.distance(x[i], y[i]) <= g.band);
        let window = g.step_window.min(rs.piece.len());
        if window >= 2 && g.step_sigmas.is_finite() {
            rs.one.clear();
            rs.one.push(0..rs.piece.len());
            let off = flag_steps(
                scan,
                &rs.piece,
                &rs.one,
                &h,
                window,
                g.step_sigmas * g.sigma,
                &mut rs.flags,
            );
            if off > 0 {
                rs.kept.clear();
                rs.kept.extend(
                    rs.piece
                        .iter()
                        .zip(&rs.flags)
                        .filter(|p| *p.1 == 0)
                        .map(|p| *p.0),
                );
                std::mem::swap(&mut rs.piece, &mut rs.kept);
            }
        }
        if rs.piece.len() == before {
            clean = true;
            break;
        }
        fit = None;
    }
    let r = fit.filter(|_| clean && rs.piece.len() >= min_points)?;
    if !precise(&r.covariance, g.max_alpha_std, g.max_r_std) {
        return None;
    }
    let (ka, kb, _) = piece_ends(scan, &rs.piece);
    let segment = Segment::new(r.line, scan.point(rs.piece[ka]), scan.point(rs.piece[kb]));
    if segment.length() < g.min_length {
        return None;
    }
    out.push_with_segment(
        scan,
        r.line,
        r.covariance,
        rs.piece.iter().copied(),
        segment,
    )
    .ok()?;
    Some(out.len() - 1)
}
