//! SBD, the simple breakpoint detector (SPEC §2.2, thesis eq. 3.9–3.11): a breakpoint
//! between consecutive valid points farther apart than a fixed `t_b`.
use super::{BreakpointDetector, scan_pairs};
use crate::Scan;
use serde::{Deserialize, Serialize};

/// How [`Sbd`] measures the distance of two readings.
///
/// ```
/// assert_eq!(glm_extract::SbdDistance::default(), glm_extract::SbdDistance::Cartesian);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum SbdDistance {
    /// Euclidean distance of the Cartesian points (eq. 3.10).
    #[default]
    Cartesian,
    /// `sqrt(r_j² + r_i² − 2 r_i r_j cos Δφ)` from the polar readings (eq. 3.11).
    Polar,
}

/// The simple breakpoint detector.
///
/// ```
/// use glm_extract::{BreakpointDetector, Sbd, SbdDistance, Scan, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.01, range_min: 0.0, range_max: 10.0 };
/// let scan = Scan::new(g, vec![2.0, 2.0, 2.5, 2.5]).unwrap();
/// let mut out = Vec::new();
/// Sbd { t_b: 0.3, distance: SbdDistance::Polar }.breakpoints(&scan, &mut out);
/// assert_eq!(out, vec![2]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sbd {
    /// t_b: largest distance between consecutive points of one group, metres.
    /// Default 0.25 m (as SLD's t_b, SPEC §2.3).
    pub t_b: f64,
    /// Cartesian or polar distance. Default Cartesian.
    pub distance: SbdDistance,
}

impl Default for Sbd {
    fn default() -> Self {
        Sbd {
            t_b: 0.25,
            distance: SbdDistance::Cartesian,
        }
    }
}

impl BreakpointDetector for Sbd {
    fn breakpoints(&self, scan: &Scan, out: &mut Vec<usize>) {
        let (x, y, r, phi) = (scan.x(), scan.y(), scan.ranges(), scan.angles());
        scan_pairs(scan, out, |i, j| {
            let d = match self.distance {
                SbdDistance::Cartesian => crate::post::dist(x[j] - x[i], y[j] - y[i]),
                SbdDistance::Polar => {
                    let d2 =
                        r[j] * r[j] + r[i] * r[i] - 2.0 * r[i] * r[j] * (phi[j] - phi[i]).cos();
                    d2.max(0.0).sqrt()
                }
            };
            d > self.t_b
        });
    }
}
