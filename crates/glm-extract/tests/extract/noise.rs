//! Simulator noise (benchmark laser, cases A/B/C): on 50 scans of the benchmark world
//! at least 70 % of each baseline's lines correspond to a wall by SPEC §4's rule.
use crate::common::*;
use glm_extract::extractor;
use glm_fit::{Segment, rng_from_seed};

#[test]
fn benchmark_lines_are_real() {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 20_240_611).unwrap();
    assert!(sim.scans.len() >= 50);
    let step = sim.scans.len() / 50;
    let shots: Vec<_> = sim.scans.iter().step_by(step).take(50).collect();
    let scans: Vec<_> = shots.iter().map(|s| from_sim(s, &b.laser)).collect();
    for (s, scan) in shots.iter().zip(&scans) {
        // The conversion keeps the beam angles.
        assert!((scan.angle(100) - s.angles[100]).abs() < 1e-9);
    }
    let truths: Vec<Vec<Segment>> = shots
        .iter()
        .map(|s| {
            let sensor_from_world = s.pose.inverse();
            b.world
                .walls()
                .iter()
                .filter_map(|w| w.segment())
                .map(|seg| seg.transformed(&sensor_from_world))
                .collect()
        })
        .collect();
    let mut report = Vec::new();
    for name in BASELINES {
        let ex = extractor(name).unwrap();
        let mut rng = rng_from_seed(99);
        let (mut total, mut real) = (0usize, 0usize);
        for (scan, truth) in scans.iter().zip(&truths) {
            let map = ex.extract(scan, &mut rng);
            total += map.len();
            real += map
                .lines()
                .iter()
                .filter(|l| correspondence(&l.segment, truth).is_some())
                .count();
        }
        report.push((name, real, total));
    }
    eprintln!("real/total lines: {report:?}");
    for (name, real, total) in report {
        // The split-and-merge family sets short returns (case B) aside as tiny
        // clusters before splitting and merges the pieces of a wall again, so it
        // finds over 4 walls per scan (230, 220 and 221 lines, ≥ 99 % real, when
        // written; LT 244); the others at least 1 per scan.
        let split_merge = matches!(*name, "iepf" | "rlf" | "smsm");
        let min_total = if split_merge { 200 } else { 50 };
        if split_merge {
            assert!(
                real as f64 >= 0.9 * total as f64,
                "{name}: {real} of {total} lines real"
            );
        }
        assert!(total >= min_total, "{name}: only {total} lines in 50 scans");
        assert!(
            real as f64 >= 0.7 * total as f64,
            "{name}: {real} of {total} lines real"
        );
    }
}
