//! Pose-graph SLAM on a simulated path that returns to its start (glm-sim's office
//! world, a tuning path distinct from the benchmark's), without odometry: loop
//! closure cuts the chain's error, and a false loop injected is switched off.
use glm_extract::{LineMap, Scan, ScanGeometry, extractor};
use glm_fit::{Point2, Pose2};
use glm_sim::{OdometryNoise, Plan, Trajectory};
use glm_slam::{GraphSlam, SlamOptions, ate, matcher};
use nalgebra::Matrix3;

fn simulated() -> (Vec<(Scan, LineMap)>, Vec<Pose2>) {
    let b = glm_sim::benchmark();
    let waypoints = [
        (3.5, 2.0),
        (3.5, 5.0),
        (14.4, 5.0),
        (14.4, 8.0),
        (15.5, 8.0),
        (15.5, 5.2),
        (3.5, 5.2),
        (3.5, 2.0),
        (1.0, 1.0),
    ]
    .map(|(x, y)| Point2::new(x, y))
    .to_vec();
    let t = Trajectory::new(
        Pose2::new(1.0, 1.0, 0.0),
        Plan::Path {
            waypoints,
            step: 0.25,
        },
        OdometryNoise::default(),
    )
    .unwrap();
    let sim = glm_sim::simulate(&b.world, &t, &b.laser, 11).unwrap();
    let ex = extractor("wsac-ge").unwrap();
    let g = ScanGeometry {
        angle_min: sim.laser.angle_min,
        angle_increment: sim.laser.resolution,
        range_min: 0.0,
        range_max: sim.laser.max_range,
    };
    let mut out = Vec::new();
    let mut truth = Vec::new();
    for (i, s) in sim.scans.iter().enumerate() {
        let scan = Scan::from_polar(g, s.angles.clone(), s.ranges.clone()).unwrap();
        let lines = ex.extract(&scan, &mut glm_fit::rng_from_seed(i as u64));
        out.push((scan, lines));
        truth.push(s.pose);
    }
    (out, truth)
}

fn run(data: &[(Scan, LineMap)], loops: bool) -> GraphSlam {
    let mut o = SlamOptions::default();
    o.loops.enabled = loops;
    let mut slam = GraphSlam::new(matcher("glm").unwrap(), o).unwrap();
    for (s, l) in data {
        slam.add(s, l, None);
    }
    slam.finish().unwrap();
    slam
}

#[test]
fn loop_closure_cuts_the_chain_error() {
    let (data, truth) = simulated();
    let chain = run(&data, false);
    let closed = run(&data, true);
    let e_chain = ate(&chain.trajectory(), &truth).unwrap();
    let e_loop = ate(&closed.trajectory(), &truth).unwrap();
    let s = closed.summary();
    eprintln!("{} scans: chain ATE {e_chain:.3} m, loops {e_loop:.3} m, {s:?}", data.len());
    assert!(s.loops_accepted >= 3, "{s:?}");
    assert!(e_loop < 0.5 * e_chain, "ATE {e_loop} vs chain {e_chain}");
    assert!(e_loop < 0.1, "ATE {e_loop}");
    // Without loops the graph is the chain itself.
    let c = chain.trajectory();
    for (a, b) in c.iter().zip(chain.chain_trajectory()) {
        assert!((a.x() - b.x()).abs() < 1e-6 && (a.y() - b.y()).abs() < 1e-6);
    }
}

#[test]
fn a_false_loop_is_switched_off() {
    let (data, truth) = simulated();
    let mut slam = run(&data, true);
    let before = ate(&slam.trajectory(), &truth).unwrap();
    let n = slam.graph().len();
    // Claim that the last keyframe is 1.5 m beside and 20° from the middle one.
    let (j, k) = (n / 2, n - 1);
    let truth_rel = slam.graph().pose(j).inverse() * slam.graph().pose(k);
    let wrong = truth_rel * Pose2::new(1.0, 1.0, 0.35);
    let cov = Matrix3::from_diagonal(&nalgebra::Vector3::new(4e-4, 4e-4, 1e-4));
    let e = slam.add_loop(j, k, wrong, cov).unwrap();
    slam.optimise().unwrap();
    let after = ate(&slam.trajectory(), &truth).unwrap();
    let w = slam.graph().edges()[e].weight;
    assert!(w < 0.05, "false loop weight {w}");
    assert!(after < before + 0.02, "ATE {before} → {after}");
    assert!(slam.summary().loops_down_weighted >= 1);
}
