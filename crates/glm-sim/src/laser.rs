//! The laser model and its three reading cases A/B/C (SPEC §3, thesis app. C.2).
//!
//! Every reading draws its case independently: with probability `p_a` case **A**
//! (no return: the reading is `max_range`), with `p_b` case **B** (a small obstacle
//! cuts the beam: uniform in `[0, d)`, d the true distance), otherwise case **C**
//! (`d + N(0, σ_r²)`, clamped to `[0, max_range]`). A beam that hits no wall closer
//! than `max_range` reads `max_range` whatever its case.
use crate::LaserError;
use glm_fit::GlmRng;
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The case a reading was drawn from (thesis app. C.2).
///
/// ```
/// use glm_sim::Case;
/// assert_eq!(Case::B.letter(), 'B');
/// assert_eq!(Case::from_letter('C'), Some(Case::C));
/// assert_eq!(Case::from_letter('x'), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Case {
    /// No return: the reading is the maximum range.
    A,
    /// Real short reading: uniform in [0, true distance).
    B,
    /// Normal reading: true distance plus Gaussian noise.
    C,
}

impl Case {
    /// The case's letter, as in `truth.json`.
    pub fn letter(self) -> char {
        match self {
            Case::A => 'A',
            Case::B => 'B',
            Case::C => 'C',
        }
    }

    /// The case of a letter (`'A'`, `'B'`, `'C'`), or `None`.
    pub fn from_letter(c: char) -> Option<Case> {
        match c {
            'A' => Some(Case::A),
            'B' => Some(Case::B),
            'C' => Some(Case::C),
            _ => None,
        }
    }
}

/// A simulated 2D laser range finder. Angles in radians relative to the robot
/// heading (counter-clockwise positive), lengths in metres. The defaults are the
/// thesis benchmark laser (SPEC §3, thesis tables 5.1–5.2; SICK LMS209-S02).
///
/// Beam k points at `angle_min + k·resolution`, k = 0 … `beam_count() − 1`.
///
/// ```
/// let laser = glm_sim::Laser::default();
/// assert_eq!(laser.beam_count(), 361);
/// assert!((laser.beam_angle(180)).abs() < 1e-12);
/// assert!(laser.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Laser {
    /// Angle of the first beam, radians relative to the heading. Default −π/2 (−90°).
    pub angle_min: f64,
    /// Angle of the last beam, radians. Default +π/2 (+90°).
    pub angle_max: f64,
    /// Angular step between beams, radians. Default 0.5° (π/360).
    pub resolution: f64,
    /// Standard deviation σ_r of case-C noise, metres. Default 0.02.
    pub sigma: f64,
    /// Maximum range, metres; case A and beams that hit nothing read this. Default 32.
    pub max_range: f64,
    /// Probability of case A (no return). Default 0.10.
    pub p_a: f64,
    /// Probability of case B (short reading). Default 0.25.
    pub p_b: f64,
    /// Probability of case C (normal reading). Default 0.65.
    pub p_c: f64,
}

impl Default for Laser {
    fn default() -> Self {
        Laser {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_max: std::f64::consts::FRAC_PI_2,
            resolution: 0.5f64.to_radians(),
            sigma: 0.02,
            max_range: 32.0,
            p_a: 0.10,
            p_b: 0.25,
            p_c: 0.65,
        }
    }
}

/// Upper bound on the number of beams of one shot (guards against absurd files).
pub const MAX_BEAMS: usize = 1 << 20;

impl Laser {
    /// Checks every field: finite; `resolution > 0`; `angle_max ≥ angle_min`, span at
    /// most 2π; `sigma ≥ 0`; `max_range > 0`; probabilities in [0, 1] summing to 1
    /// (±1e-6); at most [`MAX_BEAMS`] beams.
    ///
    /// ```
    /// let mut laser = glm_sim::Laser::default();
    /// laser.p_b = 0.5;
    /// assert!(laser.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), LaserError> {
        let bad = |field, reason| Err(LaserError::Invalid { field, reason });
        let fields = [
            ("angle_min", self.angle_min),
            ("angle_max", self.angle_max),
            ("resolution", self.resolution),
            ("sigma", self.sigma),
            ("max_range", self.max_range),
            ("p_a", self.p_a),
            ("p_b", self.p_b),
            ("p_c", self.p_c),
        ];
        for (name, v) in fields {
            if !v.is_finite() {
                return bad(name, "not finite");
            }
        }
        if self.resolution <= 0.0 {
            return bad("resolution", "must be > 0");
        }
        if self.angle_max < self.angle_min {
            return bad("angle_max", "must be >= angle_min");
        }
        if self.angle_max - self.angle_min > std::f64::consts::TAU + 1e-9 {
            return bad("angle_max", "the field of view exceeds 2π");
        }
        if (self.angle_max - self.angle_min) / self.resolution >= MAX_BEAMS as f64 {
            return bad("resolution", "too many beams");
        }
        if self.sigma < 0.0 {
            return bad("sigma", "must be >= 0");
        }
        if self.max_range <= 0.0 {
            return bad("max_range", "must be > 0");
        }
        for (name, p) in [("p_a", self.p_a), ("p_b", self.p_b), ("p_c", self.p_c)] {
            if !(0.0..=1.0).contains(&p) {
                return bad(name, "must be in [0, 1]");
            }
        }
        if (self.p_a + self.p_b + self.p_c - 1.0).abs() > 1e-6 {
            return bad("p_c", "p_a + p_b + p_c must be 1");
        }
        Ok(())
    }

    /// Parses a laser file (the `laser` object of `truth.json`) and validates it.
    ///
    /// ```
    /// let text = glm_sim::Laser::default().to_json();
    /// assert_eq!(glm_sim::Laser::from_json(&text).unwrap(), glm_sim::Laser::default());
    /// ```
    pub fn from_json(text: &str) -> Result<Laser, LaserError> {
        let laser: Laser =
            serde_json::from_str(text).map_err(|e| LaserError::Json(e.to_string()))?;
        laser.validate()?;
        Ok(laser)
    }

    /// The laser as pretty-printed JSON.
    ///
    /// ```
    /// assert!(glm_sim::Laser::default().to_json().contains("\"max_range\": 32.0"));
    /// ```
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// Number of beams per shot: `floor((angle_max − angle_min)/resolution + 1e-9) + 1`
    /// (the last beam is at or just below `angle_max`). 0 for an invalid laser.
    ///
    /// ```
    /// let mut laser = glm_sim::Laser::default();
    /// laser.resolution = 1f64.to_radians();
    /// assert_eq!(laser.beam_count(), 181);
    /// ```
    pub fn beam_count(&self) -> usize {
        if self.validate().is_err() {
            return 0;
        }
        ((self.angle_max - self.angle_min) / self.resolution + 1e-9).floor() as usize + 1
    }

    /// Angle of beam k relative to the heading: `angle_min + k·resolution`, radians.
    ///
    /// ```
    /// let laser = glm_sim::Laser::default();
    /// assert!((laser.beam_angle(1) - laser.angle_min - laser.resolution).abs() < 1e-15);
    /// ```
    pub fn beam_angle(&self, k: usize) -> f64 {
        self.angle_min + k as f64 * self.resolution
    }

    /// Draws one reading for a beam whose true distance is `truth` (`None` when it
    /// hits no wall closer than `max_range`). Returns the range and the case drawn.
    ///
    /// Random draws, in order: one uniform for the case; then one uniform (case B)
    /// or one standard normal (case C) when the beam hits a wall.
    ///
    /// ```
    /// use glm_sim::{Case, Laser};
    /// let laser = Laser { p_a: 0.0, p_b: 0.0, p_c: 1.0, sigma: 0.0, ..Laser::default() };
    /// let mut rng = glm_fit::rng_from_seed(1);
    /// assert_eq!(laser.read(Some(2.5), &mut rng), (2.5, Case::C));
    /// assert_eq!(laser.read(None, &mut rng), (32.0, Case::C));
    /// ```
    pub fn read(&self, truth: Option<f64>, rng: &mut GlmRng) -> (f64, Case) {
        let u: f64 = rng.random();
        let case = if u < self.p_a {
            Case::A
        } else if u < self.p_a + self.p_b {
            Case::B
        } else {
            Case::C
        };
        let d = match truth {
            Some(d) if d.is_finite() && d < self.max_range => d.max(0.0),
            _ => return (self.max_range, case),
        };
        let range = match case {
            Case::A => self.max_range,
            Case::B => {
                let v: f64 = rng.random();
                d * v
            }
            Case::C => {
                let z: f64 = StandardNormal.sample(rng);
                (d + self.sigma * z).clamp(0.0, self.max_range)
            }
        };
        (range, case)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_thesis_laser() {
        let l = Laser::default();
        assert_eq!(l.beam_count(), 361);
        assert!((l.beam_angle(360) - l.angle_max).abs() < 1e-12);
        assert_eq!((l.p_a, l.p_b, l.p_c), (0.10, 0.25, 0.65));
        assert_eq!((l.sigma, l.max_range), (0.02, 32.0));
    }

    #[test]
    fn validation_rejects_bad_fields() {
        let ok = Laser::default();
        let cases = [
            Laser {
                resolution: 0.0,
                ..ok
            },
            Laser {
                resolution: -0.1,
                ..ok
            },
            Laser {
                angle_max: -2.0,
                ..ok
            },
            Laser {
                angle_min: -10.0,
                ..ok
            },
            Laser { sigma: -1.0, ..ok },
            Laser {
                sigma: f64::NAN,
                ..ok
            },
            Laser {
                max_range: 0.0,
                ..ok
            },
            Laser {
                p_a: -0.1,
                p_c: 0.85,
                ..ok
            },
            Laser { p_a: 0.5, ..ok },
            Laser {
                resolution: 1e-9,
                ..ok
            },
        ];
        for l in cases {
            assert!(l.validate().is_err(), "{l:?}");
            assert_eq!(l.beam_count(), 0);
        }
        assert!(matches!(
            Laser::from_json("{\"sigma\": 1}"),
            Err(LaserError::Json(_))
        ));
    }

    #[test]
    fn each_case_reads_as_specified() {
        let mut rng = glm_fit::rng_from_seed(11);
        let a = Laser {
            p_a: 1.0,
            p_b: 0.0,
            p_c: 0.0,
            ..Laser::default()
        };
        for _ in 0..100 {
            assert_eq!(a.read(Some(3.0), &mut rng), (32.0, Case::A));
        }
        let b = Laser {
            p_a: 0.0,
            p_b: 1.0,
            p_c: 0.0,
            ..Laser::default()
        };
        let mut mean = 0.0;
        for _ in 0..4000 {
            let (r, c) = b.read(Some(3.0), &mut rng);
            assert_eq!(c, Case::B);
            assert!((0.0..3.0).contains(&r));
            mean += r / 4000.0;
        }
        assert!((mean - 1.5).abs() < 0.05, "uniform mean {mean}");
        let c = Laser {
            p_a: 0.0,
            p_b: 0.0,
            p_c: 1.0,
            sigma: 0.5,
            ..Laser::default()
        };
        for _ in 0..1000 {
            let (r, _) = c.read(Some(0.2), &mut rng);
            assert!((0.0..=32.0).contains(&r));
            let (r, _) = c.read(Some(31.9), &mut rng);
            assert!((0.0..=32.0).contains(&r));
        }
        // No wall within range: max range whatever the case.
        for _ in 0..100 {
            assert_eq!(b.read(None, &mut rng).0, 32.0);
            assert_eq!(c.read(Some(40.0), &mut rng).0, 32.0);
        }
        // B at distance 0 reads 0 (no empty-range panic).
        assert_eq!(b.read(Some(0.0), &mut rng).0, 0.0);
    }
}
