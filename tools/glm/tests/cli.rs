//! End-to-end tests of the `glm` binary on the fixtures in fixtures/scans and, when
//! present, on ../shared/data.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glm"))
        .args(args)
        .output()
        .expect("run glm")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixture(name: &str) -> String {
    root()
        .join("fixtures/scans")
        .join(name)
        .display()
        .to_string()
}

fn data(rel: &str) -> Option<String> {
    let p = root().join("../shared/data").join(rel);
    if p.exists() {
        Some(p.display().to_string())
    } else {
        eprintln!(
            "skipping: {} not found (the shared data folder is absent)",
            p.display()
        );
        None
    }
}

struct Tmp(PathBuf);
impl Tmp {
    fn new(name: &str) -> Tmp {
        let p = std::env::temp_dir().join(format!("glm-cli-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Tmp(p)
    }
    fn path(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
}
impl Drop for Tmp {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "glm failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// Bad input: exit code 2 and exactly one line on stderr, no panic, no backtrace.
fn bad(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.starts_with("glm: ") && !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    err
}

fn json(path: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn info_on_the_fixture() {
    let out = ok(&glm(&["info", &fixture("room.log")]));
    assert!(out.contains("format:        carmen"), "{out}");
    assert!(out.contains("scans:         3"), "{out}");
    assert!(out.contains("beams:         181"), "{out}");
    assert!(out.contains("-90.00° to 90.00°"), "{out}");
    assert!(out.contains("0.000000 to 2.000000 s"), "{out}");
    let csv = ok(&glm(&["info", &fixture("room.csv")]));
    assert!(
        csv.contains("format:        csv") && csv.contains("beams:         181"),
        "{csv}"
    );
}

#[test]
fn extract_finds_the_walls_of_the_box_room() {
    let t = Tmp::new("walls");
    let out = t.path("lines.json");
    let svg = t.path("scan.svg");
    let stdout = ok(&glm(&[
        "extract",
        &fixture("room.log"),
        "--method",
        "iepf",
        "--scan",
        "0",
        "--out",
        &out,
        "--svg",
        &svg,
    ]));
    assert!(stdout.contains("scan 0:"), "{stdout}");
    let v = json(&out);
    assert_eq!(v["method"], "iepf");
    let scan = &v["scans"][0];
    assert_eq!(scan["index"], 0);
    assert_eq!(scan["pose"]["x"], 0.0);
    let lines = scan["lines"].as_array().unwrap();
    // Sensor at the origin facing +x: walls x = 3, y = −1.5, y = 2 in view.
    for (r, a) in [
        (3.0, 0.0),
        (1.5, -std::f64::consts::FRAC_PI_2),
        (2.0, std::f64::consts::FRAC_PI_2),
    ] {
        let found = lines.iter().any(|l| {
            (l["radius"].as_f64().unwrap() - r).abs() < 0.03
                && (l["angle"].as_f64().unwrap() - a).abs() < 0.02
        });
        assert!(found, "wall r={r} α={a} not in {lines:?}");
    }
    for l in lines {
        assert_eq!(l["covariance"].as_array().unwrap().len(), 4);
        assert!(l["n_points"].as_u64().unwrap() >= 2);
        assert_eq!(l["start"].as_array().unwrap().len(), 2);
    }
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") && s.contains("<line") && s.trim_end().ends_with("</svg>"));
}

#[test]
fn extract_all_is_deterministic_and_agrees_with_single_scans() {
    let t = Tmp::new("all");
    let (a, b, one) = (t.path("a.json"), t.path("b.json"), t.path("one.json"));
    let extract_all = |out: &str| {
        ok(&glm(&[
            "extract",
            &fixture("room.log"),
            "--all",
            "--seed",
            "7",
            "--out",
            out,
            "-q",
        ]))
    };
    extract_all(&a);
    extract_all(&b);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    ok(&glm(&[
        "extract",
        &fixture("room.log"),
        "--scan",
        "2",
        "--seed",
        "7",
        "--out",
        &one,
        "-q",
    ]));
    let (all, one) = (json(&a), json(&one));
    assert_eq!(all["scans"].as_array().unwrap().len(), 3);
    assert_eq!(all["scans"][2]["lines"], one["scans"][0]["lines"]);
    // CSV: a header and one row per line.
    let csv = t.path("lines.csv");
    extract_all(&csv);
    let text = std::fs::read_to_string(&csv).unwrap();
    let total: usize = all["scans"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["lines"].as_array().unwrap().len())
        .sum();
    assert_eq!(text.lines().count(), 1 + total);
    assert!(text.starts_with("scan,timestamp,pose_x"));
    // A map figure in the world frame (the fixture has poses).
    let svg = t.path("map.svg");
    ok(&glm(&[
        "extract",
        &fixture("room.log"),
        "--all",
        "--svg",
        &svg,
        "-q",
    ]));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<polyline"));
}

#[test]
fn convert_round_trips_through_every_format() {
    let t = Tmp::new("convert");
    for to in ["json", "csv", "dat"] {
        let out = t.path(&format!("room.{to}"));
        let msg = ok(&glm(&[
            "convert",
            &fixture("room.log"),
            "--to",
            to,
            "--out",
            &out,
        ]));
        assert!(msg.starts_with("3 scans from carmen"), "{msg}");
        let info = ok(&glm(&["info", &out]));
        assert!(
            info.contains("scans:         3") && info.contains("beams:         181"),
            "{to}: {info}"
        );
        // The no-return reading of scan 1 stays invalid: 542 of 543 readings valid.
        assert!(info.contains("542 of 543"), "{to}: {info}");
    }
}

#[test]
fn bad_inputs_exit_2_with_one_line() {
    let t = Tmp::new("bad");
    let e = bad(&glm(&["info", &fixture("wrong-beams.log")]));
    assert!(
        e.contains("wrong-beams.log") && e.contains("line 1") && e.contains("181"),
        "{e}"
    );
    let garbage = t.path("garbage.log");
    std::fs::write(&garbage, "this is not a laser log\n").unwrap();
    let e = bad(&glm(&["extract", &garbage]));
    assert!(e.contains("garbage.log"), "{e}");
    let empty = t.path("empty.log");
    std::fs::write(&empty, "").unwrap();
    bad(&glm(&["info", &empty]));
    bad(&glm(&["info", &t.path("missing.log")]));
    let e = bad(&glm(&["extract", &fixture("room.log"), "--scan", "99"]));
    assert!(e.contains("the log has 3 scans"), "{e}");
    let e = bad(&glm(&["extract", &fixture("room.log"), "--method", "nope"]));
    assert!(e.contains("iepf"), "{e}");
    // `glm map` does not quietly map with another extractor either.
    let e = bad(&glm(&["map", &fixture("room.log"), "--method", "wsacge"]));
    assert!(e.contains("wsacge") && e.contains("wsac-ge"), "{e}");
    let gz = t.path("cut.log.gz");
    let full = std::fs::read(fixture("room.log")).unwrap();
    let mut enc = flate2_free_gzip(&full);
    enc.truncate(enc.len() / 2);
    std::fs::write(&gz, &enc).unwrap();
    // A truncated gzip stream (stored blocks, so the cut is mid-data).
    bad(&glm(&["info", &gz]));
    // An output format glm cannot write: refused, and nothing is written.
    let txt = t.path("x.txt");
    bad(&glm(&["extract", &fixture("room.log"), "--out", &txt]));
    assert!(!Path::new(&txt).exists());
    // Usage errors are exit code 2 as well (clap).
    assert_eq!(glm(&["extract"]).status.code(), Some(2));
}

/// A gzip member with stored (uncompressed) deflate blocks, written by hand so the
/// test needs no compression crate.
fn flate2_free_gzip(data: &[u8]) -> Vec<u8> {
    let mut out = vec![0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 255];
    let chunks: Vec<&[u8]> = data.chunks(1000).collect();
    for (i, c) in chunks.iter().enumerate() {
        out.push(if i + 1 == chunks.len() { 1 } else { 0 });
        let n = c.len() as u16;
        out.extend_from_slice(&n.to_le_bytes());
        out.extend_from_slice(&(!n).to_le_bytes());
        out.extend_from_slice(c);
    }
    out.extend_from_slice(&[0; 8]); // CRC and size (unchecked before the end)
    out
}

#[test]
fn real_csail_scan_and_bag_info() {
    let Some(csail) = data("carmen/csail-corrected.log.gz") else {
        return;
    };
    let t = Tmp::new("csail");
    let out = t.path("lines.json");
    ok(&glm(&[
        "extract", &csail, "--scan", "100", "--out", &out, "-q",
    ]));
    let v = json(&out);
    assert_eq!(v["scans"][0]["index"], 100);
    assert!(v["scans"][0]["lines"].as_array().unwrap().len() >= 3);
    let Some(bag) = data("rosbag2") else { return };
    let info = ok(&glm(&["info", &bag]));
    assert!(
        info.contains("scans:         508") && info.contains("beams:         360"),
        "{info}"
    );
    let e = bad(&glm(&["info", &bag, "--topic", "/imu_data"]));
    assert!(e.contains("/scan"), "{e}");
}

#[test]
fn mcap_and_bag_outputs_read_back() {
    let t = Tmp::new("fox");
    let log = fixture("room.log");
    let (orig, mcap, bag) = (t.path("orig.json"), t.path("lines.mcap"), t.path("bag/"));
    for out in [&orig, &mcap, &bag] {
        ok(&glm(&["extract", &log, "--all", "--out", out, "-q"]));
    }
    let lines = |path: &str| {
        let v = json(path);
        v["scans"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["lines"].as_array().unwrap().len())
            .collect::<Vec<_>>()
    };
    // The MCAP keeps the f64 scans: the same lines, exactly.
    let from_mcap = t.path("from-mcap.json");
    ok(&glm(&[
        "extract", &mcap, "--all", "--out", &from_mcap, "-q",
    ]));
    let all_lines = |path: &str| {
        let v = json(path);
        let scans = v["scans"].as_array().unwrap().clone();
        scans.iter().map(|s| s["lines"].clone()).collect::<Vec<_>>()
    };
    assert_eq!(all_lines(&orig), all_lines(&from_mcap));
    // The bag's LaserScan is float32: the same number of lines per scan.
    let from_bag = t.path("from-bag.json");
    ok(&glm(&[
        "extract",
        &t.path("bag"),
        "--all",
        "--out",
        &from_bag,
        "-q",
    ]));
    assert_eq!(lines(&orig), lines(&from_bag));
    assert!(Path::new(&t.path("bag/metadata.yaml")).is_file());
    // glm map writes an MCAP that glm info reads.
    let map = t.path("map.mcap");
    ok(&glm(&["map", &log, "--out", &map, "-q"]));
    assert!(ok(&glm(&["info", &map])).contains("mcap"));
    // A name that says no format is one error line.
    bad(&glm(&[
        "extract",
        &log,
        "--all",
        "--out",
        &t.path("lines.txt"),
    ]));
}

/// `glm map` with the pose graph writes the fused line map, an occupancy grid for
/// map_server and the trajectory; `--no-loops` is the chain and refuses `--grid`.
#[test]
fn map_writes_fused_lines_and_an_occupancy_grid() {
    let t = Tmp::new("gmap");
    let log = fixture("room.log");
    let (lines, pgm, traj, svg) = (
        t.path("lines.json"),
        t.path("grid.pgm"),
        t.path("traj.json"),
        t.path("map.svg"),
    );
    let out = ok(&glm(&[
        "map", &log, "--lines", &lines, "--grid", &pgm, "--out", &traj, "--svg", &svg,
    ]));
    assert!(out.contains("keyframes") && out.contains("loops"), "{out}");
    let v = json(&lines);
    assert_eq!(v["format"], "glm-global-lines");
    let ls = v["lines"].as_array().unwrap();
    assert!(!ls.is_empty());
    for l in ls {
        assert!(l["observations"].as_u64().unwrap() >= 1);
        assert_eq!(l["covariance"].as_array().unwrap().len(), 4);
        assert_eq!(l["spurious"].as_bool().unwrap(), l["observations"] == 1);
    }
    let yaml = std::fs::read_to_string(t.path("grid.yaml")).unwrap();
    assert!(yaml.contains("image: grid.pgm") && yaml.contains("resolution: 0.05"));
    let img = std::fs::read(&pgm).unwrap();
    assert!(img.starts_with(b"P5\n"));
    assert!(
        img.contains(&0) && img.contains(&254),
        "no occupied or free cell"
    );
    let tr = json(&traj);
    assert!(tr["keyframes"].as_u64().unwrap() >= 1);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // The chain alone: today's output, and no grid.
    ok(&glm(&["map", &log, "--no-loops", "--out", &traj, "-q"]));
    assert!(json(&traj).get("keyframes").is_none());
    bad(&glm(&["map", &log, "--no-loops", "--grid", &pgm]));
}
