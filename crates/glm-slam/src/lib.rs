//! Scan matching (ICP, point-to-tangent, PCA-Lorentz, GLM) and global map building
//! from line maps (SPEC §5; thesis §1.3, §5.2, alg. 1–2).
//!
//! # Inputs
//! - [`Keyframe`] ([`KeyframeOptions`]): a scan prepared for matching — valid points,
//!   an exact nearest-neighbour index, local tangent normals, and its GLM.
//!
//! # Foundations
//! - Nearest neighbours: [`NearestNeighbour`] with [`KdIndex`] (kiddo) and
//!   [`BearingIndex`] (scan order), chosen by [`NnKind`].
//! - Solvers: [`PointToPoint`] (closed form) and [`PointToLine`] (Gauss–Newton).
//! - SE(2): [`glm_fit::Pose2`]; every alignment is `reference_from_current`.
//!
//! # Matchers
//! Every matcher implements [`ScanMatcher`] and returns an [`Alignment`]; by name with
//! [`matcher`] ([`MATCHER_NAMES`]).
//! - [`Icp`] (`icp`): point-to-point, gated and trimmed.
//! - [`Tangent`] (`tangent`): point-to-tangent, Chen & Medioni.
//! - [`PcaLorentz`] (`pca-lorentz`): k-NN PCA tangent, Cauchy IRLS.
//! - [`GlmMatcher`] (`glm`): point-to-GLM-line, Cauchy IRLS (the thesis's proposal).
//! - [`LinesThen`] (`lines+…`): model-to-model hypotheses ([`line_hypotheses`]) as
//!   starting points for any of the above, for large motions without odometry.
//! - [`Correlative`] (`correlative`): exhaustive branch-and-bound search of a
//!   translation × rotation window over max-pooled likelihood-field rasters
//!   (Olson 2009; Hess et al. 2016), covariance from the score surface.
//! - [`CorrelativeThen`] (`correlative+…`): a local matcher refining its pose.
//!
//! # Mapping
//! - [`Mapper`] ([`MapperOptions`], [`MotionModel`]): chain registration, trajectory,
//!   decimated point map, global line map ([`GlobalLine`]).
//! - The Mapper's decision rule ([`HypothesisOptions`]): the prior, identity, the
//!   line-map guess and the correlative search, each refined, the best by one
//!   [`fitness`] ([`Hypothesis`] records which); implausible or unfit alignments
//!   are rejected ([`Rejection`]) and reset the motion prior; the fitness (and
//!   optionally the refinement) uses a local submap of the last accepted scans
//!   ([`SubmapOptions`]).
//!
//! # Pose graph and global maps
//! - [`PoseGraph`] ([`GraphOptions`], [`Edge`], [`EdgeKind`]): SE(2) pose graph solved
//!   by sparse Levenberg–Marquardt (faer's sparse Cholesky), loop edges through
//!   Dynamic Covariance Scaling with an annealed Φ.
//! - [`GraphSlam`] ([`SlamOptions`], [`LoopOptions`]): keyframes over the Mapper's
//!   chain with the matcher's covariances, loop candidates by proximity and
//!   [`PlaceSignature`], verified by refinement or a correlative search
//!   ([`LoopAttempt`], [`LoopRejection`]), optimised incrementally.
//! - [`FusedLineMap`] ([`FusedOptions`], [`FusedLine`]): the keyframes' lines fused in
//!   information form with extent, observation count and a spurious flag;
//!   [`OccupancyGrid`] ([`GridOptions`]): a log-odds raster for ROS map_server.
//!
//! # Options
//! Every options struct has `validate()`, and every matcher and the mapper a
//! fallible constructor (`Icp::new`, …, `Mapper::new`): an invalid value is an
//! [`OptionsError`] naming the field.
//!
//! # Metrics
//! - [`rpe`], [`ate`], [`PoseError`], [`relative`], [`mean_std`].
//!
//! # Measured
//! `glm-eval slam --matcher glm,correlative+glm --sim fixtures/slam/ring-world.json,fixtures/slam/ring-trajectory.json
//! --sim crates/glm-sim/data/office-world.json,fixtures/slam/office-coarse-trajectory.json`
//! (wsac-ge GLMs, the Mapper's hypotheses and rejection at their defaults; shared
//! machine at load 6–7 on 2 cores, so the times are high). A pair succeeds when its
//! RPE against the reference is below 0.10 m and 2°; RPE is the mean over successful
//! pairs; ms is the median per scan with every hypothesis tried (in brackets: when
//! the first hypothesis is taken); "run" is the longest stretch of failed pairs.
//! The `sim-` rows are held-out simulated logs (no odometry, 0.8–0.9 m steps, never
//! used to choose a default).
//!
//! | dataset (prior) | `glm` | `correlative+glm` | RPE (`glm`) | ms (`glm`) | run |
//! |---|---|---|---|---|---|
//! | glm-sim benchmark (odometry) | 100 % | 99.4 % | 4.6 mm, 0.051° (ATE 10.4 cm) | 38 (0.25) | 0 |
//! | intel (constant velocity) | 95.5 % | 95.4 % | 2.65 cm, 0.41° | 4.1 (0.20) | 3 |
//! | aces | 89.3 % | 87.7 % | 3.31 cm, 0.32° | 21 (0.15) | 10 |
//! | csail | 95.1 % | 95.3 % | 2.61 cm, 0.38° | 9.4 (0.38) | 2 |
//! | freiburg-079 | 98.2 % | 98.1 % | 2.35 cm, 0.46° | 3.1 (0.38) | 2 |
//! | sim ring corridor (held out) | 81.7 % | 13.9 % | 7.3 mm, 0.053° | 46 | 11 |
//! | sim office, 0.8 m steps (held out) | 83.3 % | 70.8 % | 5.0 mm, 0.067° | 93 | 1 |
//!
//! With `cruise_deviation` (chosen on the tuning pairs, docs/algorithms.md) `glm`
//! succeeds on intel 95.7 %, aces 90.7 %, csail 94.8 %, freiburg-079 98.2 %, sim
//! ring 84.3 %, sim office 83.3 % (RPE 2.64, 3.34, 2.61, 2.35 cm; runs 3, 10, 2, 2).
//!
//! Over the extractor's seeds 1–5 (`--extractor-seed N`), `glm` succeeds on aces in
//! 88.8–90.2 %, intel 95.3–95.9 %, csail 95.1–95.8 %, freiburg-079 98.1–98.2 %.
//!
//! With the local submap of the fitness ([`SubmapOptions`], 3 scans; chosen on the
//! tuning pairs, docs/algorithms.md) `glm` succeeds on intel 96.2 %, aces 90.9 %,
//! csail 95.1 %, freiburg-079 98.2 % (RPE 2.65, 3.30, 2.61, 2.35 cm); over seeds
//! 1–5 aces 90.2–91.6 %, csail 95.1–95.8 %, intel 96.1–96.5 %.
//!
//! The reference poses of the corrected logs are themselves SLAM estimates: even
//! the best pairs sit at about 2 cm / 0.4° from them. On freiburg-079, 84 of the 87
//! failed pairs fit the scans better at the estimate than at the reference
//! (`ref_fitness` of `--pairs`): mostly 2–3° disagreements at a fitness above 0.8.
//! Most remaining aces failures are along aliased corridors (a 1 m step estimated
//! 0.1–0.7 m, the fitness at the reference no higher than at the estimate).
#![warn(missing_docs)]

mod correlative;
mod correlative_options;
mod correlative_then;
mod error;
mod fused;
mod glm;
mod graph;
mod hypotheses;
mod icp;
mod keyframe;
mod landmarks;
mod lines;
mod mapper;
mod matcher;
mod metrics;
mod nn;
mod occupancy;
mod options;
mod pca_lorentz;
mod place;
mod registry;
mod slam;
mod slam_options;
mod solve;
mod submap;
mod tangent;

pub use correlative::{Correlative, CorrelativeMatch, CorrelativeOptions};
pub use correlative_then::CorrelativeThen;
pub use error::MatchError;
pub use fused::{FusedLine, FusedLineMap, FusedOptions};
pub use glm::{GlmMatcher, GlmOptions};
pub use graph::{Edge, EdgeKind, GraphError, GraphOptions, PoseGraph, SolveReport};
pub use hypotheses::{
    Hypothesis, HypothesisOptions, Rejection, SURFACE_RANGE_CAP, fitness, surface_fitness,
};
pub use icp::{Icp, IcpOptions};
pub use keyframe::{Keyframe, KeyframeOptions, NO_LINE};
pub use landmarks::{LandmarkOptions, LandmarkRefinement, refine_with_lines};
pub use lines::{LineHypothesis, LineInitOptions, LinesThen, line_hypotheses};
pub use mapper::{GlobalLine, Mapper, MapperOptions, MapperStep, MotionModel};
pub use matcher::{Alignment, LocalOptions, ScanMatcher};
pub use metrics::{PoseError, align_se2, ate, mean_std, relative, rpe};
pub use nn::{BearingIndex, KdIndex, NearestNeighbour, NnKind};
pub use occupancy::{GridOptions, OccupancyGrid};
pub use options::OptionsError;
pub use pca_lorentz::{PcaLorentz, PcaLorentzOptions};
pub use place::PlaceSignature;
pub use registry::{DEFAULT_MATCHER, MATCHER_NAMES, UnknownMatcher, matcher};
pub use slam::{GraphSlam, GraphSlamSummary, LoopAttempt, LoopRejection, SlamStep};
pub use slam_options::{DenseOptions, LoopOptions, SlamOptions};
pub use solve::{PointToLine, PointToPoint};
pub use submap::SubmapOptions;
pub use tangent::{Tangent, TangentOptions};
