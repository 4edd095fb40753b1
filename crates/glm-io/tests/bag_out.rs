//! Round trip of the ROS 2 bag writer: glm-io's bag reader reads the scans back, and
//! the `/lines` MarkerArray messages decode to the extracted segments.
use glm_extract::{LineMap, Scan, ScanGeometry};
use glm_fit::scan_rng;
use glm_io::{
    LineListMarker, LogScan, MARKER_ARRAY_TYPE, Ros2BagReader, Ros2BagWriter, bag_topics,
};

fn scans() -> Vec<LogScan> {
    let g = ScanGeometry {
        angle_min: -2.0,
        angle_increment: 0.015625,
        range_min: 0.125,
        range_max: 25.0,
    };
    (0..6)
        .map(|k| {
            let ranges: Vec<f64> = (0..256)
                .map(|i| match i % 41 {
                    0 => f64::INFINITY,
                    _ => (2.0 + 0.5 * ((i as f64) * 0.031 + k as f64).sin() / 3.0) as f32 as f64,
                })
                .collect();
            let mut s = LogScan::new(k, Scan::new(g, ranges).unwrap());
            s.timestamp = Some(1_600_000_000.5 + 0.125 * k as f64);
            s.frame_id = Some("base_scan".into());
            s
        })
        .collect()
}

#[test]
fn scans_and_markers_round_trip() {
    let dir = std::env::temp_dir().join(format!("glm-io-bag-rt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bag = dir.join("lines-bag");
    let input = scans();
    let extractor = glm_extract::extractor("iepf").unwrap();
    let maps: Vec<LineMap> = input
        .iter()
        .map(|s| extractor.extract(&s.scan, &mut scan_rng(1, extractor.name(), s.index)))
        .collect();
    assert!(maps.iter().all(|m| !m.is_empty()));
    // Written twice: the second bag replaces the first.
    for _ in 0..2 {
        let mut w = Ros2BagWriter::create(&bag).unwrap();
        for (s, m) in input.iter().zip(&maps) {
            w.write(s, Some(m)).unwrap();
        }
        w.finish().unwrap();
    }
    let entries = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(entries, 1, "no temporary directory left");

    let back: Vec<LogScan> = Ros2BagReader::open(&bag, None)
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(back.len(), input.len());
    for (a, b) in input.iter().zip(&back) {
        assert_eq!(a.scan.geometry(), b.scan.geometry());
        assert_eq!(a.scan.ranges(), b.scan.ranges());
        assert_eq!(a.timestamp, b.timestamp);
        assert_eq!(b.frame_id.as_deref(), Some("base_scan"));
    }

    let db = bag.join("lines-bag_0.db3");
    let topics = bag_topics(&db).unwrap();
    assert_eq!(topics.len(), 2);
    assert_eq!(topics[1].name, "/lines");
    assert_eq!(topics[1].type_name, MARKER_ARRAY_TYPE);
    assert_eq!(topics[1].count, 6);
    let conn = rusqlite::Connection::open(&db).unwrap();
    let mut st = conn
        .prepare("SELECT data FROM messages WHERE topic_id = 2 ORDER BY timestamp")
        .unwrap();
    let markers: Vec<LineListMarker> = st
        .query_map([], |r| r.get::<_, Vec<u8>>(0))
        .unwrap()
        .map(|d| LineListMarker::from_cdr(&d.unwrap()).unwrap())
        .collect();
    assert_eq!(markers.len(), maps.len());
    for ((m, map), s) in markers.iter().zip(&maps).zip(&input) {
        assert_eq!(m.segments, map.segments().collect::<Vec<_>>());
        assert_eq!(m.frame_id, "base_scan");
        let t = m.stamp_sec as f64 + m.stamp_nanosec as f64 * 1e-9;
        assert_eq!(Some(t), s.timestamp);
    }
    let meta = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    let parsed = glm_io::BagMetadata::parse(&meta).unwrap();
    assert_eq!(parsed.files, vec!["lines-bag_0.db3"]);
    assert_eq!(parsed.topics[0].count, 6);
    let _ = std::fs::remove_dir_all(&dir);
}
