//! Breakpoint detectors on analytic cases (SPEC §2.2).
use crate::common::*;
use glm_extract::{
    AbdBorges, AbdCastro, AnyBreakpoints, BreakpointDetector, KfBreakpoints, Sbd, SbdDistance,
    Scan, ScanGeometry,
};
use glm_fit::Pose2;

fn detectors() -> Vec<(&'static str, AnyBreakpoints)> {
    vec![
        ("sbd", AnyBreakpoints::Sbd(Sbd::default())),
        (
            "sbd-polar",
            AnyBreakpoints::Sbd(Sbd {
                distance: SbdDistance::Polar,
                ..Sbd::default()
            }),
        ),
        ("castro", AnyBreakpoints::Castro(AbdCastro::default())),
        ("borges", AnyBreakpoints::Borges(AbdBorges::default())),
        ("kf", AnyBreakpoints::Kalman(KfBreakpoints::default())),
    ]
}

#[test]
fn a_step_in_range_is_one_breakpoint() {
    // Two parallel walls at x = 2 and x = 3.5; the beam crossing y = 0 jumps.
    let walls = [wall(2.0, -3.0, 2.0, 0.0), wall(3.5, 0.0, 3.5, 3.0)];
    let g = ScanGeometry {
        angle_min: -0.6,
        angle_increment: 0.5f64.to_radians(),
        range_min: 0.0,
        range_max: 32.0,
    };
    let n = 140;
    let (scan, labels) = cast(&walls, &Pose2::identity(), g, n);
    let jump = labels.iter().position(|l| *l == Some(1)).unwrap();
    let mut out = Vec::new();
    for (name, d) in detectors() {
        d.breakpoints(&scan, &mut out);
        assert_eq!(out, vec![jump], "{name}");
    }
}

#[test]
fn a_smooth_wall_has_none_and_invalid_readings_are_skipped() {
    let walls = [wall(2.0, -3.0, 2.0, 3.0)];
    let (mut scan, _) = cast(&walls, &Pose2::identity(), ScanGeometry::sick_lms(), 361);
    let mut r = scan.ranges().to_vec();
    for k in (100..260).step_by(9) {
        r[k] = f64::NAN;
    }
    scan = Scan::new(*scan.geometry(), r).unwrap();
    let mut out = vec![7];
    for (name, d) in detectors() {
        // Only the middle, where the wall is seen at less than 60° incidence.
        let mid = Scan::new(
            ScanGeometry {
                angle_min: scan.angle(120),
                ..*scan.geometry()
            },
            scan.ranges()[120..241].to_vec(),
        )
        .unwrap();
        d.breakpoints(&mid, &mut out);
        assert!(out.is_empty(), "{name}: {out:?}");
    }
}

#[test]
fn borges_threshold_follows_eq_3_14() {
    let d = AbdBorges {
        lambda: 10f64.to_radians(),
        sigma_r: 0.01,
    };
    let dphi = 1f64.to_radians();
    let expect = 3.0 * dphi.sin() / (9f64.to_radians()).sin() + 0.03;
    assert!((d.d_max(3.0, dphi) - expect).abs() < 1e-12);
    // Two points just inside / outside D_max.
    let g = ScanGeometry {
        angle_min: 0.0,
        angle_increment: dphi,
        range_min: 0.0,
        range_max: 32.0,
    };
    let p0 = (3.0, 0.0);
    let mut out = Vec::new();
    for (extra, breaks) in [(-0.001, false), (0.001, true)] {
        // Second point on the beam at dphi, at distance D_max ± ε from p0: solve r.
        let target = expect + extra;
        let (c, s) = (dphi.cos(), dphi.sin());
        // |r(c, s) − p0|² = target² → r² − 2 r p0.x c + p0.x² − target² = 0.
        let b = p0.0 * c;
        let r = b + (b * b - p0.0 * p0.0 + target * target).sqrt();
        let _ = s;
        d.breakpoints(&Scan::new(g, vec![p0.0, r]).unwrap(), &mut out);
        assert_eq!(!out.is_empty(), breaks, "ε = {extra}");
    }
}

#[test]
fn castro_threshold_grows_with_range() {
    let g = ScanGeometry {
        angle_min: 0.0,
        angle_increment: 1f64.to_radians(),
        range_min: 0.0,
        range_max: 32.0,
    };
    let d = AbdCastro { k0: 0.05 };
    let k1 = (2.0 * (1.0 - 1f64.to_radians().cos())).sqrt();
    let mut out = Vec::new();
    for r in [1.0, 5.0, 20.0] {
        let t_b = 0.05 + k1 * r;
        // Same range → chord r·k1 < t_b: no break. Range step t_b + k1 r: break.
        d.breakpoints(&Scan::new(g, vec![r, r]).unwrap(), &mut out);
        assert!(out.is_empty());
        d.breakpoints(&Scan::new(g, vec![r, r + t_b + 0.01]).unwrap(), &mut out);
        assert_eq!(out, vec![1], "r = {r}");
    }
}
