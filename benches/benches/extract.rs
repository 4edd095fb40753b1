//! Benchmarks of the baseline extractors on benchmark-world scans (glm-sim, the
//! thesis laser: 361 beams, cases A/B/C). One iteration = one scan; the scans cycle
//! through 50 shots of the trajectory and the output map is reused (no allocation
//! once warmed). Targets (one core): LT, IEPF, SMSM ≤ 20 µs; RANSAC ≤ 1 ms;
//! HT ≤ 2 ms; EM ≤ 10 ms.
use criterion::{Criterion, criterion_group, criterion_main};

fn extractors(c: &mut Criterion) {
    glm_benches::bench_extractors(
        c,
        "extract",
        &[
            "lt",
            "iepf",
            "rlf",
            "smsm",
            "ransac",
            "ht",
            "em",
            "lt+clus",
            "ransac+clus",
        ],
    );
}

criterion_group!(benches, extractors);
criterion_main!(benches);
