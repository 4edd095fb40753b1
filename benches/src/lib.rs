//! Shared helpers for the GLM criterion benchmarks (data generation).
#![warn(missing_docs)]

use criterion::Criterion;
use glm_extract::{LineMap, Scan, extractor};
use std::hint::black_box;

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
    let step = (sim.scans.len() / count.max(1)).max(1);
    sim.scans
        .iter()
        .step_by(step)
        .take(count)
        .map(|s| glm_eval::scan_from_sim(s, &b.laser).expect("valid geometry"))
        .collect()
}

/// Benchmarks the registered extractors `names` in the criterion group `group`: one
/// iteration extracts one of 50 benchmark scans (cycling) into a reused map, so a
/// warmed extractor allocates nothing.
pub fn bench_extractors(c: &mut Criterion, group: &str, names: &[&str]) {
    let scans = benchmark_scans(50);
    let mut group = c.benchmark_group(group);
    for &name in names {
        let ex = extractor(name).expect("registered");
        let mut map = LineMap::new();
        let mut rng = glm_fit::rng_from_seed(1);
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                ex.extract_into(black_box(&scans[k]), &mut rng, &mut map);
                k = (k + 1) % scans.len();
                black_box(map.len())
            })
        });
    }
    group.finish();
}
