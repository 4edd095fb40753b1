//! Least-squares solvers of one registration step (SPEC §5): the closed-form weighted
//! point-to-point rigid transform, and the Gauss–Newton normal equations of the
//! point-to-line distance in the pose `(x, y, θ)`.
use glm_fit::Pose2;
use nalgebra::{Matrix3, Vector3};

/// Accumulates weighted point pairs `(p_in_current, q_in_reference)` and solves the
/// rigid transform `reference_from_current` minimising `Σ w |R p + t − q|²` in closed
/// form (Besl & McKay / Zhang; in 2D the rotation is an `atan2`).
///
/// ```
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::PointToPoint;
/// let truth = Pose2::new(0.3, -0.2, 0.4);
/// let mut s = PointToPoint::new();
/// for p in [Point2::new(1.0, 0.0), Point2::new(0.0, 2.0), Point2::new(-1.0, 1.0)] {
///     let q = truth * p;
///     s.add(p.x, p.y, q.x, q.y, 1.0);
/// }
/// let est = s.solve().unwrap();
/// assert!((est.x() - 0.3).abs() < 1e-12 && (est.theta() - 0.4).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointToPoint {
    w: f64,
    sp: [f64; 2],
    sq: [f64; 2],
    // Σ w p qᵀ entries.
    pxqx: f64,
    pxqy: f64,
    pyqx: f64,
    pyqy: f64,
    n: usize,
}

impl PointToPoint {
    /// An empty accumulator.
    pub fn new() -> PointToPoint {
        PointToPoint::default()
    }

    /// Adds the pair `p` (current frame) ↔ `q` (reference frame) with weight `w ≥ 0`.
    #[inline]
    pub fn add(&mut self, px: f64, py: f64, qx: f64, qy: f64, w: f64) {
        self.w += w;
        self.sp[0] += w * px;
        self.sp[1] += w * py;
        self.sq[0] += w * qx;
        self.sq[1] += w * qy;
        self.pxqx += w * px * qx;
        self.pxqy += w * px * qy;
        self.pyqx += w * py * qx;
        self.pyqy += w * py * qy;
        self.n += 1;
    }

    /// Number of pairs added.
    pub fn count(&self) -> usize {
        self.n
    }

    /// The optimal `reference_from_current`; `None` with fewer than 2 pairs or zero
    /// total weight.
    pub fn solve(&self) -> Option<Pose2> {
        if self.n < 2 || self.w <= 0.0 {
            return None;
        }
        let w = self.w;
        let (mpx, mpy) = (self.sp[0] / w, self.sp[1] / w);
        let (mqx, mqy) = (self.sq[0] / w, self.sq[1] / w);
        // Centred cross-covariance.
        let sxx = self.pxqx / w - mpx * mqx;
        let sxy = self.pxqy / w - mpx * mqy;
        let syx = self.pyqx / w - mpy * mqx;
        let syy = self.pyqy / w - mpy * mqy;
        let theta = (sxy - syx).atan2(sxx + syy);
        let (s, c) = theta.sin_cos();
        let tx = mqx - (c * mpx - s * mpy);
        let ty = mqy - (s * mpx + c * mpy);
        let pose = Pose2::new(tx, ty, theta);
        pose.is_finite().then_some(pose)
    }
}

/// Gauss–Newton normal equations of `Σ w (n · (R p + t) − d)²` in `(x, y, θ)`,
/// linearised at a pose; the building block of `tangent`, `pca-lorentz` and `glm`.
///
/// ```
/// use glm_fit::Pose2;
/// use glm_slam::PointToLine;
/// // Three walls x = 1, y = 1, x = −1; a small offset is recovered in one step.
/// let truth = Pose2::new(0.02, -0.01, 0.0);
/// let mut s = PointToLine::new(Pose2::identity());
/// for (nx, ny, d, px, py) in [(1.0, 0.0, 1.0, 1.0, 0.3), (0.0, 1.0, 1.0, 0.2, 1.0),
///                             (-1.0, 0.0, 1.0, -1.0, 0.5), (0.0, 1.0, 1.0, -0.4, 1.0)] {
///     // p is the current point whose reference image truth * p lies on the wall.
///     let p = truth.inverse() * glm_fit::Point2::new(px, py);
///     s.add(p.x, p.y, nx, ny, d, 1.0);
/// }
/// let est = s.step().unwrap();
/// assert!((est.x() - 0.02).abs() < 1e-9 && (est.y() + 0.01).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointToLine {
    pose: Pose2,
    c: f64,
    s: f64,
    h: Matrix3<f64>,
    g: Vector3<f64>,
    cost: f64,
    w: f64,
    n: usize,
}

impl PointToLine {
    /// An empty system linearised at `reference_from_current = pose`.
    pub fn new(pose: Pose2) -> PointToLine {
        let (s, c) = pose.theta().sin_cos();
        PointToLine {
            pose,
            c,
            s,
            h: Matrix3::zeros(),
            g: Vector3::zeros(),
            cost: 0.0,
            w: 0.0,
            n: 0,
        }
    }

    /// The residual `n · (R p + t) − d` of current point `p` at the linearisation pose.
    #[inline]
    pub fn residual(&self, px: f64, py: f64, nx: f64, ny: f64, d: f64) -> f64 {
        let (rx, ry) = self.rotated(px, py);
        self.residual_of_rotated(rx, ry, nx, ny, d)
    }

    /// `R p` at the linearisation pose.
    #[inline]
    fn rotated(&self, px: f64, py: f64) -> (f64, f64) {
        (self.c * px - self.s * py, self.s * px + self.c * py)
    }

    /// `n · (R p + t) − d` from `R p`.
    #[inline]
    fn residual_of_rotated(&self, rx: f64, ry: f64, nx: f64, ny: f64, d: f64) -> f64 {
        nx * (rx + self.pose.x()) + ny * (ry + self.pose.y()) - d
    }

    /// Adds current point `p` against the reference line `n · q = d` (unit `n`) with
    /// weight `w ≥ 0`.
    #[inline]
    pub fn add(&mut self, px: f64, py: f64, nx: f64, ny: f64, d: f64, w: f64) {
        let (rx, ry) = self.rotated(px, py);
        let e = self.residual_of_rotated(rx, ry, nx, ny, d);
        let j = Vector3::new(nx, ny, nx * (-ry) + ny * rx);
        self.h += (w * j) * j.transpose();
        self.g += (w * e) * j;
        self.cost += w * e * e;
        self.w += w;
        self.n += 1;
    }

    /// Number of terms added.
    pub fn count(&self) -> usize {
        self.n
    }

    /// Weighted sum of squared residuals at the linearisation pose.
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// Sum of weights.
    pub fn weight(&self) -> f64 {
        self.w
    }

    /// The information matrix `Σ w J Jᵀ` (x, y, θ).
    pub fn information(&self) -> Matrix3<f64> {
        self.h
    }

    /// One Gauss–Newton step: the updated pose. A tiny Levenberg damping keeps the
    /// step defined (and zero) along unobservable directions, such as along a
    /// corridor; `None` when there are fewer than 3 terms or the system is not finite.
    pub fn step(&self) -> Option<Pose2> {
        if self.n < 3 {
            return None;
        }
        let damp = 1e-9 * self.h.trace().max(1e-300);
        let mut h = self.h;
        for i in 0..3 {
            h[(i, i)] += damp;
        }
        let delta = h.cholesky()?.solve(&(-self.g));
        if !delta.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(Pose2::new(
            self.pose.x() + delta[0],
            self.pose.y() + delta[1],
            self.pose.theta() + delta[2],
        ))
    }
}
