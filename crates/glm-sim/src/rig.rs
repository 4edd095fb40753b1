//! The robot's sensor rig: one or several lasers, each with its mounting pose, and an
//! optional sonar ring (thesis app. C.1, the robot class design; docs/simulator.md).
//!
//! Robot file (metres, radians):
//! `{"lasers": [{"mount": {"x", "y", "theta"}, "laser": {…laser file…}}, …],
//!   "sonar": {"count", "radius", "offset"?, "cone", "sigma", "max_range"}?}`.
//!
//! Random streams: laser 0 draws from the run's RNG exactly as [`crate::simulate`]
//! does (interleaved with the odometry noise), so a rig of one unmounted laser gives
//! the same scans bit for bit; laser i ≥ 1 and the sonar ring draw from their own
//! streams, `rng_from_seed(scan_seed(seed, "laser", i))` and
//! `rng_from_seed(scan_seed(seed, "sonar", 0))`, so adding a sensor never changes the
//! readings of the others.
use crate::{
    Command, Laser, LaserError, PoseRecord, Robot, SimError, SimScan, Simulator, SonarError,
    SonarReading, SonarRing, Trajectory, World,
};
use glm_fit::{GlmRng, Pose2, rng_from_seed, scan_seed};
use serde::{Deserialize, Serialize};

/// Upper bound on the lasers of one rig.
pub const MAX_RIG_LASERS: usize = 16;

/// Why a rig is invalid or could not be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigError {
    /// The rig has no laser, or more than [`MAX_RIG_LASERS`].
    #[error("a robot needs 1 to 16 lasers, this one has {count}")]
    LaserCount {
        /// How many lasers the rig has.
        count: usize,
    },
    /// A laser's mounting pose is not finite.
    #[error("laser {index}: mount not finite")]
    Mount {
        /// Index of the laser in the rig.
        index: usize,
    },
    /// A laser is invalid.
    #[error("laser {index}: {source}")]
    Laser {
        /// Index of the laser in the rig.
        index: usize,
        /// What is wrong with it.
        source: LaserError,
    },
    /// The sonar ring is invalid.
    #[error(transparent)]
    Sonar(#[from] SonarError),
    /// The world or trajectory is invalid.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The JSON text is malformed or does not have the robot shape.
    #[error("bad robot JSON: {0}")]
    Json(String),
}

/// A laser and where it sits on the robot (`robot_from_laser`).
///
/// ```
/// let m = glm_sim::MountedLaser::centred(glm_sim::Laser::default());
/// assert_eq!(m.robot_from_laser(), glm_fit::Pose2::identity());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountedLaser {
    /// Mounting pose `robot_from_laser` (metres, radians).
    pub mount: PoseRecord,
    /// The laser.
    pub laser: Laser,
}

impl MountedLaser {
    /// A laser at the robot centre, facing the heading.
    pub fn centred(laser: Laser) -> MountedLaser {
        MountedLaser {
            mount: PoseRecord {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            laser,
        }
    }

    /// The mounting pose `robot_from_laser`.
    pub fn robot_from_laser(&self) -> Pose2 {
        self.mount.pose()
    }
}

/// The sensors of a robot: lasers (at least one) and an optional sonar ring.
///
/// ```
/// let text = r#"{"lasers": [
///     {"mount": {"x": 0.2, "y": 0, "theta": 0}, "laser": {"angle_min": -1.5, "angle_max": 1.5,
///      "resolution": 0.01, "sigma": 0.02, "max_range": 10, "p_a": 0, "p_b": 0, "p_c": 1}}],
///   "sonar": {"count": 8, "radius": 0.25, "cone": 0.26, "sigma": 0.01, "max_range": 5}}"#;
/// let rig = glm_sim::Rig::from_json(text).unwrap();
/// assert_eq!(rig.lasers.len(), 1);
/// assert_eq!(rig.sonar.unwrap().count, 8);
/// assert_eq!(glm_sim::Rig::from_json(&rig.to_json()).unwrap(), rig);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rig {
    /// The lasers; laser 0 is the primary one (its scans are the run's `scans.dat`).
    pub lasers: Vec<MountedLaser>,
    /// The sonar ring, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar: Option<SonarRing>,
}

impl Rig {
    /// One laser at the robot centre and no sonar: the robot of [`crate::simulate`].
    pub fn single(laser: Laser) -> Rig {
        Rig {
            lasers: vec![MountedLaser::centred(laser)],
            sonar: None,
        }
    }

    /// Checks the laser count, every mount and laser, and the sonar ring.
    ///
    /// ```
    /// let mut rig = glm_sim::Rig::single(glm_sim::Laser::default());
    /// rig.lasers[0].laser.p_a = 0.5;
    /// assert!(rig.validate().unwrap_err().to_string().starts_with("laser 0"));
    /// ```
    pub fn validate(&self) -> Result<(), RigError> {
        let count = self.lasers.len();
        if count == 0 || count > MAX_RIG_LASERS {
            return Err(RigError::LaserCount { count });
        }
        for (index, m) in self.lasers.iter().enumerate() {
            if !m.robot_from_laser().is_finite() {
                return Err(RigError::Mount { index });
            }
            m.laser
                .validate()
                .map_err(|source| RigError::Laser { index, source })?;
        }
        if let Some(s) = &self.sonar {
            s.validate()?;
        }
        Ok(())
    }

    /// Parses a robot file (see the module docs) and validates it.
    pub fn from_json(text: &str) -> Result<Rig, RigError> {
        let rig: Rig = serde_json::from_str(text).map_err(|e| RigError::Json(e.to_string()))?;
        rig.validate()?;
        Ok(rig)
    }

    /// The rig as a pretty-printed robot file.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }
}

/// Everything the rig measured at one firing.
#[derive(Debug, Clone, PartialEq)]
pub struct RigShot {
    /// One scan per laser, in rig order. For a mounted laser, `pose` and `odometry`
    /// are the laser's own poses (`world_from_robot * robot_from_laser`), so beam
    /// points are `pose * point(k)` as for an unmounted one.
    pub lasers: Vec<SimScan>,
    /// One reading per sonar (empty without a ring).
    pub sonar: Vec<SonarReading>,
    /// The robot's true pose, `world_from_robot`.
    pub robot: Pose2,
}

/// Runs `trajectory` through `world` with every sensor of `rig`, seeded with `seed`
/// (streams in the module docs); `progress` is called after each firing with (done,
/// total).
///
/// ```
/// let b = glm_sim::benchmark();
/// let rig = glm_sim::Rig::single(b.laser);
/// let shots = glm_sim::simulate_rig(&b.world, &b.trajectory, &rig, 7, |_, _| {}).unwrap();
/// let plain = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// assert_eq!(shots.len(), 350);
/// assert_eq!(shots[10].lasers[0], plain.scans[10]);
/// ```
pub fn simulate_rig(
    world: &World,
    trajectory: &Trajectory,
    rig: &Rig,
    seed: u64,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<RigShot>, RigError> {
    rig.validate()?;
    let mut sims = Vec::with_capacity(rig.lasers.len());
    for (index, m) in rig.lasers.iter().enumerate() {
        let sim = Simulator::new(world, m.laser).map_err(|e| match e {
            SimError::Laser(source) => RigError::Laser { index, source },
            other => RigError::Sim(other),
        })?;
        sims.push(sim);
    }
    let mut rng = rng_from_seed(seed);
    let mut extra: Vec<GlmRng> = (1..rig.lasers.len())
        .map(|i| rng_from_seed(scan_seed(seed, "laser", i)))
        .collect();
    let mut sonar_rng = rng_from_seed(scan_seed(seed, "sonar", 0));
    let mut robot =
        Robot::new(trajectory.start(), trajectory.odometry()).map_err(SimError::from)?;
    let commands = trajectory.commands();
    let total = crate::trajectory::fire_count(&commands);
    let mut shots = Vec::with_capacity(total);
    for c in commands {
        match c {
            Command::Move(d) => robot.step(d, &mut rng),
            Command::Turn(a) => robot.turn(a, &mut rng),
            Command::Fire => {
                let mut lasers = Vec::with_capacity(sims.len());
                for (i, (sim, m)) in sims.iter_mut().zip(&rig.lasers).enumerate() {
                    let (pose, odom) = mounted(robot.pose(), robot.odometry(), m);
                    let r = if i == 0 { &mut rng } else { &mut extra[i - 1] };
                    lasers.push(sim.fire(pose, odom, r));
                }
                let mut sonar = Vec::new();
                if let Some(ring) = &rig.sonar {
                    ring.fire_into(world, &robot.pose(), &mut sonar_rng, &mut sonar);
                }
                shots.push(RigShot {
                    lasers,
                    sonar,
                    robot: robot.pose(),
                });
                progress(shots.len(), total);
            }
        }
    }
    Ok(shots)
}

/// The laser's true and odometry poses. An identity mount leaves the robot's poses
/// untouched (composing with the identity could change the last bit of θ).
fn mounted(pose: Pose2, odometry: Pose2, m: &MountedLaser) -> (Pose2, Pose2) {
    let mount = m.robot_from_laser();
    if mount == Pose2::identity() {
        (pose, odometry)
    } else {
        (pose * mount, odometry * mount)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CastRays;

    #[test]
    fn a_rear_laser_sees_behind_and_streams_are_independent() {
        let b = crate::benchmark();
        let front = MountedLaser::centred(b.laser);
        let rear = MountedLaser {
            mount: PoseRecord {
                x: -0.3,
                y: 0.0,
                theta: std::f64::consts::PI,
            },
            laser: Laser {
                p_a: 0.0,
                p_b: 0.0,
                p_c: 1.0,
                sigma: 0.0,
                ..b.laser
            },
        };
        let two = Rig {
            lasers: vec![front, rear],
            sonar: Some(SonarRing::default()),
        };
        let shots = simulate_rig(&b.world, &b.trajectory, &two, 7, |_, _| {}).unwrap();
        let one =
            simulate_rig(&b.world, &b.trajectory, &Rig::single(b.laser), 7, |_, _| {}).unwrap();
        assert_eq!(shots.len(), 350);
        for (s, o) in shots.iter().zip(&one) {
            // Laser 0 is unchanged by the extra sensors.
            assert_eq!(s.lasers[0], o.lasers[0]);
            assert_eq!(s.sonar.len(), 16);
            // The noise-free rear laser reads the exact ray cast from its mount.
            let pose = s.robot * rear.robot_from_laser();
            assert_eq!(s.lasers[1].pose, pose);
            for k in [0, 180, 360] {
                let a = pose.theta() + s.lasers[1].angles[k];
                let hit = b
                    .world
                    .cast_ray(glm_fit::Point2::new(pose.x(), pose.y()), a);
                let expect = hit.map_or(32.0, |h| h.distance.min(32.0));
                assert!((s.lasers[1].ranges[k] - expect).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn invalid_rigs() {
        let l = Laser::default();
        assert!(matches!(
            Rig {
                lasers: vec![],
                sonar: None
            }
            .validate(),
            Err(RigError::LaserCount { count: 0 })
        ));
        let mut m = MountedLaser::centred(l);
        m.mount.x = f64::INFINITY;
        let rig = Rig {
            lasers: vec![MountedLaser::centred(l), m],
            sonar: None,
        };
        assert_eq!(rig.validate(), Err(RigError::Mount { index: 1 }));
        assert!(Rig::from_json(r#"{"lasers": [], "sonars": 3}"#).is_err());
        let bad_sonar = Rig {
            lasers: vec![MountedLaser::centred(l)],
            sonar: Some(SonarRing {
                count: 0,
                ..Default::default()
            }),
        };
        assert!(
            bad_sonar
                .validate()
                .unwrap_err()
                .to_string()
                .contains("count")
        );
    }
}
