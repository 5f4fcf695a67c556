//! `elastocap.infer`: the inverse fit of `elastocap infer` (the drop as a
//! probe, elastocap-infer), its result the CLI's `--json` report.

use std::path::PathBuf;

use elastocap_infer::{FitOptions, Measured};
use elastocap_model::units::Conversion;
use elastocap_model::SceneFile;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::convert::json_to_py;
use crate::errors::{raise, scene_error};
use crate::scene::scene_of;
use crate::solver::detached;

/// The `[units]` of a scene given as a path or TOML text (None otherwise:
/// a Scene object or a dict carries nondimensional values only).
fn units_of(py: Python<'_>, scene: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Conversion>> {
    let Some(obj) = scene else { return Ok(None) };
    let path = if let Ok(s) = obj.cast::<PyString>() {
        let t = s.to_cow()?.to_string();
        if t.contains('=') || t.contains('\n') {
            return Conversion::from_toml_str(&t).map_err(|e| scene_error(py, &e));
        }
        t
    } else if obj.hasattr("__fspath__")? {
        let p = py.import("os")?.call_method1("fspath", (obj,))?;
        p.str()?.to_string()
    } else {
        return Ok(None);
    };
    // a file: read as the scene was (at most a scene file's size)
    SceneFile::read(std::path::Path::new(&path))
        .map(|f| f.units)
        .map_err(|e| scene_error(py, &e))
}

/// Fit the `[free]` parameters of `scene` to the measured drops in the file
/// `measured` (as `elastocap infer SCENE --measured FILE --json`), and
/// return that report as a dict: `status` ("converged" or why not, with
/// `message`), `estimates` (value, std errors, discretization error, SI
/// values for a `[units]` scene), `correlation`, `chi2`, `residuals`,
/// `active_constraints`. Bad input raises `SceneError` (the scene) or
/// `InferError` (the measured file or the free parameters).
#[pyfunction]
#[pyo3(signature = (scene, measured, *, max_iterations=50))]
pub fn infer<'py>(
    py: Python<'py>,
    scene: Option<&Bound<'py, PyAny>>,
    measured: &Bound<'py, PyAny>,
    max_iterations: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let units = units_of(py, scene)?;
    let scene = crate::scene::fe_scene(py, scene_of(scene)?, "infer")?;
    let path: PathBuf = if measured.hasattr("__fspath__")? {
        py.import("os")?
            .call_method1("fspath", (measured,))?
            .str()?
            .to_string()
            .into()
    } else {
        measured.str()?.to_string().into()
    };
    let units_ref = units.as_ref().map(|c| &c.units);
    let measured = Measured::from_file_in(&path, units_ref).map_err(|e| {
        raise(
            py,
            "InferError",
            e.to_string(),
            vec![(
                "path",
                PyString::new(py, &path.display().to_string()).into_any(),
            )],
        )
    })?;
    let options = FitOptions {
        max_iterations,
        verbose: false,
    };
    let result = detached(py, "infer", || {
        elastocap_infer::infer(&scene, &measured, units_ref, &options)
            .map(|inf| serde_json::to_value(&inf.report))
    })?;
    match result {
        Ok(Ok(json)) => json_to_py(py, &json),
        Ok(Err(e)) => Err(raise(py, "InferError", e.to_string(), vec![])),
        Err(elastocap_infer::InferError::Scene(e)) => Err(scene_error(py, &e)),
        Err(e) => Err(raise(py, "InferError", e.to_string(), vec![])),
    }
}
