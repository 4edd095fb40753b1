//! Every reader on the real logs of ../shared/data (skipped with a message when the
//! folder is absent): exact scan and beam counts, spot values of the first scan.
// Values below are data read from files (e.g. 0.785398 in a CSM pose), not π fractions.
#![allow(clippy::approx_constant)]
use glm_io::{LogFormat, ReadOptions, detect_format, open_log};
use std::path::PathBuf;

fn data(rel: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    let p = root.join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipping: {} not found (the shared data folder is absent)",
            p.display()
        );
        None
    }
}

/// Streams the whole log, checking every scan's beam count; returns the scan count and
/// the first scan.
fn count(path: &std::path::Path, beams: usize) -> (usize, glm_io::LogScan) {
    let mut first = None;
    let mut n = 0;
    for s in open_log(path, &ReadOptions::default()).unwrap() {
        let s = s.unwrap();
        assert_eq!(s.scan.len(), beams, "scan {n}");
        assert_eq!(s.index, n);
        if first.is_none() {
            first = Some(s);
        }
        n += 1;
    }
    (n, first.unwrap())
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b}");
}

#[test]
fn csail_406_scans_of_361() {
    let Some(p) = data("carmen/csail-corrected.log.gz") else {
        return;
    };
    assert_eq!(detect_format(&p).unwrap(), LogFormat::Carmen);
    let (n, s) = count(&p, 361);
    assert_eq!(n, 406);
    assert_eq!(s.scan.range(0), 81.91);
    assert_eq!(s.scan.range(360), 2.12);
    // 81.91 is "no return": PARAM robot_front_laser_max 50 makes it invalid.
    assert!(!s.scan.is_valid(0) && s.scan.is_valid(360));
    let pose = s.pose.unwrap();
    close(pose.x(), 0.154, 1e-12);
    close(pose.y(), 0.068, 1e-12);
    close(pose.theta(), 0.562729, 1e-12);
    assert!(s.odometry.is_some());
    close(s.timestamp.unwrap(), 1.13486e9, 1.0);
    // 361 beams: 180°/(n−1) = 0.5°, from −90° to +90°.
    close(s.scan.angle(0), -std::f64::consts::FRAC_PI_2, 1e-12);
    close(s.scan.angle(360), std::f64::consts::FRAC_PI_2, 1e-12);
}

#[test]
fn intel_910_scans_of_180() {
    let Some(p) = data("carmen/intel-corrected.log.gz") else {
        return;
    };
    let (n, s) = count(&p, 180);
    assert_eq!(n, 910);
    assert_eq!((s.scan.range(0), s.scan.range(179)), (1.09, 1.23));
    // 180 beams: the default step is 180°/n = 1°.
    close(s.scan.geometry().angle_increment, 1f64.to_radians(), 1e-15);
    close(s.pose.unwrap().theta(), -0.354665, 1e-12);
    close(s.timestamp.unwrap(), 32.9068, 1e-12);
}

#[test]
fn aces_440_scans_of_180() {
    let Some(p) = data("carmen/aces-corrected.log.gz") else {
        return;
    };
    let (n, s) = count(&p, 180);
    assert_eq!(n, 440);
    assert_eq!((s.scan.range(0), s.scan.range(179)), (6.66, 1.64));
    close(s.pose.unwrap().x(), 0.89706, 1e-12);
}

#[test]
fn freiburg_4791_scans_of_360() {
    let Some(p) = data("carmen/freiburg-079-corrected.log.gz") else {
        return;
    };
    let (n, s) = count(&p, 360);
    assert_eq!(n, 4791);
    assert_eq!((s.scan.range(0), s.scan.range(359)), (1.65, 1.0));
}

#[test]
fn rosbag2_508_scans_of_360() {
    let Some(p) = data("rosbag2") else { return };
    assert_eq!(detect_format(&p).unwrap(), LogFormat::Ros2Bag);
    let (n, s) = count(&p, 360);
    assert_eq!(n, 508);
    assert_eq!(s.scan.range(0), 0.711_000_025_272_369_4);
    assert_eq!(s.scan.range(359), 0.71875);
    let g = s.scan.geometry();
    close(g.angle_increment, 1f64.to_radians(), 1e-7);
    assert_eq!((g.range_min as f32, g.range_max), (0.1, 12.0));
    assert_eq!(s.frame_id.as_deref(), Some("laser_frame"));
    close(s.timestamp.unwrap(), 1_742_407_443.423_734, 1e-6);
    // The same bag through its metadata.yaml and through the .db3 alone.
    for alt in ["rosbag2/metadata.yaml", "rosbag2/my_data_bag_0.db3"] {
        let p = data(alt).unwrap();
        let r = open_log(&p, &ReadOptions::default()).unwrap();
        assert_eq!(r.format(), LogFormat::Ros2Bag);
        assert_eq!(r.count(), 508);
    }
}

#[test]
fn rosbag2_metadata_lists_the_topics() {
    let Some(p) = data("rosbag2/metadata.yaml") else {
        return;
    };
    let m = glm_io::BagMetadata::parse(&std::fs::read_to_string(&p).unwrap()).unwrap();
    assert_eq!(m.storage, "sqlite3");
    assert_eq!(m.files, vec!["my_data_bag_0.db3"]);
    assert_eq!(m.compression, "");
    let topics: Vec<(&str, &str, u64)> = m
        .topics
        .iter()
        .map(|t| (t.name.as_str(), t.type_name.as_str(), t.count))
        .collect();
    assert_eq!(
        topics,
        vec![
            ("/imu_data", "sensor_msgs/msg/Imu", 2122),
            ("/scan", glm_io::LASER_SCAN_TYPE, 508)
        ]
    );
}

#[test]
fn rosbag2_without_the_topic_is_an_error() {
    let Some(p) = data("rosbag2") else { return };
    let o = ReadOptions {
        topic: Some("/imu_data".into()),
        ..Default::default()
    };
    let e = open_log(&p, &o)
        .err()
        .expect("imu is not a LaserScan topic");
    let msg = e.to_string();
    assert!(msg.contains("/imu_data") && msg.contains("/scan"), "{msg}");
}

#[test]
fn csm_stream_2_scans_of_1024() {
    let Some(p) = data("csm/stallo2.log") else {
        return;
    };
    assert_eq!(detect_format(&p).unwrap(), LogFormat::CsmJson);
    let (n, s) = count(&p, 1024);
    assert_eq!(n, 2);
    assert_eq!(s.scan.range(0), 0.65374);
    assert_eq!(s.scan.range(1023), 0.65218);
    close(s.scan.angle(0), 0.0031, 1e-12);
    // 288 readings are null: not points.
    assert_eq!(s.scan.num_valid(), 1024 - 288);
    let odo = s.odometry.unwrap();
    close(odo.x(), -0.275, 1e-12);
    assert!(s.pose.is_none(), "true_pose is all null");
}

#[test]
fn csm_failure2_has_true_poses() {
    let Some(p) = data("csm/failure2.json") else {
        return;
    };
    let scans: Vec<_> = open_log(&p, &ReadOptions::default())
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(scans.len(), 2);
    assert_eq!(scans[1].scan.len(), 30);
    let t = scans[1].pose.unwrap();
    close(t.x(), 1.0, 1e-12);
    close(t.theta(), 0.785398, 1e-12);
    assert_eq!(scans[1].scan.range(29), 7.069774);
}
