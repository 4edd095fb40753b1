//! Rigid transforms of the plane, SE(2).
//!
//! A `Pose2` named `b_from_a` maps coordinates in frame `a` to frame `b`:
//! `world_from_scan * point_in_scan` is a point in the world frame, and
//! `world_from_robot * robot_from_scan` composes two transforms.
use crate::{Line, Point2, Vector2, wrap_angle};
use serde::{Deserialize, Serialize};
use std::ops::Mul;

/// A rigid transform (x, y, θ): rotate by θ, then translate by (x, y).
///
/// θ is kept in (−π, π].
///
/// ```
/// use glm_fit::{Point2, Pose2};
/// let world_from_robot = Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2);
/// let p = world_from_robot * Point2::new(1.0, 0.0);
/// assert!((p - Point2::new(1.0, 3.0)).norm() < 1e-12);
/// let back = world_from_robot.inverse() * p;
/// assert!((back - Point2::new(1.0, 0.0)).norm() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose2 {
    x: f64,
    y: f64,
    theta: f64,
}

impl Default for Pose2 {
    fn default() -> Self {
        Pose2::identity()
    }
}

impl Pose2 {
    /// A pose from a translation (metres) and a rotation (radians, wrapped).
    ///
    /// ```
    /// let p = glm_fit::Pose2::new(1.0, 2.0, 3.0 * std::f64::consts::PI);
    /// assert!((p.theta() - std::f64::consts::PI).abs() < 1e-12);
    /// ```
    pub fn new(x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2 {
            x,
            y,
            theta: wrap_angle(theta),
        }
    }

    /// The identity transform.
    ///
    /// ```
    /// let p = glm_fit::Point2::new(3.0, 4.0);
    /// assert_eq!(glm_fit::Pose2::identity() * p, p);
    /// ```
    pub fn identity() -> Pose2 {
        Pose2 {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        }
    }

    /// Translation x in metres.
    ///
    /// ```
    /// assert_eq!(glm_fit::Pose2::new(1.0, 2.0, 0.5).x(), 1.0);
    /// ```
    pub fn x(&self) -> f64 {
        self.x
    }

    /// Translation y in metres.
    ///
    /// ```
    /// assert_eq!(glm_fit::Pose2::new(1.0, 2.0, 0.5).y(), 2.0);
    /// ```
    pub fn y(&self) -> f64 {
        self.y
    }

    /// Rotation θ in radians, in (−π, π].
    ///
    /// ```
    /// assert_eq!(glm_fit::Pose2::new(1.0, 2.0, 0.5).theta(), 0.5);
    /// ```
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// The translation as a vector.
    ///
    /// ```
    /// assert_eq!(glm_fit::Pose2::new(1.0, 2.0, 0.5).translation(), glm_fit::Vector2::new(1.0, 2.0));
    /// ```
    pub fn translation(&self) -> Vector2 {
        Vector2::new(self.x, self.y)
    }

    /// True when every component is finite.
    ///
    /// ```
    /// assert!(!glm_fit::Pose2::new(f64::INFINITY, 0.0, 0.0).is_finite());
    /// ```
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// The inverse transform: `(a_from_b).inverse()` is `b_from_a`.
    ///
    /// ```
    /// use glm_fit::Pose2;
    /// let t = Pose2::new(0.3, -2.0, 1.1);
    /// let i = t * t.inverse();
    /// assert!(i.x().abs() < 1e-12 && i.y().abs() < 1e-12 && i.theta().abs() < 1e-12);
    /// ```
    pub fn inverse(&self) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2::new(
            -(c * self.x + s * self.y),
            s * self.x - c * self.y,
            -self.theta,
        )
    }

    /// Rotates a vector by θ (no translation).
    ///
    /// ```
    /// let v = glm_fit::Pose2::new(5.0, 5.0, std::f64::consts::FRAC_PI_2).rotate(&glm_fit::Vector2::new(1.0, 0.0));
    /// assert!(v.x.abs() < 1e-12 && (v.y - 1.0).abs() < 1e-12);
    /// ```
    pub fn rotate(&self, v: &Vector2) -> Vector2 {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// Applies the transform to a point given by raw coordinates.
    ///
    /// ```
    /// let (x, y) = glm_fit::Pose2::new(1.0, 0.0, 0.0).transform_xy(2.0, 3.0);
    /// assert_eq!((x, y), (3.0, 3.0));
    /// ```
    #[inline]
    pub fn transform_xy(&self, x: f64, y: f64) -> (f64, f64) {
        let (s, c) = self.theta.sin_cos();
        (c * x - s * y + self.x, s * x + c * y + self.y)
    }

    /// Applies the transform to a line: a line (α, r) in the source frame becomes
    /// α' = α + θ, r' = r + x cos α' + y sin α' in the target frame, normalised.
    ///
    /// ```
    /// use glm_fit::{Line, Point2, Pose2};
    /// let world_from_scan = Pose2::new(1.0, 2.0, 0.4);
    /// let line_in_scan = Line::new(0.2, 3.0);
    /// let line_in_world = world_from_scan.transform_line(&line_in_scan);
    /// let p_in_scan = line_in_scan.point_at(1.5);
    /// assert!(line_in_world.distance(&(world_from_scan * p_in_scan)) < 1e-12);
    /// ```
    pub fn transform_line(&self, line: &Line) -> Line {
        let alpha = line.alpha() + self.theta;
        let (s, c) = alpha.sin_cos();
        Line::new(alpha, line.r() + self.x * c + self.y * s)
    }

    /// The transform as a nalgebra isometry.
    ///
    /// ```
    /// let iso = glm_fit::Pose2::new(1.0, 2.0, 0.5).to_isometry();
    /// assert!((iso.rotation.angle() - 0.5).abs() < 1e-12);
    /// ```
    pub fn to_isometry(&self) -> nalgebra::Isometry2<f64> {
        nalgebra::Isometry2::new(self.translation(), self.theta)
    }

    /// A pose from a nalgebra isometry.
    ///
    /// ```
    /// let iso = nalgebra::Isometry2::new(nalgebra::Vector2::new(1.0, 2.0), 0.5);
    /// let p = glm_fit::Pose2::from_isometry(&iso);
    /// assert!((p.theta() - 0.5).abs() < 1e-12 && p.x() == 1.0);
    /// ```
    pub fn from_isometry(iso: &nalgebra::Isometry2<f64>) -> Pose2 {
        Pose2::new(iso.translation.x, iso.translation.y, iso.rotation.angle())
    }
}

impl Mul<Pose2> for Pose2 {
    type Output = Pose2;
    /// Composition: `(c_from_b * b_from_a)` is `c_from_a`.
    #[allow(clippy::suspicious_arithmetic_impl)] // rotations compose by adding angles
    fn mul(self, rhs: Pose2) -> Pose2 {
        let (x, y) = self.transform_xy(rhs.x, rhs.y);
        Pose2::new(x, y, self.theta + rhs.theta)
    }
}

impl Mul<Point2> for Pose2 {
    type Output = Point2;
    fn mul(self, p: Point2) -> Point2 {
        let (x, y) = self.transform_xy(p.x, p.y);
        Point2::new(x, y)
    }
}

impl Mul<&Point2> for &Pose2 {
    type Output = Point2;
    fn mul(self, p: &Point2) -> Point2 {
        let (x, y) = self.transform_xy(p.x, p.y);
        Point2::new(x, y)
    }
}

impl Mul<Line> for Pose2 {
    type Output = Line;
    fn mul(self, l: Line) -> Line {
        self.transform_line(&l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn composition_is_associative_with_points() {
        let a = Pose2::new(1.0, -2.0, 0.3);
        let b = Pose2::new(-0.5, 4.0, -2.9);
        let p = Point2::new(0.7, 0.2);
        let lhs = (a * b) * p;
        let rhs = a * (b * p);
        assert!((lhs - rhs).norm() < 1e-12);
    }

    #[test]
    fn isometry_roundtrip() {
        let a = Pose2::new(1.0, -2.0, 3.0);
        let b = Pose2::from_isometry(&a.to_isometry());
        assert!((a.x() - b.x()).abs() < 1e-12 && (a.theta() - b.theta()).abs() < 1e-12);
    }
}
