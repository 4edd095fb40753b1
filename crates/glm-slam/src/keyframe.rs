//! A scan prepared for matching: its valid points, their nearest-neighbour index,
//! local tangent normals, and its GLM (SPEC §5).
use crate::nn::{BearingIndex, KdIndex, NearestNeighbour, NnKind};
use crate::options::{OptionsError, at_least, positive};
use glm_extract::{LineMap, Scan};
use glm_fit::{Line, Moments, Point2, Segment};

/// Marker of "no line" in [`Keyframe::line_of`].
pub const NO_LINE: u32 = u32::MAX;

/// Options of [`Keyframe::with_options`].
///
/// ```
/// let o = glm_slam::KeyframeOptions::default();
/// assert_eq!(o.normal_half_window, 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyframeOptions {
    /// Nearest-neighbour structure. Default [`NnKind::KdTree`].
    pub nn: NnKind,
    /// Scan-order neighbours on each side used for a point's tangent normal. Default 2.
    pub normal_half_window: usize,
    /// Neighbours farther than this from the point are not used for its normal
    /// (metres; they lie across a breakpoint). Default 0.25 m.
    pub normal_max_distance: f64,
}

impl Default for KeyframeOptions {
    fn default() -> Self {
        KeyframeOptions {
            nn: NnKind::KdTree,
            normal_half_window: 2,
            normal_max_distance: 0.25,
        }
    }
}

impl KeyframeOptions {
    /// Checks `normal_half_window` ≥ 1 and `normal_max_distance` positive.
    ///
    /// ```
    /// let o = glm_slam::KeyframeOptions { normal_half_window: 0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "normal_half_window");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        at_least("normal_half_window", self.normal_half_window, 1)?;
        positive("normal_max_distance", self.normal_max_distance)
    }
}

enum Index {
    Kd(KdIndex),
    Bearing(BearingIndex),
}

/// One scan ready to be a reference or a current scan of a [`crate::ScanMatcher`]:
/// the valid points (sensor frame, scan order), an exact nearest-neighbour index, the
/// normal of each point's local tangent (from its scan-order neighbours), the lines of
/// its GLM and, per point, the line it supports.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// use glm_slam::Keyframe;
/// let pts: Vec<_> = (0..20).map(|i| Point2::new(2.0, -1.0 + 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut lines = LineMap::new();
/// lines.push_fitted(&scan, 0..20, 0.01).unwrap();
/// let kf = Keyframe::new(&scan, &lines);
/// assert_eq!(kf.len(), 20);
/// assert_eq!(kf.lines().len(), 1);
/// assert_eq!(kf.line_of()[3], 0);
/// assert!((kf.normal(3).unwrap()[0].abs() - 1.0).abs() < 1e-9);
/// ```
pub struct Keyframe {
    x: Vec<f64>,
    y: Vec<f64>,
    beam: Vec<usize>,
    normals: Vec<[f64; 2]>,
    line_of: Vec<u32>,
    lines: Vec<Line>,
    /// `lines[i].normal()`, computed once for the matchers.
    line_normals: Vec<[f64; 2]>,
    segments: Vec<Segment>,
    index: Index,
}

impl Keyframe {
    /// A keyframe of `scan` with its line map (use an empty map when there is none).
    pub fn new(scan: &Scan, lines: &LineMap) -> Keyframe {
        Keyframe::build(scan, lines, &KeyframeOptions::default())
    }

    /// A keyframe without lines (enough for `icp`, `tangent`, `pca-lorentz`).
    ///
    /// ```
    /// let s = glm_extract::Scan::from_points(&[glm_fit::Point2::new(1.0, 0.0)]).unwrap();
    /// assert!(glm_slam::Keyframe::from_scan(&s).lines().is_empty());
    /// ```
    pub fn from_scan(scan: &Scan) -> Keyframe {
        Keyframe::new(scan, &LineMap::new())
    }

    /// A keyframe with explicit options, after [`KeyframeOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{Keyframe, KeyframeOptions};
    /// let s = glm_extract::Scan::from_points(&[glm_fit::Point2::new(1.0, 0.0)]).unwrap();
    /// let bad = KeyframeOptions { normal_max_distance: f64::NAN, ..Default::default() };
    /// assert!(Keyframe::with_options(&s, &Default::default(), &bad).is_err());
    /// ```
    pub fn with_options(
        scan: &Scan,
        lines: &LineMap,
        opts: &KeyframeOptions,
    ) -> Result<Keyframe, OptionsError> {
        opts.validate()?;
        Ok(Keyframe::build(scan, lines, opts))
    }

    /// [`Keyframe::with_options`] with options already validated.
    pub(crate) fn build(scan: &Scan, lines: &LineMap, opts: &KeyframeOptions) -> Keyframe {
        let valid = scan.valid_indices();
        let n = valid.len();
        let mut x = Vec::with_capacity(n);
        let mut y = Vec::with_capacity(n);
        for &i in valid {
            x.push(scan.x()[i]);
            y.push(scan.y()[i]);
        }
        // Position of each beam among the valid points.
        let mut pos_of_beam = vec![u32::MAX; scan.len()];
        for (k, &i) in valid.iter().enumerate() {
            pos_of_beam[i] = k as u32;
        }
        let mut line_of = vec![NO_LINE; n];
        let mut kept_lines = Vec::with_capacity(lines.len());
        let mut segments = Vec::with_capacity(lines.len());
        for (li, ml) in lines.lines().iter().enumerate() {
            if !ml.line.is_finite() {
                continue;
            }
            let id = kept_lines.len() as u32;
            kept_lines.push(ml.line);
            segments.push(ml.segment);
            for &b in lines.support(li) {
                if let Some(&p) = pos_of_beam.get(b)
                    && p != u32::MAX
                {
                    line_of[p as usize] = id;
                }
            }
        }
        let line_normals = kept_lines
            .iter()
            .map(|l| {
                let n = l.normal();
                [n.x, n.y]
            })
            .collect();
        let normals = local_normals(&x, &y, opts.normal_half_window, opts.normal_max_distance);
        let index = match opts.nn {
            NnKind::KdTree => Index::Kd(KdIndex::new(&x, &y)),
            NnKind::Bearing => Index::Bearing(BearingIndex::new(&x, &y)),
        };
        Keyframe {
            x,
            y,
            beam: valid.to_vec(),
            normals,
            line_of,
            lines: kept_lines,
            line_normals,
            segments,
            index,
        }
    }

    /// Number of valid points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when the keyframe has no point.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// x coordinates of the valid points (sensor frame, metres, scan order).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// y coordinates of the valid points.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Point `k` (among the valid points).
    pub fn point(&self, k: usize) -> Point2 {
        Point2::new(self.x[k], self.y[k])
    }

    /// Beam index in the original scan of valid point `k`.
    pub fn beam(&self, k: usize) -> usize {
        self.beam[k]
    }

    /// Unit normal of the local tangent at point `k`, if its neighbours define one.
    pub fn normal(&self, k: usize) -> Option<[f64; 2]> {
        let n = self.normals[k];
        n[0].is_finite().then_some(n)
    }

    /// The lines of the keyframe's GLM (sensor frame).
    pub fn lines(&self) -> &[Line] {
        &self.lines
    }

    /// The unit normals `(cos α, sin α)` of [`Keyframe::lines`], same order.
    pub(crate) fn line_normals(&self) -> &[[f64; 2]] {
        &self.line_normals
    }

    /// The segments of the lines (same order as [`Keyframe::lines`]).
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// For each valid point, the index of the line it supports, or [`NO_LINE`].
    pub fn line_of(&self) -> &[u32] {
        &self.line_of
    }

    /// The kd-tree over the valid points, when the keyframe was built with one
    /// ([`NnKind::KdTree`]).
    pub(crate) fn kd_index(&self) -> Option<&KdIndex> {
        match &self.index {
            Index::Kd(k) => Some(k),
            Index::Bearing(_) => None,
        }
    }

    /// Nearest valid point to `(x, y)` (sensor frame) within `max_dist` metres:
    /// its index and squared distance.
    ///
    /// ```
    /// let pts = [glm_fit::Point2::new(1.0, 0.0), glm_fit::Point2::new(0.0, 1.0)];
    /// let kf = glm_slam::Keyframe::from_scan(&glm_extract::Scan::from_points(&pts).unwrap());
    /// assert_eq!(kf.nearest(0.1, 0.9, 0.5).unwrap().0, 1);
    /// ```
    #[inline]
    pub fn nearest(&self, x: f64, y: f64, max_dist: f64) -> Option<(usize, f64)> {
        match &self.index {
            Index::Kd(k) => k.nearest_within(x, y, max_dist),
            Index::Bearing(b) => b.nearest_within(x, y, max_dist),
        }
    }
}

/// PCA normal of each point from its scan-order neighbours within `max_d`.
fn local_normals(x: &[f64], y: &[f64], half: usize, max_d: f64) -> Vec<[f64; 2]> {
    let n = x.len();
    let mut out = vec![[f64::NAN; 2]; n];
    let max2 = max_d * max_d;
    let mut m = Moments::new();
    for k in 0..n {
        m.clear();
        let lo = k.saturating_sub(half);
        let hi = (k + half).min(n.saturating_sub(1));
        let mut count = 0;
        for j in lo..=hi {
            let (dx, dy) = (x[j] - x[k], y[j] - y[k]);
            if dx * dx + dy * dy <= max2 {
                m.add(dx, dy, 1.0);
                count += 1;
            }
        }
        if count >= 3
            && let Ok(l) = m.line()
        {
            let nv = l.normal();
            out[k] = [nv.x, nv.y];
        }
    }
    out
}
