//! Running extractors over a dataset of scans with ground truth, in parallel and
//! deterministically (SPEC §4; thesis §5.1.1).
//!
//! Every scan gets its own RNG seeded from (run seed, method name, scan index), so a
//! method's maps do not depend on the thread count or on which other methods ran. Only
//! the `extract_into` call is timed.
use crate::{
    BeamTruth, EvalError, LabelledWall, MethodAccumulator, MethodResult, ScanScore, ScoreOptions,
    Scorer, VisibilityOptions, visible_walls,
};
use glm_extract::{Extractor, LineMap, Scan};
use glm_fit::{Pose2, scan_rng};
use rayon::prelude::*;
use std::time::Instant;

/// One scan with its ground truth.
///
/// ```
/// use glm_eval::{BeamTruth, ScanCase};
/// use glm_extract::{Scan, ScanGeometry};
/// use glm_fit::Pose2;
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap();
/// let case = ScanCase::new(scan, Pose2::identity(), vec![BeamTruth { case_c: true, hit: None }; 361]).unwrap();
/// assert!(case.visible().is_empty());
/// ```
#[derive(Debug, Clone)]
pub struct ScanCase {
    scan: Scan,
    world_from_sensor: Pose2,
    beams: Vec<BeamTruth>,
    visible: Vec<u32>,
}

impl ScanCase {
    /// A scan, the true sensor pose and the per-beam truth (one per reading); the visible
    /// walls are filled in by [`Dataset::new`].
    ///
    /// ```
    /// use glm_eval::ScanCase;
    /// use glm_extract::{Scan, ScanGeometry};
    /// use glm_fit::Pose2;
    /// let scan = Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap();
    /// assert!(ScanCase::new(scan, Pose2::identity(), vec![]).is_err());
    /// ```
    pub fn new(
        scan: Scan,
        world_from_sensor: Pose2,
        beams: Vec<BeamTruth>,
    ) -> Result<ScanCase, EvalError> {
        if beams.len() != scan.len() {
            return Err(EvalError::TruthLength {
                scan: 0,
                truth: beams.len(),
                readings: scan.len(),
            });
        }
        Ok(ScanCase {
            scan,
            world_from_sensor,
            beams,
            visible: Vec::new(),
        })
    }

    /// The scan.
    ///
    /// ```
    /// # use glm_eval::{BeamTruth, ScanCase};
    /// # use glm_extract::{Scan, ScanGeometry};
    /// # use glm_fit::Pose2;
    /// # let scan = Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap();
    /// let c = ScanCase::new(scan, Pose2::identity(), vec![BeamTruth { case_c: true, hit: None }; 361]).unwrap();
    /// assert_eq!(c.scan().len(), 361);
    /// ```
    pub fn scan(&self) -> &Scan {
        &self.scan
    }

    /// The true pose of the sensor in the world.
    ///
    /// ```
    /// # use glm_eval::{BeamTruth, ScanCase};
    /// # use glm_extract::{Scan, ScanGeometry};
    /// # use glm_fit::Pose2;
    /// # let scan = Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap();
    /// let c = ScanCase::new(scan, Pose2::new(1.0, 2.0, 0.0), vec![BeamTruth { case_c: true, hit: None }; 361]).unwrap();
    /// assert_eq!(c.world_from_sensor().x(), 1.0);
    /// ```
    pub fn world_from_sensor(&self) -> &Pose2 {
        &self.world_from_sensor
    }

    /// The per-beam truth.
    ///
    /// ```
    /// # use glm_eval::{BeamTruth, ScanCase};
    /// # use glm_extract::{Scan, ScanGeometry};
    /// # use glm_fit::Pose2;
    /// # let scan = Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap();
    /// let c = ScanCase::new(scan, Pose2::identity(), vec![BeamTruth { case_c: false, hit: None }; 361]).unwrap();
    /// assert!(!c.beams()[0].case_c);
    /// ```
    pub fn beams(&self) -> &[BeamTruth] {
        &self.beams
    }

    /// Labels of the walls visible in this scan (increasing).
    ///
    /// ```
    /// # use glm_eval::{BeamTruth, ScanCase};
    /// # use glm_extract::{Scan, ScanGeometry};
    /// # use glm_fit::Pose2;
    /// # let scan = Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap();
    /// let c = ScanCase::new(scan, Pose2::identity(), vec![BeamTruth { case_c: true, hit: None }; 361]).unwrap();
    /// assert!(c.visible().is_empty());
    /// ```
    pub fn visible(&self) -> &[u32] {
        &self.visible
    }
}

/// A benchmark: walls, scans with truth, and the scorer.
///
/// ```
/// use glm_eval::{Dataset, LabelledWall};
/// use glm_fit::{Point2, Segment};
/// let w = LabelledWall::new(0, Segment::from_endpoints(Point2::new(2.0, -1.0), Point2::new(2.0, 1.0)).unwrap()).unwrap();
/// let d = Dataset::new("tiny", vec![w], vec![], Default::default(), Default::default()).unwrap();
/// assert_eq!(d.labels(), vec![0]);
/// ```
#[derive(Debug, Clone)]
pub struct Dataset {
    name: String,
    scorer: Scorer,
    cases: Vec<ScanCase>,
}

impl Dataset {
    /// Builds a dataset and computes each scan's visible walls.
    ///
    /// ```
    /// use glm_eval::{Dataset, ScoreOptions};
    /// let bad = ScoreOptions { max_d_r: -1.0, ..Default::default() };
    /// assert!(Dataset::new("x", vec![], vec![], bad, Default::default()).is_err());
    /// ```
    pub fn new(
        name: &str,
        walls: Vec<LabelledWall>,
        mut cases: Vec<ScanCase>,
        score: ScoreOptions,
        visibility: VisibilityOptions,
    ) -> Result<Dataset, EvalError> {
        let scorer = Scorer::new(walls, score)?;
        visibility.validate()?;
        for (i, c) in cases.iter_mut().enumerate() {
            let walls = scorer.walls_in_sensor(&c.world_from_sensor);
            c.visible = visible_walls(&walls, c.scan.angles(), &c.beams, &visibility).map_err(
                |e| match e {
                    EvalError::TruthLength {
                        truth, readings, ..
                    } => EvalError::TruthLength {
                        scan: i,
                        truth,
                        readings,
                    },
                    e => e,
                },
            )?;
        }
        Ok(Dataset {
            name: name.to_string(),
            scorer,
            cases,
        })
    }

    /// The dataset's name (the `world` field of results.json).
    ///
    /// ```
    /// let d = glm_eval::Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
    /// assert_eq!(d.name(), "w");
    /// ```
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The scorer (walls and thresholds).
    ///
    /// ```
    /// let d = glm_eval::Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
    /// assert!(d.scorer().walls().is_empty());
    /// ```
    pub fn scorer(&self) -> &Scorer {
        &self.scorer
    }

    /// The scans with their truth.
    ///
    /// ```
    /// let d = glm_eval::Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
    /// assert!(d.cases().is_empty());
    /// ```
    pub fn cases(&self) -> &[ScanCase] {
        &self.cases
    }

    /// Keeps only the first `n` scans.
    ///
    /// ```
    /// let mut d = glm_eval::Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
    /// d.truncate(5);
    /// assert!(d.cases().is_empty());
    /// ```
    pub fn truncate(&mut self, n: usize) {
        self.cases.truncate(n);
    }

    /// The wall labels, increasing.
    ///
    /// ```
    /// let d = glm_eval::Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
    /// assert!(d.labels().is_empty());
    /// ```
    pub fn labels(&self) -> Vec<u32> {
        let mut l: Vec<u32> = self.scorer.walls().iter().map(|w| w.label()).collect();
        l.sort_unstable();
        l
    }
}

/// One method's run: its summary and the score of every scan (scan order).
///
/// ```
/// let r = glm_eval::MethodRun { result: glm_eval::MethodAccumulator::new("m", &[]).finish(), scans: vec![], panicked: vec![] };
/// assert!(r.scans.is_empty());
/// ```
#[derive(Debug, Clone)]
pub struct MethodRun {
    /// The summary (one entry of results.json).
    pub result: MethodResult,
    /// Per-scan scores, in scan order.
    pub scans: Vec<ScanScore>,
    /// Indices of the scans on which the extractor panicked (scored as empty maps).
    pub panicked: Vec<usize>,
}

/// Runs `extractor` on every scan of `data` on the current rayon pool, scores each
/// map and times each extract call; `tick` is called once per scan (for a progress
/// bar). The result does not depend on the thread count. An extractor that panics on
/// a scan is caught: that scan counts as an empty map and is listed in
/// [`MethodRun::panicked`].
///
/// ```
/// use glm_eval::{Dataset, run_method};
/// use glm_extract::{Extractor, LineMap, Scan};
/// struct Nothing;
/// impl Extractor for Nothing {
///     fn name(&self) -> &str { "nothing" }
///     fn extract_into(&self, _: &Scan, _: &mut glm_fit::GlmRng, out: &mut LineMap) { out.clear(); }
/// }
/// let d = Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
/// let r = run_method(&Nothing, &d, 1, &|| {});
/// assert_eq!(r.result.lines_total, 0);
/// ```
pub fn run_method(
    extractor: &dyn Extractor,
    data: &Dataset,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> MethodRun {
    let name = extractor.name();
    let per_scan: Vec<(ScanScore, f64, bool)> = data
        .cases
        .par_iter()
        .enumerate()
        .map_init(LineMap::new, |map, (i, c)| {
            let mut rng = scan_rng(seed, name, i);
            let t0 = Instant::now();
            // A panicking extractor must not take the whole benchmark down: the scan
            // then counts as an empty map and the panic is reported.
            let ok = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                extractor.extract_into(&c.scan, &mut rng, map)
            }))
            .is_ok();
            let dt = t0.elapsed().as_secs_f64();
            if !ok {
                map.clear();
            }
            let s = data.scorer.score(&c.world_from_sensor, map, &c.visible);
            tick();
            (s, dt, !ok)
        })
        .collect();
    let mut acc = MethodAccumulator::new(name, &data.labels());
    for (s, dt, _) in &per_scan {
        acc.add(s, *dt);
    }
    MethodRun {
        result: acc.finish(),
        panicked: per_scan
            .iter()
            .enumerate()
            .filter(|(_, p)| p.2)
            .map(|(i, _)| i)
            .collect(),
        scans: per_scan.into_iter().map(|(s, _, _)| s).collect(),
    }
}

/// The map `extractor` gives for scan `index` of `data` in a run with `seed` — the same
/// map [`run_method`] scored (same per-scan RNG). `None` when `index` is out of range.
///
/// ```
/// use glm_eval::{Dataset, extract_case};
/// # use glm_extract::{Extractor, LineMap, Scan};
/// # struct Nothing;
/// # impl Extractor for Nothing {
/// #     fn name(&self) -> &str { "nothing" }
/// #     fn extract_into(&self, _: &Scan, _: &mut glm_fit::GlmRng, out: &mut LineMap) { out.clear(); }
/// # }
/// let d = Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
/// assert!(extract_case(&Nothing, &d, 1, 0).is_none());
/// ```
pub fn extract_case(
    extractor: &dyn Extractor,
    data: &Dataset,
    seed: u64,
    index: usize,
) -> Option<LineMap> {
    let c = data.cases.get(index)?;
    let mut rng = scan_rng(seed, extractor.name(), index);
    Some(extractor.extract(&c.scan, &mut rng))
}
