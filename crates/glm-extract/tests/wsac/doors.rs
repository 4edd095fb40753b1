//! Openings seen through a line, and recessed doors taken off their walls.
use super::*;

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
