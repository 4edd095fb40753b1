//! WSAC-GE's incremental map score H replayed against a from-scratch computation
//! (SPEC §2.6).
use super::*;

/// From-scratch map score of `lines`: its own Tukey weights, segment penalty and
/// normalisation (SPEC §2.6), nothing shared with the implementation but SLD.
fn score_from_scratch(scan: &Scan, lines: &[Line], o: &WsacGeOptions) -> f64 {
    let idx = scan.valid_indices();
    let n = idx.len();
    let mut rows = Vec::new();
    for l in lines {
        let mut row: Vec<f64> = idx
            .iter()
            .map(|&i| {
                tukey_weight(
                    l.signed_distance(&scan.point(i)) / o.common.sigma,
                    o.common.tukey_k,
                )
            })
            .collect();
        if o.penalty {
            let members: Vec<usize> = (0..n).filter(|&k| row[k] > 0.0).collect();
            let scan_members: Vec<usize> = members.iter().map(|&k| idx[k]).collect();
            let mut segs0 = Vec::new();
            split_segments(scan, &scan_members, &o.common.sld, &mut segs0);
            // The incidence bound (Borges & Aldon), as documented.
            let mut segs = Vec::new();
            for sg in segs0 {
                let mut start = sg.start;
                for k in sg.start + 1..sg.end {
                    let (i, j) = (scan_members[k - 1], scan_members[k]);
                    let dphi = (scan.angle(j) - scan.angle(i)).abs();
                    if o.common.min_grazing_angle > 0.0 && dphi < o.common.min_grazing_angle {
                        let bound = scan.range(i).min(scan.range(j)) * dphi.sin()
                            / (o.common.min_grazing_angle - dphi).sin()
                            + 3.0 * o.common.sigma;
                        if (scan.point(j) - scan.point(i)).norm() > bound {
                            segs.push(start..k);
                            start = k;
                        }
                    }
                }
                segs.push(start..sg.end);
            }
            for s in segs {
                let ks = &members[s.clone()];
                let first = scan.point(idx[ks[0]]);
                let last = scan.point(idx[ks[ks.len() - 1]]);
                let beams = (idx[ks[ks.len() - 1]] - idx[ks[0]] + 1) as f64;
                let f = if ks.len() < o.penalty_min_points
                    || (ks.len() as f64) < o.penalty_min_density * beams
                {
                    0.0
                } else if (last - first).norm() < o.penalty_min_length {
                    o.penalty_factor
                } else {
                    1.0
                };
                for &k in ks {
                    row[k] *= f;
                }
            }
        }
        rows.push(row);
    }
    let mut h = vec![0.0; rows.len()];
    for i in 0..n {
        let s: f64 = rows.iter().map(|r| r[i]).sum();
        for (j, r) in rows.iter().enumerate() {
            let c = if s >= o.t_c {
                r[i] / s
            } else if s > 0.0 {
                r[i]
            } else {
                0.0
            };
            h[j] += c;
        }
    }
    h.iter().map(|v| v * v).sum()
}

fn replay(ge: &WsacGe, scan: &Scan, seed: u64) -> usize {
    let o = *ge.options();
    let mut records: Vec<GeTestRecord> = Vec::new();
    ge.extract_observed(
        scan,
        &mut rng_from_seed(seed),
        &mut LineMap::new(),
        &mut |r| records.push(*r),
    );
    let mut map: Vec<Line> = Vec::new();
    let mut last = 0.0;
    let tol = |h: f64| 1e-9 * h.abs().max(1.0);
    for (k, r) in records.iter().enumerate() {
        let before = score_from_scratch(scan, &map, &o);
        assert!((before - r.h_before).abs() <= tol(before), "step {k}");
        let mut candidate = map.clone();
        match r.kind {
            GeTestKind::Addition => candidate.push(r.line),
            GeTestKind::Removal => {
                let p = candidate.iter().position(|l| *l == r.line).unwrap();
                candidate.remove(p);
            }
        }
        let h_c = score_from_scratch(scan, &candidate, &o);
        assert!(
            (h_c - r.h_candidate).abs() <= tol(h_c),
            "step {k}: incremental {} vs scratch {h_c}",
            r.h_candidate
        );
        if r.accepted {
            assert!((r.h_after - r.h_candidate).abs() <= tol(h_c), "step {k}");
            assert!(r.h_candidate > r.h_before);
            map = candidate;
        } else {
            assert_eq!(r.h_after, r.h_before, "step {k}");
        }
        let after = score_from_scratch(scan, &map, &o);
        assert!((after - r.h_after).abs() <= tol(after), "step {k}");
        assert!(r.h_after >= last, "H decreased at step {k}");
        last = r.h_after;
    }
    assert!(
        records
            .iter()
            .any(|r| r.accepted && r.kind == GeTestKind::Removal)
            || !map.is_empty()
    );
    records.len()
}

#[test]
fn incremental_score_matches_from_scratch_at_every_step() {
    let walls = office();
    let mut rng = rng_from_seed(21);
    let poses = office_poses(2, &mut rng);
    let configs = [
        WsacGe::default(),
        WsacGe::no_penalty_ablation(),
        WsacGe::window_ablation(),
        WsacGe::new(WsacGeOptions {
            t_c: 0.5,
            ..Default::default()
        })
        .unwrap(),
    ];
    let mut steps = 0;
    for pose in &poses {
        let (scan, _) = simulate(&walls, pose, THESIS, &mut rng);
        for ge in &configs {
            steps += replay(ge, &scan, 8);
        }
    }
    assert!(steps > 200, "{steps} steps");
}
