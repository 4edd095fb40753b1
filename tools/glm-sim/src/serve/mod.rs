//! `glm-sim serve`: the simulator's graphical editor as a local web application
//! (thesis app. C.3; docs/simulator.md, "The editor").
//!
//! One page (HTML, CSS and JS embedded in the binary; no external resources) and a small
//! JSON API over glm-sim:
//!
//! | route | what |
//! |---|---|
//! | `GET /`, `/app.js`, `/view.js`, `/app.css` | the page |
//! | `GET /api/info` | version, registry extractors, limits, default laser and sonar ring |
//! | `GET /api/benchmark` | the embedded benchmark world, trajectory and laser |
//! | `GET /api/world` | the world given with `--world` (or `null`) |
//! | `POST /api/world`, `/api/laser`, `/api/robot` | validate a file (world, laser, robot) |
//! | `POST /api/trajectory` | validate a trajectory; its planned poses and scan count |
//! | `POST /api/run` | simulate (and extract lines): NDJSON progress lines, then the result |
//! | `POST /api/export/scans.dat`, `/api/export/truth.json` | the run's files, as the CLI writes them |
//!
//! Errors are JSON `{"error": message, "part": "world"|"laser"|…, "field": name?}` with
//! a 4xx status; a request never panics the server (bodies are parsed by hand, sizes
//! and run lengths are bounded, simulations run on blocking threads behind a permit).
use anyhow::{Context, Result};
use axum::Router;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde_json::{Value, json};
use std::net::SocketAddr;
use std::sync::Arc;
use tokio::sync::Semaphore;

mod api;
mod run;

pub use api::Limits;

const INDEX_HTML: &str = include_str!("../../web/index.html");
const APP_JS: &str = include_str!("../../web/app.js");
const VIEW_JS: &str = include_str!("../../web/view.js");
const APP_CSS: &str = include_str!("../../web/app.css");

/// Options of `glm-sim serve`.
pub struct ServeOptions {
    /// Address to bind (127.0.0.1 by default; port 0 picks a free one).
    pub addr: SocketAddr,
    /// A world file to open in the editor.
    pub world: Option<String>,
    /// Open the page in the desktop's browser.
    pub open: bool,
}

/// Shared state: the initial world and the run permits.
pub(crate) struct AppState {
    initial_world: Option<Value>,
    runs: Arc<Semaphore>,
    limits: Limits,
}

/// A 4xx (or 5xx) JSON error.
#[derive(Debug)]
pub(crate) struct ApiError {
    status: StatusCode,
    part: &'static str,
    message: String,
    field: Option<&'static str>,
}

impl ApiError {
    pub(crate) fn new(status: StatusCode, part: &'static str, message: impl Into<String>) -> Self {
        ApiError {
            status,
            part,
            message: message.into(),
            field: None,
        }
    }

    pub(crate) fn invalid(part: &'static str, message: impl Into<String>) -> Self {
        ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, part, message)
    }

    pub(crate) fn with_field(mut self, field: Option<&'static str>) -> Self {
        self.field = field;
        self
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = json!({"error": self.message, "part": self.part, "field": self.field});
        (self.status, axum::Json(body)).into_response()
    }
}

/// The request body as JSON, or a 400/413 JSON error.
pub(crate) fn parse_body(body: Result<Bytes, BytesRejection>) -> Result<Value, ApiError> {
    let bytes = body.map_err(|e| {
        let status = e.status();
        ApiError::new(status, "request", e.body_text())
    })?;
    serde_json::from_slice(&bytes)
        .map_err(|e| ApiError::new(StatusCode::BAD_REQUEST, "request", format!("bad JSON: {e}")))
}

/// The router of the editor (used by `serve` and the tests).
pub(crate) fn router(initial_world: Option<Value>) -> Router {
    let limits = Limits::default();
    let state = Arc::new(AppState {
        initial_world,
        runs: Arc::new(Semaphore::new(limits.concurrent_runs)),
        limits,
    });
    Router::new()
        .route(
            "/",
            get(|| async { page(INDEX_HTML, "text/html; charset=utf-8") }),
        )
        .route(
            "/index.html",
            get(|| async { page(INDEX_HTML, "text/html; charset=utf-8") }),
        )
        .route(
            "/app.js",
            get(|| async { page(APP_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/view.js",
            get(|| async { page(VIEW_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/app.css",
            get(|| async { page(APP_CSS, "text/css; charset=utf-8") }),
        )
        .route("/api/info", get(api::info))
        .route("/api/benchmark", get(api::benchmark))
        .route(
            "/api/world",
            get(initial_world_route).post(api::validate_world),
        )
        .route("/api/laser", post(api::validate_laser))
        .route("/api/robot", post(api::validate_robot))
        .route("/api/trajectory", post(api::validate_trajectory))
        .route("/api/run", post(run::run))
        .route("/api/export/{file}", post(run::export))
        .fallback(|| async { ApiError::new(StatusCode::NOT_FOUND, "request", "no such route") })
        .layer(DefaultBodyLimit::max(limits.body_bytes))
        .with_state(state)
}

async fn initial_world_route(State(state): State<Arc<AppState>>) -> Response {
    axum::Json(json!({"world": state.initial_world})).into_response()
}

fn page(text: &'static str, mime: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, mime),
            (header::CACHE_CONTROL, "no-store"),
        ],
        text,
    )
        .into_response()
}

/// Runs the server until Ctrl-C. Prints `glm-sim serve: listening on http://ADDR/` on
/// stdout once bound (the tests read the port from it).
pub fn serve(options: ServeOptions) -> Result<()> {
    let initial = match &options.world {
        Some(path) => {
            let text =
                std::fs::read_to_string(path).with_context(|| format!("cannot read {path}"))?;
            let world = glm_sim::World::from_json(&text).with_context(|| path.to_string())?;
            Some(serde_json::from_str::<Value>(&world.to_json())?)
        }
        None => None,
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(options.addr)
            .await
            .with_context(|| format!("cannot bind {}", options.addr))?;
        let addr = listener.local_addr()?;
        let url = format!("http://{addr}/");
        println!("glm-sim serve: listening on {url}");
        use std::io::Write;
        let _ = std::io::stdout().flush();
        if options.open {
            open_browser(&url);
        }
        axum::serve(listener, router(initial))
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await
            .context("server failed")
    })
}

/// Opens `url` with the desktop's opener; a missing opener is only a warning.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else {
        "xdg-open"
    };
    match std::process::Command::new(opener).arg(url).spawn() {
        Ok(_) => tracing::info!("opened {url} with {opener}"),
        Err(e) => eprintln!("glm-sim serve: cannot run {opener} ({e}); open {url} by hand"),
    }
}
