//! Where `glm extract` writes line maps: a JSON/CSV table (glm-io `LineMapWriter`),
//! an MCAP file with Foxglove schemas (`FoxgloveMcapWriter`) or a ROS 2 bag
//! (`Ros2BagWriter`).
use super::values::LineMapFormatArg;
use anyhow::Context;
use glm_extract::LineMap;
use glm_io::{FoxgloveMcapWriter, LineMapWriter, LogScan, Ros2BagWriter, ScanLines};
use std::path::Path;

/// An open line map output.
pub enum LinesOut {
    /// JSON or CSV table of lines.
    Table(LineMapWriter),
    /// Foxglove MCAP: scans, lines, poses, frames.
    Mcap(Box<FoxgloveMcapWriter>),
    /// ROS 2 bag: LaserScan and MarkerArray line lists.
    Bag(Box<Ros2BagWriter>),
}

impl LinesOut {
    /// Opens `path` in `format`, else the format its name says.
    pub fn create(
        path: &Path,
        format: Option<LineMapFormatArg>,
        method: &str,
        source: &str,
    ) -> anyhow::Result<LinesOut> {
        let format = match format {
            Some(f) => f,
            None => LineMapFormatArg::from_path(path).with_context(|| {
                format!(
                    "{}: cannot tell the output format from the name; use .json, .csv, .mcap, a directory (dir/) or --out-format",
                    path.display()
                )
            })?,
        };
        Ok(match (format.table(), format) {
            (Some(t), _) => LinesOut::Table(LineMapWriter::create(path, t, method, source)?),
            (None, LineMapFormatArg::Rosbag2) => {
                LinesOut::Bag(Box::new(Ros2BagWriter::create(path)?))
            }
            (None, _) => LinesOut::Mcap(Box::new(FoxgloveMcapWriter::create(path)?)),
        })
    }

    /// Writes the lines of one scan.
    pub fn write(&mut self, s: &LogScan, map: &LineMap) -> anyhow::Result<()> {
        match self {
            LinesOut::Table(w) => w.write(&ScanLines {
                index: s.index,
                timestamp: s.timestamp,
                pose: s.pose,
                n_valid: s.scan.num_valid(),
                map,
            })?,
            LinesOut::Mcap(w) => w.write_scan(s, Some(map), None)?,
            LinesOut::Bag(w) => w.write(s, Some(map))?,
        }
        Ok(())
    }

    /// Completes the output.
    pub fn finish(self) -> anyhow::Result<()> {
        match self {
            LinesOut::Table(w) => w.finish()?,
            LinesOut::Mcap(w) => w.finish()?,
            LinesOut::Bag(w) => w.finish()?,
        }
        Ok(())
    }
}
