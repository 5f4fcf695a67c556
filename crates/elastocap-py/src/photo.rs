//! `elastocap.fit_image`: side-view photographs fitted as `elastocap
//! fit-image` fits them (elastocap-photo), one row per frame equal to the
//! CLI's `--json` object, with the fitted outline as an array. The Python
//! wrapper (`__init__.py`) turns paths and numpy arrays into the frames
//! given here and wraps the rows.

use std::path::PathBuf;

use elastocap_app::sweep::MAX_THREADS;
use elastocap_image::{Expect, Frame, OutlineSettings, ReadLimits, Roi};
use elastocap_photo::{fit_sources_with, BatchSettings, MembraneSetup, PhotoError, PhotoSettings};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use crate::convert::json_to_py;
use crate::errors::raise;
use crate::solver::detached;

/// One frame as given: a path, or grey levels in [0, 1] with a name.
enum Source {
    Path(PathBuf),
    Grey(String, usize, usize, Vec<f32>),
}

fn settings_error(py: Python<'_>, field: &str, value: String, allowed: &str) -> PyErr {
    raise(
        py,
        "SettingsError",
        format!("{field} = {value} is not valid; allowed: {allowed}"),
        vec![
            ("field", PyString::new(py, field).into_any()),
            ("value", PyString::new(py, &value).into_any()),
            ("allowed", PyString::new(py, allowed).into_any()),
        ],
    )
}

/// The frames as given: paths, or `(name, array)` pairs of grey levels.
fn sources(frames: &Bound<'_, PyList>) -> PyResult<Vec<Source>> {
    let mut sources = Vec::with_capacity(frames.len());
    for item in frames.iter() {
        if let Ok(s) = item.cast::<PyString>() {
            sources.push(Source::Path(PathBuf::from(s.to_cow()?.to_string())));
        } else {
            let t = item.cast::<PyTuple>()?;
            let name: String = t.get_item(0)?.extract()?;
            let a: PyReadonlyArray2<f32> = t.get_item(1)?.extract()?;
            let view = a.as_array();
            let (h, w) = view.dim();
            let data = view.iter().copied().collect();
            sources.push(Source::Grey(name, w, h, data));
        }
    }
    Ok(sources)
}

/// The membrane form's set-up (`scene` and `measured` both given), as the
/// CLI's `--scene`/`--measured`: the scale from `px_per_mm`, the densities
/// from the scene's `[units]`.
fn membrane_setup(
    py: Python<'_>,
    scene: Option<PathBuf>,
    measured: Option<PathBuf>,
    needle_diameter_mm: Option<f64>,
    density: Option<f64>,
    px_per_mm: Option<f64>,
) -> PyResult<Option<MembraneSetup>> {
    let (scene, measured) = match (scene, measured) {
        (None, None) => return Ok(None),
        (Some(s), Some(m)) => (s, m),
        (Some(s), None) => {
            return Err(settings_error(
                py,
                "measured",
                "None".into(),
                &format!(
                    "with scene={}: a measured file whose [free] table names the parameters \
                     the photograph determines",
                    s.display()
                ),
            ))
        }
        (None, Some(_)) => {
            return Err(settings_error(
                py,
                "scene",
                "None".into(),
                "with measured=: the membrane scene the photograph shows",
            ))
        }
    };
    for (field, given) in [
        ("needle_diameter_mm", needle_diameter_mm.is_some()),
        ("density", density.is_some()),
    ] {
        if given {
            return Err(settings_error(
                py,
                field,
                "given".into(),
                "None with scene=: the scene's [units] give the densities and gravity, \
                 px_per_mm the scale",
            ));
        }
    }
    MembraneSetup::from_files(&scene, &measured, px_per_mm)
        .map(Some)
        .map_err(|e| match e {
            PhotoError::Setting {
                field,
                value,
                allowed,
            } => settings_error(
                py,
                &field.trim_start_matches("--").replace('-', "_"),
                value,
                allowed,
            ),
            e => raise(py, "SceneError", e.to_string(), vec![]),
        })
}

/// Fit frames in order (the batch's warm starts and polish, so each row is
/// the frame's cold fit); `frames` a list of paths (str) or `(name, array)`
/// pairs, the array 2-D float32 grey levels in [0, 1]. Returns a list of
/// `(row, outline)`: the row the CLI's `--json` object as a dict, the
/// outline an (n, 2) array of the fitted profile in frame px (x, y down;
/// the membrane form: the drop's fitted outline) or None. `scene` and
/// `measured` (paths, both or neither) select the membrane form, as the
/// CLI's `--scene`/`--measured`. Bad settings raise `SettingsError`, an
/// unreadable or invalid scene or measured file `SceneError`.
#[pyfunction]
#[pyo3(signature = (frames, *, needle_diameter_mm=None, px_per_mm=None, density=None,
                    outer_density=1.2, gravity=9.80665, roi=None, interval_s=None,
                    scene=None, measured=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn _fit_image<'py>(
    py: Python<'py>,
    frames: &Bound<'py, PyList>,
    needle_diameter_mm: Option<f64>,
    px_per_mm: Option<f64>,
    density: Option<f64>,
    outer_density: f64,
    gravity: f64,
    roi: Option<String>,
    interval_s: Option<f64>,
    scene: Option<PathBuf>,
    measured: Option<PathBuf>,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyList>> {
    let threads = match threads {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(n) => match usize::try_from(n) {
            Ok(n) if (1..=MAX_THREADS).contains(&n) => n,
            _ => {
                let allowed = format!("1 to {MAX_THREADS}");
                return Err(settings_error(py, "threads", n.to_string(), &allowed));
            }
        },
    };
    let roi = match roi {
        Some(t) => Some(t.parse::<Roi>().map_err(|e| {
            settings_error(py, "roi", format!("{t:?}"), &format!("x,y,w,h px ({e})"))
        })?),
        None => None,
    };
    if let Some(dt) = interval_s {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(settings_error(
                py,
                "interval_s",
                dt.to_string(),
                "seconds > 0",
            ));
        }
    }
    for (field, v) in [
        ("needle_diameter_mm", needle_diameter_mm),
        ("px_per_mm", px_per_mm),
    ] {
        if let Some(v) = v {
            if !(v > 0.0 && v.is_finite()) {
                return Err(settings_error(py, field, v.to_string(), "a length > 0"));
            }
        }
    }
    let photo = PhotoSettings {
        density_kg_m3: density,
        outer_density_kg_m3: outer_density,
        gravity_m_s2: gravity,
        ..Default::default()
    };
    if let Err(PhotoError::Setting {
        field,
        value,
        allowed,
    }) = photo.check()
    {
        let field = field.trim_start_matches("--").replace('-', "_");
        return Err(settings_error(py, &field, value, allowed));
    }
    let membrane = membrane_setup(py, scene, measured, needle_diameter_mm, density, px_per_mm)?;
    let settings = BatchSettings {
        outline: OutlineSettings {
            expect: if membrane.is_some() {
                Expect::Membrane
            } else {
                Expect::Auto
            },
            roi,
            needle_diameter_mm,
            px_per_mm,
            ..Default::default()
        },
        photo,
        limits: ReadLimits::default(),
        interval_s,
        membrane,
        threads,
    };
    let sources = sources(frames)?;
    let rows = detached(py, "fit_image", || {
        let limits = &settings.limits;
        let frames = sources.into_iter().map(|s| match s {
            Source::Path(p) => {
                let name = p.display().to_string();
                let read: Box<dyn FnOnce() -> Result<Frame, PhotoError> + Send> =
                    Box::new(move || {
                        elastocap_image::read_frame(&p, limits).map_err(PhotoError::from)
                    });
                (name, read)
            }
            Source::Grey(name, w, h, data) => {
                let n = name.clone();
                let read: Box<dyn FnOnce() -> Result<Frame, PhotoError> + Send> =
                    Box::new(move || Frame::from_luma(n, w, h, data).map_err(PhotoError::from));
                (name, read)
            }
        });
        let mut outlines = Vec::new();
        let rows = fit_sources_with(frames, 0, &settings, |_, view| {
            outlines.push(view.and_then(|v| {
                let drop = match (v.fit, v.membrane) {
                    (Some(f), _) => f.outline_px(1.0),
                    (None, Some(m)) => m.curves_px.first()?.clone(),
                    (None, None) => return None,
                };
                Some(drop.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>())
            }));
        });
        (rows, outlines)
    })?;
    let (rows, outlines) = rows;
    let out = PyList::empty(py);
    for (row, outline) in rows.iter().zip(outlines) {
        let json = serde_json::to_value(row)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        let d = json_to_py(py, &json)?;
        let o = match outline {
            Some(pts) => {
                PyArray2::from_vec2(py, &pts.iter().map(|p| p.to_vec()).collect::<Vec<_>>())
                    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?
                    .into_any()
            }
            None => py.None().into_bound(py),
        };
        out.append(PyTuple::new(py, [d, o])?)?;
    }
    Ok(out)
}
