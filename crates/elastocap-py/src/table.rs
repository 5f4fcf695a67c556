//! Python values to TOML: a scene given as a dict is validated as the same
//! TOML file would be.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::scene_input;

/// A Python value as TOML; `None` (Python's None) means "absent".
pub fn py_to_toml(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Option<toml::Value>> {
    let py = obj.py();
    let bad = |what: &str| {
        let shown = obj
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_else(|_| "?".into());
        scene_input(
            py,
            "wrong_type",
            field,
            obj.clone(),
            format!("{field} = {shown} {what}; allowed: numbers, strings, booleans, tables (dicts) and lists"),
        )
    };
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if obj.is_instance_of::<PyInt>() {
        return match obj.extract::<i64>() {
            Ok(i) => Ok(Some(toml::Value::Integer(i))),
            Err(_) => Err(bad("is too large for a TOML integer")),
        };
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Some(toml::Value::Float(f.value())));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Some(toml::Value::String(s.to_cow()?.into_owned())));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(Some(toml::Value::Table(dict_to_table(
            d,
            &format!("{field}."),
        )?)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, x) in obj.try_iter()?.enumerate() {
            let x = x?;
            match py_to_toml(&x, &format!("{field}[{i}]"))? {
                Some(v) => items.push(v),
                None => return Err(bad("holds None, which TOML cannot")),
            }
        }
        return Ok(Some(toml::Value::Array(items)));
    }
    // numpy scalars and other numbers: an integer if it has __index__, else a float
    if obj.hasattr("__index__")? {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Some(toml::Value::Integer(i)));
        }
    }
    if let Ok(f) = obj.extract::<f64>() {
        return Ok(Some(toml::Value::Float(f)));
    }
    Err(bad("has a type no scene field holds"))
}

/// A dict of scene tables as a TOML table; `prefix` is the dotted path.
pub fn dict_to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let py = d.py();
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(key) = k.cast::<PyString>() else {
            let shown = k.repr().map(|r| r.to_string()).unwrap_or_default();
            return Err(scene_input(
                py,
                "wrong_type",
                prefix.trim_end_matches('.'),
                k.clone(),
                format!(
                    "the key {shown} in {} is not a string; allowed: field names",
                    if prefix.is_empty() {
                        "the scene"
                    } else {
                        prefix.trim_end_matches('.')
                    }
                ),
            ));
        };
        let key = key.to_cow()?.into_owned();
        if let Some(x) = py_to_toml(&v, &format!("{prefix}{key}"))? {
            t.insert(key, x);
        }
    }
    Ok(t)
}
