//! The robot: a true pose and a noisy odometry pose (SPEC §3, thesis app. C.1).
//!
//! Every motion moves the true pose exactly and the odometry pose by a noisy
//! measurement of the same increment (odometry integrates noisy increments, so its
//! error grows along the trajectory):
//! - a step of length d (forward d > 0, backward d < 0) is measured as
//!   `d + N(0, σ_d²)` with a heading change of `N(0, σ_θ²)`;
//! - a turn by a (counter-clockwise positive) is measured as `a + N(0, σ_θ²)`.
use crate::TrajectoryError;
use glm_fit::{GlmRng, Pose2};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Odometry noise per motion. Defaults: σ_d = 0.005 m per step, σ_θ = 0.2° per
/// motion (0.00349 rad).
///
/// ```
/// let n = glm_sim::OdometryNoise::default();
/// assert_eq!(n.sigma_d, 0.005);
/// assert!((n.sigma_theta - 0.2f64.to_radians()).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OdometryNoise {
    /// Standard deviation of each measured step length, metres. Default 0.005.
    pub sigma_d: f64,
    /// Standard deviation of each measured heading change, radians. Default 0.2°.
    pub sigma_theta: f64,
}

impl Default for OdometryNoise {
    fn default() -> Self {
        OdometryNoise {
            sigma_d: 0.005,
            sigma_theta: 0.2f64.to_radians(),
        }
    }
}

impl OdometryNoise {
    /// Checks both deviations are finite and ≥ 0; the error names the field.
    ///
    /// ```
    /// let n = glm_sim::OdometryNoise { sigma_d: -1.0, ..Default::default() };
    /// assert!(n.validate().unwrap_err().to_string().contains("sigma_d"));
    /// ```
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        for (field, v) in [("sigma_d", self.sigma_d), ("sigma_theta", self.sigma_theta)] {
            if !ok(v) {
                return Err(TrajectoryError::Invalid {
                    field,
                    reason: "must be finite and >= 0",
                });
            }
        }
        Ok(())
    }

    /// No noise: odometry equals the true pose.
    ///
    /// ```
    /// assert_eq!(glm_sim::OdometryNoise::none().sigma_d, 0.0);
    /// ```
    pub fn none() -> OdometryNoise {
        OdometryNoise {
            sigma_d: 0.0,
            sigma_theta: 0.0,
        }
    }
}

/// A robot with its true pose `world_from_robot` and its odometry estimate.
///
/// ```
/// use glm_fit::Pose2;
/// use glm_sim::{OdometryNoise, Robot};
/// let mut rng = glm_fit::rng_from_seed(3);
/// let mut robot = Robot::new(Pose2::new(1.0, 2.0, 0.0), OdometryNoise::none()).unwrap();
/// robot.step(0.5, &mut rng);
/// robot.turn(std::f64::consts::FRAC_PI_2, &mut rng);
/// robot.step(1.0, &mut rng);
/// assert!((robot.pose().x() - 1.5).abs() < 1e-12 && (robot.pose().y() - 3.0).abs() < 1e-12);
/// assert_eq!(robot.pose(), robot.odometry());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robot {
    pose: Pose2,
    odometry: Pose2,
    noise: OdometryNoise,
}

impl Robot {
    /// A robot at `start` (true pose and odometry both start there). Fails when
    /// `start` is not finite or the noise is invalid ([`OdometryNoise::validate`]).
    pub fn new(start: Pose2, noise: OdometryNoise) -> Result<Robot, TrajectoryError> {
        if !start.is_finite() {
            return Err(TrajectoryError::Invalid {
                field: "start",
                reason: "not finite",
            });
        }
        noise.validate()?;
        Ok(Robot {
            pose: start,
            odometry: start,
            noise,
        })
    }

    /// The true pose, `world_from_robot`.
    pub fn pose(&self) -> Pose2 {
        self.pose
    }

    /// The odometry pose (the robot's own dead-reckoning estimate).
    pub fn odometry(&self) -> Pose2 {
        self.odometry
    }

    /// Moves by `d` metres along the heading (negative: backward). Draws two standard
    /// normals (distance noise, then heading noise).
    pub fn step(&mut self, d: f64, rng: &mut GlmRng) {
        let zd: f64 = StandardNormal.sample(rng);
        let zt: f64 = StandardNormal.sample(rng);
        self.pose = self.pose * Pose2::new(d, 0.0, 0.0);
        let dm = d + self.noise.sigma_d * zd;
        self.odometry = self.odometry * Pose2::new(dm, 0.0, self.noise.sigma_theta * zt);
    }

    /// Turns by `a` radians (counter-clockwise positive). Draws one standard normal.
    pub fn turn(&mut self, a: f64, rng: &mut GlmRng) {
        let zt: f64 = StandardNormal.sample(rng);
        self.pose = self.pose * Pose2::new(0.0, 0.0, a);
        self.odometry = self.odometry * Pose2::new(0.0, 0.0, a + self.noise.sigma_theta * zt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truth_is_exact_and_odometry_drifts() {
        let mut rng = glm_fit::rng_from_seed(2);
        let noise = OdometryNoise {
            sigma_d: 0.01,
            sigma_theta: 0.01,
        };
        let mut r = Robot::new(Pose2::new(0.0, 0.0, 0.0), noise).unwrap();
        assert!(Robot::new(Pose2::new(f64::NAN, 0.0, 0.0), noise).is_err());
        assert!(
            Robot::new(
                Pose2::identity(),
                OdometryNoise {
                    sigma_d: f64::NAN,
                    sigma_theta: 0.0
                }
            )
            .is_err()
        );
        for _ in 0..100 {
            r.step(0.1, &mut rng);
        }
        r.turn(std::f64::consts::PI, &mut rng);
        for _ in 0..50 {
            r.step(-0.1, &mut rng);
        }
        assert!((r.pose().x() - 15.0).abs() < 1e-9 && r.pose().y().abs() < 1e-9);
        let err = (r.odometry().translation() - r.pose().translation()).norm();
        assert!(err > 1e-3, "odometry should drift, err {err}");
        assert!(err < 2.0, "drift should stay moderate, err {err}");
    }
}
