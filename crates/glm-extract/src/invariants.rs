//! What every reported map line must satisfy, and a checker for it.
//!
//! A map entry is one segment fitted on its own supporting points. Whatever the
//! extractor, [`check_map`] verifies that each entry has at least two supporting
//! points, a finite, positive semi-definite (α, r) covariance and a segment whose ends
//! are the projections of its first and last supporting points (across the seam of a
//! 360° scan: of the points on either side of the widest gap); and, with the gates the
//! extractor reports by ([`Extractor::gates`](crate::Extractor::gates)), that every
//! supporting point lies within the association band of its own line, and that the
//! points, length and step-test gates hold for the reported segment.
use crate::{LineMap, Scan};
use glm_fit::NormalLine;
use serde::{Deserialize, Serialize};

/// The gates an extractor applies to what it reports.
///
/// ```
/// let g = glm_extract::ReportGates::geometric();
/// assert_eq!(g.min_points, 2);
/// assert!(g.band.is_infinite());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReportGates {
    /// Every supporting point is within this distance of its own line, metres.
    pub band: f64,
    /// Fewest supporting points.
    pub min_points: usize,
    /// Shortest segment (between the projections of its end points), metres.
    pub min_length: f64,
    /// Step test window (points; a segment with fewer points uses all of them);
    /// fewer than 2 disables.
    pub step_window: usize,
    /// Step test limit z·σ, metres: the mean signed residual of every window of w
    /// consecutive supporting points is within `step_limit / √w`. ∞ disables.
    pub step_limit: f64,
}

impl ReportGates {
    /// Only the geometric invariants (two points, endpoints, covariance).
    pub fn geometric() -> ReportGates {
        ReportGates {
            band: f64::INFINITY,
            min_points: 2,
            min_length: 0.0,
            step_window: 0,
            step_limit: f64::INFINITY,
        }
    }
}

/// Which invariant a map entry breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ViolationKind {
    /// Fewer supporting points than the gate (or than 2).
    TooFewPoints,
    /// Covariance not finite or not positive semi-definite.
    Covariance,
    /// Segment ends are not the projections of the end supporting points.
    Endpoints,
    /// A supporting point beyond the association band of its line.
    OffBand,
    /// Segment shorter than the length gate.
    TooShort,
    /// A window of supporting points sits off the line as a group.
    Step,
}

/// One broken invariant: the entry, what, and a figure (the offending distance,
/// length or count).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// Index of the map line.
    pub line: usize,
    /// What is broken.
    pub kind: ViolationKind,
    /// The offending figure (metres or points).
    pub value: f64,
}

/// Tolerance of the geometric comparisons, metres.
const TOL: f64 = 1e-9;

/// Every invariant that `map` (extracted from `scan`) breaks under `gates`.
///
/// ```
/// use glm_extract::{LineMap, ReportGates, Scan, check_map};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
/// pts[5].x = 1.2; // 20 cm off the wall
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..10, 0.02).unwrap();
/// let gates = ReportGates { band: 0.06, ..ReportGates::geometric() };
/// let v = check_map(&scan, &map, &gates);
/// assert!(v.iter().any(|v| v.kind == glm_extract::ViolationKind::OffBand));
/// ```
pub fn check_map(scan: &Scan, map: &LineMap, gates: &ReportGates) -> Vec<Violation> {
    let mut out = Vec::new();
    let (x, y) = (scan.x(), scan.y());
    for (k, l) in map.lines().iter().enumerate() {
        let mut bad = |kind, value| {
            out.push(Violation {
                line: k,
                kind,
                value,
            })
        };
        let s = map.support(k);
        let n = s.len();
        if n < gates.min_points.max(2) {
            bad(ViolationKind::TooFewPoints, n as f64);
            continue;
        }
        let c = &l.covariance;
        let psd = c.iter().all(|v| v.is_finite())
            && c[(0, 0)] >= 0.0
            && c[(1, 1)] >= 0.0
            && (c[(0, 1)] - c[(1, 0)]).abs() <= 1e-12 * (c[(0, 0)] + c[(1, 1)]).max(1e-300)
            && c[(0, 0)] * c[(1, 1)] - c[(0, 1)] * c[(1, 0)]
                >= -1e-9 * (c[(0, 0)] * c[(1, 1)]).max(1e-300);
        if !psd {
            bad(ViolationKind::Covariance, f64::NAN);
        }
        let line = l.line;
        let h = NormalLine::of(&line);
        let ends = |a: usize, b: usize| {
            let (pa, pb) = (line.project(&scan.point(a)), line.project(&scan.point(b)));
            (l.segment.start() - pa)
                .norm()
                .max((l.segment.end() - pb).norm())
        };
        let mut off = ends(s[0], s[n - 1]);
        if scan.wraps_around() {
            let (ka, kb, _) = crate::wsac::piece_ends(scan, s);
            off = off.min(ends(s[ka], s[kb]));
        }
        if off > TOL {
            bad(ViolationKind::Endpoints, off);
        }
        let worst = s
            .iter()
            .map(|&i| h.distance(x[i], y[i]))
            .fold(0.0, f64::max);
        if worst > gates.band + TOL {
            bad(ViolationKind::OffBand, worst);
        }
        let length = l.segment.length();
        if length + TOL < gates.min_length {
            bad(ViolationKind::TooShort, length);
        }
        let w = gates.step_window.min(n);
        if w >= 2 && gates.step_limit.is_finite() {
            let limit = gates.step_limit * (w as f64).sqrt();
            let e = |k: usize| h.signed(x[s[k]], y[s[k]]);
            let mut sum: f64 = (0..w).map(e).sum();
            let mut worst: f64 = sum.abs();
            for k in w..n {
                sum += e(k) - e(k - w);
                worst = worst.max(sum.abs());
            }
            // Running sums drift by rounding: recheck a flagged window exactly.
            if worst > limit * (1.0 + 1e-9) {
                let exact = (0..=n - w)
                    .map(|k| (k..k + w).map(e).sum::<f64>().abs())
                    .fold(0.0, f64::max);
                if exact > limit * (1.0 + 1e-9) {
                    bad(ViolationKind::Step, exact / w as f64);
                }
            }
        }
    }
    out
}
