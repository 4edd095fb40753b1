//! WSAC, window sample consensus (SPEC §2.5, thesis §4.1, algorithms 9–10), and
//! WSAC-GE, window sample consensus with global evaluation (SPEC §2.6, thesis
//! §4.2–4.6, algorithms 11–13): the thesis's own extractors.
//!
//! - `options`: [`WsacOptions`] and [`WsacCommon`], the options both share.
//! - `window`: WSAC's local window search and global gathering.
//! - `ge`: WSAC-GE.
//! - `segments`: the segment cutting, step test and reporting both use.
//! - `refine`: the IRLS (Tukey) refinement both use.
//! - `thesis`: [`WsacOptions::thesis`], [`WsacGeOptions::thesis`], the literal algorithms.
//! - `sensor`: [`SensorModel`], σ and its thresholds per scan.
//!
//! Both keep their per-scan buffers in a thread-local scratch, so that once warmed up
//! an extraction allocates nothing (the output [`LineMap`](crate::LineMap) is reused
//! by the caller).
mod bits;
mod ge;
mod options;
mod polish;
mod refine;
mod report;
mod segments;
mod sensor;
mod thesis;
mod window;

pub use ge::{GeTestKind, GeTestRecord, Hypotheses, WsacGe, WsacGeOptions};
pub use options::{WsacCommon, WsacOptions};
pub use refine::{RefineOptions, RefineScale};
pub use sensor::{SensorModel, median_valid_range};
pub use window::Wsac;

pub(crate) use crate::options::check;
pub(crate) use segments::piece_ends;
