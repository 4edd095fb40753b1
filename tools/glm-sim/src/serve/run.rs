//! `POST /api/run` and `POST /api/export/{file}`: simulate a world on the server.
//!
//! Request body: `{"world": world file, "trajectory": trajectory file, "laser": laser
//! file?, "robot": robot file?, "seed": u64?, "extractor": name?}` (give `laser` or
//! `robot`, not both; neither means the thesis laser). The run streams NDJSON: progress
//! lines `{"progress": {"phase", "done", "total"}}`, then one `{"result": …}` line.
//! The exports simulate the same way and answer the file the CLI would write for the same
//! inputs and seed, byte for byte.
use super::api::{parse_laser, parse_robot, parse_trajectory, parse_world};
use super::{ApiError, AppState, parse_body};
use axum::body::{Body, Bytes};
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use glm_extract::{Scan, ScanGeometry};
use glm_sim::{Laser, Rig, RigShot, Simulation, Trajectory, Truth, World};
use serde_json::{Value, json};
use std::convert::Infallible;
use std::sync::Arc;
use tokio::sync::{OwnedSemaphorePermit, mpsc};

/// A parsed, validated run request.
struct RunRequest {
    world: World,
    trajectory: Trajectory,
    rig: Rig,
    seed: u64,
    extractor: Option<String>,
}

fn parse_request(v: &Value, state: &AppState) -> Result<RunRequest, ApiError> {
    let obj = v.as_object().ok_or_else(|| {
        ApiError::new(
            StatusCode::BAD_REQUEST,
            "request",
            "the body must be a JSON object",
        )
    })?;
    for key in obj.keys() {
        if !["world", "trajectory", "laser", "robot", "seed", "extractor"].contains(&key.as_str()) {
            return Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                "request",
                format!("unknown field {key:?}"),
            ));
        }
    }
    let need = |k: &str| {
        obj.get(k).ok_or_else(|| {
            ApiError::new(
                StatusCode::BAD_REQUEST,
                "request",
                format!("missing field {k:?}"),
            )
        })
    };
    let world = parse_world(need("world")?, &state.limits)?;
    let trajectory = parse_trajectory(need("trajectory")?, &state.limits)?;
    let rig = match (obj.get("laser"), obj.get("robot")) {
        (Some(_), Some(_)) => {
            return Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                "request",
                "give \"laser\" or \"robot\", not both",
            ));
        }
        (Some(l), None) => Rig::single(parse_laser(l)?),
        (None, Some(r)) => parse_robot(r)?,
        (None, None) => Rig::single(Laser::default()),
    };
    let seed = match obj.get("seed") {
        None => glm_sim::BENCHMARK_SEED,
        Some(s) => s.as_u64().ok_or_else(|| {
            ApiError::invalid("seed", "the seed must be an integer in 0 ..= 2^64 − 1")
        })?,
    };
    let extractor = match obj.get("extractor") {
        None | Some(Value::Null) => None,
        Some(Value::String(name)) if name.is_empty() || name == "none" => None,
        Some(Value::String(name)) => {
            glm_extract::extractor(name)
                .map_err(|e| ApiError::invalid("extractor", e.to_string()))?;
            Some(name.clone())
        }
        Some(_) => {
            return Err(ApiError::invalid(
                "extractor",
                "the extractor must be a name",
            ));
        }
    };
    let scans = trajectory.scan_count();
    let beams: usize = rig.lasers.iter().map(|m| m.laser.beam_count()).sum();
    let readings = scans.saturating_mul(beams + rig.sonar.map_or(0, |s| s.count));
    if readings > state.limits.readings {
        return Err(ApiError::invalid(
            "trajectory",
            format!(
                "{scans} scans × {beams} beams is {readings} readings; the editor's limit is {}",
                state.limits.readings
            ),
        ));
    }
    Ok(RunRequest {
        world,
        trajectory,
        rig,
        seed,
        extractor,
    })
}

fn permit(state: &AppState) -> Result<OwnedSemaphorePermit, ApiError> {
    Arc::clone(&state.runs).try_acquire_owned().map_err(|_| {
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "run",
            "the server is busy with other runs; try again",
        )
    })
}

fn simulate(
    req: &RunRequest,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<RigShot>, ApiError> {
    glm_sim::simulate_rig(&req.world, &req.trajectory, &req.rig, req.seed, progress)
        .map_err(|e| ApiError::invalid("run", e.to_string()))
}

/// `POST /api/run`.
pub(crate) async fn run(
    State(state): State<Arc<AppState>>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req = parse_request(&parse_body(body)?, &state)?;
    let permit = permit(&state)?;
    let (tx, rx) = mpsc::channel::<Bytes>(64);
    tokio::task::spawn_blocking(move || {
        let _permit = permit;
        let line = |v: Value| {
            let mut s = v.to_string();
            s.push('\n');
            Bytes::from(s)
        };
        let send_progress = |phase: &str, done: usize, total: usize, last: &mut usize| {
            // At most ~100 progress lines per phase.
            let step = (total / 100).max(1);
            if done == total || done >= *last + step {
                *last = done;
                // A closed channel (the page went away) just drops the lines.
                let _ = tx.blocking_send(line(
                    json!({"progress": {"phase": phase, "done": done, "total": total}}),
                ));
            }
        };
        let mut last = 0;
        let out = match simulate(&req, |d, t| send_progress("simulate", d, t, &mut last)) {
            Ok(shots) => result_json(&req, &shots, |d, t, last: &mut usize| {
                send_progress("extract", d, t, last)
            }),
            Err(e) => json!({"error": e.message, "part": e.part}),
        };
        let _ = tx.blocking_send(line(out));
    });
    let stream = futures_util::stream::unfold(rx, |mut rx| async move {
        rx.recv().await.map(|b| (Ok::<Bytes, Infallible>(b), rx))
    });
    Ok((
        [
            (header::CONTENT_TYPE, "application/x-ndjson"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        Body::from_stream(stream),
    )
        .into_response())
}

fn pose3(p: &glm_fit::Pose2) -> [f64; 3] {
    [p.x(), p.y(), p.theta()]
}

/// The final `{"result": …}` object: per shot the robot pose, every laser's pose,
/// ranges and cases, the extracted lines of laser 0 (world frame) and the sonar ranges.
fn result_json(
    req: &RunRequest,
    shots: &[RigShot],
    mut progress: impl FnMut(usize, usize, &mut usize),
) -> Value {
    let primary = req.rig.lasers[0].laser;
    let extractor = req
        .extractor
        .as_deref()
        .and_then(|n| glm_extract::extractor(n).ok());
    let geometry = ScanGeometry {
        angle_min: primary.angle_min,
        angle_increment: primary.resolution,
        range_min: 0.0,
        range_max: primary.max_range,
    };
    let mut last = 0;
    let mut counts = [0usize; 3];
    let mut out = Vec::with_capacity(shots.len());
    for (i, shot) in shots.iter().enumerate() {
        let lasers: Vec<Value> = shot
            .lasers
            .iter()
            .map(|s| {
                json!({
                    "pose": pose3(&s.pose),
                    "ranges": s.ranges,
                    "cases": s.cases.iter().map(|c| c.letter()).collect::<String>(),
                })
            })
            .collect();
        for c in &shot.lasers[0].cases {
            counts[*c as usize] += 1;
        }
        let mut lines = Vec::new();
        if let Some(ex) = &extractor {
            let s0 = &shot.lasers[0];
            if let Ok(scan) = Scan::from_polar(geometry, s0.angles.clone(), s0.ranges.clone()) {
                let mut rng = glm_fit::scan_rng(req.seed, ex.name(), i);
                let map = ex.extract(&scan, &mut rng);
                for (a, b) in map.segments() {
                    let (a, b) = (s0.pose * a, s0.pose * b);
                    lines.push([a.x, a.y, b.x, b.y]);
                }
            }
            progress(i + 1, shots.len(), &mut last);
        }
        out.push(json!({
            "robot": pose3(&shot.robot),
            "lasers": lasers,
            "lines": lines,
            "sonar": shot.sonar.iter().map(|r| r.range).collect::<Vec<_>>(),
        }));
    }
    json!({"result": {
        "seed": req.seed,
        "scans": shots.len(),
        "robot": req.rig,
        "extractor": req.extractor,
        "cases": {"A": counts[0], "B": counts[1], "C": counts[2]},
        "shots": out,
    }})
}

/// `POST /api/export/scans.dat` and `/api/export/truth.json`.
pub(crate) async fn export(
    State(state): State<Arc<AppState>>,
    Path(file): Path<String>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    if file != "scans.dat" && file != "truth.json" {
        return Err(ApiError::new(
            StatusCode::NOT_FOUND,
            "request",
            format!("no export {file:?}; try scans.dat or truth.json"),
        ));
    }
    let is_truth = file == "truth.json";
    let req = parse_request(&parse_body(body)?, &state)?;
    let permit = permit(&state)?;
    let bytes = tokio::task::spawn_blocking(move || -> Result<Vec<u8>, ApiError> {
        let _permit = permit;
        let shots = simulate(&req, |_, _| {})?;
        let sim = Simulation {
            seed: req.seed,
            laser: req.rig.lasers[0].laser,
            scans: shots
                .into_iter()
                .map(|mut s| s.lasers.swap_remove(0))
                .collect(),
        };
        if is_truth {
            return Ok(Truth::new(&req.world, &sim).to_json().into_bytes());
        }
        let mut dat = Vec::new();
        let format = glm_io::DatFormat::default();
        for s in &sim.scans {
            glm_io::write_dat_shot(&mut dat, &s.pose, &s.angles, &s.ranges, &format).map_err(
                |e| ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, "export", e.to_string()),
            )?;
        }
        Ok(dat)
    })
    .await
    .map_err(|e| ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, "export", e.to_string()))??;
    let (mime, name) = if is_truth {
        ("application/json", "truth.json")
    } else {
        ("text/plain; charset=utf-8", "scans.dat")
    };
    let disposition = format!("attachment; filename=\"{name}\"");
    Ok((
        [
            (header::CONTENT_TYPE, mime.to_string()),
            (header::CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    )
        .into_response())
}
