//! Real-log evaluation: the repeatability rule on hand-made scans, and the map
//! invariants (glm_extract::check_map) for every registered extractor over simulator
//! scans and scans sampled from every log of ../shared/data (skipped with a message
//! when absent; `glm-eval real` checks every scan and reports the count).
use glm_eval::real::{RealAccumulator, RepeatOptions, repeatability, repeats, world_segments};
use glm_extract::{LineMap, ReportGates, Scan, check_map, extractor, names};
use glm_fit::{Point2, Pose2, Segment, scan_rng};
use std::path::PathBuf;

fn seg(a: (f64, f64), b: (f64, f64)) -> Segment {
    Segment::from_endpoints(Point2::new(a.0, a.1), Point2::new(b.0, b.1)).unwrap()
}

/// A scan of one wall `x = d` (sensor frame) between y0 and y1, `n` points.
fn wall_scan(d: f64, y0: f64, y1: f64, n: usize) -> Scan {
    let pts: Vec<_> = (0..n)
        .map(|i| Point2::new(d, y0 + (y1 - y0) * i as f64 / (n - 1) as f64))
        .collect();
    Scan::from_points(&pts).unwrap()
}

fn one_line_map(scan: &Scan) -> LineMap {
    let mut m = LineMap::new();
    m.push_fitted(scan, 0..scan.len(), 0.02).unwrap();
    m.finish(scan);
    m
}

#[test]
fn repeats_needs_angle_distance_and_overlap() {
    let o = RepeatOptions::default();
    let later = seg((0.0, 1.0), (2.0, 1.0));
    assert!(repeats(&seg((1.0, 1.04), (3.0, 1.04)), &later, &o));
    // 6 cm off the line.
    assert!(!repeats(&seg((1.0, 1.06), (3.0, 1.06)), &later, &o));
    // 3° off (midpoint on the line).
    let t = 3f64.to_radians().tan();
    assert!(!repeats(&seg((0.0, 1.0 - t), (2.0, 1.0 + t)), &later, &o));
    // 1.5° off passes; direction is modulo π.
    let t = 1.5f64.to_radians().tan();
    assert!(repeats(&seg((2.0, 1.0 + t), (0.0, 1.0 - t)), &later, &o));
    // On the line but not overlapping.
    assert!(!repeats(&seg((2.1, 1.0), (3.0, 1.0)), &later, &o));
}

#[test]
fn repeatability_of_hand_made_scans_in_the_world_frame() {
    // The robot moves 0.5 m along a wall 1 m to its left and turns 90° between the
    // scans: in the sensor frame the wall changes, in the world frame it does not.
    let s0 = wall_scan(1.0, -1.0, 1.0, 41);
    let p0 = Pose2::new(0.0, 0.0, 0.0);
    let s1 = wall_scan(1.0, -1.5, 0.5, 41);
    let p1 = Pose2::new(0.0, 0.5, 0.0);
    let (m0, m1) = (one_line_map(&s0), one_line_map(&s1));
    let o = RepeatOptions::default();
    let w0 = world_segments(&m0, &p0);
    let w1 = world_segments(&m1, &p1);
    assert_eq!(repeatability(&w0, &w1, &o), (1, 1));
    // With a wrong pose (3 cm and 10° off) the wall is not repeated.
    let bad = Pose2::new(0.03, 0.5, 10f64.to_radians());
    assert_eq!(repeatability(&w0, &world_segments(&m1, &bad), &o), (0, 1));
    // Rotated sensor: the same world wall seen from a turned robot.
    let s2 = wall_scan(1.0, -1.0, 1.0, 41);
    let p2 = Pose2::new(0.0, 0.0, 0.0);
    let rot = Pose2::new(0.0, 0.0, std::f64::consts::FRAC_PI_2);
    // In the rotated frame the wall x = 1 is y = -1: build it from rotated points.
    let pts: Vec<_> = (0..41)
        .map(|i| Point2::new(-1.0 + 0.05 * i as f64, -1.0))
        .collect();
    let s3 = Scan::from_points(&pts).unwrap();
    let m3 = one_line_map(&s3);
    let w2 = world_segments(&one_line_map(&s2), &p2);
    assert_eq!(repeatability(&w2, &world_segments(&m3, &rot), &o), (1, 1));
    // The accumulator pools pairs and reports the other figures.
    let gates = ReportGates::geometric();
    let mut acc = RealAccumulator::new(o);
    acc.add(&s0, &m0, Some(&p0), 10.0, &gates);
    acc.add(&s1, &m1, Some(&p1), 30.0, &gates);
    acc.add(&s1, &m1, Some(&bad), 20.0, &gates);
    let row = acc.finish("hand", "tls", 1);
    assert_eq!(row.repeat_counted, 2);
    assert_eq!(row.repeatability, Some(0.5));
    assert_eq!(row.explained, 1.0);
    assert!(row.rms_residual_mm < 1e-6);
    assert_eq!(
        (row.lines_per_scan, row.median_us, row.max_us),
        (1.0, 20.0, 30.0)
    );
    assert!((row.median_length_m - 2.0).abs() < 1e-9);
    assert_eq!(row.violations, 0);
    // Without poses there is no repeatability.
    let mut acc = RealAccumulator::new(o);
    acc.add(&s0, &m0, None, 1.0, &gates);
    acc.add(&s1, &m1, None, 1.0, &gates);
    assert_eq!(acc.finish("hand", "tls", 1).repeatability, None);
}

fn data_dir() -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!(
            "skipping the real-log part: {} not found (the shared data folder is absent)",
            p.display()
        );
        None
    }
}

/// Up to `count` scans spread over every log (CARMEN logs and the bag).
fn sampled_log_scans(count: usize) -> Vec<(String, usize, Scan)> {
    let Some(d) = data_dir() else {
        return Vec::new();
    };
    let mut logs: Vec<PathBuf> = std::fs::read_dir(d.join("carmen"))
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    logs.sort();
    logs.push(d.join("rosbag2"));
    let mut out = Vec::new();
    for p in logs.iter().filter(|p| p.exists()) {
        let all: Vec<Scan> = glm_io::open_log(p, &Default::default())
            .unwrap()
            .map(|s| s.unwrap().scan)
            .collect();
        let step = (all.len() / count).max(1);
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        for (k, s) in all.into_iter().enumerate().step_by(step).take(count) {
            out.push((name.clone(), k, s));
        }
    }
    out
}

fn sim_scans(count: usize) -> Vec<(String, usize, Scan)> {
    let b = glm_sim::benchmark();
    // A tuning seed, not the benchmark's.
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 2024).unwrap();
    let step = (sim.scans.len() / count).max(1);
    sim.scans
        .iter()
        .enumerate()
        .step_by(step)
        .take(count)
        .map(|(k, s)| {
            (
                "sim".to_string(),
                k,
                glm_eval::scan_from_sim(s, &b.laser).unwrap(),
            )
        })
        .collect()
}

#[test]
fn every_extractor_keeps_the_map_invariants() {
    let mut scans = sim_scans(20);
    scans.extend(sampled_log_scans(15));
    let mut map = LineMap::new();
    let mut failures = Vec::new();
    // Every registered extractor, and WSAC and WSAC-GE under a per-scan sensor model
    // and growing their segments over free in-band readings.
    let mut all: Vec<(String, Box<dyn glm_extract::Extractor>)> = names()
        .iter()
        .map(|&n| (n.to_string(), extractor(n).unwrap()))
        .collect();
    type SetCommon = fn(&mut glm_extract::WsacCommon);
    let variants: [(&str, SetCommon); 2] = [
        ("range-scaled", |c| {
            c.sensor = glm_extract::SensorModel::RangeScaled {
                sigma0: 0.01,
                per_metre: 0.004,
                gap_beams: 3.0,
            }
        }),
        ("grow ends", |c| c.grow_ends = true),
    ];
    for (what, set) in variants {
        let mut w = glm_extract::WsacOptions::default();
        set(&mut w.common);
        all.push((
            format!("wsac ({what})"),
            Box::new(glm_extract::Wsac::new(w).unwrap()),
        ));
        let mut g = glm_extract::WsacGeOptions::default();
        set(&mut g.common);
        all.push((
            format!("wsac-ge ({what})"),
            Box::new(glm_extract::WsacGe::new(g).unwrap()),
        ));
    }
    for (name, ex) in &all {
        let name = name.as_str();
        for (log, k, scan) in &scans {
            ex.extract_into(scan, &mut scan_rng(1, name, *k), &mut map);
            for v in check_map(scan, &map, &ex.gates_for(scan)) {
                failures.push(format!(
                    "{name} {log} scan {k} line {}: {:?} {}",
                    v.line, v.kind, v.value
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} violations:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
