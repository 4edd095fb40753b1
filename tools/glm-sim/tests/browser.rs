//! End-to-end test of the editor in real headless Chromium, driven over WebDriver
//! (Debian's chromium + chromedriver): draw a polygon room with the mouse, place the
//! robot, record a macro with keys and buttons, run, compare the downloaded truth.json
//! with the CLI's for the saved world and trajectory, delete a wall, show a bad laser
//! field's error, load the benchmark world and run it.
//!
//! Skips (with a message) only when the browser is not installed. Set
//! `GLM_SCREENSHOT=path.png` to save the editor showing the benchmark.
mod common;
use common::Server;
use common::webdriver::{Browser, button, find_browser, move_to};
use serde_json::{Value, json};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn wait_file(dir: &Path, name: &str) -> Vec<u8> {
    let t0 = Instant::now();
    let p = dir.join(name);
    loop {
        if p.exists()
            && !dir.join(format!("{name}.crdownload")).exists()
            && let Ok(b) = std::fs::read(&p)
            && !b.is_empty()
        {
            return b;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(15),
            "download {name} did not arrive"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn client(b: &Browser, x: f64, y: f64) -> (f64, f64) {
    let v = b.js(
        "return glm.worldToClient(arguments[0], arguments[1]);",
        json!([x, y]),
    );
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn the_editor_in_headless_chromium() {
    let (chromium, driver) = match find_browser() {
        Ok(p) => p,
        Err(why) => {
            eprintln!("SKIPPED the browser test: {why}");
            return;
        }
    };
    let started = Instant::now();
    let server = Server::start(&[]);
    let tmp = tempfile::tempdir().unwrap();
    let (profile, downloads) = (tmp.path().join("profile"), tmp.path().join("downloads"));
    std::fs::create_dir_all(&downloads).unwrap();
    let b = Browser::start(&chromium, &driver, &profile, &downloads);
    b.goto(&server.url);
    b.wait_for("the page", "return document.body.dataset.ready === '1' && document.getElementById('laser-beams').textContent;", 15);

    // A polygon room by mouse: four clicks, the secondary button closes it.
    b.click("[data-mode=polygon]");
    let corners = [(1.0, 1.0), (6.0, 1.0), (6.0, 5.0), (1.0, 5.0)];
    let mut acts = Vec::new();
    for &(x, y) in &corners {
        let (cx, cy) = client(&b, x, y);
        acts.extend([move_to(cx, cy, 20), button(true, 0), button(false, 0)]);
    }
    acts.extend([button(true, 2), button(false, 2)]);
    b.mouse(acts);
    let walls = b.js(
        "return glm.state.walls.map(w => [w.label, w.x0, w.y0, w.x1, w.y1]);",
        json!([]),
    );
    assert_eq!(
        walls,
        json!([
            [0, 1, 1, 6, 1],
            [1, 6, 1, 6, 5],
            [2, 6, 5, 1, 5],
            [3, 1, 5, 1, 1]
        ]),
        "the room's walls"
    );
    assert_eq!(
        b.js(
            "return document.querySelectorAll('#walls tbody tr').length;",
            json!([])
        ),
        4
    );
    // A polygon started then cancelled with the middle button adds nothing.
    let (cx, cy) = client(&b, 2.0, 2.0);
    let (dx, dy) = client(&b, 3.0, 2.0);
    b.mouse(vec![
        move_to(cx, cy, 10),
        button(true, 0),
        button(false, 0),
        move_to(dx, dy, 10),
        button(true, 1),
        button(false, 1),
    ]);
    assert_eq!(
        b.js(
            "return glm.state.walls.length + (glm.state.poly ? 100 : 0);",
            json!([])
        ),
        4
    );

    // The robot: press at (2, 2), drag north, release.
    b.click("[data-mode=robot]");
    let (px, py) = client(&b, 2.0, 2.0);
    let (qx, qy) = client(&b, 2.0, 3.5);
    b.mouse(vec![
        move_to(px, py, 10),
        button(true, 0),
        move_to(qx, qy, 100),
        button(false, 0),
    ]);
    let start = b.js("return glm.state.start;", json!([]));
    assert_eq!(
        (start["x"].as_f64(), start["y"].as_f64()),
        (Some(2.0), Some(2.0))
    );
    let theta = start["theta"].as_f64().unwrap();
    assert!(
        (theta - std::f64::consts::FRAC_PI_2).abs() < 0.05,
        "heading {theta}"
    );

    // A macro: record with keys (fire after each motion), then one fire by button.
    b.click("#rec");
    let (up, right, space) = ("\u{E013}", "\u{E014}", " ");
    b.keys(&[up, up, up, up, right, right, up, up, space]);
    b.click("#rec");
    b.click("[data-action=fire]");
    let actions = b.js("return glm.state.actions;", json!([]));
    assert_eq!(actions.as_array().unwrap().len(), 18, "{actions}");
    assert_eq!(
        actions
            .as_array()
            .unwrap()
            .iter()
            .filter(|a| *a == "fire")
            .count(),
        10
    );
    b.wait_for(
        "the planned trajectory",
        "return document.getElementById('traj-info').dataset.scans === '10';",
        10,
    );

    // Run on the server; the scan count is the macro's fires.
    b.click("#run");
    let scans = b.wait_for(
        "the run",
        "return document.getElementById('run-info').dataset.scans;",
        20,
    );
    assert_eq!(scans, json!("10"));
    b.js("glm.showScan(5);", json!([]));
    assert!(
        b.js(
            "return document.getElementById('scan-label').textContent;",
            json!([])
        ) == json!("scan 6 / 10")
    );

    // Save the world and trajectory, download truth.json: the CLI agrees byte for byte.
    b.click("#save-world");
    b.click("#save-trajectory");
    b.click("#dl-truth");
    let world: Value = serde_json::from_slice(&wait_file(&downloads, "world.json")).unwrap();
    assert_eq!(world["walls"].as_array().unwrap().len(), 4);
    wait_file(&downloads, "trajectory.json");
    let truth = wait_file(&downloads, "truth.json");
    let cli = tmp.path().join("cli");
    let ok = Command::new(env!("CARGO_BIN_EXE_glm-sim"))
        .args(["run", "--seed", "7", "--world"])
        .arg(downloads.join("world.json"))
        .arg("--trajectory")
        .arg(downloads.join("trajectory.json"))
        .arg("--out")
        .arg(&cli)
        .status()
        .unwrap()
        .success();
    assert!(ok, "glm-sim run on the saved files");
    let cli_truth = std::fs::read(cli.join("truth.json")).unwrap();
    assert!(
        truth == cli_truth,
        "the downloaded truth.json differs from the CLI's"
    );
    let t: Value = serde_json::from_slice(&truth).unwrap();
    assert_eq!(t["scans"].as_array().unwrap().len(), 10);

    // Delete a wall: select it by clicking on it, then the Delete key.
    b.click("[data-mode=select]");
    let (mx, my) = client(&b, 3.5, 1.0);
    b.mouse(vec![move_to(mx, my, 10), button(true, 0), button(false, 0)]);
    assert_eq!(b.js("return glm.state.selected;", json!([])), 0);
    b.keys(&["\u{E017}"]);
    let labels = b.js("return glm.state.walls.map(w => w.label);", json!([]));
    assert_eq!(labels, json!([1, 2, 3]));
    assert_eq!(
        b.js(
            "return document.getElementById('wall-count').textContent;",
            json!([])
        ),
        "(3)"
    );

    // A line: press, drag, release. Then move it by dragging, and edit it in the list.
    b.click("[data-mode=line]");
    let (ax, ay) = client(&b, 2.0, 4.5);
    let (bx, by) = client(&b, 5.0, 4.5);
    b.mouse(vec![
        move_to(ax, ay, 10),
        button(true, 0),
        move_to(bx, by, 100),
        button(false, 0),
    ]);
    let last = "const w = glm.state.walls[glm.state.walls.length - 1]; return [w.label, w.x0, w.y0, w.x1, w.y1];";
    assert_eq!(b.js(last, json!([])), json!([4, 2, 4.5, 5, 4.5]));
    b.click("[data-mode=select]");
    let (mx, my) = client(&b, 3.5, 4.5);
    let (nx, ny) = client(&b, 3.5, 4.0);
    b.mouse(vec![
        move_to(mx, my, 10),
        button(true, 0),
        move_to(nx, ny, 100),
        button(false, 0),
    ]);
    assert_eq!(b.js(last, json!([])), json!([4, 2, 4, 5, 4]));
    b.type_into("#walls tbody tr:last-child input[data-k=x1]", "5.5");
    b.click("#laser-beams");
    assert_eq!(b.js(last, json!([])), json!([4, 2, 4, 5.5, 4]));

    // A sonar ring from the robot extras: the run returns its readings.
    b.click("#side details:nth-of-type(4) summary");
    b.click("#sonar-on");
    b.wait_for(
        "the sonar fields",
        "return document.getElementById('sonar-count');",
        5,
    );
    b.click("#run");
    b.wait_for(
        "the sonar run",
        "const r = glm.state.run; return r && r.robot.sonar && r.shots[0].sonar.length === 16;",
        20,
    );
    b.click("#sonar-on");

    // A bad laser field shows the server's message next to it, and a run is refused.
    b.type_into("#laser-resolution", "0");
    let msg = b.wait_for(
        "the field error",
        "return document.getElementById('err-laser-resolution').textContent;",
        10,
    );
    assert_eq!(msg, json!("must be > 0"));
    b.click("#run");
    let err = b.wait_for(
        "the run error",
        "const e = document.getElementById('error'); return !e.hidden && e.textContent;",
        10,
    );
    assert!(err.as_str().unwrap().contains("resolution"), "{err}");

    // Load the benchmark world (it also resets the laser) and run it.
    b.click("#btn-benchmark");
    b.wait_for("the benchmark", "return document.getElementById('wall-count').textContent === '(29)' && document.getElementById('traj-info').dataset.scans === '350';", 10);
    assert_eq!(
        b.js(
            "return document.getElementById('err-laser-resolution').textContent;",
            json!([])
        ),
        ""
    );
    b.click("#run");
    let scans = b.wait_for("the benchmark run", "return document.getElementById('run-info').dataset.scans === '350' && document.getElementById('run-info').dataset.scans;", 30);
    assert_eq!(scans, json!("350"));
    b.js("glm.showScan(200);", json!([]));
    let lines = b.js("return glm.state.run.shots[200].lines.length;", json!([]));
    assert!(
        lines.as_u64().unwrap() > 3,
        "wsac-ge lines in scan 200: {lines}"
    );
    if let Some(path) = std::env::var_os("GLM_SCREENSHOT") {
        std::fs::write(&path, b.screenshot()).unwrap();
    }
    let took = started.elapsed();
    eprintln!("browser test took {took:.1?}");
    assert!(took < Duration::from_secs(60), "took {took:?}");
}
