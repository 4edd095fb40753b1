//! Laser scans, breakpoint detectors and multi-line extractors: the baselines of the
//! thesis comparison, WSAC and WSAC-GE (SPEC §2).
//!
//! # Data
//! - [`Scan`], [`ScanGeometry`]: a range image shaped like ROS `LaserScan`, with
//!   per-reading validity and cached Cartesian points (SPEC §2.1).
//! - [`LineMap`], [`MapLine`]: the GPLM every extractor returns.
//!
//! # Segmentation
//! - [`split_segments`] with [`SldOptions`]: SLD, the segment detector of one line
//!   (SPEC §2.3).
//!
//! # Extractors
//! Every extractor implements [`Extractor`]; [`extractor`] builds one by registry
//! name ([`names`] lists them). Shared clean-up options: [`PostOptions`].
//! - [`LineTracking`] (`lt`), [`Iepf`] (`iepf`), [`Rlf`] (`rlf`).
#![warn(missing_docs)]

mod extractor;
mod iepf;
mod linemap;
mod lt;
mod post;
mod registry;
mod rlf;
mod scan;
mod sld;

pub use extractor::Extractor;
pub use iepf::{Iepf, IepfOptions};
pub use linemap::{LineMap, MapLine};
pub use lt::{LineTracking, LtOptions};
pub use post::PostOptions;
pub use registry::{UnknownExtractor, extractor, names};
pub use rlf::Rlf;
pub use scan::{Scan, ScanError, ScanGeometry};
pub use sld::{SldOptions, split_segments};
