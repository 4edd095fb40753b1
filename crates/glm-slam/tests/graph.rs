//! The pose-graph solver against closed-form small graphs and a robust-kernel case.
use glm_fit::Pose2;
use glm_slam::{EdgeKind, GraphError, GraphOptions, PoseGraph};
use nalgebra::Matrix3;

fn info(sxy: f64, sth: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&nalgebra::Vector3::new(
        1.0 / (sxy * sxy),
        1.0 / (sxy * sxy),
        1.0 / (sth * sth),
    ))
}

/// Four rotations in place measured as 90° + ε each around a closed loop: the
/// least-squares solution spreads the misclosure 4ε evenly (closed form: every
/// step becomes exactly 90°); translations stay zero.
#[test]
fn rotation_loop_spreads_the_misclosure_evenly() {
    let eps = 0.02;
    let step = std::f64::consts::FRAC_PI_2 + eps;
    let mut g = PoseGraph::new();
    for k in 0..4 {
        g.add_node(Pose2::new(0.0, 0.0, k as f64 * step));
    }
    let om = info(0.01, 0.01);
    for k in 0..4 {
        g.add_edge(
            k,
            (k + 1) % 4,
            Pose2::new(0.0, 0.0, step),
            om,
            EdgeKind::Sequential,
        )
        .unwrap();
    }
    g.optimise(&GraphOptions::default()).unwrap();
    // Closed form: the four steps must sum to 2π, each equally weighted: 90° each.
    for k in 1..4 {
        let p = g.pose(k);
        let expected = glm_fit::wrap_angle(k as f64 * std::f64::consts::FRAC_PI_2);
        assert!(
            glm_fit::wrap_angle(p.theta() - expected).abs() < 1e-9,
            "node {k}: {} vs {expected}",
            p.theta()
        );
        assert!(p.x().abs() < 1e-9 && p.y().abs() < 1e-9);
    }
}

/// A weighted 1-D chain with a loop: the normal equations' closed form.
#[test]
fn weighted_translation_graph_matches_the_normal_equations() {
    // x1 − x0 = 1 (σ 1), x2 − x1 = 1 (σ 1), x2 − x0 = 2.6 (σ 0.5, information 4).
    // Minimise (x1−1)² + (x2−x1−1)² + 4(x2−2.6)²: 2x1 − x2 = 0, −x1 + 5x2 = 11.4.
    let mut g = PoseGraph::new();
    for x in [0.0, 0.9, 2.1] {
        g.add_node(Pose2::new(x, 0.1, 0.0));
    }
    g.set_pose(0, Pose2::identity());
    let w = |s: f64| info(s, 0.01);
    g.add_edge(
        0,
        1,
        Pose2::new(1.0, 0.0, 0.0),
        w(1.0),
        EdgeKind::Sequential,
    )
    .unwrap();
    g.add_edge(
        1,
        2,
        Pose2::new(1.0, 0.0, 0.0),
        w(1.0),
        EdgeKind::Sequential,
    )
    .unwrap();
    g.add_edge(
        0,
        2,
        Pose2::new(2.6, 0.0, 0.0),
        w(0.5),
        EdgeKind::Sequential,
    )
    .unwrap();
    g.optimise(&GraphOptions::default()).unwrap();
    // [2 −1; −1 5] [x1 x2]ᵀ = [0 11.4]ᵀ.
    let det = 2.0 * 5.0 - 1.0;
    let x1 = (0.0 * 5.0 + 11.4) / det;
    let x2 = (2.0 * 11.4 + 0.0) / det;
    assert!(
        (g.pose(1).x() - x1).abs() < 1e-8,
        "{} vs {x1}",
        g.pose(1).x()
    );
    assert!(
        (g.pose(2).x() - x2).abs() < 1e-8,
        "{} vs {x2}",
        g.pose(2).x()
    );
    assert!(g.pose(1).y().abs() < 1e-8 && g.pose(2).y().abs() < 1e-8);
}

/// A consistent square loop started from a badly drifted guess converges to the
/// measurements exactly (zero cost).
#[test]
fn consistent_square_converges_from_drift() {
    let truth: Vec<Pose2> = (0..8)
        .map(|k| {
            let side = k / 2;
            let t = (k % 2) as f64 * 2.0;
            let a = side as f64 * std::f64::consts::FRAC_PI_2;
            let corner = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)][side];
            Pose2::new(corner.0 + t * a.cos(), corner.1 + t * a.sin(), a)
        })
        .collect();
    let mut g = PoseGraph::new();
    for (k, p) in truth.iter().enumerate() {
        let drift = Pose2::new(0.05 * k as f64, -0.03 * k as f64, 0.04 * k as f64);
        g.add_node(if k == 0 { *p } else { drift * *p });
    }
    let om = info(0.02, 0.01);
    for k in 0..8 {
        let j = (k + 1) % 8;
        let kind = if j == 0 {
            EdgeKind::Loop
        } else {
            EdgeKind::Sequential
        };
        g.add_edge(k, j, truth[k].inverse() * truth[j], om, kind)
            .unwrap();
    }
    let r = g.optimise(&GraphOptions::default()).unwrap();
    assert!(r.final_cost < 1e-12, "{r:?}");
    for (k, p) in truth.iter().enumerate() {
        let e = g.pose(k).inverse() * *p;
        assert!(
            e.x().hypot(e.y()) < 1e-6 && e.theta().abs() < 1e-6,
            "node {k}"
        );
    }
    assert!(g.edges().iter().all(|e| e.weight > 0.99));
}

/// A false loop among consistent ones is switched off by the kernel.
#[test]
fn false_loop_is_down_weighted() {
    let n = 40;
    let truth: Vec<Pose2> = (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            Pose2::new(
                5.0 * a.cos(),
                5.0 * a.sin(),
                a + std::f64::consts::FRAC_PI_2,
            )
        })
        .collect();
    let mut g = PoseGraph::new();
    for p in &truth {
        g.add_node(*p);
    }
    let om = info(0.02, 0.005);
    for k in 0..n - 1 {
        g.add_edge(
            k,
            k + 1,
            truth[k].inverse() * truth[k + 1],
            om,
            EdgeKind::Sequential,
        )
        .unwrap();
    }
    for (a, b) in [(0, n - 1), (2, n - 2), (5, n - 5)] {
        g.add_edge(a, b, truth[a].inverse() * truth[b], om, EdgeKind::Loop)
            .unwrap();
    }
    // Node 10 claimed to be 1.5 m from node 30's place.
    let wrong = truth[10].inverse() * truth[30] * Pose2::new(1.5, 0.5, 0.2);
    let bad = g.add_edge(10, 30, wrong, om, EdgeKind::Loop).unwrap();
    g.optimise(&GraphOptions::default()).unwrap();
    assert!(g.edges()[bad].weight < 0.01, "{}", g.edges()[bad].weight);
    let worst = (0..n)
        .map(|k| {
            let e = g.pose(k).inverse() * truth[k];
            e.x().hypot(e.y())
        })
        .fold(0.0, f64::max);
    assert!(worst < 0.05, "worst node error {worst} m");
}

#[test]
fn bad_input_is_an_error() {
    let mut g = PoseGraph::new();
    g.add_node(Pose2::identity());
    g.add_node(Pose2::identity());
    let i = Matrix3::identity();
    assert!(matches!(
        g.add_edge(0, 2, Pose2::identity(), i, EdgeKind::Loop),
        Err(GraphError::BadEdge { .. })
    ));
    assert!(
        g.add_edge(0, 0, Pose2::identity(), i, EdgeKind::Loop)
            .is_err()
    );
    assert!(
        g.add_edge(0, 1, Pose2::new(f64::NAN, 0.0, 0.0), i, EdgeKind::Loop)
            .is_err()
    );
    let mut asym = i;
    asym[(0, 1)] = 1.0;
    assert!(
        g.add_edge(0, 1, Pose2::identity(), asym, EdgeKind::Loop)
            .is_err()
    );
    // An unconstrained node: the damping floor keeps it solvable and it stays put.
    g.add_node(Pose2::new(3.0, 0.0, 0.0));
    g.add_edge(0, 1, Pose2::new(1.0, 0.0, 0.0), i, EdgeKind::Sequential)
        .unwrap();
    g.optimise(&GraphOptions::default()).unwrap();
    assert!((g.pose(1).x() - 1.0).abs() < 1e-6);
    assert!((g.pose(2).x() - 3.0).abs() < 1e-6);
}
