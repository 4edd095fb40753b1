//! Readers and writers on small files made here: round trips, ROS range semantics,
//! detection by content, and malformed inputs (errors, never panics).
// Values below are data read from files (e.g. 0.785398 in a CSM pose), not π fractions.
#![allow(clippy::approx_constant)]
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use glm_io::*;
use std::io::Write;
use std::path::{Path, PathBuf};

struct TempDir(PathBuf);
impl TempDir {
    fn new(name: &str) -> TempDir {
        let p = std::env::temp_dir().join(format!("glm-io-test-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
    fn file(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn read_all(p: &Path) -> Result<Vec<LogScan>, ReadError> {
    open_log(p, &ReadOptions::default())?.collect()
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

const CARMEN: &str = "# message formats defined: PARAM SYNC ODOM FLASER\n\
PARAM robot_front_laser_max 20 0 host 0\n\
ODOM 0.1 0.2 0.3 0 0 0 5.0 host 5.0\n\
FLASER 5 1.0 2.0 20.0 3.0 4.0 1.0 2.0 0.5 1.1 2.1 0.6 7.5 host 7.5\n\
ROBOTLASER1 0 -1.5708 3.14159 0.785398 30.0 0.01 0 5 1 2 3 4 5 0 0.5 0.5 0.1 0.4 0.4 0.1 0 0 0 0 0 9.0 host 9.0\n\
FLASER 5 1 1 1 1 1 0 0 0 0 0 0\n";

#[test]
fn carmen_records_and_geometry() {
    let d = TempDir::new("carmen");
    let p = d.file("x.log", CARMEN.as_bytes());
    let r = CarmenReader::open(&p, CarmenOptions::default()).unwrap();
    let recs: Vec<_> = r.collect::<Result<_, _>>().unwrap();
    assert_eq!(recs.len(), 4);
    assert!(matches!(
        recs[0],
        CarmenRecord::Odom {
            timestamp: Some(5.0),
            ..
        }
    ));
    let scans = read_all(&p).unwrap();
    assert_eq!(scans.len(), 3);
    let s = &scans[0];
    // PARAM robot_front_laser_max 20: the 20.0 reading is "no return".
    assert_eq!(s.scan.validity(), &[true, true, false, true, true]);
    // 5 beams (odd): step 180°/4.
    assert!((s.scan.geometry().angle_increment - 45f64.to_radians()).abs() < 1e-12);
    assert_eq!(s.pose, Some(Pose2::new(1.0, 2.0, 0.5)));
    assert_eq!(s.odometry, Some(Pose2::new(1.1, 2.1, 0.6)));
    assert_eq!(s.timestamp, Some(7.5));
    // ROBOTLASER1 states its own geometry and maximum.
    let rl = &scans[1];
    assert_eq!(rl.scan.geometry().range_max, 30.0);
    assert!((rl.scan.angle(4) - (-1.5708 + 4.0 * 0.785398)).abs() < 1e-12);
    assert_eq!(rl.pose, Some(Pose2::new(0.5, 0.5, 0.1)));
    assert_eq!(rl.timestamp, Some(9.0));
    // A FLASER without its trailer still reads.
    assert_eq!(scans[2].timestamp, None);
    // Gzipped, detected by content whatever the name.
    let gz = d.file("x.txt", &gzip(CARMEN.as_bytes()));
    assert_eq!(detect_format(&gz).unwrap(), LogFormat::Carmen);
    let again = read_all(&gz).unwrap();
    assert_eq!(again.len(), scans.len());
    for (a, b) in again.iter().zip(&scans) {
        assert_eq!(
            (a.scan.ranges(), a.pose, a.timestamp),
            (b.scan.ranges(), b.pose, b.timestamp)
        );
    }
}

#[test]
fn flaser_step_override() {
    let d = TempDir::new("flaser-step");
    let line = format!(
        "FLASER 180 {} 0 0 0 0 0 0 1 h 1\n",
        vec!["1.0"; 180].join(" ")
    );
    let p = d.file("a.log", line.as_bytes());
    let mut o = ReadOptions::default();
    let def = read_all(&p).unwrap();
    assert!((def[0].scan.geometry().angle_increment - std::f64::consts::PI / 180.0).abs() < 1e-15);
    o.carmen.step = FlaserStep::FovOverNMinus1;
    let alt: Vec<_> = open_log(&p, &o).unwrap().collect::<Result<_, _>>().unwrap();
    assert!((alt[0].scan.angle(179) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn malformed_carmen_inputs_are_errors() {
    let d = TempDir::new("carmen-bad");
    // Wrong beam count: declares 5, gives 3.
    let p = d.file("a.log", b"FLASER 5 1 2 3 0 0 0 0 0 0 1 h 1\n");
    let e = read_all(&p).unwrap_err();
    assert!(
        matches!(e.kind(), ReadErrorKind::BeamCount { declared: 5, .. }),
        "{e}"
    );
    assert_eq!(e.location(), Location::Line(1));
    // Absurd declared beam count.
    let p = d.file("b.log", b"PARAM x 1\nFLASER 99999999999 1 2 3\n");
    let e = read_all(&p).unwrap_err();
    assert!(
        matches!(e.kind(), ReadErrorKind::TooManyBeams { .. }),
        "{e}"
    );
    assert_eq!(e.location(), Location::Line(2));
    // A range that is not a number names the line and the field.
    let p = d.file(
        "c.log",
        b"ODOM 0 0 0 0 0 0 1 h 1\nFLASER 2 1.0 abc 0 0 0 0 0 0\n",
    );
    let e = read_all(&p).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("abc"), "{e}");
    // Truncated gzip: an I/O error, not a panic, and no scan past it.
    let text: String = (0..400)
        .map(|i| format!("FLASER 3 1 2 3 {i} 0 0 0 0 0 1 h 1\n"))
        .collect();
    let gz = gzip(text.as_bytes());
    let p = d.file("d.log.gz", &gz[..gz.len() / 2]);
    let results: Vec<_> = open_log(&p, &ReadOptions::default()).unwrap().collect();
    assert!(results.len() < 400);
    let e = results.last().unwrap().as_ref().unwrap_err();
    assert!(matches!(e.kind(), ReadErrorKind::Io(_)), "{e}");
    assert!(matches!(e.location(), Location::Line(_)));
    // Garbage text with CARMEN forced: an error on line 1.
    let p = d.file("e.log", b"hello world\n");
    let o = ReadOptions {
        format: Some(LogFormat::Carmen),
        ..Default::default()
    };
    let e = open_log(&p, &o).unwrap().next().unwrap().unwrap_err();
    assert_eq!(e.location(), Location::Line(1));
}

#[test]
fn detection_rejects_garbage_and_empty_files() {
    let d = TempDir::new("detect");
    let e = detect_format(&d.file("g.log", b"hello world, not a log\x01")).unwrap_err();
    assert!(e.to_string().contains("g.log"), "{e}");
    let e = detect_format(&d.file("h.bin", &[0u8, 159, 146, 150, 255, 0, 1])).unwrap_err();
    assert!(matches!(e.kind(), ReadErrorKind::UnknownFormat(_)));
    let e = detect_format(&d.file("empty.log", b"")).unwrap_err();
    assert!(matches!(e.kind(), ReadErrorKind::Empty));
    let e = read_all(&d.file("empty.csv", b"")).unwrap_err();
    assert!(matches!(e.kind(), ReadErrorKind::Empty));
    assert!(read_all(&d.0.join("missing.log")).is_err());
    assert!(
        detect_format(&d.0).is_err(),
        "a plain directory is not a bag"
    );
}

fn laser_msg(k: i32) -> LaserScanMsg {
    LaserScanMsg {
        stamp_sec: 100 + k,
        stamp_nanosec: 250_000_000,
        frame_id: "laser".into(),
        angle_min: -1.0,
        angle_max: 1.0,
        angle_increment: 0.5,
        range_min: 0.2,
        range_max: 10.0,
        ranges: vec![
            1.0 + k as f32,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.1,
        ],
        intensities: vec![7.0; 5],
        ..Default::default()
    }
}

#[test]
fn mcap_round_trip_with_ros_semantics() {
    let d = TempDir::new("mcap");
    let p = d.0.join("scans.mcap");
    let msgs: Vec<_> = (0..3).map(laser_msg).collect();
    write_mcap_laser_scans(&p, "/front/scan", msgs.iter()).unwrap();
    assert_eq!(detect_format(&p).unwrap(), LogFormat::Mcap);
    let scans = read_all(&p).unwrap();
    assert_eq!(scans.len(), 3);
    for (k, s) in scans.iter().enumerate() {
        assert_eq!(s.scan.range(0), 1.0 + k as f64);
        // NaN discarded, +inf out of range, −inf too close, 0.1 < range_min: one point.
        assert_eq!(s.scan.valid_indices(), &[0]);
        assert_eq!(s.scan.intensities().unwrap(), &[7.0; 5]);
        assert!((s.timestamp.unwrap() - (100.25 + k as f64)).abs() < 1e-9);
        assert_eq!(s.frame_id.as_deref(), Some("laser"));
        assert_eq!(s.to_laser_scan().ranges[0], msgs[k].ranges[0]);
    }
    // Another topic name: missing.
    let o = ReadOptions {
        topic: Some("/scan".into()),
        ..Default::default()
    };
    let e = open_log(&p, &o).unwrap().next().unwrap().unwrap_err();
    assert!(e.to_string().contains("/front/scan"), "{e}");
    // Truncated MCAP: an error.
    let bytes = std::fs::read(&p).unwrap();
    let t = d.file("cut.mcap", &bytes[..bytes.len() * 2 / 3]);
    assert!(read_all(&t).is_err());
}

fn make_bag(dir: &Path, topics: &[(&str, &str)], msgs: &[(usize, Vec<u8>)]) -> PathBuf {
    let db = dir.join("b_0.db3");
    let c = rusqlite::Connection::open(&db).unwrap();
    c.execute_batch(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);
         CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, data BLOB NOT NULL);",
    )
    .unwrap();
    c.execute_batch("BEGIN").unwrap();
    for (i, (name, ty)) in topics.iter().enumerate() {
        c.execute(
            "INSERT INTO topics VALUES (?1, ?2, ?3, 'cdr', '')",
            (i as i64 + 1, name, ty),
        )
        .unwrap();
    }
    for (k, (topic, data)) in msgs.iter().enumerate() {
        // Inserted out of time order: the reader sorts by bag time.
        let ts = 1000 - k as i64;
        c.execute(
            "INSERT INTO messages (topic_id, timestamp, data) VALUES (?1, ?2, ?3)",
            (*topic as i64 + 1, ts, data),
        )
        .unwrap();
    }
    c.execute_batch("COMMIT").unwrap();
    std::fs::write(
        dir.join("metadata.yaml"),
        "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  relative_file_paths:\n    - b_0.db3\n",
    )
    .unwrap();
    dir.to_path_buf()
}

#[test]
fn small_bag_reads_in_time_order_and_needs_its_topic() {
    let d = TempDir::new("bag");
    let msgs: Vec<_> = (0..300).map(|k| (0, laser_msg(k).to_cdr())).collect();
    let bag = make_bag(
        &d.0,
        &[("/scan", LASER_SCAN_TYPE), ("/imu", "sensor_msgs/msg/Imu")],
        &msgs,
    );
    let scans = read_all(&bag).unwrap();
    assert_eq!(scans.len(), 300);
    // Bag times decrease with insertion: the first read is the last inserted.
    assert_eq!(scans[0].scan.range(0), 300.0);
    let d2 = TempDir::new("bag-no-scan");
    let bag = make_bag(
        &d2.0,
        &[("/imu", "sensor_msgs/msg/Imu")],
        &[(0, vec![0, 1, 0, 0])],
    );
    let e = open_log(&bag, &ReadOptions::default()).err().unwrap();
    assert!(
        matches!(e.kind(), ReadErrorKind::MissingTopic { .. }),
        "{e}"
    );
    // A corrupt CDR payload: an error naming the message.
    let d3 = TempDir::new("bag-bad-cdr");
    let bag = make_bag(
        &d3.0,
        &[("/scan", LASER_SCAN_TYPE)],
        &[(0, vec![0, 1, 0, 0, 9])],
    );
    let e = read_all(&bag).unwrap_err();
    assert_eq!(e.location(), Location::Message(0));
}

#[test]
fn csv_variants() {
    let d = TempDir::new("csv");
    let p = d.file("deg.csv", b"angle_deg,range\n-90,1.0\n0,2.0\n90,nan\n");
    let s = &read_all(&p).unwrap()[0];
    assert!((s.scan.angle(0) + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!(s.scan.valid_indices(), &[0, 1]);
    // Header-less, radians by default; degrees by option.
    let p = d.file("bare.csv", b"0.0,1.0\n0.5,1.0\n");
    assert_eq!(read_all(&p).unwrap()[0].scan.angle(1), 0.5);
    let p = d.file("big.csv", b"0,1\n90,1\n");
    let e = read_all(&p).unwrap_err();
    assert!(e.to_string().contains("degrees"), "{e}");
    let mut o = ReadOptions::default();
    o.csv.angle_unit = AngleUnit::Degrees;
    let s: Vec<_> = open_log(&p, &o).unwrap().collect::<Result<_, _>>().unwrap();
    assert!((s[0].scan.angle(1) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // x,y with several scans, semicolons.
    let p = d.file("xy.csv", b"scan;x;y\n0;1;0\n0;1;1\n1;2;0\n");
    let s = read_all(&p).unwrap();
    assert_eq!(s.len(), 2);
    assert!((s[0].scan.range(1) - 2f64.sqrt()).abs() < 1e-12);
    // Malformed rows.
    let p = d.file("bad.csv", b"angle,range\n0,1\n0.1,zz\n");
    let e = read_all(&p).unwrap_err();
    assert_eq!(e.location(), Location::Line(3));
    let p = d.file("nocols.csv", b"foo,bar\n1,2\n");
    assert!(read_all(&p).is_err()); // Quotes on later rows only: the numbers still read, the line cap still holds.
    let p = d.file("q.csv", b"angle,range\n0,\"1.5\"\n\"0.1\",1\n");
    let s = &read_all(&p).unwrap()[0];
    assert_eq!(s.scan.range(0), 1.5);
    assert!((s.scan.angle(1) - 0.1).abs() < 1e-12);
    let p = d.file("q2.csv", b"angle,range\n0,\"1\n0.1,1\n");
    assert!(read_all(&p).is_err());
}

#[test]
fn laser_scan_json_forms() {
    let d = TempDir::new("json");
    let one = r#"{"header":{"stamp":{"sec":5,"nanosec":500000000},"frame_id":"f"},"angle_min":0.0,"angle_max":1.0,"angle_increment":0.5,"range_min":0.0,"range_max":5.0,"ranges":[1.0,null,6.0]}"#;
    let p = d.file("one.json", one.as_bytes());
    assert_eq!(detect_format(&p).unwrap(), LogFormat::LaserScanJson);
    let s = read_all(&p).unwrap();
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].scan.valid_indices(), &[0]);
    assert_eq!(s[0].timestamp, Some(5.5));
    let p = d.file("arr.json", format!("[{one},{one}]").as_bytes());
    assert_eq!(read_all(&p).unwrap().len(), 2);
    let p = d.file("lines.jsonl", format!("{one}\n{one}\n{one}\n").as_bytes());
    assert_eq!(read_all(&p).unwrap().len(), 3);
    let p = d.file(
        "bad.json",
        format!("{one}\n{{\"angle_min\": 0, \"ranges\": [1, 2,\n").as_bytes(),
    );
    let r: Vec<_> = open_log(&p, &ReadOptions::default()).unwrap().collect();
    assert!(r[0].is_ok() && r[1].is_err());
}

#[test]
fn malformed_csm_inputs_are_errors() {
    let d = TempDir::new("csm");
    let p = d.file(
        "a.log",
        br#"{ "nrays": 1000000000000, "min_theta": 0, "max_theta": 1, "readings": [1] }"#,
    );
    let e = read_all(&p).unwrap_err();
    assert!(
        matches!(e.kind(), ReadErrorKind::TooManyBeams { .. }),
        "{e}"
    );
    let p = d.file(
        "b.log",
        br#"{ "nrays": 3, "min_theta": 0, "max_theta": 1, "readings": [1, null] }"#,
    );
    assert!(matches!(
        read_all(&p).unwrap_err().kind(),
        ReadErrorKind::BeamCount {
            declared: 3,
            found: 2
        }
    ));
    let p = d.file(
        "c.log",
        br#"{ "nrays": 2, "min_theta": 0, "max_theta": 1, "readings": [1, null] } { "nrays": "#,
    );
    let r: Vec<_> = open_log(&p, &ReadOptions::default()).unwrap().collect();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0].as_ref().unwrap().scan.valid_indices(), &[0]);
    assert!(r[1].is_err());
}

fn sample_scans() -> Vec<LogScan> {
    (0..3)
        .map(|k| {
            let g = ScanGeometry {
                angle_min: -1.0,
                angle_increment: 0.25,
                range_min: 0.0,
                range_max: 32.0,
            };
            let mut s = LogScan::new(
                k,
                Scan::new(g, vec![1.5, 2.25, 32.0, 3.0 + k as f64, 0.5]).unwrap(),
            );
            s.pose = Some(Pose2::new(k as f64, 0.5, 0.1 * k as f64));
            s.timestamp = Some(10.0 + k as f64);
            s
        })
        .collect()
}

#[test]
fn convert_round_trips() {
    let d = TempDir::new("convert");
    let scans = sample_scans();
    for (fmt, name) in [
        (ScanFormat::Csv, "s.csv"),
        (ScanFormat::Json, "s.jsonl"),
        (ScanFormat::Dat, "s.dat"),
    ] {
        let p = d.0.join(name);
        let mut w = ScanWriter::create(&p, fmt).unwrap();
        for s in &scans {
            w.write(s).unwrap();
        }
        w.finish().unwrap();
        let back = read_all(&p).unwrap_or_else(|e| panic!("{fmt}: {e}"));
        assert_eq!(back.len(), 3, "{fmt}");
        for (a, b) in scans.iter().zip(&back) {
            assert_eq!(a.scan.validity(), b.scan.validity(), "{fmt}");
            for i in a.scan.valid_indices() {
                assert!((a.scan.range(*i) - b.scan.range(*i)).abs() < 1e-4, "{fmt}");
                assert!((a.scan.angle(*i) - b.scan.angle(*i)).abs() < 1e-4, "{fmt}");
            }
            let (pa, pb) = (a.pose.unwrap(), b.pose.unwrap());
            assert!(
                (pa.x() - pb.x()).abs() < 1e-4 && (pa.theta() - pb.theta()).abs() < 1e-4,
                "{fmt}"
            );
        }
    }
}

#[test]
fn writers_are_atomic_and_fail_cleanly() {
    let d = TempDir::new("atomic");
    let p = d.0.join("x.csv");
    std::fs::write(&p, "old").unwrap();
    {
        let mut w = ScanWriter::create(&p, ScanFormat::Csv).unwrap();
        w.write(&sample_scans()[0]).unwrap();
        // Dropped without finish: the old file stays, no temporary file is left.
    }
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
    assert_eq!(std::fs::read_dir(&d.0).unwrap().count(), 1);
    assert!(ScanWriter::create(&d.0.join("no/such/dir.csv"), ScanFormat::Csv).is_err());
}

#[test]
fn bag_with_mcap_storage_and_compressed_bags() {
    let d = TempDir::new("mcap-bag");
    let msgs: Vec<_> = (0..4).map(laser_msg).collect();
    write_mcap_laser_scans(&d.0.join("b_0.mcap"), "/scan", msgs[..2].iter()).unwrap();
    write_mcap_laser_scans(&d.0.join("b_1.mcap"), "/scan", msgs[2..].iter()).unwrap();
    std::fs::write(
        d.0.join("metadata.yaml"),
        "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths:\n    - b_0.mcap\n    - b_1.mcap\n  compression_format: \"\"\n",
    )
    .unwrap();
    let scans = read_all(&d.0).unwrap();
    assert_eq!(
        scans.iter().map(|s| s.index).collect::<Vec<_>>(),
        vec![0, 1, 2, 3]
    );
    assert_eq!(scans[3].scan.range(0), 4.0);
    std::fs::write(
        d.0.join("metadata.yaml"),
        "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  relative_file_paths:\n    - b_0.db3\n  compression_format: zstd\n",
    )
    .unwrap();
    let e = open_log(&d.0, &ReadOptions::default()).err().unwrap();
    assert!(e.to_string().contains("compressed"), "{e}");
}

#[test]
fn invalid_options_are_errors_naming_the_field() {
    let dir = TempDir::new("options");
    let dat = dir.file("a.dat", b"0 0 0\n-90 1000 0 2000\n");
    let csv = dir.file("a.csv", b"angle,range\n0,1\n0.1,1\n");
    let log = dir.file("a.log", b"FLASER 3 1.0 1.0 1.0 0 0 0 0 0 0 1.5 h 1.5\n");
    let field_of = |e: ReadError| match e.kind() {
        ReadErrorKind::InvalidOption(o) => o.field,
        other => panic!("not an option error: {other}"),
    };
    let bad_dat = DatOptions {
        range_max: Some(-1.0),
        ..Default::default()
    };
    assert_eq!(
        field_of(DatReader::open(&dat, bad_dat).err().unwrap()),
        "range_max"
    );
    let bad_csv = CsvOptions {
        range_min: f64::NAN,
        ..Default::default()
    };
    assert_eq!(
        field_of(CsvReader::open(&csv, bad_csv).err().unwrap()),
        "range_min"
    );
    let bad_carmen = CarmenOptions {
        step: FlaserStep::Radians(0.0),
        ..Default::default()
    };
    let e = CarmenReader::open(&log, bad_carmen).err().unwrap();
    assert!(e.to_string().contains("invalid option step"), "{e}");
    // open_log checks every reader's options, whatever the format.
    let mut o = ReadOptions::default();
    o.dat.beams = Some(0);
    assert_eq!(field_of(open_log(&csv, &o).err().unwrap()), "beams");
    assert!(open_log(&csv, &ReadOptions::default()).is_ok());
    // Writers: the .dat format and the SVG style.
    let f = DatFormat {
        angle_decimals: 40,
        ..Default::default()
    };
    let e = write_dat_shot(&mut Vec::new(), &Pose2::identity(), &[0.0], &[1.0], &f).unwrap_err();
    assert!(matches!(
        e,
        DatError::Format(OptionError {
            field: "angle_decimals",
            ..
        })
    ));
    let style = SvgStyle {
        line_width_px: f64::INFINITY,
        ..Default::default()
    };
    assert_eq!(SvgFigure::new(style).err().unwrap().field, "line_width_px");
}
