//! `elastocap.Scene`: a validated scene, from a dict, TOML text or a file,
//! through the model's own validation (the CLI's messages).

use elastocap_model::Scene;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple, PyType};

use crate::convert::json_to_py;
use crate::errors::{scene_error, scene_input};
use crate::table::{dict_to_table, py_to_toml};

/// A validated scene (immutable; `replace` returns a changed copy).
///
/// `Scene()` is the built-in default scene; `Scene(x)` takes a dict of the
/// file's tables, TOML text (a str holding "=" or a newline), or a path (a
/// str without them, or an os.PathLike). Invalid input raises
/// `SceneError` with the CLI's one-line message.
#[pyclass(module = "elastocap", name = "Scene", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyScene {
    pub inner: Scene,
}

/// The scene a Python argument names (a Scene, a dict, TOML text or a path;
/// None is the default scene).
/// `scene` if `command` takes it; a needle's rim or a pinned line raises
/// `SceneError` (kind "fe_unsupported") naming `elastocap.solve` and
/// `elastocap.shoot`.
pub fn fe_scene(py: Python<'_>, scene: Scene, command: &str) -> PyResult<Scene> {
    match scene.fe_unsupported() {
        None => Ok(scene),
        Some(field) => Err(crate::errors::scene_input(
            py,
            "fe_unsupported",
            field,
            py.None().into_bound(py),
            elastocap_app::load::fe_refusal(field, command)
                .replace("`elastocap shoot SCENE`", "elastocap.shoot(scene)")
                .replace("`elastocap solve SCENE`", "elastocap.solve(scene)"),
        )),
    }
}

pub fn scene_of(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Scene> {
    let Some(obj) = obj else {
        return Ok(Scene::default_scene());
    };
    let py = obj.py();
    if obj.is_none() {
        return Ok(Scene::default_scene());
    }
    if let Ok(s) = obj.cast::<PyScene>() {
        return Ok(s.get().inner.clone());
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return from_table(py, dict_to_table(d, "")?);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        let text = s.to_cow()?;
        let text = text.as_ref();
        return if text.contains('=') || text.contains('\n') {
            Scene::from_toml_str(text).map_err(|e| scene_error(py, &e))
        } else {
            from_path(py, text)
        };
    }
    if obj.hasattr("__fspath__")? {
        let p = py.import("os")?.call_method1("fspath", (obj,))?;
        return from_path(py, &p.str()?.to_string());
    }
    let shown = obj.repr().map(|r| r.to_string()).unwrap_or_default();
    Err(scene_input(
        py,
        "wrong_type",
        "scene",
        obj.clone(),
        format!("scene = {shown} is not a scene; allowed: an elastocap.Scene, a dict of the scene tables, TOML text or a path"),
    ))
}

fn from_path(py: Python<'_>, path: &str) -> PyResult<Scene> {
    Scene::from_file(std::path::Path::new(path)).map_err(|e| scene_error(py, &e))
}

fn from_table(py: Python<'_>, t: toml::Table) -> PyResult<Scene> {
    let text = toml::to_string(&t).map_err(|e| {
        scene_input(
            py,
            "parse",
            "scene",
            py.None().into_bound(py),
            format!("the scene cannot be written as TOML: {e}"),
        )
    })?;
    Scene::from_toml_str(&text).map_err(|e| scene_error(py, &e))
}

/// The file's table and key of a `replace` name (short or dotted).
fn locate(name: &str) -> Option<(&'static str, &'static str)> {
    let short = name.rsplit('.').next().unwrap_or(name);
    let (table, key) = match short {
        "kind" => ("", "kind"),
        "volume" => ("drop", "volume"),
        "pretension" => ("membrane", "pretension"),
        "material" => ("membrane", "material"),
        "alpha0" => ("membrane", "alpha0"),
        "gamma_sv" => ("surface", "gamma_sv"),
        "gamma_sl" => ("surface", "gamma_sl"),
        "young_angle_deg" => ("surface", "young_angle_deg"),
        "omega2" => ("gravity", "omega2"),
        "elements" => ("mesh", "elements"),
        "tolerance" => ("mesh", "tolerance"),
        "max_iterations" => ("solver", "max_iterations"),
        "time_limit_s" => ("solver", "time_limit_s"),
        _ => return None,
    };
    // a dotted name must name the right table
    if name.contains('.') && name != format!("{table}.{key}") {
        return None;
    }
    Some((table, key))
}

const REPLACE_ALLOWED: &str = "kind, volume, pretension, material, alpha0, gamma_sv, gamma_sl, young_angle_deg, omega2, elements, tolerance, max_iterations, time_limit_s (or their dotted names, e.g. drop.volume)";

#[pymethods]
impl PyScene {
    #[new]
    #[pyo3(signature = (source=None))]
    fn new(source: Option<&Bound<'_, PyAny>>) -> PyResult<PyScene> {
        Ok(PyScene {
            inner: scene_of(source)?,
        })
    }

    /// The built-in default scene (what `elastocap solve` solves without a file).
    #[classmethod]
    fn default(_cls: &Bound<'_, PyType>) -> PyScene {
        PyScene {
            inner: Scene::default_scene(),
        }
    }

    /// A scene from a dict of the file's tables, e.g.
    /// `{"kind": "sessile", "drop": {"volume": 0.05}, "membrane": {"pretension": 1.5}}`.
    /// A None value is an absent field.
    #[classmethod]
    fn from_dict(_cls: &Bound<'_, PyType>, d: &Bound<'_, PyDict>) -> PyResult<PyScene> {
        Ok(PyScene {
            inner: from_table(d.py(), dict_to_table(d, "")?)?,
        })
    }

    /// A scene from TOML text.
    #[classmethod]
    fn from_toml(_cls: &Bound<'_, PyType>, text: &str) -> PyResult<PyScene> {
        Scene::from_toml_str(text)
            .map(|inner| PyScene { inner })
            .map_err(|e| scene_error(_cls.py(), &e))
    }

    /// A scene from a TOML file.
    #[classmethod]
    fn from_file(_cls: &Bound<'_, PyType>, path: &Bound<'_, PyAny>) -> PyResult<PyScene> {
        let py = path.py();
        let p = py.import("os")?.call_method1("fspath", (path,))?;
        Ok(PyScene {
            inner: from_path(py, &p.str()?.to_string())?,
        })
    }

    /// The scene as TOML text (round-trips through `Scene.from_toml`).
    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// The scene as a dict of the file's tables (round-trips through `Scene.from_dict`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(&self.inner).unwrap_or_default())
    }

    /// A copy with fields changed, validated once after all changes:
    /// `scene.replace(volume=0.1, omega2=None)` (None removes a field;
    /// omega2=None removes gravity). Setting gamma_sl drops the Young
    /// angle and vice versa; a surface energy on a scene without
    /// `[surface]` adds one (the other energy 0).
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<PyScene> {
        let mut t: toml::Table = toml::Table::try_from(&self.inner).map_err(|e| {
            scene_input(
                py,
                "parse",
                "scene",
                py.None().into_bound(py),
                e.to_string(),
            )
        })?;
        if let Some(changes) = changes {
            for (k, v) in changes.iter() {
                let name: String = k.extract()?;
                let Some((table, key)) = locate(&name) else {
                    return Err(scene_input(
                        py,
                        "unknown_field",
                        &name,
                        v.clone(),
                        format!("{name} is not a scene field; allowed: {REPLACE_ALLOWED}"),
                    ));
                };
                let value = py_to_toml(&v, &name)?;
                if table.is_empty() {
                    match value {
                        Some(x) => t.insert(key.into(), x),
                        None => t.remove(key),
                    };
                    continue;
                }
                if table == "surface" && !t.contains_key("surface") {
                    let mut s = toml::Table::new();
                    s.insert("gamma_sv".into(), toml::Value::Float(0.0));
                    s.insert("gamma_sl".into(), toml::Value::Float(0.0));
                    t.insert("surface".into(), toml::Value::Table(s));
                }
                let sub = t
                    .entry(table)
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                let Some(sub) = sub.as_table_mut() else {
                    continue;
                };
                match key {
                    "gamma_sl" => {
                        sub.remove("young_angle_deg");
                    }
                    "young_angle_deg" => {
                        sub.remove("gamma_sl");
                    }
                    _ => {}
                }
                match value {
                    Some(x) => {
                        sub.insert(key.into(), x);
                    }
                    None => {
                        sub.remove(key);
                    }
                }
                // a table emptied by None values is a table left out
                if t.get(table)
                    .and_then(|x| x.as_table())
                    .is_some_and(|x| x.is_empty())
                {
                    t.remove(table);
                }
            }
        }
        Ok(PyScene {
            inner: from_table(py, t)?,
        })
    }

    /// The value of a sweepable parameter by its dotted name (None when
    /// its effect is absent: no gravity for gravity.omega2).
    fn parameter(&self, py: Python<'_>, name: &str) -> PyResult<Option<f64>> {
        let p: elastocap_model::Parameter = name.parse().map_err(|e| scene_error(py, &e))?;
        Ok(self.inner.parameter(p))
    }

    /// "sessile" or "pendent".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().name()
    }
    /// V / r0^3.
    #[getter]
    fn volume(&self) -> f64 {
        self.inner.volume()
    }
    /// T0: total tension of the flat pre-stretched membrane.
    #[getter]
    fn pretension(&self) -> f64 {
        self.inner.pretension()
    }
    /// The membrane material ("i2", "mooney-rivlin", "neo-hookean"; None on a rigid substrate).
    #[getter]
    fn material(&self) -> Option<&'static str> {
        self.inner.material().map(|m| m.name())
    }
    /// mu t0 / gamma (3.1) when given (for I2 it only fixes the pre-stretch).
    #[getter]
    fn alpha0(&self) -> Option<f64> {
        self.inner.material().and_then(|m| m.alpha0())
    }
    /// The Mooney-Rivlin constant c1 (1 for neo-Hookean; None for I2 or a rigid substrate).
    #[getter]
    fn c1(&self) -> Option<f64> {
        self.inner.material().and_then(|m| m.c1())
    }
    /// The pre-stretch lambda0 from the unstretched state (None when alpha0 is not known).
    #[getter]
    fn pre_stretch(&self) -> Option<f64> {
        self.inner.pre_stretch()
    }
    /// The wetted membrane's shear modulus over the dry one's (1: not swollen).
    #[getter]
    fn wet_alpha0_ratio(&self) -> Option<f64> {
        self.inner.membrane().map(|m| m.wet_alpha0_ratio())
    }
    /// The drop sits on a rigid substrate (`[substrate] rigid = true`, no membrane).
    #[getter]
    fn rigid(&self) -> bool {
        self.inner.is_rigid()
    }
    /// gamma_sv (0 without [surface]).
    #[getter]
    fn gamma_sv(&self) -> f64 {
        self.inner.gamma_sv()
    }
    /// gamma_sl (0 without [surface]; gamma_sv - cos theta_Y when given by the angle).
    #[getter]
    fn gamma_sl(&self) -> f64 {
        self.inner.gamma_sl()
    }
    /// The Young angle as the scene gave it (None when given by gamma_sl or without [surface]).
    #[getter]
    fn young_angle_deg(&self) -> Option<f64> {
        self.inner.surface().and_then(|s| s.young_angle_deg)
    }
    /// True when the scene has a [surface] table.
    #[getter]
    fn has_surface(&self) -> bool {
        self.inner.surface().is_some()
    }
    /// omega^2 = (r0/l_c)^2, None without [gravity].
    #[getter]
    fn omega2(&self) -> Option<f64> {
        self.inner.omega2()
    }
    /// Total element count.
    #[getter]
    fn elements(&self) -> usize {
        self.inner.elements()
    }
    /// The angle tolerance to refine to (radians), if any.
    #[getter]
    fn tolerance(&self) -> Option<f64> {
        self.inner.mesh().tolerance
    }
    /// [solver] max_iterations, if given.
    #[getter]
    fn max_iterations(&self) -> Option<usize> {
        self.inner.budget().max_iterations
    }
    /// [solver] time_limit_s, if given (the default is 60 s).
    #[getter]
    fn time_limit_s(&self) -> Option<f64> {
        self.inner.budget().time_limit_s
    }
    /// The energy terms the FE assembles for this scene.
    #[getter]
    fn effects(&self) -> Vec<String> {
        self.inner.effects()
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.get_type().getattr("from_toml")?;
        let args = PyTuple::new(py, [slf.get().inner.to_toml_string()])?;
        Ok((ctor, args))
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        let mut r = format!(
            "Scene(kind={:?}, volume={}, pretension={}",
            s.kind().name(),
            s.volume(),
            s.pretension()
        );
        if let Some(f) = s.surface() {
            match f.young_angle_deg {
                Some(y) => r += &format!(", gamma_sv={}, young_angle_deg={y}", f.gamma_sv),
                None => r += &format!(", gamma_sv={}, gamma_sl={}", f.gamma_sv, f.gamma_sl),
            }
        }
        if let Some(w) = s.omega2() {
            r += &format!(", omega2={w}");
        }
        r += &format!(", elements={})", s.elements());
        r
    }
}
