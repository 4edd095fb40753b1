//! Benchmarks of WSAC and WSAC-GE (SPEC §2.5–2.6) on benchmark-world scans (glm-sim,
//! the thesis laser: 361 beams, cases A/B/C, benchmark seed). One iteration = one
//! scan; the scans cycle through 50 shots of the trajectory and the output map is
//! reused (the extractors keep a thread-local scratch: no allocation once warmed).
//! Targets (one core): WSAC ≤ 200 µs, WSAC-GE ≤ 1 ms median per scan.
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

fn wsac(c: &mut Criterion) {
    let scans = scans();
    let mut group = c.benchmark_group("wsac");
    for name in [
        "wsac",
        "wsac-ge",
        "wsac-ge/window",
        "wsac-ge/no-penalty",
        "wsac-ge/no-similar",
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

criterion_group!(benches, wsac);
criterion_main!(benches);
