//! Tests of the `glm-sim` tool: `.dat` files of a simulation, the CLI commands and
//! their errors (including the issue's independent check of truth.json and scans.dat).
use glm_io::{DatFormat, DatShotReader};
use glm_sim::{Truth, benchmark, simulate};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_glm-sim"))
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glm-sim-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn dat_round_trip_of_a_simulation() {
    let b = benchmark();
    let sim = simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    let mut text = Vec::new();
    for s in &sim.scans {
        glm_io::write_dat_shot(
            &mut text,
            &s.pose,
            &s.angles,
            &s.ranges,
            &DatFormat::default(),
        )
        .unwrap();
    }
    assert_eq!(glm_io::detect_beams_per_shot(&text[..]), Some(361));
    let shots: Vec<_> = DatShotReader::new(&text[..], 361)
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(shots.len(), 350);
    let mut again = Vec::new();
    for (shot, scan) in shots.iter().zip(&sim.scans) {
        assert!((shot.pose.x() - scan.pose.x()).abs() <= 0.5e-4 + 1e-12);
        assert!((shot.pose.y() - scan.pose.y()).abs() <= 0.5e-4 + 1e-12);
        for k in 0..361 {
            assert!((shot.ranges[k] - scan.ranges[k]).abs() <= 0.5e-4 + 1e-12);
            assert!((shot.angles[k] - scan.angles[k]).abs() <= (0.005f64).to_radians() + 1e-12);
        }
        glm_io::write_dat_shot(
            &mut again,
            &shot.pose,
            &shot.angles,
            &shot.ranges,
            &DatFormat::default(),
        )
        .unwrap();
    }
    assert!(
        again == text,
        "rewriting what was read gives the same bytes"
    );
}

// ---------------------------------------------------------------------------
// The issue's check: an independent ray caster reads truth.json and scans.dat.

/// Distance along the ray o + t (cos φ, sin φ) to the segment a–b, solving
/// o + t d = a + u (b − a) by Cramer's rule (independent of glm-sim's code). A ray
/// running along the segment's own line meets it at its nearest point ahead.
fn independent_distance(o: (f64, f64), phi: f64, [x0, y0, x1, y1]: [f64; 4]) -> Option<f64> {
    let (d0, d1) = (phi.cos(), phi.sin());
    // [d, −(b − a)] [t, u]ᵀ = a − o
    let (m00, m01, m10, m11) = (d0, -(x1 - x0), d1, -(y1 - y0));
    let det = m00 * m11 - m01 * m10;
    let (r0, r1) = (x0 - o.0, y0 - o.1);
    if det.abs() < 1e-12 {
        let len = (x1 - x0).hypot(y1 - y0);
        let off = (r0 * d1 - r1 * d0).abs();
        if off > 1e-9 * len.max(1.0) {
            return None;
        }
        let ta = r0 * d0 + r1 * d1;
        let tb = (x1 - o.0) * d0 + (y1 - o.1) * d1;
        return (ta.max(tb) >= 0.0).then(|| ta.min(tb).max(0.0));
    }
    let t = (r0 * m11 - m01 * r1) / det;
    let u = (m00 * r1 - r0 * m10) / det;
    (t >= 0.0 && (-1e-9..=1.0 + 1e-9).contains(&u)).then_some(t)
}

/// The nearest distance over all walls, and the labels within 1e-9 of it (ties).
fn independent_cast(o: (f64, f64), phi: f64, walls: &[(i64, [f64; 4])]) -> Option<(f64, Vec<i64>)> {
    let d: Vec<(i64, f64)> = walls
        .iter()
        .filter_map(|&(l, w)| independent_distance(o, phi, w).map(|t| (l, t)))
        .collect();
    let best = d.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
    if best.is_infinite() {
        return None;
    }
    Some((
        best,
        d.iter()
            .filter(|x| x.1 <= best + 1e-9)
            .map(|x| x.0)
            .collect(),
    ))
}

fn parse_dat_numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect()
}

#[test]
fn cli_benchmark_passes_an_independent_check_and_is_reproducible() {
    let dir = temp_dir("check");
    let (a, b) = (dir.join("a"), dir.join("b"));
    for d in [&a, &b] {
        expect_success(bin().args(["benchmark", "--out", d.to_str().unwrap(), "--seed", "7"]));
    }
    for f in ["scans.dat", "truth.json", "world.svg"] {
        let x = std::fs::read(a.join(f)).unwrap();
        let y = std::fs::read(b.join(f)).unwrap();
        assert!(x == y, "{f} differs between two runs with the same seed");
    }
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("truth.json")).unwrap()).unwrap();
    assert_eq!(truth["seed"], 7);
    let laser = &truth["laser"];
    let g = |k: &str| laser[k].as_f64().unwrap();
    let (amin, amax, res, sigma, max_range) = (
        g("angle_min"),
        g("angle_max"),
        g("resolution"),
        g("sigma"),
        g("max_range"),
    );
    let n = ((amax - amin) / res).round() as usize + 1;
    assert_eq!(n, 361);
    let walls: Vec<(i64, [f64; 4])> = truth["walls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| {
            let f = |k: &str| w[k].as_f64().unwrap();
            (
                w["label"].as_i64().unwrap(),
                [f("x0"), f("y0"), f("x1"), f("y1")],
            )
        })
        .collect();
    let scans = truth["scans"].as_array().unwrap();
    assert_eq!(scans.len(), 350);
    let numbers = parse_dat_numbers(&std::fs::read_to_string(a.join("scans.dat")).unwrap());
    assert_eq!(numbers.len(), 350 * (3 + 2 * n));

    let mut counts = BTreeMap::new();
    let (mut sum2, mut nc, mut label_mismatch) = (0.0, 0usize, 0usize);
    for (i, scan) in scans.iter().enumerate() {
        let shot = &numbers[i * (3 + 2 * n)..(i + 1) * (3 + 2 * n)];
        let pose = &scan["pose"];
        let (x, y, th) = (
            pose["x"].as_f64().unwrap(),
            pose["y"].as_f64().unwrap(),
            pose["theta"].as_f64().unwrap(),
        );
        // The pose line holds the true pose in mm and degrees.
        assert!((shot[0] - 1000.0 * x).abs() <= 0.05 + 1e-9);
        assert!((shot[1] - 1000.0 * y).abs() <= 0.05 + 1e-9);
        let dth = (shot[2] - th.to_degrees() + 180.0).rem_euclid(360.0) - 180.0;
        assert!(dth.abs() <= 0.005 + 1e-9);
        let cases: Vec<char> = scan["cases"].as_str().unwrap().chars().collect();
        let hits = scan["hit"].as_array().unwrap();
        assert_eq!((cases.len(), hits.len()), (n, n));
        for k in 0..n {
            let rel = amin + k as f64 * res;
            assert!((shot[3 + 2 * k] - rel.to_degrees()).abs() <= 0.005 + 1e-9);
            let range = shot[4 + 2 * k] / 1000.0;
            *counts.entry(cases[k]).or_insert(0usize) += 1;
            let mine = independent_cast((x, y), th + rel, &walls).filter(|h| h.0 < max_range);
            let label = hits[k].as_i64().unwrap();
            let agrees = match &mine {
                None => label == -1,
                Some((_, labels)) => labels.contains(&label),
            };
            if !agrees {
                eprintln!("scan {i} beam {k}: mine {mine:?} truth {label}");
                label_mismatch += 1;
                continue;
            }
            let mine = mine.map(|(d, _)| (label, d));
            match (cases[k], mine) {
                (_, None) | ('A', _) => assert_eq!(range, max_range),
                ('B', Some((_, d))) => assert!(range < d + 0.5e-4, "B reading {range} ≥ {d}"),
                ('C', Some((_, d))) => {
                    sum2 += (range - d) * (range - d);
                    nc += 1;
                }
                (c, _) => panic!("bad case letter {c}"),
            }
        }
    }
    // Ties at corners may be labelled either way; they are vanishingly rare.
    assert!(
        label_mismatch <= 5,
        "{label_mismatch} beams disagree on the wall hit"
    );
    let total = (350 * n) as f64;
    for (c, p) in [('A', 0.10), ('B', 0.25), ('C', 0.65)] {
        let f = counts[&c] as f64 / total;
        assert!((f - p).abs() <= 0.015, "case {c}: {f}");
    }
    let sd = (sum2 / nc as f64).sqrt();
    assert!((sd / sigma - 1.0).abs() <= 0.05, "case-C noise sd {sd}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_run_and_render() {
    let dir = temp_dir("run");
    let root = workspace_root();
    let laser = dir.join("laser.json");
    let l = glm_sim::Laser {
        resolution: 1f64.to_radians(),
        ..glm_sim::Laser::default()
    };
    std::fs::write(&laser, l.to_json()).unwrap();
    expect_success(
        bin()
            .args(["run", "--world"])
            .arg(root.join("crates/glm-sim/data/office-world.json"))
            .arg("--trajectory")
            .arg(root.join("crates/glm-sim/data/office-trajectory.json"))
            .arg("--laser")
            .arg(&laser)
            .arg("--out")
            .arg(dir.join("r"))
            .args(["--seed", "3"]),
    );
    let truth =
        Truth::from_json(&std::fs::read_to_string(dir.join("r/truth.json")).unwrap()).unwrap();
    assert_eq!(truth.seed, 3);
    assert_eq!(truth.scans[0].hit.len(), 181);
    let svg = dir.join("fig.svg");
    expect_success(
        bin()
            .args(["render", "--world"])
            .arg(root.join("crates/glm-sim/data/office-world.json"))
            .arg("--truth")
            .arg(dir.join("r/truth.json"))
            .args(["--scan", "20", "--out"])
            .arg(&svg),
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert!(text.contains("<polyline") && text.contains("<circle"));
    // No temporary files are left behind, by render (dir) nor by run (dir/r).
    let leftovers: Vec<_> = [dir.clone(), dir.join("r")]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap())
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs the CLI and expects success (its stderr is the failure message).
fn expect_success(cmd: &mut Command) {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs the CLI, expects exit code 2 and a one-line error mentioning `needle`.
fn expect_error(args: &[&str], needle: &str) {
    let out = bin().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "{err:?} should mention {needle:?}");
}

#[test]
fn cli_errors_exit_with_code_2() {
    let dir = temp_dir("errors");
    let root = workspace_root();
    let traj = root.join("crates/glm-sim/data/office-trajectory.json");
    let traj = traj.to_str().unwrap();
    let world = root.join("crates/glm-sim/data/office-world.json");
    let world = world.to_str().unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    // `run` on the office trajectory with the world `w`.
    let expect_world_error = |w: &str, needle: &str| {
        expect_error(
            &["run", "--world", w, "--trajectory", traj, "--out", out],
            needle,
        )
    };
    let missing = dir.join("missing.json");
    let missing = missing.to_str().unwrap();
    expect_world_error(missing, "cannot read");
    let bad = write("bad.json", "{\"walls\": [");
    expect_world_error(&bad, "bad world JSON");
    let nan = write(
        "nan.json",
        r#"{"walls": [{"label": 0, "x0": NaN, "y0": 0, "x1": 1, "y1": 0}]}"#,
    );
    expect_world_error(&nan, "bad world JSON");
    let huge = write(
        "huge.json",
        r#"{"walls": [{"label": 0, "x0": 1e999, "y0": 0, "x1": 1, "y1": 0}]}"#,
    );
    expect_world_error(&huge, "huge.json");
    let zero = write(
        "zero.json",
        r#"{"walls": [{"label": 4, "x0": 1, "y0": 2, "x1": 1, "y1": 2}]}"#,
    );
    expect_world_error(&zero, "zero length");
    let empty = write("empty.json", r#"{"walls": []}"#);
    expect_world_error(&empty, "no walls");
    let dup = write(
        "dup.json",
        r#"{"walls": [{"label": 1, "x0": 0, "y0": 0, "x1": 1, "y1": 0}, {"label": 1, "x0": 0, "y0": 1, "x1": 1, "y1": 1}]}"#,
    );
    expect_world_error(&dup, "duplicate");
    let action = write(
        "action.json",
        r#"{"start": {"x": 1, "y": 1, "theta": 0}, "macro": {"step": 0.1, "turn": 0.1, "actions": ["fire", "teleport"]}}"#,
    );
    expect_error(
        &[
            "run",
            "--world",
            world,
            "--trajectory",
            &action,
            "--out",
            out,
        ],
        "teleport",
    );
    let laser = write("laser.json", r#"{"angle_min": 0}"#);
    expect_error(
        &[
            "run",
            "--world",
            world,
            "--trajectory",
            traj,
            "--laser",
            &laser,
            "--out",
            out,
        ],
        "bad laser JSON",
    );
    expect_error(&["render", "--world", &empty, "--out", out], "no walls");
    expect_error(
        &[
            "render", "--world", world, "--truth", missing, "--scan", "1", "--out", out,
        ],
        "cannot read",
    );
    assert!(!Path::new(out).exists(), "nothing is written on error");
    let _ = std::fs::remove_dir_all(&dir);
}
