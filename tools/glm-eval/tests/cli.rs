//! The `glm-eval` binary (tools/glm-eval): --json output, --world on a small fixture world, errors.
use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_glm-eval"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glm-eval-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn fixture(f: &str) -> String {
    format!("{}/tests/fixtures/{f}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn json_prints_valid_json_only() {
    let out = tmp("json");
    let o = bin()
        .args([
            "--json",
            "--scans",
            "4",
            "--methods",
            "lt,iepf",
            "--threads",
            "2",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).expect("stdout is one JSON document");
    assert_eq!(v["scans"], 4);
    assert_eq!(v["seed"], glm_sim::BENCHMARK_SEED);
    assert_eq!(v["world"], "benchmark");
    let methods = v["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 2);
    assert_eq!(methods[0]["name"], "lt");
    assert_eq!(methods[1]["name"], "iepf");
    assert_eq!(methods[0]["per_wall"].as_array().unwrap().len(), 29);
    // The same document is written to --out, with the reports and figures.
    let file = std::fs::read_to_string(out.join("results.json")).unwrap();
    assert_eq!(file, text);
    let back = glm_eval::Results::from_json(&file).unwrap();
    assert_eq!(back.methods.len(), 2);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("Table 5.4"));
    assert!(
        std::fs::read_to_string(out.join("report.md"))
            .unwrap()
            .contains("Table 3.1")
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn same_seed_same_results() {
    let run = |threads: &str| {
        let out = tmp(&format!("det{threads}"));
        let o = bin()
            .args([
                "--json",
                "--scans",
                "6",
                "--methods",
                "lt",
                "--seed",
                "11",
                "--threads",
                threads,
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success());
        let _ = std::fs::remove_dir_all(&out);
        let mut r = glm_eval::Results::from_json(&String::from_utf8(o.stdout).unwrap()).unwrap();
        for m in &mut r.methods {
            (m.mean_ms, m.median_ms, m.max_ms) = (0.0, 0.0, 0.0);
        }
        r
    };
    let a = run("1");
    assert_eq!(a.seed, 11);
    assert_eq!(a, run("2"));
}

#[test]
fn world_option_runs_a_small_fixture_world() {
    let out = tmp("world");
    let o = bin()
        .args(["--json", "--methods", "lt", "--world"])
        .arg(fixture("small-world.json"))
        .arg("--trajectory")
        .arg(fixture("small-trajectory.json"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = glm_eval::Results::from_json(&String::from_utf8(o.stdout).unwrap()).unwrap();
    assert!(r.world.ends_with("small-world.json"));
    let traj = std::fs::read_to_string(fixture("small-trajectory.json")).unwrap();
    let expected = glm_sim::Trajectory::from_json(&traj).unwrap().scan_count();
    assert!(expected > 10);
    assert_eq!(r.scans, expected);
    let m = &r.methods[0];
    assert_eq!(
        m.per_wall.iter().map(|w| w.label).collect::<Vec<_>>(),
        [0, 1, 2, 3, 4, 5]
    );
    assert!(m.lines_total > 0 && m.lines_associated > 0);
    assert!(m.recall > 0.0 && m.recall <= 1.0);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn unknown_method_and_missing_file_fail_cleanly() {
    let o = bin()
        .args(["--json", "--methods", "nope", "--out"])
        .arg(tmp("bad"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("nope") && err.contains("lt"), "{err}");
    let o = bin()
        .args([
            "--world",
            "/nonexistent/w.json",
            "--trajectory",
            "/nonexistent/t.json",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/w.json"));
    // --world needs --trajectory.
    let o = bin().args(["--world", "x.json"]).output().unwrap();
    assert!(!o.status.success());
    // `slam` refuses a mistyped extractor up front instead of mapping with another one.
    let out = tmp("bad-slam");
    let o = bin()
        .args(["slam", "--extractor", "wsacge", "--scans", "3", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("wsacge") && err.contains("wsac-ge"), "{err}");
    assert!(!out.join("results.json").exists());
}

#[test]
fn tune_sweeps_on_tuning_seeds_and_the_main_job_uses_its_file() {
    let out = tmp("tune");
    let tuned = out.join("tuned.json");
    let o = bin()
        .args([
            "tune",
            "--scans",
            "5",
            "--methods",
            "lt,smsm",
            "--seeds",
            "1001",
            "--out",
        ])
        .arg(&out)
        .arg("--tuned")
        .arg(&tuned)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = glm_eval::TunedFile::from_json(&std::fs::read_to_string(&tuned).unwrap()).unwrap();
    assert_eq!(file.tuning_seeds, [1001]);
    assert_eq!(file.evaluations_per_seed, glm_eval::EVALUATIONS_PER_SEED);
    let names: Vec<&str> = file.methods.iter().map(|m| m.method.as_str()).collect();
    assert_eq!(names, ["lt", "smsm"]);
    for m in &file.methods {
        assert_eq!(m.parameters.len(), glm_eval::PARAMETERS_PER_METHOD);
        for p in &m.parameters {
            assert!(p.grid.contains(&p.chosen) && p.grid.contains(&p.default));
        }
        // The chosen values are at least as good as the defaults on the tuning seed.
        assert!(m.f1_chosen >= m.f1_default - 5e-4, "{}", m.method);
    }
    let md = std::fs::read_to_string(out.join("tune.md")).unwrap();
    assert!(md.contains(&file.to_markdown()));
    // A reported seed is refused for tuning.
    let o = bin()
        .args(["tune", "--seeds", &glm_sim::BENCHMARK_SEED.to_string()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    // The main job with that file records the values in the report...
    let run = |seed: &str| {
        bin()
            .args(["--json", "--scans", "3", "--methods", "lt", "--seed", seed])
            .arg("--tuned")
            .arg(&tuned)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    let o = run("7");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("Tuned parameters") && md.contains(&file.to_markdown()));
    // ...and refuses to report a tuning seed.
    assert_eq!(run("1001").status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn default_run_reports_five_seeds_and_untuned_runs_defaults() {
    let out = tmp("seeds");
    let o = bin()
        .args([
            "--json",
            "--scans",
            "3",
            "--methods",
            "lt,wsac",
            "--untuned",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let f = glm_eval::ResultsFile::from_json(&String::from_utf8(o.stdout).unwrap()).unwrap();
    let over = f.over_seeds.unwrap();
    assert_eq!(over.seeds, [7, 8, 9, 10, 11]);
    assert_eq!(over.methods.len(), 2);
    assert_eq!(over.methods[1].f1.n, 5);
    assert_eq!(f.benchmark.unwrap().seed, 7);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("mean ± sd over 5 seeds") && md.contains("--untuned"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn benchmark_keeps_the_slam_rows_of_an_existing_results_json() {
    let out = tmp("slamrows");
    std::fs::create_dir_all(&out).unwrap();
    let row = r#"{"dataset": "intel", "matcher": "glm", "guess": "constant-velocity",
        "scans": 2, "rpe_trans_mean_m": 0.01, "rpe_trans_std_m": 0.0, "rpe_rot_mean_deg": 0.1,
        "rpe_rot_std_deg": 0.0, "rpe_all_trans_mean_m": 0.01, "rpe_all_rot_mean_deg": 0.1,
        "ate_m": null, "mean_ms": 1.0, "max_ms": 1.0, "extract_mean_ms": 0.2, "failures": 0,
        "success_rate": 1.0, "rotation_slope": null}"#;
    std::fs::write(out.join("results.json"), format!(r#"{{"slam": [{row}]}}"#)).unwrap();
    let o = bin()
        .args(["--json", "--scans", "2", "--methods", "lt", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["slam"][0]["dataset"], "intel");
    assert_eq!(v["methods"][0]["name"], "lt");
    let r =
        glm_eval::Results::from_json(&std::fs::read_to_string(out.join("results.json")).unwrap())
            .unwrap();
    assert_eq!(r.scans, 2);
    // `slam` adds its rows beside the benchmark's results; both stay.
    let o = bin()
        .args(["slam", "--matcher", "icp", "--scans", "3", "--out"])
        .arg(&out)
        .args(["--data", "/nonexistent"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("results.json")).unwrap();
    let f = glm_eval::ResultsFile::from_json(&text).unwrap();
    assert_eq!(f.benchmark.unwrap().methods[0].name, "lt");
    let rows: Vec<(&str, &str)> = f
        .slam
        .iter()
        .map(|r| (r.dataset.as_str(), r.matcher.as_str()))
        .collect();
    assert_eq!(rows, [("intel", "glm"), ("benchmark", "icp")]);
    // An unreadable results.json is refused by `slam` (it would lose the file).
    std::fs::write(out.join("results.json"), "[1]").unwrap();
    let o = bin()
        .args(["slam", "--matcher", "icp", "--scans", "3", "--out"])
        .arg(&out)
        .args(["--data", "/nonexistent"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn algorithms_md_gets_the_ablation_table_between_its_markers_only() {
    let out = tmp("ablation");
    std::fs::create_dir_all(&out).unwrap();
    let page = out.join("algorithms.md");
    let before = "# Page\n\nhand text\n\n<!-- glm-eval:ablation:begin -->\nstale\n\
                  <!-- glm-eval:ablation:end -->\n\nmore hand text\n";
    std::fs::write(&page, before).unwrap();
    let run = |methods: &str| {
        bin()
            .args([
                "--scans",
                "3",
                "--threads",
                "1",
                "--methods",
                methods,
                "--out",
            ])
            .arg(out.join("run"))
            .arg("--algorithms-md")
            .arg(&page)
            .output()
            .unwrap()
    };
    let o = run("wsac,wsac-ge,wsac-ge/window");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = std::fs::read_to_string(&page).unwrap();
    assert!(after.starts_with("# Page\n\nhand text\n\n<!-- glm-eval:ablation:begin -->\n"));
    assert!(after.ends_with("<!-- glm-eval:ablation:end -->\n\nmore hand text\n"));
    assert!(!after.contains("stale"), "{after}");
    assert!(after.contains("| WSAC-GE/window | static window, t_l = 10 | on | on |"));
    assert!(after.contains("Generated by `"));
    // Without an ablation to compare, or without markers: an error, the page kept.
    let o = run("wsac-ge");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("ablations"));
    std::fs::write(&page, "no markers\n").unwrap();
    let o = run("wsac-ge,wsac-ge/no-penalty");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("glm-eval:ablation:begin"));
    assert_eq!(std::fs::read_to_string(&page).unwrap(), "no markers\n");
}
