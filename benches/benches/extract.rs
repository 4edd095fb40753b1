//! Benchmarks of the baseline extractors on benchmark-world scans (glm-sim, the
//! thesis laser: 361 beams, cases A/B/C). One iteration = one scan; the scans cycle
//! through 50 shots of the trajectory and the output map is reused (no allocation
//! once warmed). Targets (one core): LT, IEPF, SMSM ≤ 20 µs; RANSAC ≤ 1 ms;
//! HT ≤ 2 ms; EM ≤ 10 ms.
use criterion::{Criterion, criterion_group, criterion_main};
use glm_extract::{LineMap, Scan, ScanGeometry, extractor};
use std::hint::black_box;

fn scans() -> Vec<Scan> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, glm_sim::BENCHMARK_SEED)
        .expect("the embedded benchmark simulates");
    let g = ScanGeometry {
        angle_min: b.laser.angle_min,
        angle_increment: b.laser.resolution,
        range_min: 0.0,
        range_max: b.laser.max_range,
    };
    let step = (sim.scans.len() / 50).max(1);
    sim.scans
        .iter()
        .step_by(step)
        .take(50)
        .map(|s| Scan::new(g, s.ranges.clone()).expect("valid geometry"))
        .collect()
}

fn extractors(c: &mut Criterion) {
    let scans = scans();
    let mut group = c.benchmark_group("extract");
    for name in [
        "lt",
        "iepf",
        "rlf",
        "smsm",
        "ransac",
        "ht",
        "em",
        "lt+clus",
        "ransac+clus",
    ] {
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

criterion_group!(benches, extractors);
criterion_main!(benches);
