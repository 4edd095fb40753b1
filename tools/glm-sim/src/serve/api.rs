//! The editor's JSON API: info, the benchmark, and validation of each file the page
//! edits (world, laser, robot, trajectory), in glm-sim's own file formats.
use super::{ApiError, AppState, parse_body};
use axum::Json;
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use glm_fit::Pose2;
use glm_sim::{
    Command, Laser, LaserError, Plan, Rig, RigError, SonarError, SonarRing, Trajectory,
    TrajectoryError, World,
};
use serde::Serialize;
use serde_json::{Value, json};
use std::sync::Arc;

/// Bounds on what one request may ask for.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Limits {
    /// Largest request body, bytes.
    pub body_bytes: usize,
    /// Most walls in a world.
    pub walls: usize,
    /// Most scans in one run.
    pub scans: usize,
    /// Most readings (scans × beams, summed over the lasers) in one run.
    pub readings: usize,
    /// Runs simulated at the same time; more are answered 503.
    pub concurrent_runs: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            body_bytes: 4 << 20,
            walls: 10_000,
            scans: 5_000,
            readings: 4_000_000,
            concurrent_runs: 2,
        }
    }
}

/// `GET /api/info`.
pub(crate) async fn info(State(state): State<Arc<AppState>>) -> Json<Value> {
    Json(json!({
        "name": "glm-sim",
        "version": env!("CARGO_PKG_VERSION"),
        "extractors": glm_extract::names(),
        "default_extractor": "wsac-ge",
        "limits": state.limits,
        "defaults": {"laser": Laser::default(), "sonar": SonarRing::default(), "seed": glm_sim::BENCHMARK_SEED},
    }))
}

/// `GET /api/benchmark`: the embedded files, as the page loads them.
pub(crate) async fn benchmark() -> Result<Json<Value>, ApiError> {
    let parse = |text: &str| {
        serde_json::from_str::<Value>(text).map_err(|e| {
            ApiError::new(
                axum::http::StatusCode::INTERNAL_SERVER_ERROR,
                "benchmark",
                e.to_string(),
            )
        })
    };
    Ok(Json(json!({
        "world": parse(glm_sim::OFFICE_WORLD_JSON)?,
        "trajectory": parse(glm_sim::OFFICE_TRAJECTORY_JSON)?,
        "laser": Laser::default(),
        "seed": glm_sim::BENCHMARK_SEED,
    })))
}

/// A world file, validated against glm-sim and the wall limit.
pub(crate) fn parse_world(v: &Value, limits: &Limits) -> Result<World, ApiError> {
    let n = v.get("walls").and_then(Value::as_array).map_or(0, Vec::len);
    if n > limits.walls {
        return Err(ApiError::invalid(
            "world",
            format!("{n} walls; the editor's limit is {}", limits.walls),
        ));
    }
    World::from_json(&v.to_string()).map_err(|e| ApiError::invalid("world", e.to_string()))
}

/// A laser file, validated; the error names the field.
pub(crate) fn parse_laser(v: &Value) -> Result<Laser, ApiError> {
    Laser::from_json(&v.to_string()).map_err(|e| {
        let field = match &e {
            LaserError::Invalid { field, .. } => Some(*field),
            LaserError::Json(_) => None,
        };
        ApiError::invalid("laser", e.to_string()).with_field(field)
    })
}

/// A robot file, validated; sonar errors name their field.
pub(crate) fn parse_robot(v: &Value) -> Result<Rig, ApiError> {
    Rig::from_json(&v.to_string()).map_err(|e| {
        let (part, field) = match &e {
            RigError::Sonar(SonarError::Invalid { field, .. }) => ("sonar", Some(*field)),
            RigError::Laser {
                source: LaserError::Invalid { field, .. },
                ..
            } => ("robot", Some(*field)),
            _ => ("robot", None),
        };
        ApiError::invalid(part, e.to_string()).with_field(field)
    })
}

/// A trajectory file, validated, with its scan count checked against the limit
/// before it is expanded (a path's expansion is counted from its waypoints).
pub(crate) fn parse_trajectory(v: &Value, limits: &Limits) -> Result<Trajectory, ApiError> {
    let t = Trajectory::from_json(&v.to_string()).map_err(|e| {
        let field = match &e {
            TrajectoryError::Invalid { field, .. } => Some(*field),
            _ => None,
        };
        ApiError::invalid("trajectory", e.to_string()).with_field(field)
    })?;
    let planned = match t.plan() {
        Plan::Macro { actions, .. } => actions.len() as f64,
        Plan::Path { waypoints, step } => {
            let mut at = glm_fit::Point2::new(t.start().x(), t.start().y());
            let mut n = 0.0;
            for w in waypoints {
                n += ((w - at).norm() / step).ceil() + 1.0;
                at = *w;
            }
            n
        }
    };
    let over = || {
        ApiError::invalid(
            "trajectory",
            format!(
                "the trajectory fires more than {} scans, the editor's limit",
                limits.scans
            ),
        )
    };
    if planned > 4.0 * limits.scans as f64 + 1000.0 {
        return Err(over());
    }
    if t.scan_count() > limits.scans {
        return Err(over());
    }
    Ok(t)
}

/// Planned (noise-free) robot poses at each shot: `[x, y, θ]`, and the whole path
/// (every pose after each motion, starting with the start pose).
pub(crate) fn planned_poses(t: &Trajectory) -> (Vec<[f64; 3]>, Vec<[f64; 2]>) {
    let mut pose = t.start();
    let mut shots = Vec::new();
    let mut path = vec![[pose.x(), pose.y()]];
    for c in t.commands() {
        match c {
            Command::Move(d) => {
                pose = pose * Pose2::new(d, 0.0, 0.0);
                path.push([pose.x(), pose.y()]);
            }
            Command::Turn(a) => pose = pose * Pose2::new(0.0, 0.0, a),
            Command::Fire => shots.push([pose.x(), pose.y(), pose.theta()]),
        }
    }
    (shots, path)
}

pub(crate) async fn validate_world(
    State(state): State<Arc<AppState>>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Json<Value>, ApiError> {
    let world = parse_world(&parse_body(body)?, &state.limits)?;
    let (lo, hi) = world.bounds();
    Ok(Json(json!({
        "ok": true,
        "walls": world.walls().len(),
        "bounds": [lo.x, lo.y, hi.x, hi.y],
    })))
}

pub(crate) async fn validate_laser(
    body: Result<Bytes, BytesRejection>,
) -> Result<Json<Value>, ApiError> {
    let laser = parse_laser(&parse_body(body)?)?;
    Ok(Json(json!({"ok": true, "beams": laser.beam_count()})))
}

pub(crate) async fn validate_robot(
    body: Result<Bytes, BytesRejection>,
) -> Result<Json<Value>, ApiError> {
    let rig = parse_robot(&parse_body(body)?)?;
    let beams: Vec<usize> = rig.lasers.iter().map(|m| m.laser.beam_count()).collect();
    Ok(Json(json!({
        "ok": true,
        "beams": beams,
        "sonars": rig.sonar.map_or(0, |s| s.count),
    })))
}

pub(crate) async fn validate_trajectory(
    State(state): State<Arc<AppState>>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Json<Value>, ApiError> {
    let t = parse_trajectory(&parse_body(body)?, &state.limits)?;
    let (shots, path) = planned_poses(&t);
    Ok(Json(
        json!({"ok": true, "scans": shots.len(), "shots": shots, "path": path}),
    ))
}
