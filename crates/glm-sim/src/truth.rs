//! `truth.json`: the ground truth of a simulated run (SPEC §3; schema in
//! docs/formats.md). Units SI, angles radians.
//!
//! ```json
//! {"seed": 7, "laser": {"angle_min": …, "angle_max": …, "resolution": …, "sigma": …,
//!  "max_range": …, "p_a": …, "p_b": …, "p_c": …},
//!  "walls": [{"label": 0, "x0": …, "y0": …, "x1": …, "y1": …}],
//!  "scans": [{"pose": {"x", "y", "theta"}, "odometry": {"x", "y", "theta"},
//!             "cases": "CCABC…", "hit": [3, 3, -1, …]}]}
//! ```
use crate::{Case, Laser, Simulation, TruthError, World};
use glm_fit::Pose2;
use serde::{Deserialize, Serialize};

/// A pose record `{"x", "y", "theta"}` (metres, radians).
///
/// ```
/// let p = glm_sim::PoseRecord::from(glm_fit::Pose2::new(1.0, 2.0, 0.5));
/// assert_eq!(p.pose(), glm_fit::Pose2::new(1.0, 2.0, 0.5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseRecord {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// Heading, radians.
    pub theta: f64,
}

impl PoseRecord {
    /// The pose.
    pub fn pose(&self) -> Pose2 {
        Pose2::new(self.x, self.y, self.theta)
    }
}

impl From<Pose2> for PoseRecord {
    fn from(p: Pose2) -> Self {
        PoseRecord {
            x: p.x(),
            y: p.y(),
            theta: p.theta(),
        }
    }
}

/// A wall record of `truth.json` (metres).
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let truth = glm_sim::Truth::new(&b.world, &sim);
/// assert_eq!(truth.walls.len(), 29);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruthWall {
    /// The wall's label.
    pub label: u32,
    /// First endpoint x.
    pub x0: f64,
    /// First endpoint y.
    pub y0: f64,
    /// Second endpoint x.
    pub x1: f64,
    /// Second endpoint y.
    pub y1: f64,
}

/// The truth of one scan.
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let truth = glm_sim::Truth::new(&b.world, &sim);
/// assert_eq!(truth.scans[0].cases.len(), 361);
/// assert_eq!(truth.scans[0].case(0), sim.scans[0].cases.first().copied());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruthScan {
    /// True pose `world_from_robot`.
    pub pose: PoseRecord,
    /// Odometry pose.
    pub odometry: PoseRecord,
    /// One letter per beam: `A`, `B` or `C`.
    pub cases: String,
    /// Per beam, the label of the wall truly hit within max range, or −1.
    pub hit: Vec<i64>,
}

impl TruthScan {
    /// The case of beam k, or `None` if k is out of range or the letter is invalid.
    pub fn case(&self, k: usize) -> Option<Case> {
        self.cases
            .as_bytes()
            .get(k)
            .and_then(|&b| Case::from_letter(b as char))
    }

    /// The label hit by beam k, or `None`.
    pub fn hit_label(&self, k: usize) -> Option<u32> {
        self.hit.get(k).and_then(|&h| u32::try_from(h).ok())
    }
}

/// The whole `truth.json`.
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let text = glm_sim::Truth::new(&b.world, &sim).to_json();
/// let back = glm_sim::Truth::from_json(&text).unwrap();
/// assert_eq!(back.seed, 7);
/// assert_eq!(back.scans.len(), 350);
/// assert_eq!(back.world().unwrap().walls().len(), 29);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Truth {
    /// The seed of the run.
    pub seed: u64,
    /// The laser.
    pub laser: Laser,
    /// The walls.
    pub walls: Vec<TruthWall>,
    /// One record per scan, in order.
    pub scans: Vec<TruthScan>,
}

impl Truth {
    /// The truth of a simulation in a world.
    pub fn new(world: &World, sim: &Simulation) -> Truth {
        Truth {
            seed: sim.seed,
            laser: sim.laser,
            walls: world
                .walls()
                .iter()
                .map(|w| TruthWall {
                    label: w.label(),
                    x0: w.start().x,
                    y0: w.start().y,
                    x1: w.end().x,
                    y1: w.end().y,
                })
                .collect(),
            scans: sim
                .scans
                .iter()
                .map(|s| TruthScan {
                    pose: s.pose.into(),
                    odometry: s.odometry.into(),
                    cases: s.cases.iter().map(|c| c.letter()).collect(),
                    hit: s.hits.iter().map(|h| h.map_or(-1, i64::from)).collect(),
                })
                .collect(),
        }
    }

    /// The file text: compact JSON on one line plus a newline. Deterministic: the same
    /// truth gives the same bytes, and floats read back bit-exact.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// Parses `truth.json` and validates its laser.
    ///
    /// ```
    /// assert!(glm_sim::Truth::from_json("{}").unwrap_err().to_string().starts_with("bad truth JSON"));
    /// ```
    pub fn from_json(text: &str) -> Result<Truth, TruthError> {
        let t: Truth = serde_json::from_str(text).map_err(|e| TruthError::Json(e.to_string()))?;
        t.laser.validate()?;
        Ok(t)
    }

    /// The walls as a [`World`] (names are not part of `truth.json`).
    pub fn world(&self) -> Result<World, crate::WorldError> {
        World::new(
            self.walls
                .iter()
                .map(|w| {
                    crate::Wall::new(
                        w.label,
                        glm_fit::Point2::new(w.x0, w.y0),
                        glm_fit::Point2::new(w.x1, w.y1),
                    )
                })
                .collect(),
        )
    }
}
