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
//! Every extractor implements [`Extractor`].
#![warn(missing_docs)]

mod extractor;
mod linemap;
mod scan;
mod sld;

pub use extractor::Extractor;
pub use linemap::{LineMap, MapLine};
pub use scan::{Scan, ScanError, ScanGeometry};
pub use sld::{SldOptions, split_segments};
