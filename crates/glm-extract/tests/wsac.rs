//! Integration tests of WSAC and WSAC-GE (SPEC §2.5–2.6, issue 5).
mod wsac_synth;

use glm_extract::{
    Extractor, GeTestKind, GeTestRecord, Hypotheses, LineMap, Scan, ScanGeometry, Wsac, WsacCommon,
    WsacGe, WsacGeOptions, WsacOptions, split_segments,
};
use glm_fit::{Line, LineEstimator, Pose2, Tls, rng_from_seed, tukey_weight};
use rand::RngExt;
use std::f64::consts::FRAC_PI_2;
use wsac_synth::*;

/// Labels of the walls hit by at least `min` case-C beams.
fn visible(labels: &[Option<usize>], min: usize) -> Vec<usize> {
    let mut counts = std::collections::BTreeMap::new();
    for l in labels.iter().flatten() {
        *counts.entry(*l).or_insert(0usize) += 1;
    }
    counts
        .into_iter()
        .filter(|&(_, c)| c >= min)
        .map(|(l, _)| l)
        .collect()
}

/// Every visible wall is found once, every line is exact, nothing else.
fn assert_exact(name: &str, ex: &dyn Extractor, walls: &[Wall], pose: Pose2) {
    assert_exact_with(name, ex, walls, pose, geometry(), 361);
}

/// [`assert_exact`] with any scan geometry of `n` beams.
fn assert_exact_with(
    name: &str,
    ex: &dyn Extractor,
    walls: &[Wall],
    pose: Pose2,
    g: ScanGeometry,
    n: usize,
) {
    let mut rng = rng_from_seed(11);
    let (scan, labels) = simulate_with(walls, &pose, NOISE_FREE, &mut rng, g, n);
    let truth = walls_in_sensor(walls, &pose);
    let vis = visible(&labels, 5);
    let map = ex.extract(&scan, &mut rng_from_seed(2));
    let corr = correspond(&map, &truth);
    let mut found = Vec::new();
    for (k, c) in corr.iter().enumerate() {
        let l = &map.lines()[k];
        let (label, dr, da) =
            c.unwrap_or_else(|| panic!("{name}: line {k} {:?} has no wall", l.line));
        assert!(
            dr < 1e-3 && da < 0.1f64.to_radians(),
            "{name}: line {k} on wall {label}: |Δr| {dr}, |Δα| {}°",
            da.to_degrees()
        );
        found.push(label);
    }
    found.sort_unstable();
    assert_eq!(found, vis, "{name}: {} lines for walls {vis:?}", map.len());
}

fn square_room() -> (Vec<Wall>, Pose2) {
    let w = vec![
        wall(0, 0.0, 0.0, 4.0, 0.0),
        wall(1, 4.0, 0.0, 4.0, 3.0),
        wall(2, 4.0, 3.0, 0.0, 3.0),
        wall(3, 0.0, 3.0, 0.0, 0.0),
    ];
    (w, Pose2::new(1.3, 1.4, 0.3))
}

fn l_corner() -> (Vec<Wall>, Pose2) {
    let w = vec![wall(0, 3.0, -2.0, 3.0, 2.5), wall(1, 3.0, 2.5, -1.0, 2.5)];
    (w, Pose2::new(0.0, 0.0, 0.4))
}

fn corridor_with_door() -> (Vec<Wall>, Pose2) {
    let w = vec![
        wall(0, -1.0, 1.0, 2.0, 1.0),
        // 0.9 m door gap, then the wall goes on.
        wall(1, 2.9, 1.0, 8.0, 1.0),
        wall(2, -1.0, -1.0, 8.0, -1.0),
        wall(3, 8.0, -1.0, 8.0, 1.0),
    ];
    (w, Pose2::new(0.0, 0.0, 0.0))
}

fn grazing_wall() -> (Vec<Wall>, Pose2) {
    // Wall x = 1 seen between 70° and 80° of incidence (the default λ = 10° believes
    // nothing steeper), plus a frontal wall.
    let w = vec![wall(0, 1.0, 2.75, 1.0, 5.67), wall(1, 3.0, -2.0, 3.0, 1.0)];
    (w, Pose2::new(0.0, 0.0, 0.0))
}

fn worlds() -> Vec<(&'static str, Vec<Wall>, Pose2)> {
    let (a, pa) = square_room();
    let (b, pb) = l_corner();
    let (c, pc) = corridor_with_door();
    let (d, pd) = grazing_wall();
    vec![
        ("square room", a, pa),
        ("L corner", b, pb),
        ("corridor with door gap", c, pc),
        ("wall at 80° incidence", d, pd),
    ]
}

#[test]
fn wsac_recovers_noise_free_polygons_exactly() {
    for (name, walls, pose) in worlds() {
        assert_exact(name, &Wsac::default(), &walls, pose);
    }
}

#[test]
fn wsac_ge_recovers_noise_free_polygons_exactly() {
    for (name, walls, pose) in worlds() {
        assert_exact(name, &WsacGe::default(), &walls, pose);
        assert_exact(name, &WsacGe::window_ablation(), &walls, pose);
    }
}

/// A 360° scan whose seam (beam 0 at −π, the last beam just before it) falls in the
/// middle of a wall: that wall is one line with one segment, not two.
#[test]
fn full_turn_seam_inside_a_wall_gives_one_line() {
    let (walls, _) = square_room();
    let exs: Vec<Box<dyn Extractor>> = vec![
        Box::new(Wsac::default()),
        Box::new(WsacGe::default()),
        Box::new(WsacGe::window_ablation()),
    ];
    // Facing +x from inside the room: the seam points at the wall x = 0; then
    // turned so that it points at a corner-free stretch of the wall y = 3.
    for pose in [Pose2::new(1.7, 1.2, 0.0), Pose2::new(2.1, 1.1, -FRAC_PI_2)] {
        for n in [720, 1440] {
            for ex in &exs {
                let name = format!("{} 360° n={n} at {pose:?}", ex.name());
                assert_exact_with(&name, ex.as_ref(), &walls, pose, full_turn(n), n);
                // From inside a convex room every wall is seen whole: each line's
                // segment spans its wall (the seam wall's too, across the seam).
                let mut rng = rng_from_seed(3);
                let (scan, _) = simulate_with(&walls, &pose, NOISE_FREE, &mut rng, full_turn(n), n);
                let truth = walls_in_sensor(&walls, &pose);
                let map = ex.extract(&scan, &mut rng_from_seed(2));
                for (l, c) in map.lines().iter().zip(correspond(&map, &truth)) {
                    let wall = &truth[c.unwrap().0].1;
                    assert!(
                        l.segment.length() >= 0.9 * wall.length(),
                        "{name}: segment {:.3} m of a {:.3} m wall",
                        l.segment.length(),
                        wall.length()
                    );
                }
            }
        }
    }
}

/// A short wall right behind the sensor of a 360° scan: its readings sit at both ends
/// of the scan, close enough (≤ t_b) for SLD to keep them as one piece. The segment
/// must span the wall, not the two readings either side of the seam, and the size
/// and density gates must see the whole piece. WSAC: a 20 cm wall, default options;
/// WSAC-GE (which leaves 20 cm walls out, as in the thesis): a 0.6 m wall with
/// t_b = 1 m (one piece) and with the default t_b (two pieces joined at the seam).
#[test]
fn full_turn_short_wall_across_the_seam_spans_its_length() {
    let n = 720;
    let pose = Pose2::new(1.7, 1.2, 0.0);
    let stub_lengths = |half: f64, ex: &dyn Extractor, seed: u64| -> Vec<f64> {
        let (mut walls, _) = square_room();
        walls.push(wall(4, 0.7, 1.2 - half, 0.7, 1.2 + half));
        let mut rng = rng_from_seed(3);
        let (scan, labels) = simulate_with(&walls, &pose, NOISE_FREE, &mut rng, full_turn(n), n);
        assert!(labels[0] == Some(4) && labels[n - 1] == Some(4));
        let truth = walls_in_sensor(&walls, &pose);
        let map = ex.extract(&scan, &mut rng_from_seed(seed));
        map.lines()
            .iter()
            .zip(correspond(&map, &truth))
            .filter(|(_, c)| c.is_some_and(|c| c.0 == 4))
            .map(|(l, _)| l.segment.length())
            .collect()
    };
    let got = stub_lengths(0.1, &Wsac::default(), 2);
    assert!(
        got.len() == 1 && got[0] > 0.17 && got[0] <= 0.2 + 1e-9,
        "wsac: {got:?}"
    );
    let wide = WsacGeOptions {
        common: WsacCommon {
            sld: glm_extract::SldOptions {
                max_gap: 1.0,
                ..Default::default()
            },
            ..WsacGeOptions::default().common
        },
        ..Default::default()
    };
    for ge in [WsacGe::new(wide).unwrap(), WsacGe::default()] {
        let mut found = 0;
        for seed in 0..10 {
            let got = stub_lengths(0.3, &ge, seed);
            assert!(got.len() <= 1, "{:?}: {got:?}", ge.options().common.sld);
            if let Some(&len) = got.first() {
                assert!(
                    len > 0.55 && len <= 0.6 + 1e-9,
                    "{:?}: {len}",
                    ge.options().common.sld
                );
                found += 1;
            }
        }
        assert!(
            found >= 8,
            "{:?}: found in {found} of 10 seeds",
            ge.options().common.sld
        );
    }
}

#[test]
fn same_seed_same_map() {
    let walls = office();
    let mut rng = rng_from_seed(4);
    let poses = office_poses(3, &mut rng);
    let exs: Vec<Box<dyn Extractor>> = vec![
        Box::new(Wsac::default()),
        Box::new(WsacGe::default()),
        Box::new(WsacGe::window_ablation()),
    ];
    for pose in poses {
        let (scan, _) = simulate(&walls, &pose, THESIS, &mut rng);
        for ex in &exs {
            let a = ex.extract(&scan, &mut rng_from_seed(99));
            let mut b = LineMap::new();
            // Reusing a dirty output map must not matter.
            b.push_fitted(&scan, scan.valid_indices().iter().copied().take(5), 0.02)
                .ok();
            ex.extract_into(&scan, &mut rng_from_seed(99), &mut b);
            assert_eq!(a, b, "{}", ex.name());
            assert!(!a.is_empty(), "{}", ex.name());
        }
    }
}

#[test]
fn degenerate_scans_give_empty_maps() {
    let g = ScanGeometry::sick_lms();
    let scans = vec![
        Scan::new(g, vec![]).unwrap(),
        Scan::new(g, vec![1.0]).unwrap(),
        Scan::new(g, vec![1.0, 1.0]).unwrap(),
        Scan::new(g, vec![32.0; 361]).unwrap(),
        Scan::new(g, vec![f64::NAN; 361]).unwrap(),
        Scan::new(g, vec![-1.0, 0.0, f64::INFINITY, 1.0, 1.0]).unwrap(),
        // All readings at one point.
        Scan::from_points(&vec![glm_fit::Point2::new(1.0, 1.0); 50]).unwrap(),
    ];
    let exs: Vec<Box<dyn Extractor>> = vec![
        Box::new(Wsac::default()),
        Box::new(WsacGe::default()),
        Box::new(WsacGe::window_ablation()),
        Box::new(WsacGe::no_penalty_ablation()),
    ];
    for scan in &scans {
        for ex in &exs {
            let map = ex.extract(scan, &mut rng_from_seed(1));
            assert!(map.len() <= 1, "{}", ex.name());
            let assoc: usize = (0..map.len()).map(|k| map.support(k).len()).sum();
            assert_eq!(assoc + map.unassociated().len(), scan.num_valid());
        }
    }
    // Reversed angle increment: the same wall, read backwards.
    let g2 = ScanGeometry {
        angle_min: 1.0,
        angle_increment: -0.5f64.to_radians(),
        ..g
    };
    let ranges: Vec<f64> = (0..120)
        .map(|k| 2.0 / (1.0 - k as f64 * 0.5f64.to_radians()).cos())
        .collect();
    let scan = Scan::new(g2, ranges).unwrap();
    for ex in &exs {
        let map = ex.extract(&scan, &mut rng_from_seed(1));
        assert_eq!(map.len(), 1, "{}", ex.name());
        assert!((map.lines()[0].line.r() - 2.0).abs() < 1e-6);
    }
}

#[test]
fn invalid_options_are_errors() {
    let bad = [
        WsacOptions {
            common: WsacCommon {
                sigma: 0.0,
                ..WsacOptions::default().common
            },
            ..Default::default()
        },
        WsacOptions {
            band: f64::NAN,
            ..Default::default()
        },
        WsacOptions {
            trials: 0,
            ..Default::default()
        },
        WsacOptions {
            common: WsacCommon {
                passes: 0,
                ..WsacOptions::default().common
            },
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(Wsac::new(o).is_err());
    }
    let bad = [
        WsacGeOptions {
            t_c: -1.0,
            ..Default::default()
        },
        WsacGeOptions {
            hypotheses: Hypotheses::Points { sigma_k: 0.0 },
            ..Default::default()
        },
        WsacGeOptions {
            hypotheses: Hypotheses::Window {
                window: 1,
                trials: 5,
                threshold: 0.05,
            },
            ..Default::default()
        },
        WsacGeOptions {
            max_failures: 0,
            ..Default::default()
        },
        WsacGeOptions {
            common: WsacCommon {
                passes: 0,
                ..WsacGeOptions::default().common
            },
            ..Default::default()
        },
        WsacGeOptions {
            regather_band: 0.0,
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(WsacGe::new(o).is_err());
    }
}

#[test]
fn registry_names() {
    for name in [
        "wsac",
        "wsac-ge",
        "wsac-ge/window",
        "wsac-ge/no-penalty",
        "wsac-ge/no-similar",
    ] {
        assert!(glm_extract::names().contains(&name));
        let e = glm_extract::extractor(name).unwrap();
        assert_eq!(e.name(), name);
    }
}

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

/// SPEC §4 on 50 scans of the glm-sim benchmark with the thesis noise (seed 7, the
/// benchmark seed; defaults were chosen on other seeds and on the synthetic office).
#[test]
fn benchmark_precision_and_accuracy() {
    let scans = benchmark_scans(glm_sim::BENCHMARK_SEED, 50);
    let exs: Vec<Box<dyn Extractor>> = vec![
        Box::new(Wsac::default()),
        Box::new(WsacGe::default()),
        glm_extract::extractor("smsm").unwrap(),
    ];
    let mut scores = Vec::new();
    for ex in &exs {
        let mut s = Score::default();
        for (k, (scan, truth, _)) in scans.iter().enumerate() {
            s.add(score(
                &ex.extract(scan, &mut rng_from_seed(k as u64)),
                truth,
            ));
        }
        eprintln!(
            "{}: {} lines, precision {:.3}, mean |Δr| {:.2} mm",
            ex.name(),
            s.extracted,
            s.precision(),
            s.mean_dr() * 1e3
        );
        scores.push(s);
    }
    let (w, g, smsm) = (scores[0], scores[1], scores[2]);
    assert!(w.extracted >= 100 && g.extracted >= 100);
    assert!(w.precision() >= 0.97, "WSAC precision {}", w.precision());
    assert!(g.precision() >= 0.93, "WSAC-GE precision {}", g.precision());
    assert!(w.mean_dr() < smsm.mean_dr(), "WSAC |Δr| vs SMSM");
    assert!(g.mean_dr() < smsm.mean_dr(), "WSAC-GE |Δr| vs SMSM");
}

/// The 20 cm walls (2, 6, 13, 17) over the whole benchmark trajectory (seed 7).
///
/// A wall is *visible* in a scan when ≥ 10 case-C readings hit it. Over 20 cm, the
/// 2 cm range noise leaves even the best possible fit of those readings — TLS on
/// exactly the wall's own case-C points, which no extractor can beat on average —
/// beyond SPEC §4's 5° gate in about a third of the visible cases, so "found in every
/// visible scan" is not physically reachable. Checked instead: (1) as thesis table
/// 5.3 reports them, every 20 cm wall is found in at least one scan (the thesis's WSAC
/// finds 2, 6 and 13, not 17); (2) WSAC finds at least half of the visible cases in
/// which the wall's own readings do determine it within SPEC §4's gates; (3) the
/// price of the rest: without the `max_r_std` reporting gate WSAC finds more of them
/// but its precision over the whole trajectory drops by more than two points.
#[test]
fn short_walls_are_found_where_their_readings_determine_them() {
    let scans = benchmark_scans(glm_sim::BENCHMARK_SEED, usize::MAX);
    let sim = glm_fit::LineSimilarity::default();
    // Per (scan, wall) case: visible, and determined by the wall's own readings.
    let mut cases: Vec<(usize, usize, bool)> = Vec::new();
    for (k, (scan, truth, labels)) in scans.iter().enumerate() {
        for &label in glm_sim::SHORT_WALLS.iter() {
            let label = label as usize;
            let own: Vec<glm_fit::Point2> = (0..scan.len())
                .filter(|&i| labels[i] == Some(label))
                .map(|i| scan.point(i))
                .collect();
            if own.len() < 10 {
                continue;
            }
            let wall = &truth.iter().find(|t| t.0 == label).unwrap().1;
            let best = Tls.fit(&own, None, &mut rng_from_seed(0)).unwrap().line;
            let d = sim.difference(&best, wall.line());
            let determined = d.d_alpha.abs() <= 5f64.to_radians() && d.d_r.abs() <= 0.10;
            cases.push((k, label, determined));
        }
    }
    let determined = cases.iter().filter(|c| c.2).count();
    let run = |wsac: &Wsac| {
        let mut s = Score::default();
        let (mut found_determined, mut per_wall) = (0, [0usize; 4]);
        for (k, (scan, truth, _)) in scans.iter().enumerate() {
            let map = wsac.extract(scan, &mut rng_from_seed(k as u64));
            s.add(score(&map, truth));
            let found: Vec<usize> = correspond(&map, truth)
                .into_iter()
                .flatten()
                .map(|c| c.0)
                .collect();
            for (w, &label) in glm_sim::SHORT_WALLS.iter().enumerate() {
                per_wall[w] += found.iter().filter(|&&l| l == label as usize).count();
            }
            found_determined += cases
                .iter()
                .filter(|c| c.0 == k && c.2 && found.contains(&c.1))
                .count();
        }
        (found_determined, per_wall, s)
    };
    let (found, per_wall, gated) = run(&Wsac::default());
    let ungated = Wsac::new(WsacOptions {
        common: WsacCommon {
            max_r_std: f64::INFINITY,
            ..WsacOptions::default().common
        },
        ..Default::default()
    })
    .unwrap();
    let (found_ungated, _, all) = run(&ungated);
    eprintln!(
        "20 cm walls: {} visible (scan, wall) cases, {determined} determined by their own \
         readings, WSAC finds {found} of those; lines per wall {:?} = {per_wall:?}; \
         without the max_r_std gate it finds {found_ungated}, precision {:.4} → {:.4}",
        cases.len(),
        glm_sim::SHORT_WALLS,
        gated.precision(),
        all.precision()
    );
    assert!(cases.len() >= 20, "{}", cases.len());
    assert!(per_wall.iter().all(|&f| f > 0), "{per_wall:?}");
    assert!(2 * found >= determined, "{found}/{determined}");
    assert!(found_ungated > found, "{found_ungated} vs {found}");
    assert!(
        gated.precision() > all.precision() + 0.02,
        "{} vs {}",
        gated.precision(),
        all.precision()
    );
}

/// WSAC-GE's final re-association passes (nearest refined line within the band,
/// similar refined lines merged) against the thesis's single association by the
/// largest c_ij, on 50 scans of the benchmark world with a tuning seed.
#[test]
fn ge_reassociation_passes_improve_accuracy() {
    let scans = benchmark_scans(12345, 50);
    let run = |o: WsacGeOptions| {
        let ex = WsacGe::new(o).unwrap();
        let mut s = Score::default();
        for (k, (scan, truth, _)) in scans.iter().enumerate() {
            s.add(score(
                &ex.extract(scan, &mut rng_from_seed(k as u64)),
                truth,
            ));
        }
        s
    };
    let d = WsacGeOptions::default();
    let thesis = run(WsacGeOptions {
        common: WsacCommon {
            passes: 1,
            ..d.common
        },
        ..d
    });
    let no_merge = run(WsacGeOptions {
        merge_similar: false,
        ..d
    });
    let ours = run(d);
    eprintln!(
        "mean |Δr|: 1 pass {:.2} mm, no merge {:.2} mm, default {:.2} mm; precision {:.3} → {:.3}",
        thesis.mean_dr() * 1e3,
        no_merge.mean_dr() * 1e3,
        ours.mean_dr() * 1e3,
        thesis.precision(),
        ours.precision()
    );
    assert!(ours.mean_dr() < 0.85 * thesis.mean_dr());
    assert!(ours.mean_dr() < no_merge.mean_dr());
    assert!(ours.precision() >= thesis.precision() - 0.005);
    // Fewer matched lines is expected (duplicates of one wall are merged), but not
    // many fewer (glm-eval's per-wall recall is unchanged).
    assert!(
        ours.matched as f64 >= 0.9 * thesis.matched as f64,
        "{} vs {}",
        ours.matched,
        thesis.matched
    );
}

/// The synthetic office (recessed door, pillar, stub wall) of this file's simulator.
#[test]
fn noisy_office_precision() {
    let walls = office();
    let mut rng = rng_from_seed(1234);
    let poses = office_poses(30, &mut rng);
    let (mut sw, mut sg) = (Score::default(), Score::default());
    for (k, pose) in poses.iter().enumerate() {
        let (scan, _) = simulate(&walls, pose, THESIS, &mut rng);
        let truth = walls_in_sensor(&walls, pose);
        sw.add(score(
            &Wsac::default().extract(&scan, &mut rng_from_seed(k as u64)),
            &truth,
        ));
        sg.add(score(
            &WsacGe::default().extract(&scan, &mut rng_from_seed(k as u64)),
            &truth,
        ));
    }
    eprintln!(
        "office: WSAC {:.3} ({} lines), WSAC-GE {:.3} ({} lines)",
        sw.precision(),
        sw.extracted,
        sg.precision(),
        sg.extracted
    );
    assert!(sw.extracted >= 60 && sg.extracted >= 60);
    assert!(sw.precision() >= 0.9 && sg.precision() >= 0.9);
}

/// A wall seen at grazing incidence with a two-beam opening (the beams hit a wall
/// behind it): SLD lets the gap through (≤ k_d skipped readings, < t_b apart), the
/// see-through cut splits it.
#[test]
fn wsac_cuts_where_beams_see_through_the_line() {
    let pts: Vec<glm_fit::Point2> = (0..100)
        .map(|k| {
            let th = (10.0 + 0.5 * k as f64).to_radians();
            let y = if k == 20 || k == 21 { 1.5 } else { 1.0 };
            glm_fit::Point2::new(y / th.tan(), y)
        })
        .collect();
    let scan = Scan::from_points(&pts).unwrap();
    let cut = Wsac::default().extract(&scan, &mut rng_from_seed(4));
    let whole = Wsac::new(WsacOptions {
        common: WsacCommon {
            see_through_margin: f64::INFINITY,
            ..WsacOptions::default().common
        },
        ..Default::default()
    })
    .unwrap()
    .extract(&scan, &mut rng_from_seed(4));
    assert_eq!(whole.len(), 1, "{:?}", whole.lines());
    assert_eq!(cut.len(), 2, "{:?}", cut.lines());
    for l in cut.lines() {
        assert!((l.line.r() - 1.0).abs() < 1e-9);
    }
}

/// 40 scans (thesis noise, seed 8) of a door recessed 4 cm into a wall 2 m ahead —
/// SPEC §3's "two very close parallel lines": walls 0 and 2 either side of door 1 —
/// from poses facing it, with the walls in each sensor frame.
fn recessed_door_scans() -> Vec<(Scan, Vec<(usize, glm_fit::Segment)>)> {
    let walls = vec![
        wall(0, -3.0, 2.0, -0.8, 2.0),
        wall(1, -0.8, 2.04, 0.8, 2.04),
        wall(2, 0.8, 2.0, 3.0, 2.0),
    ];
    let mut rng = rng_from_seed(8);
    (0..40)
        .map(|_| {
            let pose = Pose2::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.3..0.3),
                FRAC_PI_2,
            );
            let (scan, _) = simulate(&walls, &pose, THESIS, &mut rng);
            (scan, walls_in_sensor(&walls, &pose))
        })
        .collect()
}

/// The recessed door: with the step test WSAC reports the door as its own line in
/// most scans; without it (`step_window = 0`) the band takes the door into the wall's
/// line and one segment spans wall, door and wall.
#[test]
fn wsac_takes_a_recessed_door_off_its_wall() {
    let no_step = Wsac::new(WsacOptions {
        common: WsacCommon {
            step_window: 0,
            ..WsacOptions::default().common
        },
        ..Default::default()
    })
    .unwrap();
    let scans = recessed_door_scans();
    let trials = scans.len();
    let (mut with, mut without, mut false_lines) = (0, 0, 0);
    for (k, (scan, truth)) in scans.iter().enumerate() {
        let k = k as u64;
        let door = |m: &LineMap| correspond(m, truth).iter().flatten().any(|c| c.0 == 1);
        let m = Wsac::default().extract(scan, &mut rng_from_seed(k));
        with += door(&m) as usize;
        false_lines += correspond(&m, truth).iter().filter(|c| c.is_none()).count();
        without += door(&no_step.extract(scan, &mut rng_from_seed(k))) as usize;
    }
    eprintln!(
        "door found in {with}/{trials} scans with the step test, {without} without; {false_lines} false lines"
    );
    assert!(with * 10 >= trials * 8, "{with}/{trials}");
    assert!(with >= without + trials / 4, "{with} vs {without}");
    assert!(false_lines * 10 <= trials, "{false_lines}");
}

/// The same door for WSAC-GE: its similar-line rejection keeps the door (4 cm from
/// the wall's line) out of the map, but with the step test the door's points leave
/// the wall's line, so both walls beside it are reported as themselves instead of
/// one segment spanning wall, door and wall that matches none.
#[test]
fn wsac_ge_takes_a_recessed_door_off_its_wall() {
    let no_step = WsacGe::new(WsacGeOptions {
        common: WsacCommon {
            step_window: 0,
            ..WsacGeOptions::default().common
        },
        ..Default::default()
    })
    .unwrap();
    let scans = recessed_door_scans();
    let trials = scans.len();
    let (mut with, mut without) = ((0, 0), (0, 0));
    for (k, (scan, truth)) in scans.iter().enumerate() {
        let k = k as u64;
        let count = |m: &LineMap| {
            let c = correspond(m, truth);
            let sides = [0, 2]
                .iter()
                .filter(|&&w| c.iter().flatten().any(|c| c.0 == w))
                .count();
            (sides, c.iter().filter(|c| c.is_none()).count())
        };
        let a = count(&WsacGe::default().extract(scan, &mut rng_from_seed(k)));
        let b = count(&no_step.extract(scan, &mut rng_from_seed(k)));
        with = (with.0 + a.0, with.1 + a.1);
        without = (without.0 + b.0, without.1 + b.1);
    }
    eprintln!(
        "(side walls found, false lines) with the step test {with:?}, without {without:?} over {trials} scans"
    );
    assert!(with.0 * 10 >= 2 * trials * 9, "{with:?}");
    assert!(with.1 * 10 <= trials, "{with:?}");
    assert!(without.1 >= with.1 + trials / 4, "{with:?} vs {without:?}");
}
