//! Benchmarks of the baseline extractors on benchmark-world scans (glm-sim, the
//! thesis laser: 361 beams, cases A/B/C). One iteration = one scan; the scans cycle
//! through 50 shots of the trajectory and the output map is reused (no allocation
//! once warmed). Targets (one core): LT, IEPF, SMSM ≤ 20 µs; RANSAC ≤ 1 ms;
//! HT ≤ 2 ms; EM ≤ 10 ms.
use criterion::{Criterion, criterion_group, criterion_main};
use glm_extract::{LineMap, extractor};
use std::hint::black_box;

fn extractors(c: &mut Criterion) {
    let scans = glm_benches::benchmark_scans(50);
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
