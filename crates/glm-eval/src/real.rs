//! Line quality on real logs, where no wall truth exists (docs/formats.md, `"real"`
//! rows of `results.json`): repeatability of segments between consecutive scans in
//! the world frame of the log's reference poses, the share of valid readings the
//! lines explain, the residuals of their supporting points, and the invariants of
//! every reported line ([`glm_extract::check_map`]).
use glm_extract::{LineMap, Scan, check_map};
use glm_fit::{Line, Point2, Pose2, Segment, wrap_angle};
use serde::{Deserialize, Serialize};

/// The matching rule of [`repeatability`].
///
/// ```
/// let o = glm_eval::real::RepeatOptions::default();
/// assert_eq!((o.min_length, o.max_dalpha.to_degrees().round(), o.max_distance), (0.3, 2.0, 0.05));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RepeatOptions {
    /// Segments of the later scan shorter than this (metres) are not counted.
    pub min_length: f64,
    /// Largest angle between the two segments' lines, radians (2°).
    pub max_dalpha: f64,
    /// Largest distance from the earlier segment's midpoint to the later one's
    /// line, metres (5 cm).
    pub max_distance: f64,
}

impl Default for RepeatOptions {
    fn default() -> Self {
        RepeatOptions {
            min_length: 0.3,
            max_dalpha: 2f64.to_radians(),
            max_distance: 0.05,
        }
    }
}

/// The segments of `map` in the world frame: `world_from_scan * segment`.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::{Point2, Pose2};
/// let pts: Vec<_> = (0..6).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..6, 0.02).unwrap();
/// let w = glm_eval::real::world_segments(&map, &Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2));
/// assert!((w[0].start() - Point2::new(1.0, 1.0)).norm() < 1e-12);
/// ```
pub fn world_segments(map: &LineMap, world_from_scan: &Pose2) -> Vec<Segment> {
    map.lines()
        .iter()
        .map(|l| {
            let (a, b) = (l.segment.start(), l.segment.end());
            let (ax, ay) = world_from_scan.transform_xy(a.x, a.y);
            let (bx, by) = world_from_scan.transform_xy(b.x, b.y);
            let line = world_from_scan.transform_line(&l.line);
            Segment::new(line, Point2::new(ax, ay), Point2::new(bx, by))
        })
        .collect()
}

/// Whether segment `earlier` repeats `later` (both in one frame): their lines within
/// `max_dalpha` (directions modulo π), the midpoint of `earlier` within
/// `max_distance` of the line of `later`, and their projections onto that line
/// overlapping.
pub fn repeats(earlier: &Segment, later: &Segment, o: &RepeatOptions) -> bool {
    let (le, ll) = (line_of(earlier), line_of(later));
    let dalpha = wrap_angle(2.0 * (le.alpha() - ll.alpha())).abs() / 2.0;
    if dalpha > o.max_dalpha || ll.distance(&earlier.midpoint()) > o.max_distance {
        return false;
    }
    let t = |p: Point2| ll.coordinate(&p);
    let (a0, a1) = minmax(t(later.start()), t(later.end()));
    let (b0, b1) = minmax(t(earlier.start()), t(earlier.end()));
    a1.min(b1) > a0.max(b0)
}

fn minmax(a: f64, b: f64) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

/// The line through a segment's ends (its own line when the ends coincide).
fn line_of(s: &Segment) -> Line {
    Line::through_points(s.start(), s.end()).unwrap_or(*s.line())
}

/// Repeatability of the later scan's segments (all in one frame, e.g. the world):
/// `(repeated, counted)`, where `counted` is the number of `later` segments at least
/// `min_length` long and `repeated` those of them that some segment of `earlier`
/// [`repeats`]. A log's repeatability is Σ repeated / Σ counted over its consecutive
/// scan pairs.
///
/// ```
/// use glm_eval::real::{RepeatOptions, repeatability};
/// use glm_fit::{Point2, Segment};
/// let s = |a: (f64, f64), b: (f64, f64)| Segment::from_endpoints(Point2::new(a.0, a.1), Point2::new(b.0, b.1)).unwrap();
/// let earlier = [s((0.0, 1.0), (2.0, 1.0))];
/// // The same wall 2 cm away, a short piece, and a wall seen for the first time.
/// let later = [s((0.5, 1.02), (2.5, 1.02)), s((3.0, 0.0), (3.1, 0.0)), s((0.0, 3.0), (2.0, 3.0))];
/// assert_eq!(repeatability(&earlier, &later, &RepeatOptions::default()), (1, 2));
/// ```
pub fn repeatability(earlier: &[Segment], later: &[Segment], o: &RepeatOptions) -> (usize, usize) {
    let mut counted = 0;
    let mut repeated = 0;
    for l in later.iter().filter(|l| l.length() >= o.min_length) {
        counted += 1;
        repeated += earlier.iter().any(|e| repeats(e, l, o)) as usize;
    }
    (repeated, counted)
}

/// Per-scan figures of one map, to be summed over a log ([`RealAccumulator`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MapStats {
    /// Valid readings of the scan.
    pub valid: usize,
    /// Supporting points of all lines.
    pub supporting: usize,
    /// Σ squared residual of supporting points to their own line, m².
    pub sum_sq: f64,
    /// Lines.
    pub lines: usize,
}

/// The [`MapStats`] of `map` extracted from `scan`.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..8, 0.02).unwrap();
/// let s = glm_eval::real::map_stats(&scan, &map);
/// assert_eq!((s.valid, s.supporting, s.lines), (10, 8, 1));
/// assert!(s.sum_sq < 1e-20);
/// ```
pub fn map_stats(scan: &Scan, map: &LineMap) -> MapStats {
    let (x, y) = (scan.x(), scan.y());
    let mut st = MapStats {
        valid: scan.num_valid(),
        lines: map.len(),
        ..MapStats::default()
    };
    for (k, l) in map.lines().iter().enumerate() {
        for &i in map.support(k) {
            let e = l.line.signed_distance_xy(x[i], y[i]);
            st.sum_sq += e * e;
            st.supporting += 1;
        }
    }
    st
}

/// One method on one real log: a `"real"` row of `results.json` (docs/formats.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RealRow {
    /// The log (file name without `.log.gz`).
    pub log: String,
    /// Registry name of the extractor.
    pub method: String,
    /// Scans extracted.
    pub scans: usize,
    /// Σ repeated / Σ counted over consecutive scan pairs ([`repeatability`]); `None`
    /// without reference poses or without a counted segment.
    pub repeatability: Option<f64>,
    /// Segments counted for repeatability (later scans, ≥ 0.3 m).
    pub repeat_counted: usize,
    /// Supporting points / valid readings.
    pub explained: f64,
    /// RMS distance of supporting points to their own line, mm.
    pub rms_residual_mm: f64,
    /// Mean lines per scan.
    pub lines_per_scan: f64,
    /// Median segment length over all lines, m (0 without lines).
    pub median_length_m: f64,
    /// Median extraction time per scan, µs (one extraction at a time).
    pub median_us: f64,
    /// Largest extraction time per scan, µs.
    pub max_us: f64,
    /// Map lines that break an invariant ([`check_map`] with the extractor's gates).
    pub violations: usize,
    /// The extractor seed (per scan: [`glm_fit::scan_rng`]).
    pub seed: u64,
}

/// Accumulates one method's maps over a log, scan after scan, into a [`RealRow`].
#[derive(Debug, Clone, Default)]
pub struct RealAccumulator {
    opts: RepeatOptions,
    prev: Option<Vec<Segment>>,
    repeated: usize,
    counted: usize,
    valid: usize,
    supporting: usize,
    sum_sq: f64,
    lines: usize,
    lengths: Vec<f64>,
    times_us: Vec<f64>,
    violations: usize,
    scans: usize,
    posed: bool,
}

impl RealAccumulator {
    /// An empty accumulator with the matching rule `opts`.
    pub fn new(opts: RepeatOptions) -> RealAccumulator {
        RealAccumulator {
            opts,
            posed: true,
            ..Default::default()
        }
    }

    /// Adds the map of the next scan (in log order), its world pose if known, the
    /// extraction time (µs) and the gates to check it with.
    pub fn add(
        &mut self,
        scan: &Scan,
        map: &LineMap,
        world_from_scan: Option<&Pose2>,
        time_us: f64,
        gates: &glm_extract::ReportGates,
    ) {
        let st = map_stats(scan, map);
        self.valid += st.valid;
        self.supporting += st.supporting;
        self.sum_sq += st.sum_sq;
        self.lines += st.lines;
        self.lengths
            .extend(map.lines().iter().map(|l| l.segment.length()));
        self.times_us.push(time_us);
        self.violations += check_map(scan, map, gates).len();
        self.scans += 1;
        match world_from_scan {
            Some(p) if self.posed => {
                let now = world_segments(map, p);
                if let Some(prev) = &self.prev {
                    let (r, c) = repeatability(prev, &now, &self.opts);
                    self.repeated += r;
                    self.counted += c;
                }
                self.prev = Some(now);
            }
            _ => {
                self.posed = false;
                self.prev = None;
            }
        }
    }

    /// The row of `method` on `log`.
    pub fn finish(&self, log: &str, method: &str, seed: u64) -> RealRow {
        let median = |v: &[f64]| {
            let mut v = v.to_vec();
            v.sort_unstable_by(f64::total_cmp);
            match v.len() {
                0 => 0.0,
                n if n % 2 == 1 => v[n / 2],
                n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
            }
        };
        RealRow {
            log: log.to_string(),
            method: method.to_string(),
            scans: self.scans,
            repeatability: (self.posed && self.counted > 0)
                .then(|| self.repeated as f64 / self.counted as f64),
            repeat_counted: self.counted,
            explained: self.supporting as f64 / self.valid.max(1) as f64,
            rms_residual_mm: 1e3 * (self.sum_sq / self.supporting.max(1) as f64).sqrt(),
            lines_per_scan: self.lines as f64 / self.scans.max(1) as f64,
            median_length_m: median(&self.lengths),
            median_us: median(&self.times_us),
            max_us: self.times_us.iter().copied().fold(0.0, f64::max),
            violations: self.violations,
            seed,
        }
    }
}

/// The Markdown table of `"real"` rows (log, method, the figures).
pub fn real_table(rows: &[RealRow]) -> crate::report::Table {
    let f3 = |v: f64| format!("{v:.3}");
    crate::report::Table {
        caption: "Real logs: repeatability, explained readings, residuals, time".into(),
        headers: [
            "log",
            "method",
            "scans",
            "repeatability",
            "explained",
            "RMS residual [mm]",
            "lines/scan",
            "median length [m]",
            "median [µs]",
            "max [µs]",
            "violations",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.log.clone(),
                    r.method.clone(),
                    r.scans.to_string(),
                    r.repeatability.map_or("—".into(), f3),
                    f3(r.explained),
                    format!("{:.1}", r.rms_residual_mm),
                    format!("{:.1}", r.lines_per_scan),
                    format!("{:.2}", r.median_length_m),
                    format!("{:.0}", r.median_us),
                    format!("{:.0}", r.max_us),
                    r.violations.to_string(),
                ]
            })
            .collect(),
    }
}
