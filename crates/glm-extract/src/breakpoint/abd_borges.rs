//! ABD after Borges & Aldon 2004 (SPEC §2.2, thesis eq. 3.14–3.15):
//! `D_max = r_i · sin Δφ / sin(λ − Δφ) + 3 σ_r`, the largest distance to the next
//! point on a surface seen at the grazing incidence λ, plus noise.
use super::{BreakpointDetector, scan_pairs};
use crate::Scan;
use serde::{Deserialize, Serialize};

/// Borges & Aldon's adaptive breakpoint detector.
///
/// ```
/// use glm_extract::{AbdBorges, BreakpointDetector, Scan, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.5f64.to_radians(), range_min: 0.0, range_max: 10.0 };
/// let scan = Scan::new(g, vec![2.0, 2.0, 2.5, 2.5]).unwrap();
/// let mut out = Vec::new();
/// AbdBorges::default().breakpoints(&scan, &mut out);
/// assert_eq!(out, vec![2]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AbdBorges {
    /// λ: the worst incidence angle (between beam and surface) the sensor still
    /// reads, radians. Default 10° (SPEC §2.2).
    pub lambda: f64,
    /// σ_r: range noise standard deviation, metres. Default 0.02 m.
    pub sigma_r: f64,
}

impl Default for AbdBorges {
    fn default() -> Self {
        AbdBorges {
            lambda: 10f64.to_radians(),
            sigma_r: 0.02,
        }
    }
}

impl AbdBorges {
    /// `D_max` for a point at range `r_i` and the next valid beam `d_phi` later.
    ///
    /// ```
    /// let d = glm_extract::AbdBorges::default().d_max(2.0, 0.5f64.to_radians());
    /// assert!((d - (2.0 * 0.5f64.to_radians().sin() / 9.5f64.to_radians().sin() + 0.06)).abs() < 1e-12);
    /// ```
    pub fn d_max(&self, r_i: f64, d_phi: f64) -> f64 {
        let d_phi = d_phi.abs();
        let s = (self.lambda - d_phi).sin();
        if s <= 0.0 {
            // Beams farther apart than λ: no surface can be followed across them.
            return 3.0 * self.sigma_r;
        }
        r_i * d_phi.sin() / s + 3.0 * self.sigma_r
    }
}

impl BreakpointDetector for AbdBorges {
    fn breakpoints(&self, scan: &Scan, out: &mut Vec<usize>) {
        let (x, y, r, phi) = (scan.x(), scan.y(), scan.ranges(), scan.angles());
        // D_max is linear in r_i for a given Δφ: cache its slope for the last Δφ
        // (regular scans have a single Δφ between neighbours).
        let mut memo = (f64::NAN, 0.0);
        scan_pairs(scan, out, |i, j| {
            let d_phi = phi[j] - phi[i];
            if (d_phi - memo.0).abs() > 1e-12 || memo.0.is_nan() {
                memo = (d_phi, self.d_max(1.0, d_phi) - 3.0 * self.sigma_r);
            }
            let d_max = r[i] * memo.1 + 3.0 * self.sigma_r;
            crate::post::dist(x[j] - x[i], y[j] - y[i]) > d_max
        });
    }
}
