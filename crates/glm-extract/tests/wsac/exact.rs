//! Noise-free worlds recovered exactly, full-turn seams, determinism, degenerate
//! scans, invalid options and the registry names.
use super::*;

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
