//! The correspondence rule between extracted lines and ground-truth walls (SPEC §4,
//! thesis §5.1.1).
//!
//! For scan i with true pose q_i every wall is moved into the sensor frame
//! (`sensor_from_world * wall_in_world`). An extracted line *corresponds* to the wall
//! with the highest similarity (SPEC §1.4) among the walls with `|Δα| ≤ max_d_alpha`,
//! `|Δr| ≤ max_d_r` whose segment overlaps the extracted segment, projected onto the wall
//! line, by at least `min_overlap` of the extracted segment's length.
use crate::EvalError;
use glm_extract::{LineMap, MapLine};
use glm_fit::{LineDifference, LineSimilarity, Pose2, Segment};

/// A ground-truth wall: a label and its segment in the world frame (metres).
///
/// ```
/// use glm_eval::LabelledWall;
/// use glm_fit::{Point2, Segment};
/// let s = Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(2.0, 0.0)).unwrap();
/// let w = LabelledWall::new(7, s).unwrap();
/// assert_eq!(w.label(), 7);
/// assert!((w.segment().length() - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelledWall {
    label: u32,
    segment: Segment,
}

impl LabelledWall {
    /// A wall from its label and world-frame segment; errors when the segment is not
    /// finite or has zero length.
    ///
    /// ```
    /// use glm_eval::LabelledWall;
    /// use glm_fit::{Line, Point2, Segment};
    /// let p = Point2::new(1.0, 0.0);
    /// let s = Segment::new(Line::new(0.0, 1.0), p, p);
    /// assert!(LabelledWall::new(0, s).is_err());
    /// ```
    pub fn new(label: u32, segment: Segment) -> Result<LabelledWall, EvalError> {
        let ok = segment.line().is_finite()
            && segment.start().iter().all(|v| v.is_finite())
            && segment.end().iter().all(|v| v.is_finite())
            && segment.length() > 0.0;
        if ok {
            Ok(LabelledWall { label, segment })
        } else {
            Err(EvalError::BadWall { label })
        }
    }

    /// The wall's label.
    ///
    /// ```
    /// # use glm_eval::LabelledWall;
    /// # use glm_fit::{Point2, Segment};
    /// let w = LabelledWall::new(3, Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(0.0, 1.0)).unwrap()).unwrap();
    /// assert_eq!(w.label(), 3);
    /// ```
    pub fn label(&self) -> u32 {
        self.label
    }

    /// The wall's segment in the world frame.
    ///
    /// ```
    /// # use glm_eval::LabelledWall;
    /// # use glm_fit::{Point2, Segment};
    /// let w = LabelledWall::new(3, Segment::from_endpoints(Point2::new(0.0, 0.0), Point2::new(0.0, 1.0)).unwrap()).unwrap();
    /// assert!((w.segment().length() - 1.0).abs() < 1e-12);
    /// ```
    pub fn segment(&self) -> &Segment {
        &self.segment
    }
}

/// Thresholds of the correspondence rule (SPEC §4). Defaults come from SPEC.
///
/// ```
/// let o = glm_eval::ScoreOptions::default();
/// assert!((o.max_d_alpha - 5f64.to_radians()).abs() < 1e-15);
/// assert_eq!(o.max_d_r, 0.10);
/// assert_eq!(o.min_overlap, 0.5);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoreOptions {
    /// Largest |Δα| of a correspondence (rad); default 5° (SPEC §4).
    pub max_d_alpha: f64,
    /// Largest |Δr| of a correspondence (m); default 0.10 m (SPEC §4).
    pub max_d_r: f64,
    /// Smallest overlap of the extracted segment, projected onto the wall line, with
    /// the wall, as a fraction of the extracted segment's length (0–1); default 0.5.
    pub min_overlap: f64,
    /// Similarity used to pick the best of several candidate walls (SPEC §1.4);
    /// default `LineSimilarity::default()` (c_α = 1/3°, c_r = 1/5 cm).
    pub similarity: LineSimilarity,
}

impl Default for ScoreOptions {
    fn default() -> Self {
        ScoreOptions {
            max_d_alpha: 5f64.to_radians(),
            max_d_r: 0.10,
            min_overlap: 0.5,
            similarity: LineSimilarity::default(),
        }
    }
}

impl ScoreOptions {
    /// Checks that every threshold is finite and non-negative (and the overlap ≤ 1),
    /// and that the similarity's scales are finite and positive and its threshold in
    /// [0, 1] (`similarity.c_alpha`, `similarity.c_r`, `similarity.min_similarity`).
    ///
    /// ```
    /// let o = glm_eval::ScoreOptions { max_d_r: f64::NAN, ..Default::default() };
    /// assert!(o.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), EvalError> {
        let check = |v: f64, field: &'static str| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(EvalError::BadOption {
                    field,
                    reason: "must be finite and non-negative",
                })
            }
        };
        check(self.max_d_alpha, "max_d_alpha")?;
        check(self.max_d_r, "max_d_r")?;
        check(self.min_overlap, "min_overlap")?;
        if self.min_overlap > 1.0 {
            return Err(EvalError::BadOption {
                field: "min_overlap",
                reason: "must be at most 1",
            });
        }
        let s = &self.similarity;
        for (v, field) in [(s.c_alpha, "similarity.c_alpha"), (s.c_r, "similarity.c_r")] {
            if !(v.is_finite() && v > 0.0) {
                return Err(EvalError::BadOption {
                    field,
                    reason: "must be finite and positive",
                });
            }
        }
        if !(0.0..=1.0).contains(&s.min_similarity) {
            return Err(EvalError::BadOption {
                field: "similarity.min_similarity",
                reason: "must lie in [0, 1]",
            });
        }
        Ok(())
    }
}

/// One extracted line matched to a wall.
///
/// ```
/// use glm_eval::Correspondence;
/// let c = Correspondence { line: 0, label: 4, d_r: -0.002, d_alpha: 0.001, similarity: 0.9 };
/// assert_eq!(c.label, 4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correspondence {
    /// Index of the extracted line in its map.
    pub line: usize,
    /// Label of the corresponding wall.
    pub label: u32,
    /// Signed Δr = r_extracted − r_wall (m) (after aligning representations).
    pub d_r: f64,
    /// Signed Δα = α_extracted − α_wall (rad), wrapped to (−π, π].
    pub d_alpha: f64,
    /// Similarity of the two lines (SPEC §1.4), in (0, 1].
    pub similarity: f64,
}

/// The score of one scan: how many lines were extracted, which correspond to which
/// wall, which walls were visible and how many of them were detected.
///
/// ```
/// let s = glm_eval::ScanScore::default();
/// assert_eq!(s.lines, 0);
/// assert!(s.matches.is_empty());
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScanScore {
    /// Number of extracted lines (n_t of this scan).
    pub lines: usize,
    /// The extracted lines (map entries, i.e. segments) that have a correspondent
    /// (n_s of this scan = its length).
    pub matches: Vec<Correspondence>,
    /// Number of map lines with a correspondent: entries sharing a
    /// [`MapLine::line_id`] (the pieces of one fit) count once.
    pub map_lines: usize,
    /// Number of walls visible in the scan (SPEC §4 recall).
    pub visible: usize,
    /// Number of visible walls with at least one corresponding line.
    pub detected: usize,
}

/// Scores line maps against a set of walls with the SPEC §4 correspondence rule.
///
/// ```
/// use glm_eval::{LabelledWall, ScoreOptions, Scorer};
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::{Point2, Pose2, Segment};
/// // One wall x = 2 m, seen by a sensor at the origin.
/// let wall = Segment::from_endpoints(Point2::new(2.0, -1.0), Point2::new(2.0, 1.0)).unwrap();
/// let scorer = Scorer::new(vec![LabelledWall::new(0, wall).unwrap()], ScoreOptions::default()).unwrap();
/// let pts: Vec<_> = (0..11).map(|i| Point2::new(2.0, -0.5 + 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..11, 0.01).unwrap();
/// let s = scorer.score(&Pose2::identity(), &map, &[0]);
/// assert_eq!(s.matches.len(), 1);
/// assert_eq!(s.detected, 1);
/// assert!(s.matches[0].d_r.abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Scorer {
    walls: Vec<LabelledWall>,
    options: ScoreOptions,
}

impl Scorer {
    /// A scorer for `walls` (world frame) with `options`; errors on invalid options.
    ///
    /// ```
    /// use glm_eval::{ScoreOptions, Scorer};
    /// let bad = ScoreOptions { min_overlap: 2.0, ..Default::default() };
    /// assert!(Scorer::new(vec![], bad).is_err());
    /// ```
    pub fn new(walls: Vec<LabelledWall>, options: ScoreOptions) -> Result<Scorer, EvalError> {
        options.validate()?;
        Ok(Scorer { walls, options })
    }

    /// The walls, world frame.
    ///
    /// ```
    /// let s = glm_eval::Scorer::new(vec![], Default::default()).unwrap();
    /// assert!(s.walls().is_empty());
    /// ```
    pub fn walls(&self) -> &[LabelledWall] {
        &self.walls
    }

    /// The options.
    ///
    /// ```
    /// let s = glm_eval::Scorer::new(vec![], Default::default()).unwrap();
    /// assert_eq!(s.options().max_d_r, 0.10);
    /// ```
    pub fn options(&self) -> &ScoreOptions {
        &self.options
    }

    /// The walls moved into the sensor frame of a scan taken at `world_from_sensor`.
    ///
    /// ```
    /// use glm_eval::{LabelledWall, Scorer};
    /// use glm_fit::{Point2, Pose2, Segment};
    /// let w = Segment::from_endpoints(Point2::new(3.0, -1.0), Point2::new(3.0, 1.0)).unwrap();
    /// let s = Scorer::new(vec![LabelledWall::new(1, w).unwrap()], Default::default()).unwrap();
    /// let in_sensor = s.walls_in_sensor(&Pose2::new(1.0, 0.0, 0.0));
    /// assert!((in_sensor[0].segment().line().r() - 2.0).abs() < 1e-12);
    /// ```
    pub fn walls_in_sensor(&self, world_from_sensor: &Pose2) -> Vec<LabelledWall> {
        let sensor_from_world = world_from_sensor.inverse();
        self.walls
            .iter()
            .map(|w| LabelledWall {
                label: w.label,
                segment: w.segment.transformed(&sensor_from_world),
            })
            .collect()
    }

    /// The wall (among `walls_in_sensor`, already in the sensor frame) that the
    /// extracted `line` corresponds to, if any, with the differences.
    ///
    /// ```
    /// use glm_eval::{LabelledWall, Scorer};
    /// use glm_fit::{Line, Point2, Segment};
    /// let w = Segment::from_endpoints(Point2::new(2.0, -1.0), Point2::new(2.0, 1.0)).unwrap();
    /// let walls = vec![LabelledWall::new(5, w).unwrap()];
    /// let s = Scorer::new(walls.clone(), Default::default()).unwrap();
    /// let l = Line::new(0.0, 2.003);
    /// let seg = Segment::new(l, Point2::new(2.003, -0.5), Point2::new(2.003, 0.5));
    /// let c = s.correspond(&walls, &seg).unwrap();
    /// assert_eq!(c.0, 5);
    /// assert!((c.1.d_r - 0.003).abs() < 1e-12);
    /// ```
    pub fn correspond(
        &self,
        walls_in_sensor: &[LabelledWall],
        extracted: &Segment,
    ) -> Option<(u32, LineDifference, f64)> {
        let o = &self.options;
        let line = extracted.line();
        if !line.is_finite() {
            return None;
        }
        let len = extracted.length();
        if !len.is_finite() {
            return None;
        }
        let mut best: Option<(u32, LineDifference, f64)> = None;
        for w in walls_in_sensor {
            let wl = w.segment.line();
            let d = o.similarity.difference(line, wl);
            if d.d_alpha.abs() > o.max_d_alpha || d.d_r.abs() > o.max_d_r {
                continue;
            }
            // Overlap of the extracted segment projected onto the wall line; signed so
            // that a zero-length extracted segment counts only when it lies on the wall.
            let (a0, a1) = extracted.interval_on(wl);
            let (b0, b1) = w.segment.interval_on(wl);
            let overlap = a1.min(b1) - a0.max(b0);
            if overlap < 0.0 || overlap < o.min_overlap * len {
                continue;
            }
            let sim = o.similarity.similarity(line, wl);
            if best.is_none_or(|b| sim > b.2) {
                best = Some((w.label, d, sim));
            }
        }
        best
    }

    /// Scores one map extracted from a scan taken at `world_from_sensor` (the true
    /// pose); `visible` are the labels of the walls visible in that scan (see
    /// [`crate::visible_walls`]).
    ///
    /// ```
    /// use glm_eval::Scorer;
    /// use glm_extract::LineMap;
    /// use glm_fit::Pose2;
    /// let s = Scorer::new(vec![], Default::default()).unwrap();
    /// let sc = s.score(&Pose2::identity(), &LineMap::new(), &[]);
    /// assert_eq!(sc.lines, 0);
    /// ```
    pub fn score(&self, world_from_sensor: &Pose2, map: &LineMap, visible: &[u32]) -> ScanScore {
        let walls = self.walls_in_sensor(world_from_sensor);
        self.score_lines(&walls, map.lines(), visible)
    }

    /// Scores `lines` against walls already in the sensor frame.
    ///
    /// ```
    /// use glm_eval::Scorer;
    /// let s = Scorer::new(vec![], Default::default()).unwrap();
    /// assert_eq!(s.score_lines(&[], &[], &[3]).visible, 1);
    /// ```
    pub fn score_lines(
        &self,
        walls_in_sensor: &[LabelledWall],
        lines: &[MapLine],
        visible: &[u32],
    ) -> ScanScore {
        let mut matches = Vec::new();
        for (k, l) in lines.iter().enumerate() {
            if let Some((label, d, sim)) = self.correspond(walls_in_sensor, &l.segment) {
                matches.push(Correspondence {
                    line: k,
                    label,
                    d_r: d.d_r,
                    d_alpha: d.d_alpha,
                    similarity: sim,
                });
            }
        }
        let detected = visible
            .iter()
            .filter(|v| matches.iter().any(|m| m.label == **v))
            .count();
        let mut ids: Vec<usize> = matches.iter().map(|m| lines[m.line].line_id).collect();
        ids.sort_unstable();
        ids.dedup();
        ScanScore {
            lines: lines.len(),
            map_lines: ids.len(),
            matches,
            visible: visible.len(),
            detected,
        }
    }
}
