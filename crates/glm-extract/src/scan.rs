//! Laser scans shaped like ROS `sensor_msgs/LaserScan` (SPEC §2.1).
//!
//! A reading is a *point* only when its range is finite, positive, at least
//! `range_min` and strictly below `range_max` (a reading at the maximum range means
//! "no return"). Invalid readings stay in the scan so that indices remain aligned with
//! the sensor's beams; extractors never use them as line support.
use glm_fit::{Point2, Pose2, SoaPoints};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use thiserror::Error;

/// Why a scan could not be built.
///
/// ```
/// use glm_extract::{Scan, ScanError, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.0, range_min: 0.0, range_max: 10.0 };
/// assert_eq!(Scan::new(g, vec![1.0, 2.0]), Err(ScanError::ZeroIncrement));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScanError {
    /// `angle_min` or `angle_increment` is NaN or infinite.
    #[error(
        "scan angles must be finite (angle_min {angle_min}, angle_increment {angle_increment})"
    )]
    NonFiniteAngles {
        /// The given first angle.
        angle_min: f64,
        /// The given increment.
        angle_increment: f64,
    },
    /// `angle_increment` is zero while the scan has more than one reading.
    #[error("angle_increment is zero")]
    ZeroIncrement,
    /// The range limits are not `0 ≤ range_min < range_max` (range_max may be +inf).
    #[error("invalid range limits: range_min {range_min}, range_max {range_max}")]
    InvalidRangeLimits {
        /// The given minimum range.
        range_min: f64,
        /// The given maximum range.
        range_max: f64,
    },
    /// Intensities were given, but not one per range.
    #[error("{intensities} intensities for {ranges} ranges")]
    IntensityCountMismatch {
        /// Number of ranges.
        ranges: usize,
        /// Number of intensities.
        intensities: usize,
    },
    /// Angles were given, but not one per range, or one is not finite.
    #[error("angles: {0}")]
    InvalidAngles(&'static str),
}

/// The beam geometry and range limits of a scan (the fields of ROS `LaserScan`
/// besides the readings).
///
/// ```
/// let g = glm_extract::ScanGeometry::sick_lms(); // 361 beams, −90°…+90°, 32 m
/// assert_eq!(g.range_max, 32.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanGeometry {
    /// Angle of the first beam, radians, in the sensor frame (x forward, y left).
    pub angle_min: f64,
    /// Angle between consecutive beams, radians; negative for reversed scans.
    pub angle_increment: f64,
    /// Smallest valid range, metres.
    pub range_min: f64,
    /// Maximum range, metres: readings at or beyond it are "no return".
    pub range_max: f64,
}

impl ScanGeometry {
    /// The thesis's SICK LMS209-S02: −90° … +90° at 0.5°, ranges (0, 32 m).
    ///
    /// ```
    /// let g = glm_extract::ScanGeometry::sick_lms();
    /// assert_eq!(g.angle_increment, 0.5f64.to_radians());
    /// assert_eq!(g.angle_min, -std::f64::consts::FRAC_PI_2);
    /// ```
    pub fn sick_lms() -> ScanGeometry {
        ScanGeometry {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_increment: 0.5_f64.to_radians(),
            range_min: 0.0,
            range_max: 32.0,
        }
    }

    fn validate(&self, n: usize) -> Result<(), ScanError> {
        if !self.angle_min.is_finite() || !self.angle_increment.is_finite() {
            return Err(ScanError::NonFiniteAngles {
                angle_min: self.angle_min,
                angle_increment: self.angle_increment,
            });
        }
        if self.angle_increment == 0.0 && n > 1 {
            return Err(ScanError::ZeroIncrement);
        }
        if !(self.range_min >= 0.0 && self.range_min.is_finite() && self.range_max > self.range_min)
        {
            return Err(ScanError::InvalidRangeLimits {
                range_min: self.range_min,
                range_max: self.range_max,
            });
        }
        Ok(())
    }
}

/// One range image: readings in beam order with their angles, validity, and the
/// Cartesian coordinates of the valid ones (struct of arrays, sensor frame).
///
/// ```
/// use glm_extract::{Scan, ScanGeometry};
/// let g = ScanGeometry { angle_min: 0.0, angle_increment: 0.5f64.to_radians(), range_min: 0.0, range_max: 32.0 };
/// let scan = Scan::new(g, vec![1.0, f64::NAN, 32.0, -1.0, 2.0]).unwrap();
/// assert_eq!(scan.len(), 5);
/// assert_eq!(scan.valid_indices(), &[0, 4]);
/// assert!((scan.x()[0] - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scan {
    geometry: ScanGeometry,
    ranges: Vec<f64>,
    intensities: Option<Vec<f64>>,
    angles: Vec<f64>,
    valid: Vec<bool>,
    valid_indices: Vec<usize>,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Scan {
    /// A scan with regularly spaced beams `angle_min + i · angle_increment`.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.valid_indices(), &[0, 2]); // NaN and max range are no points
    /// assert!((scan.angle(2) - std::f64::consts::PI).abs() < 1e-15);
    /// ```
    pub fn new(geometry: ScanGeometry, ranges: Vec<f64>) -> Result<Scan, ScanError> {
        geometry.validate(ranges.len())?;
        let angles = (0..ranges.len())
            .map(|i| geometry.angle_min + i as f64 * geometry.angle_increment)
            .collect();
        Ok(Scan::build(geometry, ranges, angles, None))
    }

    /// A regular scan with one intensity per reading.
    ///
    /// ```
    /// let g = glm_extract::ScanGeometry::sick_lms();
    /// assert!(glm_extract::Scan::with_intensities(g, vec![1.0, 2.0], vec![5.0]).is_err());
    /// ```
    pub fn with_intensities(
        geometry: ScanGeometry,
        ranges: Vec<f64>,
        intensities: Vec<f64>,
    ) -> Result<Scan, ScanError> {
        if intensities.len() != ranges.len() {
            return Err(ScanError::IntensityCountMismatch {
                ranges: ranges.len(),
                intensities: intensities.len(),
            });
        }
        let mut scan = Scan::new(geometry, ranges)?;
        scan.intensities = Some(intensities);
        Ok(scan)
    }

    /// A scan from polar readings with an explicit angle per beam (radians, in beam
    /// order, monotonic). `geometry.angle_min`/`angle_increment` are replaced by the
    /// first angle and the mean increment.
    ///
    /// ```
    /// let g = glm_extract::ScanGeometry::sick_lms();
    /// let s = glm_extract::Scan::from_polar(g, vec![0.0, 0.1, 0.3], vec![1.0, 1.0, 1.0]).unwrap();
    /// assert!((s.angle(2) - 0.3).abs() < 1e-15);
    /// ```
    pub fn from_polar(
        geometry: ScanGeometry,
        angles: Vec<f64>,
        ranges: Vec<f64>,
    ) -> Result<Scan, ScanError> {
        if angles.len() != ranges.len() {
            return Err(ScanError::InvalidAngles("not one angle per range"));
        }
        if angles.iter().any(|a| !a.is_finite()) {
            return Err(ScanError::InvalidAngles("an angle is not finite"));
        }
        let mut g = geometry;
        if let (Some(first), Some(last)) = (angles.first(), angles.last()) {
            g.angle_min = *first;
            if angles.len() > 1 {
                let inc = (last - first) / (angles.len() - 1) as f64;
                // Explicit angles need no regular increment: keep the given one when
                // the mean is zero (e.g. coincident points).
                if inc != 0.0 {
                    g.angle_increment = inc;
                }
            }
        }
        g.validate(ranges.len())?;
        Ok(Scan::build(g, ranges, angles, None))
    }

    /// A scan from Cartesian points in the sensor frame, in beam order; every finite
    /// point not at the origin is valid (`range_min` 0, `range_max` +inf).
    ///
    /// ```
    /// use glm_extract::Scan;
    /// use glm_fit::Point2;
    /// let s = Scan::from_points(&[Point2::new(1.0, 0.0), Point2::new(0.0, 2.0)]).unwrap();
    /// assert!((s.range(1) - 2.0).abs() < 1e-15 && s.num_valid() == 2);
    /// ```
    pub fn from_points(points: &[Point2]) -> Result<Scan, ScanError> {
        let angles: Vec<f64> = points
            .iter()
            .map(|p| {
                if p.x.is_finite() && p.y.is_finite() {
                    p.y.atan2(p.x)
                } else {
                    0.0
                }
            })
            .collect();
        let ranges = points
            .iter()
            .map(|p| {
                let r = p.coords.norm();
                if r.is_finite() { r } else { f64::NAN }
            })
            .collect();
        let g = ScanGeometry {
            angle_min: 0.0,
            angle_increment: 1.0,
            range_min: 0.0,
            range_max: f64::INFINITY,
        };
        let mut scan = Scan::from_polar(g, angles, ranges)?;
        // Keep the exact coordinates rather than the polar round trip.
        for &i in &scan.valid_indices {
            scan.x[i] = points[i].x;
            scan.y[i] = points[i].y;
        }
        Ok(scan)
    }

    fn build(
        geometry: ScanGeometry,
        ranges: Vec<f64>,
        angles: Vec<f64>,
        intensities: Option<Vec<f64>>,
    ) -> Scan {
        let n = ranges.len();
        let mut valid = vec![false; n];
        let mut valid_indices = Vec::with_capacity(n);
        let mut x = vec![f64::NAN; n];
        let mut y = vec![f64::NAN; n];
        for i in 0..n {
            let r = ranges[i];
            if r.is_finite() && r > 0.0 && r >= geometry.range_min && r < geometry.range_max {
                valid[i] = true;
                valid_indices.push(i);
                let (s, c) = angles[i].sin_cos();
                x[i] = r * c;
                y[i] = r * s;
            }
        }
        Scan {
            geometry,
            ranges,
            intensities,
            angles,
            valid,
            valid_indices,
            x,
            y,
        }
    }

    /// The beam geometry and range limits.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.geometry().range_max, 10.0);
    /// ```
    pub fn geometry(&self) -> &ScanGeometry {
        &self.geometry
    }

    /// Number of readings (valid or not).
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.len(), 4);
    /// ```
    pub fn len(&self) -> usize {
        self.ranges.len()
    }

    /// True when the scan has no readings.
    ///
    /// ```
    /// let g = glm_extract::ScanGeometry::sick_lms();
    /// assert!(glm_extract::Scan::new(g, vec![]).unwrap().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// The raw ranges, metres.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.ranges()[3], 10.0);
    /// ```
    pub fn ranges(&self) -> &[f64] {
        &self.ranges
    }

    /// Range of reading `i`, metres (may be invalid: see [`Scan::is_valid`]).
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.range(2), 2.0);
    /// ```
    pub fn range(&self, i: usize) -> f64 {
        self.ranges[i]
    }

    /// Intensities, when the source had them.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert!(scan.intensities().is_none());
    /// let s = Scan::with_intensities(g, vec![1.0], vec![7.0]).unwrap();
    /// assert_eq!(s.intensities(), Some(&[7.0][..]));
    /// ```
    pub fn intensities(&self) -> Option<&[f64]> {
        self.intensities.as_deref()
    }

    /// Beam angles, radians, sensor frame.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.angles().len(), 4);
    /// ```
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Angle of beam `i`, radians.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert!((scan.angle(1) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// ```
    pub fn angle(&self, i: usize) -> f64 {
        self.angles[i]
    }

    /// Whether reading `i` is a point (SPEC §2.1).
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert!(scan.is_valid(0) && !scan.is_valid(1) && !scan.is_valid(3));
    /// ```
    pub fn is_valid(&self, i: usize) -> bool {
        self.valid[i]
    }

    /// Validity flag of every reading.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.validity(), &[true, false, true, false]);
    /// ```
    pub fn validity(&self) -> &[bool] {
        &self.valid
    }

    /// The readings' coordinates as a glm-fit point set (every reading, NaN where
    /// invalid): restrict it to valid indices with [`SoaPoints::with_subset`] and
    /// hand it to glm-fit's estimators without copying.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// use glm_fit::{Moments, PointSet};
    /// let g = ScanGeometry { angle_min: -0.5, angle_increment: 0.1, range_min: 0.1, range_max: 10.0 };
    /// let ranges: Vec<f64> = (0..11).map(|i| 2.0 / (-0.5 + 0.1 * i as f64).cos()).collect();
    /// let scan = Scan::new(g, ranges).unwrap();
    /// let set = scan.points().with_subset(scan.valid_indices()).unwrap();
    /// assert_eq!(set.len(), 11);
    /// assert!((Moments::of(&set).line().unwrap().r() - 2.0).abs() < 1e-9); // the wall x = 2
    /// ```
    pub fn points(&self) -> SoaPoints<'_> {
        SoaPoints::new(&self.x, &self.y).expect("a scan's x and y have one entry per reading")
    }

    /// Indices of the valid readings, increasing.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.valid_indices(), &[0, 2]);
    /// ```
    pub fn valid_indices(&self) -> &[usize] {
        &self.valid_indices
    }

    /// Number of valid readings.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert_eq!(scan.num_valid(), 2);
    /// ```
    pub fn num_valid(&self) -> usize {
        self.valid_indices.len()
    }

    /// x coordinates (sensor frame, metres) of every reading; NaN where invalid.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert!((scan.x()[2] + 2.0).abs() < 1e-12 && scan.x()[1].is_nan());
    /// ```
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// y coordinates (sensor frame, metres) of every reading; NaN where invalid.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert!(scan.y()[0].abs() < 1e-12 && scan.y()[3].is_nan());
    /// ```
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Point of reading `i` in the sensor frame (NaN coordinates where invalid).
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// assert!((scan.point(0) - glm_fit::Point2::new(1.0, 0.0)).norm() < 1e-12);
    /// ```
    pub fn point(&self, i: usize) -> Point2 {
        Point2::new(self.x[i], self.y[i])
    }

    /// The valid points in beam order, sensor frame.
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// let idx: Vec<usize> = scan.valid_points().map(|(i, _)| i).collect();
    /// assert_eq!(idx, vec![0, 2]);
    /// ```
    pub fn valid_points(&self) -> impl Iterator<Item = (usize, Point2)> + '_ {
        self.valid_indices.iter().map(|&i| (i, self.point(i)))
    }

    /// The valid points transformed by `target_from_sensor` (e.g. `world_from_scan`).
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 10.0 };
    /// let scan = Scan::new(g, vec![1.0, f64::NAN, 2.0, 10.0]).unwrap();
    /// let world_from_scan = glm_fit::Pose2::new(1.0, 0.0, 0.0);
    /// let pts = scan.points_in(&world_from_scan);
    /// assert!((pts[0] - glm_fit::Point2::new(2.0, 0.0)).norm() < 1e-12);
    /// ```
    pub fn points_in(&self, target_from_sensor: &Pose2) -> Vec<Point2> {
        self.valid_points()
            .map(|(_, p)| target_from_sensor * &p)
            .collect()
    }

    /// True when the beams cover a full turn, so that the last and first readings are
    /// neighbours (lines crossing the seam are merged by the extractors).
    ///
    /// ```
    /// use glm_extract::{Scan, ScanGeometry};
    /// let g = ScanGeometry { angle_min: 0.0, angle_increment: 1f64.to_radians(), range_min: 0.1, range_max: 12.0 };
    /// assert!(Scan::new(g, vec![1.0; 360]).unwrap().wraps_around());
    /// assert!(!Scan::new(g, vec![1.0; 180]).unwrap().wraps_around());
    /// ```
    pub fn wraps_around(&self) -> bool {
        let n = self.len() as f64;
        let inc = self.geometry.angle_increment.abs();
        self.len() > 2 && n * inc >= TAU - 0.5 * inc
    }
}
