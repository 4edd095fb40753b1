//! Datasets from glm-sim simulations: scans, true poses and per-beam truth (SPEC §3–4).
use crate::{
    BeamTruth, Dataset, EvalError, LabelledWall, ScanCase, ScoreOptions, VisibilityOptions,
};
use glm_extract::{Scan, ScanGeometry};
use glm_sim::{Case, Laser, SimScan, Simulation, World};

/// A glm-sim shot as an extractor scan: the laser's `angle_min`, `resolution` and
/// `max_range` (max-range readings, case A, are "no return"), `range_min` 0, and the
/// shot's own beam angles.
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let scan = glm_eval::scan_from_sim(&sim.scans[0], &b.laser).unwrap();
/// assert_eq!(scan.len(), 361);
/// assert!((scan.angle(10) - sim.scans[0].angles[10]).abs() < 1e-15);
/// ```
pub fn scan_from_sim(shot: &SimScan, laser: &Laser) -> Result<Scan, EvalError> {
    let g = ScanGeometry {
        angle_min: laser.angle_min,
        angle_increment: laser.resolution,
        range_min: 0.0,
        range_max: laser.max_range,
    };
    Ok(Scan::from_polar(
        g,
        shot.angles.clone(),
        shot.ranges.clone(),
    )?)
}

/// The walls of a glm-sim world as labelled segments (world frame).
///
/// ```
/// let walls = glm_eval::walls_of(&glm_sim::benchmark().world).unwrap();
/// assert_eq!(walls.len(), 29);
/// ```
pub fn walls_of(world: &World) -> Result<Vec<LabelledWall>, EvalError> {
    world
        .walls()
        .iter()
        .map(|w| {
            let s = w.segment().ok_or(EvalError::BadWall { label: w.label() })?;
            LabelledWall::new(w.label(), s)
        })
        .collect()
}

/// A dataset from a simulation of `world`: one [`ScanCase`] per shot, the laser at the
/// robot's origin (sensor frame = robot frame, as in glm-sim), readings at the maximum
/// range invalid ("no return").
///
/// ```
/// let b = glm_sim::benchmark();
/// let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
/// let d = glm_eval::dataset_from_simulation("benchmark", &b.world, &sim, Default::default(), Default::default()).unwrap();
/// assert_eq!(d.cases().len(), 350);
/// assert!(d.cases().iter().any(|c| !c.visible().is_empty()));
/// ```
pub fn dataset_from_simulation(
    name: &str,
    world: &World,
    sim: &Simulation,
    score: ScoreOptions,
    visibility: VisibilityOptions,
) -> Result<Dataset, EvalError> {
    let mut cases = Vec::with_capacity(sim.scans.len());
    for (i, s) in sim.scans.iter().enumerate() {
        if s.cases.len() != s.ranges.len() || s.hits.len() != s.ranges.len() {
            return Err(EvalError::TruthLength {
                scan: i,
                truth: s.cases.len().min(s.hits.len()),
                readings: s.ranges.len(),
            });
        }
        let scan = scan_from_sim(s, &sim.laser).map_err(|_| EvalError::BadOption {
            field: "laser",
            reason: "the simulated laser does not make a valid scan geometry",
        })?;
        let beams = s
            .cases
            .iter()
            .zip(&s.hits)
            .map(|(c, h)| BeamTruth {
                case_c: *c == Case::C,
                hit: *h,
            })
            .collect();
        cases.push(ScanCase::new(scan, s.pose, beams)?);
    }
    Dataset::new(name, walls_of(world)?, cases, score, visibility)
}
