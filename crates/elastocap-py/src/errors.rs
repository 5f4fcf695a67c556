//! Every Rust error as its Python exception (classes in
//! `elastocap/_errors.py`), with the typed fields as attributes.

use elastocap_fe::{SettingsError, SolveError};
use elastocap_model::{NoEquilibrium, Quantity, SceneError};
use elastocap_shoot::ShootError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::BoundObject;

use crate::convert::json_to_py;

/// Attributes of an exception.
pub type Attrs<'py> = Vec<(&'static str, Bound<'py, PyAny>)>;

/// An exception of class `class` (from `elastocap._errors`).
pub fn raise(py: Python<'_>, class: &str, message: String, attrs: Attrs<'_>) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let cls = py.import("elastocap._errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(k, v)?;
        }
        Ok(PyErr::from_value(cls.call((message,), Some(&kwargs))?))
    };
    make().unwrap_or_else(|e| e)
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, x: T) -> Bound<'py, PyAny> {
    match x.into_pyobject(py) {
        Ok(b) => b.into_any().into_bound(),
        Err(_) => py.None().into_bound(py),
    }
}

/// The reason's fields: `reason`, `details` and each field of the variant.
pub fn reason_attrs<'py>(py: Python<'py>, reason: &NoEquilibrium) -> Attrs<'py> {
    let v = serde_json::to_value(reason).unwrap_or_default();
    let mut attrs: Attrs<'py> = vec![
        ("reason", obj(py, reason.name())),
        (
            "details",
            json_to_py(py, &v).unwrap_or_else(|_| py.None().into_bound(py)),
        ),
    ];
    const FIELDS: [&str; 15] = [
        "angle_deg",
        "min_deg",
        "max_deg",
        "needle",
        "parameter",
        "limit",
        "requested",
        "mechanism",
        "reached",
        // a reason's values of report quantities, named as they are
        Quantity::ContactRadius.name(),
        Quantity::TWm.name(),
        Quantity::TDm.name(),
        Quantity::Pretension.name(),
        "gamma_sv",
        "gamma_sl",
    ];
    for f in FIELDS {
        if let Some(x) = v.get(f) {
            if let Ok(b) = json_to_py(py, x) {
                attrs.push((f, b));
            }
        }
    }
    attrs
}

/// `SceneError` (or `UnphysicalScene` for a refusal that is physics).
pub fn scene_error(py: Python<'_>, e: &SceneError) -> PyErr {
    let (field, value, allowed) = offending(py, e);
    let mut attrs: Attrs = vec![
        ("kind", obj(py, scene_error_kind(e))),
        ("field", obj(py, field)),
        ("value", value),
        ("allowed", obj(py, allowed)),
    ];
    match e.no_equilibrium() {
        Some(reason) => {
            attrs.extend(reason_attrs(py, &reason));
            raise(py, "UnphysicalScene", e.to_string(), attrs)
        }
        None => raise(py, "SceneError", e.to_string(), attrs),
    }
}

/// `SceneError.kind`: which check refused the scene.
fn scene_error_kind(e: &SceneError) -> &'static str {
    use SceneError as E;
    match e {
        E::Io { .. } => "io",
        E::FromUnits { .. } => "from_units",
        E::Parse { .. } => "parse",
        E::UnknownParameter { .. } => "unknown_parameter",
        E::UnknownField { .. } => "unknown_field",
        E::WrongType { .. } => "wrong_type",
        E::UnknownValue { .. } => "unknown_value",
        E::NotFinite { .. } => "not_finite",
        E::OutOfRange { .. } | E::CountOutOfRange { .. } => "out_of_range",
        E::Exclusive { .. } => "exclusive",
        E::Missing { .. } => "missing",
        E::NotForMaterial { .. } => "not_for_material",
        E::UnreachablePretension { .. } => "unreachable_pretension",
        E::BothSupports { .. } => "both_supports",
        E::Incompatible { .. } => "incompatible",
        E::HysteresisOrder { .. } => "hysteresis_order",
        E::YoungOutsideHysteresis { .. } => "young_outside_hysteresis",
        E::NoMembrane { .. } => "no_membrane",
        E::Compression { .. } => "compression",
        E::CompleteWetting { .. } => "complete_wetting",
        E::CompleteDrying { .. } => "complete_drying",
        E::NegativeGammaSl { .. } => "negative_gamma_sl",
    }
}

/// `SceneError.field`, `.value` and `.allowed`: the offending field (the
/// first one written, for a field `[units]` derived), its value, and what
/// is allowed where the check says so.
fn offending<'py, 'e>(
    py: Python<'py>,
    e: &'e SceneError,
) -> (Option<String>, Bound<'py, PyAny>, Option<&'e str>) {
    use SceneError as E;
    let none = || py.None().into_bound(py);
    let f = |name: &str| Some(name.to_string());
    match e {
        E::Io { path, .. } => (None, obj(py, path.as_str()), None),
        E::FromUnits { written, .. } => (
            written.first().map(|(f, _)| f.to_string()),
            written.first().map_or_else(none, |(_, v)| obj(py, *v)),
            None,
        ),
        E::Parse { .. } => (None, none(), None),
        E::UnknownParameter { name } => (f(name), none(), None),
        E::UnknownField {
            field,
            value,
            allowed,
        } => (f(field), obj(py, value.as_str()), Some(allowed)),
        E::WrongType {
            field,
            value,
            allowed,
        } => (f(field), obj(py, value.as_str()), Some(allowed)),
        E::UnknownValue {
            field,
            value,
            allowed,
        } => (f(field), obj(py, value.trim_matches('"')), Some(allowed)),
        E::NotFinite {
            field,
            value,
            allowed,
        }
        | E::OutOfRange {
            field,
            value,
            allowed,
        } => (f(field), obj(py, *value), Some(allowed)),
        E::CountOutOfRange {
            field,
            value,
            allowed,
        } => (f(field), obj(py, *value), Some(allowed)),
        E::Exclusive {
            first, first_value, ..
        } => (f(first), obj(py, *first_value), None),
        E::Missing { field, .. } => (f(field), none(), None),
        E::NotForMaterial {
            field,
            value,
            allowed,
            ..
        } => (f(field), obj(py, *value), Some(allowed)),
        E::Incompatible {
            field,
            value,
            allowed,
            ..
        } => (f(field), obj(py, value.as_str()), Some(allowed)),
        E::NoMembrane { field, value } => (f(field), obj(py, *value), None),
        E::UnreachablePretension { pretension, .. } | E::Compression { pretension, .. } => {
            (f("membrane.pretension"), obj(py, *pretension), None)
        }
        E::BothSupports { pretension } => (f("substrate"), obj(py, *pretension), None),
        E::HysteresisOrder { receding, .. } => {
            (f("contact.receding_angle_deg"), obj(py, *receding), None)
        }
        E::YoungOutsideHysteresis { young, .. } => {
            (f("surface.young_angle_deg"), obj(py, *young), None)
        }
        E::CompleteWetting { gamma_sv, .. } => (f("surface.gamma_sv"), obj(py, *gamma_sv), None),
        E::CompleteDrying { gamma_sl, .. } => (f("surface.gamma_sl"), obj(py, *gamma_sl), None),
        E::NegativeGammaSl {
            young_angle_deg, ..
        } => (
            f("surface.young_angle_deg"),
            obj(py, *young_angle_deg),
            None,
        ),
    }
}

/// A `SceneError` the bindings make (a Python value no scene field can hold).
pub fn scene_input(
    py: Python<'_>,
    kind: &str,
    field: &str,
    value: Bound<'_, PyAny>,
    message: String,
) -> PyErr {
    raise(
        py,
        "SceneError",
        message,
        vec![
            ("kind", obj(py, kind)),
            ("field", obj(py, field)),
            ("value", value),
        ],
    )
}

pub fn settings_error(py: Python<'_>, e: &SettingsError) -> PyErr {
    let SettingsError::Invalid {
        field,
        value,
        allowed,
    } = e;
    invalid_argument(py, field, *value, allowed, e.to_string())
}

/// `SettingsError` for an argument out of range.
pub fn invalid_argument(
    py: Python<'_>,
    field: &str,
    value: f64,
    allowed: &str,
    message: String,
) -> PyErr {
    raise(
        py,
        "SettingsError",
        message,
        vec![
            ("field", obj(py, field)),
            ("value", obj(py, value)),
            ("allowed", obj(py, allowed)),
        ],
    )
}

pub fn solve_error(py: Python<'_>, e: &SolveError) -> PyErr {
    match e {
        SolveError::Settings(s) => settings_error(py, s),
        SolveError::Scene(s) => scene_error(py, s),
        SolveError::Request {
            field,
            value,
            allowed,
        } => invalid_argument(py, field, *value, allowed, e.to_string()),
        SolveError::Linear(_) => raise(py, "SolveError", e.to_string(), vec![]),
        SolveError::NonFinite { status } => raise(
            py,
            "SolveError",
            e.to_string(),
            vec![("status", obj(py, status.as_str()))],
        ),
    }
}

pub fn shoot_error(py: Python<'_>, e: &ShootError) -> PyErr {
    let msg = e.to_string();
    match e {
        ShootError::UnsupportedMaterial { material } => scene_input(
            py,
            "unsupported_material",
            "membrane.material",
            obj(py, material.as_str()),
            msg,
        ),
        ShootError::InvalidSettings {
            field,
            value,
            allowed,
        } => invalid_argument(py, field, *value, allowed, msg),
        ShootError::InvalidScene {
            field,
            value,
            allowed,
        } => raise(
            py,
            "SceneError",
            msg,
            vec![
                ("kind", obj(py, "invalid")),
                ("field", obj(py, *field)),
                ("value", obj(py, *value)),
                ("allowed", obj(py, *allowed)),
            ],
        ),
        ShootError::NoEquilibrium { reason, .. } => {
            let mut attrs = reason_attrs(py, reason);
            attrs.push(("method", obj(py, "shooting")));
            raise(py, "NoEquilibrium", msg, attrs)
        }
        ShootError::Rejected { checks } => {
            let checks = serde_json::to_value(checks).unwrap_or_default();
            raise(
                py,
                "NotConverged",
                msg,
                vec![
                    ("status", obj(py, e.status().map(|s| s.as_str()))),
                    (
                        "checks_failed",
                        json_to_py(py, &checks).unwrap_or_else(|_| py.None().into_bound(py)),
                    ),
                ],
            )
        }
        ShootError::NoConvergence { .. }
        | ShootError::TimeLimit { .. }
        | ShootError::Stalled { .. } => raise(
            py,
            "NotConverged",
            msg,
            vec![("status", obj(py, e.status().map(|s| s.as_str())))],
        ),
    }
}

/// A panic caught inside a solve, as a `SolveError` (never a PanicException).
pub fn internal(py: Python<'_>, what: &str) -> PyErr {
    raise(
        py,
        "SolveError",
        format!("internal error in {what}; please report the scene"),
        vec![],
    )
}
