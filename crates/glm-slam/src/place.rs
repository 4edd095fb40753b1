//! A place signature of a keyframe's line map, invariant to the sensor's heading (SPEC
//! §5; loop-closure candidates): the length-weighted histogram of the angles between
//! pairs of lines, and the length-weighted histogram of the lines' distances from the
//! sensor. Two keyframes of the same place have similar signatures whatever their
//! headings; the similarity is the mean histogram intersection, in [0, 1].
use glm_fit::Segment;

const ANGLE_BINS: usize = 18;
const RANGE_BINS: usize = 16;
/// Width of a range bin (metres).
const RANGE_BIN: f64 = 1.0;

/// The place signature of a keyframe (see the module docs).
///
/// ```
/// use glm_fit::{Point2, Segment};
/// use glm_slam::PlaceSignature;
/// let wall = |a: (f64, f64), b: (f64, f64)| Segment::from_endpoints(Point2::new(a.0, a.1), Point2::new(b.0, b.1)).unwrap();
/// let room = [wall((2.3, -1.2), (2.3, 1.4)), wall((2.3, 1.4), (-1.1, 1.4))];
/// // The same room seen after turning in place by 40°.
/// let turn = glm_fit::Pose2::new(0.0, 0.0, 0.7);
/// let turned: Vec<Segment> = room.iter().map(|s| s.transformed(&turn)).collect();
/// let a = PlaceSignature::of(&room);
/// let s = a.similarity(&PlaceSignature::of(&turned));
/// assert!((s - 1.0).abs() < 1e-6); // f32 histograms
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceSignature {
    angles: [f32; ANGLE_BINS],
    ranges: [f32; RANGE_BINS],
}

impl PlaceSignature {
    /// The signature of the segments of a line map (sensor frame).
    pub fn of(segments: &[Segment]) -> PlaceSignature {
        let mut angles = [0f32; ANGLE_BINS];
        let mut ranges = [0f32; RANGE_BINS];
        for (i, a) in segments.iter().enumerate() {
            let la = a.length();
            if !la.is_finite() {
                continue;
            }
            let m = a.midpoint();
            let d = m.x.hypot(m.y);
            if d.is_finite() {
                let k = ((d / RANGE_BIN) as usize).min(RANGE_BINS - 1);
                ranges[k] += la as f32;
            }
            for b in &segments[i + 1..] {
                let lb = b.length();
                if !lb.is_finite() {
                    continue;
                }
                // Undirected angle between the lines, in [0, π), in bins centred on
                // multiples of 10° (so right angles do not straddle a bin edge).
                let da = (a.line().alpha() - b.line().alpha()).rem_euclid(std::f64::consts::PI);
                let k =
                    ((da / std::f64::consts::PI * ANGLE_BINS as f64 + 0.5) as usize) % ANGLE_BINS;
                angles[k] += (la * lb) as f32;
            }
        }
        normalise(&mut angles);
        normalise(&mut ranges);
        PlaceSignature { angles, ranges }
    }

    /// Mean of the two histogram intersections, in [0, 1] (1: identical; 0 when
    /// either map is empty).
    pub fn similarity(&self, other: &PlaceSignature) -> f64 {
        let inter =
            |a: &[f32], b: &[f32]| -> f64 { a.iter().zip(b).map(|(x, y)| x.min(*y) as f64).sum() };
        0.5 * (inter(&self.angles, &other.angles) + inter(&self.ranges, &other.ranges))
    }
}

fn normalise(h: &mut [f32]) {
    let s: f32 = h.iter().sum();
    if s > 0.0 {
        for v in h.iter_mut() {
            *v /= s;
        }
    }
}
