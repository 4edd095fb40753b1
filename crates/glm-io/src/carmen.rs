//! CARMEN logs (plain text or gzip): `FLASER`, `ROBOTLASER1` and `ODOM` records.
//!
//! Line formats (ranges and positions in metres, angles in radians):
//! - `FLASER n r_1 … r_n x y θ odom_x odom_y odom_θ timestamp host logger_timestamp`
//! - `ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode
//!   n r_1 … r_n n_rem rem_1 … laser_x laser_y laser_θ robot_x robot_y robot_θ tv rv
//!   forward_safety side_safety turn_axis timestamp host logger_timestamp`
//! - `ODOM x y θ tv rv accel timestamp host logger_timestamp`
//!
//! `FLASER` does not state its field of view: the beams span [`CarmenOptions::fov`]
//! (180°) from [`CarmenOptions::angle_min`] (−90°) with the step chosen by
//! [`FlaserStep`]. Other record types (`PARAM`, `NEFF`, `SYNC`, `RLASER`, …) are skipped,
//! except `PARAM robot_front_laser_max`, which is evidence for the no-return range of
//! `FLASER` scans: [`carmen_range_decision`] decides it from the data first (a log's
//! no-return code is a spike at the top of its ranges) unless
//! [`CarmenOptions::range_max`] sets it.
use crate::ReadError;
use crate::carmen_range::{RangeDecision, carmen_range_decision};
use crate::error::{Location, OptionError, ReadErrorKind, check_ranges};
use crate::log::{LogScan, MAX_BEAMS};
use crate::source::{Lines, parse_f64};
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// The angular step of `FLASER` beams, which the record does not state.
///
/// ```
/// use glm_io::FlaserStep;
/// let pi = std::f64::consts::PI;
/// assert!((FlaserStep::Auto.step(361, pi) - 0.5f64.to_radians()).abs() < 1e-15);
/// assert!((FlaserStep::Auto.step(180, pi) - 1f64.to_radians()).abs() < 1e-15);
/// assert!((FlaserStep::FovOverNMinus1.step(180, pi) - pi / 179.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FlaserStep {
    /// `fov/(n−1)` for an odd beam count (181, 361: first and last beam at the ends of
    /// the field of view), `fov/n` for an even one (180, 360). The even case follows
    /// the measurement in the data README: on intel and aces (180 beams) a 1° step fits
    /// the reference trajectories better than 180°/179; for 360 beams both agree.
    #[default]
    Auto,
    /// Always `fov/n`.
    FovOverN,
    /// Always `fov/(n−1)`.
    FovOverNMinus1,
    /// A fixed step in radians.
    Radians(f64),
}

impl FlaserStep {
    /// The step in radians for `n` beams over `fov` radians.
    pub fn step(&self, n: usize, fov: f64) -> f64 {
        let n = n.max(2) as f64;
        match self {
            FlaserStep::Auto => {
                if (n as usize) % 2 == 1 {
                    fov / (n - 1.0)
                } else {
                    fov / n
                }
            }
            FlaserStep::FovOverN => fov / n,
            FlaserStep::FovOverNMinus1 => fov / (n - 1.0),
            FlaserStep::Radians(s) => *s,
        }
    }
}

/// Options of the CARMEN reader.
///
/// ```
/// let o = glm_io::CarmenOptions::default();
/// assert_eq!(o.fov, std::f64::consts::PI);
/// assert_eq!(o.range_max, None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarmenOptions {
    /// First beam angle of `FLASER` scans, radians. Default −π/2.
    pub angle_min: f64,
    /// Field of view of `FLASER` scans, radians. Default π (180°).
    pub fov: f64,
    /// Angular step rule of `FLASER` scans. Default [`FlaserStep::Auto`].
    pub step: FlaserStep,
    /// Smallest valid range, metres. Default 0.
    pub range_min: f64,
    /// No-return range of `FLASER` scans, metres: readings at or above it are not
    /// points. Default `None`: decided from the log ([`carmen_range_decision`]: the
    /// no-return code found in the data, else an uncontradicted `PARAM
    /// robot_front_laser_max`, else [`CarmenOptions::DEFAULT_RANGE_MAX`]). `ROBOTLASER1` states its own maximum and
    /// ignores this unless set.
    pub range_max: Option<f64>,
}

impl CarmenOptions {
    /// The `FLASER` no-return range used when neither an option nor a `PARAM` sets
    /// one: 50 m, the `robot_front_laser_max` of the CSAIL log; the SICK LMS reports no
    /// return as its maximum code (81.83–81.91 m in the Radish logs, 50.0 in aces).
    ///
    /// ```
    /// assert_eq!(glm_io::CarmenOptions::DEFAULT_RANGE_MAX, 50.0);
    /// ```
    pub const DEFAULT_RANGE_MAX: f64 = 50.0;
}

impl CarmenOptions {
    /// Checks the options: `angle_min` finite, `fov` in (0, 2π], a fixed `step`
    /// finite and non-zero, `range_min` finite and ≥ 0, `range_max` (when set) above it.
    ///
    /// ```
    /// let o = glm_io::CarmenOptions { fov: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "fov");
    /// ```
    pub fn validate(&self) -> Result<(), OptionError> {
        let bad = |field, reason| Err(OptionError { field, reason });
        if !self.angle_min.is_finite() {
            return bad("angle_min", "not finite");
        }
        if !(self.fov.is_finite() && self.fov > 0.0 && self.fov <= std::f64::consts::TAU + 1e-9) {
            return bad("fov", "must be in (0, 2π]");
        }
        if let FlaserStep::Radians(s) = self.step
            && !(s.is_finite() && s != 0.0)
        {
            return bad("step", "must be finite and non-zero");
        }
        check_ranges(self.range_min, self.range_max.unwrap_or(f64::INFINITY))
    }
}

impl Default for CarmenOptions {
    fn default() -> Self {
        CarmenOptions {
            angle_min: -FRAC_PI_2,
            fov: PI,
            step: FlaserStep::Auto,
            range_min: 0.0,
            range_max: None,
        }
    }
}

/// One record of a CARMEN log that the reader understands.
///
/// ```
/// let p = std::env::temp_dir().join(format!("glm-doc-rec-{}.log", std::process::id()));
/// std::fs::write(&p, "ODOM 1 2 0.5 0 0 0 3.0 h 3.0\n").unwrap();
/// let r = glm_io::CarmenReader::open(&p, Default::default()).unwrap().next().unwrap().unwrap();
/// assert!(matches!(r, glm_io::CarmenRecord::Odom { timestamp: Some(3.0), .. }));
/// # std::fs::remove_file(&p).ok();
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum CarmenRecord {
    /// A `FLASER` or `ROBOTLASER1` scan (its `index` counts scans only).
    Laser(Box<LogScan>),
    /// An `ODOM` record: the robot's odometry pose and the log timestamp.
    Odom {
        /// `odom_from_robot`.
        odometry: Pose2,
        /// Seconds, as logged.
        timestamp: Option<f64>,
    },
}

/// Streaming reader of CARMEN logs: an iterator of [`CarmenRecord`]s (see
/// [`CarmenReader::scans`] for the scans only).
///
/// ```no_run
/// let reader = glm_io::CarmenReader::open("csail.log.gz".as_ref(), glm_io::CarmenOptions::default())?;
/// for scan in reader.scans() {
///     let scan = scan?;
///     println!("{} beams at {:?}", scan.scan.len(), scan.pose);
/// }
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub struct CarmenReader {
    lines: Lines,
    parser: Parser,
    failed: bool,
}

/// What the reader remembers between lines: its options, the no-return range of
/// `FLASER` scans, and the scans read so far.
struct Parser {
    options: CarmenOptions,
    range: RangeDecision,
    scans: usize,
}

impl CarmenReader {
    /// Opens a CARMEN log, plain or gzipped (detected by content).
    pub fn open(path: &Path, options: CarmenOptions) -> Result<CarmenReader, ReadError> {
        options
            .validate()
            .map_err(|e| ReadError::new(path, Location::File, e.into()))?;
        let range = carmen_range_decision(path, &options)?;
        Ok(CarmenReader {
            lines: Lines::open(path)?,
            parser: Parser {
                options,
                range,
                scans: 0,
            },
            failed: false,
        })
    }

    /// Only the scans, in file order.
    pub fn scans(self) -> impl Iterator<Item = Result<LogScan, ReadError>> + Send {
        self.filter_map(|r| match r {
            Ok(CarmenRecord::Laser(s)) => Some(Ok(*s)),
            Ok(CarmenRecord::Odom { .. }) => None,
            Err(e) => Some(Err(e)),
        })
    }
}

impl Parser {
    fn parse_line(&mut self, line: &str) -> Result<Option<CarmenRecord>, ReadErrorKind> {
        let mut tokens = line.split_ascii_whitespace();
        let Some(kind) = tokens.next() else {
            return Ok(None);
        };
        match kind {
            "FLASER" => self.flaser(tokens).map(Some),
            "ROBOTLASER1" => self.robotlaser(tokens).map(Some),
            "ODOM" => odom(tokens).map(Some),
            _ if kind.starts_with('#') => Ok(None),
            _ if kind
                .bytes()
                .all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_') =>
            {
                Ok(None)
            }
            _ => Err(ReadErrorKind::Syntax(format!(
                "not a CARMEN record: starts with {:?}",
                truncate(kind)
            ))),
        }
    }

    fn flaser<'a>(
        &mut self,
        tokens: impl Iterator<Item = &'a str>,
    ) -> Result<CarmenRecord, ReadErrorKind> {
        let t: Vec<&str> = tokens.collect();
        let n = declared_beams(t.first().copied(), "FLASER")?;
        // n ranges + reference pose (3) + odometry pose (3); timestamp optional.
        if t.len() != n + 7 && t.len() != n + 10 {
            // Assume the full trailer (timestamp host logger_timestamp) when it fits.
            let found = if t.len() >= 10 {
                t.len() - 10
            } else {
                t.len().saturating_sub(7)
            };
            return Err(ReadErrorKind::BeamCount { declared: n, found });
        }
        let ranges = parse_all(&t[1..1 + n], "FLASER range")?;
        let nums = |k: usize, what: &str| parse_f64(t[1 + n + k], what);
        let pose = Pose2::new(
            nums(0, "FLASER x")?,
            nums(1, "FLASER y")?,
            nums(2, "FLASER theta")?,
        );
        let odom = Pose2::new(
            nums(3, "FLASER odom_x")?,
            nums(4, "FLASER odom_y")?,
            nums(5, "FLASER odom_theta")?,
        );
        let timestamp = t
            .get(1 + n + 6)
            .map(|s| parse_f64(s, "FLASER timestamp"))
            .transpose()?;
        let o = &self.options;
        let geometry = ScanGeometry {
            angle_min: o.angle_min,
            angle_increment: o.step.step(n, o.fov),
            range_min: o.range_min,
            range_max: self.range.range_max,
        };
        let scan = Scan::new(geometry, ranges)?;
        Ok(self.laser(scan, timestamp, Some(pose), Some(odom)))
    }

    fn robotlaser<'a>(
        &mut self,
        tokens: impl Iterator<Item = &'a str>,
    ) -> Result<CarmenRecord, ReadErrorKind> {
        let t: Vec<&str> = tokens.collect();
        if t.len() < 8 {
            return Err(ReadErrorKind::Syntax(format!(
                "ROBOTLASER1 has {} fields, needs at least 8 before the ranges",
                t.len()
            )));
        }
        let num = |i: usize, what: &str| parse_f64(t[i], what);
        let start = num(1, "ROBOTLASER1 start_angle")?;
        let resolution = num(3, "ROBOTLASER1 angular_resolution")?;
        let max_range = num(4, "ROBOTLASER1 maximum_range")?;
        let n = declared_beams(Some(t[7]), "ROBOTLASER1")?;
        let after_ranges = 8 + n;
        if t.len() < after_ranges + 1 {
            return Err(ReadErrorKind::BeamCount {
                declared: n,
                found: t.len() - 8,
            });
        }
        let ranges = parse_all(&t[8..after_ranges], "ROBOTLASER1 range")?;
        let n_rem = declared_beams(Some(t[after_ranges]), "ROBOTLASER1 remissions")?;
        let p = after_ranges + 1 + n_rem; // first pose field
        if t.len() < p + 6 {
            return Err(ReadErrorKind::Syntax(format!(
                "ROBOTLASER1 with {n} ranges and {n_rem} remissions needs {} fields, has {}",
                p + 6,
                t.len()
            )));
        }
        let intensities = parse_all(&t[after_ranges + 1..p], "ROBOTLASER1 remission")?;
        let pose = Pose2::new(
            num(p, "laser_x")?,
            num(p + 1, "laser_y")?,
            num(p + 2, "laser_theta")?,
        );
        let odom = Pose2::new(
            num(p + 3, "robot_x")?,
            num(p + 4, "robot_y")?,
            num(p + 5, "robot_theta")?,
        );
        let timestamp = t
            .get(p + 11)
            .map(|s| parse_f64(s, "ROBOTLASER1 timestamp"))
            .transpose()?;
        let geometry = ScanGeometry {
            angle_min: start,
            angle_increment: resolution,
            range_min: self.options.range_min,
            range_max: self.options.range_max.unwrap_or(max_range),
        };
        let scan = if n_rem == n && n > 0 {
            Scan::with_intensities(geometry, ranges, intensities)?
        } else {
            Scan::new(geometry, ranges)?
        };
        Ok(self.laser(scan, timestamp, Some(pose), Some(odom)))
    }

    fn laser(
        &mut self,
        scan: Scan,
        timestamp: Option<f64>,
        pose: Option<Pose2>,
        odometry: Option<Pose2>,
    ) -> CarmenRecord {
        let index = self.scans;
        self.scans += 1;
        CarmenRecord::Laser(Box::new(LogScan {
            index,
            scan,
            timestamp,
            pose,
            odometry,
            frame_id: None,
        }))
    }
}

fn odom<'a>(tokens: impl Iterator<Item = &'a str>) -> Result<CarmenRecord, ReadErrorKind> {
    let t: Vec<&str> = tokens.take(7).collect();
    if t.len() < 3 {
        return Err(ReadErrorKind::Syntax(format!(
            "ODOM has {} fields, needs at least 3",
            t.len()
        )));
    }
    let odometry = Pose2::new(
        parse_f64(t[0], "ODOM x")?,
        parse_f64(t[1], "ODOM y")?,
        parse_f64(t[2], "ODOM theta")?,
    );
    let timestamp = t
        .get(6)
        .map(|s| parse_f64(s, "ODOM timestamp"))
        .transpose()?;
    Ok(CarmenRecord::Odom {
        odometry,
        timestamp,
    })
}

/// Parses every token as a number (`what` names the field for the error message).
fn parse_all(tokens: &[&str], what: &str) -> Result<Vec<f64>, ReadErrorKind> {
    let mut out = Vec::with_capacity(tokens.len());
    for tok in tokens {
        out.push(parse_f64(tok, what)?);
    }
    Ok(out)
}

fn declared_beams(token: Option<&str>, what: &str) -> Result<usize, ReadErrorKind> {
    let token =
        token.ok_or_else(|| ReadErrorKind::Syntax(format!("{what}: missing beam count")))?;
    let n: u64 = token.parse().map_err(|_| {
        ReadErrorKind::Syntax(format!(
            "{what}: beam count {:?} is not a whole number",
            truncate(token)
        ))
    })?;
    if n > MAX_BEAMS as u64 {
        return Err(ReadErrorKind::TooManyBeams {
            declared: n,
            limit: MAX_BEAMS,
        });
    }
    Ok(n as usize)
}

fn truncate(s: &str) -> &str {
    match s.char_indices().nth(24) {
        Some((i, _)) => &s[..i],
        None => s,
    }
}

impl Iterator for CarmenReader {
    type Item = Result<CarmenRecord, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        loop {
            let line = match self.lines.next_line()? {
                Ok(l) => l,
                Err(e) => {
                    self.failed = true;
                    return Some(Err(e));
                }
            };
            match self.parser.parse_line(line) {
                Ok(Some(r)) => return Some(Ok(r)),
                Ok(None) => continue,
                Err(kind) => {
                    self.failed = true;
                    return Some(Err(self.lines.error(kind)));
                }
            }
        }
    }
}

impl CarmenReader {
    /// The file being read.
    pub fn path(&self) -> &Path {
        self.lines.path()
    }

    /// How the no-return range of this log's `FLASER` scans was decided.
    pub fn range_decision(&self) -> &RangeDecision {
        &self.parser.range
    }

    /// The number of the last line read (1-based).
    pub fn line(&self) -> u64 {
        self.lines.line()
    }
}
