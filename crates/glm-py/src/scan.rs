//! The `Scan` class and `read_log` (every format glm-io reads, SPEC §2.1 scans).
use crate::convert::{options_from_kwargs, pose_array, value_error};
use crate::extract::{Lines, extract_scan, geometry};
use crate::options::build_extractor;
use glm_io::{LogReader, LogScan, ReadOptions};
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1};
use pyo3::exceptions::PyStopIteration;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;

/// Simulated truth of one shot (see `simulate`).
#[derive(Clone)]
pub struct SimTruth {
    pub cases: String,
    pub hits: Vec<i64>,
    pub true_ranges: Vec<f64>,
}

/// One laser scan: ranges, beam geometry, and what the log knew about it.
///
/// `Scan(ranges, angle_min, angle_increment, range_min=0.0, range_max=inf)` builds one
/// by hand; `read_log` and `simulate` return them. A reading is valid when finite,
/// positive, ≥ range_min and < range_max (NaN and ±inf are invalid, as in ROS).
#[pyclass(module = "glm_lines", name = "Scan", frozen)]
#[derive(Clone)]
pub struct PyScan {
    pub inner: LogScan,
    pub truth: Option<SimTruth>,
}

#[pymethods]
impl PyScan {
    #[new]
    #[pyo3(signature = (ranges, angle_min, angle_increment, range_min=0.0, range_max=f64::INFINITY, index=0),
        text_signature = "(ranges, angle_min, angle_increment, range_min=0.0, range_max=1e309, index=0)")]
    fn py_new(
        ranges: PyArrayLike1<'_, f64, AllowTypeChange>,
        angle_min: f64,
        angle_increment: f64,
        range_min: f64,
        range_max: f64,
        index: usize,
    ) -> PyResult<PyScan> {
        let scan = glm_extract::Scan::new(
            geometry(angle_min, angle_increment, range_min, range_max),
            ranges.as_array().to_vec(),
        )
        .map_err(value_error)?;
        Ok(PyScan {
            inner: LogScan::new(index, scan),
            truth: None,
        })
    }

    /// 0-based position of the scan in its log.
    #[getter]
    fn index(&self) -> usize {
        self.inner.index
    }

    /// Readings (m), one per beam.
    #[getter]
    fn ranges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.scan.ranges().to_vec().into_pyarray(py)
    }

    /// Beam angles (rad) in the sensor frame.
    #[getter]
    fn angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.scan.angles().to_vec().into_pyarray(py)
    }

    /// Intensities, when the log has them.
    #[getter]
    fn intensities<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner
            .scan
            .intensities()
            .map(|i| i.to_vec().into_pyarray(py))
    }

    /// Whether each reading is a point.
    #[getter]
    fn valid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.inner.scan.validity().to_vec().into_pyarray(py)
    }

    /// Sensor-frame (x, y) of each reading, NaN where invalid; shape (n, 2).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = &self.inner.scan;
        let mut a = Array2::from_elem((s.len(), 2), f64::NAN);
        for i in 0..s.len() {
            a[(i, 0)] = s.x()[i];
            a[(i, 1)] = s.y()[i];
        }
        a.into_pyarray(py)
    }

    /// Angle of the first beam (rad).
    #[getter]
    fn angle_min(&self) -> f64 {
        self.inner.scan.geometry().angle_min
    }

    /// Angle between beams (rad).
    #[getter]
    fn angle_increment(&self) -> f64 {
        self.inner.scan.geometry().angle_increment
    }

    /// Smallest valid range (m).
    #[getter]
    fn range_min(&self) -> f64 {
        self.inner.scan.geometry().range_min
    }

    /// Maximum range (m): readings at or beyond it are "no return".
    #[getter]
    fn range_max(&self) -> f64 {
        self.inner.scan.geometry().range_max
    }

    /// Time stamp (s), when the log has one.
    #[getter]
    fn stamp(&self) -> Option<f64> {
        self.inner.timestamp
    }

    /// World pose of the sensor `[x, y, theta]` (the log's, or the simulated truth).
    #[getter]
    fn pose<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.pose.as_ref().map(|p| pose_array(py, p))
    }

    /// Odometry pose `[x, y, theta]`, when the log has one.
    #[getter]
    fn odometry<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.odometry.as_ref().map(|p| pose_array(py, p))
    }

    /// Frame name, when the log has one.
    #[getter]
    fn frame_id(&self) -> Option<String> {
        self.inner.frame_id.clone()
    }

    /// Simulated only: the case of each reading ('A' no return, 'B' short, 'C' normal)
    /// as a string.
    #[getter]
    fn cases(&self) -> Option<String> {
        self.truth.as_ref().map(|t| t.cases.clone())
    }

    /// Simulated only: label of the wall each beam hit, -1 for none.
    #[getter]
    fn hits<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        self.truth.as_ref().map(|t| t.hits.clone().into_pyarray(py))
    }

    /// Simulated only: noise-free range of each beam, NaN where it hit nothing.
    #[getter]
    fn true_ranges<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.truth
            .as_ref()
            .map(|t| t.true_ranges.clone().into_pyarray(py))
    }

    /// Extracts lines from this scan with the generator of `glm extract --scan
    /// <index>` (scan_index defaults to the scan's index).
    #[pyo3(signature = (method="wsac-ge", seed=0, scan_index=None, **options))]
    fn extract(
        &self,
        py: Python<'_>,
        method: &str,
        seed: u64,
        scan_index: Option<usize>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Lines> {
        let e = build_extractor(method, &options_from_kwargs(options)?).map_err(value_error)?;
        let k = scan_index.unwrap_or(self.inner.index);
        let map = py.detach(|| extract_scan(e.as_ref(), &self.inner.scan, seed, k));
        Ok(Lines::new(map, self.inner.scan.len(), e.name(), seed, k))
    }

    fn __len__(&self) -> usize {
        self.inner.scan.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scan(index={}, {} readings, {} valid, stamp={:?})",
            self.inner.index,
            self.inner.scan.len(),
            self.inner.scan.num_valid(),
            self.inner.timestamp
        )
    }
}

/// Iterator over the scans of a log (see `read_log`).
#[pyclass(module = "glm_lines", name = "LogReader")]
pub struct PyLogReader {
    reader: Mutex<Option<LogReader>>,
    #[pyo3(get)]
    format: String,
}

#[pymethods]
impl PyLogReader {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&self, py: Python<'_>) -> PyResult<PyScan> {
        let mut guard = self
            .reader
            .lock()
            .map_err(|_| value_error("log reader poisoned"))?;
        let Some(reader) = guard.as_mut() else {
            return Err(PyStopIteration::new_err(()));
        };
        match py.detach(|| reader.next()) {
            Some(Ok(s)) => Ok(PyScan {
                inner: s,
                truth: None,
            }),
            Some(Err(e)) => {
                *guard = None;
                Err(pyo3::exceptions::PyIOError::new_err(e.to_string()))
            }
            None => {
                *guard = None;
                Err(PyStopIteration::new_err(()))
            }
        }
    }
}

/// Opens a log in any format glm-io reads (thesis .dat, CARMEN, ROS 2 bag directory,
/// MCAP, CSV, LaserScan JSON, CSM JSON), detected from the file; `topic` picks the
/// LaserScan topic of a bag or MCAP file.
#[pyfunction]
#[pyo3(signature = (path, topic=None))]
pub fn read_log(path: PathBuf, topic: Option<String>) -> PyResult<PyLogReader> {
    let options = ReadOptions {
        topic,
        ..ReadOptions::default()
    };
    let reader = glm_io::open_log(&path, &options)
        .map_err(|e| pyo3::exceptions::PyIOError::new_err(e.to_string()))?;
    Ok(PyLogReader {
        format: reader.format().to_string(),
        reader: Mutex::new(Some(reader)),
    })
}
