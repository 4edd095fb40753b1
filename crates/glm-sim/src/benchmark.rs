//! The benchmark world of the thesis's synthetic test (SPEC §3, thesis §5.1.1,
//! figs. 5.1, 5.2, 5.6), embedded in the crate.
//!
//! An 18 m × 10 m office floor: a 2 m corridor (y ∈ [4, 6]) with rooms S1, S2 to
//! the south and N1, N2, N3 to the north; 29 walls labelled 0–28. As in the thesis:
//! - four 20 cm segments: 2 and 13 (mullions between double doorways, in line with
//!   the corridor walls), 6 and 17 (pillar faces inside rooms N1 and N3);
//! - the door of room N2 (22) is closed and recessed 4 cm from the corridor wall
//!   (21, 24): two very close parallel lines (thesis fig. 5.6);
//! - room N2 is closed, so its furniture (14, 18, 23) is never seen.
//!
//! The trajectory (a waypoint path, 0.1 m steps) fires exactly 350 scans while
//! visiting S1, the corridor, N1 and N3; S2 is seen through its doorway. The laser
//! is the thesis's (tables 5.1–5.2): [`Laser::default`]. The files are
//! `crates/glm-sim/data/office-world.json` and `crates/glm-sim/data/office-trajectory.json`
//! (the only copies; tools and docs use them by path).
use crate::{Laser, Trajectory, World};

/// The benchmark world file (JSON, see [`World::from_json`]).
pub const OFFICE_WORLD_JSON: &str = include_str!("../data/office-world.json");

/// The benchmark trajectory file (JSON, see [`Trajectory::from_json`]).
pub const OFFICE_TRAJECTORY_JSON: &str = include_str!("../data/office-trajectory.json");

/// The seed used for the benchmark figures and by `glm-sim benchmark` by default.
pub const BENCHMARK_SEED: u64 = 7;

/// Labels of the four 20 cm walls.
pub const SHORT_WALLS: [u32; 4] = [2, 6, 13, 17];

/// Labels of the walls the benchmark trajectory never sees.
pub const UNSEEN_WALLS: [u32; 3] = [14, 18, 23];

/// Label of the recessed door, and of the two corridor-wall pieces beside it.
pub const RECESSED_DOOR: u32 = 22;

/// The benchmark: world, trajectory and laser.
///
/// ```
/// let b = glm_sim::benchmark();
/// assert_eq!(b.world.walls().len(), 29);
/// assert_eq!(b.trajectory.scan_count(), 350);
/// assert_eq!(b.laser, glm_sim::Laser::default());
/// ```
#[derive(Debug, Clone)]
pub struct Benchmark {
    /// The office world.
    pub world: World,
    /// The 350-scan trajectory.
    pub trajectory: Trajectory,
    /// The thesis laser.
    pub laser: Laser,
}

/// The embedded benchmark (see the module docs). The embedded files are checked by
/// the crate's tests, so parsing them cannot fail in a released build.
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, glm_sim::BENCHMARK_SEED).unwrap();
/// assert_eq!(sim.scans.len(), 350);
/// ```
pub fn benchmark() -> Benchmark {
    Benchmark {
        world: World::from_json(OFFICE_WORLD_JSON).expect("embedded benchmark world is valid"),
        trajectory: Trajectory::from_json(OFFICE_TRAJECTORY_JSON)
            .expect("embedded benchmark trajectory is valid"),
        laser: Laser::default(),
    }
}
