//! Line maps out as MCAP with Foxglove's well-known schemas in their JSON variant
//! (message encoding `json`, schema encoding `jsonschema`), so a file opens in Foxglove
//! with no set-up. Topics (see `docs/formats.md`, "Foxglove MCAP output"):
//!
//! | topic        | schema                   | frame                      |
//! |--------------|--------------------------|----------------------------|
//! | `/scan`      | `foxglove.LaserScan`     | the sensor frame           |
//! | `/lines`     | `foxglove.SceneUpdate`   | the sensor frame           |
//! | `/tf`        | `foxglove.FrameTransform`| `world` → sensor           |
//! | `/pose`      | `foxglove.PoseInFrame`   | `world`                    |
//! | `/map/lines` | `foxglove.SceneUpdate`   | `world`                    |
//!
//! Lines are one `LINE_LIST` primitive per scan (two points per segment, z = 0).
//! `foxglove.LaserScan` has no range limits nor increment, so each message also carries
//! `angle_increment`, `range_min` and `range_max` (extra fields Foxglove ignores) for
//! [`crate::McapReader`] to rebuild the exact geometry. JSON has no NaN or infinity:
//! a non-finite range is written `null` and read back as NaN (both "no return" by
//! the ROS rules, SPEC §2).
use crate::atomic::AtomicFile;
use crate::error::{ReadErrorKind, WriteError};
use crate::log::LogScan;
use glm_extract::{LineMap, Scan, ScanGeometry};
use glm_fit::{Point2, Pose2};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Schema name of Foxglove laser scans.
pub const FOXGLOVE_LASER_SCAN: &str = "foxglove.LaserScan";
const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
const FRAME_TRANSFORM: &str = "foxglove.FrameTransform";
const POSE_IN_FRAME: &str = "foxglove.PoseInFrame";
/// The world frame of poses and map lines.
pub const WORLD_FRAME: &str = "world";
/// The sensor frame used when the log names none.
pub const DEFAULT_SENSOR_FRAME: &str = "laser";
/// `LinePrimitive.type` of a line list (pairs of points).
const LINE_LIST: u8 = 2;
/// Log time step of scans without a timestamp, nanoseconds.
const UNTIMED_STEP_NS: u64 = 100_000_000;

const TIME: &str = r#"{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}}"#;
const VEC3: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}}"#;
const QUAT: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}"#;
const COLOR: &str = r#"{"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}}"#;

fn pose_schema() -> String {
    format!(r#"{{"type":"object","properties":{{"position":{VEC3},"orientation":{QUAT}}}}}"#)
}

/// The JSON schema text of one of the Foxglove schemas written here.
fn schema_text(name: &str) -> String {
    let pose = pose_schema();
    match name {
        FOXGLOVE_LASER_SCAN => format!(
            r#"{{"title":"foxglove.LaserScan","type":"object","properties":{{"timestamp":{TIME},"frame_id":{{"type":"string"}},"pose":{pose},"start_angle":{{"type":"number"}},"end_angle":{{"type":"number"}},"ranges":{{"type":"array","items":{{"type":"number"}}}},"intensities":{{"type":"array","items":{{"type":"number"}}}}}}}}"#
        ),
        SCENE_UPDATE => format!(
            r#"{{"title":"foxglove.SceneUpdate","type":"object","properties":{{"deletions":{{"type":"array","items":{{"type":"object"}}}},"entities":{{"type":"array","items":{{"type":"object","properties":{{"timestamp":{TIME},"frame_id":{{"type":"string"}},"id":{{"type":"string"}},"lifetime":{TIME},"frame_locked":{{"type":"boolean"}},"metadata":{{"type":"array"}},"arrows":{{"type":"array"}},"cubes":{{"type":"array"}},"spheres":{{"type":"array"}},"cylinders":{{"type":"array"}},"triangles":{{"type":"array"}},"texts":{{"type":"array"}},"models":{{"type":"array"}},"lines":{{"type":"array","items":{{"type":"object","properties":{{"type":{{"type":"integer","enum":[0,1,2]}},"pose":{pose},"thickness":{{"type":"number"}},"scale_invariant":{{"type":"boolean"}},"points":{{"type":"array","items":{VEC3}}},"color":{COLOR},"colors":{{"type":"array","items":{COLOR}}},"indices":{{"type":"array","items":{{"type":"integer"}}}}}}}}}}}}}}}}}}}}"#
        ),
        FRAME_TRANSFORM => format!(
            r#"{{"title":"foxglove.FrameTransform","type":"object","properties":{{"timestamp":{TIME},"parent_frame_id":{{"type":"string"}},"child_frame_id":{{"type":"string"}},"translation":{VEC3},"rotation":{QUAT}}}}}"#
        ),
        _ => format!(
            r#"{{"title":"foxglove.PoseInFrame","type":"object","properties":{{"timestamp":{TIME},"frame_id":{{"type":"string"}},"pose":{pose}}}}}"#
        ),
    }
}

/// `google.protobuf.Timestamp` as Foxglove's JSON has it.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
struct Time {
    sec: u32,
    nsec: u32,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
struct Vec3 {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
struct Quat {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
struct Pose {
    position: Vec3,
    orientation: Quat,
}

impl Pose {
    /// A planar pose: a rotation of θ about z.
    fn planar(p: Pose2) -> Pose {
        let h = 0.5 * p.theta();
        Pose {
            position: Vec3 {
                x: p.x(),
                y: p.y(),
                z: 0.0,
            },
            orientation: Quat {
                x: 0.0,
                y: 0.0,
                z: h.sin(),
                w: h.cos(),
            },
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

/// `foxglove.LaserScan` plus the geometry fields it lacks.
#[derive(Debug, Serialize, Deserialize)]
struct LaserScanJson {
    timestamp: Time,
    frame_id: String,
    pose: Pose,
    start_angle: f64,
    end_angle: f64,
    ranges: Vec<Option<f64>>,
    intensities: Vec<f64>,
    #[serde(default)]
    angle_increment: Option<f64>,
    #[serde(default)]
    range_min: Option<f64>,
    #[serde(default)]
    range_max: Option<f64>,
}

#[derive(Debug, Serialize, Deserialize)]
struct LinePrimitive {
    #[serde(rename = "type")]
    kind: u8,
    pose: Pose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Vec3>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
}

#[derive(Debug, Serialize, Deserialize)]
struct SceneEntity {
    timestamp: Time,
    frame_id: String,
    id: String,
    lifetime: Time,
    frame_locked: bool,
    // The primitive kinds not used here, written empty so that every field of the
    // schema is present.
    #[serde(default)]
    metadata: Vec<serde_json::Value>,
    #[serde(default)]
    arrows: Vec<serde_json::Value>,
    #[serde(default)]
    cubes: Vec<serde_json::Value>,
    #[serde(default)]
    spheres: Vec<serde_json::Value>,
    #[serde(default)]
    cylinders: Vec<serde_json::Value>,
    #[serde(default)]
    lines: Vec<LinePrimitive>,
    #[serde(default)]
    triangles: Vec<serde_json::Value>,
    #[serde(default)]
    texts: Vec<serde_json::Value>,
    #[serde(default)]
    models: Vec<serde_json::Value>,
}

#[derive(Debug, Serialize, Deserialize)]
struct SceneUpdate {
    deletions: Vec<serde_json::Value>,
    entities: Vec<SceneEntity>,
}

#[derive(Serialize)]
struct FrameTransform<'a> {
    timestamp: Time,
    parent_frame_id: &'a str,
    child_frame_id: &'a str,
    translation: Vec3,
    rotation: Quat,
}

#[derive(Serialize)]
struct PoseInFrame<'a> {
    timestamp: Time,
    frame_id: &'a str,
    pose: Pose,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn time_of(t_ns: u64) -> Time {
    Time {
        sec: (t_ns / 1_000_000_000) as u32,
        nsec: (t_ns % 1_000_000_000) as u32,
    }
}

/// Streams scans, their line maps, poses and a world line map into an MCAP file
/// with Foxglove schemas (JSON), atomically (see [`AtomicFile`]).
///
/// ```
/// use glm_extract::{LineMap, Scan, ScanGeometry};
/// use glm_io::{FoxgloveMcapWriter, LogScan, McapReader};
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-fox-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("lines.mcap");
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![2.0; 361]).unwrap();
/// let mut w = FoxgloveMcapWriter::create(&path).unwrap();
/// w.write_scan(&LogScan::new(0, scan), Some(&LineMap::new()), None).unwrap();
/// w.finish().unwrap();
/// assert_eq!(McapReader::open(&path, None).unwrap().count(), 1);
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub struct FoxgloveMcapWriter {
    out: mcap::Writer<AtomicFile>,
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
    last_ns: u64,
}

impl FoxgloveMcapWriter {
    /// Starts writing `path` (its directory must exist).
    pub fn create(path: &Path) -> Result<FoxgloveMcapWriter, WriteError> {
        let file = AtomicFile::create(path)?;
        let out = mcap::Writer::new(file).map_err(|e| mcap_err(path, e))?;
        Ok(FoxgloveMcapWriter {
            out,
            channels: BTreeMap::new(),
            sequence: 0,
            last_ns: 0,
        })
    }

    fn channel(&mut self, topic: &'static str, schema: &'static str) -> Result<u16, WriteError> {
        if let Some(&id) = self.channels.get(topic) {
            return Ok(id);
        }
        let text = schema_text(schema);
        let s = self
            .out
            .add_schema(schema, "jsonschema", text.as_bytes())
            .map_err(other)?;
        let id = self
            .out
            .add_channel(s, topic, "json", &BTreeMap::new())
            .map_err(other)?;
        self.channels.insert(topic, id);
        Ok(id)
    }

    fn message(
        &mut self,
        topic: &'static str,
        schema: &'static str,
        t_ns: u64,
        body: &impl Serialize,
    ) -> Result<(), WriteError> {
        let channel_id = self.channel(topic, schema)?;
        let data = serde_json::to_vec(body).map_err(|e| WriteError::Invalid(e.to_string()))?;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.sequence = self.sequence.wrapping_add(1);
        self.out
            .write_to_known_channel(&header, &data)
            .map_err(other)
    }

    /// Log time of a scan: its timestamp, else 100 ms after the previous message.
    fn time_ns(&mut self, s: &LogScan) -> u64 {
        let t = match s.timestamp {
            Some(t) if t.is_finite() && t >= 0.0 => {
                let (sec, nsec) = s.ros_stamp();
                sec as u64 * 1_000_000_000 + nsec as u64
            }
            _ => s.index as u64 * UNTIMED_STEP_NS,
        };
        self.last_ns = self.last_ns.max(t);
        t
    }

    /// Writes a scan on `/scan`; its lines (sensor frame) on `/lines` when given; and
    /// with `world_from_sensor` (else the scan's own pose, if any) the transform on
    /// `/tf` and the pose on `/pose`.
    pub fn write_scan(
        &mut self,
        s: &LogScan,
        lines: Option<&LineMap>,
        world_from_sensor: Option<Pose2>,
    ) -> Result<(), WriteError> {
        let t_ns = self.time_ns(s);
        let stamp = time_of(t_ns);
        let frame = s.frame_id.as_deref().unwrap_or(DEFAULT_SENSOR_FRAME);
        let g = s.scan.geometry();
        let msg = LaserScanJson {
            timestamp: stamp,
            frame_id: frame.to_string(),
            pose: Pose::planar(Pose2::identity()),
            start_angle: g.angle_min,
            end_angle: s.ros_angle_max(),
            ranges: s.scan.ranges().iter().map(|&r| finite(r)).collect(),
            intensities: s
                .scan
                .intensities()
                .map(<[f64]>::to_vec)
                .unwrap_or_default(),
            angle_increment: Some(g.angle_increment),
            range_min: finite(g.range_min),
            range_max: finite(g.range_max),
        };
        self.message("/scan", FOXGLOVE_LASER_SCAN, t_ns, &msg)?;
        if let Some(map) = lines {
            let update = scene_update(stamp, frame, "lines", map.segments());
            self.message("/lines", SCENE_UPDATE, t_ns, &update)?;
        }
        if let Some(p) = world_from_sensor.or(s.pose) {
            let pose = Pose::planar(p);
            let tf = FrameTransform {
                timestamp: stamp,
                parent_frame_id: WORLD_FRAME,
                child_frame_id: frame,
                translation: pose.position,
                rotation: pose.orientation,
            };
            self.message("/tf", FRAME_TRANSFORM, t_ns, &tf)?;
            let pif = PoseInFrame {
                timestamp: stamp,
                frame_id: WORLD_FRAME,
                pose,
            };
            self.message("/pose", POSE_IN_FRAME, t_ns, &pif)?;
        }
        Ok(())
    }

    /// Writes world-frame segments (a global line map) on `/map/lines`, stamped with
    /// the latest scan time written so far.
    pub fn write_world_lines(
        &mut self,
        segments: impl IntoIterator<Item = (Point2, Point2)>,
    ) -> Result<(), WriteError> {
        let t_ns = self.last_ns;
        let update = scene_update(time_of(t_ns), WORLD_FRAME, "map", segments);
        self.message("/map/lines", SCENE_UPDATE, t_ns, &update)
    }

    /// Writes the MCAP summary and renames the file into place.
    pub fn finish(mut self) -> Result<(), WriteError> {
        self.out.finish().map_err(other)?;
        self.out.into_inner().commit()
    }
}

fn scene_update(
    stamp: Time,
    frame: &str,
    id: &str,
    segments: impl IntoIterator<Item = (Point2, Point2)>,
) -> SceneUpdate {
    let points = segments
        .into_iter()
        .flat_map(|(a, b)| [a, b])
        .map(|p| Vec3 {
            x: p.x,
            y: p.y,
            z: 0.0,
        })
        .collect();
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![SceneEntity {
            timestamp: stamp,
            frame_id: frame.to_string(),
            id: id.to_string(),
            lifetime: Time::default(),
            frame_locked: true,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
            lines: vec![LinePrimitive {
                kind: LINE_LIST,
                pose: Pose::planar(Pose2::identity()),
                thickness: 0.03,
                scale_invariant: false,
                points,
                color: Color {
                    r: 0.0,
                    g: 0.45,
                    b: 0.85,
                    a: 1.0,
                },
                colors: Vec::new(),
                indices: Vec::new(),
            }],
        }],
    }
}

/// The segments of the `LINE_LIST` primitives of a `foxglove.SceneUpdate` JSON
/// message, in the entity's frame.
///
/// ```
/// let json = br#"{"deletions":[],"entities":[{"timestamp":{"sec":0,"nsec":0},"frame_id":"laser","id":"lines","lifetime":{"sec":0,"nsec":0},"frame_locked":true,"lines":[{"type":2,"pose":{"position":{"x":0,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}},"thickness":0.03,"scale_invariant":false,"points":[{"x":1,"y":0,"z":0},{"x":1,"y":1,"z":0}],"color":{"r":0,"g":0,"b":1,"a":1},"colors":[],"indices":[]}]}]}"#;
/// let segs = glm_io::scene_update_segments(json).unwrap();
/// assert_eq!(segs.len(), 1);
/// assert_eq!((segs[0].1.x, segs[0].1.y), (1.0, 1.0));
/// ```
pub fn scene_update_segments(json: &[u8]) -> Result<Vec<(Point2, Point2)>, String> {
    let u: SceneUpdate = serde_json::from_slice(json).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for line in u.entities.iter().flat_map(|e| &e.lines) {
        if line.kind != LINE_LIST {
            continue;
        }
        out.extend(
            line.points
                .chunks_exact(2)
                .map(|p| (Point2::new(p[0].x, p[0].y), Point2::new(p[1].x, p[1].y))),
        );
    }
    Ok(out)
}

/// Decodes a `foxglove.LaserScan` JSON message written by [`FoxgloveMcapWriter`] (or
/// any, then with increment `(end − start)/(n − 1)` and ranges `[0, ∞)`).
pub(crate) fn laser_scan_from_json(
    index: usize,
    data: &[u8],
    fallback_time_ns: u64,
) -> Result<LogScan, ReadErrorKind> {
    let m: LaserScanJson = serde_json::from_slice(data)
        .map_err(|e| ReadErrorKind::Syntax(format!("foxglove.LaserScan JSON: {e}")))?;
    let n = m.ranges.len();
    let increment = m.angle_increment.unwrap_or(if n > 1 {
        (m.end_angle - m.start_angle) / (n - 1) as f64
    } else {
        0.0
    });
    let geometry = ScanGeometry {
        angle_min: m.start_angle,
        angle_increment: increment,
        range_min: m.range_min.unwrap_or(0.0),
        range_max: m.range_max.unwrap_or(f64::INFINITY),
    };
    let ranges: Vec<f64> = m.ranges.iter().map(|r| r.unwrap_or(f64::NAN)).collect();
    let scan = if !m.intensities.is_empty() && m.intensities.len() == n {
        Scan::with_intensities(geometry, ranges, m.intensities)?
    } else {
        Scan::new(geometry, ranges)?
    };
    let t = m.timestamp;
    let timestamp = if t.sec != 0 || t.nsec != 0 {
        t.sec as f64 + t.nsec as f64 * 1e-9
    } else {
        fallback_time_ns as f64 * 1e-9
    };
    let mut s = LogScan::new(index, scan);
    s.timestamp = Some(timestamp);
    s.frame_id = (!m.frame_id.is_empty()).then_some(m.frame_id);
    Ok(s)
}

fn other(e: mcap::McapError) -> WriteError {
    WriteError::Invalid(format!("MCAP: {e}"))
}

fn mcap_err(path: &Path, e: mcap::McapError) -> WriteError {
    WriteError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}
