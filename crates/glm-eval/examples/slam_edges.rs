//! Diagnostic: every sequential edge of GraphSlam against the reference.
use glm_eval::slam::SlamDataset;
use glm_fit::Pose2;
use glm_io::{CarmenOptions, CarmenReader};
use glm_slam::{EdgeKind, GraphSlam, SlamOptions, ate, matcher};

fn main() {
    let path = std::env::args().nth(1).expect("log");
    let reader = CarmenReader::open(std::path::Path::new(&path), CarmenOptions::default()).unwrap();
    let (mut scans, mut truth) = (Vec::new(), Vec::new());
    for r in reader.scans() {
        let r = r.unwrap();
        scans.push(r.scan);
        truth.push(r.pose.unwrap());
    }
    let ex = glm_extract::extractor("wsac-ge").unwrap();
    let d = SlamDataset::prepare("log", scans, truth, None, ex.as_ref(), &|| {});
    let mut opts = SlamOptions::default();
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(v) = env("WEAK") {
        opts.sigma_weak_direction = v;
    }
    if let Some(v) = env("UNFIT_T") {
        opts.sigma_translation_unfit = v;
    }
    if let Some(v) = env("UNFIT_R") {
        opts.sigma_rotation_unfit = v.to_radians();
    }
    if let Some(v) = env("FLOOR_T") {
        opts.sigma_translation_floor = v;
    }
    if let Some(v) = env("FLOOR_R") {
        opts.sigma_rotation_floor = v.to_radians();
    }
    if let Some(v) = env("ROBUST_SEQ") {
        opts.graph.robust_sequential = v > 0.0;
        opts.graph.sequential_phi_scale = v;
    }
    if let Some(v) = env("BRIDGE") {
        opts.loops.bridge_keyframes = v as usize;
    }
    if let Some(v) = env("BRIDGE_REF") {
        opts.loops.bridge_references = v as usize;
    }
    if let Some(v) = env("MAXWIN") {
        opts.loops.max_window = v;
    }
    if let Some(v) = env("PLACE") {
        opts.loops.place_signature = v;
    }
    if let Some(v) = env("FAIL_R") {
        opts.sigma_rotation_failed = v.to_radians();
    }
    if let Some(v) = env("PAIRW") {
        opts.loops.pair_window = v as usize;
    }
    if let Some(v) = env("PAIRT") {
        opts.loops.pair_tolerance = v;
    }
    if let Some(v) = env("CONFIRM") {
        opts.loops.confirm_correction = v;
    }
    if let Some(v) = env("CONFIRM_FIT") {
        opts.loops.confirm_fitness = v;
    }
    if let Some(v) = env("GATE") {
        opts.loops.gate = v;
    }
    if let Some(v) = env("CAND_GATE") {
        opts.loops.candidate_gate = v;
    }
    if let Some(v) = env("UNREF") {
        opts.mapper.hypotheses.unrefined_correlative = v > 0.0;
    }
    let mut slam = GraphSlam::new(matcher("glm").unwrap(), opts).unwrap();
    let mut steps = Vec::new();
    for (scan, lines) in &d.scans {
        steps.push(slam.add(scan, lines, None));
    }
    slam.finish().unwrap();
    let node_scan: Vec<usize> = slam.keyframes().map(|(i, _, _, _)| i).collect();
    let g = slam.graph();
    let mut rows = Vec::new();
    for (k, e) in g.edges().iter().enumerate() {
        if e.kind != EdgeKind::Sequential {
            continue;
        }
        let (i, j) = (node_scan[e.from], node_scan[e.to]);
        let t = d.truth[i].inverse() * d.truth[j];
        let err = e.measurement.inverse() * t;
        let v = [err.x(), err.y(), glm_fit::wrap_angle(err.theta())];
        let mut chi_truth = 0.0;
        for a in 0..3 {
            for b in 0..3 {
                chi_truth += v[a] * e.information[(a, b)] * v[b];
            }
        }
        let chi_final = g.chi2(k);
        let st = &steps[j].chain;
        let (it, cov) = match &st.alignment {
            Some(Ok(a)) => (
                a.iterations as i64,
                [
                    a.covariance[(0, 0)],
                    a.covariance[(1, 1)],
                    a.covariance[(2, 2)],
                ],
            ),
            _ => (-1, [0.0; 3]),
        };
        rows.push((
            chi_truth,
            j,
            v,
            chi_final,
            st.hypothesis.map(|h| h.name()).unwrap_or("-"),
            st.fitness,
            st.accepted,
            st.weak_direction.is_some(),
            it,
            cov,
        ));
    }
    let from = env("ATT_FROM").unwrap_or(1e9) as usize;
    for st in &steps {
        for a in &st.loops {
            if let Ok(z) = a.outcome {
                let (i, j) = (node_scan[a.reference], node_scan[a.current]);
                let t = d.truth[i].inverse() * d.truth[j];
                let e = glm_slam::PoseError::between(&z, &t);
                println!(
                    "acc {i}-{j} sig {:.2} fit {:.2} err {:.2} m {:.1} deg",
                    a.signature,
                    a.fitness,
                    e.translation,
                    e.rotation.to_degrees()
                );
            }
            if node_scan[a.current] >= from {
                println!(
                    "att {}-{} sig {:.2} fit {:.2} {:?}",
                    node_scan[a.reference],
                    node_scan[a.current],
                    a.signature,
                    a.fitness,
                    a.outcome.map(|_| ())
                );
            }
        }
    }
    let mut loops = Vec::new();
    for (k, e) in g.edges().iter().enumerate() {
        if e.kind == EdgeKind::Loop {
            loops.push(format!(
                "{}-{} w{:.2} c{:.1}",
                node_scan[e.from],
                node_scan[e.to],
                e.weight,
                g.chi2(k)
            ));
        }
    }
    println!("loops: {}", loops.join(", "));
    let traj = slam.trajectory();
    {
        let a = glm_slam::align_se2(&traj, &d.truth).unwrap();
        let mut line = String::new();
        for i in (0..traj.len()).step_by(20) {
            let (x, y) = a.transform_xy(traj[i].x(), traj[i].y());
            line += &format!(
                "{}:{:.2} ",
                i,
                (x - d.truth[i].x()).hypot(y - d.truth[i].y())
            );
        }
        println!("err: {line}");
    }
    let s = slam.summary();
    println!(
        "ATE loops {:.3} chain {:.3} loops {}/{} down {} bridges {}/{}",
        ate(&traj, &d.truth).unwrap(),
        ate(slam.chain_trajectory(), &d.truth).unwrap(),
        s.loops_accepted,
        s.loops_tried,
        s.loops_down_weighted,
        s.bridges_accepted,
        s.bridges_tried
    );
    let total: f64 = rows.iter().map(|r| r.0).sum();
    println!(
        "loop s {:.2} optimise s {:.2}",
        s.loop_seconds, s.optimise_seconds
    );
    println!("sum chi2 truth {total:.0} over {} edges", rows.len());
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("chi_truth scan ex ey eth(deg) chi_final hyp fit acc degen iters sx sy sth(deg)");
    for r in rows.iter().take(40) {
        println!(
            "{:9.1} {:4} {:+.3} {:+.3} {:+.2} {:8.1} {:18} {:.3} {} {} {:3} {:.3} {:.3} {:.2}",
            r.0,
            r.1,
            r.2[0],
            r.2[1],
            r.2[2].to_degrees(),
            r.3,
            r.4,
            r.5,
            r.6,
            r.7,
            r.8,
            r.9[0].sqrt(),
            r.9[1].sqrt(),
            r.9[2].sqrt().to_degrees()
        );
    }
    let _ = Pose2::identity();
}
