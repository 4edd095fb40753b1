//! Conversions between Python values and the crates' types.
use crate::options::Overrides;
use glm_fit::Pose2;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Value};

/// A `ValueError` with `e`'s message.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The `**options` of a call as a JSON map.
pub fn options_from_kwargs(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Overrides> {
    let mut out = Map::new();
    if let Some(d) = kwargs {
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            let value = to_json(&v).map_err(|why| value_error(format!("option {name}: {why}")))?;
            out.insert(name, value);
        }
    }
    Ok(out)
}

/// A Python value (bool, int, float, str, dict, list/tuple, numpy scalar) as JSON;
/// non-finite floats become `"inf"`, `"-inf"`, `"nan"` (see `options::Lenient`).
pub fn to_json(v: &Bound<'_, PyAny>) -> Result<Value, String> {
    if v.is_none() {
        return Ok(Value::Null);
    }
    if v.is_instance_of::<PyBool>() {
        return v
            .extract::<bool>()
            .map(Value::Bool)
            .map_err(|e| e.to_string());
    }
    if v.is_instance_of::<PyInt>() {
        if let Ok(u) = v.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return v
            .extract::<i64>()
            .map(Value::from)
            .map_err(|e| e.to_string());
    }
    if v.is_instance_of::<PyFloat>() {
        let f: f64 = v.extract().map_err(|e: PyErr| e.to_string())?;
        return Ok(float(f));
    }
    if v.is_instance_of::<PyString>() {
        return v
            .extract::<String>()
            .map(Value::String)
            .map_err(|e| e.to_string());
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut m = Map::new();
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|e: PyErr| e.to_string())?;
            m.insert(k, to_json(&x)?);
        }
        return Ok(Value::Object(m));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for x in v.try_iter().map_err(|e| e.to_string())? {
            a.push(to_json(&x.map_err(|e| e.to_string())?)?);
        }
        return Ok(Value::Array(a));
    }
    // numpy scalars and anything else number-like.
    if let Ok(i) = v.extract::<i64>() {
        return Ok(Value::from(i));
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(float(f));
    }
    Err(format!(
        "unsupported value type {}",
        v.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default()
    ))
}

fn float(f: f64) -> Value {
    match serde_json::Number::from_f64(f) {
        Some(n) => Value::Number(n),
        None if f.is_nan() => Value::String("nan".into()),
        None if f > 0.0 => Value::String("inf".into()),
        None => Value::String("-inf".into()),
    }
}

/// A pose as a numpy array `[x, y, theta]`.
pub fn pose_array<'py>(py: Python<'py>, p: &Pose2) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, vec![p.x(), p.y(), p.theta()])
}

/// `[x, y, theta]` (any sequence of three numbers) as a pose.
pub fn pose_from(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Pose2> {
    let bad = || value_error(format!("{what} must be three numbers (x, y, theta)"));
    let xs: Vec<f64> = if let Ok(a) = v.cast::<PyArray1<f64>>() {
        if a.len() != 3 {
            return Err(bad());
        }
        a.to_vec().map_err(|_| bad())?
    } else {
        v.extract().map_err(|_| bad())?
    };
    if xs.len() != 3 || xs.iter().any(|x| !x.is_finite()) {
        return Err(bad());
    }
    Ok(Pose2::new(xs[0], xs[1], xs[2]))
}

/// A JSON tree as Python objects; `null` (a non-finite option default) becomes
/// `float("inf")`.
pub fn from_json<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => PyFloat::new(py, f64::INFINITY).into_any(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let items: PyResult<Vec<_>> = a.iter().map(|x| from_json(py, x)).collect();
            PyList::new(py, items?)?.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, from_json(py, x)?)?;
            }
            d.into_any()
        }
    })
}
