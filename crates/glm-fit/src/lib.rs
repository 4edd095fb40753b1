//! Geometry and single-line estimators for 2D laser range scans.
//!
//! This crate is the bottom of the GLM workspace (SPEC §1): every other crate builds
//! on its points, polar lines, segments and SE(2) poses, and on its estimators of one
//! line from a set of points.
//!
//! # Geometry
//! - [`Point2`], [`Vector2`]: nalgebra points and vectors in metres.
//! - [`Line`]: a line in polar normal form `x cos α + y sin α = r`, always normalised
//!   to `r ≥ 0, α ∈ (−π, π]` (SPEC, vocabulary).
//! - [`NormalLine`]: a line as (cos α, sin α, r), for loops measuring many distances.
//! - [`Segment`]: a line plus the extent of its supporting points.
//! - [`Pose2`]: a rigid transform of the plane (SE(2)); frames are named explicitly,
//!   `world_from_scan * point_in_scan`.
//! - [`LineSimilarity`]: the similarity of two lines (SPEC §1.4, thesis app. B).
//!
//! # Point sets
//! - [`PointSet`]: the points an estimator reads, implemented for `[Point2]` and for
//!   [`SoaPoints`], x/y slices (a scan's layout) with an optional index subset and
//!   optional weights, borrowed without copying. [`Moments::of`] sums any of them.
//!
//! # Estimators
//! Every estimator implements [`LineEstimator`] and returns a [`LineFit`]: the line,
//! its (α, r) covariance per unit noise, residual statistics, the inlier set where it
//! applies, the iterations and whether it converged. Options are the estimators' pub
//! fields, with `Default` values from SPEC. One file per estimator under
//! [`estimators`]; `docs/algorithms.md` compares them.
//!
//! ## Least squares family (SPEC §1.1)
//! - [`Ls`]: `y = m x + b`, vertical errors; [`FitError::VerticalLine`] on
//!   (near-)vertical data.
//! - [`Tls`], [`Wtls`], [`fit_wtls`]: (weighted) total least squares, closed form.
//! - [`Moments`]: incremental weighted moments (add/remove in O(1)) → WTLS line and
//!   covariance.
//!
//! ## M-estimators (SPEC §1.2)
//! - [`Irls`]: Huber / Beaton–Tukey / Cauchy ([`RobustLoss`]) by iteratively
//!   reweighted least squares; [`Scale`] (known σ or 1.4826·MAD), [`IrlsStart`] (TLS
//!   or LQS). [`Irls::refine`] is the allocation-free entry point from a given line,
//!   optionally on a subset of the points ([`IrlsOutcome`]).
//! - [`tukey_weight`], [`TUKEY_K`], [`HUBER_K`], [`CAUCHY_K`], [`MAD_TO_SIGMA`].
//!
//! ## Other robust estimators (SPEC §1.2)
//! - [`Lqs`] / [`Lms`]: least quantile / median of squares by random 2-point samples.
//! - [`Hough`]: single-line Hough transform with TLS refinement;
//!   [`HoughAccumulator`]: a reusable full-turn (α, r) accumulator with vote removal,
//!   for extracting many lines.
//!
//! ## Random sample consensus (SPEC §1.3)
//! - [`SampleConsensus`]: the generic engine of thesis alg. 6 with pluggable
//!   [`SampleSelector`] ([`UniformPairs`], [`NearbyPairs`]), [`ConsensusCost`],
//!   [`Trials`] (fixed or adaptive, [`adaptive_trial_count`] = eq. 2.29) and
//!   [`Refinement`]; [`SampleConsensus::search`] returns the raw winner
//!   ([`ConsensusOutcome`]) without allocating.
//! - Its configurations: [`Ransac`] ([`RansacCost`]), [`Msac`] ([`MsacCost`]),
//!   [`Mlesac`] ([`MlesacCost`]), [`Minipran`] ([`MinipranCost`]) and [`Lqs`]
//!   ([`LqsCost`]).
//!
//! # Randomness
//! Random algorithms take an explicit [`GlmRng`]; [`rng_from_seed`] makes one, and
//! [`scan_rng`] ([`scan_seed`]) one per scan of a run. The
//! same seed gives the same result, bit for bit, on every platform.
#![warn(missing_docs)]

mod error;
pub mod estimators;
mod fit;
pub mod geometry;
mod points;

pub(crate) use error::check_positive;
pub use error::{FitError, GeometryError};
pub use estimators::consensus::{
    ConsensusCost, ConsensusOutcome, Evaluation, LINE_SAMPLE_SIZE, NearbyPairs, Refinement,
    SampleConsensus, SampleSelector, Trials, UniformPairs, adaptive_trial_count,
};
pub use estimators::hough::{Hough, HoughAccumulator, HoughVote, MAX_HOUGH_CELLS};
pub use estimators::irls::{Irls, IrlsOutcome, IrlsStart, MAD_TO_SIGMA, Scale};
pub use estimators::loss::{CAUCHY_K, HUBER_K, RobustLoss, TUKEY_K, tukey_weight};
pub use estimators::lqs::{Lms, Lqs, LqsCost, LqsState};
pub use estimators::ls::Ls;
pub use estimators::minipran::{Minipran, MinipranCost, MinipranState};
pub use estimators::mlesac::{Mlesac, MlesacCost, MlesacState};
pub use estimators::msac::{Msac, MsacCost};
pub use estimators::ransac::{Ransac, RansacCost};
pub use estimators::tls::{Tls, Wtls, fit_wtls};
pub use fit::{LineEstimator, LineFit, Moments, ResidualStats};
pub use geometry::line::Line;
pub use geometry::normal::NormalLine;
pub use geometry::pose::Pose2;
pub use geometry::segment::Segment;
pub use geometry::similarity::{LineDifference, LineSimilarity};
pub use points::{PointSet, SoaPoints};

/// A point of the plane, in metres.
///
/// ```
/// let p = glm_fit::Point2::new(1.0, 2.0);
/// assert_eq!(p.x + p.y, 3.0);
/// ```
pub type Point2 = nalgebra::Point2<f64>;
/// A vector of the plane, in metres.
///
/// ```
/// let v = glm_fit::Vector2::new(3.0, 4.0);
/// assert_eq!(v.norm(), 5.0);
/// ```
pub type Vector2 = nalgebra::Vector2<f64>;
/// A 2×2 matrix; covariances of (α, r) are stored in this order.
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Tls};
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, i as f64 * 0.1)).collect();
/// let fit = Tls.fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// let c: glm_fit::Matrix2 = fit.covariance_unit; // [var α, cov; cov, var r]
/// assert_eq!(c[(0, 1)], c[(1, 0)]);
/// assert!(c[(0, 0)] > 0.0 && c[(1, 1)] > 0.0);
/// ```
pub type Matrix2 = nalgebra::Matrix2<f64>;

/// The random number generator every random algorithm of GLM takes.
///
/// Xoshiro256++ is fast, has a documented, portable output stream, and is seeded from
/// a `u64` by [`rng_from_seed`].
///
/// ```
/// use rand::RngExt;
/// let mut rng: glm_fit::GlmRng = glm_fit::rng_from_seed(1);
/// let x: f64 = rng.random();
/// assert!((0.0..1.0).contains(&x));
/// ```
pub type GlmRng = rand::rngs::Xoshiro256PlusPlus;

/// Makes the project's RNG from a seed; the same seed gives the same stream.
///
/// ```
/// use rand::RngExt;
/// let mut a = glm_fit::rng_from_seed(7);
/// let mut b = glm_fit::rng_from_seed(7);
/// assert_eq!(a.random::<u64>(), b.random::<u64>());
/// ```
pub fn rng_from_seed(seed: u64) -> GlmRng {
    use rand::SeedableRng;
    GlmRng::seed_from_u64(seed)
}

/// The seed of item `index`'s RNG in the stream `stream` (a method name, say) of a run
/// seeded with `seed`: FNV-1a of the name mixed with the seed and index by SplitMix64.
/// Per-scan RNGs seeded this way make parallel runs deterministic and independent of
/// the order scans are processed in.
///
/// ```
/// use glm_fit::scan_seed;
/// assert_eq!(scan_seed(1, "wsac", 3), scan_seed(1, "wsac", 3));
/// assert_ne!(scan_seed(1, "wsac", 3), scan_seed(1, "wsac", 4));
/// assert_ne!(scan_seed(1, "wsac", 3), scan_seed(1, "wsac-ge", 3));
/// ```
pub fn scan_seed(seed: u64, stream: &str, index: usize) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in stream.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    mix(mix(mix(seed) ^ h) ^ index as u64)
}

/// The RNG of item `index` in `stream` (see [`scan_seed`]).
///
/// ```
/// use rand::RngExt;
/// let mut a = glm_fit::scan_rng(7, "em", 0);
/// let mut b = glm_fit::scan_rng(7, "em", 0);
/// assert_eq!(a.random::<u64>(), b.random::<u64>());
/// ```
pub fn scan_rng(seed: u64, stream: &str, index: usize) -> GlmRng {
    rng_from_seed(scan_seed(seed, stream, index))
}

/// Wraps an angle to (−π, π].
///
/// ```
/// use std::f64::consts::PI;
/// assert!((glm_fit::wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
/// assert!((glm_fit::wrap_angle(-PI) - PI).abs() < 1e-12);
/// assert_eq!(glm_fit::wrap_angle(0.5), 0.5);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    let mut w = a.rem_euclid(TAU); // [0, 2π)
    if w > PI {
        w -= TAU;
    }
    // rem_euclid maps −π to π already; anything else lands in (−π, π].
    w
}
