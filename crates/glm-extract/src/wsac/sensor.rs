//! The sensor model of WSAC and WSAC-GE (beyond the thesis; SPEC §2.5–2.6 take one
//! fixed σ): how the noise-scaled thresholds follow the scan they are applied to.
//!
//! Real sensors are not the simulator: their range noise grows with range, and a
//! 180-beam log has 1° steps, twice the spacing the default segment gap t_b was set
//! for. [`SensorModel::RangeScaled`] resolves, per scan, σ = σ₀ + k·ρ̃ from the
//! scan's median valid range ρ̃, scales every threshold that is a multiple of the
//! nominal σ (`WsacCommon::sigma`) by σ / `sigma`, and widens SLD's t_b to at least
//! `gap_beams · ρ̃ · Δθ` (the distance between `gap_beams` beams at that range).
//! The resolved options are a copy on the stack; the median uses a thread-local
//! buffer, so a warmed-up extraction still allocates nothing.
use crate::Scan;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// How WSAC and WSAC-GE pick σ and the thresholds tied to it for each scan.
///
/// ```
/// use glm_extract::SensorModel;
/// let m = SensorModel::RangeScaled { sigma0: 0.01, per_metre: 0.002, gap_beams: 0.0 };
/// assert!((m.sigma_at(5.0).unwrap() - 0.02).abs() < 1e-12);
/// assert_eq!(SensorModel::Fixed.sigma_at(5.0), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum SensorModel {
    /// The options' σ, bands, margins and t_b on every scan, as set by the user.
    #[default]
    Fixed,
    /// Per scan: σ = `sigma0` + `per_metre` · ρ̃, with ρ̃ the scan's median valid
    /// range (m); the thresholds given in multiples of the nominal σ (WSAC's `band`,
    /// WSAC-GE's `regather_band`, `see_through_margin`, `max_r_std`, and σ itself)
    /// scale by σ / nominal σ; SLD's t_b becomes at least `gap_beams · ρ̃ · Δθ`
    /// (0 leaves it).
    RangeScaled {
        /// σ₀ (m): the noise at zero range.
        sigma0: f64,
        /// k (m per m): the growth of σ with range.
        per_metre: f64,
        /// Beams of spacing at the median range that SLD's t_b covers at least.
        gap_beams: f64,
    },
}

impl SensorModel {
    /// The model `glm-eval sensor` chooses on tuning data (docs/algorithms.md,
    /// "Sensor model"): σ = 0.02 m + 0.002 · ρ̃, t_b at least 5 beams at ρ̃. Not the
    /// default: on the benchmark check it moves WSAC-GE's mean |Δr| past 4.5 mm, and
    /// on the held-out pairs of the logs it raises the explained share but not the
    /// repeatability.
    pub const TUNED: SensorModel = SensorModel::RangeScaled {
        sigma0: 0.02,
        per_metre: 0.002,
        gap_beams: 5.0,
    };

    /// σ at range `rho` (m), or `None` for [`SensorModel::Fixed`].
    pub fn sigma_at(&self, rho: f64) -> Option<f64> {
        match *self {
            SensorModel::Fixed => None,
            SensorModel::RangeScaled {
                sigma0, per_metre, ..
            } => Some(sigma0 + per_metre * rho),
        }
    }

    /// Checks the parameters' domains: σ₀ > 0, k ≥ 0, `gap_beams` ≥ 0, all finite.
    pub fn validate(&self) -> Result<(), crate::OptionsError> {
        if let SensorModel::RangeScaled {
            sigma0,
            per_metre,
            gap_beams,
        } = *self
        {
            super::check(
                sigma0.is_finite() && sigma0 > 0.0,
                "sigma0",
                "finite and positive",
            )?;
            super::check(
                per_metre.is_finite() && per_metre >= 0.0,
                "per_metre",
                "finite and non-negative",
            )?;
            super::check(
                gap_beams.is_finite() && gap_beams >= 0.0,
                "gap_beams",
                "finite and non-negative",
            )?;
        }
        Ok(())
    }

    /// The per-scan resolution: `(σ / nominal, t_b)` for `scan`, or `None` when
    /// the options apply as given (fixed model, or a scan without valid readings).
    pub(crate) fn resolve(&self, scan: &Scan, nominal: f64, t_b: f64) -> Option<(f64, f64)> {
        let SensorModel::RangeScaled {
            sigma0,
            per_metre,
            gap_beams,
        } = *self
        else {
            return None;
        };
        let rho = median_valid_range(scan)?;
        let sigma = sigma0 + per_metre * rho;
        let spacing = gap_beams * rho * scan.geometry().angle_increment.abs();
        Some((sigma / nominal, t_b.max(spacing)))
    }
}

thread_local! {
    static RANGES: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// The median of the valid ranges of `scan` (the upper median), `None` without any.
///
/// ```
/// use glm_extract::{Scan, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.01, range_min: 0.1, range_max: 30.0 };
/// let scan = Scan::new(g, vec![1.0, f64::NAN, 3.0, 2.0, 50.0]).unwrap();
/// assert_eq!(glm_extract::median_valid_range(&scan), Some(2.0));
/// ```
pub fn median_valid_range(scan: &Scan) -> Option<f64> {
    let valid = scan.valid_indices();
    if valid.is_empty() {
        return None;
    }
    let median = |buf: &mut Vec<f64>| {
        buf.clear();
        buf.extend(valid.iter().map(|&i| scan.ranges()[i]));
        let mid = buf.len() / 2;
        *buf.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    Some(RANGES.with(|cell| match cell.try_borrow_mut() {
        Ok(mut buf) => median(&mut buf),
        Err(_) => median(&mut Vec::new()),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ScanGeometry, WsacGeOptions, WsacOptions};

    fn scan(range: f64, step_deg: f64) -> Scan {
        let g = ScanGeometry {
            angle_min: -1.0,
            angle_increment: step_deg.to_radians(),
            range_min: 0.05,
            range_max: 30.0,
        };
        Scan::new(g, vec![range; 50]).unwrap()
    }

    #[test]
    fn fixed_model_leaves_the_options() {
        assert!(WsacOptions::default().for_scan(&scan(4.0, 1.0)).is_none());
        assert!(WsacGeOptions::default().for_scan(&scan(4.0, 1.0)).is_none());
    }

    #[test]
    fn range_scaled_model_scales_every_sigma_threshold() {
        let mut o = WsacGeOptions::default();
        o.common.sensor = SensorModel::RangeScaled {
            sigma0: 0.01,
            per_metre: 0.005,
            gap_beams: 4.0,
        };
        // ρ̃ = 6 m: σ = 0.04 m, twice the nominal 0.02 m.
        let r = o.for_scan(&scan(6.0, 1.0)).unwrap();
        assert!((r.common.sigma - 0.04).abs() < 1e-12);
        assert!((r.regather_band - 0.12).abs() < 1e-12);
        assert!((r.common.see_through_margin - 0.24).abs() < 1e-12);
        assert!((r.common.max_r_std - 0.06).abs() < 1e-12);
        // 4 beams of 1° at 6 m: 0.419 m > t_b = 0.25 m.
        assert!((r.common.sld.max_gap - 4.0 * 6.0 * 1f64.to_radians()).abs() < 1e-12);
        // At 0.5° and 2 m the spacing term (0.07 m) stays below t_b.
        let r = o.for_scan(&scan(2.0, 0.5)).unwrap();
        assert_eq!(r.common.sld.max_gap, 0.25);
        let mut w = WsacOptions::default();
        w.common.sensor = o.common.sensor;
        let r = w.for_scan(&scan(6.0, 1.0)).unwrap();
        assert!((r.band - 0.12).abs() < 1e-12);
    }

    #[test]
    fn invalid_models_are_rejected() {
        let mut o = WsacGeOptions::default();
        o.common.sensor = SensorModel::RangeScaled {
            sigma0: 0.0,
            per_metre: 0.0,
            gap_beams: 0.0,
        };
        assert!(o.validate().is_err());
        o.common.sensor = SensorModel::RangeScaled {
            sigma0: 0.01,
            per_metre: f64::NAN,
            gap_beams: 0.0,
        };
        assert!(o.validate().is_err());
    }
}
