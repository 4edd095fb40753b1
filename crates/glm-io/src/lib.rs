//! File formats in and out: real laser logs in, line maps and figures out.
//!
//! Every reader streams: it yields one [`LogScan`] at a time (a scan plus what the log
//! says about it: timestamp, reference pose, odometry, frame), so a 5000-scan log never
//! sits in memory. Errors ([`ReadError`]) name the file and the line, byte offset or
//! message number. [`open_log`] detects the format by content ([`detect_format`]).
//! Formats are described in `docs/formats.md`, section "Real logs and line maps".
//!
//! # Readers
//! - Any format: [`open_log`] with [`ReadOptions`] → [`LogReader`]; [`LogFormat`].
//! - CARMEN (`FLASER`, `ROBOTLASER1`, `ODOM`; plain or gzip): [`CarmenReader`],
//!   [`CarmenOptions`], [`FlaserStep`], [`CarmenRecord`].
//! - ROS 2 bags (sqlite3): [`Ros2BagReader`], [`bag_topics`], [`BagMetadata`].
//! - MCAP (ROS 2 LaserScan in CDR, or `foxglove.LaserScan` in JSON): [`McapReader`];
//!   writer [`write_mcap_laser_scans`].
//! - CDR `sensor_msgs/msg/LaserScan`: [`LaserScanMsg`].
//! - CSV (angle,range or x,y): [`CsvReader`], [`CsvOptions`], [`AngleUnit`], [`CsvColumns`].
//! - LaserScan-shaped JSON: [`LaserScanJsonReader`].
//! - CSM `laser_data` JSON stream: [`CsmReader`].
//! - Thesis `.dat`: [`DatReader`], [`DatOptions`]; shot level: [`DatShotReader`],
//!   [`DatShot`], [`detect_beams_per_shot`].
//!
//! # Writers (all atomic: temporary file + rename, see [`AtomicFile`], [`write_file_atomic`])
//! - Scans: [`ScanWriter`] with [`ScanFormat`] (`.dat`, LaserScan JSON Lines, CSV);
//!   one `.dat` shot: [`write_dat_shot`] with [`DatFormat`].
//! - Line maps: [`LineMapWriter`] with [`LineMapFormat`] (JSON with ROS
//!   `LineSegment` field names, CSV), fed [`ScanLines`].
//! - Foxglove MCAP (scans, line maps, poses, frames): [`FoxgloveMcapWriter`],
//!   [`scene_update_segments`].
//! - ROS 2 bags (sqlite3) of scans and `MarkerArray` line lists: [`Ros2BagWriter`],
//!   [`LineListMarker`].
//! - Figures: [`SvgFigure`] (any world-frame points, segments, poses), [`scan_svg`],
//!   [`map_svg`], [`SvgStyle`]; the SVG writer they use: [`SvgDoc`], [`SvgAttrs`],
//!   [`Frame`], [`svg_escape`].
//!
//! # Errors
//! [`ReadError`] ([`Location`], [`ReadErrorKind`]), [`WriteError`], [`DatError`];
//! every options struct has a `validate()` whose [`OptionError`] names the field.
#![warn(missing_docs)]

mod atomic;
mod bag_out;
mod carmen;
mod carmen_range;
mod cdr;
mod csm;
mod dat;
mod error;
mod foxglove;
mod global_map;
mod linemap_out;
mod log;
mod marker;
mod mcap_file;
mod rosbag2;
mod scan_csv;
mod scan_json;
mod scan_out;
mod source;
mod svg;

pub use atomic::{AtomicFile, remove_temporary_files, write_file_atomic};
pub use bag_out::Ros2BagWriter;
pub use carmen::{CarmenOptions, CarmenReader, CarmenRecord, FlaserStep};
pub use carmen_range::{RangeDecision, RangeSource, carmen_range_decision};
pub use cdr::LaserScanMsg;
pub use csm::CsmReader;
pub use dat::{
    DatFormat, DatOptions, DatReader, DatShot, DatShotReader, detect_beams_per_shot, write_dat_shot,
};
pub use error::{DatError, Location, OptionError, ReadError, ReadErrorKind, WriteError};
pub use foxglove::{
    DEFAULT_SENSOR_FRAME, FOXGLOVE_LASER_SCAN, FoxgloveMcapWriter, WORLD_FRAME,
    scene_update_segments,
};
pub use global_map::{GlobalLineMap, GlobalLineRecord, RosMap};
pub use linemap_out::{LineMapFormat, LineMapWriter, ScanLines};
pub use log::{LogFormat, LogReader, LogScan, MAX_BEAMS, ReadOptions, detect_format, open_log};
pub use marker::{LineListMarker, MARKER_ARRAY_TYPE};
pub use mcap_file::{
    LASER_SCAN_DEFINITION, MAX_MCAP_RECORD_BYTES, MCAP_MAGIC, McapReader, write_mcap_laser_scans,
};
pub use rosbag2::{BagMetadata, BagTopic, LASER_SCAN_TYPE, Ros2BagReader, bag_topics};
pub use scan_csv::{AngleUnit, CsvColumns, CsvOptions, CsvReader};
pub use scan_json::LaserScanJsonReader;
pub use scan_out::{ScanFormat, ScanWriter};
pub use source::MAX_LINE_BYTES;
pub use svg::{
    Frame, PALETTE, SvgAttrs, SvgDoc, SvgFigure, SvgStyle, map_svg, scan_svg, svg_escape,
};
