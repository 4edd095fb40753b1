//! The `results.json` schema (docs/formats.md, "Evaluation results") and the per-method
//! accumulation of scan scores into it (SPEC §4, tables 3.1, 5.3, 5.4).
use crate::real::RealRow;
use crate::slam::SlamRow;
use crate::{EvalError, ScanScore};
use serde::{Deserialize, Serialize};

/// The whole `results.json` file: the benchmark's [`Results`] (absent when only
/// `glm-eval slam` wrote it) and the rows of `glm-eval slam` under `"slam"`
/// (docs/formats.md). Other top-level keys are ignored on reading.
///
/// ```
/// use glm_eval::{Results, ResultsFile};
/// let r = Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let f = ResultsFile { benchmark: Some(r.clone()), ..Default::default() };
/// let text = f.to_json().unwrap();
/// assert_eq!(text, r.to_json().unwrap());
/// assert_eq!(ResultsFile::from_json(&text).unwrap(), f);
/// assert_eq!(ResultsFile::from_json("{}").unwrap(), ResultsFile::default());
/// assert!(ResultsFile::from_json(r#"{"seed": 1}"#).is_err()); // half a benchmark
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ResultsFile {
    /// The benchmark's results, if it ran.
    #[serde(flatten)]
    pub benchmark: Option<Results>,
    /// The rows of `glm-eval slam`, in the order they were written.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub slam: Vec<SlamRow>,
    /// The rows of `glm-eval real` (one per log and method).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub real: Vec<RealRow>,
    /// The benchmark over every seed of the run (the figures of the report's tables
    /// 5.4 and 3.1); `benchmark` is its first seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub over_seeds: Option<crate::OverSeeds>,
}

impl ResultsFile {
    /// Parses `results.json` text.
    pub fn from_json(text: &str) -> Result<ResultsFile, EvalError> {
        let json = |e: serde_json::Error| EvalError::Json(e.to_string());
        let file: ResultsFile = serde_json::from_str(text).map_err(json)?;
        if file.benchmark.is_none() {
            // A flattened `Option` reads as `None` whatever the fields hold: when any
            // benchmark field is present, parse them for the error it hides.
            #[derive(Deserialize)]
            struct Fields {
                seed: Option<serde::de::IgnoredAny>,
                scans: Option<serde::de::IgnoredAny>,
                world: Option<serde::de::IgnoredAny>,
                methods: Option<serde::de::IgnoredAny>,
            }
            let f: Fields = serde_json::from_str(text).map_err(json)?;
            if f.seed.is_some() || f.scans.is_some() || f.world.is_some() || f.methods.is_some() {
                Results::from_json(text)?;
            }
        }
        Ok(file)
    }

    /// Pretty JSON text (ends with a newline).
    pub fn to_json(&self) -> Result<String, EvalError> {
        let mut s =
            serde_json::to_string_pretty(self).map_err(|e| EvalError::Json(e.to_string()))?;
        s.push('\n');
        Ok(s)
    }

    /// Adds `rows`, each replacing an existing row of the same dataset and matcher.
    ///
    /// ```
    /// # let row = |m: &str| glm_eval::slam::SlamRow { dataset: "d".into(), matcher: m.into(), guess: "odometry".into(), scans: 2, rpe_trans_mean_m: 0.0, rpe_trans_std_m: 0.0, rpe_rot_mean_deg: 0.0, rpe_rot_std_deg: 0.0, rpe_all_trans_mean_m: 0.0, rpe_all_rot_mean_deg: 0.0, ate_m: None, mean_ms: 0.0, max_ms: 0.0, extract_mean_ms: 0.0, failures: 0, success_rate: 1.0, rotation_slope: f64::NAN, summary: None };
    /// let mut f = glm_eval::ResultsFile::default();
    /// f.put_slam_rows(&[row("icp"), row("glm")]);
    /// f.put_slam_rows(&[row("icp")]);
    /// assert_eq!(f.slam.iter().map(|r| r.matcher.as_str()).collect::<Vec<_>>(), ["glm", "icp"]);
    /// ```
    pub fn put_slam_rows(&mut self, rows: &[SlamRow]) {
        for r in rows {
            self.slam
                .retain(|v| v.dataset != r.dataset || v.matcher != r.matcher);
            self.slam.push(r.clone());
        }
    }

    /// Adds `rows`, each replacing an existing row of the same log and method.
    pub fn put_real_rows(&mut self, rows: &[RealRow]) {
        for r in rows {
            self.real.retain(|v| v.log != r.log || v.method != r.method);
            self.real.push(r.clone());
        }
    }
}

/// Everything one benchmark run measured: the `results.json` file. Top-level keys
/// other than these (the `"slam"` rows of `glm-eval slam`) are ignored on reading;
/// inside `methods` unknown keys are errors.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "benchmark".into(), methods: vec![] };
/// let back = glm_eval::Results::from_json(&r.to_json().unwrap()).unwrap();
/// assert_eq!(back, r);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// Seed of the simulation (and of the per-scan extractor RNGs).
    pub seed: u64,
    /// Number of scans scored.
    pub scans: usize,
    /// The world: `"benchmark"` for the embedded benchmark world, else the world file.
    pub world: String,
    /// One entry per method, in the order they ran.
    pub methods: Vec<MethodResult>,
}

impl Results {
    /// Pretty JSON text (ends with a newline).
    ///
    /// ```
    /// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
    /// assert!(r.to_json().unwrap().contains("\"seed\": 1"));
    /// ```
    pub fn to_json(&self) -> Result<String, EvalError> {
        let mut s =
            serde_json::to_string_pretty(self).map_err(|e| EvalError::Json(e.to_string()))?;
        s.push('\n');
        Ok(s)
    }

    /// The JSON text of these results with the `"slam"` and `"real"` rows of an existing
    /// `results.json` (`existing`, if any) carried over, so that the benchmark and
    /// `glm-eval slam` can share one file. Without such rows this is [`Results::to_json`].
    /// An `existing` text that is not a [`ResultsFile`] is an error.
    ///
    /// ```
    /// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
    /// let merged = r.to_json_keeping_slam(Some(r#"{"slam": [], "seed": 9, "scans": 0, "world": "x", "methods": []}"#)).unwrap();
    /// let v: serde_json::Value = serde_json::from_str(&merged).unwrap();
    /// assert_eq!(v["seed"], 1);
    /// assert_eq!(r.to_json_keeping_slam(None).unwrap(), r.to_json().unwrap());
    /// assert!(r.to_json_keeping_slam(Some("[1]")).is_err());
    /// ```
    pub fn to_json_keeping_slam(&self, existing: Option<&str>) -> Result<String, EvalError> {
        let (slam, real) = match existing {
            Some(t) => {
                let f = ResultsFile::from_json(t)?;
                (f.slam, f.real)
            }
            None => (Vec::new(), Vec::new()),
        };
        ResultsFile {
            benchmark: Some(self.clone()),
            slam,
            real,
            over_seeds: None,
        }
        .to_json()
    }

    /// Parses `results.json` text.
    ///
    /// ```
    /// assert!(glm_eval::Results::from_json("{").is_err());
    /// ```
    pub fn from_json(text: &str) -> Result<Results, EvalError> {
        serde_json::from_str(text).map_err(|e| EvalError::Json(e.to_string()))
    }

    /// The result of the method named `name`, if it ran.
    ///
    /// ```
    /// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
    /// assert!(r.method("smsm").is_none());
    /// ```
    pub fn method(&self, name: &str) -> Option<&MethodResult> {
        self.methods.iter().find(|m| m.name == name)
    }
}

/// The scores of one method over all scans. Fractions are in [0, 1]; a mean over no
/// correspondence is `null`.
///
/// ```
/// let m = glm_eval::MethodAccumulator::new("x", &[0]).finish();
/// assert_eq!(m.name, "x");
/// assert_eq!(m.lines_total, 0);
/// assert!(m.mean_abs_dr_mm.is_none());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MethodResult {
    /// Registry name of the method.
    pub name: String,
    /// Mean wall-clock time of one extract call (ms).
    pub mean_ms: f64,
    /// Median time of one extract call (ms).
    pub median_ms: f64,
    /// Largest time of one extract call (ms).
    pub max_ms: f64,
    /// n_t: extracted lines over all scans.
    pub lines_total: usize,
    /// Map lines with a corresponding wall: the pieces of one fit (entries sharing a
    /// `line_id`) count once per scan.
    pub lines_associated: usize,
    /// n_s: extracted segments (map entries) with a corresponding wall, the count
    /// assertiveness uses.
    #[serde(default)]
    pub segments_associated: usize,
    /// a = n_s / n_t, the thesis's assertiveness (= precision); 0 when n_t = 0.
    pub assertiveness: f64,
    /// Visible walls detected / visible walls, over all scans; 0 when none visible.
    pub recall: f64,
    /// Harmonic mean of assertiveness and recall; 0 when both are 0.
    pub f1: f64,
    /// Mean |Δr| over all correspondences (mm).
    pub mean_abs_dr_mm: Option<f64>,
    /// Mean |Δα| over all correspondences (°).
    pub mean_abs_da_deg: Option<f64>,
    /// Standard deviation of the signed Δr over all correspondences (cm).
    pub sigma_dr_cm: Option<f64>,
    /// Standard deviation of the signed Δα over all correspondences (°).
    pub sigma_da_deg: Option<f64>,
    /// One entry per wall of the world, by increasing label.
    pub per_wall: Vec<WallResult>,
}

/// The scores of one method on one wall (table 5.3).
///
/// ```
/// let w = glm_eval::WallResult { label: 3, found: 0, mean_abs_dr_mm: None, mean_abs_da_deg: None };
/// assert_eq!(w.found, 0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallResult {
    /// The wall's label.
    pub label: u32,
    /// Number of extracted lines (over all scans) that correspond to this wall; 0 means
    /// never found ("—" in table 5.3).
    pub found: usize,
    /// Mean |Δr| of those lines (mm); `null` when never found.
    pub mean_abs_dr_mm: Option<f64>,
    /// Mean |Δα| of those lines (°); `null` when never found.
    pub mean_abs_da_deg: Option<f64>,
}

#[derive(Debug, Clone, Copy, Default)]
struct ErrSums {
    n: usize,
    abs_dr: f64,
    abs_da: f64,
    dr: f64,
    da: f64,
    dr2: f64,
    da2: f64,
}

impl ErrSums {
    fn add(&mut self, d_r: f64, d_alpha: f64) {
        self.n += 1;
        self.abs_dr += d_r.abs();
        self.abs_da += d_alpha.abs();
        self.dr += d_r;
        self.da += d_alpha;
        self.dr2 += d_r * d_r;
        self.da2 += d_alpha * d_alpha;
    }
    fn mean(sum: f64, n: usize) -> Option<f64> {
        (n > 0).then(|| sum / n as f64)
    }
    fn sd(sum: f64, sum2: f64, n: usize) -> Option<f64> {
        // Sample standard deviation (n − 1); 0 for a single value.
        match n {
            0 => None,
            1 => Some(0.0),
            _ => {
                let m = sum / n as f64;
                Some(((sum2 - n as f64 * m * m) / (n - 1) as f64).max(0.0).sqrt())
            }
        }
    }
}

/// Accumulates scan scores and extract times of one method, in scan order, into a
/// [`MethodResult`]. Sums run sequentially so the result is identical bit for bit for
/// any thread count.
///
/// ```
/// use glm_eval::{Correspondence, MethodAccumulator, ScanScore};
/// let mut acc = MethodAccumulator::new("m", &[0, 1]);
/// let m = Correspondence { line: 0, label: 1, d_r: 0.004, d_alpha: 0.0, similarity: 1.0 };
/// acc.add(&ScanScore { lines: 2, matches: vec!(m), map_lines: 1, visible: 1, detected: 1 }, 0.001);
/// let r = acc.finish();
/// assert_eq!(r.assertiveness, 0.5);
/// assert_eq!(r.recall, 1.0);
/// assert!((r.mean_abs_dr_mm.unwrap() - 4.0).abs() < 1e-12);
/// assert_eq!(r.per_wall[1].found, 1);
/// ```
#[derive(Debug, Clone)]
pub struct MethodAccumulator {
    name: String,
    labels: Vec<u32>,
    per_wall: Vec<ErrSums>,
    all: ErrSums,
    lines: usize,
    map_lines: usize,
    visible: usize,
    detected: usize,
    times_s: Vec<f64>,
}

impl MethodAccumulator {
    /// An empty accumulator for method `name` over walls `labels`.
    ///
    /// ```
    /// let acc = glm_eval::MethodAccumulator::new("m", &[2, 0, 1]);
    /// assert_eq!(acc.finish().per_wall[0].label, 0);
    /// ```
    pub fn new(name: &str, labels: &[u32]) -> MethodAccumulator {
        let mut labels = labels.to_vec();
        labels.sort_unstable();
        labels.dedup();
        MethodAccumulator {
            name: name.to_string(),
            per_wall: vec![ErrSums::default(); labels.len()],
            labels,
            all: ErrSums::default(),
            lines: 0,
            map_lines: 0,
            visible: 0,
            detected: 0,
            times_s: Vec::new(),
        }
    }

    /// Adds one scan's score and the time of its extract call (s).
    ///
    /// ```
    /// let mut acc = glm_eval::MethodAccumulator::new("m", &[]);
    /// acc.add(&Default::default(), 0.002);
    /// assert!((acc.finish().max_ms - 2.0).abs() < 1e-12);
    /// ```
    pub fn add(&mut self, score: &ScanScore, time_s: f64) {
        self.lines += score.lines;
        self.map_lines += score.map_lines;
        self.visible += score.visible;
        self.detected += score.detected;
        self.times_s.push(time_s);
        for m in &score.matches {
            self.all.add(m.d_r, m.d_alpha);
            if let Ok(k) = self.labels.binary_search(&m.label) {
                self.per_wall[k].add(m.d_r, m.d_alpha);
            }
        }
    }

    /// The summary.
    ///
    /// ```
    /// let r = glm_eval::MethodAccumulator::new("m", &[]).finish();
    /// assert_eq!(r.f1, 0.0);
    /// ```
    pub fn finish(&self) -> MethodResult {
        let frac = |a: usize, b: usize| if b > 0 { a as f64 / b as f64 } else { 0.0 };
        let precision = frac(self.all.n, self.lines);
        let recall = frac(self.detected, self.visible);
        let f1 = if precision + recall > 0.0 {
            2.0 * precision * recall / (precision + recall)
        } else {
            0.0
        };
        let mut t: Vec<f64> = self.times_s.iter().map(|s| s * 1e3).collect();
        t.sort_by(f64::total_cmp);
        let mean_ms = if t.is_empty() {
            0.0
        } else {
            t.iter().sum::<f64>() / t.len() as f64
        };
        let median_ms = match t.len() {
            0 => 0.0,
            n if n % 2 == 1 => t[n / 2],
            n => 0.5 * (t[n / 2 - 1] + t[n / 2]),
        };
        let max_ms = t.last().copied().unwrap_or(0.0);
        let a = &self.all;
        MethodResult {
            name: self.name.clone(),
            mean_ms,
            median_ms,
            max_ms,
            lines_total: self.lines,
            lines_associated: self.map_lines,
            segments_associated: a.n,
            assertiveness: precision,
            recall,
            f1,
            mean_abs_dr_mm: ErrSums::mean(a.abs_dr, a.n).map(|v| v * 1e3),
            mean_abs_da_deg: ErrSums::mean(a.abs_da, a.n).map(f64::to_degrees),
            sigma_dr_cm: ErrSums::sd(a.dr, a.dr2, a.n).map(|v| v * 1e2),
            sigma_da_deg: ErrSums::sd(a.da, a.da2, a.n).map(f64::to_degrees),
            per_wall: self
                .labels
                .iter()
                .zip(&self.per_wall)
                .map(|(&label, w)| WallResult {
                    label,
                    found: w.n,
                    mean_abs_dr_mm: ErrSums::mean(w.abs_dr, w.n).map(|v| v * 1e3),
                    mean_abs_da_deg: ErrSums::mean(w.abs_da, w.n).map(f64::to_degrees),
                })
                .collect(),
        }
    }
}
