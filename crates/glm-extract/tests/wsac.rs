//! Integration tests of WSAC and WSAC-GE (SPEC §2.5–2.6, issue 5). Each topic is one
//! module under `tests/wsac/`; the shared worlds and helpers are here.
mod wsac_synth;

#[path = "wsac/benchmark.rs"]
mod benchmark;
#[path = "wsac/doors.rs"]
mod doors;
#[path = "wsac/exact.rs"]
mod exact;
#[path = "wsac/score.rs"]
mod score;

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
