//! `extract`, `extract_batch` and the `Lines` result (SPEC §2.1 scans, §2.4–2.6
//! extractors).
use crate::convert::{options_from_kwargs, value_error};
use crate::options::build_extractor;
use glm_extract::{Extractor, LineMap, Scan, ScanGeometry};
use glm_fit::scan_rng;
use numpy::ndarray::{Array2, Array3};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayLike1, PyArrayLike2,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// The line map of one scan, as numpy arrays (one row per line).
///
/// `radius` and `angle` are the line's normal form `x cos α + y sin α = r` in the
/// sensor frame (metres, radians); `covariance[k]` is the 2×2 covariance of (r, α)
/// (the order of `radius`, `angle`, and of the CLI's JSON/CSV line maps);
/// `start`/`end` are the segment's end points (x, y); `n_points` its support;
/// `line_id` the physical line an entry is a piece of (shared by collinear pieces); `assignment[i]` the line of reading `i`
/// (-1 for none: invalid readings and unassociated points).
#[pyclass(module = "glm_lines", name = "Lines", frozen)]
pub struct Lines {
    map: LineMap,
    n: usize,
    #[pyo3(get)]
    method: String,
    #[pyo3(get)]
    seed: u64,
    #[pyo3(get)]
    scan_index: usize,
}

impl Lines {
    pub fn new(map: LineMap, n: usize, method: &str, seed: u64, scan_index: usize) -> Lines {
        Lines {
            map,
            n,
            method: method.to_string(),
            seed,
            scan_index,
        }
    }

    fn column(&self, f: impl Fn(&glm_extract::MapLine) -> f64) -> Vec<f64> {
        self.map.lines().iter().map(f).collect()
    }

    fn points(&self, f: impl Fn(&glm_extract::MapLine) -> glm_fit::Point2) -> Array2<f64> {
        let mut a = Array2::zeros((self.map.len(), 2));
        for (k, l) in self.map.lines().iter().enumerate() {
            let p = f(l);
            a[(k, 0)] = p.x;
            a[(k, 1)] = p.y;
        }
        a
    }
}

#[pymethods]
impl Lines {
    /// r: distance of each line from the sensor (m).
    #[getter]
    fn radius<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|l| l.line.r()).into_pyarray(py)
    }

    /// α: direction of each line's normal (rad).
    #[getter]
    fn angle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|l| l.line.alpha()).into_pyarray(py)
    }

    /// Covariance of (r, α) per line, shape (N, 2, 2): `[[var r, cov], [cov, var α]]`.
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let mut a = Array3::zeros((self.map.len(), 2, 2));
        for (k, l) in self.map.lines().iter().enumerate() {
            // MapLine::covariance is in (α, r) order; index 1 - i swaps to (r, α).
            for i in 0..2 {
                for j in 0..2 {
                    a[(k, i, j)] = l.covariance[(1 - i, 1 - j)];
                }
            }
        }
        a.into_pyarray(py)
    }

    /// First end point (x, y) of each segment, shape (N, 2).
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.points(|l| l.segment.start()).into_pyarray(py)
    }

    /// Last end point (x, y) of each segment, shape (N, 2).
    #[getter]
    fn end<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.points(|l| l.segment.end()).into_pyarray(py)
    }

    /// Supporting points per line.
    #[getter]
    fn n_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self
            .map
            .lines()
            .iter()
            .map(|l| l.n_points() as i64)
            .collect();
        v.into_pyarray(py)
    }

    /// The physical line each entry is a piece of: collinear pieces of one wall
    /// (e.g. both sides of a doorway) share the id; by default the entry's index.
    #[getter]
    fn line_id<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.map.lines().iter().map(|l| l.line_id as i64).collect();
        v.into_pyarray(py)
    }

    /// The line of each reading (length n), -1 where none.
    #[getter]
    fn assignment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let mut v = vec![-1i64; self.n];
        for k in 0..self.map.len() {
            for &i in self.map.support(k) {
                if let Some(slot) = v.get_mut(i) {
                    *slot = k as i64;
                }
            }
        }
        v.into_pyarray(py)
    }

    /// Valid readings on no line, increasing.
    #[getter]
    fn unassociated<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.map.unassociated().iter().map(|&i| i as i64).collect();
        v.into_pyarray(py)
    }

    fn __len__(&self) -> usize {
        self.map.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Lines({} lines, {} unassociated points, method={:?}, seed={}, scan_index={})",
            self.map.len(),
            self.map.unassociated().len(),
            self.method,
            self.seed,
            self.scan_index
        )
    }
}

/// The geometry of `extract`'s arguments, checked as `Scan::new` does.
pub fn geometry(
    angle_min: f64,
    angle_increment: f64,
    range_min: f64,
    range_max: f64,
) -> ScanGeometry {
    ScanGeometry {
        angle_min,
        angle_increment,
        range_min,
        range_max,
    }
}

/// Extracts scan `scan_index` with the CLI's generator `scan_rng(seed, name, index)`.
pub fn extract_scan(e: &dyn Extractor, scan: &Scan, seed: u64, scan_index: usize) -> LineMap {
    let mut rng = scan_rng(seed, e.name(), scan_index);
    e.extract(scan, &mut rng)
}

/// Extracts lines from one scan.
///
/// `ranges`: the readings (m), a float32/float64 array or a list; NaN, ±inf, values
/// ≤ 0, below `range_min` or at/above `range_max` are invalid (as in ROS LaserScan).
/// Beam `i` points at `angle_min + i * angle_increment` (rad). `method`: one of
/// `methods()`. `seed` and `scan_index` pick the generator of `glm extract --seed
/// <seed> --scan <scan_index>`. `**options`: fields of the method's options by name
/// (see `options(method)`); an unknown or invalid one raises ValueError naming it.
/// Returns a `Lines`.
#[pyfunction]
#[pyo3(signature = (ranges, angle_min, angle_increment, range_min=0.0, range_max=f64::INFINITY,
    method="wsac-ge", seed=0, scan_index=0, **options),
    text_signature = "(ranges, angle_min, angle_increment, range_min=0.0, range_max=1e309, method='wsac-ge', seed=0, scan_index=0, **options)")]
#[allow(clippy::too_many_arguments)]
pub fn extract(
    py: Python<'_>,
    ranges: PyArrayLike1<'_, f64, AllowTypeChange>,
    angle_min: f64,
    angle_increment: f64,
    range_min: f64,
    range_max: f64,
    method: &str,
    seed: u64,
    scan_index: usize,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Lines> {
    let e = build_extractor(method, &options_from_kwargs(options)?).map_err(value_error)?;
    let ranges = ranges.as_array().to_vec();
    let n = ranges.len();
    let scan = Scan::new(
        geometry(angle_min, angle_increment, range_min, range_max),
        ranges,
    )
    .map_err(value_error)?;
    let map = py.detach(|| extract_scan(e.as_ref(), &scan, seed, scan_index));
    Ok(Lines::new(map, n, e.name(), seed, scan_index))
}

/// Extracts lines from every row of an (m × n) array of scans sharing one geometry,
/// in parallel without the GIL; returns a list of `Lines`. Row `i` is scan
/// `scan_index + i`, so the rows of a whole log give `glm extract --all`'s lines.
/// Arguments as `extract`.
#[pyfunction]
#[pyo3(signature = (ranges, angle_min, angle_increment, range_min=0.0, range_max=f64::INFINITY,
    method="wsac-ge", seed=0, scan_index=0, **options),
    text_signature = "(ranges, angle_min, angle_increment, range_min=0.0, range_max=1e309, method='wsac-ge', seed=0, scan_index=0, **options)")]
#[allow(clippy::too_many_arguments)]
pub fn extract_batch(
    py: Python<'_>,
    ranges: PyArrayLike2<'_, f64, AllowTypeChange>,
    angle_min: f64,
    angle_increment: f64,
    range_min: f64,
    range_max: f64,
    method: &str,
    seed: u64,
    scan_index: usize,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<Lines>> {
    let e = build_extractor(method, &options_from_kwargs(options)?).map_err(value_error)?;
    let g = geometry(angle_min, angle_increment, range_min, range_max);
    let rows: Vec<Vec<f64>> = ranges.as_array().outer_iter().map(|r| r.to_vec()).collect();
    let n = ranges.as_array().ncols();
    let maps: Result<Vec<LineMap>, _> = py.detach(|| {
        rows.into_par_iter()
            .enumerate()
            .map(|(i, r)| {
                let scan = Scan::new(g, r)?;
                Ok(extract_scan(e.as_ref(), &scan, seed, scan_index + i))
            })
            .collect()
    });
    let maps = maps.map_err(|e: glm_extract::ScanError| value_error(e))?;
    Ok(maps
        .into_iter()
        .enumerate()
        .map(|(i, m)| Lines::new(m, n, e.name(), seed, scan_index + i))
        .collect())
}
