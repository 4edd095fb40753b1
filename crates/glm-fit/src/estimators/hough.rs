//! Hough transform for a single line (SPEC §1.2, thesis §2.6).
//!
//! Each point votes, for every normal angle α of the accumulator, in the cell of
//! `r = x cos α + y sin α`; the most voted cell gives the line, which is then refined
//! by TLS on the points within one cell width of it. One accumulator,
//! [`HoughAccumulator`], serves the single-line [`Hough`] (weighted `f32` votes, r
//! measured from the centre of the points' bounding box, so memory depends on the
//! data's size, not on its distance from the origin) and the multi-line extractors
//! (`u16` counts about the sensor).
use crate::estimators::consensus::{classify, fit_subset, positive_bounds};
use crate::estimators::tls::validate_positive;
use crate::{
    FitError, GlmRng, Line, LineEstimator, LineFit, Point2, PointSet, ResidualStats, check_positive,
};
use std::f64::consts::{PI, TAU};

/// Single-line Hough transform with TLS refinement.
///
/// Votes are the point weights (1 when `None`). Ties between cells go to the first
/// cell in (α, r) order, so the result is deterministic. `iterations` counts the TLS
/// refits.
///
/// ```
/// use glm_fit::{Hough, LineEstimator, Point2};
/// let mut pts: Vec<_> = (0..50).map(|i| Point2::new(0.5 + i as f64 * 0.02, 2.0)).collect();
/// pts.extend([Point2::new(0.0, 0.0), Point2::new(1.0, 0.5), Point2::new(0.3, 1.2)]);
/// let fit = Hough::default().fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert!((fit.line.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
/// assert!((fit.line.r() - 2.0).abs() < 1e-9);
/// assert_eq!(fit.inliers.unwrap().len(), 50);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hough {
    /// Δα_H, radians (rounded so that it divides 2π). Default 1° = π/180.
    pub angle_resolution: f64,
    /// Δr_H, metres. Default 0.01 m.
    pub distance_resolution: f64,
    /// Half-width of the band about the peak line whose points are refitted, metres;
    /// `None` (default) = one cell width Δr_H. Use ≈ 3σ when the noise σ exceeds the
    /// cell width.
    pub refine_band: Option<f64>,
    /// Number of TLS refits, each on the points within the band of the previous line
    /// (≥ 1). Default 2.
    pub refine_rounds: usize,
    /// Largest accumulator size in cells; beyond it the fit fails with
    /// [`FitError::InvalidOption`] instead of allocating. Default 2²² cells (16 MiB).
    pub max_cells: usize,
}

impl Default for Hough {
    fn default() -> Self {
        Hough {
            angle_resolution: PI / 180.0,
            distance_resolution: 0.01,
            refine_band: None,
            refine_rounds: 2,
            max_cells: 1 << 22,
        }
    }
}

impl Hough {
    /// Hough with resolutions Δα_H (rad) and Δr_H (m), the other options at their
    /// defaults, validated ([`Hough::validate`]).
    ///
    /// ```
    /// use glm_fit::Hough;
    /// assert_eq!(Hough::new(0.01, 0.02).unwrap().distance_resolution, 0.02);
    /// assert!(Hough::new(0.01, 0.0).is_err());
    /// ```
    pub fn new(angle_resolution: f64, distance_resolution: f64) -> Result<Hough, FitError> {
        let h = Hough {
            angle_resolution,
            distance_resolution,
            ..Hough::default()
        };
        h.validate()?;
        Ok(h)
    }

    /// Checks every option; the error names the field.
    ///
    /// ```
    /// use glm_fit::Hough;
    /// assert!(Hough::default().validate().is_ok());
    /// assert!(Hough { angle_resolution: 0.0, ..Hough::default() }.validate().is_err());
    /// assert!(Hough { refine_band: Some(-1.0), ..Hough::default() }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), FitError> {
        let da = self.angle_resolution;
        if !(da.is_finite() && da > 0.0 && da <= PI) {
            return Err(FitError::InvalidOption {
                name: "angle_resolution",
                reason: "must be in (0, π]",
            });
        }
        check_positive("distance_resolution", self.distance_resolution)?;
        if let Some(band) = self.refine_band {
            check_positive("refine_band", band)?;
        }
        Ok(())
    }

    /// The peak of the accumulator: the centre line of the most voted cell, and its
    /// votes.
    ///
    /// ```
    /// use glm_fit::{Hough, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, i as f64 * 0.1)).collect();
    /// let (line, votes) = Hough::default().peak(&pts, None).unwrap();
    /// assert!(line.alpha().abs() < 1e-12 && (line.r() - 1.0).abs() <= 0.005 && votes == 10.0);
    /// ```
    pub fn peak<P: PointSet + ?Sized>(
        &self,
        points: &P,
        weights: Option<&[f64]>,
    ) -> Result<(Line, f64), FitError> {
        validate_positive(points, weights)?;
        self.validate()?;
        let (da, dr) = (self.angle_resolution, self.distance_resolution);
        let (x0, y0, x1, y1) = positive_bounds(points, weights);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let half = 0.5 * (x1 - x0).hypot(y1 - y0);
        if half.is_nan() || half <= 0.0 {
            return Err(FitError::Degenerate("all weighted points coincide"));
        }
        let cells = HoughAccumulator::<f32>::cell_count(da, dr, half);
        if cells.is_nan() || cells > self.max_cells as f64 {
            return Err(FitError::InvalidOption {
                name: "max_cells",
                reason: "the accumulator for this data extent and resolution is too large",
            });
        }
        let mut acc = HoughAccumulator::<f32>::default();
        acc.reset_about(da, dr, half, (cx, cy))?;
        for i in 0..points.len() {
            let a = weights.map_or(1.0, |w| w[i]);
            if a > 0.0 {
                let (x, y) = points.xy(i);
                acc.vote_weighted(x, y, a as f32);
            }
        }
        let (cell, votes) = acc.peak();
        Ok((acc.cell_line(cell), f64::from(votes)))
    }
}

impl LineEstimator for Hough {
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        _rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        let band = self.refine_band.unwrap_or(self.distance_resolution);
        check_positive("refine_band", band)?;
        // `classify` keeps abs(e) < band; "within one cell width" includes it.
        let band = band * (1.0 + 1e-12);
        let (mut line, _) = self.peak(points, weights)?;
        // Invariant: `inliers` are the points within the band of `line`.
        let mut inliers = Vec::new();
        classify(&line, points, weights, band, &mut inliers);
        let mut moments = None;
        let mut rounds = 0;
        for _ in 0..self.refine_rounds.max(1) {
            if inliers.len() < 2 {
                break;
            }
            let Ok((l, m)) = fit_subset(points, weights, &inliers) else {
                break;
            };
            line = l;
            moments = Some(m);
            rounds += 1;
            classify(&line, points, weights, band, &mut inliers);
        }
        let Some(m) = moments else {
            return Err(FitError::NoConsensus(
                "fewer than two distinct points within one cell of the Hough peak",
            ));
        };
        Ok(LineFit {
            line,
            covariance_unit: m.covariance_unit(&line),
            residuals: ResidualStats::of(&line, points, inliers.iter().copied()),
            inliers: Some(inliers),
            iterations: rounds,
            converged: true,
        })
    }
}

/// The value of one accumulator cell: `u16` counts (saturating) or `f32` weights.
///
/// ```
/// use glm_fit::HoughVote;
/// assert_eq!(u16::MAX.plus(1), u16::MAX);
/// assert_eq!(2.5f32.minus(0.5), 2.0);
/// ```
pub trait HoughVote: Copy + Default + PartialEq + PartialOrd + std::fmt::Debug {
    /// The vote of one unweighted point.
    const ONE: Self;
    /// `self` with `w` more votes.
    fn plus(self, w: Self) -> Self;
    /// `self` with `w` votes withdrawn.
    fn minus(self, w: Self) -> Self;
    /// The largest of `cells` (0 when empty).
    fn max_of(cells: &[Self]) -> Self;
}

impl HoughVote for u16 {
    const ONE: u16 = 1;
    #[inline]
    fn plus(self, w: u16) -> u16 {
        self.saturating_add(w)
    }
    #[inline]
    fn minus(self, w: u16) -> u16 {
        self.saturating_sub(w)
    }
    #[inline]
    fn max_of(cells: &[u16]) -> u16 {
        cells.iter().copied().max().unwrap_or(0)
    }
}

impl HoughVote for f32 {
    const ONE: f32 = 1.0;
    #[inline]
    fn plus(self, w: f32) -> f32 {
        self + w
    }
    #[inline]
    fn minus(self, w: f32) -> f32 {
        self - w
    }
    #[inline]
    fn max_of(cells: &[f32]) -> f32 {
        cells.iter().copied().fold(0.0, f32::max)
    }
}

/// A reusable (α, r) vote accumulator (SPEC §1.2, §2.4, thesis §2.6, §3.5.4): α over a
/// full turn in `n_α` steps, r ≥ 0 from an origin (the sensor, or any centre given to
/// [`HoughAccumulator::reset_about`]) in cells of `r_resolution`; each point votes
/// once per α in the cell of `r = (x − o_x) cos α + (y − o_y) sin α` (skipped where
/// r < −½ cell). Cells hold `V` ([`HoughVote`]): `u16` counts (default) or `f32`
/// weights. Votes can be withdrawn ([`HoughAccumulator::unvote`]), so a multi-line
/// extractor peaks, removes the points of the line it took, and peaks again. Reuse
/// one accumulator across scans: [`HoughAccumulator::reset`] keeps its buffers (and
/// its cos/sin table while the angular resolution stays the same), so a warmed
/// accumulator does not allocate.
///
/// ```
/// use glm_fit::HoughAccumulator;
/// let mut acc: HoughAccumulator = HoughAccumulator::default();
/// acc.reset(1f64.to_radians(), 0.02, 3.0).unwrap();
/// for i in 0..20 {
///     acc.vote(2.0, -0.5 + 0.05 * i as f64); // the wall x = 2
/// }
/// let (cell, votes) = acc.peak();
/// assert_eq!(votes, 20);
/// let line = acc.cell_line(cell);
/// assert!(line.alpha().abs() < 1e-9 && (line.r() - 2.0).abs() < 1e-9);
/// assert!(acc.reset(0.0, 0.02, 3.0).is_err());
/// ```
#[derive(Debug, Clone, Default)]
pub struct HoughAccumulator<V = u16> {
    cos_sin: Vec<(f64, f64)>,
    step: f64,
    n_r: usize,
    r_resolution: f64,
    inv_dr: f64,
    origin: (f64, f64),
    acc: Vec<V>,
}

/// The most cells an accumulator holds (16 MiB of `u16` votes). A turn at 1° over
/// 0.02 m cells reaches it only beyond 466 km; far finer resolutions shorten the
/// r extent instead of growing memory without bound.
pub const MAX_HOUGH_CELLS: usize = 1 << 23;

/// Steps per turn for `alpha_resolution` (rounded, 4 to 100 000).
fn alpha_steps(alpha_resolution: f64) -> usize {
    ((TAU / alpha_resolution).round() as usize).clamp(4, 100_000)
}

impl<V: HoughVote> HoughAccumulator<V> {
    /// Empties the accumulator for angular resolution `alpha_resolution` (rad, in
    /// (0, 2π], rounded to a whole number of steps per turn, 4 to 100 000) and
    /// `r_resolution` (m, > 0), for points at most `r_max` (m, ≥ 0) from the origin
    /// (0, 0). The accumulator holds at most [`MAX_HOUGH_CELLS`] cells: when the
    /// extent needs more, r is covered up to `MAX_HOUGH_CELLS / steps` cells and
    /// farther points do not vote in the cells beyond.
    ///
    /// ```
    /// let mut acc = glm_fit::HoughAccumulator::<u16>::default();
    /// acc.reset(1e-4, 1e-6, 1e9).unwrap();
    /// assert!(acc.cells() <= glm_fit::MAX_HOUGH_CELLS);
    /// acc.vote(1e8, 0.0); // votes only for its lines passing within the extent
    /// assert_eq!(acc.peak().1, 1);
    /// ```
    pub fn reset(
        &mut self,
        alpha_resolution: f64,
        r_resolution: f64,
        r_max: f64,
    ) -> Result<(), FitError> {
        self.reset_about(alpha_resolution, r_resolution, r_max, (0.0, 0.0))
    }

    /// [`HoughAccumulator::reset`] with r measured from `origin` (points at most
    /// `r_max` from it); [`HoughAccumulator::cell_line`] gives lines in the original
    /// frame.
    ///
    /// ```
    /// let mut acc = glm_fit::HoughAccumulator::<f32>::default();
    /// acc.reset_about(0.1, 0.05, 1.0, (10.0, 0.0)).unwrap();
    /// acc.vote_weighted(10.5, 0.0, 2.5);
    /// let (cell, votes) = acc.peak();
    /// assert_eq!(votes, 2.5);
    /// assert!((acc.cell_line(cell).r() - 10.5).abs() < 1e-12);
    /// ```
    pub fn reset_about(
        &mut self,
        alpha_resolution: f64,
        r_resolution: f64,
        r_max: f64,
        origin: (f64, f64),
    ) -> Result<(), FitError> {
        if !(alpha_resolution.is_finite() && alpha_resolution > 0.0) {
            return Err(FitError::InvalidOption {
                name: "alpha_resolution",
                reason: "must be finite and > 0",
            });
        }
        check_positive("r_resolution", r_resolution)?;
        if !(r_max.is_finite() && r_max >= 0.0) {
            return Err(FitError::InvalidOption {
                name: "r_max",
                reason: "must be finite and ≥ 0",
            });
        }
        if !(origin.0.is_finite() && origin.1.is_finite()) {
            return Err(FitError::InvalidOption {
                name: "origin",
                reason: "must be finite",
            });
        }
        let n_alpha = alpha_steps(alpha_resolution);
        let step = TAU / n_alpha as f64;
        if self.cos_sin.len() != n_alpha || self.step != step {
            self.cos_sin.clear();
            self.cos_sin.extend((0..n_alpha).map(|k| {
                let (sn, c) = (k as f64 * step).sin_cos();
                (c, sn)
            }));
            self.step = step;
        }
        self.r_resolution = r_resolution;
        self.inv_dr = 1.0 / r_resolution;
        self.origin = origin;
        let cap = (MAX_HOUGH_CELLS / n_alpha).max(2);
        self.n_r = ((r_max * self.inv_dr).min(cap as f64) as usize + 2).min(cap);
        self.acc.clear();
        self.acc.resize(n_alpha * self.n_r, V::default());
        Ok(())
    }

    /// The number of cells held since the last reset (at most [`MAX_HOUGH_CELLS`]).
    pub fn cells(&self) -> usize {
        self.acc.len()
    }

    /// The number of cells [`HoughAccumulator::reset`] would allocate for these
    /// parameters, before the cap on the r cells (a float, so that absurd resolutions
    /// can be refused without overflow). Parameters as for `reset`.
    ///
    /// ```
    /// let n = glm_fit::HoughAccumulator::<u16>::cell_count(1f64.to_radians(), 0.5, 1.0);
    /// assert_eq!(n, 360.0 * 4.0);
    /// ```
    pub fn cell_count(alpha_resolution: f64, r_resolution: f64, r_max: f64) -> f64 {
        alpha_steps(alpha_resolution) as f64 * ((r_max / r_resolution).floor() + 2.0)
    }

    #[inline]
    fn cast(&mut self, x: f64, y: f64, w: V, add: bool) {
        let (n_r, inv_dr) = (self.n_r, self.inv_dr);
        let (x, y) = (x - self.origin.0, y - self.origin.1);
        for (k, &(c, s)) in self.cos_sin.iter().enumerate() {
            let r = (x * c + y * s) * inv_dr;
            // Within the extent `reset` sized, b < n_r always; beyond a capped
            // extent the point does not vote.
            if r > -0.5 && r + 0.5 < n_r as f64 {
                let cell = &mut self.acc[k * n_r + (r + 0.5) as usize];
                *cell = if add { cell.plus(w) } else { cell.minus(w) };
            }
        }
    }

    /// Adds one vote of the point (x, y) (`u16` cells saturate at 65 535).
    #[inline]
    pub fn vote(&mut self, x: f64, y: f64) {
        self.cast(x, y, V::ONE, true);
    }

    /// Adds `w` votes of the point (x, y).
    #[inline]
    pub fn vote_weighted(&mut self, x: f64, y: f64, w: V) {
        self.cast(x, y, w, true);
    }

    /// Withdraws the vote of a point added before by [`HoughAccumulator::vote`].
    ///
    /// ```
    /// let mut acc: glm_fit::HoughAccumulator = Default::default();
    /// acc.reset(0.1, 0.05, 2.0).unwrap();
    /// acc.vote(1.0, 0.0);
    /// acc.unvote(1.0, 0.0);
    /// assert_eq!(acc.peak().1, 0);
    /// ```
    #[inline]
    pub fn unvote(&mut self, x: f64, y: f64) {
        self.cast(x, y, V::ONE, false);
    }

    /// The first cell (in (α, r) order) with the most votes, and its votes (cell 0
    /// with no votes).
    pub fn peak(&self) -> (usize, V) {
        // Two vectorisable passes: the maximum, then its first cell.
        let votes = V::max_of(&self.acc);
        let best = self.acc.iter().position(|&n| n == votes).unwrap_or(0);
        (best, votes)
    }

    /// The votes of `cell`.
    ///
    /// ```
    /// let mut acc: glm_fit::HoughAccumulator = Default::default();
    /// acc.reset(0.1, 0.05, 2.0).unwrap();
    /// acc.vote(1.0, 0.0);
    /// assert_eq!(acc.votes(acc.peak().0), 1);
    /// ```
    pub fn votes(&self, cell: usize) -> V {
        self.acc[cell]
    }

    /// Sets the votes of `cell` to 0 (a peak that gave no line is not revisited).
    ///
    /// ```
    /// let mut acc: glm_fit::HoughAccumulator = Default::default();
    /// acc.reset(0.1, 0.05, 2.0).unwrap();
    /// acc.vote(1.0, 0.0);
    /// let (cell, _) = acc.peak();
    /// acc.clear_cell(cell);
    /// assert_eq!(acc.votes(cell), 0);
    /// ```
    pub fn clear_cell(&mut self, cell: usize) {
        self.acc[cell] = V::default();
    }

    /// The line at the centre of `cell`: α = k · step, r = b · r_resolution from the
    /// origin, expressed in the original frame.
    ///
    /// ```
    /// let mut acc: glm_fit::HoughAccumulator = Default::default();
    /// acc.reset(std::f64::consts::FRAC_PI_2, 0.5, 2.0).unwrap();
    /// for x in [-0.9, 0.0, 0.9] {
    ///     acc.vote(x, 1.0); // y = 1: α = 90°, r = 1
    /// }
    /// let l = acc.cell_line(acc.peak().0);
    /// assert!((l.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-12 && l.r() == 1.0);
    /// ```
    pub fn cell_line(&self, cell: usize) -> Line {
        let (k, b) = (cell / self.n_r, cell % self.n_r);
        let alpha = k as f64 * self.step;
        let r = b as f64 * self.r_resolution;
        if self.origin == (0.0, 0.0) {
            return Line::new(alpha, r);
        }
        let (s, c) = alpha.sin_cos();
        Line::new(alpha, r + self.origin.0 * c + self.origin.1 * s)
    }
}
