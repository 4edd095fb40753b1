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
//!   are rejected ([`Rejection`]) and reset the motion prior.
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
//! `glm-eval slam --matcher glm,lines+glm,pca-lorentz,lines+pca-lorentz` (wsac-ge
//! GLMs, one core). A pair succeeds when its RPE against the reference is below
//! 0.10 m and 2°; RPE is the mean over successful pairs.
//!
//! | dataset (guess) | best combination | success | RPE | ms / alignment |
//! |---|---|---|---|---|
//! | glm-sim benchmark (odometry) | `glm` | 100 % | 4.8 mm, 0.051° (ATE 10.6 cm) | 0.19 |
//! | intel (no odometry) | `lines+pca-lorentz` / `lines+glm` | 90.6 % / 90.2 % | 2.7 cm, 0.41° / 2.6 cm, 0.42° | 1.73 / 0.91 |
//! | aces (no odometry) | `lines+glm` / `lines+pca-lorentz` | 77.7 % / 77.4 % | 3.2 cm, 0.31° / 3.3 cm, 0.30° | 0.84 / 1.51 |
//! | csail (no odometry) | `lines+pca-lorentz` / `lines+glm` | 90.9 % / 89.1 % | 2.6 cm, 0.39° / 2.6 cm, 0.40° | 6.37 / 3.43 |
//! | freiburg-079 (constant velocity) | `glm` | 98.2 % | 2.4 cm, 0.46° | 0.34 |
//!
//! The reference poses of the corrected logs are themselves SLAM estimates: even
//! the best pairs sit at about 2 cm / 0.4° from them. Local matchers alone, from a
//! constant-velocity guess, reach only 19–61 % on intel, aces and csail (motions of
//! 0.5–1.8 m and up to 78° between scans); the line hypotheses fail mostly in
//! corridors, where no two non-parallel lines are seen.
#![warn(missing_docs)]

mod correlative;
mod correlative_then;
mod error;
mod glm;
mod hypotheses;
mod icp;
mod keyframe;
mod lines;
mod mapper;
mod matcher;
mod metrics;
mod nn;
mod options;
mod pca_lorentz;
mod registry;
mod solve;
mod tangent;

pub use correlative::{Correlative, CorrelativeMatch, CorrelativeOptions};
pub use correlative_then::CorrelativeThen;
pub use error::MatchError;
pub use glm::{GlmMatcher, GlmOptions};
pub use hypotheses::{Hypothesis, HypothesisOptions, Rejection, fitness};
pub use icp::{Icp, IcpOptions};
pub use keyframe::{Keyframe, KeyframeOptions, NO_LINE};
pub use lines::{LineHypothesis, LineInitOptions, LinesThen, line_hypotheses};
pub use mapper::{GlobalLine, Mapper, MapperOptions, MapperStep, MotionModel};
pub use matcher::{Alignment, LocalOptions, ScanMatcher};
pub use metrics::{PoseError, ate, mean_std, relative, rpe};
pub use nn::{BearingIndex, KdIndex, NearestNeighbour, NnKind};
pub use options::OptionsError;
pub use pca_lorentz::{PcaLorentz, PcaLorentzOptions};
pub use registry::{DEFAULT_MATCHER, MATCHER_NAMES, UnknownMatcher, matcher};
pub use solve::{PointToLine, PointToPoint};
pub use tangent::{Tangent, TangentOptions};
