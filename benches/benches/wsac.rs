//! Benchmarks of WSAC and WSAC-GE (SPEC §2.5–2.6) on benchmark-world scans (glm-sim,
//! the thesis laser: 361 beams, cases A/B/C, benchmark seed). One iteration = one
//! scan; the scans cycle through 50 shots of the trajectory and the output map is
//! reused (the extractors keep a thread-local scratch: no allocation once warmed).
//! Targets (one core): WSAC ≤ 200 µs, WSAC-GE ≤ 1 ms median per scan.
use criterion::{Criterion, criterion_group, criterion_main};
use glm_extract::{LineMap, extractor};
use std::hint::black_box;

fn wsac(c: &mut Criterion) {
    let scans = glm_benches::benchmark_scans(50);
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
