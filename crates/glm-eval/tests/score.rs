//! The scorer on hand-made cases (SPEC §4).
use glm_eval::{
    BeamTruth, Dataset, LabelledWall, MethodAccumulator, Results, ScanCase, ScoreOptions, Scorer,
    run_method,
};
use glm_extract::{Extractor, LineMap, Scan, ScanGeometry};
use glm_fit::{GlmRng, Line, Point2, Pose2, Segment};
use glm_sim::{BeamFan, CastRays, Wall, World};

fn wall(label: u32, a: (f64, f64), b: (f64, f64)) -> LabelledWall {
    LabelledWall::new(
        label,
        Segment::from_endpoints(Point2::new(a.0, a.1), Point2::new(b.0, b.1)).unwrap(),
    )
    .unwrap()
}

/// A segment of line `l` between the projections of two points.
fn seg(l: Line, a: (f64, f64), b: (f64, f64)) -> Segment {
    Segment::new(l, Point2::new(a.0, a.1), Point2::new(b.0, b.1))
}

/// A square room 4 m × 4 m around the origin, walls 0..3, in the world frame.
fn room() -> Vec<LabelledWall> {
    vec![
        wall(0, (2.0, -2.0), (2.0, 2.0)),
        wall(1, (2.0, 2.0), (-2.0, 2.0)),
        wall(2, (-2.0, 2.0), (-2.0, -2.0)),
        wall(3, (-2.0, -2.0), (2.0, -2.0)),
    ]
}

/// The scan of the sensor at `world_from_sensor` among `walls`, ray-cast by glm-sim
/// (exact; its own tests check it against analytic distances), with per-beam truth:
/// every hit is case C, a beam that hits nothing reads `range_max`.
fn cast(walls: &[LabelledWall], world_from_sensor: &Pose2, g: &ScanGeometry, n: usize) -> ScanCase {
    let world = World::new(
        walls
            .iter()
            .map(|w| Wall::new(w.label(), w.segment().start(), w.segment().end()))
            .collect(),
    )
    .unwrap();
    let fan = BeamFan::new(g.angle_min, g.angle_increment, n).unwrap();
    let hits = world.cast_fan(world_from_sensor, &fan);
    let ranges = hits
        .iter()
        .map(|h| h.map_or(g.range_max, |h| h.distance))
        .collect();
    let beams = hits
        .iter()
        .map(|h| BeamTruth {
            case_c: h.is_some(),
            hit: h.map(|h| h.label),
        })
        .collect();
    let scan = Scan::new(*g, ranges).unwrap();
    ScanCase::new(scan, *world_from_sensor, beams).unwrap()
}

fn geometry() -> ScanGeometry {
    ScanGeometry {
        angle_min: -std::f64::consts::PI,
        angle_increment: 1f64.to_radians(),
        range_min: 0.0,
        range_max: 32.0,
    }
}

/// An extractor that knows the truth: one line per wall, fitted exactly to the wall in
/// the sensor frame and spanning the readings that hit it.
struct Oracle {
    walls: Vec<LabelledWall>,
    poses: Vec<Pose2>,
    shift: f64,
}

impl Extractor for Oracle {
    fn name(&self) -> &str {
        "oracle"
    }
    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        out.clear();
        // Identify the pose by the scan's first range (the test poses differ there).
        let pose = self
            .poses
            .iter()
            .find(|p| {
                let c = cast(&self.walls, p, scan.geometry(), scan.len());
                c.scan().ranges() == scan.ranges()
            })
            .copied()
            .unwrap_or_default();
        let inv = pose.inverse();
        for w in &self.walls {
            let s = w.segment().transformed(&inv);
            let line = Line::new(s.line().alpha(), s.line().r() + self.shift);
            let idx: Vec<usize> = scan
                .valid_indices()
                .iter()
                .copied()
                .filter(|&i| s.line().distance(&scan.point(i)) < 1e-9)
                .filter(|&i| {
                    let t = s.line().coordinate(&scan.point(i));
                    let (a, b) = s.interval_on(s.line());
                    t >= a - 1e-9 && t <= b + 1e-9
                })
                .collect();
            if idx.len() >= 2 {
                let _ = out.push(scan, line, glm_fit::Matrix2::zeros(), idx);
            }
        }
        out.finish(scan);
    }
}

fn dataset(poses: &[Pose2]) -> Dataset {
    let walls = room();
    let g = geometry();
    let cases = poses.iter().map(|p| cast(&walls, p, &g, 360)).collect();
    Dataset::new("room", walls, cases, Default::default(), Default::default()).unwrap()
}

#[test]
fn perfect_extractor_scores_one() {
    let poses = [Pose2::new(0.3, -0.2, 0.4), Pose2::new(-0.5, 0.7, -2.0)];
    let d = dataset(&poses);
    for c in d.cases() {
        assert_eq!(c.visible(), &[0, 1, 2, 3]);
    }
    let oracle = Oracle {
        walls: room(),
        poses: poses.to_vec(),
        shift: 0.0,
    };
    let r = run_method(&oracle, &d, 5, &|| {}).result;
    assert_eq!(r.lines_total, 8);
    assert_eq!(r.lines_associated, 8);
    assert_eq!(r.assertiveness, 1.0);
    assert_eq!(r.recall, 1.0);
    assert_eq!(r.f1, 1.0);
    assert!(r.mean_abs_dr_mm.unwrap() < 1e-9);
    assert!(r.mean_abs_da_deg.unwrap() < 1e-9);
    assert!(r.per_wall.iter().all(|w| w.found == 2));
}

#[test]
fn shifted_line_has_delta_r_of_the_shift() {
    let poses = [Pose2::new(0.3, -0.2, 0.4)];
    let d = dataset(&poses);
    let oracle = Oracle {
        walls: room(),
        poses: poses.to_vec(),
        shift: 0.007,
    };
    let run = run_method(&oracle, &d, 5, &|| {});
    let r = run.result;
    assert_eq!(r.lines_associated, 4);
    assert!(
        (r.mean_abs_dr_mm.unwrap() - 7.0).abs() < 1e-9,
        "{:?}",
        r.mean_abs_dr_mm
    );
    for m in &run.scans[0].matches {
        assert!((m.d_r - 0.007).abs() < 1e-12, "{}", m.d_r);
        assert!(m.d_alpha.abs() < 1e-12);
    }
    // Signed: all four shifts are the same sign, so σ_Δr is 0.
    assert!(r.sigma_dr_cm.unwrap() < 1e-9);
}

#[test]
fn shift_beyond_threshold_is_not_associated() {
    let walls = vec![wall(0, (2.0, -1.0), (2.0, 1.0))];
    let s = Scorer::new(walls.clone(), ScoreOptions::default()).unwrap();
    let l = Line::new(0.0, 2.11);
    assert!(
        s.correspond(&walls, &seg(l, (2.11, -0.5), (2.11, 0.5)))
            .is_none()
    );
    let l = Line::new(0.0, 2.09);
    assert!(
        s.correspond(&walls, &seg(l, (2.09, -0.5), (2.09, 0.5)))
            .is_some()
    );
    // Angle threshold: 6° off is rejected, 4° accepted.
    for (deg, ok) in [(6.0f64, false), (4.0, true)] {
        let l = Line::new(deg.to_radians(), 2.0 * deg.to_radians().cos());
        let sg = seg(l, (2.0, -0.3), (2.0, 0.3));
        assert_eq!(s.correspond(&walls, &sg).is_some(), ok, "{deg}°");
    }
    // Thresholds are options.
    let loose = Scorer::new(
        walls.clone(),
        ScoreOptions {
            max_d_r: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    let l = Line::new(0.0, 2.11);
    assert!(
        loose
            .correspond(&walls, &seg(l, (2.11, -0.5), (2.11, 0.5)))
            .is_some()
    );
}

#[test]
fn line_across_a_wall_gap_is_not_associated() {
    // Two collinear walls with a 0.8 m door gap between y = 1 and y = 1.8.
    let walls = vec![
        wall(0, (2.0, 0.0), (2.0, 1.0)),
        wall(1, (2.0, 1.8), (2.0, 2.8)),
    ];
    let s = Scorer::new(walls.clone(), ScoreOptions::default()).unwrap();
    let l = Line::new(0.0, 2.0);
    // From y = 0.5 to y = 2.3: 0.5 m on each wall, 1.8 m long → 28 % each.
    assert!(
        s.correspond(&walls, &seg(l, (2.0, 0.5), (2.0, 2.3)))
            .is_none()
    );
    // Wholly inside the gap.
    assert!(
        s.correspond(&walls, &seg(l, (2.0, 1.1), (2.0, 1.7)))
            .is_none()
    );
    // Past the end of a wall by less than half its length: still that wall.
    let c = s
        .correspond(&walls, &seg(l, (2.0, 0.4), (2.0, 1.3)))
        .unwrap();
    assert_eq!(c.0, 0);
}

#[test]
fn collinear_walls_get_the_label_by_overlap() {
    let walls = vec![
        wall(4, (2.0, 0.0), (2.0, 1.0)),
        wall(9, (2.0, 1.8), (2.0, 2.8)),
    ];
    let s = Scorer::new(walls.clone(), ScoreOptions::default()).unwrap();
    let l = Line::new(0.0, 2.002);
    assert_eq!(
        s.correspond(&walls, &seg(l, (2.0, 0.2), (2.0, 0.8)))
            .unwrap()
            .0,
        4
    );
    assert_eq!(
        s.correspond(&walls, &seg(l, (2.0, 2.0), (2.0, 2.6)))
            .unwrap()
            .0,
        9
    );
    // Reversed endpoint order does not matter.
    assert_eq!(
        s.correspond(&walls, &seg(l, (2.0, 2.6), (2.0, 2.0)))
            .unwrap()
            .0,
        9
    );
}

#[test]
fn closest_of_two_parallel_walls_wins() {
    // A door recessed 4 cm from its wall: two close parallel lines, overlapping extent.
    let walls = vec![
        wall(0, (2.0, -1.0), (2.0, 1.0)),
        wall(1, (2.04, -0.4), (2.04, 0.4)),
    ];
    let s = Scorer::new(walls.clone(), ScoreOptions::default()).unwrap();
    let l = Line::new(0.0, 2.035);
    assert_eq!(
        s.correspond(&walls, &seg(l, (2.035, -0.3), (2.035, 0.3)))
            .unwrap()
            .0,
        1
    );
    let l = Line::new(0.0, 2.005);
    assert_eq!(
        s.correspond(&walls, &seg(l, (2.005, -0.3), (2.005, 0.3)))
            .unwrap()
            .0,
        0
    );
}

#[test]
fn sensor_frame_is_used() {
    // The wall x = 3 (world) seen from (1, 0) heading +90°: in the sensor frame it is
    // the line y = −2, i.e. α = −90°, r = 2.
    let walls = vec![wall(0, (3.0, -1.0), (3.0, 1.0))];
    let s = Scorer::new(walls, ScoreOptions::default()).unwrap();
    let pose = Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
    let in_sensor = s.walls_in_sensor(&pose);
    let l = Line::new(-std::f64::consts::FRAC_PI_2, 2.0);
    let c = s
        .correspond(&in_sensor, &seg(l, (-0.5, -2.0), (0.5, -2.0)))
        .unwrap();
    assert_eq!(c.0, 0);
    assert!(c.1.d_r.abs() < 1e-12 && c.1.d_alpha.abs() < 1e-12);
    // The same line in the world frame's numbers does not match.
    let wrong = Line::new(0.0, 3.0);
    assert!(
        s.correspond(&in_sensor, &seg(wrong, (3.0, -0.5), (3.0, 0.5)))
            .is_none()
    );
}

#[test]
fn visibility_needs_enough_case_c_readings_over_enough_length() {
    let walls = vec![wall(0, (2.0, -5.0), (2.0, 5.0))];
    // 10 beams at 0.5°: span 2·tan(2.25°)·... ≈ 0.157 m < 0.20 → not visible.
    let angles: Vec<f64> = (0..10).map(|k| (k as f64 * 0.5).to_radians()).collect();
    let beams = vec![
        BeamTruth {
            case_c: true,
            hit: Some(0)
        };
        10
    ];
    let v = glm_eval::visible_walls(&walls, &angles, &beams, &Default::default()).unwrap();
    assert!(v.is_empty());
    // 12 beams at 1°: span ≈ 0.39 m → visible.
    let angles: Vec<f64> = (0..12).map(|k| (k as f64).to_radians()).collect();
    let mut beams = vec![
        BeamTruth {
            case_c: true,
            hit: Some(0)
        };
        12
    ];
    let v = glm_eval::visible_walls(&walls, &angles, &beams, &Default::default()).unwrap();
    assert_eq!(v, vec![0]);
    // Only 9 of them case C → not visible.
    for b in beams.iter_mut().take(3) {
        b.case_c = false;
    }
    let v = glm_eval::visible_walls(&walls, &angles, &beams, &Default::default()).unwrap();
    assert!(v.is_empty());
}

#[test]
fn accumulator_statistics() {
    use glm_eval::{Correspondence, ScanScore};
    let mut acc = MethodAccumulator::new("m", &[0, 1]);
    let c = |label, d_r: f64, d_alpha: f64| Correspondence {
        line: 0,
        label,
        d_r,
        d_alpha,
        similarity: 1.0,
    };
    acc.add(
        &ScanScore {
            lines: 3,
            matches: vec![c(0, 0.01, 0.0), c(1, -0.01, 0.002)],
            visible: 2,
            detected: 2,
            map_lines: 1,
        },
        0.001,
    );
    acc.add(
        &ScanScore {
            lines: 1,
            matches: vec![],
            visible: 2,
            detected: 0,
            map_lines: 0,
        },
        0.003,
    );
    let r = acc.finish();
    assert_eq!(r.lines_total, 4);
    assert_eq!(r.segments_associated, 2);
    assert_eq!(r.lines_associated, 1);
    assert_eq!(r.assertiveness, 0.5);
    assert_eq!(r.recall, 0.5);
    assert!((r.f1 - 0.5).abs() < 1e-12);
    assert!((r.mean_abs_dr_mm.unwrap() - 10.0).abs() < 1e-9);
    // Sample sd of {+1, −1} cm = √2 cm.
    assert!((r.sigma_dr_cm.unwrap() - 2f64.sqrt()).abs() < 1e-9);
    assert!((r.mean_ms - 2.0).abs() < 1e-9 && (r.median_ms - 2.0).abs() < 1e-9);
    assert!((r.max_ms - 3.0).abs() < 1e-9);
    assert_eq!(r.per_wall[1].found, 1);
    assert!((r.per_wall[1].mean_abs_da_deg.unwrap() - 0.002f64.to_degrees()).abs() < 1e-9);
}

#[test]
fn results_json_round_trip_and_schema() {
    let poses = [Pose2::new(0.3, -0.2, 0.4)];
    let d = dataset(&poses);
    let oracle = Oracle {
        walls: room(),
        poses: poses.to_vec(),
        shift: 0.003,
    };
    let r = run_method(&oracle, &d, 5, &|| {}).result;
    let results = Results {
        seed: 5,
        scans: 1,
        world: "room".into(),
        methods: vec![r],
    };
    let text = results.to_json().unwrap();
    assert_eq!(Results::from_json(&text).unwrap(), results);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&v), ["methods", "scans", "seed", "world"]);
    let m = &v["methods"][0];
    let mut want = vec![
        "name",
        "mean_ms",
        "median_ms",
        "max_ms",
        "lines_total",
        "lines_associated",
        "segments_associated",
        "assertiveness",
        "recall",
        "f1",
        "mean_abs_dr_mm",
        "mean_abs_da_deg",
        "sigma_dr_cm",
        "sigma_da_deg",
        "per_wall",
    ];
    want.sort();
    assert_eq!(keys(m), want);
    let mut wk = vec!["label", "found", "mean_abs_dr_mm", "mean_abs_da_deg"];
    wk.sort();
    assert_eq!(keys(&m["per_wall"][0]), wk);
    for f in ["assertiveness", "recall", "f1"] {
        let x = m[f].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&x), "{f} = {x}");
    }
    // Unknown fields inside a method are rejected; a top-level "slam" is ignored.
    let bad = text.replacen("\"name\"", "\"extra\": 1, \"name\"", 1);
    assert!(Results::from_json(&bad).is_err());
    let with_slam = text.replacen("\"seed\"", "\"slam\": [], \"seed\"", 1);
    assert_eq!(Results::from_json(&with_slam).unwrap(), results);
}

#[test]
fn run_is_deterministic_and_independent_of_threads() {
    let poses = [
        Pose2::new(0.3, -0.2, 0.4),
        Pose2::new(-0.5, 0.7, -2.0),
        Pose2::new(0.1, 0.1, 1.0),
    ];
    let d = dataset(&poses);
    let oracle = Oracle {
        walls: room(),
        poses: poses.to_vec(),
        shift: 0.001,
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut a = one.install(|| run_method(&oracle, &d, 9, &|| {}).result);
    let mut b = two.install(|| run_method(&oracle, &d, 9, &|| {}).result);
    for r in [&mut a, &mut b] {
        r.mean_ms = 0.0;
        r.median_ms = 0.0;
        r.max_ms = 0.0;
    }
    assert_eq!(a, b);
}

#[test]
fn targets_table_reports_each_goal() {
    let m = |name: &str, dr: f64, da: f64, a: f64| {
        let mut r = MethodAccumulator::new(name, &[]).finish();
        r.mean_abs_dr_mm = Some(dr);
        r.mean_abs_da_deg = Some(da);
        r.assertiveness = a;
        r
    };
    let results = Results {
        seed: 7,
        scans: 1,
        world: "w".into(),
        methods: vec![
            m("smsm", 6.0, 0.3, 0.9),
            m("wsac", 5.0, 0.1, 0.995),
            m("wsac-ge", 4.5, 0.12, 0.95),
        ],
    };
    let t = glm_eval::report::targets_table(&results);
    assert_eq!(t.rows.len(), 11);
    let met = |goal: &str| t.rows.iter().find(|r| r[0].starts_with(goal)).unwrap()[2].clone();
    assert_eq!(met("WSAC-GE, GLM mean abs Δr ≤"), "no");
    assert_eq!(met("WSAC-GE, GLM mean abs Δα"), "yes");
    assert_eq!(met("WSAC, GLM assertiveness ≥"), "yes");
    assert_eq!(met("WSAC-GE, GLM assertiveness >"), "yes");
    // Best of all methods (one seed: sd 0): |Δr| 4.5 < 5.0 yes, |Δα| 0.12 > 0.1 no.
    assert_eq!(met("WSAC-GE, GLM lowest mean abs Δr"), "yes");
    assert_eq!(met("WSAC-GE, GLM lowest mean abs Δα"), "no");
    assert_eq!(met("WSAC-GE, GLM best F1"), "no");
}

#[test]
fn figures_pick_the_differing_scan_and_zoom_on_a_wall() {
    use glm_eval::figures::{fig_5_3, pick_scan, scan_figure, zoom_box};
    let poses = [Pose2::new(0.3, -0.2, 0.4), Pose2::new(-0.5, 0.7, -2.0)];
    let d = dataset(&poses);
    let oracle = Oracle {
        walls: room(),
        poses: poses.to_vec(),
        shift: 0.0,
    };
    struct Nothing;
    impl Extractor for Nothing {
        fn name(&self) -> &str {
            "nothing"
        }
        fn extract_into(&self, _: &Scan, _: &mut GlmRng, out: &mut LineMap) {
            out.clear();
        }
    }
    let a = run_method(&oracle, &d, 1, &|| {});
    let b = run_method(&Nothing, &d, 1, &|| {});
    let i = pick_scan(&[&a, &b]).unwrap();
    assert!(i < 2);
    let full = glm_eval::extract_case(&oracle, &d, 1, i).unwrap();
    let empty = LineMap::new();
    let z = zoom_box(&d, i, &[&full, &empty]).expect("the maps differ");
    assert!(z.x1 - z.x0 >= 1.0 && z.x1 - z.x0 <= 3.0 + 1e-9);
    // Identical maps: nothing to zoom on.
    assert!(zoom_box(&d, i, &[&full, &full]).is_none());
    // Many panels never panic and every panel is titled.
    let maps: Vec<(String, &LineMap)> = (0..30).map(|k| (format!("m{k}"), &full)).collect();
    let svg = scan_figure(&d, i, &maps, z, "many");
    assert!(svg.contains("m29") && svg.ends_with("</svg>\n"));
    let results = Results {
        seed: 1,
        scans: 2,
        world: "room".into(),
        methods: vec![a.result.clone()],
    };
    let figs = fig_5_3(
        &d,
        &results,
        i,
        &[("A".into(), &full), ("B".into(), &empty)],
    );
    assert_eq!(figs.len(), 3);
    assert!(
        figs.iter()
            .all(|f| f.file.starts_with("eval-") && f.svg.starts_with("<svg"))
    );
}

#[test]
fn a_panicking_extractor_is_caught_and_reported() {
    struct Flaky;
    impl Extractor for Flaky {
        fn name(&self) -> &str {
            "flaky"
        }
        fn extract_into(&self, scan: &Scan, _: &mut GlmRng, out: &mut LineMap) {
            out.clear();
            if scan.range(0) > 0.0 {
                panic!("flaky extractor");
            }
        }
    }
    let poses = [Pose2::new(0.3, -0.2, 0.4), Pose2::new(-0.5, 0.7, -2.0)];
    let d = dataset(&poses);
    let r = run_method(&Flaky, &d, 1, &|| {});
    assert_eq!(r.panicked, vec![0, 1]);
    assert_eq!(r.result.lines_total, 0);
    assert_eq!(r.result.recall, 0.0);
}

/// Short walls (≤ 25 cm): seen with ≥ 5 case-C readings, determined by the exact fit
/// of those readings, found by the oracle and not by an extractor that finds nothing.
#[test]
fn short_walls_count_seen_determined_and_found() {
    let mut walls = room();
    walls.push(wall(4, (1.0, -0.1), (1.0, 0.1)));
    let g = geometry();
    let poses = [Pose2::identity(), Pose2::new(0.0, 0.0, 0.02)];
    let cases = poses.iter().map(|p| cast(&walls, p, &g, 360)).collect();
    let d = Dataset::new(
        "pillar",
        walls.clone(),
        cases,
        Default::default(),
        Default::default(),
    )
    .unwrap();
    struct Nothing;
    impl Extractor for Nothing {
        fn name(&self) -> &str {
            "nothing"
        }
        fn extract_into(&self, _: &Scan, _: &mut GlmRng, out: &mut LineMap) {
            out.clear();
        }
    }
    let oracle = Oracle {
        walls,
        poses: poses.to_vec(),
        shift: 0.0,
    };
    let runs = [
        run_method(&oracle, &d, 1, &|| {}),
        run_method(&Nothing, &d, 1, &|| {}),
    ];
    let mut total = glm_eval::short_walls(&d, &runs);
    assert_eq!(total.len(), 1, "only the 20 cm wall is short");
    let s = &total[0];
    assert_eq!((s.label, s.seen, s.determined), (4, 2, 2));
    assert_eq!(
        (s.methods[0].found_seen, s.methods[0].found_determined),
        (2, 2)
    );
    assert_eq!(
        (s.methods[1].found_seen, s.methods[1].found_determined),
        (0, 0)
    );
    glm_eval::add_short_walls(&mut total, glm_eval::short_walls(&d, &runs));
    assert_eq!((total[0].seen, total[0].methods[0].found_seen), (4, 4));
}
