//! The GPLM: a geometric line map plus the points that belong to no line
//! (SPEC vocabulary and §2.1, thesis §1.2).
//!
//! Supporting indices of all lines live in one flat buffer so that a map can be
//! cleared and refilled scan after scan without allocating.
use crate::Scan;
use glm_fit::{FitError, Line, Matrix2, Moments, Point2, Segment};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// One extracted line: polar parameters, their covariance, the segment spanned by its
/// supporting points, and where those points are in the map's support buffer.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..6, 0.02).unwrap();
/// let l = map.lines()[0];
/// assert!((l.line.r() - 1.0).abs() < 1e-12 && l.covariance[(1, 1)] > 0.0);
/// assert!((l.segment.length() - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapLine {
    /// The line in the sensor frame.
    pub line: Line,
    /// Covariance of (α, r) [rad², rad·m; rad·m, m²].
    pub covariance: Matrix2,
    /// Projections of the first and last supporting points (scan order) onto the line.
    pub segment: Segment,
    /// Which physical line this segment is a piece of: collinear pieces (e.g. the two
    /// sides of a doorway in one wall) share the id, so a consumer can merge them.
    /// Each entry still carries its own fit. By default the entry's own index.
    #[serde(default)]
    pub line_id: usize,
    support: (usize, usize),
}

impl MapLine {
    /// Number of supporting points.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 1..5, 0.02).unwrap();
    /// assert_eq!(map.lines()[0].n_points(), 4);
    /// ```
    pub fn n_points(&self) -> usize {
        self.support.1 - self.support.0
    }

    fn range(&self) -> Range<usize> {
        self.support.0..self.support.1
    }
}

/// A line map of one scan (the thesis's GPLM).
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, -0.5 + 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..8, 0.02).unwrap();
/// map.finish(&scan);
/// assert_eq!(map.len(), 1);
/// assert_eq!(map.support(0), &[0, 1, 2, 3, 4, 5, 6, 7]);
/// assert_eq!(map.unassociated(), &[8, 9]);
/// assert!((map.lines()[0].line.r() - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LineMap {
    lines: Vec<MapLine>,
    support: Vec<usize>,
    unassociated: Vec<usize>,
}

impl LineMap {
    /// An empty map.
    ///
    /// ```
    /// assert!(glm_extract::LineMap::new().is_empty());
    /// ```
    pub fn new() -> LineMap {
        LineMap::default()
    }

    /// Empties the map, keeping its buffers.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..6, 0.02).unwrap();
    /// map.clear();
    /// assert!(map.is_empty() && map.unassociated().is_empty());
    /// ```
    pub fn clear(&mut self) {
        self.lines.clear();
        self.support.clear();
        self.unassociated.clear();
    }

    /// Number of lines.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..3, 0.02).unwrap();
    /// map.push_fitted(&scan, 3..6, 0.02).unwrap();
    /// assert_eq!(map.len(), 2);
    /// ```
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// True when the map has no line.
    ///
    /// ```
    /// let map = glm_extract::LineMap::new();
    /// assert!(map.is_empty() && map.len() == 0);
    /// ```
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// The lines, in the order they were added.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..6, 0.02).unwrap();
    /// assert!(map.lines()[0].line.alpha().abs() < 1e-12);
    /// ```
    pub fn lines(&self) -> &[MapLine] {
        &self.lines
    }

    /// Supporting point indices (scan order) of line `k`.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, [4, 2, 3], 0.02).unwrap();
    /// assert_eq!(map.support(0), &[2, 3, 4]);
    /// ```
    pub fn support(&self, k: usize) -> &[usize] {
        &self.support[self.lines[k].range()]
    }

    /// The valid readings that belong to no line, increasing.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..4, 0.02).unwrap();
    /// map.finish(&scan);
    /// assert_eq!(map.unassociated(), &[4, 5]);
    /// ```
    pub fn unassociated(&self) -> &[usize] {
        &self.unassociated
    }

    /// Adds a line with its covariance; `indices` are its supporting readings (sorted
    /// here into scan order). The segment spans the projections of the first and last
    /// supporting points. Returns an error when fewer than 2 valid indices are given.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// use glm_fit::{Line, Matrix2};
    /// let mut map = LineMap::new();
    /// map.push(&scan, Line::new(0.0, 1.0), Matrix2::identity() * 1e-4, [0, 5]).unwrap();
    /// assert!((map.lines()[0].segment.length() - 0.5).abs() < 1e-12);
    /// assert!(map.push(&scan, Line::new(0.0, 1.0), Matrix2::zeros(), [3]).is_err());
    /// ```
    pub fn push(
        &mut self,
        scan: &Scan,
        line: Line,
        covariance: Matrix2,
        indices: impl IntoIterator<Item = usize>,
    ) -> Result<(), FitError> {
        let start = self.support.len();
        self.support.extend(
            indices
                .into_iter()
                .filter(|&i| i < scan.len() && scan.is_valid(i)),
        );
        let got = self.support.len() - start;
        if got < 2 {
            self.support.truncate(start);
            return Err(FitError::TooFewPoints { needed: 2, got });
        }
        let s = &mut self.support[start..];
        if !s.is_sorted() {
            s.sort_unstable();
        }
        let (first, last) = (s[0], s[s.len() - 1]);
        let line_id = self.lines.len();
        self.lines.push(MapLine {
            line,
            covariance,
            segment: Segment::new(line, scan.point(first), scan.point(last)),
            line_id,
            support: (start, self.support.len()),
        });
        Ok(())
    }

    /// Marks line `k` as a piece of the same physical line as the entries with
    /// `line_id` (see [`MapLine::line_id`]). Out-of-range `k` is ignored.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..3, 0.02).unwrap();
    /// map.push_fitted(&scan, 3..6, 0.02).unwrap();
    /// assert_eq!(map.lines()[1].line_id, 1);
    /// map.set_line_id(1, 0);
    /// assert_eq!(map.lines()[1].line_id, 0);
    /// ```
    pub fn set_line_id(&mut self, k: usize, line_id: usize) {
        if let Some(l) = self.lines.get_mut(k) {
            l.line_id = line_id;
        }
    }

    /// Like [`LineMap::push`], but with an explicit segment (e.g. for a line whose
    /// support crosses the seam of a 360° scan, where the first and last supporting
    /// points in index order are not the segment's ends).
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::{Line, Matrix2, Point2, Segment};
    /// let pts: Vec<_> = (0..4).map(|i| Point2::new(1.0, i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let line = Line::new(0.0, 1.0);
    /// let seg = Segment::new(line, pts[2], pts[1]);
    /// let mut map = LineMap::new();
    /// map.push_with_segment(&scan, line, Matrix2::zeros(), [0, 1, 2, 3], seg).unwrap();
    /// assert_eq!(map.lines()[0].segment, seg);
    /// ```
    pub fn push_with_segment(
        &mut self,
        scan: &Scan,
        line: Line,
        covariance: Matrix2,
        indices: impl IntoIterator<Item = usize>,
        segment: Segment,
    ) -> Result<(), FitError> {
        self.push(scan, line, covariance, indices)?;
        if let Some(l) = self.lines.last_mut() {
            l.segment = segment;
        }
        Ok(())
    }

    /// Fits a line by TLS on the readings `indices` and adds it, with the covariance
    /// for isotropic point noise `sigma` (metres).
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..6, 0.02).unwrap();
    /// // var(α) = σ² / Σ t², t the offsets along the line from the centroid.
    /// let st2: f64 = (0..6).map(|i| (0.1 * i as f64 - 0.25).powi(2)).sum();
    /// assert!((map.lines()[0].covariance[(0, 0)] - 0.02f64.powi(2) / st2).abs() < 1e-12);
    /// ```
    pub fn push_fitted(
        &mut self,
        scan: &Scan,
        indices: impl IntoIterator<Item = usize> + Clone,
        sigma: f64,
    ) -> Result<(), FitError> {
        let mut m = Moments::new();
        for i in indices.clone() {
            if i < scan.len() && scan.is_valid(i) {
                m.add(scan.x()[i], scan.y()[i], 1.0);
            }
        }
        let line = m.line()?;
        let cov = m.covariance_unit(&line) * (sigma * sigma);
        self.push(scan, line, cov, indices)
    }

    /// Removes the last line added (and its support).
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..6, 0.02).unwrap();
    /// assert!(map.pop().is_some());
    /// assert!(map.is_empty() && map.pop().is_none());
    /// ```
    pub fn pop(&mut self) -> Option<MapLine> {
        let l = self.lines.pop()?;
        self.support.truncate(l.support.0);
        Some(l)
    }

    /// Recomputes [`LineMap::unassociated`]: the valid readings of `scan` that support
    /// no line. Call once after the last line is added.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 2..6, 0.02).unwrap();
    /// map.finish(&scan);
    /// assert_eq!(map.unassociated(), &[0, 1]);
    /// ```
    pub fn finish(&mut self, scan: &Scan) {
        // The buffer first marks the used readings (one slot per reading), then is
        // compacted in place into the answer: when reading i is examined, at most
        // i slots have been written, so its mark is still intact. No allocation once
        // the buffer holds one slot per reading.
        let u = &mut self.unassociated;
        u.clear();
        u.resize(scan.len(), 0);
        for &i in &self.support {
            if i < u.len() {
                u[i] = 1;
            }
        }
        let mut w = 0;
        for &i in scan.valid_indices() {
            if u[i] == 0 {
                u[w] = i;
                w += 1;
            }
        }
        u.truncate(w);
    }

    /// The endpoints of every line's segment, for drawing.
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut map = LineMap::new();
    /// map.push_fitted(&scan, 0..6, 0.02).unwrap();
    /// let (a, b) = map.segments().next().unwrap();
    /// assert!((a - Point2::new(1.0, 0.0)).norm() < 1e-12 && (b - Point2::new(1.0, 0.5)).norm() < 1e-12);
    /// ```
    pub fn segments(&self) -> impl Iterator<Item = (Point2, Point2)> + '_ {
        self.lines
            .iter()
            .map(|l| (l.segment.start(), l.segment.end()))
    }
}
