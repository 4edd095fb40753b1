//! Global maps out (SPEC §5's global line map; docs/formats.md): the fused line map
//! as JSON (each line `LineSegment`-shaped, world frame, with its covariance and
//! observation count) and as SVG, and an occupancy grid in the ROS `map_server`
//! format (a binary PGM and its YAML). Every file is written atomically.
use crate::atomic::AtomicFile;
use crate::error::WriteError;
use crate::svg::{SvgFigure, SvgStyle};
use glm_fit::{Point2, Pose2};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One line of a global line map, world frame. The covariance is in (r, α) order,
/// row-major, as in the per-scan line files: `[σ_rr, σ_rα, σ_αr, σ_αα]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GlobalLineRecord {
    /// Distance of the line from the world origin (metres, ≥ 0).
    pub radius: f64,
    /// Angle of its normal (radians).
    pub angle: f64,
    /// Covariance of (r, α), row-major.
    pub covariance: [f64; 4],
    /// One end of its extent (x, y metres).
    pub start: [f64; 2],
    /// The other end.
    pub end: [f64; 2],
    /// Keyframes that observed it.
    pub observations: usize,
    /// Supporting points over all observations.
    pub n_points: usize,
    /// Seen by one keyframe only.
    pub spurious: bool,
}

/// A global line map document: `{"format": "glm-global-lines", "version": 1,
/// "source", "frame": "world", "keyframes", "lines": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GlobalLineMap {
    /// Always `glm-global-lines`.
    pub format: &'static str,
    /// Format version (1).
    pub version: u32,
    /// Where the scans came from.
    pub source: String,
    /// Always `world` (the first scan's frame).
    pub frame: &'static str,
    /// Keyframes fused.
    pub keyframes: usize,
    /// The lines.
    pub lines: Vec<GlobalLineRecord>,
}

impl GlobalLineMap {
    /// A document of `lines` from `source`.
    pub fn new(source: &str, keyframes: usize, lines: Vec<GlobalLineRecord>) -> GlobalLineMap {
        GlobalLineMap {
            format: "glm-global-lines",
            version: 1,
            source: source.to_string(),
            frame: "world",
            keyframes,
            lines,
        }
    }

    /// Writes it as pretty JSON, atomically.
    ///
    /// ```
    /// let dir = std::env::temp_dir().join(format!("glm-io-doc-gmap-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// let line = glm_io::GlobalLineRecord { radius: 1.0, angle: 0.0, covariance: [1e-4, 0.0, 0.0, 1e-5],
    ///     start: [1.0, -1.0], end: [1.0, 1.0], observations: 3, n_points: 90, spurious: false };
    /// let doc = glm_io::GlobalLineMap::new("test", 3, vec![line]);
    /// doc.write_json(&dir.join("map.json")).unwrap();
    /// let text = std::fs::read_to_string(dir.join("map.json")).unwrap();
    /// assert!(text.contains("\"observations\": 3"));
    /// # std::fs::remove_dir_all(&dir).ok();
    /// ```
    pub fn write_json(&self, path: &Path) -> Result<(), WriteError> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| WriteError::Invalid(format!("serialising the line map: {e}")))?;
        let mut f = AtomicFile::create(path)?;
        f.write_all(text.as_bytes()).map_err(|e| f.error(e))?;
        f.write_all(b"\n").map_err(|e| f.error(e))?;
        f.commit()
    }

    /// A figure of the map: confirmed lines black, spurious ones light grey, the
    /// trajectory orange and its last pose red.
    pub fn svg(&self, trajectory: &[Pose2], style: &SvgStyle) -> Result<SvgFigure, WriteError> {
        let mut fig =
            SvgFigure::new(style.clone()).map_err(|e| WriteError::Invalid(e.to_string()))?;
        let seg = |l: &GlobalLineRecord| {
            (
                Point2::new(l.start[0], l.start[1]),
                Point2::new(l.end[0], l.end[1]),
            )
        };
        fig.title(&format!(
            "{} · {} keyframes · {} lines ({} spurious)",
            self.source,
            self.keyframes,
            self.lines.len(),
            self.lines.iter().filter(|l| l.spurious).count()
        ));
        fig.segments(
            self.lines.iter().filter(|l| l.spurious).map(seg),
            Some("#c8c8c8"),
        );
        fig.segments(
            self.lines.iter().filter(|l| !l.spurious).map(seg),
            Some("#000000"),
        );
        fig.trajectory(trajectory, "#ff7f0e");
        if let Some(p) = trajectory.last() {
            fig.pose(*p, "#d62728");
        }
        Ok(fig)
    }
}

/// An occupancy grid for ROS `map_server`: row-major from the lower-left cell, −1
/// unknown, 0–100 the probability of occupancy in percent.
#[derive(Debug, Clone, Copy)]
pub struct RosMap<'a> {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Cell size (metres).
    pub resolution: f64,
    /// World (x, y) of the lower-left corner of cell (0, 0).
    pub origin: (f64, f64),
    /// `width × height` cells.
    pub cells: &'a [i8],
}

/// PGM values of `map_server`'s trinary mode (negate 0): occupied black, free
/// white, unknown grey (p = (255 − v) / 255 falls between the thresholds).
const OCCUPIED: u8 = 0;
const FREE: u8 = 254;
const UNKNOWN: u8 = 205;
/// The thresholds written to the YAML (and used to classify the cells).
const OCCUPIED_THRESH: f64 = 0.65;
const FREE_THRESH: f64 = 0.196;

impl RosMap<'_> {
    /// Writes `pgm` (binary P5, top row first) and the YAML beside it (same name,
    /// `.yaml`), both atomically; returns the YAML's path.
    ///
    /// ```
    /// let dir = std::env::temp_dir().join(format!("glm-io-doc-rosmap-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// let cells = [100i8, 0, -1, 50, 100, 0];
    /// let map = glm_io::RosMap { width: 3, height: 2, resolution: 0.05, origin: (-1.0, 2.0), cells: &cells };
    /// let yaml = map.write(&dir.join("grid.pgm")).unwrap();
    /// let pgm = std::fs::read(dir.join("grid.pgm")).unwrap();
    /// assert!(pgm.starts_with(b"P5\n3 2\n255\n"));
    /// // Top row (y = 1) first: 50 → unknown, 100 → occupied, 0 → free.
    /// assert_eq!(&pgm[pgm.len() - 6..], &[205, 0, 254, 0, 254, 205]);
    /// let y = std::fs::read_to_string(yaml).unwrap();
    /// assert!(y.contains("image: grid.pgm") && y.contains("origin: [-1, 2, 0]"));
    /// # std::fs::remove_dir_all(&dir).ok();
    /// ```
    pub fn write(&self, pgm: &Path) -> Result<PathBuf, WriteError> {
        if self.cells.len() != self.width.saturating_mul(self.height)
            || self.width == 0
            || self.height == 0
        {
            return Err(WriteError::Invalid(format!(
                "occupancy grid of {} cells is not {} × {}",
                self.cells.len(),
                self.width,
                self.height
            )));
        }
        let finite = self.resolution.is_finite()
            && self.resolution > 0.0
            && self.origin.0.is_finite()
            && self.origin.1.is_finite();
        if !finite {
            return Err(WriteError::Invalid(
                "occupancy grid resolution or origin is not finite".into(),
            ));
        }
        let name = pgm
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| WriteError::Invalid(format!("{} is not a file path", pgm.display())))?;
        let mut f = AtomicFile::create(pgm)?;
        write!(f, "P5\n{} {}\n255\n", self.width, self.height).map_err(|e| f.error(e))?;
        let mut row = vec![0u8; self.width];
        for r in (0..self.height).rev() {
            for (o, &c) in row
                .iter_mut()
                .zip(&self.cells[r * self.width..(r + 1) * self.width])
            {
                *o = match c {
                    c if c < 0 => UNKNOWN,
                    c if c as f64 / 100.0 > OCCUPIED_THRESH => OCCUPIED,
                    c if (c as f64 / 100.0) < FREE_THRESH => FREE,
                    _ => UNKNOWN,
                };
            }
            f.write_all(&row).map_err(|e| f.error(e))?;
        }
        let yaml_path = pgm.with_extension("yaml");
        let yaml = format!(
            "image: {name}\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0]\nnegate: 0\noccupied_thresh: {OCCUPIED_THRESH}\nfree_thresh: {FREE_THRESH}\n",
            self.resolution, self.origin.0, self.origin.1
        );
        let mut y = AtomicFile::create(&yaml_path)?;
        y.write_all(yaml.as_bytes()).map_err(|e| y.error(e))?;
        f.commit()?;
        y.commit()?;
        Ok(yaml_path)
    }
}
