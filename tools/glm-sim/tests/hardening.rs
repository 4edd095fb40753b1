//! Regression tests of issue 16 for `glm-sim run/benchmark`: a run too large to hold
//! is refused up front with its size in the error; benchmark writes its three files
//! or none, and says what it wrote.
use std::path::PathBuf;
use std::process::{Command, Output};

fn sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glm-sim"))
        .args(args)
        .output()
        .expect("run glm-sim")
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("glm-sim-hard-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn refused(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
}

#[test]
fn runs_beyond_the_reading_limit_are_refused_with_their_size() {
    let d = tmp("big");
    let world = d.join("w.json");
    std::fs::write(
        &world,
        r#"{"walls":[{"label":1,"x0":-5,"y0":5,"x1":25,"y1":5}]}"#,
    )
    .unwrap();
    // 79 bytes: a 20 m leg at a 0.1 mm step.
    let traj = d.join("t.json");
    std::fs::write(
        &traj,
        r#"{"start":{"x":0,"y":0,"theta":0},"path":{"waypoints":[[20,0]],"step":0.0001}}"#,
    )
    .unwrap();
    let out = d.join("out");
    let s = |p: &PathBuf| p.display().to_string();
    refused(
        &sim(&[
            "run",
            "--world",
            &s(&world),
            "--trajectory",
            &s(&traj),
            "--out",
            &s(&out),
        ]),
        "more than the limit of 20000000",
    );
    // A laser of half a million beams (0.000006 rad steps), fired 40 times.
    let laser = d.join("l.json");
    std::fs::write(
        &laser,
        r#"{"angle_min": -1.5707963267948966, "angle_max": 1.5707963267948966, "resolution": 0.000006, "sigma": 0.02, "max_range": 32.0, "p_a": 0.1, "p_b": 0.25, "p_c": 0.65}"#,
    )
    .unwrap();
    let fire = d.join("fire.json");
    std::fs::write(
        &fire,
        r#"{"start":{"x":0,"y":0,"theta":0},"macro":{"step":0.1,"turn":0.1,"actions":["fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire","fire"]}}"#,
    )
    .unwrap();
    refused(
        &sim(&[
            "run",
            "--world",
            &s(&world),
            "--trajectory",
            &s(&fire),
            "--laser",
            &s(&laser),
            "--out",
            &s(&out),
        ]),
        "readings",
    );
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn benchmark_writes_all_files_or_none_and_says_so() {
    let d = tmp("bench");
    // truth.json cannot be written (a directory is in the way): nothing is written.
    std::fs::create_dir_all(d.join("truth.json")).unwrap();
    refused(
        &sim(&["benchmark", "--out", &d.display().to_string()]),
        "truth.json",
    );
    let mut left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    left.sort();
    assert_eq!(left, ["truth.json"], "no scans.dat, no temporary file");
    std::fs::remove_dir(d.join("truth.json")).unwrap();
    let out = sim(&["benchmark", "--out", &d.display().to_string()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains("350 scans") && said.contains("scans.dat, truth.json, world.svg"),
        "{said}"
    );
    for f in ["scans.dat", "truth.json", "world.svg"] {
        assert!(d.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
