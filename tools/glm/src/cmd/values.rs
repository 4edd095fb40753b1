//! Enumerated flag values as clap `ValueEnum`s (glm-io carries no clap): each maps to
//! the glm-io type it stands for, and `--help` lists the possible values (variant
//! comments are plain comments so that the help stays one line per flag).
use clap::ValueEnum;
use glm_io::{AngleUnit, CsvColumns, LineMapFormat, LogFormat, ScanFormat};

/// `--format`: an input log format.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormatArg {
    // Thesis simulator `.dat`.
    Dat,
    // CARMEN text log (plain or gzipped).
    Carmen,
    // ROS 2 bag (sqlite3 or mcap storage).
    Rosbag2,
    // MCAP with ROS 2 LaserScan messages.
    Mcap,
    // CSV (angle,range or x,y).
    Csv,
    // LaserScan-shaped JSON.
    Json,
    // CSM `laser_data` JSON stream.
    Csm,
}

impl From<FormatArg> for LogFormat {
    fn from(f: FormatArg) -> LogFormat {
        match f {
            FormatArg::Dat => LogFormat::Dat,
            FormatArg::Carmen => LogFormat::Carmen,
            FormatArg::Rosbag2 => LogFormat::Ros2Bag,
            FormatArg::Mcap => LogFormat::Mcap,
            FormatArg::Csv => LogFormat::Csv,
            FormatArg::Json => LogFormat::LaserScanJson,
            FormatArg::Csm => LogFormat::CsmJson,
        }
    }
}

/// `--to`: a scan output format.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScanFormatArg {
    // Thesis `.dat`.
    Dat,
    // LaserScan JSON Lines.
    #[value(alias = "jsonl")]
    Json,
    // One row per beam.
    Csv,
}

impl From<ScanFormatArg> for ScanFormat {
    fn from(f: ScanFormatArg) -> ScanFormat {
        match f {
            ScanFormatArg::Dat => ScanFormat::Dat,
            ScanFormatArg::Json => ScanFormat::Json,
            ScanFormatArg::Csv => ScanFormat::Csv,
        }
    }
}

/// `--out-format`: a line map output format.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineMapFormatArg {
    // JSON with ROS `LineSegment` field names.
    Json,
    // One row per line.
    Csv,
    // MCAP with Foxglove schemas (scans, lines, poses, frames).
    Mcap,
    // ROS 2 bag directory (sqlite3): LaserScan and MarkerArray line lists.
    Rosbag2,
}

impl LineMapFormatArg {
    /// The glm-io line map format, for the table formats.
    pub fn table(self) -> Option<LineMapFormat> {
        match self {
            LineMapFormatArg::Json => Some(LineMapFormat::Json),
            LineMapFormatArg::Csv => Some(LineMapFormat::Csv),
            LineMapFormatArg::Mcap | LineMapFormatArg::Rosbag2 => None,
        }
    }

    /// The format a path names: `.json`, `.csv`, `.mcap`, or a directory (a name
    /// ending in `/`, or an existing directory) for a ROS 2 bag.
    pub fn from_path(path: &std::path::Path) -> Option<LineMapFormatArg> {
        let text = path.as_os_str().to_string_lossy();
        if text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) || path.is_dir() {
            return Some(LineMapFormatArg::Rosbag2);
        }
        if let Some(f) = LineMapFormat::from_path(path) {
            return Some(match f {
                LineMapFormat::Json => LineMapFormatArg::Json,
                LineMapFormat::Csv => LineMapFormatArg::Csv,
            });
        }
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        (ext == "mcap").then_some(LineMapFormatArg::Mcap)
    }
}

/// `--angle-unit`: the unit of CSV angles.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnitArg {
    // Radians.
    #[value(alias = "radians")]
    Rad,
    // Degrees.
    #[value(alias = "degrees")]
    Deg,
}

impl From<AngleUnitArg> for AngleUnit {
    fn from(u: AngleUnitArg) -> AngleUnit {
        match u {
            AngleUnitArg::Rad => AngleUnit::Radians,
            AngleUnitArg::Deg => AngleUnit::Degrees,
        }
    }
}

/// `--csv-columns`: the columns of a header-less CSV.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnsArg {
    // `angle,range`.
    AngleRange,
    // `x,y`.
    Xy,
}

impl From<ColumnsArg> for CsvColumns {
    fn from(c: ColumnsArg) -> CsvColumns {
        match c {
            ColumnsArg::AngleRange => CsvColumns::AngleRange,
            ColumnsArg::Xy => CsvColumns::Xy,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_glm_io_names() {
        for f in FormatArg::value_variants() {
            let name = f.to_possible_value().unwrap().get_name().to_string();
            assert_eq!(LogFormat::from(*f).name(), name);
        }
        for f in ScanFormatArg::value_variants() {
            let name = f.to_possible_value().unwrap().get_name().to_string();
            assert_eq!(ScanFormat::from(*f).to_string(), name);
        }
        for f in LineMapFormatArg::value_variants() {
            let name = f.to_possible_value().unwrap().get_name().to_string();
            if let Some(t) = f.table() {
                assert_eq!(t.to_string(), name);
            }
        }
        assert_eq!(
            ColumnsArg::from_str("angle-range", false),
            Ok(ColumnsArg::AngleRange)
        );
        assert_eq!(
            AngleUnitArg::from_str("degrees", false),
            Ok(AngleUnitArg::Deg)
        );
        assert_eq!(FormatArg::from_str("CARMEN", true), Ok(FormatArg::Carmen));
    }
}
