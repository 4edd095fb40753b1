//! API tests of `glm-sim serve` against the real server on an ephemeral port.
mod common;
use common::{Server, http, json};
use serde_json::{Value, json};
use std::process::Command;

fn benchmark_request(server: &Server) -> Value {
    let (status, b) = json("GET", server.host(), "/api/benchmark", &Value::Null);
    assert_eq!(status, 200);
    json!({"world": b["world"], "trajectory": b["trajectory"], "laser": b["laser"], "seed": 7})
}

fn cli_benchmark(seed: u64) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let ok = Command::new(env!("CARGO_BIN_EXE_glm-sim"))
        .args(["benchmark", "--seed", &seed.to_string(), "--out"])
        .arg(dir.path())
        .status()
        .unwrap()
        .success();
    assert!(ok);
    dir
}

#[test]
fn page_and_assets_are_embedded_and_self_contained() {
    let s = Server::start(&[]);
    for (path, needle) in [
        ("/", "<canvas"),
        ("/app.js", "api/run"),
        ("/view.js", "pointerdown"),
        ("/app.css", "#canvas"),
    ] {
        let (status, body) = http("GET", s.host(), path, None);
        let text = String::from_utf8(body).unwrap();
        assert_eq!(status, 200, "{path}");
        assert!(text.contains(needle), "{path} lacks {needle}");
        // No external network resources.
        assert!(
            !text.contains("http://") && !text.contains("https://"),
            "{path} links outside"
        );
    }
    let (status, info) = json("GET", s.host(), "/api/info", &Value::Null);
    assert_eq!(status, 200);
    let names: Vec<&str> = info["extractors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(names, glm_extract::names());
    assert_eq!(info["limits"]["scans"], 5000);
    let (status, w) = json("GET", s.host(), "/api/world", &Value::Null);
    assert_eq!((status, &w["world"]), (200, &Value::Null));
}

#[test]
fn exports_match_the_cli_byte_for_byte_and_the_run_streams_progress() {
    let s = Server::start(&[]);
    let req = benchmark_request(&s);
    let cli = cli_benchmark(7);
    let body = req.to_string();
    for file in ["truth.json", "scans.dat"] {
        let (status, bytes) = http(
            "POST",
            s.host(),
            &format!("/api/export/{file}"),
            Some(body.as_bytes()),
        );
        assert_eq!(status, 200, "{file}");
        assert!(
            bytes == std::fs::read(cli.path().join(file)).unwrap(),
            "{file} differs from the CLI's"
        );
    }
    let mut r = req.clone();
    r["extractor"] = json!("iepf");
    let (status, bytes) = http("POST", s.host(), "/api/run", Some(r.to_string().as_bytes()));
    assert_eq!(status, 200);
    let lines: Vec<Value> = String::from_utf8(bytes)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let (last, progress) = lines.split_last().unwrap();
    assert!(progress.len() >= 10, "progress lines: {}", progress.len());
    let done: Vec<u64> = progress
        .iter()
        .filter(|p| p["progress"]["phase"] == "simulate")
        .map(|p| p["progress"]["done"].as_u64().unwrap())
        .collect();
    assert!(done.windows(2).all(|w| w[0] < w[1]) && done.last() == Some(&350));
    let result = &last["result"];
    assert_eq!(result["scans"], 350);
    let shots = result["shots"].as_array().unwrap();
    assert_eq!(shots.len(), 350);
    let c = &result["cases"];
    let total = c["A"].as_u64().unwrap() + c["B"].as_u64().unwrap() + c["C"].as_u64().unwrap();
    assert_eq!(total, 350 * 361);
    // The streamed ranges are the truth's scans, and iepf finds lines in every scan.
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    for k in [0, 200, 349] {
        let ranges: Vec<f64> = shots[k]["lasers"][0]["ranges"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(ranges, sim.scans[k].ranges);
        assert!(
            !shots[k]["lines"].as_array().unwrap().is_empty(),
            "scan {k} has no lines"
        );
    }
}

#[test]
fn invalid_input_gets_a_4xx_json_error_and_the_server_keeps_serving() {
    let s = Server::start(&[]);
    let h = s.host();
    let req = benchmark_request(&s);
    let expect = |status: u16, v: &Value, part: &str, has: &str| {
        assert!((400..500).contains(&status), "{status} {v}");
        assert_eq!(v["part"], part, "{v}");
        assert!(v["error"].as_str().unwrap().contains(has), "{v}");
    };
    // Zero-length wall.
    let (st, v) = json(
        "POST",
        h,
        "/api/world",
        &json!({"walls": [{"label": 0, "x0": 1, "y0": 1, "x1": 1, "y1": 1}]}),
    );
    expect(st, &v, "world", "zero length");
    // NaN cannot be written in JSON: a bad-JSON 400.
    let (st, bytes) = http("POST", h, "/api/laser", Some(b"{\"angle_min\": NaN}"));
    let v: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(st, 400);
    expect(st, &v, "request", "bad JSON");
    // Probabilities not summing to 1: the field is named.
    let mut laser = req["laser"].clone();
    laser["p_b"] = json!(0.5);
    let (st, v) = json("POST", h, "/api/laser", &laser);
    expect(st, &v, "laser", "must be 1");
    assert_eq!(v["field"], "p_c");
    // Unknown action.
    let t = json!({"start": {"x": 1, "y": 1, "theta": 0}, "macro": {"step": 0.1, "turn": 0.1, "actions": ["forward", "moonwalk"]}});
    let (st, v) = json("POST", h, "/api/trajectory", &t);
    expect(st, &v, "trajectory", "moonwalk");
    // Unknown extractor, both laser and robot, unknown field, bad seed.
    let mut r = req.clone();
    r["extractor"] = json!("magic");
    let (st, v) = json("POST", h, "/api/run", &r);
    expect(st, &v, "extractor", "unknown extractor");
    let mut r = req.clone();
    r["robot"] =
        json!({"lasers": [{"mount": {"x": 0, "y": 0, "theta": 0}, "laser": req["laser"]}]});
    let (st, v) = json("POST", h, "/api/run", &r);
    expect(st, &v, "request", "not both");
    let mut r = req.clone();
    r["speed"] = json!(3);
    let (st, v) = json("POST", h, "/api/export/truth.json", &r);
    expect(st, &v, "request", "unknown field");
    let mut r = req.clone();
    r["seed"] = json!(-1);
    let (st, v) = json("POST", h, "/api/run", &r);
    expect(st, &v, "seed", "integer");
    // Run length: a path of a million steps, and a macro of too many actions.
    let mut r = req.clone();
    r["trajectory"] = json!({"start": {"x": 1, "y": 1, "theta": 0}, "path": {"waypoints": [[1000, 1]], "step": 0.001}});
    let (st, v) = json("POST", h, "/api/run", &r);
    expect(st, &v, "trajectory", "limit");
    let mut r = req.clone();
    r["trajectory"] = json!({"start": {"x": 1, "y": 1, "theta": 0}, "macro": {"step": 0.1, "turn": 0.1, "actions": vec!["fire"; 5001]}});
    let (st, v) = json("POST", h, "/api/run", &r);
    expect(st, &v, "trajectory", "limit");
    // Bad sonar ring.
    let robot = json!({"lasers": [{"mount": {"x": 0, "y": 0, "theta": 0}, "laser": req["laser"]}],
        "sonar": {"count": 8, "radius": 0.2, "cone": 4.0, "sigma": 0.01, "max_range": 5}});
    let (st, v) = json("POST", h, "/api/robot", &robot);
    expect(st, &v, "sonar", "cone");
    assert_eq!(v["field"], "cone");
    // A body over the limit (4 MiB), an unknown route, an unknown export.
    let big = vec![b' '; 5 << 20];
    let (st, bytes) = http("POST", h, "/api/world", Some(&big));
    assert_eq!(st, 413);
    let v: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(v["part"], "request");
    let (st, v) = json("GET", h, "/api/nothing", &Value::Null);
    expect(st, &v, "request", "no such route");
    let (st, v) = json("POST", h, "/api/export/passwords.txt", &req);
    expect(st, &v, "request", "no export");
    // Still serving.
    let (st, _) = json("GET", h, "/api/info", &Value::Null);
    assert_eq!(st, 200);
}

#[test]
fn a_robot_with_two_lasers_and_a_sonar_ring() {
    let s = Server::start(&[]);
    let mut req = benchmark_request(&s);
    let laser = req["laser"].clone();
    let mut rear = laser.clone();
    rear["resolution"] = json!(std::f64::consts::PI / 180.0);
    req.as_object_mut().unwrap().remove("laser");
    req["robot"] = json!({
        "lasers": [{"mount": {"x": 0, "y": 0, "theta": 0}, "laser": laser},
                   {"mount": {"x": -0.3, "y": 0, "theta": std::f64::consts::PI}, "laser": rear}],
        "sonar": {"count": 12, "radius": 0.2, "cone": 0.3, "sigma": 0.01, "max_range": 5}});
    let (st, v) = json("POST", s.host(), "/api/robot", &req["robot"]);
    assert_eq!(
        (st, &v["beams"], &v["sonars"]),
        (200, &json!([361, 181]), &json!(12))
    );
    let (st, bytes) = http(
        "POST",
        s.host(),
        "/api/run",
        Some(req.to_string().as_bytes()),
    );
    assert_eq!(st, 200);
    let text = String::from_utf8(bytes).unwrap();
    let result: Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    let shot = &result["result"]["shots"][100];
    assert_eq!(shot["lasers"].as_array().unwrap().len(), 2);
    assert_eq!(shot["lasers"][1]["ranges"].as_array().unwrap().len(), 181);
    let sonar = shot["sonar"].as_array().unwrap();
    assert_eq!(sonar.len(), 12);
    assert!(
        sonar
            .iter()
            .all(|r| (0.0..=5.0).contains(&r.as_f64().unwrap()))
    );
    // Laser 0's files are the single-laser run's.
    let (_, truth) = http(
        "POST",
        s.host(),
        "/api/export/truth.json",
        Some(req.to_string().as_bytes()),
    );
    let cli = cli_benchmark(7);
    assert!(truth == std::fs::read(cli.path().join("truth.json")).unwrap());
}

#[test]
fn serve_opens_a_world_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.json");
    std::fs::write(
        &path,
        r#"{"walls": [{"label": 3, "x0": 0, "y0": 0, "x1": 2, "y1": 0, "name": "south"}]}"#,
    )
    .unwrap();
    let s = Server::start(&["--world", path.to_str().unwrap()]);
    let (st, v) = json("GET", s.host(), "/api/world", &Value::Null);
    assert_eq!(st, 200);
    assert_eq!(v["world"]["walls"][0]["label"], 3);
    assert_eq!(v["world"]["walls"][0]["name"], "south");
    // A bad world file is refused at start with the CLI's one-line error.
    std::fs::write(&path, r#"{"walls": []}"#).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_glm-sim"))
        .args(["serve", "--port", "0", "--world"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no walls"));
}
