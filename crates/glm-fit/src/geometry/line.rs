//! Lines in polar normal form (SPEC vocabulary, thesis eq. 2.6).
use crate::{GeometryError, Point2, Vector2, wrap_angle};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Below this distance to the origin (metres) the sign of `r` is ambiguous and the
/// normal angle is chosen in [0, π) (SPEC vocabulary).
///
/// ```
/// // r ≈ 0: α is chosen in [0, π).
/// let l = glm_fit::Line::new(-1.0, glm_fit::geometry::line::R_ZERO_EPS / 2.0);
/// assert!(l.alpha() >= 0.0);
/// ```
pub const R_ZERO_EPS: f64 = 1e-12;

/// A line `x cos α + y sin α = r` in polar normal form.
///
/// Always normalised: `r ≥ 0`, `α ∈ (−π, π]`; when `r` is within [`R_ZERO_EPS`] of
/// zero, `α ∈ [0, π)`. α is the angle of the normal in radians, r the distance from
/// the origin in metres.
///
/// ```
/// use glm_fit::{Line, Point2};
/// let l = Line::new(0.0, -2.0); // negative r flips the normal
/// assert!((l.alpha() - std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(l.r(), 2.0);
/// assert!(l.signed_distance(&Point2::new(-2.0, 5.0)).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawLine", into = "RawLine")]
pub struct Line {
    alpha: f64,
    r: f64,
}

#[derive(Serialize, Deserialize)]
struct RawLine {
    alpha: f64,
    r: f64,
}

impl TryFrom<RawLine> for Line {
    type Error = GeometryError;
    fn try_from(raw: RawLine) -> Result<Self, Self::Error> {
        Line::try_new(raw.alpha, raw.r)
    }
}

impl From<Line> for RawLine {
    fn from(l: Line) -> Self {
        RawLine {
            alpha: l.alpha,
            r: l.r,
        }
    }
}

impl Line {
    /// Makes a line from any (α, r) and normalises it. Non-finite input gives a
    /// non-finite line (see [`Line::is_finite`]); use [`Line::try_new`] to reject it.
    ///
    /// ```
    /// let l = glm_fit::Line::new(3.0 * std::f64::consts::PI, 1.0);
    /// assert!((l.alpha() - std::f64::consts::PI).abs() < 1e-12);
    /// ```
    pub fn new(alpha: f64, r: f64) -> Line {
        let (mut alpha, mut r) = (alpha, r);
        if r < 0.0 {
            r = -r;
            alpha += PI;
        }
        alpha = wrap_angle(alpha);
        if r < R_ZERO_EPS && !(0.0..PI).contains(&alpha) {
            // (α, r) and (α ± π, −r) are the same line; with r ≈ 0 pick α ∈ [0, π).
            alpha = if alpha < 0.0 { alpha + PI } else { alpha - PI };
            if alpha >= PI {
                alpha -= PI;
            }
        }
        Line { alpha, r }
    }

    /// Like [`Line::new`] but rejects NaN or infinite parameters.
    ///
    /// ```
    /// assert!(glm_fit::Line::try_new(f64::NAN, 1.0).is_err());
    /// assert!(glm_fit::Line::try_new(0.3, 1.0).is_ok());
    /// ```
    pub fn try_new(alpha: f64, r: f64) -> Result<Line, GeometryError> {
        if !alpha.is_finite() || !r.is_finite() {
            return Err(GeometryError::NonFinite {
                what: "line parameters",
            });
        }
        Ok(Line::new(alpha, r))
    }

    /// The line with unit normal `normal` (need not be unit length) through `point`.
    ///
    /// ```
    /// use glm_fit::{Line, Point2, Vector2};
    /// let l = Line::from_normal_and_point(Vector2::new(0.0, 2.0), Point2::new(7.0, 3.0)).unwrap();
    /// assert!((l.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    /// assert!((l.r() - 3.0).abs() < 1e-12);
    /// ```
    pub fn from_normal_and_point(normal: Vector2, point: Point2) -> Result<Line, GeometryError> {
        let n = normal.norm();
        if !n.is_finite() || !point.coords.iter().all(|c| c.is_finite()) {
            return Err(GeometryError::NonFinite {
                what: "normal or point",
            });
        }
        if n == 0.0 {
            return Err(GeometryError::CoincidentPoints);
        }
        let u = normal / n;
        Ok(Line::new(u.y.atan2(u.x), u.dot(&point.coords)))
    }

    /// The line through two distinct points.
    ///
    /// ```
    /// use glm_fit::{Line, Point2};
    /// let l = Line::through_points(Point2::new(1.0, -5.0), Point2::new(1.0, 5.0)).unwrap();
    /// assert!(l.alpha().abs() < 1e-12 && (l.r() - 1.0).abs() < 1e-12);
    /// assert!(Line::through_points(Point2::origin(), Point2::origin()).is_err());
    /// ```
    pub fn through_points(a: Point2, b: Point2) -> Result<Line, GeometryError> {
        if !a
            .coords
            .iter()
            .chain(b.coords.iter())
            .all(|c| c.is_finite())
        {
            return Err(GeometryError::NonFinite { what: "points" });
        }
        let d = b - a;
        if d.x == 0.0 && d.y == 0.0 {
            return Err(GeometryError::CoincidentPoints);
        }
        Line::from_normal_and_point(Vector2::new(-d.y, d.x), a)
    }

    /// Normal angle α in radians, in (−π, π].
    ///
    /// ```
    /// assert_eq!(glm_fit::Line::new(0.25, 1.0).alpha(), 0.25);
    /// ```
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Distance r ≥ 0 from the origin, in metres.
    ///
    /// ```
    /// assert_eq!(glm_fit::Line::new(0.25, -1.0).r(), 1.0);
    /// ```
    pub fn r(&self) -> f64 {
        self.r
    }

    /// True when both parameters are finite.
    ///
    /// ```
    /// assert!(!glm_fit::Line::new(f64::NAN, 1.0).is_finite());
    /// ```
    pub fn is_finite(&self) -> bool {
        self.alpha.is_finite() && self.r.is_finite()
    }

    /// Unit normal `(cos α, sin α)`, pointing from the origin towards the line.
    ///
    /// ```
    /// let n = glm_fit::Line::new(std::f64::consts::FRAC_PI_2, 1.0).normal();
    /// assert!(n.x.abs() < 1e-12 && (n.y - 1.0).abs() < 1e-12);
    /// ```
    pub fn normal(&self) -> Vector2 {
        Vector2::new(self.alpha.cos(), self.alpha.sin())
    }

    /// Unit direction `(−sin α, cos α)`: the normal turned by +90°.
    ///
    /// ```
    /// let d = glm_fit::Line::new(0.0, 1.0).direction();
    /// assert_eq!((d.x, d.y), (-0.0, 1.0));
    /// ```
    pub fn direction(&self) -> Vector2 {
        Vector2::new(-self.alpha.sin(), self.alpha.cos())
    }

    /// Orthogonal error `e = x cos α + y sin α − r` (thesis eq. 2.8): positive on the
    /// far side of the line from the origin.
    ///
    /// ```
    /// use glm_fit::{Line, Point2};
    /// let l = Line::new(0.0, 1.0);
    /// assert_eq!(l.signed_distance(&Point2::new(3.0, 9.0)), 2.0);
    /// ```
    #[inline]
    pub fn signed_distance(&self, p: &Point2) -> f64 {
        self.signed_distance_xy(p.x, p.y)
    }

    /// [`Line::signed_distance`] on raw coordinates (for struct-of-arrays data).
    ///
    /// ```
    /// assert_eq!(glm_fit::Line::new(0.0, 1.0).signed_distance_xy(0.5, 7.0), -0.5);
    /// ```
    #[inline]
    pub fn signed_distance_xy(&self, x: f64, y: f64) -> f64 {
        let (s, c) = self.alpha.sin_cos();
        x * c + y * s - self.r
    }

    /// Absolute orthogonal distance from `p` to the line.
    ///
    /// ```
    /// assert_eq!(glm_fit::Line::new(0.0, 1.0).distance(&glm_fit::Point2::new(0.5, 7.0)), 0.5);
    /// ```
    pub fn distance(&self, p: &Point2) -> f64 {
        self.signed_distance(p).abs()
    }

    /// The point of the line closest to the origin, `r · n`.
    ///
    /// ```
    /// let f = glm_fit::Line::new(0.0, 2.0).foot();
    /// assert_eq!(f, glm_fit::Point2::new(2.0, 0.0));
    /// ```
    pub fn foot(&self) -> Point2 {
        Point2::from(self.normal() * self.r)
    }

    /// Orthogonal projection of `p` onto the line.
    ///
    /// ```
    /// use glm_fit::{Line, Point2};
    /// let p = Line::new(std::f64::consts::FRAC_PI_2, 2.0).project(&Point2::new(5.0, -1.0));
    /// assert!((p - Point2::new(5.0, 2.0)).norm() < 1e-12);
    /// ```
    pub fn project(&self, p: &Point2) -> Point2 {
        p - self.normal() * self.signed_distance(p)
    }

    /// Coordinate of the projection of `p` along [`Line::direction`], measured from
    /// [`Line::foot`].
    ///
    /// ```
    /// let l = glm_fit::Line::new(0.0, 2.0);
    /// assert_eq!(l.coordinate(&glm_fit::Point2::new(2.0, 3.0)), 3.0);
    /// ```
    pub fn coordinate(&self, p: &Point2) -> f64 {
        self.direction().dot(&p.coords)
    }

    /// The point at coordinate `t` along the line (inverse of [`Line::coordinate`]).
    ///
    /// ```
    /// let l = glm_fit::Line::new(0.0, 2.0);
    /// assert_eq!(l.point_at(3.0), glm_fit::Point2::new(2.0, 3.0));
    /// ```
    pub fn point_at(&self, t: f64) -> Point2 {
        self.foot() + self.direction() * t
    }

    /// The intersection point of two lines.
    ///
    /// ```
    /// use glm_fit::{Line, Point2};
    /// let a = Line::new(0.0, 1.0);
    /// let b = Line::new(std::f64::consts::FRAC_PI_2, 2.0);
    /// assert!((a.intersection(&b).unwrap() - Point2::new(1.0, 2.0)).norm() < 1e-12);
    /// assert!(a.intersection(&Line::new(0.0, 3.0)).is_err());
    /// ```
    pub fn intersection(&self, other: &Line) -> Result<Point2, GeometryError> {
        let (s1, c1) = self.alpha.sin_cos();
        let (s2, c2) = other.alpha.sin_cos();
        let det = c1 * s2 - s1 * c2; // sin(α2 − α1)
        if det.abs() < 1e-12 {
            return Err(GeometryError::Parallel);
        }
        let x = (self.r * s2 - other.r * s1) / det;
        let y = (c1 * other.r - c2 * self.r) / det;
        Ok(Point2::new(x, y))
    }

    /// The same line with the opposite normal, as raw (α + π, −r) parameters; used to
    /// compare lines whose normalised forms lie on either side of a wrap.
    ///
    /// ```
    /// let (a, r) = glm_fit::Line::new(0.5, 2.0).flipped_parameters();
    /// assert!((a - (0.5 - std::f64::consts::PI)).abs() < 1e-12 && r == -2.0);
    /// ```
    pub fn flipped_parameters(&self) -> (f64, f64) {
        (wrap_angle(self.alpha + PI), -self.r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalisation_rules() {
        let l = Line::new(-0.5, -1.0);
        assert!((l.alpha() - (PI - 0.5)).abs() < 1e-12);
        assert_eq!(l.r(), 1.0);
        let z = Line::new(-PI / 2.0, 0.0);
        assert!((z.alpha() - PI / 2.0).abs() < 1e-12);
        let z = Line::new(PI, 0.0);
        assert!(z.alpha().abs() < 1e-12);
        let z = Line::new(PI / 3.0, 0.0);
        assert!((z.alpha() - PI / 3.0).abs() < 1e-12);
    }

    #[test]
    fn through_points_contains_both() {
        let a = Point2::new(1.0, 2.0);
        let b = Point2::new(-3.0, 0.5);
        let l = Line::through_points(a, b).unwrap();
        assert!(l.distance(&a) < 1e-12 && l.distance(&b) < 1e-12);
        assert!(l.r() >= 0.0);
    }

    #[test]
    fn coordinate_roundtrip() {
        let l = Line::new(0.7, 3.0);
        let p = l.point_at(-2.5);
        assert!(l.distance(&p) < 1e-12);
        assert!((l.coordinate(&p) + 2.5).abs() < 1e-12);
    }
}
