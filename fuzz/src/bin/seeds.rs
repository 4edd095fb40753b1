//! Writes the seed corpus of every target: `seeds OUTDIR` makes OUTDIR/read_log (two
//! CSAIL scans in each format, from ../shared/data when present, else the benchmark
//! simulation), OUTDIR/sim_json, OUTDIR/extract and OUTDIR/align (benchmark scans).
use glm_extract::{Scan, ScanGeometry};
use glm_io::{LogScan, ReadOptions, Ros2BagWriter, ScanFormat, ScanWriter};
use std::path::{Path, PathBuf};

fn put(dir: &Path, name: &str, selector: u8, body: &[u8]) {
    let mut b = vec![selector];
    b.extend_from_slice(body);
    std::fs::write(dir.join(name), b).expect("write a seed");
}

/// f32 geometry header then f32 ranges, as `glm_fuzz::scan_from` reads them.
fn scan_bytes(s: &Scan) -> Vec<u8> {
    let g = s.geometry();
    let mut b = Vec::new();
    for v in [
        g.angle_min,
        g.angle_increment,
        g.range_min,
        g.range_max.min(1e30),
    ] {
        b.extend_from_slice(&(v as f32).to_le_bytes());
    }
    for &r in s.ranges() {
        b.extend_from_slice(&(r as f32).to_le_bytes());
    }
    b
}

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "in".into()));
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 1).expect("simulate");
    let bench: Vec<LogScan> = sim.scans[..2]
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let g = ScanGeometry {
                angle_min: 0.0,
                angle_increment: 1.0,
                range_min: 0.0,
                range_max: b.laser.max_range,
            };
            let mut l = LogScan::new(
                k,
                Scan::from_polar(g, s.angles.clone(), s.ranges.clone()).unwrap(),
            );
            l.pose = Some(s.pose);
            l
        })
        .collect();
    let csail = Path::new("../../shared/data/carmen/csail-corrected.log.gz");
    let scans: Vec<LogScan> = if csail.exists() {
        glm_io::open_log(csail, &ReadOptions::default())
            .expect("csail")
            .take(2)
            .map(|s| s.expect("csail scan"))
            .collect()
    } else {
        bench.clone()
    };
    let dir = out.join("read_log");
    let tmp = out.join("tmp");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::create_dir_all(&tmp).unwrap();
    // Selector: 0 detected, 1 + index in LogFormat::ALL
    // (mcap, rosbag2, csm, json, carmen, csv, dat).
    for (format, name, selector) in [
        (ScanFormat::Dat, "dat", 7u8),
        (ScanFormat::Json, "json", 4),
        (ScanFormat::Csv, "csv", 6),
    ] {
        let p = tmp.join(name);
        let mut w = ScanWriter::create(&p, format).unwrap();
        for s in &scans {
            w.write(s).unwrap();
        }
        w.finish().unwrap();
        put(&dir, name, selector, &std::fs::read(&p).unwrap());
        put(
            &dir,
            &format!("{name}-detected"),
            0,
            &std::fs::read(&p).unwrap(),
        );
    }
    let carmen: String = scans
        .iter()
        .map(|s| {
            let p = s.pose.unwrap_or_default();
            let r: Vec<String> = s.scan.ranges().iter().map(|r| format!("{r:.3}")).collect();
            format!(
                "FLASER {} {} {} {} {} {} {} {} 1.0 h 1.0\nODOM 0 0 0 0 0 0 1.0 h 1.0\n",
                r.len(),
                r.join(" "),
                p.x(),
                p.y(),
                p.theta(),
                p.x(),
                p.y(),
                p.theta()
            )
        })
        .collect();
    put(
        &dir,
        "carmen",
        5,
        format!("PARAM robot_front_laser_max 50\n{carmen}").as_bytes(),
    );
    let mcap = tmp.join("m.mcap");
    let msgs: Vec<_> = scans.iter().map(LogScan::to_laser_scan).collect();
    glm_io::write_mcap_laser_scans(&mcap, "/scan", msgs.iter()).unwrap();
    put(&dir, "mcap", 1, &std::fs::read(&mcap).unwrap());
    let bag = tmp.join("bag");
    let mut w = Ros2BagWriter::create(&bag).unwrap();
    for s in &scans {
        w.write(s, None).unwrap();
    }
    w.finish().unwrap();
    for e in std::fs::read_dir(&bag).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "db3") {
            put(&dir, "rosbag2", 2, &std::fs::read(e.path()).unwrap());
        }
    }
    let csm = Path::new("../../shared/data/csm/failure2.json");
    if csm.exists() {
        put(&dir, "csm", 3, &std::fs::read(csm).unwrap());
    }
    let sj = out.join("sim_json");
    std::fs::create_dir_all(&sj).unwrap();
    put(&sj, "world", 0, b.world.to_json().as_bytes());
    put(&sj, "trajectory", 1, b.trajectory.to_json().as_bytes());
    put(&sj, "laser", 2, b.laser.to_json().as_bytes());
    let ex = out.join("extract");
    let al = out.join("align");
    std::fs::create_dir_all(&ex).unwrap();
    std::fs::create_dir_all(&al).unwrap();
    let (a, c) = (scan_bytes(&bench[0].scan), scan_bytes(&bench[1].scan));
    for k in 0..glm_extract::names().len() as u8 {
        let mut body = vec![1u8];
        body.extend_from_slice(&a);
        put(&ex, &format!("e{k}"), k, &body);
    }
    for k in 0..glm_slam::MATCHER_NAMES.len() as u8 {
        let mut body = (a.len() as u16).to_le_bytes().to_vec();
        body.extend_from_slice(&a);
        body.extend_from_slice(&c);
        put(&al, &format!("m{k}"), k, &body);
    }
    let _ = std::fs::remove_dir_all(&tmp);
    eprintln!("seeds written to {}", out.display());
}
