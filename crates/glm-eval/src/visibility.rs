//! Which walls a scan sees, from the simulator's per-beam truth (SPEC §4, "beyond the
//! thesis": recall).
//!
//! A wall is *visible* in a scan when at least `min_readings` case-C readings (normal
//! readings: true distance plus Gaussian noise) hit it, and the true hit points of those
//! readings span at least `min_length` along the wall. The hit points are computed
//! exactly: the beam ray intersected with the wall line in the sensor frame.
use crate::{EvalError, LabelledWall};
use glm_fit::Point2;

/// Thresholds of the visibility rule. Defaults come from SPEC §4.
///
/// ```
/// let o = glm_eval::VisibilityOptions::default();
/// assert_eq!(o.min_readings, 10);
/// assert_eq!(o.min_length, 0.20);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisibilityOptions {
    /// Smallest number of case-C readings on the wall (beams); default 10.
    pub min_readings: usize,
    /// Smallest span of their hit points along the wall (m); default 0.20 m.
    pub min_length: f64,
}

impl Default for VisibilityOptions {
    fn default() -> Self {
        VisibilityOptions {
            min_readings: 10,
            min_length: 0.20,
        }
    }
}

impl VisibilityOptions {
    /// Checks `min_readings` ≥ 1 and `min_length` finite and non-negative.
    ///
    /// ```
    /// let o = glm_eval::VisibilityOptions { min_readings: 0, ..Default::default() };
    /// assert!(o.validate().unwrap_err().to_string().contains("min_readings"));
    /// assert!(glm_eval::VisibilityOptions::default().validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), EvalError> {
        if self.min_readings == 0 {
            return Err(EvalError::BadOption {
                field: "min_readings",
                reason: "must be at least 1",
            });
        }
        if !(self.min_length.is_finite() && self.min_length >= 0.0) {
            return Err(EvalError::BadOption {
                field: "min_length",
                reason: "must be finite and non-negative",
            });
        }
        Ok(())
    }
}

/// The truth of one beam: whether its reading is a case-C (normal) reading and the
/// label of the wall the beam truly hits (none when it hits nothing).
///
/// ```
/// let b = glm_eval::BeamTruth { case_c: true, hit: Some(3) };
/// assert!(b.case_c);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BeamTruth {
    /// True for a case-C (normal) reading.
    pub case_c: bool,
    /// Label of the wall the beam hits, or `None`.
    pub hit: Option<u32>,
}

/// The true hit point, in the sensor frame, of the beam at `angle` on `wall` (already
/// in the sensor frame); `None` when the beam is parallel to the wall or points away.
///
/// ```
/// use glm_eval::{LabelledWall, beam_hit_point};
/// use glm_fit::{Point2, Segment};
/// let w = LabelledWall::new(0, Segment::from_endpoints(Point2::new(2.0, -5.0), Point2::new(2.0, 5.0)).unwrap()).unwrap();
/// let p = beam_hit_point(&w, std::f64::consts::FRAC_PI_4).unwrap();
/// assert!((p.x - 2.0).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12);
/// ```
pub fn beam_hit_point(wall_in_sensor: &LabelledWall, angle: f64) -> Option<Point2> {
    let l = wall_in_sensor.segment().line();
    let c = (angle - l.alpha()).cos();
    if c.abs() < 1e-12 {
        return None;
    }
    let t = l.r() / c;
    if !(t > 0.0 && t.is_finite()) {
        return None;
    }
    Some(Point2::new(t * angle.cos(), t * angle.sin()))
}

/// The labels (increasing, unique) of the walls visible in one scan.
///
/// `walls_in_sensor` are the walls in the scan's sensor frame, `angles` the beam
/// angles (rad) in that frame and `beams` the per-beam truth (one per angle).
///
/// ```
/// use glm_eval::{BeamTruth, LabelledWall, VisibilityOptions, visible_walls};
/// use glm_fit::{Point2, Segment};
/// let w = LabelledWall::new(4, Segment::from_endpoints(Point2::new(2.0, -5.0), Point2::new(2.0, 5.0)).unwrap()).unwrap();
/// let angles: Vec<f64> = (0..21).map(|k| -0.2 + 0.02 * k as f64).collect();
/// let beams = vec![BeamTruth { case_c: true, hit: Some(4) }; 21];
/// let v = visible_walls(&[w], &angles, &beams, &VisibilityOptions::default()).unwrap();
/// assert_eq!(v, vec![4]);
/// ```
pub fn visible_walls(
    walls_in_sensor: &[LabelledWall],
    angles: &[f64],
    beams: &[BeamTruth],
    options: &VisibilityOptions,
) -> Result<Vec<u32>, EvalError> {
    options.validate()?;
    if angles.len() != beams.len() {
        return Err(EvalError::TruthLength {
            scan: 0,
            truth: beams.len(),
            readings: angles.len(),
        });
    }
    let acc = hit_extents(walls_in_sensor, angles, beams);
    let mut out: Vec<u32> = acc
        .into_iter()
        .filter(|a| a.1 >= options.min_readings && a.3 - a.2 >= options.min_length)
        .map(|a| walls_in_sensor[a.0].label())
        .collect();
    out.sort_unstable();
    Ok(out)
}

/// The part of each wall that case-C readings of one scan hit: per label, the segment
/// (sensor frame) between the extreme true hit points. This is the thesis's "ideal map"
/// of a scan (fig. 5.3 a). Walls hit by fewer than two case-C readings are left out.
///
/// ```
/// use glm_eval::{BeamTruth, LabelledWall, seen_parts};
/// use glm_fit::{Point2, Segment};
/// let w = LabelledWall::new(4, Segment::from_endpoints(Point2::new(2.0, -5.0), Point2::new(2.0, 5.0)).unwrap()).unwrap();
/// let angles = [-std::f64::consts::FRAC_PI_4, 0.0, std::f64::consts::FRAC_PI_4];
/// let beams = [BeamTruth { case_c: true, hit: Some(4) }; 3];
/// let parts = seen_parts(&[w], &angles, &beams);
/// assert_eq!(parts.len(), 1);
/// assert!((parts[0].segment().length() - 4.0).abs() < 1e-9);
/// ```
pub fn seen_parts(
    walls_in_sensor: &[LabelledWall],
    angles: &[f64],
    beams: &[BeamTruth],
) -> Vec<LabelledWall> {
    let mut acc = hit_extents(walls_in_sensor, angles, beams);
    acc.sort_unstable_by_key(|a| walls_in_sensor[a.0].label());
    acc.into_iter()
        .filter(|a| a.1 >= 2 && a.3 > a.2)
        .filter_map(|(wi, _, t0, t1)| {
            let w = &walls_in_sensor[wi];
            let l = *w.segment().line();
            let seg = glm_fit::Segment::new(l, l.point_at(t0), l.point_at(t1));
            LabelledWall::new(w.label(), seg).ok()
        })
        .collect()
}

/// Per wall hit by case-C readings: (index into `walls_in_sensor`, number of those
/// readings, smallest and largest coordinate of their true hit points along the wall),
/// in the order the walls are first hit.
fn hit_extents(
    walls_in_sensor: &[LabelledWall],
    angles: &[f64],
    beams: &[BeamTruth],
) -> Vec<(usize, usize, f64, f64)> {
    let mut acc: Vec<(usize, usize, f64, f64)> = Vec::new();
    for (b, &phi) in beams.iter().zip(angles) {
        let Some(label) = b.hit else { continue };
        if !b.case_c {
            continue;
        }
        let Some(wi) = walls_in_sensor.iter().position(|w| w.label() == label) else {
            continue;
        };
        let Some(p) = beam_hit_point(&walls_in_sensor[wi], phi) else {
            continue;
        };
        let t = walls_in_sensor[wi].segment().line().coordinate(&p);
        match acc.iter_mut().find(|a| a.0 == wi) {
            Some(a) => {
                a.1 += 1;
                a.2 = a.2.min(t);
                a.3 = a.3.max(t);
            }
            None => acc.push((wi, 1, t, t)),
        }
    }
    acc
}
