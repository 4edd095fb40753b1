//! Degenerate scans give a valid, possibly empty, map and never panic.
use crate::common::*;
use glm_extract::{LineMap, Scan, ScanGeometry, extractor};
use glm_fit::{Point2, Pose2, rng_from_seed};

fn valid_map(name: &str, scan: &Scan, map: &LineMap) {
    for k in 0..map.len() {
        let s = map.support(k);
        assert!(s.len() >= 2, "{name}");
        assert!(s.windows(2).all(|w| w[0] < w[1]), "{name}");
        assert!(s.iter().all(|&i| scan.is_valid(i)), "{name}");
        let l = &map.lines()[k];
        assert!(
            l.line.is_finite() && l.covariance.iter().all(|c| c.is_finite()),
            "{name}"
        );
    }
    assert!(
        map.unassociated().iter().all(|&i| scan.is_valid(i)),
        "{name}"
    );
}

fn run_all(scan: &Scan) -> Vec<LineMap> {
    names_and_maps(scan).into_iter().map(|(_, m)| m).collect()
}

fn names_and_maps(scan: &Scan) -> Vec<(&'static str, LineMap)> {
    BASELINES
        .iter()
        .map(|name| {
            let map = extractor(name)
                .unwrap()
                .extract(scan, &mut rng_from_seed(1));
            valid_map(name, scan, &map);
            (*name, map)
        })
        .collect()
}

#[test]
fn empty_invalid_one_point_max_range() {
    let g = ScanGeometry::sick_lms();
    let scans = [
        Scan::new(g, vec![]).unwrap(),
        Scan::new(g, vec![f64::NAN; 361]).unwrap(),
        Scan::new(g, vec![-1.0; 361]).unwrap(),
        Scan::new(g, vec![g.range_max; 361]).unwrap(),
        Scan::new(g, vec![f64::INFINITY; 361]).unwrap(),
        Scan::new(g, vec![2.0]).unwrap(),
        Scan::from_points(&[Point2::new(1.0, 1.0)]).unwrap(),
        Scan::from_points(&[Point2::new(1.0, 1.0), Point2::new(1.0, 1.0)]).unwrap(),
    ];
    for scan in &scans {
        for map in run_all(scan) {
            assert!(map.is_empty());
        }
    }
}

#[test]
fn nan_riddled_scan() {
    let (g, n) = (ScanGeometry::sick_lms(), 361);
    let walls = crate::polygons::square_room();
    let (scan, _) = cast(&walls, &Pose2::new(1.2, 1.5, 0.3), g, n);
    let mut ranges = scan.ranges().to_vec();
    for (k, r) in ranges.iter_mut().enumerate() {
        match k % 7 {
            0 => *r = f64::NAN,
            3 => *r = f64::NEG_INFINITY,
            5 if k % 2 == 0 => *r = 0.0,
            _ => {}
        }
    }
    let riddled = Scan::new(g, ranges).unwrap();
    let truth = walls_in_sensor(&walls, &Pose2::new(1.2, 1.5, 0.3));
    for (name, map) in names_and_maps(&riddled) {
        assert!(!map.is_empty(), "{name}: the walls are still there");
        for l in map.lines() {
            assert!(
                correspondence(&l.segment, &truth).is_some(),
                "{name}: spurious line"
            );
        }
    }
}

#[test]
fn reversed_scan_gives_the_same_lines() {
    let walls = crate::polygons::square_room();
    let pose = Pose2::new(1.2, 1.5, 0.3);
    let (g, n) = (ScanGeometry::sick_lms(), 361);
    let (fwd, _) = cast(&walls, &pose, g, n);
    let rg = ScanGeometry {
        angle_min: g.angle_min + (n - 1) as f64 * g.angle_increment,
        angle_increment: -g.angle_increment,
        ..g
    };
    let mut r = fwd.ranges().to_vec();
    r.reverse();
    let rev = Scan::new(rg, r).unwrap();
    let truth = walls_in_sensor(&walls, &pose);
    for ((name, a), (_, b)) in names_and_maps(&fwd).into_iter().zip(names_and_maps(&rev)) {
        assert_eq!(a.len(), b.len(), "{name}");
        for l in b.lines() {
            let m = a.lines().iter().any(|k| {
                let (da, dr) = diff(&k.line, &l.line);
                da < 1e-5 && dr < 1e-5
            });
            assert!(m, "{name}: reversed scan line not in forward map");
            assert!(correspondence(&l.segment, &truth).is_some(), "{name}");
        }
    }
}

#[test]
fn fine_hough_over_a_far_scan_stays_bounded() {
    use glm_extract::{Extractor, HoughExtractor, HoughOptions};
    // 0.001° × 0.1 mm over a wall 2 m ahead and a reading 5 km away would need
    // 10¹⁴ cells; the accumulator covers a shorter extent instead.
    let mut ranges: Vec<f64> = (0..361)
        .map(|i| 2.0 / (-90.0 + 0.5 * i as f64).to_radians().cos())
        .map(|r| if r > 40.0 { 40.0 } else { r })
        .collect();
    ranges[3] = 5000.0;
    let g = ScanGeometry {
        range_max: 1e4,
        ..ScanGeometry::sick_lms()
    };
    let scan = Scan::new(g, ranges).unwrap();
    let ht = HoughExtractor::new(HoughOptions {
        alpha_resolution: 0.001f64.to_radians(),
        r_resolution: 1e-4,
        max_peaks: 3,
        ..Default::default()
    })
    .unwrap();
    let map = ht.extract(&scan, &mut rng_from_seed(1));
    valid_map("ht", &scan, &map);
}
