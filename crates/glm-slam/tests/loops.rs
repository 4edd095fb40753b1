//! Pose-graph SLAM on a simulated path that returns to its start (glm-sim's office
//! world, a tuning path distinct from the benchmark's) with noisy odometry: loop
//! closure cuts the chain's error, and a false loop injected is switched off.
use glm_extract::{LineMap, Scan, ScanGeometry, extractor};
use glm_fit::{Point2, Pose2};
use glm_sim::{OdometryNoise, Plan, Trajectory};
use glm_slam::{GraphSlam, SlamOptions, ate, matcher};
use nalgebra::Matrix3;

type Data = (Vec<(Scan, LineMap, Pose2)>, Vec<Pose2>);

/// Simulated once for every test of the file.
fn simulated() -> &'static Data {
    static DATA: std::sync::OnceLock<Data> = std::sync::OnceLock::new();
    DATA.get_or_init(simulate)
}

fn simulate() -> Data {
    let b = glm_sim::benchmark();
    // Two laps of a circuit through room S1 (in by one doorway, out by the other),
    // the same way round: the second lap revisits the first's views.
    let lap = [
        (3.5, 5.0),
        (3.5, 0.6),
        (7.5, 0.6),
        (7.5, 3.5),
        (4.7, 3.5),
        (4.7, 5.0),
        (1.0, 5.0),
    ];
    let waypoints = lap
        .iter()
        .chain(&lap)
        .copied()
        .map(|(x, y)| Point2::new(x, y))
        .collect::<Vec<_>>();
    let t = Trajectory::new(
        Pose2::new(1.0, 5.0, 0.0),
        Plan::Path {
            waypoints,
            step: 0.3,
        },
        OdometryNoise {
            sigma_d: 0.02,
            sigma_theta: 1f64.to_radians(),
        },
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
        out.push((scan, lines, s.odometry));
        truth.push(s.pose);
    }
    (out, truth)
}

fn run(data: &[(Scan, LineMap, Pose2)], loops: bool, dense: bool) -> GraphSlam {
    let mut o = SlamOptions::default();
    o.loops.enabled = loops;
    if !dense {
        o.dense.passes = 0;
    }
    let mut slam = GraphSlam::new(matcher("glm").unwrap(), o).unwrap();
    let mut outcomes = std::collections::BTreeMap::new();
    for (s, l, odom) in data {
        let step = slam.add(s, l, Some(*odom));
        for a in &step.loops {
            let key = match a.outcome {
                Ok(_) => "accepted".to_string(),
                Err(r) => format!("{r:?}"),
            };
            *outcomes.entry(key).or_insert(0usize) += 1;
            if std::env::var("GLM_DEBUG_LOOPS").is_ok() {
                eprintln!(
                    "{:?} sig {:.2} fit {:.2}",
                    a.outcome, a.signature, a.fitness
                );
            }
        }
    }
    eprintln!("loop outcomes: {outcomes:?}");
    slam.finish().unwrap();
    slam
}

/// One test, so the runs are shared: the chain's error cut by loop closure, the
/// dense constraints added after it (between keyframes near each other, not making
/// it worse), then a false loop injected into the closed graph switched off by the
/// robust kernel.
#[test]
fn loop_closure_cuts_the_chain_error_and_rejects_a_false_loop() {
    let (data, truth) = simulated();
    let chain = run(data, false, true);
    let sparse = run(data, true, false);
    let mut closed = run(data, true, true);
    let e_chain = ate(&chain.trajectory(), truth).unwrap();
    let e_loop = ate(&closed.trajectory(), truth).unwrap();
    let s = closed.summary();
    eprintln!(
        "{} scans: chain ATE {e_chain:.3} m, loops {e_loop:.3} m, {s:?}",
        data.len()
    );
    assert!(s.loops_accepted >= 5, "{s:?}");
    assert!(e_loop < 0.5 * e_chain, "ATE {e_loop} vs chain {e_chain}");
    assert!(e_loop < 0.05, "ATE {e_loop}");
    assert_eq!(s.loops_down_weighted, 0, "{s:?}");
    // The dense constraints: only after loops, between keyframes within the radius
    // at the final poses, and the map no worse for them.
    let e_sparse = ate(&sparse.trajectory(), truth).unwrap();
    eprintln!("without dense constraints: ATE {e_sparse:.4} m");
    assert_eq!(chain.summary().dense_accepted, 0);
    assert_eq!(sparse.summary().dense_accepted, 0);
    assert!(s.dense_accepted > 0, "{s:?}");
    let g = closed.graph();
    let dense: Vec<_> = g
        .edges()
        .iter()
        .filter(|e| e.kind == glm_slam::EdgeKind::Dense)
        .collect();
    assert_eq!(dense.len(), s.dense_accepted);
    let radius = SlamOptions::default().dense.radius;
    for e in &dense {
        assert!(e.to >= e.from + 2, "{} → {}", e.from, e.to);
        let rel = g.pose(e.from).inverse() * g.pose(e.to);
        assert!(rel.x().hypot(rel.y()) < radius + 0.5, "{rel:?}");
    }
    assert!(e_loop < e_sparse + 0.005, "ATE {e_sparse} → {e_loop}");
    // Without loops the graph is the chain itself.
    let c = chain.trajectory();
    for (a, b) in c.iter().zip(chain.chain_trajectory()) {
        assert!((a.x() - b.x()).abs() < 1e-6 && (a.y() - b.y()).abs() < 1e-6);
    }

    // Claim that the last keyframe is 1.4 m beside and 20° from the middle one.
    let n = closed.graph().len();
    let (j, k) = (n / 2, n - 1);
    let estimate = closed.graph().pose(j).inverse() * closed.graph().pose(k);
    let wrong = estimate * Pose2::new(1.0, 1.0, 0.35);
    let cov = Matrix3::from_diagonal(&nalgebra::Vector3::new(4e-4, 4e-4, 1e-4));
    let e = closed.add_loop(j, k, wrong, cov).unwrap();
    closed.optimise().unwrap();
    let after = ate(&closed.trajectory(), truth).unwrap();
    let w = closed.graph().edges()[e].weight;
    assert!(w < 0.05, "false loop weight {w}");
    assert!(after < e_loop + 0.01, "ATE {e_loop} → {after}");
    assert_eq!(closed.summary().loops_down_weighted, 1);
}
