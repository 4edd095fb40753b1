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
//!
//! # Mapping
//! - [`Mapper`] ([`MapperOptions`], [`MotionModel`]): chain registration, trajectory,
//!   decimated point map, global line map ([`GlobalLine`]).
//!
//! # Metrics
//! - [`rpe`], [`ate`], [`PoseError`], [`relative`], [`mean_std`].
#![warn(missing_docs)]

mod error;
mod glm;
mod icp;
mod keyframe;
mod lines;
mod mapper;
mod matcher;
mod metrics;
mod nn;
mod pca_lorentz;
mod registry;
mod solve;
mod tangent;

pub use error::MatchError;
pub use glm::{GlmMatcher, GlmOptions};
pub use icp::{Icp, IcpOptions};
pub use keyframe::{Keyframe, KeyframeOptions, NO_LINE};
pub use lines::{LineHypothesis, LineInitOptions, LinesThen, line_hypotheses};
pub use mapper::{GlobalLine, Mapper, MapperOptions, MapperStep, MotionModel};
pub use matcher::{Alignment, LocalOptions, ScanMatcher};
pub use metrics::{PoseError, ate, mean_std, relative, rpe};
pub use nn::{BearingIndex, KdIndex, NearestNeighbour, NnKind};
pub use pca_lorentz::{PcaLorentz, PcaLorentzOptions};
pub use registry::{MATCHER_NAMES, UnknownMatcher, matcher};
pub use solve::{PointToLine, PointToPoint};
pub use tangent::{Tangent, TangentOptions};
