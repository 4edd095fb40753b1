//! The world: labelled wall segments and exact ray casting (SPEC §3, thesis app. C.1).
//!
//! A [`World`] is a set of [`Wall`]s, each a line segment with a label. Ray casting is
//! exact segment intersection: a beam from `origin` along the unit direction `d` hits
//! the wall `p0 + s (p1 − p0)`, `s ∈ [0, 1]`, at distance `t ≥ 0` when
//! `origin + t d` lies on it; the nearest hit over all walls wins (ties go to the wall
//! listed first).
//!
//! Conventions:
//! - Endpoints are inclusive (a beam grazing a wall's endpoint hits it, with a
//!   parametric tolerance of 1e-12, so beams through shared corners never leak).
//! - A beam parallel to a wall does not hit it, unless it runs along the wall's own
//!   line, in which case it hits the nearest point of the wall ahead of the origin.
//! - A beam starting on a wall hits it at distance 0.
use crate::{CastRays, WorldError};
use glm_fit::{Line, Point2, Pose2, Segment};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Parametric tolerance at wall endpoints.
const ENDPOINT_EPS: f64 = 1e-12;

/// A labelled wall: a line segment between two points, in metres.
///
/// ```
/// use glm_fit::Point2;
/// use glm_sim::Wall;
/// let w = Wall::new(3, Point2::new(0.0, 0.0), Point2::new(0.0, 2.0)).with_name("west");
/// assert_eq!(w.label(), 3);
/// assert_eq!(w.name(), Some("west"));
/// assert!((w.length() - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    label: u32,
    start: Point2,
    end: Point2,
    name: Option<String>,
}

impl Wall {
    /// A wall with a label and two endpoints (metres). Validity (finite, non-zero
    /// length) is checked when the wall is put into a [`World`].
    pub fn new(label: u32, start: Point2, end: Point2) -> Wall {
        Wall {
            label,
            start,
            end,
            name: None,
        }
    }

    /// The same wall with a descriptive name.
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// let w = glm_sim::Wall::new(0, Point2::origin(), Point2::new(1.0, 0.0)).with_name("door");
    /// assert_eq!(w.name(), Some("door"));
    /// ```
    pub fn with_name(mut self, name: impl Into<String>) -> Wall {
        self.name = Some(name.into());
        self
    }

    /// The wall's label (its identity for scoring).
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// assert_eq!(glm_sim::Wall::new(7, Point2::origin(), Point2::new(1.0, 0.0)).label(), 7);
    /// ```
    pub fn label(&self) -> u32 {
        self.label
    }

    /// First endpoint (metres, world frame).
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// let w = glm_sim::Wall::new(0, Point2::new(1.0, 2.0), Point2::new(3.0, 2.0));
    /// assert_eq!(w.start(), Point2::new(1.0, 2.0));
    /// ```
    pub fn start(&self) -> Point2 {
        self.start
    }

    /// Second endpoint (metres, world frame).
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// let w = glm_sim::Wall::new(0, Point2::new(1.0, 2.0), Point2::new(3.0, 2.0));
    /// assert_eq!(w.end(), Point2::new(3.0, 2.0));
    /// ```
    pub fn end(&self) -> Point2 {
        self.end
    }

    /// The optional descriptive name.
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// assert_eq!(glm_sim::Wall::new(0, Point2::origin(), Point2::new(1.0, 0.0)).name(), None);
    /// ```
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// Length in metres.
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// let w = glm_sim::Wall::new(0, Point2::origin(), Point2::new(3.0, 4.0));
    /// assert!((w.length() - 5.0).abs() < 1e-12);
    /// ```
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }

    /// The wall as a [`Segment`] (world frame), or `None` for a degenerate wall.
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// let w = glm_sim::Wall::new(0, Point2::new(0.0, 1.0), Point2::new(2.0, 1.0));
    /// let s = w.segment().unwrap();
    /// assert!((s.line().r() - 1.0).abs() < 1e-12);
    /// ```
    pub fn segment(&self) -> Option<Segment> {
        Segment::from_endpoints(self.start, self.end).ok()
    }

    /// The wall's supporting line in polar form (world frame), or `None` for a
    /// degenerate wall. Transform it with `robot_from_world.transform_line(&line)`.
    ///
    /// ```
    /// # use glm_fit::Point2;
    /// let w = glm_sim::Wall::new(0, Point2::new(2.0, -1.0), Point2::new(2.0, 1.0));
    /// let l = w.line().unwrap();
    /// assert!(l.alpha().abs() < 1e-12 && (l.r() - 2.0).abs() < 1e-12);
    /// ```
    pub fn line(&self) -> Option<Line> {
        Line::through_points(self.start, self.end).ok()
    }

    /// Distance along the ray `origin + t·direction` (direction of unit length) to
    /// this wall, or `None` when the ray misses it (see the module conventions).
    ///
    /// ```
    /// use glm_fit::{Point2, Vector2};
    /// let w = glm_sim::Wall::new(0, Point2::new(2.0, -1.0), Point2::new(2.0, 1.0));
    /// let t = w.intersect(Point2::origin(), Vector2::new(1.0, 0.0)).unwrap();
    /// assert!((t - 2.0).abs() < 1e-12);
    /// assert!(w.intersect(Point2::origin(), Vector2::new(-1.0, 0.0)).is_none());
    /// ```
    pub fn intersect(&self, origin: Point2, direction: glm_fit::Vector2) -> Option<f64> {
        SegData::of(self).intersect(origin.x, origin.y, direction.x, direction.y)
    }
}

/// atan2 to within 1e-5 rad (a degree-11 odd minimax polynomial for atan on
/// [−1, 1], with octant reduction), in (−π, π]. Used only to bound the beams a wall
/// can meet; the hits themselves are exact.
#[inline]
fn fast_atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let ax = x.abs();
    let ay = y.abs();
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let swap = ay > ax;
    let z = if swap { ax / ay } else { ay / ax };
    let z2 = z * z;
    let mut a = z
        * (0.999_977_26
            + z2 * (-0.332_623_47
                + z2 * (0.193_543_46
                    + z2 * (-0.116_432_87 + z2 * (0.052_653_32 + z2 * -0.011_721_20)))));
    if swap {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 { -a } else { a }
}

/// Precomputed data of one wall for ray casting.
#[derive(Debug, Clone, Copy)]
struct SegData {
    px: f64,
    py: f64,
    ex: f64,
    ey: f64,
    len: f64,
}

impl SegData {
    fn of(w: &Wall) -> SegData {
        let ex = w.end.x - w.start.x;
        let ey = w.end.y - w.start.y;
        SegData {
            px: w.start.x,
            py: w.start.y,
            ex,
            ey,
            len: ex.hypot(ey),
        }
    }

    /// Exact intersection distance of the ray (ox, oy) + t (dx, dy), |d| = 1.
    #[inline]
    fn intersect(&self, ox: f64, oy: f64, dx: f64, dy: f64) -> Option<f64> {
        let wx = self.px - ox;
        let wy = self.py - oy;
        let denom = dx * self.ey - dy * self.ex;
        if denom.abs() > 1e-12 * self.len {
            let inv = 1.0 / denom;
            let t = (wx * self.ey - wy * self.ex) * inv;
            let s = (wx * dy - wy * dx) * inv;
            if t >= 0.0 && (-ENDPOINT_EPS..=1.0 + ENDPOINT_EPS).contains(&s) {
                Some(t)
            } else {
                None
            }
        } else {
            // Parallel: a hit only when the beam runs along the wall's own line.
            let off = wx * dy - wy * dx;
            if off.abs() > 1e-9 {
                return None;
            }
            let t0 = wx * dx + wy * dy;
            let t1 = t0 + self.ex * dx + self.ey * dy;
            let far = t0.max(t1);
            if far < 0.0 {
                None
            } else {
                Some(t0.min(t1).max(0.0))
            }
        }
    }
}

/// The nearest wall a beam hits.
///
/// ```
/// use glm_fit::Point2;
/// use glm_sim::{CastRays, Wall, World};
/// let world = World::new(vec![Wall::new(4, Point2::new(3.0, -1.0), Point2::new(3.0, 1.0))]).unwrap();
/// let hit = world.cast_ray(Point2::origin(), 0.0).unwrap();
/// assert_eq!(hit.label, 4);
/// assert_eq!(hit.wall, 0);
/// assert!((hit.distance - 3.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance from the beam origin to the hit point, metres.
    pub distance: f64,
    /// Label of the wall hit.
    pub label: u32,
    /// Index of the wall hit in [`World::walls`].
    pub wall: usize,
}

/// A set of labelled walls with unique labels, every wall finite and of non-zero
/// length, at least one wall.
///
/// ```
/// use glm_fit::Point2;
/// use glm_sim::World;
/// let world = World::from_json(r#"{"walls": [{"label": 0, "x0": 0, "y0": 0, "x1": 4, "y1": 0, "name": "south"}]}"#).unwrap();
/// assert_eq!(world.walls().len(), 1);
/// assert_eq!(world.wall_by_label(0).unwrap().name(), Some("south"));
/// assert!(World::from_json(r#"{"walls": []}"#).is_err());
/// ```
#[derive(Debug, Clone)]
pub struct World {
    walls: Vec<Wall>,
    segs: Vec<SegData>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorldFile {
    walls: Vec<WallRecord>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WallRecord {
    label: u32,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
}

impl World {
    /// A world from its walls, validated: no walls → [`WorldError::Empty`]; a NaN or
    /// infinite coordinate → [`WorldError::NonFinite`]; coincident endpoints →
    /// [`WorldError::ZeroLength`]; a repeated label → [`WorldError::DuplicateLabel`].
    ///
    /// ```
    /// use glm_fit::Point2;
    /// use glm_sim::{Wall, World, WorldError};
    /// let p = Point2::new(1.0, 1.0);
    /// assert_eq!(World::new(vec![Wall::new(5, p, p)]).unwrap_err(), WorldError::ZeroLength { label: 5 });
    /// ```
    pub fn new(walls: Vec<Wall>) -> Result<World, WorldError> {
        if walls.is_empty() {
            return Err(WorldError::Empty);
        }
        let mut labels = std::collections::BTreeSet::new();
        for w in &walls {
            let finite = [w.start.x, w.start.y, w.end.x, w.end.y]
                .iter()
                .all(|v| v.is_finite());
            if !finite {
                return Err(WorldError::NonFinite { label: w.label });
            }
            if w.start == w.end {
                return Err(WorldError::ZeroLength { label: w.label });
            }
            if !labels.insert(w.label) {
                return Err(WorldError::DuplicateLabel { label: w.label });
            }
        }
        let segs = walls.iter().map(SegData::of).collect();
        Ok(World { walls, segs })
    }

    /// Parses a world file: `{"walls": [{"label", "x0", "y0", "x1", "y1", "name"?}]}`
    /// (metres). JSON cannot carry NaN; a coordinate given as a string or `null` is a
    /// JSON error.
    pub fn from_json(text: &str) -> Result<World, WorldError> {
        let file: WorldFile =
            serde_json::from_str(text).map_err(|e| WorldError::Json(e.to_string()))?;
        World::new(
            file.walls
                .into_iter()
                .map(|r| {
                    let w = Wall::new(r.label, Point2::new(r.x0, r.y0), Point2::new(r.x1, r.y1));
                    match r.name {
                        Some(n) => w.with_name(n),
                        None => w,
                    }
                })
                .collect(),
        )
    }

    /// The world as a pretty-printed world file (parsed back by [`World::from_json`]).
    ///
    /// ```
    /// let world = glm_sim::benchmark().world;
    /// let again = glm_sim::World::from_json(&world.to_json()).unwrap();
    /// assert_eq!(again.walls(), world.walls());
    /// ```
    pub fn to_json(&self) -> String {
        let file = WorldFile {
            walls: self
                .walls
                .iter()
                .map(|w| WallRecord {
                    label: w.label,
                    x0: w.start.x,
                    y0: w.start.y,
                    x1: w.end.x,
                    y1: w.end.y,
                    name: w.name.clone(),
                })
                .collect(),
        };
        let mut s = serde_json::to_string_pretty(&file).unwrap_or_default();
        s.push('\n');
        s
    }

    /// The walls, in file order.
    ///
    /// ```
    /// assert_eq!(glm_sim::benchmark().world.walls().len(), 29);
    /// ```
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// The wall with a given label.
    ///
    /// ```
    /// let world = glm_sim::benchmark().world;
    /// assert!((world.wall_by_label(2).unwrap().length() - 0.2).abs() < 1e-9);
    /// assert!(world.wall_by_label(99).is_none());
    /// ```
    pub fn wall_by_label(&self, label: u32) -> Option<&Wall> {
        self.walls.iter().find(|w| w.label == label)
    }

    /// The axis-aligned bounding box `(min, max)` of all wall endpoints.
    ///
    /// ```
    /// let (lo, hi) = glm_sim::benchmark().world.bounds();
    /// assert!(lo.x < hi.x && lo.y < hi.y);
    /// ```
    pub fn bounds(&self) -> (Point2, Point2) {
        let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for w in &self.walls {
            for p in [w.start, w.end] {
                lo.x = lo.x.min(p.x);
                lo.y = lo.y.min(p.y);
                hi.x = hi.x.max(p.x);
                hi.y = hi.y.max(p.y);
            }
        }
        (lo, hi)
    }

    /// Casts every beam of a fan by testing every wall (the reference for
    /// [`CastRays::cast_fan_into`], which gives the same answer faster).
    ///
    /// ```
    /// use glm_fit::Pose2;
    /// use glm_sim::{BeamFan, CastRays};
    /// let world = glm_sim::benchmark().world;
    /// let fan = BeamFan::new(-1.5, 0.01, 301).unwrap();
    /// let pose = Pose2::new(3.0, 5.0, 0.3);
    /// let mut fast = Vec::new();
    /// let mut slow = Vec::new();
    /// world.cast_fan_into(&pose, &fan, &mut fast);
    /// world.cast_fan_exhaustive_into(&pose, &fan, &mut slow);
    /// assert_eq!(fast, slow);
    /// ```
    pub fn cast_fan_exhaustive_into(
        &self,
        world_from_robot: &Pose2,
        fan: &BeamFan,
        out: &mut Vec<Option<Hit>>,
    ) {
        out.clear();
        let (s, c) = world_from_robot.theta().sin_cos();
        let (ox, oy) = (world_from_robot.x(), world_from_robot.y());
        for &(ux, uy) in &fan.unit {
            let dx = c * ux - s * uy;
            let dy = s * ux + c * uy;
            out.push(self.nearest(ox, oy, dx, dy));
        }
    }

    fn nearest(&self, ox: f64, oy: f64, dx: f64, dy: f64) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (i, seg) in self.segs.iter().enumerate() {
            if let Some(t) = seg.intersect(ox, oy, dx, dy)
                && best.is_none_or(|b| t < b.distance)
            {
                best = Some(Hit {
                    distance: t,
                    label: self.walls[i].label,
                    wall: i,
                });
            }
        }
        best
    }
}

impl CastRays for World {
    fn cast_ray(&self, origin: Point2, angle: f64) -> Option<Hit> {
        if !origin.x.is_finite() || !origin.y.is_finite() || !angle.is_finite() {
            return None;
        }
        let (dy, dx) = angle.sin_cos();
        self.nearest(origin.x, origin.y, dx, dy)
    }

    /// Angular sweep: each wall is tested only against the beams inside the angle it
    /// subtends from the origin (plus a 1e-9 rad margin), so a fan costs
    /// O(walls + beam–wall incidences) instead of O(walls × beams).
    fn cast_fan_into(&self, world_from_robot: &Pose2, fan: &BeamFan, out: &mut Vec<Option<Hit>>) {
        out.clear();
        let n = fan.len();
        out.resize(n, None);
        if !world_from_robot.is_finite() {
            return;
        }
        let (s, c) = world_from_robot.theta().sin_cos();
        let (ox, oy) = (world_from_robot.x(), world_from_robot.y());
        let amin = fan.angle_min;
        let res = fan.resolution;
        let amax = fan.angle(n - 1);
        let inv_res = 1.0 / res;
        const INV_TAU: f64 = 1.0 / TAU;
        // Covers the error of `fast_atan2` (< 1e-5 rad) with room to spare; beams
        // inside the margin are still decided by the exact intersection test.
        const MARGIN: f64 = 1e-4;
        for (i, seg) in self.segs.iter().enumerate() {
            // Endpoints relative to the origin, in the robot frame.
            let (wx0, wy0) = (seg.px - ox, seg.py - oy);
            let (wx1, wy1) = (wx0 + seg.ex, wy0 + seg.ey);
            let ax = c * wx0 + s * wy0;
            let ay = -s * wx0 + c * wy0;
            let bx = c * wx1 + s * wy1;
            let by = -s * wx1 + c * wy1;
            let cross = ax * by - ay * bx;
            let na2 = ax * ax + ay * ay;
            let nb2 = bx * bx + by * by;
            let (lo, hi) = if cross * cross <= 1e-24 * na2 * nb2 && ax * bx + ay * by <= 0.0 {
                // The origin lies on the wall (or between its endpoints on its line):
                // every beam may hit it.
                (amin - 1.0, amax + 1.0)
            } else {
                let pa = fast_atan2(ay, ax);
                let pb = fast_atan2(by, bx);
                let d = glm_fit::wrap_angle(pb - pa);
                if d >= 0.0 { (pa, pa + d) } else { (pb, pb - d) }
            };
            // Copies of [lo, hi] shifted by whole turns that can meet [amin, amax]
            // (at most 3, as the field of view spans at most 2π).
            let (wx, wy) = (wx0, wy0);
            let tnum = wx * seg.ey - wy * seg.ex;
            let tol = 1e-12 * seg.len;
            let mut shift = ((amin - hi - MARGIN) * INV_TAU).ceil() * TAU;
            for _ in 0..4 {
                if lo + shift - MARGIN > amax {
                    break;
                }
                let k0 = ((lo + shift - MARGIN - amin) * inv_res).ceil();
                let k1 = ((hi + shift + MARGIN - amin) * inv_res).floor();
                shift += TAU;
                if k1 < 0.0 || k0 > (n - 1) as f64 {
                    continue;
                }
                let k0 = k0.max(0.0) as usize;
                let k1 = (k1 as usize).min(n - 1);
                for (slot, &(ux, uy)) in out[k0..=k1].iter_mut().zip(&fan.unit[k0..=k1]) {
                    let dx = c * ux - s * uy;
                    let dy = s * ux + c * uy;
                    let denom = dx * seg.ey - dy * seg.ex;
                    // Same arithmetic as `SegData::intersect`, with the per-wall
                    // terms hoisted, so both paths give bit-identical distances.
                    let t = if denom.abs() > tol {
                        let inv = 1.0 / denom;
                        let t = tnum * inv;
                        if t < 0.0 || slot.is_some_and(|b| t >= b.distance) {
                            continue;
                        }
                        let u = (wx * dy - wy * dx) * inv;
                        if !(-ENDPOINT_EPS..=1.0 + ENDPOINT_EPS).contains(&u) {
                            continue;
                        }
                        t
                    } else {
                        match seg.intersect(ox, oy, dx, dy) {
                            Some(t) if slot.is_none_or(|b| t < b.distance) => t,
                            _ => continue,
                        }
                    };
                    *slot = Some(Hit {
                        distance: t,
                        label: self.walls[i].label,
                        wall: i,
                    });
                }
            }
        }
    }
}

mod fan;
pub use fan::BeamFan;

#[cfg(test)]
mod tests;
