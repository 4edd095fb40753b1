//! Benchmarks of the glm-sim simulator (issue 3): ray casting a 361-beam fan against
//! 100 walls (target ≤ 50 µs), the same by exhaustive testing, one full benchmark
//! shot (casting + error model), the whole 350-scan benchmark, and `.dat` I/O.
//!
//! Run: `cargo bench -p glm-benches --bench sim`.
use criterion::{Criterion, criterion_group, criterion_main};
use glm_fit::{Point2, Pose2, rng_from_seed};
use glm_io::{DatFormat, DatShotReader, write_dat_shot};
use glm_sim::{BeamFan, CastRays, Laser, SimScan, Wall, World};
use rand::RngExt;
use std::hint::black_box;

/// A 20 m × 20 m box plus 96 random walls (0.3–3 m) inside: 100 walls.
fn world_100() -> World {
    let mut rng = rng_from_seed(100);
    let mut walls = vec![
        Wall::new(0, Point2::new(0.0, 0.0), Point2::new(20.0, 0.0)),
        Wall::new(1, Point2::new(20.0, 0.0), Point2::new(20.0, 20.0)),
        Wall::new(2, Point2::new(20.0, 20.0), Point2::new(0.0, 20.0)),
        Wall::new(3, Point2::new(0.0, 20.0), Point2::new(0.0, 0.0)),
    ];
    for label in 4..100 {
        let cx: f64 = rng.random_range(1.0..19.0);
        let cy: f64 = rng.random_range(1.0..19.0);
        let a: f64 = rng.random_range(0.0..std::f64::consts::PI);
        let l: f64 = rng.random_range(0.3..3.0);
        let (s, c) = a.sin_cos();
        walls.push(Wall::new(
            label,
            Point2::new(cx - 0.5 * l * c, cy - 0.5 * l * s),
            Point2::new(cx + 0.5 * l * c, cy + 0.5 * l * s),
        ));
    }
    World::new(walls).unwrap()
}

/// 64 poses spread over the box.
fn poses() -> Vec<Pose2> {
    let mut rng = rng_from_seed(64);
    (0..64)
        .map(|_| {
            Pose2::new(
                rng.random_range(2.0..18.0),
                rng.random_range(2.0..18.0),
                rng.random_range(-3.1..3.1),
            )
        })
        .collect()
}

fn cast(c: &mut Criterion) {
    let world = world_100();
    let laser = Laser::default();
    let fan = BeamFan::new(laser.angle_min, laser.resolution, laser.beam_count()).unwrap();
    let poses = poses();
    let mut out = Vec::with_capacity(fan.len());
    let mut i = 0;
    c.bench_function("sim/cast_fan_361x100", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            world.cast_fan_into(black_box(&poses[i]), &fan, &mut out);
            black_box(&out);
        })
    });
    c.bench_function("sim/cast_fan_exhaustive_361x100", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            world.cast_fan_exhaustive_into(black_box(&poses[i]), &fan, &mut out);
            black_box(&out);
        })
    });
}

/// The scans as `.dat` text (what `glm-sim` writes).
fn write_dat(out: &mut Vec<u8>, scans: &[SimScan]) {
    let format = DatFormat::default();
    for s in scans {
        write_dat_shot(out, &s.pose, &s.angles, &s.ranges, &format).unwrap();
    }
}

fn simulate(c: &mut Criterion) {
    let bench = glm_sim::benchmark();
    let mut sim = glm_sim::Simulator::new(&bench.world, bench.laser).unwrap();
    let mut rng = rng_from_seed(1);
    let pose = Pose2::new(8.0, 5.0, 0.1);
    c.bench_function("sim/fire_benchmark_shot", |b| {
        b.iter(|| black_box(sim.fire(black_box(pose), pose, &mut rng)))
    });
    let mut group = c.benchmark_group("sim");
    group.sample_size(20);
    group.bench_function("simulate_benchmark_350", |b| {
        b.iter(|| {
            black_box(glm_sim::simulate(&bench.world, &bench.trajectory, &bench.laser, 7).unwrap())
        })
    });
    let run = glm_sim::simulate(&bench.world, &bench.trajectory, &bench.laser, 7).unwrap();
    let mut text = Vec::new();
    write_dat(&mut text, &run.scans);
    group.bench_function("dat_write_350", |b| {
        b.iter(|| {
            let mut out = Vec::with_capacity(text.len());
            write_dat(&mut out, &run.scans);
            black_box(out)
        })
    });
    group.bench_function("dat_read_350", |b| {
        b.iter(|| {
            let n = DatShotReader::new(&text[..], 361)
                .unwrap()
                .map(|s| s.unwrap().ranges.len())
                .sum::<usize>();
            black_box(n)
        })
    });
    group.finish();
}

criterion_group!(benches, cast, simulate);
criterion_main!(benches);
