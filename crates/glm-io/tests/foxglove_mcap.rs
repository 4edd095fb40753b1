//! Round trip of the Foxglove MCAP writer: glm-io's MCAP reader reads the scans back
//! (ranges, geometry, stamps) and the `/lines` channel decodes to the same segments.
use glm_extract::{LineMap, Scan, ScanGeometry};
use glm_fit::{Pose2, scan_rng};
use glm_io::{FoxgloveMcapWriter, LogScan, McapReader, scene_update_segments};
use std::collections::BTreeMap;

fn scans() -> Vec<LogScan> {
    let g = ScanGeometry {
        angle_min: -1.2345678901234,
        angle_increment: 0.00872664625997,
        range_min: 0.05,
        range_max: 30.0,
    };
    (0..5)
        .map(|k| {
            let ranges: Vec<f64> = (0..270)
                .map(|i| match i % 37 {
                    0 => f64::NAN,
                    _ => 2.0 + 0.5 * ((i as f64) * 0.031 + k as f64).sin() / 3.0,
                })
                .collect();
            let mut s = LogScan::new(k, Scan::new(g, ranges).unwrap());
            s.timestamp = Some(1_700_000_000.0 + 0.25 * k as f64);
            s.pose = Some(Pose2::new(0.1 * k as f64, -0.2, 0.05 * k as f64));
            s.frame_id = Some("base_laser".into());
            s
        })
        .collect()
}

#[test]
fn scans_and_lines_round_trip() {
    let dir = std::env::temp_dir().join(format!("glm-io-fox-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lines.mcap");
    let input = scans();
    let extractor = glm_extract::extractor("iepf").unwrap();
    let maps: Vec<LineMap> = input
        .iter()
        .map(|s| extractor.extract(&s.scan, &mut scan_rng(1, extractor.name(), s.index)))
        .collect();
    assert!(maps.iter().all(|m| !m.is_empty()));
    let mut w = FoxgloveMcapWriter::create(&path).unwrap();
    for (s, m) in input.iter().zip(&maps) {
        w.write_scan(s, Some(m), None).unwrap();
    }
    w.write_world_lines(maps[0].segments()).unwrap();
    w.finish().unwrap();

    let back: Vec<LogScan> = McapReader::open(&path, None)
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(back.len(), input.len());
    for (a, b) in input.iter().zip(&back) {
        assert_eq!(a.index, b.index);
        assert_eq!(a.scan.geometry(), b.scan.geometry());
        assert_eq!(a.scan.len(), b.scan.len());
        for (x, y) in a.scan.ranges().iter().zip(b.scan.ranges()) {
            assert!(x == y || (x.is_nan() && y.is_nan()), "{x} vs {y}");
        }
        assert!((a.timestamp.unwrap() - b.timestamp.unwrap()).abs() < 1e-6);
        assert_eq!(b.frame_id.as_deref(), Some("base_laser"));
    }

    // The raw channels: schemas, encodings, and the lines.
    let bytes = std::fs::read(&path).unwrap();
    let mut topics = BTreeMap::new();
    let mut lines = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(
            (
                schema.encoding.as_str(),
                m.channel.message_encoding.as_str()
            ),
            ("jsonschema", "json")
        );
        *topics
            .entry((m.channel.topic.clone(), schema.name.clone()))
            .or_insert(0) += 1;
        if m.channel.topic == "/lines" {
            lines.push(scene_update_segments(&m.data).unwrap());
        }
    }
    let count = |t: &str, s: &str| topics.get(&(t.to_string(), s.to_string())).copied();
    assert_eq!(count("/scan", "foxglove.LaserScan"), Some(5));
    assert_eq!(count("/lines", "foxglove.SceneUpdate"), Some(5));
    assert_eq!(count("/tf", "foxglove.FrameTransform"), Some(5));
    assert_eq!(count("/pose", "foxglove.PoseInFrame"), Some(5));
    assert_eq!(count("/map/lines", "foxglove.SceneUpdate"), Some(1));
    for (got, map) in lines.iter().zip(&maps) {
        let want: Vec<_> = map.segments().collect();
        assert_eq!(got, &want);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
