//! Running a trajectory through a world with a laser (SPEC §3).
//!
//! [`simulate`] is the one-call entry point; [`Simulator`] fires single shots for
//! callers that drive the robot themselves.
use crate::{BeamFan, Case, CastRays, Command, Hit, Laser, Robot, SimError, Trajectory, World};
use glm_fit::{GlmRng, Point2, Pose2};

/// One simulated shot with its ground truth. All vectors have one entry per beam.
///
/// Beam k's angle is `angles[k] = angle_min + k·resolution`, radians relative to the
/// robot heading; its reading is `ranges[k]` metres (exactly `max_range` for no
/// return); the reading's point in the robot frame is
/// `(ranges[k] cos angles[k], ranges[k] sin angles[k])`.
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let scan = &sim.scans[0];
/// assert_eq!(scan.ranges.len(), 361);
/// assert_eq!(scan.cases.len(), 361);
/// assert_eq!(scan.hits.len(), 361);
/// assert_eq!(scan.angles[0], b.laser.angle_min);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SimScan {
    /// True pose `world_from_robot` when the shot was fired.
    pub pose: Pose2,
    /// Odometry pose (noisy dead reckoning) when the shot was fired.
    pub odometry: Pose2,
    /// Beam angles relative to the heading, radians.
    pub angles: Vec<f64>,
    /// Readings, metres.
    pub ranges: Vec<f64>,
    /// The case drawn for each reading.
    pub cases: Vec<Case>,
    /// Label of the wall the beam truly hits within `max_range`, or `None`.
    pub hits: Vec<Option<u32>>,
    /// The true (noise-free) distance to that wall, or `None`.
    pub true_ranges: Vec<Option<f64>>,
}

impl SimScan {
    /// The reading of beam k as a point in the robot frame (metres), including
    /// max-range readings.
    ///
    /// ```
    /// let b = glm_sim::benchmark();
    /// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    /// let p = sim.scans[0].point(180);
    /// assert!((p.x - sim.scans[0].ranges[180]).abs() < 1e-12);
    /// ```
    pub fn point(&self, k: usize) -> Point2 {
        let (s, c) = self.angles[k].sin_cos();
        Point2::new(self.ranges[k] * c, self.ranges[k] * s)
    }
}

/// The result of [`simulate`]: the seed, the laser and one [`SimScan`] per shot.
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 1).unwrap();
/// assert_eq!(sim.scans.len(), 350);
/// assert_eq!(sim.seed, 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The seed the simulation ran with.
    pub seed: u64,
    /// The laser used.
    pub laser: Laser,
    /// The shots, in trajectory order.
    pub scans: Vec<SimScan>,
}

/// Fires a laser in a world from given poses.
///
/// ```
/// use glm_fit::Pose2;
/// let b = glm_sim::benchmark();
/// let mut sim = glm_sim::Simulator::new(&b.world, b.laser).unwrap();
/// let mut rng = glm_fit::rng_from_seed(5);
/// let scan = sim.fire(Pose2::new(1.5, 1.5, 0.0), Pose2::new(1.5, 1.5, 0.0), &mut rng);
/// assert_eq!(scan.ranges.len(), 361);
/// ```
#[derive(Debug, Clone)]
pub struct Simulator<'w> {
    world: &'w World,
    laser: Laser,
    fan: BeamFan,
    hits: Vec<Option<Hit>>,
}

impl<'w> Simulator<'w> {
    /// A simulator for a world and a validated laser.
    pub fn new(world: &'w World, laser: Laser) -> Result<Simulator<'w>, SimError> {
        laser.validate()?;
        let fan = BeamFan::new(laser.angle_min, laser.resolution, laser.beam_count())?;
        Ok(Simulator {
            world,
            laser,
            fan,
            hits: Vec::new(),
        })
    }

    /// The laser.
    ///
    /// ```
    /// let b = glm_sim::benchmark();
    /// let sim = glm_sim::Simulator::new(&b.world, b.laser).unwrap();
    /// assert_eq!(sim.laser().beam_count(), 361);
    /// ```
    pub fn laser(&self) -> &Laser {
        &self.laser
    }

    /// Fires one shot from the true pose `world_from_robot`, recording `odometry`
    /// beside it. Beams are drawn in order k = 0, 1, … (see [`Laser::read`]).
    pub fn fire(&mut self, world_from_robot: Pose2, odometry: Pose2, rng: &mut GlmRng) -> SimScan {
        let n = self.fan.len();
        let mut scan = SimScan {
            pose: world_from_robot,
            odometry,
            angles: Vec::with_capacity(n),
            ranges: Vec::with_capacity(n),
            cases: Vec::with_capacity(n),
            hits: Vec::with_capacity(n),
            true_ranges: Vec::with_capacity(n),
        };
        self.fire_into(world_from_robot, odometry, rng, &mut scan);
        scan
    }

    /// Like [`Simulator::fire`], reusing the vectors of `scan` (no allocation once
    /// they have the capacity). Gives exactly the same shot as `fire`.
    ///
    /// ```
    /// use glm_fit::Pose2;
    /// let b = glm_sim::benchmark();
    /// let mut sim = glm_sim::Simulator::new(&b.world, b.laser).unwrap();
    /// let pose = Pose2::new(8.0, 5.0, 0.0);
    /// let a = sim.fire(pose, pose, &mut glm_fit::rng_from_seed(1));
    /// let mut c = a.clone();
    /// sim.fire_into(pose, pose, &mut glm_fit::rng_from_seed(1), &mut c);
    /// assert_eq!(a, c);
    /// ```
    pub fn fire_into(
        &mut self,
        world_from_robot: Pose2,
        odometry: Pose2,
        rng: &mut GlmRng,
        scan: &mut SimScan,
    ) {
        self.world
            .cast_fan_into(&world_from_robot, &self.fan, &mut self.hits);
        scan.pose = world_from_robot;
        scan.odometry = odometry;
        scan.angles.clear();
        scan.angles.extend_from_slice(self.fan.angles());
        scan.ranges.clear();
        scan.cases.clear();
        scan.hits.clear();
        scan.true_ranges.clear();
        for hit in &self.hits {
            let visible = hit.filter(|h| h.distance < self.laser.max_range);
            let (r, case) = self.laser.read(visible.map(|h| h.distance), rng);
            scan.ranges.push(r);
            scan.cases.push(case);
            scan.hits.push(visible.map(|h| h.label));
            scan.true_ranges.push(visible.map(|h| h.distance));
        }
    }
}

/// Runs `trajectory` through `world` with `laser`, seeded with `seed`
/// (`glm_fit::rng_from_seed`). Same inputs and seed → the same result, bit for bit.
///
/// ```
/// let b = glm_sim::benchmark();
/// let a = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let c = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// assert_eq!(a, c);
/// ```
pub fn simulate(
    world: &World,
    trajectory: &Trajectory,
    laser: &Laser,
    seed: u64,
) -> Result<Simulation, SimError> {
    let mut rng = glm_fit::rng_from_seed(seed);
    let scans = simulate_with_rng(world, trajectory, laser, &mut rng, |_, _| {})?;
    Ok(Simulation {
        seed,
        laser: *laser,
        scans,
    })
}

/// The most readings (scans × beams) one simulated run holds: 2·10⁷ (the benchmark
/// has 350 × 361 = 126 350); a run that would fire more is a
/// [`SimError::TooLarge`] error before any scan is simulated.
///
/// ```
/// assert_eq!(glm_sim::MAX_READINGS, 20_000_000);
/// ```
pub const MAX_READINGS: usize = 20_000_000;

/// Like [`simulate`] with an explicit RNG and a progress callback called after each
/// shot with (shots done, shots total).
///
/// ```
/// let b = glm_sim::benchmark();
/// let mut rng = glm_fit::rng_from_seed(7);
/// let mut last = 0;
/// let scans = glm_sim::simulate_with_rng(&b.world, &b.trajectory, &b.laser, &mut rng, |i, _| last = i).unwrap();
/// assert_eq!(last, scans.len());
/// ```
pub fn simulate_with_rng(
    world: &World,
    trajectory: &Trajectory,
    laser: &Laser,
    rng: &mut GlmRng,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<SimScan>, SimError> {
    let mut sim = Simulator::new(world, *laser)?;
    let mut robot = Robot::new(trajectory.start(), trajectory.odometry())?;
    let commands = trajectory.commands();
    let total = crate::trajectory::fire_count(&commands);
    let beams = laser.beam_count();
    if total as u128 * beams as u128 > MAX_READINGS as u128 {
        return Err(SimError::TooLarge {
            scans: total,
            beams,
            limit: MAX_READINGS,
        });
    }
    let mut scans = Vec::with_capacity(total);
    for c in commands {
        match c {
            Command::Move(d) => robot.step(d, rng),
            Command::Turn(a) => robot.turn(a, rng),
            Command::Fire => {
                scans.push(sim.fire(robot.pose(), robot.odometry(), rng));
                progress(scans.len(), total);
            }
        }
    }
    Ok(scans)
}
