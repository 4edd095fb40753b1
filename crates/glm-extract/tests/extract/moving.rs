//! Moving the sensor moves the lines consistently: lines extracted from any pose,
//! mapped to the world frame with that pose, are the world's walls.
use crate::common::*;
use glm_extract::extractor;
use glm_fit::{Pose2, rng_from_seed};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
    #[test]
    fn lines_follow_the_sensor(x in 0.8f64..3.2, y in 0.8f64..3.2, theta in -3.1f64..3.1) {
        let walls = crate::polygons::square_room();
        let (g, n) = full_turn(0.5f64.to_radians());
        let pose = Pose2::new(x, y, theta);
        let (scan, labels) = cast(&walls, &pose, g, n);
        let world: Vec<_> = walls_in_sensor(&walls, &Pose2::identity());
        let local = walls_in_sensor(&walls, &pose);
        let vis = visible(&labels, 8);
        for name in BASELINES {
            let map = extractor(name).unwrap().extract(&scan, &mut rng_from_seed(3));
            // Map to the world frame with the pose, compare with the world walls.
            for (k, l) in map.lines().iter().enumerate() {
                let seg = l.segment.transformed(&pose);
                let line = pose.transform_line(&l.line);
                prop_assert!((seg.line().alpha() - line.alpha()).abs() < 1e-9 || diff(seg.line(), &line).0 < 1e-9);
                let j = correspondence(&seg, &world);
                prop_assert!(j.is_some(), "{}: line {} matches no wall", name, k);
                // World frame: the lever arm of the pose turns the small α error
                // into a larger r error, hence 5 mm.
                let (da, dr) = diff(&line, world[j.unwrap()].line());
                prop_assert!(da < 0.1f64.to_radians() && dr < 5e-3, "{}: Δα {} Δr {}", name, da, dr);
                // Sensor frame: the 0.1° / 1 mm.
                let (da, dr) = diff(&l.line, local[j.unwrap()].line());
                prop_assert!(da < 0.1f64.to_radians() && dr < 1e-3, "{}: Δα {} Δr {}", name, da, dr);
            }
            prop_assert_eq!(map.len(), vis.len(), "{}", name);
        }
    }
}
