//! Point-set views (SPEC §1): the points an estimator reads, without copying them
//! out of the layout their owner keeps — a slice of [`Point2`], or the struct of
//! arrays (x and y slices) a laser scan holds, optionally restricted to an index
//! subset and weighted.
use crate::{FitError, Moments, Point2};

/// Points an estimator can read: `len` points, the j-th at [`PointSet::xy`] with
/// weight [`PointSet::weight`] (1 unless the set is weighted).
///
/// ```
/// use glm_fit::{Point2, PointSet};
/// let pts = [Point2::new(1.0, 2.0), Point2::new(3.0, 4.0)];
/// assert_eq!(pts[..].len(), 2);
/// assert_eq!(pts[..].xy(1), (3.0, 4.0));
/// assert_eq!(pts[..].weight(0), 1.0);
/// ```
pub trait PointSet {
    /// Number of points.
    fn len(&self) -> usize;

    /// Whether the set has no point.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Coordinates of the j-th point (j < `len`).
    fn xy(&self, j: usize) -> (f64, f64);

    /// Weight of the j-th point (j < `len`). Default 1.
    fn weight(&self, _j: usize) -> f64 {
        1.0
    }

    /// The coordinates as two contiguous arrays `(x, y)`, when the set is exactly
    /// that (unweighted, every reading, in order): loops over every point then run
    /// without index arithmetic and vectorise. Default `None`.
    fn as_soa(&self) -> Option<(&[f64], &[f64])> {
        None
    }

    /// The set as two arrays `(x, y)` and the indices `subset` into them (the j-th
    /// point is `(x[subset[j]], y[subset[j]])`), when it is exactly that (unweighted):
    /// loops then index without a branch per point. Default `None`.
    ///
    /// ```
    /// use glm_fit::{PointSet, SoaPoints};
    /// let (x, y) = ([0.0, 1.0, 2.0], [5.0, 6.0, 7.0]);
    /// let set = SoaPoints::new(&x, &y).unwrap().with_subset(&[2, 0]).unwrap();
    /// assert_eq!(set.as_soa_subset(), Some((&x[..], &y[..], &[2usize, 0][..])));
    /// assert_eq!(SoaPoints::new(&x, &y).unwrap().as_soa_subset(), None);
    /// ```
    fn as_soa_subset(&self) -> Option<(&[f64], &[f64], &[usize])> {
        None
    }
}

impl PointSet for [Point2] {
    #[inline]
    fn len(&self) -> usize {
        <[Point2]>::len(self)
    }

    #[inline]
    fn xy(&self, j: usize) -> (f64, f64) {
        (self[j].x, self[j].y)
    }
}

impl PointSet for Vec<Point2> {
    #[inline]
    fn len(&self) -> usize {
        <[Point2]>::len(self)
    }

    #[inline]
    fn xy(&self, j: usize) -> (f64, f64) {
        (self[j].x, self[j].y)
    }
}

impl<const N: usize> PointSet for [Point2; N] {
    #[inline]
    fn len(&self) -> usize {
        N
    }

    #[inline]
    fn xy(&self, j: usize) -> (f64, f64) {
        (self[j].x, self[j].y)
    }
}

/// A struct-of-arrays view: coordinates `x[i]`, `y[i]` of readings i, optionally only
/// the readings of `subset` (in its order) and weighted by `weights[i]` (indexed by
/// reading, like the coordinates). Borrowing, never copying: a scan hands its arrays
/// and the indices of one line's support to an estimator as they are.
///
/// ```
/// use glm_fit::{Moments, PointSet, SoaPoints};
/// let x = [0.0, 1.0, 9.0, 2.0];
/// let y = [1.0, 1.0, 5.0, 1.0];
/// let idx = [0, 1, 3];
/// let set = SoaPoints::new(&x, &y).unwrap().with_subset(&idx).unwrap();
/// assert_eq!((set.len(), set.xy(2)), (3, (2.0, 1.0)));
/// let line = Moments::of(&set).line().unwrap();
/// assert!((line.r() - 1.0).abs() < 1e-12); // y = 1, reading 2 left out
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoaPoints<'a> {
    x: &'a [f64],
    y: &'a [f64],
    subset: Option<&'a [usize]>,
    weights: Option<&'a [f64]>,
}

impl<'a> SoaPoints<'a> {
    /// All readings of `x`, `y` (of equal length).
    ///
    /// ```
    /// assert!(glm_fit::SoaPoints::new(&[1.0], &[1.0, 2.0]).is_err());
    /// ```
    pub fn new(x: &'a [f64], y: &'a [f64]) -> Result<SoaPoints<'a>, FitError> {
        if x.len() != y.len() {
            return Err(FitError::InvalidOption {
                name: "y",
                reason: "x and y must have the same length",
            });
        }
        Ok(SoaPoints {
            x,
            y,
            subset: None,
            weights: None,
        })
    }

    /// Only the readings `subset` (each < the number of readings), in its order.
    ///
    /// ```
    /// let s = glm_fit::SoaPoints::new(&[1.0, 2.0], &[0.0, 0.0]).unwrap();
    /// assert!(s.with_subset(&[1]).is_ok());
    /// assert!(s.with_subset(&[2]).is_err());
    /// ```
    pub fn with_subset(self, subset: &'a [usize]) -> Result<SoaPoints<'a>, FitError> {
        if subset.iter().any(|&i| i >= self.x.len()) {
            return Err(FitError::InvalidOption {
                name: "subset",
                reason: "index out of range",
            });
        }
        Ok(SoaPoints {
            subset: Some(subset),
            ..self
        })
    }

    /// Weights `weights[i]` of reading i (one per reading, finite and ≥ 0).
    ///
    /// ```
    /// let s = glm_fit::SoaPoints::new(&[1.0, 2.0], &[0.0, 0.0]).unwrap();
    /// assert!(s.with_weights(&[1.0, 0.5]).is_ok());
    /// assert!(s.with_weights(&[1.0]).is_err());
    /// assert!(s.with_weights(&[1.0, -1.0]).is_err());
    /// ```
    pub fn with_weights(self, weights: &'a [f64]) -> Result<SoaPoints<'a>, FitError> {
        if weights.len() != self.x.len() {
            return Err(FitError::WeightCountMismatch {
                points: self.x.len(),
                weights: weights.len(),
            });
        }
        if let Some(index) = weights.iter().position(|a| !(a.is_finite() && *a >= 0.0)) {
            return Err(FitError::InvalidWeight { index });
        }
        Ok(SoaPoints {
            weights: Some(weights),
            ..self
        })
    }

    /// The reading index of the j-th point.
    ///
    /// ```
    /// let s = glm_fit::SoaPoints::new(&[1.0, 2.0], &[0.0, 0.0]).unwrap();
    /// assert_eq!(s.with_subset(&[1, 0]).unwrap().index(0), 1);
    /// ```
    #[inline]
    pub fn index(&self, j: usize) -> usize {
        self.subset.map_or(j, |s| s[j])
    }
}

impl PointSet for SoaPoints<'_> {
    #[inline]
    fn len(&self) -> usize {
        self.subset.map_or(self.x.len(), <[usize]>::len)
    }

    #[inline]
    fn xy(&self, j: usize) -> (f64, f64) {
        let i = self.index(j);
        (self.x[i], self.y[i])
    }

    #[inline]
    fn weight(&self, j: usize) -> f64 {
        self.weights.map_or(1.0, |w| w[self.index(j)])
    }

    #[inline]
    fn as_soa_subset(&self) -> Option<(&[f64], &[f64], &[usize])> {
        match (self.subset, self.weights) {
            (Some(s), None) => Some((self.x, self.y, s)),
            _ => None,
        }
    }

    #[inline]
    fn as_soa(&self) -> Option<(&[f64], &[f64])> {
        match (self.subset, self.weights) {
            (None, None) => Some((self.x, self.y)),
            _ => None,
        }
    }
}

impl Moments {
    /// The moments of every point of `set` with its weight, added in order
    /// ([`Moments::add`]; the shift is the first point).
    ///
    /// ```
    /// use glm_fit::{Moments, Point2};
    /// let pts: Vec<_> = (0..5).map(|i| Point2::new(i as f64, 2.0)).collect();
    /// assert!((Moments::of(&pts[..]).line().unwrap().r() - 2.0).abs() < 1e-12);
    /// ```
    pub fn of<P: PointSet + ?Sized>(set: &P) -> Moments {
        let mut m = Moments::new();
        for j in 0..set.len() {
            let (x, y) = set.xy(j);
            m.add(x, y, set.weight(j));
        }
        m
    }
}
