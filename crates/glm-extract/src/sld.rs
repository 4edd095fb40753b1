//! SLD, the segment detector of one line (SPEC §2.3, thesis ch. 4 before §4.1).
//!
//! Given the members of a line in scan order, consecutive members `p_i`, `p_j`
//! (`j > i`) are in the same segment when at most `k_d` readings lie between them
//! (`s = j − i − 1 ≤ k_d`), or else when they are no farther apart than `t_b`.
use crate::Scan;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Options of [`split_segments`].
///
/// ```
/// let o = glm_extract::SldOptions::default();
/// assert_eq!(o.max_skipped, 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SldOptions {
    /// k_d: readings that may lie between two consecutive members without a
    /// breakpoint check (beams). Default 2 (SPEC §2.3).
    pub max_skipped: usize,
    /// t_b: largest distance between consecutive members separated by more than
    /// `max_skipped` readings (metres). Default 0.25 m.
    pub max_gap: f64,
}

impl Default for SldOptions {
    fn default() -> Self {
        SldOptions {
            max_skipped: 2,
            max_gap: 0.25,
        }
    }
}

/// Cuts `members` (reading indices of one line, increasing) into segments, appending
/// to `out` the ranges of `members` that form each segment, in order. `out` is not
/// cleared. Allocation-free once `out` has capacity.
///
/// ```
/// use glm_extract::{Scan, SldOptions, split_segments};
/// use glm_fit::Point2;
/// // Ten points on x = 1, then a 1 m jump along the line.
/// let mut pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, 0.01 * i as f64)).collect();
/// pts.extend((0..10).map(|i| Point2::new(1.0, 1.0 + 0.01 * i as f64)));
/// let scan = Scan::from_points(&pts).unwrap();
/// let members: Vec<usize> = (0..7).chain(13..20).collect();
/// let mut out = Vec::new();
/// split_segments(&scan, &members, &SldOptions::default(), &mut out);
/// assert_eq!(out, vec![0..7, 7..14]);
/// ```
pub fn split_segments(
    scan: &Scan,
    members: &[usize],
    options: &SldOptions,
    out: &mut Vec<Range<usize>>,
) {
    if members.is_empty() {
        return;
    }
    let mut start = 0;
    for k in 1..members.len() {
        let (i, j) = (members[k - 1], members[k]);
        if !joined(scan, i, j, j.saturating_sub(i + 1), options) {
            out.push(start..k);
            start = k;
        }
    }
    out.push(start..members.len());
}

/// SLD's rule (SPEC §2.3) between consecutive members i and j with `skipped` readings
/// between them: no breakpoint when `skipped ≤ k_d` or `d(p_i, p_j) ≤ t_b`. A NaN
/// distance (an invalid member) is a breakpoint. Also used across the seam of 360°
/// scans, where `skipped` counts around the end of the scan.
#[inline]
pub(crate) fn joined(
    scan: &Scan,
    i: usize,
    j: usize,
    skipped: usize,
    options: &SldOptions,
) -> bool {
    let (x, y) = (scan.x(), scan.y());
    skipped <= options.max_skipped || crate::post::dist(x[j] - x[i], y[j] - y[i]) <= options.max_gap
}
