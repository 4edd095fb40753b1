//! `visualization_msgs/msg/MarkerArray` holding one `LINE_LIST` marker, in CDR: the
//! line map of a scan for RViz (see `docs/formats.md`, "ROS 2 bag output").
//!
//! Layout (ROS 2 Humble and later, where `Marker` has the texture and mesh-file
//! fields): a `uint32` marker count, then per marker `std_msgs/Header`, `string ns`,
//! `int32 id`, `int32 type`, `int32 action`, `geometry_msgs/Pose` (7 `float64`),
//! `geometry_msgs/Vector3 scale` (3 `float64`), `std_msgs/ColorRGBA` (4 `float32`),
//! `builtin_interfaces/Duration lifetime`, `bool frame_locked`, `geometry_msgs/Point[]
//! points`, `std_msgs/ColorRGBA[] colors`, `string texture_resource`,
//! `sensor_msgs/CompressedImage texture` (header, `string format`, `uint8[] data`),
//! `UVCoordinate[] uv_coordinates`, `string text`, `string mesh_resource`,
//! `MeshFile mesh_file` (`string filename`, `uint8[] data`), `bool
//! mesh_use_embedded_materials`. Every primitive is aligned to its size from the first
//! byte after the encapsulation header (`float64` to 8).
use crate::cdr::Cursor;
use glm_fit::Point2;

/// The ROS 2 type name of marker arrays.
///
/// ```
/// assert_eq!(glm_io::MARKER_ARRAY_TYPE, "visualization_msgs/msg/MarkerArray");
/// ```
pub const MARKER_ARRAY_TYPE: &str = "visualization_msgs/msg/MarkerArray";
/// `Marker.type` of a line list.
const LINE_LIST: i32 = 5;
/// Points of one marker at most (two per segment).
const MAX_POINTS: usize = 1 << 20;

/// A `MarkerArray` of one `LINE_LIST` marker: segments in `frame_id` at a stamp.
///
/// ```
/// use glm_fit::Point2;
/// let m = glm_io::LineListMarker {
///     stamp_sec: 3, stamp_nanosec: 5, frame_id: "laser".into(), ns: "glm_lines".into(), id: 0,
///     width: 0.03, color: [0.0, 0.45, 0.85, 1.0],
///     segments: vec![(Point2::new(1.0, 0.0), Point2::new(1.0, 2.0))],
/// };
/// assert_eq!(glm_io::LineListMarker::from_cdr(&m.to_cdr()).unwrap(), m);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LineListMarker {
    /// `header.stamp.sec`.
    pub stamp_sec: i32,
    /// `header.stamp.nanosec`.
    pub stamp_nanosec: u32,
    /// `header.frame_id`: the frame of the segments.
    pub frame_id: String,
    /// Marker namespace.
    pub ns: String,
    /// Marker id (a new message with the same `ns` and `id` replaces the marker).
    pub id: i32,
    /// Line width (`scale.x`), metres.
    pub width: f64,
    /// RGBA in [0, 1].
    pub color: [f32; 4],
    /// The segments (z = 0), metres.
    pub segments: Vec<(Point2, Point2)>,
}

/// Appends CDR primitives, aligned from the first byte after the 4-byte header.
struct Writer(Vec<u8>);

impl Writer {
    fn align(&mut self, n: usize) {
        while !(self.0.len() - 4).is_multiple_of(n) {
            self.0.push(0);
        }
    }
    fn u32(&mut self, v: u32) {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.u32(v as u32);
    }
    fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }
    fn f64(&mut self, v: f64) {
        self.align(8);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.0.extend_from_slice(s.as_bytes());
        self.0.push(0);
    }
    fn header(&mut self, sec: i32, nanosec: u32, frame: &str) {
        self.i32(sec);
        self.u32(nanosec);
        self.string(frame);
    }
}

impl LineListMarker {
    /// Encodes as a one-marker `MarkerArray` in little-endian plain CDR.
    pub fn to_cdr(&self) -> Vec<u8> {
        let mut w = Writer(vec![0, 1, 0, 0]);
        w.u32(1); // markers
        w.header(self.stamp_sec, self.stamp_nanosec, &self.frame_id);
        w.string(&self.ns);
        w.i32(self.id);
        w.i32(LINE_LIST);
        w.i32(0); // ADD (replaces a marker of the same ns and id)
        for v in [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0] {
            w.f64(v); // pose: identity
        }
        for v in [self.width, 0.0, 0.0] {
            w.f64(v); // scale: x is the line width
        }
        for v in self.color {
            w.f32(v);
        }
        w.i32(0); // lifetime: forever
        w.u32(0);
        w.u8(0); // frame_locked
        w.u32(2 * self.segments.len() as u32);
        for p in self.segments.iter().flat_map(|(a, b)| [a, b]) {
            w.f64(p.x);
            w.f64(p.y);
            w.f64(0.0);
        }
        w.u32(0); // colors
        w.string(""); // texture_resource
        w.header(0, 0, ""); // texture
        w.string("");
        w.u32(0);
        w.u32(0); // uv_coordinates
        w.string(""); // text
        w.string(""); // mesh_resource
        w.string(""); // mesh_file
        w.u32(0);
        w.u8(0); // mesh_use_embedded_materials
        w.0
    }

    /// Decodes the first marker of a `MarkerArray` CDR payload; errors say which field.
    /// A marker of another type than `LINE_LIST` is an error.
    pub fn from_cdr(bytes: &[u8]) -> Result<LineListMarker, String> {
        let mut c = Cursor::after_header(bytes)?;
        if c.len("markers", 1 << 16)? == 0 {
            return Err("markers: empty MarkerArray".into());
        }
        let stamp_sec = c.u32("header.stamp.sec")? as i32;
        let stamp_nanosec = c.u32("header.stamp.nanosec")?;
        let frame_id = c.string("header.frame_id")?;
        let ns = c.string("ns")?;
        let id = c.u32("id")? as i32;
        let kind = c.u32("type")? as i32;
        if kind != LINE_LIST {
            return Err(format!("type: {kind}, not LINE_LIST ({LINE_LIST})"));
        }
        c.u32("action")?;
        for _ in 0..7 {
            c.f64("pose")?;
        }
        let width = c.f64("scale.x")?;
        c.f64("scale.y")?;
        c.f64("scale.z")?;
        let mut color = [0f32; 4];
        for v in &mut color {
            *v = c.f32("color")?;
        }
        c.u32("lifetime.sec")?;
        c.u32("lifetime.nanosec")?;
        c.u8("frame_locked")?;
        let n = c.len("points", MAX_POINTS)?;
        if n % 2 != 0 {
            return Err(format!("points: {n}, odd for a LINE_LIST"));
        }
        let mut pts = Vec::with_capacity(n);
        for _ in 0..n {
            let (x, y) = (c.f64("points.x")?, c.f64("points.y")?);
            c.f64("points.z")?;
            pts.push(Point2::new(x, y));
        }
        // The rest is read to check the payload is whole.
        let colors = c.len("colors", MAX_POINTS)?;
        c.take(16 * colors, 4, "colors")?;
        c.string("texture_resource")?;
        c.u32("texture.header.stamp.sec")?;
        c.u32("texture.header.stamp.nanosec")?;
        c.string("texture.header.frame_id")?;
        c.string("texture.format")?;
        c.skip_bytes("texture.data")?;
        let uv = c.len("uv_coordinates", MAX_POINTS)?;
        c.take(8 * uv, 4, "uv_coordinates")?;
        c.string("text")?;
        c.string("mesh_resource")?;
        c.string("mesh_file.filename")?;
        c.skip_bytes("mesh_file.data")?;
        c.u8("mesh_use_embedded_materials")?;
        Ok(LineListMarker {
            stamp_sec,
            stamp_nanosec,
            frame_id,
            ns,
            id,
            width,
            color,
            segments: pts.chunks_exact(2).map(|p| (p[0], p[1])).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncated_payloads_are_errors_and_alignment_is_to_eight() {
        let m = LineListMarker {
            stamp_sec: 1,
            stamp_nanosec: 2,
            frame_id: "base".into(), // 5 bytes with NUL: pads to the first float64
            ns: "glm_lines".into(),
            id: 7,
            width: 0.05,
            color: [1.0, 0.0, 0.0, 1.0],
            segments: vec![(Point2::new(1.0, 2.0), Point2::new(3.0, 4.0))],
        };
        let b = m.to_cdr();
        assert_eq!(LineListMarker::from_cdr(&b).unwrap(), m);
        for n in 0..b.len() {
            assert!(LineListMarker::from_cdr(&b[..n]).is_err(), "prefix {n}");
        }
        // From the body start: count 0..4, header 4..21, ns 24..38, id/type/action
        // 40..52, pose 56..112 (8-aligned; orientation.w last), scale.x 112..120.
        assert_eq!(&b[4 + 104..4 + 112], &1f64.to_le_bytes());
        assert_eq!(&b[4 + 112..4 + 120], &0.05f64.to_le_bytes());
    }
}
