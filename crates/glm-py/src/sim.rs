//! `simulate`: glm-sim's benchmark simulator (SPEC §3) with its truth.
use crate::convert::value_error;
use crate::scan::{PyScan, SimTruth};
use glm_io::LogScan;
use glm_sim::{Laser, Trajectory, World};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The scans of one simulated run, with the world they saw.
#[pyclass(module = "glm_lines", name = "Simulation", frozen)]
pub struct Simulation {
    /// The shots in firing order; `pose` is the true pose, `odometry` the noisy one,
    /// and `cases`, `hits`, `true_ranges` the per-beam truth.
    #[pyo3(get)]
    scans: Py<PyList>,
    /// Seed of the run.
    #[pyo3(get)]
    seed: u64,
    world: World,
}

#[pymethods]
impl Simulation {
    /// Wall end points `[x1, y1, x2, y2]`, shape (m, 4).
    #[getter]
    fn walls<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let w = self.world.walls();
        let mut a = Array2::zeros((w.len(), 4));
        for (k, wall) in w.iter().enumerate() {
            let (s, e) = (wall.start(), wall.end());
            a[(k, 0)] = s.x;
            a[(k, 1)] = s.y;
            a[(k, 2)] = e.x;
            a[(k, 3)] = e.y;
        }
        a.into_pyarray(py)
    }

    /// Wall labels (the values of `Scan.hits`), one per row of `walls`.
    #[getter]
    fn wall_labels<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self
            .world
            .walls()
            .iter()
            .map(|w| w.label() as i64)
            .collect();
        v.into_pyarray(py)
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.scans.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Simulation({} scans, {} walls, seed={})",
            self.scans.bind(py).len(),
            self.world.walls().len(),
            self.seed
        )
    }
}

/// A JSON argument: None (use `default`), a dict, JSON text, or a path to a file.
fn json_text(py: Python<'_>, v: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<String>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    if v.cast::<PyDict>().is_ok() || v.cast::<PyList>().is_ok() {
        let json = py.import("json")?;
        return Ok(Some(json.call_method1("dumps", (v,))?.extract()?));
    }
    if let Ok(s) = v.extract::<String>()
        && s.trim_start().starts_with('{')
    {
        return Ok(Some(s));
    }
    let path: std::path::PathBuf = v
        .extract()
        .map_err(|_| value_error(format!("{what} must be a dict, JSON text or a path")))?;
    std::fs::read_to_string(&path)
        .map(Some)
        .map_err(|e| pyo3::exceptions::PyIOError::new_err(format!("{}: {e}", path.display())))
}

/// Simulates a run: `world`, `trajectory` and `laser` in glm-sim's JSON formats
/// (dicts, JSON text or file paths); each defaults to the embedded benchmark (the
/// office world, its trajectory, the SICK LMS laser), and `seed` to the
/// benchmark's.
#[pyfunction]
#[pyo3(signature = (world=None, trajectory=None, laser=None, seed=glm_sim::BENCHMARK_SEED),
    text_signature = "(world=None, trajectory=None, laser=None, seed=7)")]
pub fn simulate(
    py: Python<'_>,
    world: Option<&Bound<'_, PyAny>>,
    trajectory: Option<&Bound<'_, PyAny>>,
    laser: Option<&Bound<'_, PyAny>>,
    seed: u64,
) -> PyResult<Simulation> {
    let bench = glm_sim::benchmark();
    let world = match json_text(py, world, "world")? {
        Some(t) => World::from_json(&t).map_err(value_error)?,
        None => bench.world,
    };
    let trajectory = match json_text(py, trajectory, "trajectory")? {
        Some(t) => Trajectory::from_json(&t).map_err(value_error)?,
        None => bench.trajectory,
    };
    let laser = match json_text(py, laser, "laser")? {
        Some(t) => Laser::from_json(&t).map_err(value_error)?,
        None => bench.laser,
    };
    let sim = py
        .detach(|| glm_sim::simulate(&world, &trajectory, &laser, seed))
        .map_err(value_error)?;
    let mut scans = Vec::with_capacity(sim.scans.len());
    for (k, shot) in sim.scans.iter().enumerate() {
        let scan = glm_eval::scan_from_sim(shot, &sim.laser).map_err(value_error)?;
        let mut s = LogScan::new(k, scan);
        s.pose = Some(shot.pose);
        s.odometry = Some(shot.odometry);
        let truth = SimTruth {
            cases: shot.cases.iter().map(|c| c.letter()).collect(),
            hits: shot
                .hits
                .iter()
                .map(|h| h.map_or(-1, |l| l as i64))
                .collect(),
            true_ranges: shot
                .true_ranges
                .iter()
                .map(|r| r.unwrap_or(f64::NAN))
                .collect(),
        };
        scans.push(Py::new(
            py,
            PyScan {
                inner: s,
                truth: Some(truth),
            },
        )?);
    }
    Ok(Simulation {
        scans: PyList::new(py, scans)?.unbind(),
        seed,
        world,
    })
}
