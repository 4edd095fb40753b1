//! Python bindings of GLM: the module `glm_lines` (built with maturin from
//! `crates/glm-py`).
//!
//! Scans come in as numpy arrays or lists shaped like ROS `sensor_msgs/LaserScan`
//! (SPEC §2.1: NaN and ±inf readings are invalid), line maps go out as numpy arrays
//! (SPEC §2.4–2.6 extractors), logs are read by glm-io, scans are matched by
//! glm-slam's matchers (SPEC §4) and simulated by glm-sim (SPEC §3). Every long
//! computation releases the GIL; `extract_batch` also runs in parallel (rayon).
//!
//! Results equal the `glm` CLI's: scan `k` is extracted with
//! `glm_fit::scan_rng(seed, method, k)`, and `extract(..., scan_index=k)` or
//! `Scan.extract()` on the log's scan `k` reproduces `glm extract --scan k --seed N`.
#![warn(missing_docs)]

mod convert;
mod extract;
mod matching;
mod options;
mod scan;
mod sim;

use pyo3::prelude::*;

/// The extractor names `extract` accepts.
#[pyfunction]
fn methods() -> Vec<&'static str> {
    glm_extract::names().to_vec()
}

/// The matcher names `match_scans` accepts.
#[pyfunction]
fn matchers() -> Vec<&'static str> {
    glm_slam::MATCHER_NAMES.to_vec()
}

/// The default options of `method` as a dict: the names `extract(**options)` takes.
#[pyfunction(name = "options")]
fn default_options<'py>(py: Python<'py>, method: &str) -> PyResult<Bound<'py, PyAny>> {
    let v = crate::options::default_options(method).map_err(convert::value_error)?;
    convert::from_json(py, &v)
}

/// The native module, re-exported by the `glm_lines` package.
#[pymodule]
fn _glm_lines(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(extract::extract, m)?)?;
    m.add_function(wrap_pyfunction!(extract::extract_batch, m)?)?;
    m.add_function(wrap_pyfunction!(scan::read_log, m)?)?;
    m.add_function(wrap_pyfunction!(matching::match_scans, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(methods, m)?)?;
    m.add_function(wrap_pyfunction!(default_options, m)?)?;
    m.add_function(wrap_pyfunction!(matchers, m)?)?;
    m.add_class::<extract::Lines>()?;
    m.add_class::<scan::PyScan>()?;
    m.add_class::<scan::PyLogReader>()?;
    m.add_class::<matching::Match>()?;
    m.add_class::<sim::Simulation>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
