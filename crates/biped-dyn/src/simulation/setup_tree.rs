//! A [`Setup`] as a value tree (the form of a TOML file or a Python dict) and back.
//!
//! Reading ([`read_setup`]) is strict and starts from the paper: the tree's `controller.case`
//! (default `"arc"`) selects [`Setup::paper`], whose own tree is the base; the given tree is
//! merged onto it key by key, then deserialized into the Rust types and validated
//! ([`Setup::validate`]). Every error names its key path, e.g.
//! `controller.gains.phi: must be finite and > 0, got -1`. The merge checks each value
//! against the default it overrides, which is where the sizes come from (n = 9, p = 3 are the
//! robot's, not the schema's):
//! - an unknown key, or a value of another kind than the default (a string for a number, a
//!   number for a flag, a float for an integer) is an error;
//! - a number for a square matrix means that number times the identity; a number for a list
//!   of numbers means that number in every entry; a list must have the default's length;
//! - a table that names another variant of a tagged union (`method`, `mode`) replaces the
//!   default's table instead of merging with it;
//! - a default of None (an optional part that is off) takes the given value as it is.
//!
//! Writing ([`setup_tree`]) gives the full explicit tree (every matrix as a list of rows, None
//! as null). [`setup_schema`] is the JSON schema of the tree, generated from the types and
//! their doc comments.

use serde_json::Value;

use super::key_error::{KeyError, KeyProblem};
use super::setup::{ControllerCase, Setup, SetupError};

/// The tag keys of the internally tagged unions of the schema (`IntegratorChoice`:
/// `method`, `ControlTiming`: `mode`), checked against the schema by a test.
const TAGS: [&str; 2] = ["method", "mode"];

/// Reads a (possibly partial) setup tree (module doc).
///
/// # Errors
/// [`SetupError::Key`] naming the key path of the first unknown key, wrong type, wrong shape
/// or out-of-range value.
pub fn read_setup(tree: &Value) -> Result<Setup, SetupError> {
    let setup = expand_setup(tree)?;
    setup.validate()?;
    Ok(setup)
}

/// [`read_setup`] without the range checks of [`Setup::validate`]: the paper's defaults filled
/// in and every key, type and shape checked (a typed copy of a setup that is validated when it
/// is run).
///
/// # Errors
/// [`SetupError::Key`] naming the key path of the first unknown key, wrong type or shape.
pub fn expand_setup(tree: &Value) -> Result<Setup, SetupError> {
    let case = case_of(tree)?;
    let base = setup_tree(&Setup::paper(case));
    let merged = merge(&base, tree, "")?;
    Ok(serde_path_to_error::deserialize(merged).map_err(from_serde)?)
}

/// The full explicit tree of a setup.
#[must_use]
pub fn setup_tree(setup: &Setup) -> Value {
    serde_json::to_value(setup).expect("a setup serializes to a JSON tree (string keys only)")
}

/// The JSON schema of a setup tree (field names, types, doc comments as descriptions).
#[must_use]
pub fn setup_schema() -> Value {
    serde_json::to_value(schemars::schema_for!(Setup)).expect("a JSON schema is a JSON tree")
}

/// The tree's `controller.case`, default `"arc"`.
fn case_of(tree: &Value) -> Result<ControllerCase, KeyError> {
    let Some(case) = tree.get("controller").and_then(|c| c.get("case")) else {
        return Ok(ControllerCase::Arc);
    };
    case.as_str()
        .and_then(ControllerCase::from_name)
        .ok_or_else(|| {
            let names: Vec<&str> = ControllerCase::ALL.iter().map(|c| c.name()).collect();
            KeyError::new(
                "controller.case",
                KeyProblem::Invalid,
                format!(
                    "unknown controller case {} (expected one of: {})",
                    show(case),
                    names.join(", ")
                ),
            )
        })
}

/// A value as an error message quotes it (strings in single quotes, as Python prints them).
fn show(v: &Value) -> String {
    match v {
        Value::String(s) => format!("'{s}'"),
        Value::Null => "None".to_owned(),
        other => other.to_string(),
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

fn display(path: &str) -> &str {
    if path.is_empty() { "setup" } else { path }
}

/// `over` merged onto `base` at `path` (module doc).
fn merge(base: &Value, over: &Value, path: &str) -> Result<Value, KeyError> {
    let kind = |expected: &str| {
        KeyError::new(
            display(path),
            KeyProblem::Type,
            format!("expected {expected}, got {}", show(over)),
        )
    };
    match (base, over) {
        (Value::Null, _) | (_, Value::Null) => Ok(over.clone()),
        (Value::Object(b), Value::Object(o)) => {
            let switches_variant = TAGS
                .iter()
                .any(|t| matches!((b.get(*t), o.get(*t)), (Some(x), Some(y)) if x != y));
            if switches_variant {
                return Ok(over.clone());
            }
            let mut out = b.clone();
            for (key, value) in o {
                let Some(old) = b.get(key) else {
                    let keys: Vec<&str> = b.keys().map(String::as_str).collect();
                    return Err(KeyError::new(
                        join(path, key),
                        KeyProblem::Unknown,
                        format!("unknown key (expected one of: {})", keys.join(", ")),
                    ));
                };
                out.insert(key.clone(), merge(old, value, &join(path, key))?);
            }
            Ok(Value::Object(out))
        }
        (Value::Object(_), _) => Err(kind("a table (dict)")),
        (Value::Array(b), _) if b.iter().all(Value::is_array) && !b.is_empty() => {
            merge_matrix(b.len(), over, path)
        }
        (Value::Array(b), _) => merge_list(b, over, path),
        (Value::Bool(_), Value::Bool(_)) => Ok(over.clone()),
        (Value::Bool(_), _) => Err(kind("true or false")),
        (Value::Number(b), Value::Number(o)) => {
            if b.is_u64() && !o.is_u64() {
                Err(kind("a non-negative integer"))
            } else {
                Ok(over.clone())
            }
        }
        (Value::Number(b), _) if b.is_u64() => Err(kind("a non-negative integer")),
        (Value::Number(_), _) => Err(kind("a number")),
        (Value::String(_), Value::String(_)) => Ok(over.clone()),
        (Value::String(_), _) => Err(kind("a string")),
    }
}

/// An n × n matrix: a number s (s·I) or n rows of n numbers.
fn merge_matrix(n: usize, over: &Value, path: &str) -> Result<Value, KeyError> {
    let shape = |got: String| {
        KeyError::new(
            path,
            KeyProblem::Shape,
            format!("expected a number (times the identity) or a {n}x{n} nested list, got {got}"),
        )
    };
    match over {
        Value::Number(s) => {
            let s = s.as_f64().unwrap_or(f64::NAN);
            let rows = (0..n)
                .map(|i| (0..n).map(|j| if i == j { s } else { 0.0 }).collect())
                .collect::<Vec<Vec<f64>>>();
            Ok(serde_json::to_value(rows).unwrap_or(Value::Null))
        }
        Value::Array(rows) if rows.len() == n => {
            let mut out = Vec::with_capacity(n);
            for (i, row) in rows.iter().enumerate() {
                match row {
                    Value::Array(r) if r.len() == n => {
                        let zero = Value::from(0.0);
                        let base = Value::Array(vec![zero; n]);
                        out.push(merge_list(
                            base.as_array().unwrap_or(&Vec::new()),
                            row,
                            &format!("{path}[{i}]"),
                        )?);
                    }
                    Value::Array(r) => {
                        return Err(shape(format!("{} entries in row {i}", r.len())));
                    }
                    other => return Err(shape(format!("row {i} = {}", show(other)))),
                }
            }
            Ok(Value::Array(out))
        }
        Value::Array(rows) => Err(shape(format!("{} rows", rows.len()))),
        other => Err(shape(show(other))),
    }
}

/// A list of the default's length (or one number for every entry).
fn merge_list(base: &[Value], over: &Value, path: &str) -> Result<Value, KeyError> {
    match over {
        Value::Number(_) if base.iter().all(Value::is_number) => {
            Ok(Value::Array(vec![over.clone(); base.len()]))
        }
        Value::Array(items) if items.len() == base.len() => items
            .iter()
            .zip(base)
            .enumerate()
            .map(|(i, (o, b))| merge(b, o, &format!("{path}[{i}]")))
            .collect::<Result<Vec<_>, _>>()
            .map(Value::Array),
        Value::Array(items) => Err(KeyError::new(
            path,
            KeyProblem::Shape,
            format!("expected {} values, got {}", base.len(), items.len()),
        )),
        other => Err(KeyError::new(
            path,
            KeyProblem::Type,
            format!(
                "expected a list of {} values, got {}",
                base.len(),
                show(other)
            ),
        )),
    }
}

/// A deserialization error of the merged tree, at its key path.
pub(crate) fn from_serde(e: serde_path_to_error::Error<serde_json::Error>) -> KeyError {
    let path = match e.path().to_string() {
        p if p == "." => String::new(),
        p => p,
    };
    let message = e.inner().to_string();
    if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|rest| rest.strip_suffix('`'))
    {
        return KeyError::new(
            join(&path, field),
            KeyProblem::Invalid,
            "required (missing key)",
        );
    }
    let problem = if message.starts_with("invalid length") {
        KeyProblem::Shape
    } else if message.starts_with("unknown field") {
        KeyProblem::Unknown
    } else if message.starts_with("invalid type") {
        KeyProblem::Type
    } else {
        KeyProblem::Invalid
    };
    KeyError::new(display(&path), problem, message)
}
