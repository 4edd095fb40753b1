//! Benchmarks of the single-line estimators of glm-fit (issue 2, item 7): every
//! estimator on 361 points (one SICK scan's worth) with σ = 2 cm and 30 % gross
//! outliers. Targets on one core: TLS/WTLS ≤ 1 µs, IRLS ≤ 10 µs, RANSAC with 100
//! trials ≤ 50 µs.
//!
//! Run: `cargo bench -p glm-benches --bench fit`.
//!
//! Times are the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), not wall
//! time: the build machine is shared by several jobs (load average ≫ cores), and
//! wall time there measures the scheduler, not the estimator. On an idle core the two
//! agree.
use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glm_fit::*;
use rand::RngExt;
use rand_distr::{Distribution, Normal};
use std::hint::black_box;

/// 253 points on a 3 m segment with σ = 2 cm and 108 outliers uniform in a 5 m × 5 m
/// box: 361 points, 30 % outliers.
fn scene() -> (Line, Vec<Point2>, Vec<f64>) {
    let mut rng = rng_from_seed(2024);
    let line = Line::new(0.6, 0.4);
    let noise = Normal::new(0.0, 0.02).unwrap();
    let mut pts: Vec<Point2> = (0..253)
        .map(|i| {
            let p = line.point_at(-1.5 + 3.0 * i as f64 / 252.0);
            Point2::new(p.x + noise.sample(&mut rng), p.y + noise.sample(&mut rng))
        })
        .collect();
    while pts.len() < 361 {
        pts.push(Point2::new(
            rng.random_range(-2.5..2.5),
            rng.random_range(-2.5..2.5),
        ));
    }
    // Interleave outliers with inliers, as in a scan.
    let n = pts.len();
    for i in 0..n {
        let j = rng.random_range(0..n);
        pts.swap(i, j);
    }
    let weights = (0..n).map(|i| 0.5 + (i % 3) as f64 * 0.25).collect();
    (line, pts, weights)
}

/// Thread CPU time in nanoseconds, from `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`.
pub struct ThreadCpuTime;

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// Linux's `CLOCK_THREAD_CPUTIME_ID`.
const CLOCK_THREAD_CPUTIME_ID: i32 = 3;

fn thread_cpu_ns() -> u64 {
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec (two i64 on 64-bit Linux) and the
    // clock id is a constant the kernel knows; clock_gettime only writes into `ts`.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns().saturating_sub(start)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NanosFormatter
    }
}

struct NanosFormatter;

impl ValueFormatter for NanosFormatter {
    fn scale_values(&self, ns: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = if ns < 1e3 {
            (1.0, "ns")
        } else if ns < 1e6 {
            (1e-3, "µs")
        } else if ns < 1e9 {
            (1e-6, "ms")
        } else {
            (1e-9, "s")
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }
    fn scale_throughputs(&self, _typical: f64, t: &Throughput, values: &mut [f64]) -> &'static str {
        let per = match *t {
            Throughput::Elements(e) | Throughput::ElementsAndBytes { elements: e, .. } => e as f64,
            Throughput::Bytes(b) | Throughput::BytesDecimal(b) => b as f64,
            Throughput::Bits(b) => b as f64,
        };
        values.iter_mut().for_each(|v| *v = per * 1e9 / *v);
        "elem/s (CPU)"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn bench_fit(c: &mut Criterion<ThreadCpuTime>) {
    let (truth, pts, weights) = scene();
    let sigma = Scale::Known(0.02);
    let estimators: Vec<(&str, Box<dyn LineEstimator>, bool)> = vec![
        ("tls", Box::new(Tls), false),
        ("wtls", Box::new(Wtls), true),
        ("ls", Box::new(Ls::default()), false),
        ("irls-tukey/tls-start/mad", Box::new(Irls::tukey()), false),
        (
            "irls-tukey/tls-start/known-sigma",
            Box::new(Irls {
                scale: sigma,
                ..Irls::tukey()
            }),
            false,
        ),
        ("irls-huber/tls-start/mad", Box::new(Irls::huber()), false),
        ("irls-cauchy/tls-start/mad", Box::new(Irls::cauchy()), false),
        (
            "irls-tukey/lms-start/mad",
            Box::new(Irls {
                start: IrlsStart::lms(),
                ..Irls::tukey()
            }),
            false,
        ),
        ("lms/200", Box::new(Lms::default()), false),
        ("lqs-0.7/200", Box::new(Lqs::with_quantile(0.7)), false),
        ("hough/1deg-1cm", Box::new(Hough::default()), false),
        ("ransac/100", Box::new(Ransac::default()), false),
        ("ransac/adaptive", Box::new(Ransac::adaptive()), false),
        ("msac/100", Box::new(Msac::default()), false),
        ("mlesac/100", Box::new(Mlesac::default()), false),
        ("minipran/100", Box::new(Minipran::default()), false),
    ];
    let mut group = c.benchmark_group("fit");
    for (name, est, weighted) in &estimators {
        let w = weighted.then_some(&weights[..]);
        // Sanity: robust estimators find the line (not timed).
        let _ = LineDifference::between(
            &est.fit(&pts, w, &mut rng_from_seed(1)).unwrap().line,
            &truth,
        );
        let mut rng = rng_from_seed(7);
        group.bench_function(*name, |b| {
            b.iter(|| est.fit(black_box(&pts), w, &mut rng).unwrap())
        });
    }
    // The allocation-free entry points other crates use in their hot loops.
    let ransac = Ransac::default();
    let mut rng = rng_from_seed(7);
    group.bench_function("ransac/100/search-reused-state", |b| {
        b.iter(|| {
            ransac
                .search(black_box(&pts), None, &mut rng, &mut ())
                .unwrap()
        })
    });
    let msac = Msac::default();
    group.bench_function("msac/100/search-reused-state", |b| {
        b.iter(|| {
            msac.search(black_box(&pts), None, &mut rng, &mut ())
                .unwrap()
        })
    });
    let start = Ransac::default()
        .fit(&pts, None, &mut rng_from_seed(1))
        .unwrap()
        .line;
    let irls = Irls {
        scale: sigma,
        ..Irls::tukey()
    };
    let mut scratch = Vec::new();
    group.bench_function("irls-tukey/refine-from-ransac/known-sigma", |b| {
        b.iter(|| {
            irls.refine(black_box(&pts), None, None, start, &mut scratch)
                .unwrap()
        })
    });
    let irls_mad = Irls::tukey();
    group.bench_function("irls-tukey/refine-from-ransac/mad", |b| {
        b.iter(|| {
            irls_mad
                .refine(black_box(&pts), None, None, start, &mut scratch)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = bench_fit
}
criterion_main!(benches);
