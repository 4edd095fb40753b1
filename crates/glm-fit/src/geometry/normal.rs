//! A line's normal form with cos α and sin α computed once (SPEC, vocabulary), for
//! loops that measure many distances to one line.
use crate::Line;

/// The line `x cos α + y sin α = r` stored as (cos α, sin α, r): distances cost two
/// multiplications and no trigonometry ([`Line::signed_distance_xy`] evaluates
/// sin/cos on every call). Built from a [`Line`] ([`NormalLine::of`]) or through two
/// points ([`NormalLine::through`], r of either sign); [`NormalLine::line`] converts
/// back to the normalised polar form.
///
/// ```
/// use glm_fit::{Line, NormalLine};
/// let l = NormalLine::of(&Line::new(0.0, 2.0)); // x = 2
/// assert_eq!(l.signed(3.0, 7.0), 1.0);
/// assert_eq!(l.distance(1.5, -4.0), 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalLine {
    c: f64,
    s: f64,
    r: f64,
}

impl NormalLine {
    /// The line with unit normal (`cos`, `sin`) at signed distance `r` from the
    /// origin; the caller guarantees cos² + sin² = 1.
    ///
    /// ```
    /// let l = glm_fit::NormalLine::from_unit_normal(0.0, 1.0, 3.0); // y = 3
    /// assert_eq!(l.signed(5.0, 4.0), 1.0);
    /// ```
    #[inline]
    pub fn from_unit_normal(cos: f64, sin: f64, r: f64) -> NormalLine {
        NormalLine { c: cos, s: sin, r }
    }

    /// The line of `line`, with its cosine and sine evaluated once.
    ///
    /// ```
    /// use glm_fit::{Line, NormalLine};
    /// let n = NormalLine::of(&Line::new(0.5, 1.0));
    /// assert_eq!((n.cos(), n.sin(), n.r()), (0.5f64.cos(), 0.5f64.sin(), 1.0));
    /// ```
    #[inline]
    pub fn of(line: &Line) -> NormalLine {
        let (s, c) = line.alpha().sin_cos();
        NormalLine { c, s, r: line.r() }
    }

    /// The line through two points; `None` when they coincide or are not finite.
    /// Its normal is the direction (x₂ − x₁, y₂ − y₁) turned by +90°, so r may be
    /// negative.
    ///
    /// ```
    /// let l = glm_fit::NormalLine::through(1.0, 0.0, 1.0, 2.0).unwrap();
    /// assert!(l.distance(1.0, 5.0) < 1e-15);
    /// assert!(glm_fit::NormalLine::through(1.0, 1.0, 1.0, 1.0).is_none());
    /// ```
    #[inline]
    pub fn through(x1: f64, y1: f64, x2: f64, y2: f64) -> Option<NormalLine> {
        let (dx, dy) = (x2 - x1, y2 - y1);
        let len = (dx * dx + dy * dy).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let (c, s) = (-dy / len, dx / len);
        Some(NormalLine {
            c,
            s,
            r: c * x1 + s * y1,
        })
    }

    /// cos α.
    ///
    /// ```
    /// assert_eq!(glm_fit::NormalLine::from_unit_normal(1.0, 0.0, 2.0).cos(), 1.0);
    /// ```
    #[inline]
    pub fn cos(&self) -> f64 {
        self.c
    }

    /// sin α.
    ///
    /// ```
    /// assert_eq!(glm_fit::NormalLine::from_unit_normal(1.0, 0.0, 2.0).sin(), 0.0);
    /// ```
    #[inline]
    pub fn sin(&self) -> f64 {
        self.s
    }

    /// Signed distance of the line from the origin (≥ 0 for lines from
    /// [`NormalLine::of`]).
    ///
    /// ```
    /// assert_eq!(glm_fit::NormalLine::from_unit_normal(1.0, 0.0, 2.0).r(), 2.0);
    /// ```
    #[inline]
    pub fn r(&self) -> f64 {
        self.r
    }

    /// The line in normalised polar form.
    ///
    /// ```
    /// use glm_fit::{Line, NormalLine};
    /// let l = NormalLine::through(2.0, 1.0, 2.0, -1.0).unwrap().line(); // x = 2, r < 0 before
    /// assert!((l.r() - 2.0).abs() < 1e-12 && l.alpha().abs() < 1e-12);
    /// ```
    #[inline]
    pub fn line(&self) -> Line {
        Line::new(self.s.atan2(self.c), self.r)
    }

    /// Signed orthogonal distance of (x, y): positive on the side the normal points
    /// to.
    ///
    /// ```
    /// assert_eq!(glm_fit::NormalLine::from_unit_normal(0.0, 1.0, 1.0).signed(0.0, 0.0), -1.0);
    /// ```
    #[inline]
    pub fn signed(&self, x: f64, y: f64) -> f64 {
        x * self.c + y * self.s - self.r
    }

    /// Orthogonal distance of (x, y).
    ///
    /// ```
    /// assert_eq!(glm_fit::NormalLine::from_unit_normal(0.0, 1.0, 1.0).distance(0.0, 0.0), 1.0);
    /// ```
    #[inline]
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        self.signed(x, y).abs()
    }

    /// Whether a sensor at the origin sees this line at (mx, my), a point on it, at
    /// an incidence beyond 90° − λ (`sin2_lambda` = sin² λ): the beam to (mx, my)
    /// meets the normal at cos(incidence) = |r| / ‖m‖ (SPEC §2.2, Borges & Aldon).
    ///
    /// ```
    /// let l = glm_fit::NormalLine::from_unit_normal(1.0, 0.0, 1.0); // x = 1
    /// let s2 = 10f64.to_radians().sin().powi(2);
    /// assert!(!l.grazing(1.0, 0.0, s2)); // head-on
    /// assert!(l.grazing(1.0, 20.0, s2)); // ~87° incidence
    /// ```
    #[inline]
    pub fn grazing(&self, mx: f64, my: f64, sin2_lambda: f64) -> bool {
        self.r * self.r < (mx * mx + my * my) * sin2_lambda
    }
}

impl From<&Line> for NormalLine {
    fn from(line: &Line) -> NormalLine {
        NormalLine::of(line)
    }
}
