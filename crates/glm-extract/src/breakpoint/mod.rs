//! Breakpoint detectors (SPEC §2.2, thesis §3.4): where consecutive valid readings
//! stop belonging to the same surface.
//!
//! Every detector implements [`BreakpointDetector`]; it looks at consecutive
//! *valid* readings only (invalid readings in between are skipped, and the angle
//! difference Δφ is the one between the two valid beams).
use crate::Scan;

pub mod abd_borges;
pub mod abd_castro;
pub mod kf;
pub mod sbd;

/// Finds breakpoints between consecutive valid readings of a scan.
///
/// ```
/// use glm_extract::{BreakpointDetector, Sbd, Scan};
/// use glm_fit::Point2;
/// let pts = [Point2::new(1.0, 0.0), Point2::new(1.0, 0.05), Point2::new(3.0, 0.2)];
/// let mut out = Vec::new();
/// Sbd::default().breakpoints(&Scan::from_points(&pts).unwrap(), &mut out);
/// assert_eq!(out, vec![2]);
/// ```
pub trait BreakpointDetector {
    /// Replaces `out` with the scan indices `j` of the valid readings that start a
    /// new group: a breakpoint lies between `j` and the previous valid reading.
    /// Allocation-free once `out` has capacity.
    fn breakpoints(&self, scan: &Scan, out: &mut Vec<usize>);
}

/// Calls `is_break(i, j)` for consecutive valid readings `i < j` and collects `j`
/// where it returns true.
pub(crate) fn scan_pairs(
    scan: &Scan,
    out: &mut Vec<usize>,
    mut is_break: impl FnMut(usize, usize) -> bool,
) {
    out.clear();
    for w in scan.valid_indices().windows(2) {
        if is_break(w[0], w[1]) {
            out.push(w[1]);
        }
    }
}

/// Any of the breakpoint detectors, chosen at run time (e.g. in an options struct).
///
/// ```
/// use glm_extract::{AnyBreakpoints, BreakpointDetector, Scan};
/// use glm_fit::Point2;
/// let pts = [Point2::new(1.0, 0.0), Point2::new(1.0, 0.01), Point2::new(2.0, 0.02)];
/// let mut out = Vec::new();
/// AnyBreakpoints::default().breakpoints(&Scan::from_points(&pts).unwrap(), &mut out);
/// assert_eq!(out, vec![2]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum AnyBreakpoints {
    /// [`sbd::Sbd`].
    Sbd(sbd::Sbd),
    /// [`abd_castro::AbdCastro`].
    Castro(abd_castro::AbdCastro),
    /// [`abd_borges::AbdBorges`].
    Borges(abd_borges::AbdBorges),
    /// [`kf::KfBreakpoints`].
    Kalman(kf::KfBreakpoints),
}

impl Default for AnyBreakpoints {
    /// Borges & Aldon's ABD with its defaults.
    fn default() -> Self {
        AnyBreakpoints::Borges(abd_borges::AbdBorges::default())
    }
}

impl BreakpointDetector for AnyBreakpoints {
    fn breakpoints(&self, scan: &Scan, out: &mut Vec<usize>) {
        match self {
            AnyBreakpoints::Sbd(d) => d.breakpoints(scan, out),
            AnyBreakpoints::Castro(d) => d.breakpoints(scan, out),
            AnyBreakpoints::Borges(d) => d.breakpoints(scan, out),
            AnyBreakpoints::Kalman(d) => d.breakpoints(scan, out),
        }
    }
}
