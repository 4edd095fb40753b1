//! The one trait every multi-line extractor implements (SPEC §2.4–2.6).
use crate::{LineMap, ReportGates, Scan};
use glm_fit::GlmRng;

/// An algorithm that turns one scan into a line map (a GPLM).
///
/// Extractors are configured once (by their options struct) and then called on many
/// scans, possibly from several threads; deterministic ones ignore `rng`, random ones
/// draw from it only, so the same seed gives the same map bit for bit. Invalid,
/// empty or degenerate scans give a valid, possibly empty, map — never a panic.
///
/// ```
/// use glm_extract::{Extractor, LineMap, Scan};
/// use glm_fit::Point2;
/// let pts: Vec<_> = (0..30).map(|i| Point2::new(2.0, -0.75 + 0.05 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let ex = glm_extract::extractor("smsm").unwrap();
/// let mut map = LineMap::new();
/// ex.extract_into(&scan, &mut glm_fit::rng_from_seed(0), &mut map);
/// assert_eq!(map.len(), 1);
/// assert!((map.lines()[0].line.r() - 2.0).abs() < 1e-9);
/// ```
pub trait Extractor: Send + Sync {
    /// The registry name of this configuration (e.g. `"smsm"`, `"wsac-ge"`).
    fn name(&self) -> &str;

    /// Extracts the lines of `scan` into `out`, replacing its contents. Reusing `out`
    /// across scans avoids allocation.
    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap);

    /// The gates every line this extractor reports satisfies (checked by
    /// [`check_map`](crate::check_map)). By default only the geometric invariants.
    fn gates(&self) -> ReportGates {
        ReportGates::geometric()
    }

    /// The gates the lines this extractor reports on `scan` satisfy: [`gates`]
    /// unless the extractor's thresholds follow the scan (WSAC's and WSAC-GE's
    /// [`SensorModel`](crate::SensorModel)).
    ///
    /// [`gates`]: Extractor::gates
    fn gates_for(&self, scan: &Scan) -> ReportGates {
        let _ = scan;
        self.gates()
    }

    /// Extracts the lines of `scan` into a new map.
    fn extract(&self, scan: &Scan, rng: &mut GlmRng) -> LineMap {
        let mut out = LineMap::new();
        self.extract_into(scan, rng, &mut out);
        out
    }
}
