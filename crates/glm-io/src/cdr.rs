//! `sensor_msgs/msg/LaserScan` in CDR (the ROS 2 wire format of rosbag2 and MCAP).
//!
//! Layout: a 4-byte encapsulation header (`00 00` big-endian or `00 01` little-endian
//! plain CDR, then two option bytes), then the message with every primitive aligned to
//! its size, counted from the first byte after the header:
//! `std_msgs/Header` (`int32 sec`, `uint32 nanosec`, `string frame_id` as a `uint32`
//! length that counts the trailing NUL, then the bytes), seven `float32` (`angle_min`,
//! `angle_max`, `angle_increment`, `time_increment`, `scan_time`, `range_min`,
//! `range_max`), then `float32[] ranges` and `float32[] intensities`, each a `uint32`
//! count and the values.
use crate::log::MAX_BEAMS;

/// A decoded `sensor_msgs/msg/LaserScan` (field names and units as in ROS: radians,
/// seconds, metres).
///
/// ```
/// use glm_io::LaserScanMsg;
/// let msg = LaserScanMsg { frame_id: "laser".into(), ranges: vec![1.0, 2.0], ..LaserScanMsg::default() };
/// let bytes = msg.to_cdr();
/// assert_eq!(LaserScanMsg::from_cdr(&bytes).unwrap(), msg);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LaserScanMsg {
    /// `header.stamp.sec`.
    pub stamp_sec: i32,
    /// `header.stamp.nanosec`.
    pub stamp_nanosec: u32,
    /// `header.frame_id`.
    pub frame_id: String,
    /// Start angle of the scan, radians.
    pub angle_min: f32,
    /// End angle of the scan, radians.
    pub angle_max: f32,
    /// Angular distance between measurements, radians.
    pub angle_increment: f32,
    /// Time between measurements, seconds.
    pub time_increment: f32,
    /// Time between scans, seconds.
    pub scan_time: f32,
    /// Minimum range value, metres.
    pub range_min: f32,
    /// Maximum range value, metres.
    pub range_max: f32,
    /// Range data, metres.
    pub ranges: Vec<f32>,
    /// Intensity data (device-specific units); may be empty.
    pub intensities: Vec<f32>,
}

impl LaserScanMsg {
    /// The header stamp in seconds.
    ///
    /// ```
    /// let m = glm_io::LaserScanMsg { stamp_sec: 2, stamp_nanosec: 500_000_000, ..Default::default() };
    /// assert_eq!(m.stamp(), 2.5);
    /// ```
    pub fn stamp(&self) -> f64 {
        self.stamp_sec as f64 + self.stamp_nanosec as f64 * 1e-9
    }

    /// Decodes a CDR payload (with its encapsulation header). Errors say what and at
    /// which byte of the payload.
    pub fn from_cdr(bytes: &[u8]) -> Result<LaserScanMsg, String> {
        if bytes.len() < 4 {
            return Err(format!(
                "{} bytes, shorter than the encapsulation header",
                bytes.len()
            ));
        }
        let little = match (bytes[0], bytes[1]) {
            (0, 0) => false,
            (0, 1) => true,
            (a, b) => {
                return Err(format!(
                    "unsupported encapsulation {a:02x} {b:02x} (only plain CDR 00 00 / 00 01)"
                ));
            }
        };
        let mut c = Cursor {
            data: &bytes[4..],
            pos: 0,
            little,
        };
        let stamp_sec = c.u32("header.stamp.sec")? as i32;
        let stamp_nanosec = c.u32("header.stamp.nanosec")?;
        let frame_id = c.string("header.frame_id")?;
        let mut f = [0f32; 7];
        const NAMES: [&str; 7] = [
            "angle_min",
            "angle_max",
            "angle_increment",
            "time_increment",
            "scan_time",
            "range_min",
            "range_max",
        ];
        for (v, name) in f.iter_mut().zip(NAMES) {
            *v = c.f32(name)?;
        }
        let ranges = c.f32_seq("ranges")?;
        let intensities = c.f32_seq("intensities")?;
        Ok(LaserScanMsg {
            stamp_sec,
            stamp_nanosec,
            frame_id,
            angle_min: f[0],
            angle_max: f[1],
            angle_increment: f[2],
            time_increment: f[3],
            scan_time: f[4],
            range_min: f[5],
            range_max: f[6],
            ranges,
            intensities,
        })
    }

    /// Encodes as little-endian plain CDR with its encapsulation header.
    pub fn to_cdr(&self) -> Vec<u8> {
        let mut out = vec![0u8, 1, 0, 0];
        let body_start = out.len();
        let align = |out: &mut Vec<u8>| {
            while !(out.len() - body_start).is_multiple_of(4) {
                out.push(0);
            }
        };
        out.extend_from_slice(&self.stamp_sec.to_le_bytes());
        out.extend_from_slice(&self.stamp_nanosec.to_le_bytes());
        out.extend_from_slice(&(self.frame_id.len() as u32 + 1).to_le_bytes());
        out.extend_from_slice(self.frame_id.as_bytes());
        out.push(0);
        align(&mut out);
        for v in [
            self.angle_min,
            self.angle_max,
            self.angle_increment,
            self.time_increment,
            self.scan_time,
            self.range_min,
            self.range_max,
        ] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for seq in [&self.ranges, &self.intensities] {
            out.extend_from_slice(&(seq.len() as u32).to_le_bytes());
            for v in seq {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        out
    }
}

/// A reading position in a CDR payload body (after the encapsulation header).
pub(crate) struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
    little: bool,
}

impl<'a> Cursor<'a> {
    /// A cursor after the encapsulation header of `bytes` (plain CDR, either order).
    pub(crate) fn after_header(bytes: &'a [u8]) -> Result<Cursor<'a>, String> {
        match bytes {
            [0, b @ (0 | 1), _, _, ..] => Ok(Cursor {
                data: &bytes[4..],
                pos: 0,
                little: *b == 1,
            }),
            [a, b, _, _, ..] => Err(format!(
                "unsupported encapsulation {a:02x} {b:02x} (only plain CDR 00 00 / 00 01)"
            )),
            _ => Err(format!(
                "{} bytes, shorter than the encapsulation header",
                bytes.len()
            )),
        }
    }

    /// A `float64` (8-byte aligned).
    pub(crate) fn f64(&mut self, what: &str) -> Result<f64, String> {
        let little = self.little;
        let b: [u8; 8] = self
            .take(8, 8, what)?
            .try_into()
            .map_err(|_| what.to_string())?;
        Ok(f64::from_bits(if little {
            u64::from_le_bytes(b)
        } else {
            u64::from_be_bytes(b)
        }))
    }

    /// A `uint8`/`bool`.
    pub(crate) fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, 1, what)?[0])
    }

    /// A sequence length, refused beyond `limit` elements.
    pub(crate) fn len(&mut self, what: &str, limit: usize) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        if n > limit {
            return Err(format!(
                "{what}: {n} elements, more than the limit of {limit}"
            ));
        }
        Ok(n)
    }

    /// Skips a `uint8[]`.
    pub(crate) fn skip_bytes(&mut self, what: &str) -> Result<(), String> {
        let n = self.u32(what)? as usize;
        self.take(n, 1, what).map(|_| ())
    }

    pub(crate) fn take(&mut self, n: usize, align: usize, what: &str) -> Result<&[u8], String> {
        let start = self.pos.div_ceil(align) * align;
        let end = start
            .checked_add(n)
            .filter(|&e| e <= self.data.len())
            .ok_or_else(|| {
                format!(
                    "{what}: needs {n} bytes at payload byte {}, only {} left",
                    start + 4,
                    self.data.len().saturating_sub(start)
                )
            })?;
        self.pos = end;
        Ok(&self.data[start..end])
    }

    pub(crate) fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b: [u8; 4] = self
            .take(4, 4, what)?
            .try_into()
            .map_err(|_| what.to_string())?;
        Ok(word(b, self.little))
    }

    pub(crate) fn f32(&mut self, what: &str) -> Result<f32, String> {
        self.u32(what).map(f32::from_bits)
    }

    pub(crate) fn string(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        let bytes = self.take(n, 1, what)?;
        let bytes = bytes.strip_suffix(&[0]).unwrap_or(bytes);
        String::from_utf8(bytes.to_vec()).map_err(|_| format!("{what}: not UTF-8"))
    }

    fn f32_seq(&mut self, what: &str) -> Result<Vec<f32>, String> {
        let n = self.u32(what)? as usize;
        if n > MAX_BEAMS {
            return Err(format!(
                "{what}: {n} values, more than the limit of {MAX_BEAMS}"
            ));
        }
        let little = self.little;
        let bytes = self.take(n * 4, 4, what)?;
        Ok(bytes
            .chunks_exact(4)
            .map(|c| f32::from_bits(word([c[0], c[1], c[2], c[3]], little)))
            .collect())
    }
}

/// Four payload bytes as a `uint32` in the payload's byte order.
fn word(b: [u8; 4], little: bool) -> u32 {
    if little {
        u32::from_le_bytes(b)
    } else {
        u32::from_be_bytes(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncated_payloads_are_errors_not_panics() {
        let msg = LaserScanMsg {
            frame_id: "base_scan".into(),
            ranges: vec![1.5; 7],
            intensities: vec![3.0; 7],
            ..Default::default()
        };
        let bytes = msg.to_cdr();
        for n in 0..bytes.len() {
            assert!(LaserScanMsg::from_cdr(&bytes[..n]).is_err(), "prefix {n}");
        }
        assert_eq!(LaserScanMsg::from_cdr(&bytes).unwrap(), msg);
    }

    #[test]
    fn big_endian_is_decoded() {
        // Header 00 00, sec = 1, nanosec = 2, frame_id "" (length 1, NUL), 7 floats, 1 range.
        let mut b = vec![0u8, 0, 0, 0];
        b.extend_from_slice(&1u32.to_be_bytes());
        b.extend_from_slice(&2u32.to_be_bytes());
        b.extend_from_slice(&1u32.to_be_bytes());
        b.extend_from_slice(&[0, 0, 0, 0]); // NUL + 3 padding
        for v in [0.0f32, 1.0, 0.5, 0.0, 0.1, 0.05, 10.0] {
            b.extend_from_slice(&v.to_be_bytes());
        }
        b.extend_from_slice(&1u32.to_be_bytes());
        b.extend_from_slice(&2.5f32.to_be_bytes());
        b.extend_from_slice(&0u32.to_be_bytes());
        let m = LaserScanMsg::from_cdr(&b).unwrap();
        assert_eq!((m.stamp_sec, m.stamp_nanosec, m.range_max), (1, 2, 10.0));
        assert_eq!(m.ranges, vec![2.5]);
    }

    #[test]
    fn absurd_sequence_length_is_rejected() {
        let mut b = LaserScanMsg::default().to_cdr();
        let n = b.len();
        // ranges count sits 8 bytes before the end (ranges count, intensities count).
        b[n - 8..n - 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(LaserScanMsg::from_cdr(&b).unwrap_err().contains("limit"));
    }
}
