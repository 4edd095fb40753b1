//! WSAC, window sample consensus (SPEC §2.5, thesis §4.1, algorithms 9–10), and
//! WSAC-GE, window sample consensus with global evaluation (SPEC §2.6, thesis
//! §4.2–4.6, algorithms 11–13): the thesis's own extractors.
//!
//! - `options`: [`WsacOptions`] and [`WsacCommon`], the options both share.
//! - `window`: WSAC's local window search and global gathering.
//! - `ge`: WSAC-GE.
//! - `segments`: the segment cutting, step test and reporting both use.
//! - `refine`: the IRLS (Tukey) refinement both use.
//!
//! Both keep their per-scan buffers in a thread-local scratch, so that once warmed up
//! an extraction allocates nothing (the output [`LineMap`](crate::LineMap) is reused
//! by the caller).
mod bits;
mod ge;
mod options;
mod refine;
mod segments;
mod window;

pub use ge::{GeTestKind, GeTestRecord, Hypotheses, WsacGe, WsacGeOptions};
pub use options::{WsacCommon, WsacOptions};
pub use refine::{RefineOptions, RefineScale};
pub use window::Wsac;

use thiserror::Error;

/// Why a set of WSAC or WSAC-GE options was refused.
///
/// ```
/// use glm_extract::{Wsac, WsacOptions, WsacOptionsError};
/// let mut o = WsacOptions::default();
/// o.common.sigma = -1.0;
/// let e = Wsac::new(o).unwrap_err();
/// assert!(matches!(e, WsacOptionsError::Invalid { name: "sigma", .. }));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WsacOptionsError {
    /// A parameter is outside its domain.
    #[error("invalid option {name}: {why}")]
    Invalid {
        /// The option's field name.
        name: &'static str,
        /// What it must satisfy.
        why: &'static str,
    },
}

pub(crate) fn check(
    ok: bool,
    name: &'static str,
    why: &'static str,
) -> Result<(), WsacOptionsError> {
    if ok {
        Ok(())
    } else {
        Err(WsacOptionsError::Invalid { name, why })
    }
}
