//! The joint refinement of poses and map lines (`refine_with_lines`) on a
//! synthetic room: exact walls, noisy readings, a biased registration chain.
use glm_extract::{LineMap, Scan};
use glm_fit::{Point2, Pose2, Segment, wrap_angle};
use glm_slam::{
    EdgeKind, GraphError, GraphOptions, LandmarkOptions, PoseGraph, ate, refine_with_lines,
};
use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, Normal};

/// A 12 m × 7 m room with a 3 m partition wall in its middle.
fn walls() -> Vec<(Point2, Point2)> {
    let p = Point2::new;
    vec![
        (p(0.0, 0.0), p(12.0, 0.0)),
        (p(12.0, 0.0), p(12.0, 7.0)),
        (p(12.0, 7.0), p(0.0, 7.0)),
        (p(0.0, 7.0), p(0.0, 0.0)),
        (p(6.0, 2.0), p(6.0, 5.0)),
    ]
}

/// True keyframe poses: a loop around the partition, 0.5 m apart.
fn path() -> Vec<Pose2> {
    let mut out = Vec::new();
    let corners = [(2.0, 1.0), (10.0, 1.0), (10.0, 6.0), (2.0, 6.0)];
    for k in 0..4 {
        let (x0, y0) = corners[k];
        let (x1, y1) = corners[(k + 1) % 4];
        let len = f64::hypot(x1 - x0, y1 - y0);
        let steps = (len / 0.5).round() as usize;
        let th = (y1 - y0).atan2(x1 - x0);
        for s in 0..steps {
            let t = s as f64 / steps as f64;
            out.push(Pose2::new(x0 + t * (x1 - x0), y0 + t * (y1 - y0), th));
        }
    }
    out
}

/// The walls' readings from `pose` (every 4 cm, within 8 m, no occlusion), with
/// Gaussian range-free noise σ, one line per wall fitted with that σ.
fn observe(pose: &Pose2, sigma: f64, rng: &mut StdRng) -> LineMap {
    let noise = Normal::new(0.0, sigma).unwrap();
    let mut pts = Vec::new();
    let mut runs = Vec::new();
    let scan_from_world = pose.inverse();
    for (a, b) in walls() {
        let start = pts.len();
        let len = (b - a).norm();
        let n = (len / 0.04) as usize;
        let s = Segment::from_endpoints(a, b).unwrap();
        let normal = s.line().normal();
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let w = Point2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            let e = noise.sample(rng);
            let w = Point2::new(w.x + e * normal.x, w.y + e * normal.y);
            let q = scan_from_world * w;
            if q.x.hypot(q.y) <= 8.0 {
                pts.push(q);
            }
        }
        if pts.len() - start >= 10 {
            runs.push(start..pts.len());
        } else {
            pts.truncate(start);
        }
    }
    let scan = Scan::from_points(&pts).unwrap();
    let mut map = LineMap::new();
    for r in runs {
        map.push_fitted(&scan, r, sigma).unwrap();
    }
    map
}

/// A chain of sequential edges whose translations are 3 % long and rotations
/// 0.3° too far left (a biased matcher), σ 5 cm / 1°; no loop edge.
fn biased_chain(truth: &[Pose2]) -> PoseGraph {
    let info = Matrix3::from_diagonal(&Vector3::new(
        1.0 / 0.05f64.powi(2),
        1.0 / 0.05f64.powi(2),
        1.0 / 1f64.to_radians().powi(2),
    ));
    let mut g = PoseGraph::new();
    let mut pose = truth[0];
    g.add_node(pose);
    for w in truth.windows(2) {
        let z = w[0].inverse() * w[1];
        let z = Pose2::new(1.03 * z.x(), 1.03 * z.y(), z.theta() + 0.3f64.to_radians());
        pose = pose * z;
        let k = g.add_node(pose);
        g.add_edge(k - 1, k, z, info, EdgeKind::Sequential).unwrap();
    }
    g
}

#[test]
fn walls_seen_from_many_keyframes_remove_the_chains_drift() {
    let truth = path();
    let mut rng = StdRng::seed_from_u64(99);
    let maps: Vec<LineMap> = truth.iter().map(|p| observe(p, 0.01, &mut rng)).collect();
    let refs: Vec<&LineMap> = maps.iter().collect();
    let mut g = biased_chain(&truth);
    g.optimise(&GraphOptions::default()).unwrap();
    let chain = ate(g.poses(), &truth).unwrap();
    let r = refine_with_lines(&g, &refs, &LandmarkOptions::default()).unwrap();
    let joint = ate(&r.poses, &truth).unwrap();
    assert!(chain > 0.2, "the biased chain drifts: ATE {chain}");
    assert!(
        joint < 0.01 && joint < chain / 20.0,
        "joint ATE {joint} (chain {chain})"
    );
    assert_eq!(r.poses[0], truth[0], "the first keyframe stays fixed");
    assert!(r.landmarks >= 5 && r.observations > 5 * truth.len() / 2);
    // The map's lines sit on the walls: |Δr| at the midpoint within a few mm.
    for l in r.map.confirmed() {
        let mid = l.segment.midpoint();
        let d = walls()
            .iter()
            .map(|(a, b)| {
                Segment::from_endpoints(*a, *b)
                    .unwrap()
                    .line()
                    .distance(&mid)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(d < 0.01, "a map line {d} m off every wall");
        assert!(l.covariance.iter().all(|v| v.is_finite()));
        assert!(l.covariance[(0, 0)] > 0.0 && l.covariance.determinant() > 0.0);
    }
}

#[test]
fn predicted_sigmas_describe_the_errors() {
    // The lines' marginal σ against their errors in the frame of the fixed first
    // keyframe (the covariance's frame), over several noise draws.
    let truth = path();
    let (mut z2, mut n) = (0.0, 0usize);
    for seed in [1u64, 2, 3, 4] {
        let mut rng = StdRng::seed_from_u64(seed);
        let maps: Vec<LineMap> = truth.iter().map(|p| observe(p, 0.02, &mut rng)).collect();
        let refs: Vec<&LineMap> = maps.iter().collect();
        let mut g = biased_chain(&truth);
        g.optimise(&GraphOptions::default()).unwrap();
        let r = refine_with_lines(&g, &refs, &LandmarkOptions::default()).unwrap();
        for l in r.map.confirmed() {
            let best = walls()
                .iter()
                .map(|(a, b)| *Segment::from_endpoints(*a, *b).unwrap().line())
                .filter(|w| {
                    let da = wrap_angle(w.alpha() - l.line.alpha());
                    let da = wrap_angle(2.0 * da) / 2.0;
                    da.abs() < 0.05 && w.distance(&l.segment.midpoint()) < 0.1
                })
                .min_by(|a, b| {
                    a.distance(&l.segment.midpoint())
                        .total_cmp(&b.distance(&l.segment.midpoint()))
                });
            let Some(w) = best else { continue };
            let da = wrap_angle(2.0 * wrap_angle(l.line.alpha() - w.alpha())) / 2.0;
            z2 += da * da / l.covariance[(0, 0)];
            n += 1;
        }
    }
    let rms = (z2 / n as f64).sqrt();
    assert!(n >= 20, "{n} lines");
    assert!((0.5..2.0).contains(&rms), "RMS Δα/σ̂ {rms} over {n} lines");
}

#[test]
fn a_wrong_observation_is_down_weighted() {
    let truth = path();
    let mut rng = StdRng::seed_from_u64(7);
    let mut maps: Vec<LineMap> = truth.iter().map(|p| observe(p, 0.01, &mut rng)).collect();
    // Keyframe 10 sees its walls 6 cm off (a ghost), confidently.
    let ghost = Pose2::new(truth[10].x(), truth[10].y() + 0.06, truth[10].theta());
    maps[10] = observe(&ghost, 0.002, &mut rng);
    let refs: Vec<&LineMap> = maps.iter().collect();
    let mut g = biased_chain(&truth);
    g.optimise(&GraphOptions::default()).unwrap();
    let r = refine_with_lines(&g, &refs, &LandmarkOptions::default()).unwrap();
    assert!(r.observations_down_weighted >= 1);
    let joint = ate(&r.poses, &truth).unwrap();
    assert!(joint < 0.03, "joint ATE {joint}");
}

#[test]
fn bad_input_is_an_error() {
    let truth = path();
    let g = biased_chain(&truth);
    let empty = LineMap::new();
    let refs = vec![&empty; 3];
    assert_eq!(
        refine_with_lines(&g, &refs, &LandmarkOptions::default()).unwrap_err(),
        GraphError::Invalid {
            what: "line maps (one per node)"
        }
    );
    let bad = LandmarkOptions {
        phi: f64::NAN,
        ..Default::default()
    };
    let refs = vec![&empty; truth.len()];
    assert!(refine_with_lines(&g, &refs, &bad).is_err());
    // No landmark at all: the graph's poses come back unchanged.
    let r = refine_with_lines(&g, &refs, &LandmarkOptions::default()).unwrap();
    assert_eq!(r.landmarks, 0);
    assert_eq!(r.poses.len(), truth.len());
}
