//! The Mapper's local submap (issue 14): on simulated scans without odometry it maps
//! as well as the pairwise rule, and with one scan it is the pairwise rule exactly
//! whatever its other fields say.
mod common;
use common::*;
use glm_fit::{Pose2, rng_from_seed};
use glm_slam::{Mapper, MapperOptions, SubmapOptions, ate, matcher};

/// 40 poses through the room, 0.12 m and 1–5° per step.
fn trajectory() -> Vec<Pose2> {
    let mut t = vec![Pose2::new(-2.5, -1.5, 0.2)];
    for i in 1..40 {
        let turn = if i % 10 < 5 { 0.09 } else { 0.02 };
        t.push(t[i - 1] * Pose2::new(0.12, 0.0, turn));
    }
    t
}

fn run(submap: SubmapOptions) -> Mapper {
    let walls = room();
    let mut rng = rng_from_seed(21);
    let mut o = MapperOptions::default();
    o.hypotheses.submap = submap;
    let mut m = Mapper::new(matcher("glm").unwrap(), o).unwrap();
    for t in trajectory() {
        let scan = cast(&walls, t, 0.01, &mut rng);
        m.add(&scan, &lines_of(&scan), None);
    }
    m
}

#[test]
fn submap_of_three_scans_maps_the_room_without_odometry() {
    let truth = trajectory();
    for submap in [
        SubmapOptions {
            scans: 3,
            refine: false,
            ..Default::default()
        },
        SubmapOptions {
            scans: 3,
            refine: true,
            search: true,
            ..Default::default()
        },
    ] {
        let m = run(submap);
        let e = ate(m.trajectory(), &truth).unwrap();
        assert!(e < 0.01, "{submap:?}: ATE {e} m");
        assert_eq!(m.failures(), 0, "{submap:?}");
    }
}

#[test]
fn a_submap_of_one_scan_is_the_pairwise_rule() {
    let off = SubmapOptions {
        scans: 1,
        refine: false,
        fitness: false,
        search: false,
        ..Default::default()
    };
    let base = run(off);
    for (refine, fitness, search) in [(true, true, true), (false, true, false)] {
        let o = SubmapOptions {
            refine,
            fitness,
            search,
            voxel: 0.1,
            spacing: 0.5,
            ..off
        };
        assert_eq!(run(o).trajectory(), base.trajectory(), "{o:?}");
    }
    // And a submap of several scans does change the decisions' inputs.
    let on = run(SubmapOptions {
        scans: 3,
        refine: true,
        ..off
    });
    assert_ne!(on.trajectory(), base.trajectory());
}
