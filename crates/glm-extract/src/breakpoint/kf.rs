//! Kalman-filter breakpoint detector after Castellanos & Tardós 1996 (SPEC §2.2,
//! thesis §3.4.2).
//!
//! The range along the scan is tracked with the state `(r, dr/dk)` (k the beam
//! index), `A = [[1, 1], [0, 1]]` per beam (`A^s = [[1, s], [0, 1]]` across `s` beams),
//! `C = [1, 0]`, white process noise on the range acceleration (`Q = σ_a² G Gᵀ`,
//! `G = (s²/2, s)`) and measurement noise σ_r². A breakpoint is declared where the
//! normalised innovation `ν² / S` exceeds the χ² gate (1 degree of freedom); the
//! filter then restarts at that reading.
use super::BreakpointDetector;
use crate::Scan;
use serde::{Deserialize, Serialize};

/// The Kalman-filter breakpoint detector.
///
/// ```
/// use glm_extract::{BreakpointDetector, KfBreakpoints, Scan, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.01, range_min: 0.0, range_max: 10.0 };
/// let mut ranges: Vec<f64> = (0..20).map(|k| 2.0 + 0.01 * k as f64).collect();
/// ranges.extend((0..20).map(|k| 4.0 + 0.01 * k as f64));
/// let mut out = Vec::new();
/// KfBreakpoints::default().breakpoints(&Scan::new(g, ranges).unwrap(), &mut out);
/// assert_eq!(out, vec![20]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KfBreakpoints {
    /// σ_r: measurement noise of a range, metres. Default 0.02 m.
    pub sigma_r: f64,
    /// σ_a: process noise, the standard deviation of the change of dr/dk per beam,
    /// metres per beam². Default 0.02 m.
    pub sigma_a: f64,
    /// Initial standard deviation of dr/dk after a (re)start, metres per beam.
    /// Default 0.5 m.
    pub sigma_v0: f64,
    /// χ² gate on the normalised innovation (1 d.o.f.). Default 6.635 (99 %).
    pub gate: f64,
}

impl Default for KfBreakpoints {
    fn default() -> Self {
        KfBreakpoints {
            sigma_r: 0.02,
            sigma_a: 0.02,
            sigma_v0: 0.5,
            gate: 6.635,
        }
    }
}

impl BreakpointDetector for KfBreakpoints {
    fn breakpoints(&self, scan: &Scan, out: &mut Vec<usize>) {
        out.clear();
        let v = scan.valid_indices();
        let Some(&first) = v.first() else { return };
        let r = scan.ranges();
        let rr = self.sigma_r * self.sigma_r;
        let qa = self.sigma_a * self.sigma_a;
        let restart = |i: usize| {
            (
                [r[i], 0.0],
                [[rr, 0.0], [0.0, self.sigma_v0 * self.sigma_v0]],
            )
        };
        let (mut x, mut p) = restart(first);
        let mut prev = first;
        for &j in &v[1..] {
            let s = (j - prev) as f64;
            // Predict: x = A x, P = A P Aᵀ + Q.
            let xp = [x[0] + s * x[1], x[1]];
            let (g0, g1) = (0.5 * s * s, s);
            let p00 = p[0][0] + 2.0 * s * p[0][1] + s * s * p[1][1] + qa * g0 * g0;
            let p01 = p[0][1] + s * p[1][1] + qa * g0 * g1;
            let p11 = p[1][1] + qa * g1 * g1;
            // Innovation.
            let nu = r[j] - xp[0];
            let sv = p00 + rr;
            if nu * nu / sv > self.gate {
                out.push(j);
                (x, p) = restart(j);
            } else {
                let (k0, k1) = (p00 / sv, p01 / sv);
                x = [xp[0] + k0 * nu, xp[1] + k1 * nu];
                p = [
                    [(1.0 - k0) * p00, (1.0 - k0) * p01],
                    [(1.0 - k0) * p01, p11 - k1 * p01],
                ];
            }
            prev = j;
        }
    }
}
