//! `elastocap.sweep`: the command line's sweep (`elastocap_app::sweep`): one parameter
//! (a path) or two (a grid: one path per value of the second, a "line"),
//! each line one `Solver::follow` on one mesh layout, folds located. The
//! lines run on worker threads without the GIL; the rows are the CLI's
//! `sweep --json` rows, and each converged row keeps its FE state.

use elastocap_app::sweep::{self as cli, LineJob, SweepError, Vary, MAX_COUNT, MAX_POINTS};
use elastocap_model::{Parameter, Scene, SceneError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::convert::json_to_py;
use crate::errors::{invalid_argument, scene_error};
use crate::result::PyRes;
use crate::scene::scene_of;
use crate::solver::detached;

/// One varied parameter and its values in path order.
struct Axis {
    parameter: Parameter,
    values: Vec<f64>,
}

/// A bad sweep argument as a Python exception: a scene refusal as
/// `SceneError`, anything else `SettingsError` on `vary`.
fn sweep_error(py: Python<'_>, e: &SweepError, value: f64) -> PyErr {
    match e {
        SweepError::Parameter { source, .. } | SweepError::Value { source, .. } => {
            scene_error(py, source)
        }
        _ => bad_vary(py, value, e.to_string()),
    }
}

fn bad_vary(py: Python<'_>, value: f64, message: String) -> PyErr {
    invalid_argument(
        py,
        "vary",
        value,
        "one or two parameters, each a 1-D sequence of finite numbers or \"START:END:COUNT[:log]\"",
        message,
    )
}

/// The values of one `vary` entry: a "START:END:COUNT[:log]" spec (the
/// CLI's `--vary`, the same values) or a sequence of numbers.
fn axis(py: Python<'_>, name: &str, spec: &Bound<'_, PyAny>, log: bool) -> PyResult<Axis> {
    let parameter: Parameter = name.parse().map_err(|e| scene_error(py, &e))?;
    let f = parameter.field();
    if let Ok(s) = spec.cast::<PyString>() {
        let text = format!("{name}={}", s.to_cow()?);
        let v = Vary::parse(&text, log).map_err(|e| sweep_error(py, &e, f64::NAN))?;
        return Ok(Axis {
            parameter,
            values: v.values(),
        });
    }
    let values: Vec<f64> = spec.extract().map_err(|_| {
        let shown = spec.repr().map(|r| r.to_string()).unwrap_or_default();
        bad_vary(
            py,
            f64::NAN,
            format!("vary {f} = {shown} is not a sequence of numbers; allowed: a 1-D sequence of numbers or \"START:END:COUNT[:log]\""),
        )
    })?;
    if values.is_empty() || values.len() > MAX_COUNT {
        return Err(bad_vary(
            py,
            values.len() as f64,
            format!(
                "vary {f} has {} values; allowed: 1 to {MAX_COUNT}",
                values.len()
            ),
        ));
    }
    for &v in &values {
        if !v.is_finite() {
            return Err(bad_vary(
                py,
                v,
                format!("vary {f} = {v} is not a finite number; allowed: finite values"),
            ));
        }
        if log && v <= 0.0 {
            return Err(bad_vary(py, v, format!("vary {f} = {v} with log = True is not positive; allowed: positive values on a log scale")));
        }
    }
    Ok(Axis { parameter, values })
}

/// Every value must make a scene of `base`, unless the refusal is physics
/// (then that point is "no equilibrium" with its reason), as the CLI's.
fn validate_on(py: Python<'_>, a: &Axis, base: &Scene) -> PyResult<()> {
    if let Some((given, value)) = cli::replaced_field(base, a.parameter) {
        let e = SweepError::ReplacesScene {
            varied: a.parameter.field(),
            given,
            value,
        };
        return Err(bad_vary(py, value, e.to_string()));
    }
    for &v in &a.values {
        if let Err(e) = base.with(a.parameter, v) {
            if e.no_equilibrium().is_none() {
                return Err(scene_error(py, &e));
            }
        }
    }
    Ok(())
}

/// The checked axes: the path's, then the lines' (a grid).
fn axes(
    py: Python<'_>,
    base: &Scene,
    vary: &Bound<'_, PyList>,
    log: bool,
) -> PyResult<(Axis, Option<Axis>)> {
    if vary.is_empty() || vary.len() > 2 {
        return Err(bad_vary(
            py,
            vary.len() as f64,
            format!("vary has {} parameters; allowed: one (a path) or two (a grid: the path parameter first, then the parameter of the lines)", vary.len()),
        ));
    }
    if let Some(t) = base.mesh().tolerance {
        return Err(scene_error(
            py,
            &SceneError::OutOfRange {
                field: "mesh.tolerance",
                value: t,
                allowed: "no [mesh] tolerance in a sweep (it follows one mesh layout; set mesh.elements or elements= instead)",
            },
        ));
    }
    let mut out = Vec::new();
    for (i, item) in vary.iter().enumerate() {
        let (name, spec): (String, Bound<'_, PyAny>) = item.extract()?;
        // `log` spaces and steps the path parameter only, as `--log`
        let a = axis(py, &name, &spec, log && i == 0)?;
        validate_on(py, &a, base)?;
        out.push(a);
    }
    let mut out = out.into_iter();
    let inner = out.next().expect("one axis at least");
    let outer = out.next();
    if let Some(o) = &outer {
        use Parameter::{GammaSl, YoungAngleDeg};
        if o.parameter == inner.parameter {
            return Err(bad_vary(
                py,
                f64::NAN,
                format!(
                    "vary {} is given twice; allowed: two different parameters",
                    o.parameter.field()
                ),
            ));
        }
        if matches!(
            (inner.parameter, o.parameter),
            (GammaSl, YoungAngleDeg) | (YoungAngleDeg, GammaSl)
        ) {
            return Err(sweep_error(py, &SweepError::SameNumber, f64::NAN));
        }
        let points = inner.values.len().saturating_mul(o.values.len());
        if points > MAX_POINTS {
            return Err(sweep_error(
                py,
                &SweepError::TooLarge { points },
                points as f64,
            ));
        }
    }
    Ok((inner, outer))
}

/// Rows, results, folds and per-line summaries of a sweep.
type SweepOut<'py> = (
    Bound<'py, PyList>,
    Bound<'py, PyList>,
    Bound<'py, PyAny>,
    Bound<'py, PyList>,
);

/// Follow the sweep: (rows, results, folds, lines). `vary` is a list of
/// (field, values or "START:END:COUNT[:log]"), the path's first; the rows
/// are the CLI's `sweep --json` rows (plus `message`) in line and path
/// order, `results[i]` the Result of row i (None unless it converged).
#[pyfunction]
#[pyo3(signature = (scene, vary, log=false, through_folds=false, threads=None))]
pub fn _sweep<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    vary: &Bound<'py, PyList>,
    log: bool,
    through_folds: bool,
    threads: Option<i64>,
) -> PyResult<SweepOut<'py>> {
    let base = crate::scene::fe_scene(py, scene_of(Some(scene))?, "sweep")?;
    let (inner, outer) = axes(py, &base, vary, log)?;
    let outer_values: Vec<Option<f64>> = match &outer {
        Some(o) => o.values.iter().map(|&v| Some(v)).collect(),
        None => vec![None],
    };
    let threads = match threads {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(n) => match usize::try_from(n) {
            Ok(n) if (1..=cli::MAX_THREADS).contains(&n) => n,
            _ => {
                return Err(invalid_argument(
                    py,
                    "threads",
                    n as f64,
                    "1 to 1024",
                    format!("threads = {n}; allowed: 1 to {}", cli::MAX_THREADS),
                ))
            }
        },
    }
    .min(outer_values.len());
    let jobs: Vec<LineJob> = outer_values
        .iter()
        .enumerate()
        .map(|(i, v)| LineJob {
            base: &base,
            parameter: inner.parameter,
            values: &inner.values,
            log,
            outer: outer.as_ref().zip(*v).map(|(o, v)| (o.parameter, v)),
            line: i,
            through_folds,
            keep_solutions: true,
        })
        .collect();
    let lines = detached(py, "sweep", || cli::run_jobs(&jobs, threads, || {}))?
        .map_err(|e| sweep_error(py, &e, threads as f64))?;

    // the rows exactly as `elastocap sweep --json` writes them
    let grid = outer.is_some();
    let table = cli::Table {
        header: cli::header(inner.parameter, outer.as_ref().map(|o| o.parameter)),
        rows: lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| cli::row(p, grid)))
            .collect(),
    };
    let folds: Vec<&cli::Fold> = lines.iter().flat_map(|l| &l.folds).collect();
    let folds = json_to_py(py, &serde_json::to_value(folds).unwrap_or_default())?;
    let summaries = PyList::empty(py);
    for l in &lines {
        let d = PyDict::new(py);
        d.set_item("line", l.line)?;
        d.set_item("outer_value", l.outer_value)?;
        d.set_item("points", l.points.len())?;
        d.set_item(
            "converged",
            l.points.iter().filter(|p| p.converged()).count(),
        )?;
        d.set_item("symbolic_analyses", l.symbolic_analyses)?;
        d.set_item("follows", l.follows)?;
        d.set_item("wall_ms", l.wall_ms)?;
        d.set_item("notes", &l.notes)?;
        summaries.append(d)?;
    }
    let rows = PyList::empty(py);
    let results = PyList::empty(py);
    let points = lines.into_iter().flat_map(|l| l.points.into_iter());
    for (json, p) in table.to_json().iter().zip(points) {
        let d = json_to_py(py, json)?.cast_into::<PyDict>()?;
        d.set_item("message", p.message.as_deref())?;
        rows.append(d)?;
        match (p.solution, p.report) {
            (Some(sol), Some(rep)) => results.append(Py::new(py, PyRes::fe(*sol, rep))?)?,
            _ => results.append(py.None())?,
        }
    }
    Ok((rows, results, folds, summaries))
}
