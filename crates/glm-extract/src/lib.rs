//! Laser scans, breakpoint detectors and multi-line extractors: the baselines of the
//! thesis comparison, WSAC and WSAC-GE (SPEC §2).
//!
//! # Quick start
//! Ranges and the scan's angle geometry in, lines out:
//!
//! ```
//! use glm_extract::{Extractor, Scan, ScanGeometry, WsacGe, rng_from_seed};
//! // A SICK LMS scan (361 beams, −90°…+90°) of a wall 2 m ahead: r = 2 / cos φ.
//! let ranges = (0..361).map(|i| 2.0 / (-90.0 + 0.5 * i as f64).to_radians().cos()).collect();
//! let scan = Scan::new(ScanGeometry::sick_lms(), ranges)?;
//! let map = WsacGe::default().extract(&scan, &mut rng_from_seed(7));
//! assert!(map.lines().iter().any(|l| (l.line.r() - 2.0).abs() < 1e-6));
//! # Ok::<(), glm_extract::ScanError>(())
//! ```
//!
//! Every extractor takes the project's RNG ([`GlmRng`], made by [`rng_from_seed`];
//! the same seed gives the same map) and is also available by name ([`extractor`]).
//!
//! # Data
//! - [`Scan`], [`ScanGeometry`]: a range image shaped like ROS `LaserScan`, with
//!   per-reading validity and cached Cartesian points (SPEC §2.1).
//! - [`LineMap`], [`MapLine`]: the GPLM every extractor returns.
//! - [`check_map`] with [`ReportGates`]: the invariants every reported line meets.
//!
//! # Segmentation
//! - [`split_segments`] with [`SldOptions`]: SLD, the segment detector of one line
//!   (SPEC §2.3).
//!
//! # Breakpoint detectors
//! Every detector implements [`BreakpointDetector`] (SPEC §2.2): [`Sbd`] (with
//! [`SbdDistance`]), [`AbdCastro`], [`AbdBorges`], [`KfBreakpoints`].
//!
//! # Extractors
//! Every extractor implements [`Extractor`]; [`extractor`] builds one by registry
//! name ([`names`] lists them). Shared clean-up options: [`PostOptions`].
//! - Split based: [`LineTracking`] (`lt`), [`Iepf`] (`iepf`), [`Rlf`] (`rlf`),
//!   [`Smsm`] (`smsm`).
//! - Voting and consensus: [`HoughExtractor`] (`ht`), [`SequentialRansac`] (`ransac`).
//! - Probabilistic: [`EmExtractor`] (`em`).
//! - Wrapper: [`Clus`] (`…+clus`), merging similar lines of any extractor.
//! - [`Wsac`] (`wsac`) with [`WsacOptions`]: window sample consensus (SPEC §2.5).
//! - [`WsacGe`] (`wsac-ge`) with [`WsacGeOptions`], [`Hypotheses`]: WSAC with global
//!   evaluation (SPEC §2.6).
#![warn(missing_docs)]

mod breakpoint;
mod clus;
mod em;
mod extractor;
mod hough;
mod iepf;
mod invariants;
mod linemap;
mod lt;
mod options;
mod post;
mod ransac;
mod registry;
mod rlf;
mod scan;
mod sld;
mod smsm;
mod wsac;

pub use breakpoint::abd_borges::AbdBorges;
pub use breakpoint::abd_castro::AbdCastro;
pub use breakpoint::kf::KfBreakpoints;
pub use breakpoint::sbd::{Sbd, SbdDistance};
pub use breakpoint::{AnyBreakpoints, BreakpointDetector};
pub use clus::{Clus, ClusOptions};
pub use em::{EmExtractor, EmOptions};
pub use extractor::Extractor;
/// The RNG every random extractor takes, and its constructor (from glm-fit), so that
/// one crate suffices to extract lines.
pub use glm_fit::{GlmRng, rng_from_seed};
pub use hough::{HoughExtractor, HoughOptions};
pub use iepf::{Iepf, IepfOptions};
pub use invariants::{ReportGates, Violation, ViolationKind, check_map};
pub use linemap::{LineMap, MapLine};
pub use lt::{LineTracking, LtOptions};
pub use options::OptionsError;
pub use post::PostOptions;
pub use ransac::{RansacOptions, SequentialRansac};
pub use registry::{RegistryError, extractor, names};
pub use rlf::Rlf;
pub use scan::{Scan, ScanError, ScanGeometry};
pub use sld::{SldOptions, split_segments};
pub use smsm::{Smsm, SmsmOptions};
pub use wsac::{
    GeTestKind, GeTestRecord, Hypotheses, RefineOptions, RefineScale, SensorModel, Wsac,
    WsacCommon, WsacGe, WsacGeOptions, WsacOptions, median_valid_range,
};
