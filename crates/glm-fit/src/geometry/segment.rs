//! Line segments: a line plus the extent of its supporting points.
use crate::{GeometryError, Line, Point2};
use serde::{Deserialize, Serialize};

/// A segment of a [`Line`]: its endpoints lie on the line (they are projected onto it
/// on construction), `start` being the projection of the first supporting point in
/// scan order.
///
/// ```
/// use glm_fit::{Line, Point2, Segment};
/// let s = Segment::new(Line::new(0.0, 1.0), Point2::new(0.9, 0.0), Point2::new(1.1, 2.0));
/// assert!((s.start() - Point2::new(1.0, 0.0)).norm() < 1e-12);
/// assert!((s.length() - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    line: Line,
    start: Point2,
    end: Point2,
}

impl Segment {
    /// A segment of `line` between the projections of `first` and `last`.
    ///
    /// ```
    /// use glm_fit::{Line, Point2, Segment};
    /// let s = Segment::new(Line::new(0.0, 1.0), Point2::new(0.0, 0.0), Point2::new(2.0, 3.0));
    /// assert_eq!((s.start(), s.end()), (Point2::new(1.0, 0.0), Point2::new(1.0, 3.0)));
    /// ```
    pub fn new(line: Line, first: Point2, last: Point2) -> Segment {
        Segment {
            line,
            start: line.project(&first),
            end: line.project(&last),
        }
    }

    /// The segment between two distinct points.
    ///
    /// ```
    /// use glm_fit::{Point2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(3.0, 4.0)).unwrap();
    /// assert!((s.length() - 5.0).abs() < 1e-12);
    /// ```
    pub fn from_endpoints(a: Point2, b: Point2) -> Result<Segment, GeometryError> {
        let line = Line::through_points(a, b)?;
        Ok(Segment::new(line, a, b))
    }

    /// The supporting line.
    ///
    /// ```
    /// use glm_fit::{Line, Point2, Segment};
    /// let s = Segment::new(Line::new(0.0, 1.0), Point2::new(1.0, 0.0), Point2::new(1.0, 3.0));
    /// assert_eq!(s.line().r(), 1.0);
    /// ```
    pub fn line(&self) -> &Line {
        &self.line
    }

    /// First endpoint (on the line).
    ///
    /// ```
    /// use glm_fit::{Point2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)).unwrap();
    /// assert!((s.start() - Point2::new(0.0, 0.0)).norm() < 1e-12);
    /// ```
    pub fn start(&self) -> Point2 {
        self.start
    }

    /// Last endpoint (on the line).
    ///
    /// ```
    /// use glm_fit::{Point2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)).unwrap();
    /// assert!((s.end() - Point2::new(1.0, 0.0)).norm() < 1e-12);
    /// ```
    pub fn end(&self) -> Point2 {
        self.end
    }

    /// Length in metres.
    ///
    /// ```
    /// use glm_fit::{Point2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(0.0, 2.0)).unwrap();
    /// assert!((s.length() - 2.0).abs() < 1e-12);
    /// ```
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }

    /// Midpoint.
    ///
    /// ```
    /// use glm_fit::{Point2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(0.0, 2.0)).unwrap();
    /// assert!((s.midpoint() - Point2::new(0.0, 1.0)).norm() < 1e-12);
    /// ```
    pub fn midpoint(&self) -> Point2 {
        nalgebra::center(&self.start, &self.end)
    }

    /// The interval `[t_min, t_max]` of the segment's endpoints along `line`'s
    /// direction after projection onto `line` (see [`Line::coordinate`]).
    ///
    /// ```
    /// use glm_fit::{Line, Point2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(1.0, 3.0), Point2::new(1.0, 1.0)).unwrap();
    /// let (a, b) = s.interval_on(&Line::new(0.0, 1.0));
    /// assert!((a - 1.0).abs() < 1e-12 && (b - 3.0).abs() < 1e-12);
    /// ```
    pub fn interval_on(&self, line: &Line) -> (f64, f64) {
        let a = line.coordinate(&self.start);
        let b = line.coordinate(&self.end);
        (a.min(b), a.max(b))
    }

    /// Length of the overlap of this segment and `other`, both projected onto
    /// `other`'s line (metres; 0 when disjoint).
    ///
    /// ```
    /// use glm_fit::{Point2, Segment};
    /// let wall = Segment::from_endpoints(Point2::new(0.0, 1.0), Point2::new(4.0, 1.0)).unwrap();
    /// let seen = Segment::from_endpoints(Point2::new(3.0, 1.01), Point2::new(6.0, 1.01)).unwrap();
    /// assert!((seen.overlap_on(&wall) - 1.0).abs() < 1e-9);
    /// ```
    pub fn overlap_on(&self, other: &Segment) -> f64 {
        let (a0, a1) = self.interval_on(&other.line);
        let (b0, b1) = other.interval_on(&other.line);
        (a1.min(b1) - a0.max(b0)).max(0.0)
    }

    /// The segment in another frame.
    ///
    /// ```
    /// use glm_fit::{Point2, Pose2, Segment};
    /// let s = Segment::from_endpoints(Point2::new(0.0, 1.0), Point2::new(1.0, 1.0)).unwrap();
    /// let t = s.transformed(&Pose2::new(0.0, 1.0, 0.0));
    /// assert!((t.line().r() - 2.0).abs() < 1e-12 && (t.start() - Point2::new(0.0, 2.0)).norm() < 1e-12);
    /// ```
    pub fn transformed(&self, b_from_a: &crate::Pose2) -> Segment {
        Segment {
            line: b_from_a.transform_line(&self.line),
            start: b_from_a * &self.start,
            end: b_from_a * &self.end,
        }
    }
}
