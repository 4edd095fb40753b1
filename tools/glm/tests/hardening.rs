//! Regression tests of issue 16 for the `glm` binary: outputs that would destroy the
//! input or a special file are refused (exit 2, one line), temporary files go on every
//! path (errors, Ctrl-C, SIGTERM), logs without scans are errors, and the README's
//! csail figure is the one its command makes.
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn glm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glm"))
        .args(args)
        .output()
        .expect("run glm")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("glm-hard-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// Exit 2 and one line on stderr that contains `needle`.
fn refused(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn an_output_that_is_the_input_or_not_a_regular_file_is_refused() {
    let d = tmp("out");
    let input = d.join("room.csv");
    std::fs::copy(root().join("fixtures/scans/room.csv"), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let s = |p: &Path| p.display().to_string();
    let i = s(&input);
    refused(&glm(&["extract", &i, "--all", "--out", &i]), "is the input");
    refused(
        &glm(&["convert", &i, "--to", "csv", "--out", &i]),
        "is the input",
    );
    let hard = d.join("hard.csv");
    std::fs::hard_link(&input, &hard).unwrap();
    refused(
        &glm(&["convert", &i, "--to", "csv", "--out", &s(&hard)]),
        "is the input",
    );
    #[cfg(unix)]
    {
        let link = d.join("link.csv");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        refused(
            &glm(&["convert", &i, "--to", "csv", "--out", &s(&link)]),
            "symbolic link",
        );
        refused(
            &glm(&["convert", &s(&link), "--to", "json", "--out", &i]),
            "is the input",
        );
        refused(
            &glm(&["convert", &i, "--to", "csv", "--out", "/dev/null"]),
            "not a regular file",
        );
    }
    refused(
        &glm(&["convert", &i, "--to", "csv", "--out", &s(&d)]),
        "a directory",
    );
    refused(
        &glm(&[
            "extract",
            &i,
            "--all",
            "--out-format",
            "json",
            "--out",
            &s(&d),
        ]),
        "a directory",
    );
    refused(&glm(&["extract", &i, "--svg", &i]), "is the input");
    assert_eq!(
        std::fs::read(&input).unwrap(),
        before,
        "the input is intact"
    );
    assert_eq!(names(&d), ["hard.csv", "link.csv", "room.csv"]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_log_without_scans_is_an_error_and_convert_writes_nothing() {
    let d = tmp("empty");
    let log = d.join("odom.log");
    std::fs::write(&log, "ODOM 1 2 0.5 0 0 0 3.0 h 3.0\n").unwrap();
    let l = log.display().to_string();
    refused(&glm(&["info", &l]), "no scans");
    let out = d.join("o.dat");
    refused(
        &glm(&[
            "convert",
            &l,
            "--to",
            "dat",
            "--out",
            &out.display().to_string(),
        ]),
        "no scans",
    );
    assert_eq!(names(&d), ["odom.log"], "no output, no temporary file");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_reproductions_exit_2_with_one_line() {
    let d = tmp("repro");
    let h = d.join("h.mcap");
    std::fs::write(&h, b"\x89MCAP0\r\n\x01\x00\x00\x00\x00\x00\x00\x00\x40ros2").unwrap();
    refused(&glm(&["info", &h.display().to_string()]), "exceeds limit");
    #[cfg(unix)]
    refused(
        &glm(&["info", "--format", "carmen", "/dev/zero"]),
        "longer than 32 MiB",
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Ctrl-C and SIGTERM during `extract --all` leave neither a temporary file nor a
/// partial output.
#[cfg(unix)]
#[test]
fn signals_remove_the_temporary_file() {
    let log = root().join("../shared/data/carmen/freiburg-079-corrected.log.gz");
    if !log.exists() {
        eprintln!("skipping: {} not found", log.display());
        return;
    }
    for signal in ["INT", "TERM"] {
        let d = tmp(&format!("sig-{signal}"));
        let out = d.join("lines.json");
        let child = Command::new(env!("CARGO_BIN_EXE_glm"))
            .args(["extract", &log.display().to_string(), "--all", "--out"])
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the temporary file exists (the run takes many seconds).
        let t0 = std::time::Instant::now();
        while names(&d).is_empty() && t0.elapsed().as_secs() < 20 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert_eq!(names(&d).len(), 1, "a temporary file while running");
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let result = child.wait_with_output().unwrap();
        assert_eq!(result.status.code(), Some(130), "{signal}");
        assert!(names(&d).is_empty(), "{signal}: left {:?}", names(&d));
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// Runs `glm ARGS… --svg TMP` from the repository root, as the README does (its
/// command holds `readme_command`), and checks that `figure` is what it draws; skips
/// when `log` (from the root) is absent.
fn readme_figure_is_current(log: &str, readme_command: &str, args: &[&str], figure: &str) {
    if !root().join(log).exists() {
        eprintln!("skipping: {log} not found");
        return;
    }
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(
        readme.contains(readme_command),
        "the README's command changed: update this test"
    );
    let name = Path::new(figure).file_stem().unwrap().to_string_lossy();
    let d = tmp(&format!("readme-{name}"));
    let svg = d.join("figure.svg");
    let out = Command::new(env!("CARGO_BIN_EXE_glm"))
        .current_dir(root())
        .args(args)
        .arg(log)
        .arg("--svg")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fresh = std::fs::read_to_string(&svg).unwrap();
    let tracked = std::fs::read_to_string(root().join(figure)).unwrap();
    assert!(
        fresh == tracked,
        "{figure} is stale: run the README's command that writes it ({readme_command} …)"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The README's csail figure is exactly what the README's command draws (regenerate
/// with that command when an extractor changes).
#[test]
fn the_readme_csail_figure_is_current() {
    readme_figure_is_current(
        "../shared/data/carmen/csail-corrected.log.gz",
        "--scan 100 --svg docs/figures/csail-scan-100.svg",
        &["extract", "--scan", "100"],
        "docs/figures/csail-scan-100.svg",
    );
}

/// The README's global map is what its command draws (regenerate it when the
/// extractor, the matcher or the pose graph changes).
#[test]
fn the_readme_intel_map_is_current() {
    readme_figure_is_current(
        "../shared/data/carmen/intel-corrected.log.gz",
        "map ../shared/data/carmen/intel-corrected.log.gz --no-odometry \\\n    --svg docs/figures/intel-map.svg",
        &["map", "--no-odometry"],
        "docs/figures/intel-map.svg",
    );
}
