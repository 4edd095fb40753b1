//! The last step of WSAC's and WSAC-GE's reporting (beyond the thesis; SPEC §2.5–2.6
//! report segments, docs/algorithms.md "Growing reported segments"): a reported
//! segment often stops a few readings short of its wall's visible extent (the
//! gathering band of a noisy local line missed them, or a step-test run took them
//! and left them free). Each entry takes the unassociated valid readings that follow
//! its ends in scan order while they lie within the association band of its line and
//! SLD (SPEC §2.3) would not break before them; the entries of its `line_id` are then
//! refitted together on all their points, and the result is kept only when every
//! point of every entry lies within the band of the new fit, no run of them fails
//! the step test, and the fit passes the precision gates. Otherwise the entries stay
//! as they were. Every invariant of the map (`check_map`) still holds afterwards.
use super::refine::refine_tukey;
use super::report::Gates;
use super::segments::{flag_steps, piece_ends, precise};
use crate::{LineMap, Scan, SldOptions};
use glm_fit::{Line, Matrix2, NormalLine, Segment};
use std::ops::Range;

/// Buffers of [`grow_ends`], reused scan after scan.
#[derive(Debug, Default)]
pub(crate) struct GrowScratch {
    used: Vec<bool>,
    /// Per entry: line, covariance, segment, line_id.
    entries: Vec<(Line, Matrix2, Segment, usize)>,
    supports: Vec<Vec<usize>>,
    grown: Vec<Vec<usize>>,
    union: Vec<usize>,
    group: Vec<usize>,
    resid: Vec<f64>,
    flags: Vec<usize>,
    one: Vec<Range<usize>>,
}

/// Extends `piece` (scan order, not crossing a seam) over the free valid readings
/// after its last and before its first member that lie within `band` of `h` and
/// that SLD joins to their neighbour; returns how many were added.
fn extend(
    scan: &Scan,
    piece: &mut Vec<usize>,
    h: &NormalLine,
    band: f64,
    sld: &SldOptions,
    used: &[bool],
) -> usize {
    let (x, y) = (scan.x(), scan.y());
    let valid = scan.valid_indices();
    let before = piece.len();
    let (Some(&first), Some(&last)) = (piece.first(), piece.last()) else {
        return 0;
    };
    let ok = |prev: usize, j: usize| {
        !used[j]
            && h.distance(x[j], y[j]) <= band
            && crate::sld::joined(scan, prev, j, prev.abs_diff(j) - 1, sld)
    };
    // After the last member.
    if let Ok(p) = valid.binary_search(&last) {
        let mut prev = last;
        for &j in &valid[p + 1..] {
            if !ok(prev, j) {
                break;
            }
            piece.push(j);
            prev = j;
        }
    }
    // Before the first (pushed at the end, then moved to the front).
    let tail = piece.len();
    if let Ok(p) = valid.binary_search(&first) {
        let mut prev = first;
        for &j in valid[..p].iter().rev() {
            if !ok(prev, j) {
                break;
            }
            piece.push(j);
            prev = j;
        }
    }
    let front = piece.len() - tail;
    if front > 0 {
        piece[tail..].reverse();
        piece.rotate_right(front);
    }
    piece.len() - before
}

/// Whether `piece` passes the band and the step test against `h`.
fn fits(scan: &Scan, piece: &[usize], h: &NormalLine, g: &Gates, sc: &mut GrowScratch) -> bool {
    let (x, y) = (scan.x(), scan.y());
    if piece.iter().any(|&i| h.distance(x[i], y[i]) > g.band) {
        return false;
    }
    let window = g.step_window.min(piece.len());
    if window < 2 || !g.step_sigmas.is_finite() {
        return true;
    }
    sc.one.clear();
    sc.one.push(0..piece.len());
    flag_steps(
        scan,
        piece,
        &sc.one,
        h,
        window,
        g.step_sigmas * g.sigma,
        &mut sc.flags,
    ) == 0
}

/// Grows the entries of `out` (see the module docs). Allocates nothing once the
/// buffers have grown to the scan's size.
pub(crate) fn grow_ends(
    scan: &Scan,
    out: &mut LineMap,
    g: &Gates,
    sld: &SldOptions,
    sc: &mut GrowScratch,
) {
    let n = out.len();
    if n == 0 {
        return;
    }
    sc.used.clear();
    sc.used.resize(scan.len(), false);
    sc.entries.clear();
    while sc.supports.len() < n {
        sc.supports.push(Vec::new());
        sc.grown.push(Vec::new());
    }
    for k in 0..n {
        let l = &out.lines()[k];
        sc.entries
            .push((l.line, l.covariance, l.segment, l.line_id));
        sc.supports[k].clear();
        sc.supports[k].extend_from_slice(out.support(k));
        for &i in out.support(k) {
            sc.used[i] = true;
        }
    }
    let mut changed = false;
    for k in 0..n {
        let id = sc.entries[k].3;
        // Each group once, from its first entry.
        if sc.entries[..k].iter().any(|e| e.3 == id) {
            continue;
        }
        sc.group.clear();
        sc.group.extend((k..n).filter(|&j| sc.entries[j].3 == id));
        let mut added = 0;
        for gi in 0..sc.group.len() {
            let j = sc.group[gi];
            let mut piece = std::mem::take(&mut sc.grown[j]);
            piece.clear();
            piece.extend_from_slice(&sc.supports[j]);
            let (ka, kb, _) = piece_ends(scan, &piece);
            if (ka, kb) == (0, piece.len() - 1) {
                let h = NormalLine::of(&sc.entries[j].0);
                added += extend(scan, &mut piece, &h, g.band, sld, &sc.used);
                // Taken: another piece of the group does not take them again.
                for &i in &piece {
                    sc.used[i] = true;
                }
            }
            sc.grown[j] = piece;
        }
        if added == 0 {
            continue;
        }
        if try_group(scan, g, sc, k, id) {
            changed = true;
        } else {
            // Free the readings the group took.
            for gi in 0..sc.group.len() {
                let j = sc.group[gi];
                for &i in &sc.grown[j] {
                    sc.used[i] = false;
                }
                for &i in &sc.supports[j] {
                    sc.used[i] = true;
                }
            }
        }
    }
    if !changed {
        return;
    }
    out.clear();
    for k in 0..n {
        let (line, cov, seg, id) = sc.entries[k];
        // The support is valid and has at least 2 points (it had), so this succeeds.
        if out
            .push_with_segment(scan, line, cov, sc.supports[k].iter().copied(), seg)
            .is_ok()
        {
            out.set_line_id(out.len() - 1, id);
        }
    }
}

/// Refits the grown pieces of the group `sc.group` (line_id `id`, first entry `k`)
/// together; when every piece fits the result, it becomes their line and the grown
/// pieces their supports. Returns whether it did.
fn try_group(scan: &Scan, g: &Gates, sc: &mut GrowScratch, k: usize, id: usize) -> bool {
    let (x, y) = (scan.x(), scan.y());
    sc.union.clear();
    for &j in &sc.group {
        sc.union.extend_from_slice(&sc.grown[j]);
    }
    sc.union.sort_unstable();
    let Some(r) = refine_tukey(
        x,
        y,
        &sc.union,
        sc.entries[k].0,
        g.sigma,
        g.tukey_k,
        &g.refine,
        &mut sc.resid,
    ) else {
        return false;
    };
    if !precise(&r.covariance, g.max_alpha_std, g.max_r_std) {
        return false;
    }
    let h = NormalLine::of(&r.line);
    for gi in 0..sc.group.len() {
        let piece = std::mem::take(&mut sc.grown[sc.group[gi]]);
        let ok = fits(scan, &piece, &h, g, sc);
        sc.grown[sc.group[gi]] = piece;
        if !ok {
            return false;
        }
    }
    for gi in 0..sc.group.len() {
        let j = sc.group[gi];
        let piece = &sc.grown[j];
        let (ka, kb, _) = piece_ends(scan, piece);
        let seg = Segment::new(r.line, scan.point(piece[ka]), scan.point(piece[kb]));
        sc.entries[j] = (r.line, r.covariance, seg, id);
        std::mem::swap(&mut sc.supports[j], &mut sc.grown[j]);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WsacCommon;
    use glm_fit::Point2;

    /// A wall y = 1 of 40 readings, a reading 10 cm in front after it, then more
    /// wall; a line on readings 10..30 grows to 0..40 and no farther.
    #[test]
    fn segments_grow_over_free_in_band_readings_only() {
        let mut pts: Vec<Point2> = (0..40)
            .map(|i| {
                let e = if i % 2 == 0 { 0.005 } else { -0.005 };
                Point2::new(-1.0 + 0.05 * i as f64, 1.0 + e)
            })
            .collect();
        pts.push(Point2::new(1.0, 0.9));
        pts.extend((0..5).map(|i| Point2::new(1.05 + 0.05 * i as f64, 1.0)));
        let scan = Scan::from_points(&pts).unwrap();
        let mut map = LineMap::new();
        map.push_fitted(&scan, 10..30, 0.02).unwrap();
        let c = WsacCommon::default();
        let g = Gates::of(&c, 0.06, 5);
        let mut sc = GrowScratch::default();
        grow_ends(&scan, &mut map, &g, &c.sld, &mut sc);
        assert_eq!(map.support(0), (0..40).collect::<Vec<_>>().as_slice());
        let seg = map.lines()[0].segment;
        assert!((seg.start().x + 1.0).abs() < 1e-3 && (seg.end().x - 0.95).abs() < 1e-3);
        assert!((map.lines()[0].line.r() - 1.0).abs() < 1e-3);
        // Readings of another line are not taken: a second line on 0..5 stops it.
        let mut map = LineMap::new();
        map.push_fitted(&scan, 10..30, 0.02).unwrap();
        map.push_fitted(&scan, 0..5, 0.02).unwrap();
        grow_ends(&scan, &mut map, &g, &c.sld, &mut sc);
        assert_eq!(map.support(0), (5..40).collect::<Vec<_>>().as_slice());
        assert_eq!(map.support(1), &[0, 1, 2, 3, 4]);
    }
}
