//! `match_scans`: the scan matchers of glm-slam by name.
use crate::convert::{pose_array, pose_from, value_error};
use crate::extract::extract_scan;
use crate::scan::PyScan;
use glm_extract::LineMap;
use glm_fit::Pose2;
use glm_slam::{Alignment, Keyframe};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

/// The result of `match_scans`: `pose` is `a_from_b` `[x, y, theta]` (b's sensor
/// pose in a's frame).
#[pyclass(module = "glm_lines", name = "Match", frozen)]
pub struct Match {
    a: Alignment,
    #[pyo3(get)]
    matcher: String,
}

#[pymethods]
impl Match {
    /// `a_from_b` as `[x, y, theta]`.
    #[getter]
    fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, &self.a.pose)
    }

    /// Covariance of (x, y, theta), shape (3, 3).
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let mut m = Array2::zeros((3, 3));
        for i in 0..3 {
            for j in 0..3 {
                m[(i, j)] = self.a.covariance[(i, j)];
            }
        }
        m.into_pyarray(py)
    }

    /// Fitness: fraction of b's valid points with a reference point of a within the
    /// inlier distance at the final pose (the inlier ratio, in [0, 1]).
    #[getter]
    fn fitness(&self) -> f64 {
        self.a.inlier_ratio
    }

    /// RMS of the matcher's residuals over its last pairs (m).
    #[getter]
    fn residual(&self) -> f64 {
        self.a.residual
    }

    /// Iterations run.
    #[getter]
    fn iterations(&self) -> usize {
        self.a.iterations
    }

    /// λ_min/λ_max of the translation information, in [0, 1] (near 0: a corridor).
    #[getter]
    fn observability(&self) -> f64 {
        self.a.observability
    }

    /// Unit direction the scans do not constrain, when degenerate.
    #[getter]
    fn weak_direction<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.a
            .weak_direction
            .map(|d| PyArray1::from_vec(py, vec![d.x, d.y]))
    }

    fn __repr__(&self) -> String {
        let p = &self.a.pose;
        format!(
            "Match(matcher={:?}, pose=[{:.4}, {:.4}, {:.5}], fitness={:.3}, iterations={})",
            self.matcher,
            p.x(),
            p.y(),
            p.theta(),
            self.a.inlier_ratio,
            self.a.iterations
        )
    }
}

/// Aligns scan `b` to scan `a` from `guess` (`a_from_b`; default: the relative
/// odometry when both scans have it, else the identity). Line-based matchers get
/// lines extracted with `method` and `seed` (each scan's own index).
#[pyfunction]
#[pyo3(signature = (a, b, matcher="glm", guess=None, method="wsac-ge", seed=0))]
pub fn match_scans(
    py: Python<'_>,
    a: &PyScan,
    b: &PyScan,
    matcher: &str,
    guess: Option<&Bound<'_, PyAny>>,
    method: &str,
    seed: u64,
) -> PyResult<Match> {
    let m = glm_slam::matcher(matcher).map_err(value_error)?;
    let initial = match guess {
        Some(g) if !g.is_none() => pose_from(g, "guess")?,
        _ => match (a.inner.odometry, b.inner.odometry) {
            (Some(oa), Some(ob)) => oa.inverse() * ob,
            _ => Pose2::identity(),
        },
    };
    let needs_lines = matcher == "glm" || matcher.starts_with("lines+");
    let e = if needs_lines {
        Some(glm_extract::extractor(method).map_err(value_error)?)
    } else {
        None
    };
    let alignment = py.detach(|| {
        let lines = |s: &PyScan| match &e {
            Some(e) => extract_scan(e.as_ref(), &s.inner.scan, seed, s.inner.index),
            None => LineMap::new(),
        };
        let ka = Keyframe::new(&a.inner.scan, &lines(a));
        let kb = Keyframe::new(&b.inner.scan, &lines(b));
        m.align(&ka, &kb, initial)
    });
    let a = alignment.map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(Match {
        a,
        matcher: m.name().to_string(),
    })
}
