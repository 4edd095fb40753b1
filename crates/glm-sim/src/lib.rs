//! 2D robot and laser simulator with exact ray casting, the thesis error model
//! (cases A/B/C), trajectories and the benchmark world (SPEC §3, thesis app. C).
//!
//! # Quick start
//! ```
//! let b = glm_sim::benchmark();                       // world + trajectory + laser
//! let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
//! let scan = &sim.scans[0];
//! // Beam k: angle scan.angles[k] = angle_min + k·resolution (radians, relative to the
//! // heading), reading scan.ranges[k] (metres), case scan.cases[k], true wall scan.hits[k].
//! assert_eq!(scan.angles.len(), 361);
//! ```
//!
//! # Index
//! ## World and ray casting
//! - [`Wall`], [`World`]: labelled wall segments (JSON world files).
//! - [`CastRays`]: exact nearest-hit ray casting; [`BeamFan`], [`Hit`].
//! ## Robot, laser, trajectories
//! - [`Robot`], [`OdometryNoise`]: true pose plus noisy odometry.
//! - [`Laser`], [`Case`]: the laser model with reading cases A/B/C.
//! - [`Trajectory`], [`Plan`], [`Action`], [`Command`]: macros and waypoint paths.
//! - [`Rig`], [`MountedLaser`], [`SonarRing`]: several mounted lasers and a sonar ring
//!   ([`simulate_rig`] → [`RigShot`]; [`first_return`] inside a sonar cone).
//! ## Simulation
//! - [`simulate`], [`simulate_with_rng`], [`Simulator`] → [`Simulation`], [`SimScan`].
//! - [`benchmark`]: the embedded office world of the thesis test ([`Benchmark`]).
//! ## Files
//! Scans are produced in memory; `.dat` range images are read and written by glm-io
//! (`glm_io::write_dat_shot`, `glm_io::DatShotReader`).
//! - `truth.json`: [`Truth`], [`TruthScan`], [`TruthWall`], [`PoseRecord`].
//! ## Errors
//! [`WorldError`], [`LaserError`], [`TrajectoryError`], [`TruthError`], [`SimError`],
//! [`RigError`], [`SonarError`].
#![warn(missing_docs)]

mod benchmark;
mod error;
mod laser;
mod rig;
mod robot;
mod simulate;
mod sonar;
mod trajectory;
mod truth;
mod world;

pub use benchmark::{
    BENCHMARK_SEED, Benchmark, OFFICE_TRAJECTORY_JSON, OFFICE_WORLD_JSON, RECESSED_DOOR,
    SHORT_WALLS, UNSEEN_WALLS, benchmark,
};
pub use error::{LaserError, SimError, TrajectoryError, TruthError, WorldError};
pub use laser::{Case, Laser, MAX_BEAMS};
pub use rig::{MAX_RIG_LASERS, MountedLaser, Rig, RigError, RigShot, simulate_rig};
pub use robot::{OdometryNoise, Robot};
pub use simulate::{MAX_READINGS, SimScan, Simulation, Simulator, simulate, simulate_with_rng};
pub use sonar::{MAX_SONARS, SonarError, SonarReading, SonarRing, first_return};
pub use trajectory::{Action, Command, Plan, Trajectory};
pub use truth::{PoseRecord, Truth, TruthScan, TruthWall};
pub use world::{BeamFan, Hit, Wall, World};

use glm_fit::{Point2, Pose2};

/// Exact ray casting: the nearest wall hit by a beam (see [`World`] for the
/// conventions on endpoints and parallel beams).
///
/// ```
/// use glm_fit::{Point2, Pose2};
/// use glm_sim::{BeamFan, CastRays};
/// let world = glm_sim::benchmark().world;
/// // From the corridor, looking south-west at wall 1 (y = 4, x from 0 to 3).
/// let hit = world.cast_ray(Point2::new(2.0, 5.0), -std::f64::consts::FRAC_PI_2).unwrap();
/// assert_eq!(hit.label, 1);
/// assert!((hit.distance - 1.0).abs() < 1e-12);
/// let fan = BeamFan::new(-1.0, 0.01, 201).unwrap();
/// let hits = world.cast_fan(&Pose2::new(2.0, 5.0, 0.0), &fan);
/// assert_eq!(hits.len(), 201);
/// ```
pub trait CastRays {
    /// The nearest hit of the beam from `origin` (world frame, metres) at `angle`
    /// (world frame, radians), or `None`.
    fn cast_ray(&self, origin: Point2, angle: f64) -> Option<Hit>;

    /// Casts every beam of `fan` from `world_from_robot` (beam angles relative to the
    /// heading) into `out` (cleared, then one entry per beam). Does not allocate once
    /// `out` has the capacity.
    fn cast_fan_into(&self, world_from_robot: &Pose2, fan: &BeamFan, out: &mut Vec<Option<Hit>>);

    /// Like [`CastRays::cast_fan_into`], returning a new vector.
    fn cast_fan(&self, world_from_robot: &Pose2, fan: &BeamFan) -> Vec<Option<Hit>> {
        let mut out = Vec::with_capacity(fan.len());
        self.cast_fan_into(world_from_robot, fan, &mut out);
        out
    }
}
