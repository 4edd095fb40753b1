//! Benchmarks of WSAC and WSAC-GE (SPEC §2.5–2.6) on benchmark-world scans (glm-sim,
//! the thesis laser: 361 beams, cases A/B/C, benchmark seed). One iteration = one
//! scan; the scans cycle through 50 shots of the trajectory and the output map is
//! reused (the extractors keep a thread-local scratch: no allocation once warmed).
//! Targets (one core): WSAC ≤ 200 µs, WSAC-GE ≤ 1 ms median per scan.
use criterion::{Criterion, criterion_group, criterion_main};

fn wsac(c: &mut Criterion) {
    glm_benches::bench_extractors(
        c,
        "wsac",
        &[
            "wsac",
            "wsac-ge",
            "wsac-ge/window",
            "wsac-ge/no-penalty",
            "wsac-ge/no-similar",
        ],
    );
}

criterion_group!(benches, wsac);
criterion_main!(benches);
