//! ABD after Castro et al. 2004 (SPEC §2.2, thesis eq. 3.12–3.13): the threshold grows
//! with range, `t_b = k₀ + k₁ · min(r_i, r_j)`, `k₁ = sqrt(2 (1 − cos Δφ))` (the
//! distance of two points at unit range Δφ apart).
use super::{BreakpointDetector, scan_pairs};
use crate::Scan;
use serde::{Deserialize, Serialize};

/// Castro's adaptive breakpoint detector.
///
/// ```
/// use glm_extract::{AbdCastro, BreakpointDetector, Scan, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.01, range_min: 0.0, range_max: 10.0 };
/// let scan = Scan::new(g, vec![2.0, 2.0, 2.3, 2.3]).unwrap();
/// let mut out = Vec::new();
/// AbdCastro::default().breakpoints(&scan, &mut out);
/// assert_eq!(out, vec![2]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AbdCastro {
    /// k₀: the constant part of the threshold, absorbing range noise, metres.
    /// Default 0.06 m (3 σ_r of the default sensor).
    pub k0: f64,
}

impl Default for AbdCastro {
    fn default() -> Self {
        AbdCastro { k0: 0.06 }
    }
}

impl BreakpointDetector for AbdCastro {
    fn breakpoints(&self, scan: &Scan, out: &mut Vec<usize>) {
        let (x, y, r, phi) = (scan.x(), scan.y(), scan.ranges(), scan.angles());
        let mut memo = (f64::NAN, 0.0);
        scan_pairs(scan, out, |i, j| {
            let d_phi = phi[j] - phi[i];
            if (d_phi - memo.0).abs() > 1e-12 || memo.0.is_nan() {
                memo = (d_phi, (2.0 * (1.0 - d_phi.cos())).max(0.0).sqrt());
            }
            let k1 = memo.1;
            let t_b = self.k0 + k1 * r[i].min(r[j]);
            crate::post::dist(x[j] - x[i], y[j] - y[i]) > t_b
        });
    }
}
