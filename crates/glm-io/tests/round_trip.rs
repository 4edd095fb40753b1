//! Round trips over every pair of `glm convert` formats (`.dat`, LaserScan JSON Lines,
//! CSV): scans written in format A and read back, then converted to format B and read
//! back again, are the same scans: the same beams, the same valid readings at the same
//! points, the same poses (NaN included), timestamps and odometry where the format
//! carries them. A scan a format cannot hold (a NaN pose in `.dat`) is a write error,
//! never a silent change.
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use glm_io::{LogFormat, LogScan, ReadOptions, ScanFormat, ScanWriter, open_log};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

const FORMATS: [(ScanFormat, LogFormat); 3] = [
    (ScanFormat::Dat, LogFormat::Dat),
    (ScanFormat::Json, LogFormat::LaserScanJson),
    (ScanFormat::Csv, LogFormat::Csv),
];

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("glm-io-roundtrip-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `scans` to `path`; `Err` with the writer's message when the format cannot
/// hold them.
fn write(path: &Path, format: ScanFormat, scans: &[LogScan]) -> Result<(), String> {
    let mut w = ScanWriter::create(path, format).map_err(|e| e.to_string())?;
    for s in scans {
        w.write(s).map_err(|e| e.to_string())?;
    }
    w.finish().map_err(|e| e.to_string())
}

fn read(path: &Path, format: LogFormat) -> Vec<LogScan> {
    let o = ReadOptions {
        format: Some(format),
        ..Default::default()
    };
    open_log(path, &o)
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| panic!("{format} read back: {e}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= tol
}

fn same_pose(a: Option<Pose2>, b: Option<Pose2>, tol: f64) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => {
            close(a.x(), b.x(), tol)
                && close(a.y(), b.y(), tol)
                && (close(a.theta(), b.theta(), tol)
                    || (a.theta().abs() - std::f64::consts::PI).abs() < tol
                        && (b.theta().abs() - std::f64::consts::PI).abs() < tol)
        }
        (None, None) => true,
        _ => false,
    }
}

/// `b` is `a` as read back through `format` (its precision: `.dat` keeps 0.1 mm and
/// 1e-6°, and has neither timestamps nor odometry; a missing pose becomes the origin).
fn assert_same(a: &[LogScan], b: &[LogScan], format: ScanFormat, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: scan count");
    let tol = if format == ScanFormat::Dat {
        2e-4
    } else {
        1e-9
    };
    for (x, y) in a.iter().zip(b) {
        let k = x.index;
        assert_eq!(x.scan.len(), y.scan.len(), "{what}: scan {k} beams");
        assert_eq!(
            x.scan.valid_indices(),
            y.scan.valid_indices(),
            "{what}: scan {k} valid readings"
        );
        for ((_, p), (_, q)) in x.scan.valid_points().zip(y.scan.valid_points()) {
            assert!(
                close(p.x, q.x, tol) && close(p.y, q.y, tol),
                "{what}: scan {k}: {p:?} vs {q:?}"
            );
        }
        if format == ScanFormat::Dat {
            let pose = x.pose.or(Some(Pose2::identity()));
            assert!(same_pose(pose, y.pose, tol), "{what}: scan {k} pose");
        } else {
            assert!(same_pose(x.pose, y.pose, tol), "{what}: scan {k} pose");
            assert!(
                same_pose(x.odometry, y.odometry, tol),
                "{what}: scan {k} odometry"
            );
            match (x.timestamp, y.timestamp) {
                (Some(s), Some(t)) => assert!(close(s, t, 1e-6), "{what}: scan {k} time"),
                (s, t) => assert_eq!(s.is_some(), t.is_some(), "{what}: scan {k} time"),
            }
        }
    }
}

/// Whether `e` is `.dat`'s refusal of `scans` for a reason they really have.
fn dat_cannot_hold(scans: &[LogScan], e: &str) -> bool {
    let nan_pose = scans.iter().any(|s| s.pose.is_some_and(|p| !p.is_finite()));
    let mixed = scans.iter().any(|s| s.scan.len() != scans[0].scan.len());
    (nan_pose && e.contains("pose is not finite")) || (mixed && e.contains("one beam count"))
}

fn arb_pose() -> impl Strategy<Value = Option<Pose2>> {
    prop_oneof![
        Just(None),
        Just(Some(Pose2::new(f64::NAN, f64::NAN, f64::NAN))),
        (-50.0..50.0f64, -50.0..50.0f64, -3.1..3.1f64)
            .prop_map(|(x, y, t)| Some(Pose2::new(x, y, t))),
    ]
}

/// One reading: valid, or one of the ways a reading is not a point.
fn arb_reading(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => (lo + 0.01)..(hi - 0.01),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(hi),
        1 => (hi + 1.0)..(hi + 100.0),
    ]
}

fn arb_scan() -> impl Strategy<Value = LogScan> {
    (
        prop_oneof![Just(0.0), Just(0.05)],
        prop_oneof![Just(8.0), Just(32.0), Just(50.0), Just(81.9)],
        -3.0..0.0f64,
        0.002..0.05f64,
        1usize..40,
    )
        .prop_flat_map(|(lo, hi, a0, step, n)| {
            (
                Just((lo, hi, a0, step)),
                proptest::collection::vec(arb_reading(lo, hi), n),
                arb_pose(),
                arb_pose(),
                proptest::option::of(0.0..2e9f64),
            )
        })
        .prop_map(|((lo, hi, a0, step), ranges, pose, odometry, timestamp)| {
            let g = ScanGeometry {
                angle_min: a0,
                angle_increment: step,
                range_min: lo,
                range_max: hi,
            };
            let mut s = LogScan::new(0, Scan::new(g, ranges).unwrap());
            s.pose = pose;
            s.odometry = odometry;
            s.timestamp = timestamp;
            s
        })
}

fn arb_log() -> impl Strategy<Value = Vec<LogScan>> {
    proptest::collection::vec(arb_scan(), 1..4).prop_map(|mut v| {
        for (k, s) in v.iter_mut().enumerate() {
            s.index = k;
        }
        v
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]

    #[test]
    fn every_convert_pair_reads_back_the_same_scans(log in arb_log(), tag in 0u32..1_000_000) {
        let d = dir();
        for (fa, la) in FORMATS {
            let pa = d.join(format!("{tag}-a.{fa}"));
            if let Err(e) = write(&pa, fa, &log) {
                // Only .dat refuses, and says why: a NaN pose, or mixed beam counts.
                prop_assert!(fa == ScanFormat::Dat && dat_cannot_hold(&log, &e), "{fa}: {e}");
                continue;
            }
            let a = read(&pa, la);
            assert_same(&log, &a, fa, &format!("{fa}"));
            for (fb, lb) in FORMATS {
                let pb = d.join(format!("{tag}-b.{fa}.{fb}"));
                match write(&pb, fb, &a) {
                    Ok(()) => {
                        let b = read(&pb, lb);
                        let what = format!("{fa} → {fb}");
                        assert_same(&a, &b, fb, &what);
                    }
                    Err(e) => prop_assert!(fb == ScanFormat::Dat && dat_cannot_hold(&a, &e), "{fa} → {fb}: {e}"),
                }
                let _ = std::fs::remove_file(&pb);
            }
            let _ = std::fs::remove_file(&pa);
        }
    }
}

/// Issue 16 item 6: the CSAIL log (50 m no-return range) through `.dat` keeps every
/// valid reading; it once read back with the thesis's 32 m and lost 24 of them.
#[test]
fn csail_through_dat_keeps_its_no_return_range() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/carmen/csail-corrected.log.gz");
    if !p.exists() {
        eprintln!("skipping: {} not found", p.display());
        return;
    }
    let scans: Vec<LogScan> = open_log(&p, &ReadOptions::default())
        .unwrap()
        .take(40)
        .map(Result::unwrap)
        .collect();
    let out = dir().join("csail.dat");
    write(&out, ScanFormat::Dat, &scans).unwrap();
    let back = read(&out, LogFormat::Dat);
    assert_same(&scans, &back, ScanFormat::Dat, "csail → dat");
    // Detected, too.
    let detected: Vec<LogScan> = open_log(&out, &ReadOptions::default())
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(
        detected.iter().map(|s| s.scan.num_valid()).sum::<usize>(),
        scans.iter().map(|s| s.scan.num_valid()).sum::<usize>()
    );
    let _ = std::fs::remove_file(&out);
}

/// Issue 16 item 6: a FLASER line with a NaN pose goes to JSON and back.
#[test]
fn a_nan_pose_survives_json() {
    let d = dir();
    let log = d.join("nan.log");
    std::fs::write(&log, "FLASER 3 1.0 2.0 3.0 nan nan nan 0 0 0 5.0 h 5.0\n").unwrap();
    let scans = read(&log, LogFormat::Carmen);
    assert!(scans[0].pose.is_some_and(|p| p.x().is_nan()));
    let json = d.join("nan.json");
    write(&json, ScanFormat::Json, &scans).unwrap();
    let back = read(&json, LogFormat::LaserScanJson);
    assert_same(&scans, &back, ScanFormat::Json, "carmen → json");
    let _ = std::fs::remove_file(&log);
    let _ = std::fs::remove_file(&json);
}
