//! The figures' `values.json`: a report's quantities keyed by their names
//! ([`Quantity::name`]), merged with a figure's own keys.

use elastocap_model::{Quantity, Report};
use serde::Serialize;
use serde_json::{Map, Value};

/// `f(q)` for each quantity of `qs`, keyed by its name.
pub fn by_quantity<T: Serialize>(qs: &[Quantity], f: impl Fn(Quantity) -> T) -> Map<String, Value> {
    qs.iter()
        .map(|&q| {
            (
                q.name().to_string(),
                serde_json::to_value(f(q)).unwrap_or_default(),
            )
        })
        .collect()
}

/// The quantities `qs` of `r` (NaN: null).
pub fn of_report(r: &Report, qs: &[Quantity]) -> Map<String, Value> {
    by_quantity(qs, |q| r.value(q))
}

/// The JSON object `object` with the entries of `more` added.
pub fn with(mut object: Value, more: Map<String, Value>) -> Value {
    if let Some(o) = object.as_object_mut() {
        o.extend(more);
    }
    object
}
