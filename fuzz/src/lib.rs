//! The fuzz targets of GLM as plain functions of a byte string, so that AFL
//! (`src/bin/*.rs`) and a replay of a saved input (`cargo run --bin replay`) run
//! exactly the same code. Each returns normally for every input; a panic, an abort or
//! a hang is a finding.
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use glm_io::{LogFormat, ReadOptions, open_log};
use std::path::PathBuf;

/// Scans read from one input at most (keeps each execution short).
const MAX_SCANS: usize = 256;

/// A per-process scratch file in RAM when /dev/shm exists.
fn scratch(name: &str) -> PathBuf {
    let base = if std::path::Path::new("/dev/shm").is_dir() {
        PathBuf::from("/dev/shm")
    } else {
        std::env::temp_dir()
    };
    base.join(format!("glm-fuzz-{}-{name}", std::process::id()))
}

/// Every reader: the first byte picks the format (0: detected; 1 + i:
/// `LogFormat::ALL[i]`, modulo 8); the rest is the file. ROS 2 bags get the rest as their sqlite
/// database beside a fixed `metadata.yaml`.
pub fn read_log(data: &[u8]) {
    let Some((&selector, body)) = data.split_first() else {
        return;
    };
    let k = selector as usize % (LogFormat::ALL.len() + 1);
    let format = k.checked_sub(1).map(|i| LogFormat::ALL[i]);
    let path = if format == Some(LogFormat::Ros2Bag) {
        let dir = scratch("bag");
        let _ = std::fs::create_dir_all(&dir);
        let _ = std::fs::write(dir.join("metadata.yaml"), BAG_METADATA);
        let _ = std::fs::write(dir.join("b_0.db3"), body);
        dir
    } else {
        let p = scratch("log");
        let _ = std::fs::write(&p, body);
        p
    };
    let options = ReadOptions {
        format,
        ..Default::default()
    };
    if let Ok(reader) = open_log(&path, &options) {
        for s in reader.take(MAX_SCANS) {
            match s {
                Ok(s) => {
                    // Everything downstream of a reader relies on these.
                    assert_eq!(s.scan.ranges().len(), s.scan.len());
                    let _ = s.to_laser_scan();
                }
                Err(e) => {
                    assert!(!e.to_string().contains('\n'), "error on two lines: {e}");
                    break;
                }
            }
        }
    }
}

/// A `metadata.yaml` naming one sqlite3 file, `b_0.db3`.
const BAG_METADATA: &str = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  duration:\n    nanoseconds: 0\n  starting_time:\n    nanoseconds_since_epoch: 0\n  message_count: 0\n  topics_with_message_count: []\n  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - b_0.db3\n  files:\n    - path: b_0.db3\n      starting_time:\n        nanoseconds_since_epoch: 0\n      duration:\n        nanoseconds: 0\n      message_count: 0\n";

/// The glm-sim JSON inputs: the first byte picks world, trajectory or laser; the rest
/// is the text.
pub fn sim_json(data: &[u8]) {
    let Some((&selector, body)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(body) else {
        return;
    };
    match selector % 3 {
        0 => {
            let _ = glm_sim::World::from_json(text);
        }
        1 => {
            if let Ok(t) = glm_sim::Trajectory::from_json(text) {
                let _ = t.start();
            }
        }
        _ => {
            if let Ok(l) = glm_sim::Laser::from_json(text) {
                let _ = l.validate();
            }
        }
    }
}

/// Reads little-endian `f32`s from `bytes` (any bit pattern: NaN, ±inf, subnormals).
fn floats(bytes: &[u8]) -> impl Iterator<Item = f64> + '_ {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
}

/// An arbitrary scan: a 16-byte geometry header (angle_min, increment, range_min,
/// range_max as f32) then ranges; `None` when the geometry is refused.
pub fn scan_from(bytes: &[u8]) -> Option<Scan> {
    if bytes.len() < 16 {
        return None;
    }
    let (head, body) = bytes.split_at(16);
    let h: Vec<f64> = floats(head).collect();
    let g = ScanGeometry {
        angle_min: h[0],
        angle_increment: h[1],
        range_min: h[2],
        range_max: h[3],
    };
    let ranges: Vec<f64> = floats(body).take(4096).collect();
    Scan::new(g, ranges).ok()
}

/// Every extractor on an arbitrary scan (first byte: which one; second: the seed).
pub fn extract(data: &[u8]) {
    if data.len() < 2 {
        return;
    }
    let names = glm_extract::names();
    let name = names[data[0] as usize % names.len()];
    let Some(scan) = scan_from(&data[2..]) else {
        return;
    };
    let Ok(e) = glm_extract::extractor(name) else {
        return;
    };
    let mut rng = glm_fit::rng_from_seed(data[1] as u64);
    let map = e.extract(&scan, &mut rng);
    assert!(map.len() <= scan.len(), "{name}: more lines than beams");
}

/// Every matcher on two arbitrary scans (first byte: which matcher; then a 2-byte
/// length of the first scan, the first scan, the second scan).
pub fn align(data: &[u8]) {
    if data.len() < 3 {
        return;
    }
    let names = glm_slam::MATCHER_NAMES;
    let name = names[data[0] as usize % names.len()];
    let split = u16::from_le_bytes([data[1], data[2]]) as usize;
    let rest = &data[3..];
    let split = split.min(rest.len());
    let (Some(a), Some(b)) = (scan_from(&rest[..split]), scan_from(&rest[split..])) else {
        return;
    };
    let (Ok(m), ka, kb) = (
        glm_slam::matcher(name),
        glm_slam::Keyframe::from_scan(&a),
        glm_slam::Keyframe::from_scan(&b),
    ) else {
        return;
    };
    let _ = m.align(&ka, &kb, Pose2::identity());
}
