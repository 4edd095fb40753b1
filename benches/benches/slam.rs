//! Benchmarks of glm-slam (issue 8): nearest-neighbour structures and every matcher
//! on consecutive 361-beam scans of the glm-sim benchmark trajectory (thesis laser:
//! σ = 2 cm, 10 % max-range, 25 % short readings), starting from the odometry guess.
//! Target: `glm` ≤ 2 ms per alignment and ≥ 5× faster than `pca-lorentz`; the
//! correlative search over ±2 m × ±90° ≤ 5 ms median.
//!
//! Run: `cargo bench -p glm-benches --bench slam` (`-- correlative` for the latter).
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use glm_extract::{LineMap, Scan, extractor};
use glm_fit::{Pose2, rng_from_seed};
use glm_slam::{
    BearingIndex, Correlative, CorrelativeOptions, KdIndex, Keyframe, KeyframeOptions,
    MATCHER_NAMES, NearestNeighbour, NnKind, matcher,
};
use std::hint::black_box;

struct Pair {
    reference: (Scan, LineMap),
    current: (Scan, LineMap),
    guess: Pose2,
}

/// Ten consecutive pairs from the middle of the benchmark trajectory.
fn pairs() -> Vec<Pair> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, glm_sim::BENCHMARK_SEED)
        .expect("benchmark simulates");
    let ex = extractor("wsac-ge")
        .or_else(|_| extractor("iepf"))
        .expect("an extractor");
    let mut rng = rng_from_seed(1);
    let mut prep = |i: usize| {
        let scan = glm_eval::scan_from_sim(&sim.scans[i], &sim.laser).expect("valid scan");
        let lines = ex.extract(&scan, &mut rng);
        (scan, lines)
    };
    (100..110)
        .map(|i| Pair {
            reference: prep(i),
            current: prep(i + 1),
            guess: sim.scans[i].odometry.inverse() * sim.scans[i + 1].odometry,
        })
        .collect()
}

fn nn(c: &mut Criterion) {
    let ps = pairs();
    let (scan, _) = &ps[0].reference;
    let kf = Keyframe::from_scan(scan);
    let (x, y) = (kf.x().to_vec(), kf.y().to_vec());
    // Queries: the current scan's points under the guess (as in a first iteration).
    let cur = Keyframe::from_scan(&ps[0].current.0);
    let q: Vec<(f64, f64)> = (0..cur.len())
        .map(|k| ps[0].guess.transform_xy(cur.x()[k], cur.y()[k]))
        .collect();
    let mut g = c.benchmark_group("slam/nn");
    g.bench_function("build/kdtree", |b| {
        b.iter(|| KdIndex::new(black_box(&x), &y))
    });
    g.bench_function("build/bearing", |b| {
        b.iter(|| BearingIndex::new(black_box(&x), &y))
    });
    let kd = KdIndex::new(&x, &y);
    let be = BearingIndex::new(&x, &y);
    g.bench_function("query-scan/kdtree", |b| {
        b.iter(|| {
            q.iter()
                .filter_map(|&(a, c)| kd.nearest_within(a, c, 0.5))
                .count()
        })
    });
    g.bench_function("query-scan/bearing", |b| {
        b.iter(|| {
            q.iter()
                .filter_map(|&(a, c)| be.nearest_within(a, c, 0.5))
                .count()
        })
    });
    g.finish();
}

fn keyframes(c: &mut Criterion) {
    let ps = pairs();
    let (scan, lines) = &ps[0].reference;
    let mut g = c.benchmark_group("slam/keyframe");
    for (name, kind) in [("kdtree", NnKind::KdTree), ("bearing", NnKind::Bearing)] {
        let o = KeyframeOptions {
            nn: kind,
            ..KeyframeOptions::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| Keyframe::with_options(black_box(scan), lines, &o).expect("valid options"))
        });
    }
    g.finish();
}

fn align(c: &mut Criterion) {
    let ps = pairs();
    let kfs: Vec<(Keyframe, Keyframe, Pose2)> = ps
        .iter()
        .map(|p| {
            (
                Keyframe::new(&p.reference.0, &p.reference.1),
                Keyframe::new(&p.current.0, &p.current.1),
                p.guess,
            )
        })
        .collect();
    let mut g = c.benchmark_group("slam/align");
    for name in MATCHER_NAMES {
        let m = matcher(name).expect("registered");
        // One iteration aligns all ten pairs: divide by 10 for the per-pair time.
        g.bench_function(format!("{name}/10-pairs"), |b| {
            b.iter_batched(
                || (),
                |_| {
                    kfs.iter()
                        .filter_map(|(r, cur, guess)| m.align(r, cur, *guess).ok())
                        .count()
                },
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

/// The correlative search alone, ±2 m × ±90° around the guess on each 361-beam pair
/// (target ≤ 5 ms median per alignment), and refined by `glm`.
fn correlative(c: &mut Criterion) {
    let ps = pairs();
    let kfs: Vec<(Keyframe, Keyframe, Pose2)> = ps
        .iter()
        .map(|p| {
            (
                Keyframe::new(&p.reference.0, &p.reference.1),
                Keyframe::new(&p.current.0, &p.current.1),
                p.guess,
            )
        })
        .collect();
    let search = Correlative::new(CorrelativeOptions {
        window_translation: 2.0,
        window_rotation: 90f64.to_radians(),
        ..CorrelativeOptions::default()
    })
    .expect("valid options");
    let mut g = c.benchmark_group("slam/correlative");
    for (i, (r, cur, guess)) in kfs.iter().enumerate().take(3) {
        g.bench_function(format!("search-2m-90deg/pair-{i}"), |b| {
            b.iter(|| search.search(black_box(r), cur, *guess).ok())
        });
    }
    let refined = matcher("correlative+glm").expect("registered");
    g.bench_function("correlative+glm/pair-0", |b| {
        b.iter(|| {
            refined
                .align(black_box(&kfs[0].0), &kfs[0].1, kfs[0].2)
                .ok()
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = nn, keyframes, align, correlative
}
criterion_main!(benches);
