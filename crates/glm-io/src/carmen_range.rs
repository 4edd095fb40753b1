//! The no-return range of a CARMEN log's `FLASER` scans, decided from the data.
//!
//! `FLASER` records carry no range limit. Logs declare one with `PARAM
//! robot_front_laser_max`, but inconsistently: a log may declare 10 m while its
//! readings reach 21 m and its no-return code is 51.1 m, or write no-return as
//! 32.76x m, below the reader's 50 m default. A laser writes "no return" as one fixed
//! code, so in the data it is a spike at the top of the range histogram: many
//! readings within [`CODE_WIDTH`] of the largest value, and few just below it. The
//! reader samples the first [`SAMPLE_SCANS`] `FLASER` records and decides:
//! 1. a spike at the top is the no-return code: readings at or above the smallest
//!    value of the spike are not points, whatever a `PARAM` says;
//! 2. otherwise a `PARAM` that the data do not contradict (at most
//!    [`PARAM_TOLERANCE`] of the readings above it, or only copies of one value
//!    within [`CODE_WIDTH`], e.g. a rare no-return code) is used;
//! 3. otherwise no range is a code (+∞) when readings exceed the `PARAM`, or the
//!    reader's default when there is no `PARAM`.
use crate::ReadError;
use crate::source::Lines;
use std::path::Path;

/// `FLASER` records sampled to decide the no-return code.
pub const SAMPLE_SCANS: usize = 2000;
/// Readings within this many metres below the largest one belong to its spike (codes
/// such as 32.760…32.769 vary in their last digit).
pub const CODE_WIDTH: f64 = 0.02;
/// Least number of readings at the top for a spike to be a code.
pub const MIN_CODE_READINGS: usize = 10;
/// A spike is a code when it holds at least this many times the readings in the
/// metre below it (real returns thin out at the far end of a range image; a code is
/// one value repeated).
pub const CODE_CONTRAST: f64 = 5.0;
/// Largest share of sampled readings above a `PARAM` limit for the `PARAM` to stand.
pub const PARAM_TOLERANCE: f64 = 1e-3;

/// How the no-return range of a log's `FLASER` scans was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RangeSource {
    /// Set by [`CarmenOptions::range_max`](crate::CarmenOptions::range_max).
    Option,
    /// The no-return code found in the data (a spike at the top of the ranges).
    DetectedCode,
    /// `PARAM robot_front_laser_max`, which the data do not contradict.
    Param,
    /// The data contradict the `PARAM` and show no code: every reading is a return.
    ParamContradicted,
    /// Neither data nor `PARAM` say: the reader's default.
    Default,
}

/// The decision on a log's `FLASER` no-return range, with the evidence.
///
/// ```
/// let p = std::env::temp_dir().join(format!("glm-doc-nr-{}.log", std::process::id()));
/// let mut text = String::from("PARAM robot_front_laser_max 10 h 0\n");
/// for _ in 0..20 {
///     text += "FLASER 4 2.5 21.0 51.1 51.1 0 0 0 0 0 0 0 h 0\n";
/// }
/// std::fs::write(&p, text).unwrap();
/// let d = glm_io::carmen_range_decision(&p, &Default::default()).unwrap();
/// assert_eq!(d.source, glm_io::RangeSource::DetectedCode);
/// assert_eq!(d.range_max, 51.1);
/// assert_eq!(d.param, Some(10.0));
/// # std::fs::remove_file(&p).ok();
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeDecision {
    /// Readings at or above this are not points, metres (+∞: none is a code).
    pub range_max: f64,
    /// Why.
    pub source: RangeSource,
    /// The last `PARAM robot_front_laser_max` in the sample, if any.
    pub param: Option<f64>,
    /// The code found in the data, if any (the smallest value of the spike).
    pub code: Option<f64>,
    /// Readings at the code in the sample.
    pub code_readings: usize,
    /// The largest reading below the code (or overall, without a code).
    pub largest_return: f64,
    /// Sampled readings above the `PARAM` that are not the code.
    pub above_param: usize,
    /// Readings sampled.
    pub readings: usize,
}

impl std::fmt::Display for RangeDecision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let param = self
            .param
            .map_or("no PARAM robot_front_laser_max".to_string(), |p| {
                format!("PARAM robot_front_laser_max {p}")
            });
        match self.source {
            RangeSource::Option => write!(f, "{} m, set by option", self.range_max),
            RangeSource::DetectedCode => write!(
                f,
                "{} m: no-return code found in the data ({} of {} sampled readings; \
                 largest return {} m; {param}{})",
                self.range_max,
                self.code_readings,
                self.readings,
                self.largest_return,
                match self.param {
                    Some(p) if p != self.range_max => ", overridden",
                    _ => "",
                }
            ),
            RangeSource::Param => write!(
                f,
                "{} m from {param}; no code in the data (largest reading {} m)",
                self.range_max, self.largest_return
            ),
            RangeSource::ParamContradicted => write!(
                f,
                "none (every reading is a return): {param} is contradicted by {} of {} \
                 sampled readings above it (largest {} m) and the data show no code",
                self.above_param, self.readings, self.largest_return
            ),
            RangeSource::Default => write!(
                f,
                "{} m, the reader's default: {param} and no code in the data \
                 (largest reading {} m)",
                self.range_max, self.largest_return
            ),
        }
    }
}

/// Decides the no-return range of the `FLASER` scans of the CARMEN log at `path`
/// (see the module docs) by reading its first [`SAMPLE_SCANS`] `FLASER` records.
/// Malformed lines are skipped and a read error ends the sample (the reader reports
/// them); only a file that cannot be opened is an error here.
pub fn carmen_range_decision(
    path: &Path,
    options: &crate::CarmenOptions,
) -> Result<RangeDecision, ReadError> {
    let mut lines = Lines::open(path)?;
    let mut param = None;
    let mut ranges: Vec<f64> = Vec::new();
    let mut scans = 0;
    while scans < SAMPLE_SCANS {
        // A read error ends the sample; the reader reports it where it occurs.
        let Some(Ok(line)) = lines.next_line() else {
            break;
        };
        let mut t = line.split_ascii_whitespace();
        match t.next() {
            Some("PARAM") => {
                if t.next() == Some("robot_front_laser_max")
                    && let Some(v) = t.next().and_then(|s| s.parse::<f64>().ok())
                    && v.is_finite()
                    && v > 0.0
                {
                    param = Some(v);
                }
            }
            Some("FLASER") => {
                let Some(n) = t.next().and_then(|s| s.parse::<usize>().ok()) else {
                    continue;
                };
                if n > crate::MAX_BEAMS {
                    continue;
                }
                scans += 1;
                ranges.extend(
                    t.take(n)
                        .filter_map(|s| s.parse::<f64>().ok())
                        .filter(|v| v.is_finite() && *v > 0.0),
                );
            }
            _ => {}
        }
    }
    let mut d = decide(&mut ranges, param, crate::CarmenOptions::DEFAULT_RANGE_MAX);
    if let Some(r) = options.range_max {
        d.range_max = r;
        d.source = RangeSource::Option;
    }
    Ok(d)
}

/// The decision for the sampled positive, finite `ranges` (reordered here), the
/// log's `PARAM` and the reader's default.
pub(crate) fn decide(ranges: &mut [f64], param: Option<f64>, default: f64) -> RangeDecision {
    ranges.sort_unstable_by(|a, b| b.total_cmp(a));
    let readings = ranges.len();
    let top = ranges.first().copied().unwrap_or(0.0);
    let spike = ranges.partition_point(|&v| v >= top - CODE_WIDTH);
    let below = ranges[spike..].partition_point(|&v| v >= top - CODE_WIDTH - 1.0);
    let is_code = spike >= MIN_CODE_READINGS && spike as f64 >= CODE_CONTRAST * below as f64;
    let code = is_code.then(|| ranges[spike - 1]);
    let returns = if is_code { &ranges[spike..] } else { &*ranges };
    let largest_return = returns.first().copied().unwrap_or(0.0);
    let above_param = param.map_or(0, |p| returns.partition_point(|&v| v > p));
    let (range_max, source) = match (code, param) {
        (Some(c), _) => (c, RangeSource::DetectedCode),
        // Readings above the PARAM contradict it when there are enough of them and they
        // are returns (spread out), not a few copies of one code value.
        (None, Some(p))
            if above_param as f64 <= PARAM_TOLERANCE * readings as f64
                || returns[0] - returns[above_param - 1] <= CODE_WIDTH =>
        {
            (p, RangeSource::Param)
        }
        (None, Some(_)) => (f64::INFINITY, RangeSource::ParamContradicted),
        (None, None) => (default, RangeSource::Default),
    };
    RangeDecision {
        range_max,
        source,
        param,
        code,
        code_readings: if is_code { spike } else { 0 },
        largest_return,
        above_param,
        readings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn returns(n: usize, max: f64) -> Vec<f64> {
        // Returns spread evenly over (0.5, max].
        (0..n)
            .map(|i| 0.5 + (max - 0.5) * (i + 1) as f64 / n as f64)
            .collect()
    }

    #[test]
    fn code_above_param_wins() {
        // PARAM 10, returns up to 21 m, no-return written as 51.1.
        let mut r = returns(3000, 21.0);
        r.extend(std::iter::repeat_n(51.1, 1500));
        let d = decide(&mut r, Some(10.0), 50.0);
        assert_eq!(d.source, RangeSource::DetectedCode);
        assert_eq!(d.range_max, 51.1);
        assert!((d.largest_return - 21.0).abs() < 1e-9);
        assert!(d.above_param > 0);
    }

    #[test]
    fn varying_code_below_default() {
        // No-return as 32.76x, below the 50 m default.
        let mut r = returns(5000, 25.0);
        r.extend((0..400).map(|i| 32.760 + 0.001 * (i % 10) as f64));
        let d = decide(&mut r, None, 50.0);
        assert_eq!(d.source, RangeSource::DetectedCode);
        assert!((d.range_max - 32.760).abs() < 1e-12);
        assert_eq!(d.code_readings, 400);
    }

    #[test]
    fn param_stands_without_code_and_is_dropped_when_contradicted() {
        let mut r = returns(5000, 7.9);
        let d = decide(&mut r, Some(8.0), 50.0);
        assert_eq!((d.source, d.range_max), (RangeSource::Param, 8.0));
        // A rare code above the PARAM (too few readings for a spike) does not
        // contradict it.
        let mut r = returns(500, 7.9);
        r.extend([81.91; 3]);
        let d = decide(&mut r, Some(50.0), 50.0);
        assert_eq!((d.source, d.range_max), (RangeSource::Param, 50.0));
        let mut r = returns(5000, 21.0);
        let d = decide(&mut r, Some(10.0), 50.0);
        assert_eq!(d.source, RangeSource::ParamContradicted);
        assert_eq!(d.range_max, f64::INFINITY);
        let mut r = returns(5000, 21.0);
        let d = decide(&mut r, None, 50.0);
        assert_eq!((d.source, d.range_max), (RangeSource::Default, 50.0));
    }

    #[test]
    fn dense_far_returns_are_not_a_code() {
        // Many returns near the top (a far wall) but no single repeated value.
        let mut r = returns(2000, 10.0);
        r.extend((0..200).map(|i| 29.0 + 0.005 * i as f64));
        let d = decide(&mut r, None, 50.0);
        assert_eq!(d.source, RangeSource::Default);
        let mut empty: Vec<f64> = Vec::new();
        assert_eq!(decide(&mut empty, None, 50.0).source, RangeSource::Default);
    }
}
