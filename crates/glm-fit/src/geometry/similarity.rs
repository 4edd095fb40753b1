//! Similarity of two lines from their polar parameters (SPEC §1.4, thesis app. B,
//! after Einsele 2001).
use crate::{FitError, Line, wrap_angle};
use serde::{Deserialize, Serialize};

/// Parameter differences of two lines, taken in whichever of the two equivalent
/// representations of the second line (`(α, r)` or `(α + π, −r)`) is closer.
///
/// ```
/// use glm_fit::{Line, LineDifference};
/// let d = LineDifference::between(&Line::new(0.1, 2.0), &Line::new(0.0, 2.05));
/// assert!((d.d_alpha - 0.1).abs() < 1e-12 && (d.d_r + 0.05).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineDifference {
    /// `α₁ − α₂` wrapped to (−π, π], radians.
    pub d_alpha: f64,
    /// `r₁ − r₂`, metres.
    pub d_r: f64,
}

impl LineDifference {
    /// Differences `l1 − l2`, choosing the representation of `l2` with the smaller
    /// `(Δα, Δr)` under the default weights of [`LineSimilarity`].
    ///
    /// ```
    /// use glm_fit::{Line, LineDifference};
    /// // Equal lines in opposite representations differ by nothing.
    /// let d = LineDifference::between(&Line::new(0.1, 1e-13), &Line::new(0.1 + std::f64::consts::PI, 1e-13));
    /// assert!(d.d_alpha.abs() < 1e-12 && d.d_r.abs() < 1e-12);
    /// ```
    pub fn between(l1: &Line, l2: &Line) -> LineDifference {
        LineSimilarity::default().difference(l1, l2)
    }
}

/// Einsele's similarity `a(l₁, l₂) = 1 / (1 + (c_α Δα)² + (c_r Δr)²)`.
///
/// `c_alpha` and `c_r` are the inverses of the tolerated differences: with the
/// defaults, a 3° angle difference alone, or a 5 cm distance difference alone, gives
/// a = 0.5. Two lines are *similar* when `a ≥ min_similarity`.
///
/// ```
/// use glm_fit::{Line, LineSimilarity};
/// let sim = LineSimilarity::default();
/// let l = Line::new(0.3, 1.0);
/// assert_eq!(sim.similarity(&l, &l), 1.0);
/// assert!(sim.are_similar(&l, &Line::new(0.31, 1.01)));
/// assert!(!sim.are_similar(&l, &Line::new(0.3, 1.5)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineSimilarity {
    /// c_α in 1/rad. Default `1 / 3°` = 19.0986 rad⁻¹.
    pub c_alpha: f64,
    /// c_r in 1/m. Default `1 / 0.05 m` = 20 m⁻¹.
    pub c_r: f64,
    /// Threshold a_min for [`LineSimilarity::are_similar`]. Default 0.5.
    pub min_similarity: f64,
}

impl Default for LineSimilarity {
    fn default() -> Self {
        LineSimilarity {
            c_alpha: 1.0 / 3.0_f64.to_radians(),
            c_r: 1.0 / 0.05,
            min_similarity: 0.5,
        }
    }
}

impl LineSimilarity {
    /// Checks the parameters: c_α and c_r finite and ≥ 0, a_min in [0, 1]; the error
    /// names the field.
    ///
    /// ```
    /// use glm_fit::LineSimilarity;
    /// assert!(LineSimilarity::default().validate().is_ok());
    /// let bad = LineSimilarity { min_similarity: 1.5, ..Default::default() };
    /// assert!(bad.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), FitError> {
        let weight = |v: f64| v.is_finite() && v >= 0.0;
        let (name, ok) = if !weight(self.c_alpha) {
            ("c_alpha", false)
        } else if !weight(self.c_r) {
            ("c_r", false)
        } else {
            ("min_similarity", (0.0..=1.0).contains(&self.min_similarity))
        };
        if ok {
            Ok(())
        } else {
            Err(FitError::InvalidOption {
                name,
                reason: "c_alpha, c_r finite and ≥ 0; min_similarity in [0, 1]",
            })
        }
    }

    /// The weighted squared difference `(c_α Δα)² + (c_r Δr)²` for raw parameters.
    fn cost(&self, d_alpha: f64, d_r: f64) -> f64 {
        (self.c_alpha * d_alpha).powi(2) + (self.c_r * d_r).powi(2)
    }

    /// Parameter differences `l1 − l2` in the representation of `l2` that makes them
    /// smallest (so equal lines never look different across the α wrap or r ≈ 0).
    ///
    /// ```
    /// use glm_fit::{Line, LineSimilarity};
    /// let d = LineSimilarity::default().difference(&Line::new(0.2, 1.0), &Line::new(0.1, 1.5));
    /// assert!((d.d_alpha - 0.1).abs() < 1e-12 && (d.d_r + 0.5).abs() < 1e-12);
    /// ```
    pub fn difference(&self, l1: &Line, l2: &Line) -> LineDifference {
        let direct = LineDifference {
            d_alpha: wrap_angle(l1.alpha() - l2.alpha()),
            d_r: l1.r() - l2.r(),
        };
        let (fa, fr) = l2.flipped_parameters();
        let flipped = LineDifference {
            d_alpha: wrap_angle(l1.alpha() - fa),
            d_r: l1.r() - fr,
        };
        if self.cost(flipped.d_alpha, flipped.d_r) < self.cost(direct.d_alpha, direct.d_r) {
            flipped
        } else {
            direct
        }
    }

    /// The similarity in (0, 1]; 1 for identical lines. Symmetric.
    ///
    /// ```
    /// use glm_fit::{Line, LineSimilarity};
    /// let sim = LineSimilarity::default();
    /// let (a, b) = (Line::new(0.0, 1.0), Line::new(0.0, 1.05)); // 5 cm apart
    /// assert!((sim.similarity(&a, &b) - 0.5).abs() < 1e-12);
    /// assert_eq!(sim.similarity(&a, &b), sim.similarity(&b, &a));
    /// ```
    pub fn similarity(&self, l1: &Line, l2: &Line) -> f64 {
        let d = self.difference(l1, l2);
        1.0 / (1.0 + self.cost(d.d_alpha, d.d_r))
    }

    /// True when `similarity(l1, l2) ≥ min_similarity`.
    ///
    /// ```
    /// use glm_fit::{Line, LineSimilarity};
    /// let sim = LineSimilarity::default();
    /// assert!(sim.are_similar(&Line::new(0.0, 1.0), &Line::new(0.01, 1.01)));
    /// ```
    pub fn are_similar(&self, l1: &Line, l2: &Line) -> bool {
        self.similarity(l1, l2) >= self.min_similarity
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn equal_across_representations() {
        let s = LineSimilarity::default();
        // Two near-origin lines whose normalised forms sit on opposite sides.
        let a = Line::new(PI - 1e-9, 1e-13);
        let b = Line::new(1e-9, 1e-13);
        assert!(s.similarity(&a, &b) > 0.999_999);
        let c = Line::new(PI, 1.0);
        let d = Line::new(-PI + 1e-12, 1.0);
        assert!(s.similarity(&c, &d) > 0.999_999);
    }
}
