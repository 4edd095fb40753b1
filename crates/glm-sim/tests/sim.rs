//! Integration tests of glm-sim: the benchmark world, the error model, `truth.json`
//! and determinism (the CLI and `.dat` files are tested in tools/glm-sim).
use glm_sim::{Case, CastRays, Truth, benchmark, simulate};
use std::collections::{BTreeMap, BTreeSet};

#[test]
fn the_embedded_files_are_the_benchmark() {
    let b = benchmark();
    let world = glm_sim::World::from_json(glm_sim::OFFICE_WORLD_JSON).unwrap();
    let traj = glm_sim::Trajectory::from_json(glm_sim::OFFICE_TRAJECTORY_JSON).unwrap();
    assert_eq!(world.walls(), b.world.walls());
    assert_eq!(traj, b.trajectory);
}

#[test]
fn benchmark_world_has_the_thesis_features() {
    let b = benchmark();
    let labels: Vec<u32> = b.world.walls().iter().map(|w| w.label()).collect();
    assert_eq!(labels, (0..29).collect::<Vec<_>>());
    assert_eq!(b.trajectory.scan_count(), 350);
    assert_eq!(b.laser.beam_count(), 361);
    for l in glm_sim::SHORT_WALLS {
        let len = b.world.wall_by_label(l).unwrap().length();
        assert!((len - 0.2).abs() < 1e-9, "wall {l} is {len} m");
    }
    // The recessed door: parallel to two corridor-wall pieces, 4 cm behind them,
    // overlapping each of them along the wall.
    let door = b.world.wall_by_label(glm_sim::RECESSED_DOOR).unwrap();
    let door_seg = door.segment().unwrap();
    let mut close_parallel = 0;
    for w in b.world.walls() {
        if w.label() == door.label() {
            continue;
        }
        let s = w.segment().unwrap();
        let da = door_seg.line().alpha() - s.line().alpha();
        let parallel = glm_fit::wrap_angle(2.0 * da).abs() < 1e-9;
        let gap = door_seg.line().distance(&s.midpoint());
        if parallel && (gap - 0.04).abs() < 1e-9 && s.overlap_on(&door_seg) > 0.1 {
            close_parallel += 1;
        }
    }
    assert_eq!(close_parallel, 2);
}

/// Per wall: total hits, and the largest number of case-C hits in one scan.
fn hit_stats(sim: &glm_sim::Simulation) -> (BTreeMap<u32, usize>, BTreeMap<u32, usize>) {
    let mut total = BTreeMap::new();
    let mut best_c = BTreeMap::new();
    for s in &sim.scans {
        let mut c: BTreeMap<u32, usize> = BTreeMap::new();
        for (h, case) in s.hits.iter().zip(&s.cases) {
            if let Some(l) = h {
                *total.entry(*l).or_insert(0) += 1;
                if *case == Case::C {
                    *c.entry(*l).or_insert(0) += 1;
                }
            }
        }
        for (l, n) in c {
            let e = best_c.entry(l).or_insert(0);
            *e = (*e).max(n);
        }
    }
    (total, best_c)
}

#[test]
fn unseen_walls_are_never_hit_and_all_others_are() {
    let b = benchmark();
    let sim = simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    let (total, best_c) = hit_stats(&sim);
    let seen: BTreeSet<u32> = total.keys().copied().collect();
    let unseen: BTreeSet<u32> = (0..29).filter(|l| !seen.contains(l)).collect();
    assert_eq!(unseen, glm_sim::UNSEEN_WALLS.into_iter().collect());
    // The 20 cm walls are measurable: some scan has at least 10 case-C hits on each.
    for l in glm_sim::SHORT_WALLS {
        assert!(
            best_c[&l] >= 10,
            "wall {l}: at most {} case-C hits per scan",
            best_c[&l]
        );
    }
    // The door is seen well.
    assert!(best_c[&glm_sim::RECESSED_DOOR] >= 30);
}

#[test]
fn case_frequencies_and_noise_match_the_laser() {
    let b = benchmark();
    let sim = simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    let mut counts = [0usize; 3];
    let mut n = 0usize;
    let (mut sum, mut sum2, mut nc) = (0.0, 0.0, 0usize);
    for s in &sim.scans {
        for k in 0..s.ranges.len() {
            n += 1;
            counts[s.cases[k] as usize] += 1;
            let r = s.ranges[k];
            match (s.cases[k], s.true_ranges[k]) {
                (_, None) => assert_eq!(r, b.laser.max_range),
                (Case::A, Some(_)) => assert_eq!(r, b.laser.max_range),
                (Case::B, Some(d)) => assert!((0.0..d).contains(&r), "B {r} {d}"),
                (Case::C, Some(d)) => {
                    let e = r - d;
                    sum += e;
                    sum2 += e * e;
                    nc += 1;
                }
            }
        }
    }
    for (i, p) in [b.laser.p_a, b.laser.p_b, b.laser.p_c].iter().enumerate() {
        let f = counts[i] as f64 / n as f64;
        assert!((f - p).abs() <= 0.015, "case {i}: {f} vs {p}");
    }
    let mean = sum / nc as f64;
    let sd = (sum2 / nc as f64 - mean * mean).sqrt();
    assert!(mean.abs() < 0.001, "mean residual {mean}");
    assert!((sd / b.laser.sigma - 1.0).abs() <= 0.05, "residual sd {sd}");
}

#[test]
fn hits_agree_with_single_ray_casting() {
    let b = benchmark();
    let sim = simulate(&b.world, &b.trajectory, &b.laser, 3).unwrap();
    for s in sim.scans.iter().step_by(17) {
        for k in (0..s.angles.len()).step_by(7) {
            let origin = glm_fit::Point2::new(s.pose.x(), s.pose.y());
            let hit = b.world.cast_ray(origin, s.pose.theta() + s.angles[k]);
            assert_eq!(hit.map(|h| h.label), s.hits[k]);
            if let (Some(h), Some(d)) = (hit, s.true_ranges[k]) {
                assert!((h.distance - d).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn simulation_is_deterministic() {
    let b = benchmark();
    let a = simulate(&b.world, &b.trajectory, &b.laser, 11).unwrap();
    let c = simulate(&b.world, &b.trajectory, &b.laser, 11).unwrap();
    let d = simulate(&b.world, &b.trajectory, &b.laser, 12).unwrap();
    assert_eq!(a, c);
    assert_ne!(a.scans[0].ranges, d.scans[0].ranges);
    // The true path does not depend on the seed; odometry does.
    assert_eq!(a.scans[100].pose, d.scans[100].pose);
    assert_ne!(a.scans[100].odometry, d.scans[100].odometry);
}

#[test]
fn truth_json_round_trip_and_schema() {
    let b = benchmark();
    let sim = simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    let truth = Truth::new(&b.world, &sim);
    let text = truth.to_json();
    assert_eq!(Truth::from_json(&text).unwrap(), truth);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys.len(), 4);
    for k in ["seed", "laser", "walls", "scans"] {
        assert!(keys.contains(&k));
    }
    let scan = &v["scans"][0];
    assert_eq!(scan.as_object().unwrap().len(), 4);
    assert!(
        scan["cases"]
            .as_str()
            .unwrap()
            .chars()
            .all(|c| "ABC".contains(c))
    );
    assert_eq!(scan["hit"].as_array().unwrap().len(), 361);
    assert_eq!(v["laser"].as_object().unwrap().len(), 8);
    assert_eq!(v["walls"][0].as_object().unwrap().len(), 5);
}
