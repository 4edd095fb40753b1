//! The one trait every multi-line extractor implements (SPEC §2.4–2.6).
use crate::{LineMap, Scan};
use glm_fit::GlmRng;

/// An algorithm that turns one scan into a line map (a GPLM).
///
/// Extractors are configured once (by their options struct) and then called on many
/// scans, possibly from several threads; deterministic ones ignore `rng`, random ones
/// draw from it only, so the same seed gives the same map bit for bit. Invalid,
/// empty or degenerate scans give a valid, possibly empty, map — never a panic.
pub trait Extractor: Send + Sync {
    /// The registry name of this configuration (e.g. `"smsm"`, `"wsac-ge"`).
    fn name(&self) -> &str;

    /// Extracts the lines of `scan` into `out`, replacing its contents. Reusing `out`
    /// across scans avoids allocation.
    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap);

    /// Extracts the lines of `scan` into a new map.
    fn extract(&self, scan: &Scan, rng: &mut GlmRng) -> LineMap {
        let mut out = LineMap::new();
        self.extract_into(scan, rng, &mut out);
        out
    }
}
