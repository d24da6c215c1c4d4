//! Python objects ↔ JSON-like value trees (`serde_json::Value`), schema-free: the bindings
//! know no setup field. Dicts with string keys become tables, lists and tuples lists, numpy
//! arrays (0-d, 1-d, 2-d, …) their `tolist()`, `bool` a flag, `int` and objects with
//! `__index__` (numpy integers) integers, `float` and objects with `__float__` (numpy floats)
//! numbers, `str` strings, `None` null. Anything else, and a non-finite number, is an error
//! naming the key path. The setup's meaning (defaults, checks) is
//! `biped_dyn::simulation::read_setup`'s.

use biped_dyn::simulation::{Setup, expand_setup, read_setup, setup_tree};
use numpy::PyUntypedArray;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};

use crate::errors::{ErrorKind, new_err, setup_err};

fn at(path: &str) -> &str {
    if path.is_empty() { "setup" } else { path }
}

fn number(obj: &Bound<'_, PyAny>, x: f64, path: &str) -> PyResult<Value> {
    Number::from_f64(x).map(Value::Number).ok_or_else(|| {
        new_err(
            obj.py(),
            ErrorKind::NonFinite,
            format!("{}: expected a finite number, got {x}", at(path)),
        )
    })
}

/// The value tree of a Python object; `path` names it in errors.
///
/// # Errors
/// `TypeMismatchError` for an object of no tree type (or a dict key that is not a string),
/// `NonFiniteError` for NaN or ±inf.
pub fn to_value(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    let py = obj.py();
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return int_value(obj, path);
    }
    if obj.is_instance_of::<PyFloat>() {
        return number(obj, obj.extract()?, path);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                new_err(
                    py,
                    ErrorKind::TypeMismatch,
                    format!(
                        "{}: keys must be strings, got {}",
                        at(path),
                        k.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                    ),
                )
            })?;
            let child = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            map.insert(key, to_value(&v, &child)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        return obj
            .try_iter()?
            .enumerate()
            .map(|(i, item)| to_value(&item?, &format!("{path}[{i}]")))
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array);
    }
    if obj.cast::<PyUntypedArray>().is_ok() {
        return to_value(&obj.call_method0("tolist")?, path);
    }
    if obj.hasattr("__index__")? {
        return int_value(&obj.call_method0("__index__")?, path);
    }
    if obj.hasattr("__float__")? {
        let x: f64 = obj.call_method0("__float__")?.extract()?;
        return number(obj, x, path);
    }
    let type_name = obj
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    Err(new_err(
        py,
        ErrorKind::TypeMismatch,
        format!(
            "{}: expected a number, string, flag, list or dict, got a {type_name}",
            at(path)
        ),
    ))
}

fn int_value(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    if let Ok(u) = obj.extract::<u64>() {
        return Ok(Value::from(u));
    }
    if let Ok(i) = obj.extract::<i64>() {
        return Ok(Value::from(i));
    }
    Err(new_err(
        obj.py(),
        ErrorKind::InvalidParameter,
        format!("{}: integer out of the 64-bit range", at(path)),
    ))
}

/// The Python object of a value tree (dicts, lists, floats, ints, str, bool, None).
///
/// # Errors
/// Only if Python cannot allocate.
pub fn to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// Reads a (possibly partial) setup dict through the core's one reader.
///
/// # Errors
/// The converter's errors, or the reader's key error mapped to its class.
pub fn read_setup_py(obj: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let tree = to_value(obj, "")?;
    read_setup(&tree).map_err(|e| setup_err(obj.py(), &e, ""))
}

/// The full explicit dict of a setup.
///
/// # Errors
/// Only if Python cannot allocate.
pub fn setup_py<'py>(py: Python<'py>, setup: &Setup) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, &setup_tree(setup))
}

/// Reads a setup dict without the range checks (`expand_setup`).
///
/// # Errors
/// As [`read_setup_py`], except out-of-range values.
pub fn expand_setup_py(obj: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let tree = to_value(obj, "")?;
    expand_setup(&tree).map_err(|e| setup_err(obj.py(), &e, ""))
}
