//! Regression tests of issue 16 for `glm-eval`: `--out` is checked before any work,
//! and an error's cause is printed once.
use std::process::Command;

#[test]
fn an_out_that_is_a_file_is_refused_before_working() {
    let d = std::env::temp_dir().join(format!("glm-eval-hard-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("results.txt");
    std::fs::write(&file, "keep").unwrap();
    let t0 = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_glm-eval"))
        .args(["--out"])
        .arg(&file)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("not a directory"), "{err}");
    assert!(t0.elapsed().as_secs() < 5, "checked before simulating");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
    // A missing laser file: its cause once, not twice.
    let out = Command::new(env!("CARGO_BIN_EXE_glm-eval"))
        .args(["--laser", "/nonexistent/laser.json", "--out"])
        .arg(d.join("o"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
