//! Shared helpers for the GLM criterion benchmarks (data generation).
#![warn(missing_docs)]

use glm_extract::{Scan, ScanGeometry};

/// Up to `count` scans spread evenly over the embedded benchmark trajectory (glm-sim,
/// the thesis laser: 361 beams, cases A/B/C, benchmark seed), as extractor input.
///
/// ```
/// let scans = glm_benches::benchmark_scans(3);
/// assert_eq!(scans.len(), 3);
/// assert_eq!(scans[0].len(), 361);
/// ```
pub fn benchmark_scans(count: usize) -> Vec<Scan> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, glm_sim::BENCHMARK_SEED)
        .expect("the embedded benchmark simulates");
    let g = ScanGeometry {
        angle_min: b.laser.angle_min,
        angle_increment: b.laser.resolution,
        range_min: 0.0,
        range_max: b.laser.max_range,
    };
    let step = (sim.scans.len() / count.max(1)).max(1);
    sim.scans
        .iter()
        .step_by(step)
        .take(count)
        .map(|s| Scan::new(g, s.ranges.clone()).expect("valid geometry"))
        .collect()
}
