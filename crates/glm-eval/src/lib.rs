//! Scoring of line extractors against simulator ground truth, and the thesis's
//! comparison tables (SPEC §4; thesis §5.1.1, tables 3.1, 5.3, 5.4).
//!
//! # Scoring
//! - [`LabelledWall`], [`Scorer`], [`ScoreOptions`]: the SPEC §4 correspondence rule
//!   between extracted lines and ground-truth walls, in the sensor frame of each scan.
//! - [`visible_walls`], [`VisibilityOptions`], [`BeamTruth`]: which walls a scan sees
//!   (for recall), from the simulator's per-beam truth; [`seen_parts`]: the ideal map.
//!
//! # Statistics and results
//! - [`MethodAccumulator`] → [`MethodResult`], [`WallResult`]; [`Results`] is the
//!   benchmark's part of the `results.json` file, [`ResultsFile`] the whole file
//!   (docs/formats.md); [`OverSeeds`], [`Spread`]: figures over several seeds and the
//!   short-wall counts ([`short_walls`]).
//!
//! # Running
//! - [`dataset_from_simulation`], [`walls_of`], [`scan_from_sim`]: datasets from glm-sim
//!   simulations.
//! - [`Dataset`], [`ScanCase`]: scans with truth; [`run_method`] runs one extractor over
//!   every scan in parallel, deterministically ([`scan_rng`]), timing the extract call.
//!
//! # Tuning
//! - [`knobs`], [`tune_method`], [`TunedFile`]: the one tuning protocol of every
//!   method (2 main parameters, the same grid budget, tuning seeds only) and
//!   `fixtures/tuned.json`, which the main job uses by default.
//!
//! # Reports
//! - [`report`]: tables 5.3, 5.4 and 3.1 (ours beside the thesis's), report.md and
//!   report.html; [`figures`]: SVG maps in the style of thesis fig. 5.3.
//!
//! # Real logs
//! - [`real`]: repeatability, explained readings and residuals of extractors on real
//!   logs, the rows of `results.json` under `"real"`; [`real_causes`]: why segments
//!   do not repeat.
//!
//! # Scan matching
//! - [`slam`]: the mapper chain of glm-slam against reference poses (SPEC §5), the
//!   rows of `results.json` under `"slam"`; [`slam_global`]: pose-graph SLAM with
//!   loop closure (ATE with and without loops, the fused line map).
//!
//! The `glm-eval` command-line tool over this library is `tools/glm-eval`.
#![warn(missing_docs)]

mod error;
pub mod figures;
pub mod real;
pub mod real_causes;
pub mod report;
mod results;
mod run;
mod score;
mod seeds;
mod sim;
pub mod slam;
pub mod slam_global;
mod tuning;
mod visibility;

pub use error::EvalError;
pub use glm_fit::{scan_rng, scan_seed};
pub use results::{MethodAccumulator, MethodResult, Results, ResultsFile, WallResult};
pub use run::{Dataset, MethodRun, ScanCase, extract_case, run_method};
pub use score::{Correspondence, LabelledWall, ScanScore, ScoreOptions, Scorer};
pub use seeds::{
    MethodSpread, OverSeeds, SHORT_WALL_MAX_LENGTH, SHORT_WALL_MIN_READINGS, ShortWall,
    ShortWallFound, Spread, add_short_walls, short_walls,
};
pub use sim::{dataset_from_simulation, scan_from_sim, walls_of};
pub use tuning::{
    EVALUATIONS_PER_SEED, GRID_POINTS, Knobs, Objective, PARAMETERS_PER_METHOD, TUNED_JSON,
    TUNING_SEEDS, TuneError, TunedFile, TunedMethod, TunedParameter, better, beyond_edge, knobs,
    tune_method, tuned_extractor,
};
pub use visibility::{BeamTruth, VisibilityOptions, beam_hit_point, seen_parts, visible_walls};
