//! Why a segment does not repeat ([`crate::real::repeatability`]): every counted
//! segment of the later scan that no segment of the earlier scan repeats gets one
//! [`Cause`], tested in this order (docs/algorithms.md, "Causes of unrepeated
//! segments"):
//!
//! 1. [`Cause::PoseError`]: it repeats once the earlier scan is moved by the rigid
//!    correction that best aligns the earlier scan's readings with the later scan's
//!    segments ([`pose_correction`]): the reference poses, not the extractor, put the
//!    two apart. Every later test uses the corrected earlier scan.
//! 2. [`Cause::NotVisible`]: fewer than 3 of 10 stations along the segment have an
//!    earlier reading within `near` of its line (and within a tenth of its length, at
//!    least 10 cm, along it): the earlier scan did not see that surface there.
//! 3. [`Cause::NotExtracted`] / [`Cause::Scattered`]: it saw it, but fewer than 3 of
//!    those readings (within the segment's extent) support any one earlier line; most
//!    of them support none / most of them support some other line.
//! 4. The earlier line supporting most of those readings, the candidate, fails the
//!    rule: [`Cause::ShortThere`] when it is shorter than `min_length`;
//!    [`Cause::Merged`] when fewer than half of its points lie within `near` of the
//!    later segment's line (it spans another surface too); else [`Cause::Alpha`] (|Δα| beyond
//!    the rule), [`Cause::Offset`] (midpoint beyond it) or [`Cause::Overlap`].
use crate::real::{RepeatOptions, repeats, world_segments};
use glm_extract::{LineMap, Scan};
use glm_fit::{Line, Point2, Pose2, Segment, wrap_angle};
use serde::Serialize;

/// Why a later segment has no repeating earlier one (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Cause {
    /// Repeats under the corrected relative pose.
    PoseError,
    /// The earlier scan has no readings along most of it.
    NotVisible,
    /// Readings there, most of them on no earlier line.
    NotExtracted,
    /// Readings there, most of them on earlier lines, none with 3 of them.
    Scattered,
    /// The earlier line there is shorter than the counting length.
    ShortThere,
    /// The earlier line there spans another surface as well.
    Merged,
    /// The earlier line's angle differs by more than the rule allows.
    Alpha,
    /// The earlier line's midpoint is farther than the rule allows.
    Offset,
    /// The projections do not overlap.
    Overlap,
}

impl Cause {
    /// Every cause, in the order of the tests.
    pub const ALL: [Cause; 9] = [
        Cause::PoseError,
        Cause::NotVisible,
        Cause::NotExtracted,
        Cause::Scattered,
        Cause::ShortThere,
        Cause::Merged,
        Cause::Alpha,
        Cause::Offset,
        Cause::Overlap,
    ];

    /// A short label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Cause::PoseError => "reference-pose error",
            Cause::NotVisible => "not visible in scan i",
            Cause::NotExtracted => "visible, not extracted",
            Cause::Scattered => "visible, on other lines",
            Cause::ShortThere => "extracted < 0.3 m there",
            Cause::Merged => "extracted, merged with another surface",
            Cause::Alpha => "α beyond 2°",
            Cause::Offset => "offset beyond 5 cm",
            Cause::Overlap => "no overlap",
        }
    }
}

/// Lengths (m) that bound the bins of [`CauseCounts::by_length`]: 0.3–0.6, 0.6–1,
/// 1–3, ≥ 3 m.
pub const LENGTH_BINS: [f64; 3] = [0.6, 1.0, 3.0];

fn bin(len: f64) -> usize {
    LENGTH_BINS.iter().take_while(|&&b| len >= b).count()
}

/// The causes summed over scan pairs.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CauseCounts {
    /// Later segments counted (≥ `min_length`).
    pub counted: usize,
    /// Of them, repeated under the reference poses.
    pub repeated: usize,
    /// Of them, repeated under the corrected poses.
    pub repeated_corrected: usize,
    /// Counted segments per length bin.
    pub counted_by_length: [usize; 4],
    /// Unrepeated segments per cause ([`Cause::ALL`] order) and length bin.
    pub by_length: [[usize; 4]; 9],
    /// Σ |rotation| (rad) of the pose corrections and Σ of how far they move the
    /// earlier scan's sensor (m).
    pub correction_sum: (f64, f64),
    /// Pairs.
    pub pairs: usize,
    /// Pairs whose correction exceeds 1° or 5 cm.
    pub large_corrections: usize,
    /// [`Cause::NotExtracted`] segments by the number of free earlier readings
    /// within their extent: < 5, 5–9, ≥ 10.
    pub not_extracted_free: [usize; 3],
}

impl CauseCounts {
    /// Unrepeated segments of `cause` (all lengths).
    pub fn of(&self, cause: Cause) -> usize {
        let k = Cause::ALL.iter().position(|&c| c == cause).unwrap_or(0);
        self.by_length[k].iter().sum()
    }

    /// Adds another count.
    pub fn add(&mut self, o: &CauseCounts) {
        self.counted += o.counted;
        self.repeated += o.repeated;
        self.repeated_corrected += o.repeated_corrected;
        for b in 0..4 {
            self.counted_by_length[b] += o.counted_by_length[b];
            for k in 0..9 {
                self.by_length[k][b] += o.by_length[k][b];
            }
        }
        self.correction_sum.0 += o.correction_sum.0;
        self.correction_sum.1 += o.correction_sum.1;
        self.pairs += o.pairs;
        self.large_corrections += o.large_corrections;
        for b in 0..3 {
            self.not_extracted_free[b] += o.not_extracted_free[b];
        }
    }
}

/// The valid readings of `scan` in the world frame.
fn world_points(scan: &Scan, world_from_scan: &Pose2) -> Vec<Point2> {
    scan.valid_indices()
        .iter()
        .map(|&i| world_from_scan * &scan.point(i))
        .collect()
}

fn seg_distance(s: &Segment, p: &Point2) -> f64 {
    let d = s.end() - s.start();
    let l2 = d.norm_squared();
    let t = if l2 > 0.0 {
        ((p - s.start()).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (s.start() + d * t - p).norm()
}

/// The rigid correction `c` (world frame) that moves the points `pts` onto the
/// segments `segs`: Gauss–Newton on point-to-line distances, each point associated
/// with its nearest segment within 10 cm, then 5 cm; a weak prior keeps directions
/// the segments do not constrain (a corridor's axis) at zero. Identity when fewer
/// than 10 points associate.
///
/// ```
/// use glm_fit::{Point2, Pose2, Segment};
/// let s = |a: (f64, f64), b: (f64, f64)| Segment::from_endpoints(Point2::new(a.0, a.1), Point2::new(b.0, b.1)).unwrap();
/// let segs = [s((0.0, 0.0), (4.0, 0.0)), s((0.0, 0.0), (0.0, 4.0))];
/// // The same corner seen 3 cm and 2 cm off.
/// let pts: Vec<_> = (1..40).flat_map(|k| {
///     let t = 0.1 * k as f64;
///     [Point2::new(t + 0.03, 0.02), Point2::new(0.03, t + 0.02)]
/// }).collect();
/// let c = glm_eval::real_causes::pose_correction(&pts, &segs);
/// assert!((c.x() + 0.03).abs() < 1e-3 && (c.y() + 0.02).abs() < 1e-3 && c.theta().abs() < 1e-4);
/// ```
pub fn pose_correction(pts: &[Point2], segs: &[Segment]) -> Pose2 {
    let mut c = Pose2::identity();
    if pts.is_empty() || segs.is_empty() {
        return c;
    }
    for gate in [0.10, 0.10, 0.10, 0.05, 0.05, 0.05] {
        let moved: Vec<Point2> = pts.iter().map(|p| &c * p).collect();
        let mut pairs = Vec::new();
        for p in &moved {
            let best = segs
                .iter()
                .map(|s| (seg_distance(s, p), s))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((d, s)) = best
                && d <= gate
            {
                let l = Line::through_points(s.start(), s.end()).unwrap_or(*s.line());
                pairs.push((*p, l));
            }
        }
        if pairs.len() < 10 {
            return Pose2::identity();
        }
        let n = pairs.len() as f64;
        let cen = pairs
            .iter()
            .fold(Point2::origin().coords, |a, (p, _)| a + p.coords)
            / n;
        // Unknowns (dθ about the centroid, tx, ty); normal equations with a unit prior.
        let mut h = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut g = [0.0; 3];
        for (p, l) in &pairs {
            let nrm = l.normal();
            let q = p.coords - cen;
            let j = [nrm.x * -q.y + nrm.y * q.x, nrm.x, nrm.y];
            let e = l.signed_distance(p);
            for a in 0..3 {
                for b in 0..3 {
                    h[a][b] += j[a] * j[b];
                }
                g[a] -= j[a] * e;
            }
        }
        let Some(dx) = solve3(&h, &g) else {
            return c;
        };
        let (s, co) = dx[0].sin_cos();
        let step = Pose2::new(
            dx[1] + cen.x - (co * cen.x - s * cen.y),
            dx[2] + cen.y - (s * cen.x + co * cen.y),
            dx[0],
        );
        c = step * c;
    }
    c
}

/// Solves `h · x = g` (Cramer's rule), `None` when `h` is singular.
fn solve3(h: &[[f64; 3]; 3], g: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(h);
    if d.abs() < 1e-12 {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = *h;
        for r in 0..3 {
            m[r][k] = g[r];
        }
        *xk = det(&m) / d;
    }
    Some(x)
}

/// The causes of one scan pair: `earlier` and `later` scans with their maps and
/// world poses (see the module docs); `near` is the band (m) around a later segment
/// in which earlier readings count as seeing its surface.
#[allow(clippy::too_many_arguments)]
pub fn classify_pair(
    earlier: (&Scan, &LineMap, &Pose2),
    later: (&Scan, &LineMap, &Pose2),
    o: &RepeatOptions,
    near: f64,
) -> CauseCounts {
    let (es, em, ep) = earlier;
    let (_, lm, lp) = later;
    let mut out = CauseCounts {
        pairs: 1,
        ..Default::default()
    };
    let ew = world_segments(em, ep);
    let lw = world_segments(lm, lp);
    let pts_ref = world_points(es, ep);
    let corr = pose_correction(&pts_ref, &lw);
    // The correction's size: its angle, and how far it moves the earlier sensor.
    let origin = Point2::new(ep.x(), ep.y());
    let shift = (corr * origin - origin).norm();
    out.correction_sum = (corr.theta().abs(), shift);
    out.large_corrections = (corr.theta().abs() > 1f64.to_radians() || shift > 0.05) as usize;
    let ec: Vec<Segment> = ew.iter().map(|s| s.transformed(&corr)).collect();
    let pts: Vec<Point2> = pts_ref.iter().map(|p| &corr * p).collect();
    // Which earlier line supports each valid reading (index into `pts`).
    let mut owner = vec![usize::MAX; es.len()];
    for k in 0..em.len() {
        for &i in em.support(k) {
            owner[i] = k;
        }
    }
    let valid = es.valid_indices();
    for s in lw.iter().filter(|s| s.length() >= o.min_length) {
        let b = bin(s.length());
        out.counted += 1;
        out.counted_by_length[b] += 1;
        if ew.iter().any(|e| repeats(e, s, o)) {
            out.repeated += 1;
            out.repeated_corrected += ec.iter().any(|e| repeats(e, s, o)) as usize;
            continue;
        }
        let cause = if ec.iter().any(|e| repeats(e, s, o)) {
            out.repeated_corrected += 1;
            Cause::PoseError
        } else {
            let (cause, free) = cause_of(s, &ec, &pts, valid, &owner, em, o, near);
            if cause == Cause::NotExtracted {
                out.not_extracted_free[(free >= 5) as usize + (free >= 10) as usize] += 1;
            }
            cause
        };
        let k = Cause::ALL.iter().position(|&c| c == cause).unwrap_or(0);
        out.by_length[k][b] += 1;
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn cause_of(
    s: &Segment,
    ec: &[Segment],
    pts: &[Point2],
    valid: &[usize],
    owner: &[usize],
    em: &LineMap,
    o: &RepeatOptions,
    near: f64,
) -> (Cause, usize) {
    let l = Line::through_points(s.start(), s.end()).unwrap_or(*s.line());
    let (t0, t1) = {
        let (a, b) = (l.coordinate(&s.start()), l.coordinate(&s.end()));
        (a.min(b), a.max(b))
    };
    let len = t1 - t0;
    let reach = (0.1 * len).max(0.10);
    // Readings along the segment: within `near` of its line, within its extent.
    let along: Vec<(usize, f64)> = pts
        .iter()
        .enumerate()
        .filter(|(_, p)| l.distance(p) <= near)
        .map(|(k, p)| (k, l.coordinate(p)))
        .filter(|&(_, t)| t >= t0 - reach && t <= t1 + reach)
        .collect();
    let covered = (0..10)
        .filter(|j| {
            let t = t0 + len * (*j as f64 + 0.5) / 10.0;
            along.iter().any(|&(_, u)| (u - t).abs() <= reach)
        })
        .count();
    if covered < 3 {
        return (Cause::NotVisible, 0);
    }
    let mut votes: Vec<(usize, usize)> = Vec::new();
    let mut free = 0;
    for &(k, t) in &along {
        if t < t0 || t > t1 {
            continue;
        }
        let line = owner[valid[k]];
        if line == usize::MAX {
            free += 1;
            continue;
        }
        match votes.iter_mut().find(|v| v.0 == line) {
            Some(v) => v.1 += 1,
            None => votes.push((line, 1)),
        }
    }
    let on_lines: usize = votes.iter().map(|v| v.1).sum();
    let best = votes.iter().max_by_key(|v| (v.1, usize::MAX - v.0));
    let cand = match best {
        Some(&(c, n)) if n >= 3 => c,
        _ if on_lines > free => return (Cause::Scattered, free),
        _ => return (Cause::NotExtracted, free),
    };
    let e = &ec[cand];
    if e.length() < o.min_length {
        return (Cause::ShortThere, free);
    }
    // Its points off the later segment's line (anywhere along it): a corner or
    // another surface joined to this one.
    let on_line = em
        .support(cand)
        .iter()
        .filter(|&&i| {
            valid
                .binary_search(&i)
                .is_ok_and(|k| l.distance(&pts[k]) <= near)
        })
        .count();
    if 2 * on_line < em.lines()[cand].n_points() {
        return (Cause::Merged, free);
    }
    let le = Line::through_points(e.start(), e.end()).unwrap_or(*e.line());
    let dalpha = wrap_angle(2.0 * (le.alpha() - l.alpha())).abs() / 2.0;
    let cause = if dalpha > o.max_dalpha {
        Cause::Alpha
    } else if l.distance(&e.midpoint()) > o.max_distance {
        Cause::Offset
    } else {
        Cause::Overlap
    };
    (cause, free)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan_of(pts: &[Point2]) -> Scan {
        Scan::from_points(pts).unwrap()
    }

    /// A wall at y = 1 seen by both scans; the later one also sees a wall at x = 3
    /// the earlier one did not see, and the earlier one has no line on the first.
    #[test]
    fn causes_of_hand_made_pairs() {
        let wall: Vec<Point2> = (0..30).map(|k| Point2::new(0.05 * k as f64, 1.0)).collect();
        let mut later_pts = wall.clone();
        later_pts.extend((0..20).map(|k| Point2::new(3.0, 1.5 + 0.05 * k as f64)));
        let (es, ls) = (scan_of(&wall), scan_of(&later_pts));
        let mut lm = LineMap::new();
        lm.push_fitted(&ls, 0..30, 0.02).unwrap();
        lm.push_fitted(&ls, 30..50, 0.02).unwrap();
        let id = Pose2::identity();
        let o = RepeatOptions::default();
        // Earlier map empty: the wall is visible but not extracted; the other unseen.
        let c = classify_pair((&es, &LineMap::new(), &id), (&ls, &lm, &id), &o, 0.03);
        assert_eq!((c.counted, c.repeated), (2, 0));
        assert_eq!(c.of(Cause::NotExtracted), 1);
        assert_eq!(c.of(Cause::NotVisible), 1);
        // Earlier map with the wall: repeated.
        let mut em = LineMap::new();
        em.push_fitted(&es, 0..30, 0.02).unwrap();
        let c = classify_pair((&es, &em, &id), (&ls, &lm, &id), &o, 0.03);
        assert_eq!((c.repeated, c.of(Cause::NotVisible)), (1, 1));
        // Only a 20 cm piece of it, tilted 5.7° by its noise: too short there.
        let tilted: Vec<Point2> = wall
            .iter()
            .enumerate()
            .map(|(k, p)| Point2::new(p.x, p.y + if k < 5 { 0.005 * k as f64 } else { 0.0 }))
            .collect();
        let es = scan_of(&tilted);
        let mut em = LineMap::new();
        em.push_fitted(&es, 0..5, 0.02).unwrap();
        let c = classify_pair((&es, &em, &id), (&ls, &lm, &id), &o, 0.03);
        assert_eq!((c.repeated, c.of(Cause::ShortThere)), (0, 1));
    }

    /// The earlier scan's pose is 8 cm off: the wall repeats only after correction.
    #[test]
    fn pose_error_is_recognised() {
        let mut pts: Vec<Point2> = (0..40).map(|k| Point2::new(0.05 * k as f64, 1.0)).collect();
        pts.extend((0..40).map(|k| Point2::new(2.0, 1.0 + 0.05 * k as f64)));
        let s = scan_of(&pts);
        let mut m = LineMap::new();
        m.push_fitted(&s, 0..40, 0.02).unwrap();
        m.push_fitted(&s, 40..80, 0.02).unwrap();
        let o = RepeatOptions::default();
        let off = Pose2::new(0.0, 0.08, 0.0);
        let c = classify_pair((&s, &m, &off), (&s, &m, &Pose2::identity()), &o, 0.03);
        assert_eq!((c.counted, c.repeated), (2, 1));
        assert_eq!((c.of(Cause::PoseError), c.repeated_corrected), (1, 2));
    }
}
