//! A ring of sonars (thesis app. C.1, the robot class's sonar ring).
//!
//! `count` sonars sit on a circle of radius `radius` around the robot centre, sonar i
//! facing `offset + i·2π/count` (robot frame, counter-clockwise). Each emits a cone of
//! full width `cone`; its reading is the **first return inside the cone**: the distance
//! from the sonar to the nearest wall point inside the cone, plus `N(0, σ²)` noise,
//! clamped to `[0, max_range]`. A sonar whose cone holds no wall point closer than
//! `max_range` reads `max_range`.
//!
//! The nearest wall point inside a cone is computed exactly, not by sampling rays:
//! the cone (width < π) is the intersection of two half-planes, each wall is clipped to
//! it (an interval of the segment), and the distance to the sensor, convex along the
//! segment, is minimised over that interval. The nearest such point over all walls is
//! visible by construction (anything in front of it would be nearer and in the cone).
use crate::World;
use glm_fit::{GlmRng, Point2, Pose2};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Upper bound on the number of sonars of one ring.
pub const MAX_SONARS: usize = 1024;

/// Why a sonar ring is invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SonarError {
    /// A field is NaN, infinite or outside its valid range.
    #[error("invalid sonar field {field}: {reason}")]
    Invalid {
        /// The field name (as in the robot JSON).
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
}

/// A ring of sonars. Lengths in metres, angles in radians (robot frame).
///
/// ```
/// let ring = glm_sim::SonarRing::default();
/// assert_eq!(ring.count, 16);
/// assert!(ring.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SonarRing {
    /// Number of sonars, 1 … [`MAX_SONARS`]. Default 16 (a Pioneer-style ring).
    pub count: usize,
    /// Radius of the ring, metres (≥ 0). Default 0.2.
    pub radius: f64,
    /// Heading of sonar 0 relative to the robot heading, radians. Default 0.
    #[serde(default)]
    pub offset: f64,
    /// Full width of each cone, radians, in (0, π). Default 15°.
    pub cone: f64,
    /// Standard deviation of the range noise, metres (≥ 0). Default 0.01.
    pub sigma: f64,
    /// Maximum range, metres (> 0). Default 5.
    pub max_range: f64,
}

impl Default for SonarRing {
    fn default() -> Self {
        SonarRing {
            count: 16,
            radius: 0.2,
            offset: 0.0,
            cone: 15f64.to_radians(),
            sigma: 0.01,
            max_range: 5.0,
        }
    }
}

/// One sonar reading with its truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarReading {
    /// The reading, metres (`max_range` for no return).
    pub range: f64,
    /// The true distance of the first return inside the cone, or `None`.
    pub true_range: Option<f64>,
    /// Label of the wall of that first return, or `None`.
    pub hit: Option<u32>,
}

impl SonarRing {
    /// Checks every field: `1 ≤ count ≤ MAX_SONARS`; finite values; `radius ≥ 0`;
    /// `0 < cone < π`; `sigma ≥ 0`; `max_range > 0`.
    ///
    /// ```
    /// let ring = glm_sim::SonarRing { cone: 4.0, ..Default::default() };
    /// assert!(ring.validate().unwrap_err().to_string().contains("cone"));
    /// ```
    pub fn validate(&self) -> Result<(), SonarError> {
        let bad = |field, reason| Err(SonarError::Invalid { field, reason });
        if self.count == 0 || self.count > MAX_SONARS {
            return bad("count", "must be in 1 ..= 1024");
        }
        for (name, v) in [
            ("radius", self.radius),
            ("offset", self.offset),
            ("cone", self.cone),
            ("sigma", self.sigma),
            ("max_range", self.max_range),
        ] {
            if !v.is_finite() {
                return bad(name, "not finite");
            }
        }
        if self.radius < 0.0 {
            return bad("radius", "must be >= 0");
        }
        if !(self.cone > 0.0 && self.cone < std::f64::consts::PI) {
            return bad("cone", "must be in (0, π)");
        }
        if self.sigma < 0.0 {
            return bad("sigma", "must be >= 0");
        }
        if self.max_range <= 0.0 {
            return bad("max_range", "must be > 0");
        }
        Ok(())
    }

    /// Pose of sonar i on the robot, `robot_from_sonar` (on the ring, facing outward
    /// along its axis).
    ///
    /// ```
    /// let ring = glm_sim::SonarRing { count: 4, radius: 0.5, ..Default::default() };
    /// let p = ring.robot_from_sonar(1);
    /// assert!(p.x().abs() < 1e-12 && (p.y() - 0.5).abs() < 1e-12);
    /// ```
    pub fn robot_from_sonar(&self, i: usize) -> Pose2 {
        let a = self.offset + i as f64 * std::f64::consts::TAU / self.count as f64;
        let (s, c) = a.sin_cos();
        Pose2::new(self.radius * c, self.radius * s, a)
    }

    /// Fires every sonar from `world_from_robot` into `out` (cleared, then one reading
    /// per sonar, in order). Draws one standard normal per sonar with a return.
    pub fn fire_into(
        &self,
        world: &World,
        world_from_robot: &Pose2,
        rng: &mut GlmRng,
        out: &mut Vec<SonarReading>,
    ) {
        out.clear();
        for i in 0..self.count {
            let world_from_sonar = *world_from_robot * self.robot_from_sonar(i);
            let first = first_return(world, &world_from_sonar, self.cone)
                .filter(|(d, _)| *d < self.max_range);
            let reading = match first {
                Some((d, label)) => {
                    let z: f64 = StandardNormal.sample(rng);
                    SonarReading {
                        range: (d + self.sigma * z).clamp(0.0, self.max_range),
                        true_range: Some(d),
                        hit: Some(label),
                    }
                }
                None => SonarReading {
                    range: self.max_range,
                    true_range: None,
                    hit: None,
                },
            };
            out.push(reading);
        }
    }
}

/// The nearest wall point inside the cone of full width `cone` (< π) around the x axis
/// of `world_from_sensor`: its distance and the wall's label (ties: the wall listed
/// first), or `None` when no wall meets the cone.
///
/// ```
/// use glm_fit::{Point2, Pose2};
/// use glm_sim::{Wall, World};
/// // A wall at x = 2 from y = 0.5 to 3: outside the axis, but inside a 60° cone.
/// let w = World::new(vec![Wall::new(9, Point2::new(2.0, 0.5), Point2::new(2.0, 3.0))]).unwrap();
/// let (d, label) = glm_sim::first_return(&w, &Pose2::identity(), 60f64.to_radians()).unwrap();
/// assert_eq!(label, 9);
/// assert!((d - (4.0f64 + 0.25).sqrt()).abs() < 1e-12);
/// assert!(glm_sim::first_return(&w, &Pose2::identity(), 10f64.to_radians()).is_none());
/// ```
pub fn first_return(world: &World, world_from_sensor: &Pose2, cone: f64) -> Option<(f64, u32)> {
    let sensor_from_world = world_from_sensor.inverse();
    let (s, c) = (cone / 2.0).sin_cos();
    // Inward normals of the two half-planes bounding the cone (sensor frame):
    // left edge at +cone/2, right edge at −cone/2.
    let normals = [(s, c), (s, -c)];
    let mut best: Option<(f64, u32)> = None;
    for w in world.walls() {
        let a = sensor_from_world * w.start();
        let b = sensor_from_world * w.end();
        let Some(d) = nearest_in_cone(a, b, &normals) else {
            continue;
        };
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, w.label()));
        }
    }
    best
}

/// Distance from the origin to the nearest point of segment ab inside the cone given by
/// its half-planes `n·p ≥ 0`.
fn nearest_in_cone(a: Point2, b: Point2, normals: &[(f64, f64); 2]) -> Option<f64> {
    let e = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    // Cyrus–Beck clipping of a + t e, t ∈ [0, 1], against each half-plane.
    for &(nx, ny) in normals {
        let fa = nx * a.x + ny * a.y;
        let fe = nx * e.x + ny * e.y;
        if fe == 0.0 {
            if fa < 0.0 {
                return None;
            }
        } else {
            let t = -fa / fe;
            if fe > 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let ee = e.x * e.x + e.y * e.y;
    let foot = if ee > 0.0 {
        -(a.x * e.x + a.y * e.y) / ee
    } else {
        0.0
    };
    let t = foot.clamp(t0, t1);
    Some((a.coords + t * e).norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Wall;

    fn room() -> World {
        // A 4 m × 4 m room centred on the origin.
        let p = |x, y| Point2::new(x, y);
        World::new(vec![
            Wall::new(0, p(-2.0, -2.0), p(2.0, -2.0)),
            Wall::new(1, p(2.0, -2.0), p(2.0, 2.0)),
            Wall::new(2, p(2.0, 2.0), p(-2.0, 2.0)),
            Wall::new(3, p(-2.0, 2.0), p(-2.0, -2.0)),
        ])
        .unwrap()
    }

    #[test]
    fn a_ring_in_a_square_room_reads_the_walls() {
        let ring = SonarRing {
            count: 4,
            radius: 0.5,
            sigma: 0.0,
            ..Default::default()
        };
        let mut out = Vec::new();
        let mut rng = glm_fit::rng_from_seed(1);
        ring.fire_into(&room(), &Pose2::identity(), &mut rng, &mut out);
        let labels: Vec<_> = out.iter().map(|r| r.hit.unwrap()).collect();
        assert_eq!(labels, vec![1, 2, 3, 0]);
        for r in &out {
            assert!((r.range - 1.5).abs() < 1e-12, "{r:?}");
        }
    }

    #[test]
    fn the_first_return_is_the_nearest_point_in_the_cone_not_on_the_axis() {
        // Facing a corner at 45°: the axis meets the corner at 2√2, but the cone
        // (30° wide) holds points of both walls nearer than that.
        let pose = Pose2::new(0.0, 0.0, std::f64::consts::FRAC_PI_4);
        let cone = 30f64.to_radians();
        let (d, _) = first_return(&room(), &pose, cone).unwrap();
        // Nearest point on x = 2 inside the cone: the cone edge at 45° − 15° = 30°.
        let expected = 2.0 / 30f64.to_radians().cos();
        assert!((d - expected).abs() < 1e-12, "{d} vs {expected}");
        // Matches a dense ray sampling from above.
        let mut sampled = f64::INFINITY;
        for k in 0..=2000 {
            let a = pose.theta() - cone / 2.0 + cone * k as f64 / 2000.0;
            if let Some(h) = crate::CastRays::cast_ray(&room(), Point2::origin(), a) {
                sampled = sampled.min(h.distance);
            }
        }
        assert!(
            sampled >= d - 1e-12 && sampled - d < 1e-4,
            "{sampled} vs {d}"
        );
    }

    #[test]
    fn occluded_walls_and_out_of_range_returns() {
        let p = |x, y| Point2::new(x, y);
        let world = World::new(vec![
            Wall::new(5, p(3.0, -1.0), p(3.0, 1.0)),
            Wall::new(6, p(1.0, -0.1), p(1.0, 0.1)),
        ])
        .unwrap();
        let (d, l) = first_return(&world, &Pose2::identity(), 0.3).unwrap();
        assert_eq!((l, d), (6, 1.0));
        // Behind the sensor: nothing.
        assert!(first_return(&world, &Pose2::new(0.0, 0.0, std::f64::consts::PI), 0.3).is_none());
        let ring = SonarRing {
            count: 1,
            radius: 0.0,
            max_range: 0.5,
            ..Default::default()
        };
        let mut out = Vec::new();
        ring.fire_into(
            &world,
            &Pose2::identity(),
            &mut glm_fit::rng_from_seed(2),
            &mut out,
        );
        assert_eq!(out[0].range, 0.5);
        assert_eq!(out[0].hit, None);
    }

    #[test]
    fn invalid_rings() {
        let ok = SonarRing::default();
        for bad in [
            SonarRing { count: 0, ..ok },
            SonarRing { count: 5000, ..ok },
            SonarRing { radius: -1.0, ..ok },
            SonarRing { cone: 0.0, ..ok },
            SonarRing {
                sigma: f64::NAN,
                ..ok
            },
            SonarRing {
                max_range: 0.0,
                ..ok
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
