//! The segment work WSAC and WSAC-GE share (SPEC §2.3, §2.5–2.6): cutting a line's
//! points into segments (SLD plus the incidence bound and the see-through cut), the
//! ends of a piece on 360° scans, the step test and the alignment test.
use crate::sld::joined;
use crate::{AbdBorges, Scan, SldOptions};
use glm_fit::NormalLine;
use std::ops::Range;

/// SLD (SPEC §2.3) on `members`, then a further cut between consecutive members
/// farther apart than a surface seen at incidence ≤ 90° − λ can put them (Borges &
/// Aldon's bound, SPEC §2.2: `d > r_min · sin Δφ / sin(λ − Δφ) + 3σ`). SLD alone never
/// cuts members at most k_d beams apart, so a line crossing a near object and a far
/// wall in adjacent beams would otherwise make one segment. `lambda ≤ 0` disables the
/// bound.
pub(crate) fn cut_segments(
    scan: &Scan,
    members: &[usize],
    sld: &SldOptions,
    lambda: f64,
    sigma: f64,
    segs: &mut Vec<Range<usize>>,
) {
    let rule = CutRule::new(scan, sld, lambda, sigma);
    cut_by(members.len(), segs, |k| {
        rule.breaks(members[k - 1], members[k])
    });
}

/// Appends to `segs` (cleared) the ranges of `0..m` between the positions `k` where
/// `breaks(k)` says members k − 1 and k are apart.
#[inline(always)]
fn cut_by(m: usize, segs: &mut Vec<Range<usize>>, mut breaks: impl FnMut(usize) -> bool) {
    segs.clear();
    if m == 0 {
        return;
    }
    let mut start = 0;
    for k in 1..m {
        if breaks(k) {
            segs.push(start..k);
            start = k;
        }
    }
    segs.push(start..m);
}

/// The rule of [`cut_segments`] between two readings of a scan: an SLD breakpoint,
/// or (with λ > 0) farther apart than Borges & Aldon's bound. The cut of a member
/// list is the union of both rules' cuts, so one test per consecutive pair gives it.
pub(crate) struct CutRule<'a> {
    scan: &'a Scan,
    sld: SldOptions,
    lambda: f64,
    inv_sin_lambda: f64,
    three_sigma: f64,
    borges: AbdBorges,
}

impl<'a> CutRule<'a> {
    pub(crate) fn new(scan: &'a Scan, sld: &SldOptions, lambda: f64, sigma: f64) -> Self {
        CutRule {
            scan,
            sld: *sld,
            lambda,
            inv_sin_lambda: 1.0 / lambda.sin(),
            three_sigma: 3.0 * sigma,
            borges: AbdBorges {
                lambda,
                sigma_r: sigma,
            },
        }
    }

    /// Whether readings `i < j` (consecutive members of a line) are in different
    /// segments.
    #[inline]
    pub(crate) fn breaks(&self, i: usize, j: usize) -> bool {
        if !joined(self.scan, i, j, j.saturating_sub(i + 1), &self.sld) {
            return true;
        }
        let lambda = self.lambda;
        if lambda <= 0.0 {
            return false;
        }
        let scan = self.scan;
        let n = scan.len();
        if i >= n || j >= n {
            return false;
        }
        let (x, y) = (scan.x(), scan.y());
        let (angles, ranges) = (scan.angles(), scan.ranges());
        let dphi = (angles[j] - angles[i]).abs();
        if dphi >= lambda {
            return false;
        }
        let r_min = ranges[i].min(ranges[j]);
        let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
        let d2 = dx * dx + dy * dy;
        // Cheap lower bound of the bound first (sin(λ − Δφ) ≤ sin λ,
        // sin Δφ ≥ Δφ (1 − Δφ²/6)): most pairs pass it.
        let low = r_min * dphi * (1.0 - dphi * dphi / 6.0) * self.inv_sin_lambda + self.three_sigma;
        if d2 <= low * low {
            return false;
        }
        let bound = self.borges.d_max(r_min, dphi);
        d2 > bound * bound
    }
}

/// [`CutRule::breaks`] between each pair of consecutive valid readings of a scan,
/// computed once per scan: the members of a line are mostly runs of consecutive
/// valid readings, so cutting them needs only a look-up per pair.
#[derive(Debug, Default)]
pub(crate) struct AdjacentBreaks {
    // brk[p]: readings valid[p] and valid[p + 1] are apart.
    brk: Vec<bool>,
    // pos[i]: the position of reading i in `valid` (u32::MAX for invalid readings).
    pos: Vec<u32>,
}

impl AdjacentBreaks {
    /// The breaks between consecutive entries of `valid` (reading indices, increasing).
    pub(crate) fn compute(&mut self, rule: &CutRule<'_>, valid: &[usize]) {
        self.brk.clear();
        self.brk
            .extend(valid.windows(2).map(|w| rule.breaks(w[0], w[1])));
        self.pos.clear();
        self.pos.resize(rule.scan.len(), u32::MAX);
        for (p, &i) in valid.iter().enumerate() {
            self.pos[i] = p as u32;
        }
    }

    /// [`cut_segments`] of `members` (valid readings of the scan, increasing): the
    /// same segments, consecutive valid readings looked up.
    pub(crate) fn cut_members(
        &self,
        rule: &CutRule<'_>,
        members: &[usize],
        segs: &mut Vec<Range<usize>>,
    ) {
        cut_by(members.len(), segs, |k| {
            let (i, j) = (members[k - 1], members[k]);
            let a = self.pos[i];
            if self.pos[j] == a.wrapping_add(1) {
                self.brk[a as usize]
            } else {
                rule.breaks(i, j)
            }
        });
    }

    /// [`cut_segments`] of the members `valid[p]` for p in `positions` (increasing
    /// positions in `valid`, the slice [`AdjacentBreaks::compute`] was given): the
    /// same segments, adjacent positions looked up.
    pub(crate) fn cut(
        &self,
        rule: &CutRule<'_>,
        valid: &[usize],
        positions: &[u32],
        segs: &mut Vec<Range<usize>>,
    ) {
        cut_by(positions.len(), segs, |k| {
            let (a, b) = (positions[k - 1] as usize, positions[k] as usize);
            if b == a + 1 {
                self.brk[a]
            } else {
                rule.breaks(valid[a], valid[b])
            }
        });
    }
}

/// Beyond the thesis: cuts the segments `segs` of `members` (scan order) of `line`
/// between consecutive members that skip a valid reading lying beyond the line — on
/// the far side from the sensor by more than `margin` (m): that beam passed through
/// where the line would be, so there is an opening there (a doorway seen at grazing
/// incidence, whose few beams SLD's k_d lets through). Readings in front of the line
/// (occlusions) never cut. Lines passing within `margin` of the sensor and
/// `margin = ∞` are left alone.
pub(crate) fn cut_see_through(
    scan: &Scan,
    members: &[usize],
    line: &NormalLine,
    margin: f64,
    segs: &mut Vec<Range<usize>>,
    tmp: &mut Vec<Range<usize>>,
) {
    if !margin.is_finite() || line.r().abs() <= margin {
        return;
    }
    let sign = line.r().signum();
    let (x, y, valid) = (scan.x(), scan.y(), scan.validity());
    tmp.clear();
    tmp.append(segs);
    for seg in tmp.drain(..) {
        let mut start = seg.start;
        // A piece crossing the seam of a 360° scan has its outside between two of its
        // members: that gap is not an opening.
        let (outside, _, _) = piece_ends(scan, &members[seg.clone()]);
        for k in seg.start + 1..seg.end {
            let (i, j) = (members[k - 1], members[k]);
            if k - seg.start != outside
                && j > i + 1
                && (i + 1..j).any(|b| valid[b] && sign * line.signed(x[b], y[b]) > margin)
            {
                segs.push(start..k);
                start = k;
            }
        }
        segs.push(start..seg.end);
    }
}

/// The ends of a piece of a line — positions (ka, kb) in `piece`, scan indices in
/// scan order, at least one — and the beams it spans. On a 360° scan a piece that
/// holds both the first and the last readings crosses the seam (SLD, SPEC §2.3, keeps
/// the two sides together when they are within t_b): its ends are then the members on
/// either side of the widest gap between consecutive members, seam included — a
/// straight wall subtends less than 180°, so that gap is its outside.
#[inline]
pub(crate) fn piece_ends(scan: &Scan, piece: &[usize]) -> (usize, usize, usize) {
    let m = piece.len();
    let (first, last) = (piece[0], piece[m - 1]);
    if !scan.wraps_around() || m < 2 {
        return (0, m - 1, last - first + 1);
    }
    let mut widest = scan.len() - 1 - last + first;
    let (mut ka, mut kb) = (0, m - 1);
    for k in 1..m {
        let gap = piece[k] - piece[k - 1] - 1;
        if gap > widest {
            (widest, ka, kb) = (gap, k, k - 1);
        }
    }
    (ka, kb, scan.len() - widest)
}

/// The step test (beyond the thesis): marks in `flags` (one per point of `pts`, 1 =
/// off the line) every run of `window` consecutive points of one segment `segs[k]`
/// whose mean residual to `line` exceeds `z_sigma / √window` in magnitude — a
/// surface a few cm in front of or behind the line (a recessed door) that the
/// gathering band lets in. Returns how many points are marked.
pub(crate) fn flag_steps(
    scan: &Scan,
    pts: &[usize],
    segs: &[Range<usize>],
    line: &NormalLine,
    window: usize,
    z_sigma: f64,
    flags: &mut Vec<usize>,
) -> usize {
    flags.clear();
    flags.resize(pts.len(), 0);
    if window < 2 || !z_sigma.is_finite() {
        return 0;
    }
    let (x, y) = (scan.x(), scan.y());
    let limit = z_sigma * (window as f64).sqrt();
    let e = |k: usize| line.signed(x[pts[k]], y[pts[k]]);
    let mut off = 0;
    for seg in segs.iter().filter(|seg| seg.len() >= window) {
        let mut sum: f64 = (seg.start..seg.start + window).map(e).sum();
        for k in seg.start..=seg.end - window {
            if k > seg.start {
                sum += e(k + window - 1) - e(k - 1);
            }
            // |Σ e| > z σ √w  ⇔  |mean e| > z σ / √w.
            if sum.abs() > limit {
                for f in &mut flags[k..k + window] {
                    off += (*f == 0) as usize;
                    *f = 1;
                }
            }
        }
    }
    off
}

/// Whether the points of one segment run along `line`: the angle between their own
/// TLS line and `line` is at most `sigmas` standard deviations of that fit's angle
/// (σ_α from first-order propagation with noise `sigma`), and never less than 2°.
/// A cluster of another surface that crosses the band at an angle fails; a piece of
/// the same wall passes. `sigmas = ∞` disables the test.
pub(crate) fn aligned(
    x: &[f64],
    y: &[f64],
    pts: &[usize],
    line: &glm_fit::Line,
    sigma: f64,
    sigmas: f64,
) -> bool {
    if !sigmas.is_finite() || pts.len() < 3 {
        return true;
    }
    let Ok(points) = glm_fit::SoaPoints::new(x, y).and_then(|p| p.with_subset(pts)) else {
        return true;
    };
    let m = glm_fit::Moments::of(&points);
    let Ok(own) = m.line() else {
        return true;
    };
    let std = m.covariance_unit(&own)[(0, 0)].sqrt() * sigma;
    // Directions are compared modulo π.
    let d = glm_fit::wrap_angle(2.0 * (own.alpha() - line.alpha())).abs() / 2.0;
    d <= (sigmas * std).max(2f64.to_radians())
}

/// The Tukey weight of a residual already divided by kσ: `(1 − u²)²` for |u| < 1.
#[inline]
pub(crate) fn tukey_unit(u: f64) -> f64 {
    // Without a branch: for u² ≥ 1 (or NaN) the clamp gives 0, else 1 − u².
    let v = (1.0 - u * u).max(0.0);
    v * v
}

/// Points per block of [`tukey_row`] and [`Blocks`].
pub(crate) const BLOCK: usize = 8;

/// A disc around each block of [`BLOCK`] consecutive points of a point set (the
/// remainder has none), computed once per scan: a line farther from a block's
/// centre than its radius plus the reach of a test cannot be within that reach of
/// any of its points, so the block is skipped without looking at them.
#[derive(Debug, Default)]
pub(crate) struct Blocks {
    // Centre x, y and radius of each block, the radius widened by far more than the
    // rounding of any distance computed to its points.
    discs: Vec<[f64; 3]>,
}

impl Blocks {
    /// The discs of the blocks of `px`, `py`.
    pub(crate) fn compute(&mut self, px: &[f64], py: &[f64]) {
        self.discs.clear();
        for (bx, by) in px.chunks_exact(BLOCK).zip(py.chunks_exact(BLOCK)) {
            let cx = bx.iter().sum::<f64>() / BLOCK as f64;
            let cy = by.iter().sum::<f64>() / BLOCK as f64;
            let mut r2: f64 = 0.0;
            for (&x, &y) in bx.iter().zip(by) {
                r2 = r2.max((x - cx) * (x - cx) + (y - cy) * (y - cy));
            }
            let slack = 1e-9 * (1.0 + cx.abs() + cy.abs());
            // The radius as `far` compares it: widened by 10⁻⁹ (and the slack).
            let radius = r2.sqrt() * (1.0 + 1e-9) + slack;
            self.discs.push([cx, cy, radius * (1.0 + 1e-9)]);
        }
    }

    /// Whether every point of block `b` is certainly farther than `reach` from
    /// `line` (false when `b` has no disc): the distances computed to them exceed
    /// `reach` too, by a margin of 10⁻⁹ relative to the coordinates, far beyond
    /// their rounding.
    #[inline(always)]
    pub(crate) fn far(&self, b: usize, line: &NormalLine, reach: f64) -> bool {
        self.far_by(b, line, self.line_margin(line, reach))
    }

    /// The part of [`Blocks::far`]'s margin that depends on the line and the reach
    /// only (computed once per line): `reach · (1 + 10⁻⁹) + 10⁻⁹ · (1 + |r|)`.
    #[inline(always)]
    pub(crate) fn line_margin(&self, line: &NormalLine, reach: f64) -> f64 {
        reach * (1.0 + 1e-9) + 1e-9 * (1.0 + line.r().abs())
    }

    /// [`Blocks::far`] with the line's part of the margin: the block's disc, its
    /// radius widened by 10⁻⁹ when computed, beyond `margin` of the line.
    #[inline(always)]
    pub(crate) fn far_by(&self, b: usize, line: &NormalLine, margin: f64) -> bool {
        match self.discs.get(b) {
            Some(&[cx, cy, radius]) => line.signed(cx, cy).abs() > margin + radius,
            None => false,
        }
    }
}

/// Appends to `idx`, `w` the positions in `px`, `py` and the Tukey weights
/// `tukey_unit(line.signed(x, y) · inv_reach)` of the points of positive weight, in
/// order. Blocks of points are screened first: `blocks` (those of `px`, `py`, or
/// empty) skips the blocks far from the line, the others are tested without
/// branches before their points are: most points of a scan are far from any one line.
pub(crate) fn tukey_row(
    px: &[f64],
    py: &[f64],
    blocks: &Blocks,
    line: &NormalLine,
    inv_reach: f64,
    idx: &mut Vec<u32>,
    w: &mut Vec<f64>,
) {
    let n = px.len().min(py.len());
    let (px, py) = (&px[..n], &py[..n]);
    let reach = 1.0 / inv_reach;
    let margin = blocks.line_margin(line, reach);
    // The positive weights of up to one block, compacted without branches, then
    // appended at once.
    let mut push_block = |first: usize, u: &[f64]| {
        let (mut bi, mut bw) = ([0u32; BLOCK], [0.0; BLOCK]);
        let mut k = 0;
        for (q, &v) in u.iter().enumerate() {
            let weight = tukey_unit(v);
            bi[k % BLOCK] = (first + q) as u32;
            bw[k % BLOCK] = weight;
            k += (weight > 0.0) as usize;
        }
        idx.extend_from_slice(&bi[..k]);
        w.extend_from_slice(&bw[..k]);
    };
    let chunks = px.chunks_exact(BLOCK).zip(py.chunks_exact(BLOCK));
    for (b, (bx, by)) in chunks.enumerate() {
        if blocks.far_by(b, line, margin) {
            continue;
        }
        let mut u = [0.0; BLOCK];
        for q in 0..BLOCK {
            u[q] = line.signed(bx[q], by[q]) * inv_reach;
        }
        if u.iter().fold(false, |near, &v| near | (v * v < 1.0)) {
            push_block(b * BLOCK, &u);
        }
    }
    let tail = n - n % BLOCK;
    let mut u = [0.0; BLOCK];
    for i in tail..n {
        u[i - tail] = line.signed(px[i], py[i]) * inv_reach;
    }
    push_block(tail, &u[..n - tail]);
}

/// Whether a line's standard deviations are within the reporting limits.
pub(crate) fn precise(cov: &glm_fit::Matrix2, max_alpha_std: f64, max_r_std: f64) -> bool {
    cov[(0, 0)].sqrt() <= max_alpha_std && cov[(1, 1)].sqrt() <= max_r_std
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ScanGeometry;

    /// A 1°-step scan of a room with jumps, no-returns and a near object.
    fn rough_scan() -> Scan {
        let ranges: Vec<f64> = (0..181)
            .map(|i| match i {
                _ if i % 23 == 7 => 100.0,
                40..=52 => 0.8 + 0.001 * i as f64,
                _ => 3.0 + 0.5 * ((i / 30) as f64) + 0.004 * ((i * 13) % 7) as f64,
            })
            .collect();
        let g = ScanGeometry {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_increment: 1f64.to_radians(),
            range_min: 0.0,
            range_max: 30.0,
        };
        Scan::new(g, ranges).unwrap()
    }

    #[test]
    fn break_table_cuts_as_the_pair_rule() {
        let scan = rough_scan();
        let valid = scan.valid_indices().to_vec();
        let sld = SldOptions::default();
        for lambda in [10f64.to_radians(), 0.0] {
            let rule = CutRule::new(&scan, &sld, lambda, 0.01);
            let mut table = AdjacentBreaks::default();
            table.compute(&rule, &valid);
            let (mut want, mut by_pos, mut by_members) = (Vec::new(), Vec::new(), Vec::new());
            let mut cuts = 0;
            // Subsets of the valid readings: runs, gaps of one to a few readings.
            for step in 1..6 {
                let positions: Vec<u32> = (0..valid.len() as u32)
                    .filter(|p| p % (step + 4) < 4 || step == 1)
                    .collect();
                let members: Vec<usize> = positions.iter().map(|&p| valid[p as usize]).collect();
                cut_segments(&scan, &members, &sld, lambda, 0.01, &mut want);
                table.cut(&rule, &valid, &positions, &mut by_pos);
                table.cut_members(&rule, &members, &mut by_members);
                cuts += want.len() - 1;
                assert_eq!(by_pos, want);
                assert_eq!(by_members, want);
            }
            assert!(cuts > 0, "the subsets are cut somewhere");
        }
    }

    #[test]
    fn screened_tukey_row_equals_the_unscreened_row() {
        let scan = rough_scan();
        let valid = scan.valid_indices();
        let px: Vec<f64> = valid.iter().map(|&i| scan.x()[i]).collect();
        let py: Vec<f64> = valid.iter().map(|&i| scan.y()[i]).collect();
        let mut blocks = Blocks::default();
        blocks.compute(&px, &py);
        let inv_reach = 1.0 / (4.685 * 0.02);
        let (mut a, mut b) = ((Vec::new(), Vec::new()), (Vec::new(), Vec::new()));
        let mut skipped = 0;
        for k in 0..px.len() - 3 {
            let Some(line) = NormalLine::through(px[k], py[k], px[k + 3], py[k + 3]) else {
                continue;
            };
            a.0.clear();
            a.1.clear();
            b.0.clear();
            b.1.clear();
            tukey_row(&px, &py, &blocks, &line, inv_reach, &mut a.0, &mut a.1);
            tukey_row(
                &px,
                &py,
                &Blocks::default(),
                &line,
                inv_reach,
                &mut b.0,
                &mut b.1,
            );
            assert_eq!(a, b);
            skipped += (0..px.len() / BLOCK)
                .filter(|&q| blocks.far(q, &line, 1.0 / inv_reach))
                .count();
        }
        assert!(skipped > 0, "some blocks are screened out");
    }

    #[test]
    fn tukey_row_equals_the_point_by_point_row() {
        // 8-point blocks and a remainder; points on, near and far from the line.
        let px: Vec<f64> = (0..37).map(|i| 0.1 * i as f64).collect();
        let py: Vec<f64> = (0..37)
            .map(|i| 1.0 + 0.013 * ((i * 7) % 11) as f64)
            .collect();
        let line = NormalLine::of(&glm_fit::Line::new(1.5, 1.02));
        let inv_reach = 1.0 / (4.685 * 0.01);
        let (mut idx, mut w) = (Vec::new(), Vec::new());
        tukey_row(
            &px,
            &py,
            &Blocks::default(),
            &line,
            inv_reach,
            &mut idx,
            &mut w,
        );
        let mut want = (Vec::new(), Vec::new());
        for i in 0..px.len() {
            let weight = tukey_unit(line.signed(px[i], py[i]) * inv_reach);
            if weight > 0.0 {
                want.0.push(i as u32);
                want.1.push(weight);
            }
        }
        assert!(!want.0.is_empty() && want.0.len() < px.len());
        assert_eq!((idx, w), want);
    }
}
