//! `elastocap.sweep`: a scene followed through the values of one parameter
//! (a path) or two (a grid: one path per value of the second, a "line").
//! Each line is one FE `Solver::follow` (warm starts point to point on one
//! mesh layout, folds located); a point that ends without an equilibrium
//! and without a physical reason is solved again cold. Lines run on worker
//! threads without the GIL. The columns are those of the CLI's sweep.csv.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use elastocap_fe::path::{PathPoint, PathRequest};
use elastocap_fe::{Request, Settings, Solution, Solver};
use elastocap_model::report::QUANTITIES;
use elastocap_model::{NoEquilibrium, Parameter, Report, Scene, SceneError, Status};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{invalid_argument, scene_error};
use crate::result::PyRes;
use crate::scene::scene_of;

/// Most values of one varied parameter, and of a whole sweep.
pub const MAX_COUNT: usize = 100_000;
pub const MAX_POINTS: usize = 1_000_000;

/// Status of a value the scene refuses for a reason that is not physics.
pub const INVALID_SCENE: &str = "invalid scene";
/// Status of a point whose solve could not start.
pub const SOLVE_ERROR: &str = "solve error";

/// The report's numeric columns, in `solve --json` order.
pub const REPORT_COLUMNS: [&str; 20] = [
    "volume",
    "pretension",
    "theta_d_deg",
    "theta_wm_deg",
    "theta_dm_deg",
    "t_wm",
    "t_dm",
    "t_m",
    "contact_radius",
    "contact_reference",
    "apex_height",
    "apex_curvature",
    "pressure",
    "energy",
    "stretch_s_wet",
    "stretch_s_dry",
    "stretch_jump",
    "force_balance_residual",
    "tm_variation",
    "pretension_residual",
];

struct Plan {
    inner: Parameter,
    values: Vec<f64>,
    outer: Option<(Parameter, Vec<f64>)>,
    log: bool,
    through_folds: bool,
}

/// One point of a line, in path order.
struct Point {
    inner: f64,
    outer: Option<f64>,
    status: String,
    reason: Option<NoEquilibrium>,
    /// a refusal's name (invalid scene)
    refusal: Option<&'static str>,
    stable: Option<bool>,
    negatives: Option<usize>,
    past_fold: bool,
    /// "cold" (solved from the cap guess), "path" (warm, along the path) or None
    start: Option<&'static str>,
    solved: Option<(Solution, Report)>,
    newton_iterations: Option<usize>,
    kkt_residual: Option<f64>,
    solve_ms: Option<f64>,
    message: Option<String>,
}

impl Point {
    fn bare(inner: f64, outer: Option<f64>, status: &str) -> Point {
        Point {
            inner,
            outer,
            status: status.into(),
            reason: None,
            refusal: None,
            stable: None,
            negatives: None,
            past_fold: false,
            start: None,
            solved: None,
            newton_iterations: None,
            kkt_residual: None,
            solve_ms: None,
            message: None,
        }
    }

    /// Worth a cold re-solve: ended without an equilibrium and without a
    /// physical reason or a spent budget.
    fn retry_cold(&self) -> bool {
        self.solved.is_none()
            && self.reason.is_none()
            && self.refusal.is_none()
            && ![
                Status::Converged.as_str(),
                Status::NoEquilibrium.as_str(),
                Status::MaxIterations.as_str(),
                Status::TimeLimit.as_str(),
                INVALID_SCENE,
            ]
            .contains(&self.status.as_str())
    }
}

struct Fold {
    line: usize,
    outer: Option<f64>,
    value: f64,
    stable_before: Option<bool>,
    stable_after: Option<bool>,
}

struct Line {
    points: Vec<Point>,
    folds: Vec<Fold>,
    notes: Vec<String>,
}

/// The refusal's name for an invalid (non-physical) scene.
fn refusal_name(e: &SceneError) -> &'static str {
    match e {
        SceneError::NegativeGammaSl { .. } => "negative_gamma_sl",
        SceneError::CompleteDrying { .. } => "complete_drying",
        SceneError::OutOfRange { .. } | SceneError::CountOutOfRange { .. } => "out_of_range",
        _ => "invalid",
    }
}

fn refused(v: f64, outer: Option<f64>, e: &SceneError) -> Point {
    let mut p = match e.no_equilibrium() {
        Some(r) => {
            let mut p = Point::bare(v, outer, Status::NoEquilibrium.as_str());
            p.reason = Some(r);
            p
        }
        None => {
            let mut p = Point::bare(v, outer, INVALID_SCENE);
            p.refusal = Some(refusal_name(e));
            p
        }
    };
    p.message = Some(e.to_string());
    p
}

fn solved(
    v: f64,
    outer: Option<f64>,
    sol: Solution,
    past_fold: bool,
    start: &'static str,
) -> Point {
    let rep = elastocap_fe::report::report(&sol);
    let mut p = Point::bare(v, outer, sol.status.as_str());
    p.past_fold = past_fold;
    p.start = Some(start);
    p.newton_iterations = Some(sol.iterations);
    p.kkt_residual = Some(sol.kkt_residual).filter(|r| r.is_finite());
    p.solve_ms = Some(rep.solve_ms).filter(|&t| t > 0.0);
    if sol.converged() {
        p.stable = Some(sol.stable);
        p.negatives = Some(sol.kkt_inertia.negative);
        p.solved = Some((sol, rep));
    } else {
        p.reason = sol.reason.clone();
        p.message = Some(elastocap::solve::why_not(&sol, &rep));
    }
    p
}

fn path_point(q: &PathPoint, outer: Option<f64>, start: &'static str) -> Point {
    match &q.solution {
        Some(sol) => solved(q.value, outer, sol.clone(), q.past_fold, start),
        None => {
            let mut p = Point::bare(q.value, outer, q.status.as_str());
            p.reason = q.reason.clone();
            p.message = Some(match &q.reason {
                Some(r) => format!("no equilibrium: {r}"),
                None => q.status.as_str().to_string(),
            });
            p.past_fold = q.past_fold;
            p
        }
    }
}

impl Plan {
    /// Follow line `line` (at the outer value `outer`).
    fn line(&self, base: &Scene, line: usize, outer: Option<f64>) -> Line {
        let mut out = Line {
            points: Vec::new(),
            folds: Vec::new(),
            notes: Vec::new(),
        };
        let scene = match (&self.outer, outer) {
            (Some((p, _)), Some(v)) => base.with(*p, v),
            _ => Ok(base.clone()),
        };
        let scene = match scene {
            Ok(s) => s,
            Err(e) => {
                for &v in &self.values {
                    out.points.push(refused(v, outer, &e));
                }
                return out;
            }
        };
        let mut solver = match Solver::new(Settings::default()) {
            Ok(s) => s,
            Err(e) => {
                for &v in &self.values {
                    let mut p = Point::bare(v, outer, SOLVE_ERROR);
                    p.message = Some(e.to_string());
                    out.points.push(p);
                }
                return out;
            }
        };
        // runs of values the scene accepts, each one path
        let mut run: Vec<f64> = Vec::new();
        for &v in &self.values {
            match scene.with(self.inner, v) {
                Ok(_) => run.push(v),
                Err(e) => {
                    self.follow(
                        &mut solver,
                        &scene,
                        std::mem::take(&mut run),
                        line,
                        outer,
                        &mut out,
                    );
                    out.points.push(refused(v, outer, &e));
                }
            }
        }
        self.follow(&mut solver, &scene, run, line, outer, &mut out);
        out
    }

    fn follow(
        &self,
        solver: &mut Solver,
        scene: &Scene,
        values: Vec<f64>,
        line: usize,
        outer: Option<f64>,
        out: &mut Line,
    ) {
        if values.is_empty() {
            return;
        }
        let first = out.points.len();
        let request = PathRequest {
            parameter: self.inner,
            values: values.clone(),
            log: self.log,
            through_folds: self.through_folds,
        };
        match solver.follow(scene, &request) {
            Err(e) => {
                out.notes.push(format!(
                    "the path from {} = {} stopped ({e}); its points were solved one by one",
                    self.inner.field(),
                    values[0]
                ));
                self.one_by_one(solver, scene, &values, outer, out);
            }
            Ok(path) => {
                let first_fold = path.folds.first().map(|f| f.value);
                for f in &path.folds {
                    out.folds.push(Fold {
                        line,
                        outer,
                        value: f.value,
                        stable_before: f.stable_before,
                        stable_after: f.stable_after,
                    });
                }
                let mut reached = std::collections::HashSet::new();
                for (i, q) in path.points.iter().enumerate() {
                    reached.insert(q.value.to_bits());
                    out.points
                        .push(path_point(q, outer, if i == 0 { "cold" } else { "path" }));
                }
                // requested values the path never met (beyond a fold)
                for &v in &values {
                    if reached.contains(&v.to_bits()) {
                        continue;
                    }
                    let p = match first_fold {
                        Some(limit) => {
                            let r = NoEquilibrium::Fold {
                                parameter: self.inner,
                                limit,
                                requested: v,
                                mechanism: NoEquilibrium::fold_mechanism(scene.kind(), false),
                            };
                            let mut p = Point::bare(v, outer, Status::NoEquilibrium.as_str());
                            p.message = Some(format!("no equilibrium: {r}"));
                            p.reason = Some(r);
                            p
                        }
                        None => {
                            let mut p = Point::bare(v, outer, Status::ContinuationStalled.as_str());
                            p.message = Some("the path did not reach this value".into());
                            p
                        }
                    };
                    out.points.push(p);
                }
            }
        }
        // the cold fallback
        for p in &mut out.points[first..] {
            if !p.retry_cold() {
                continue;
            }
            let Ok(target) = scene.with(self.inner, p.inner) else {
                continue;
            };
            if let Ok(sol) = solver.solve(&target) {
                let past = p.past_fold;
                *p = solved(p.inner, outer, sol, past, "cold");
            }
        }
    }

    /// When a path cannot continue: each value warm-started from the last
    /// converged point (cold when that fails).
    fn one_by_one(
        &self,
        solver: &mut Solver,
        scene: &Scene,
        values: &[f64],
        outer: Option<f64>,
        out: &mut Line,
    ) {
        let mut good: Option<Solution> = None;
        for &v in values {
            let Ok(target) = scene.with(self.inner, v) else {
                continue;
            };
            let mut start = "cold";
            let mut sol = match &good {
                Some(g) => {
                    start = "path";
                    solver.solve_request(&Request::new(&target).with_start(g))
                }
                None => solver.solve(&target),
            };
            if good.is_some() && sol.as_ref().map_or(true, |s| !s.converged()) {
                start = "cold";
                sol = solver.solve(&target);
            }
            let p = match sol {
                Ok(sol) => {
                    if sol.converged() {
                        good = Some(sol.clone());
                    }
                    solved(v, outer, sol, false, start)
                }
                Err(e) => {
                    let mut p = Point::bare(v, outer, SOLVE_ERROR);
                    p.message = Some(e.to_string());
                    p
                }
            };
            out.points.push(p);
        }
    }
}

/// Check the sweep's input as the CLI does (exit 2 there, an exception here).
fn plan_of(
    py: Python<'_>,
    base: &Scene,
    vary: Vec<(String, Vec<f64>)>,
    log: bool,
    through_folds: bool,
) -> PyResult<Plan> {
    let bad = |value: f64, message: String| {
        invalid_argument(py, "vary", value, "see the message", message)
    };
    if vary.is_empty() || vary.len() > 2 {
        return Err(bad(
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
                allowed: "no [mesh] tolerance in a sweep (it follows one mesh layout; set mesh.elements instead)",
            },
        ));
    }
    let mut parsed = Vec::new();
    for (name, values) in vary {
        let p: Parameter = name.parse().map_err(|e| scene_error(py, &e))?;
        let f = p.field();
        if values.is_empty() || values.len() > MAX_COUNT {
            return Err(bad(
                values.len() as f64,
                format!(
                    "vary {f} has {} values; allowed: 1 to {MAX_COUNT}",
                    values.len()
                ),
            ));
        }
        for &v in &values {
            if !v.is_finite() {
                return Err(bad(
                    v,
                    format!("vary {f} = {v} is not a finite number; allowed: finite values"),
                ));
            }
            if log && parsed.is_empty() && v <= 0.0 {
                return Err(bad(v, format!("vary {f} = {v} with log = True is not positive; allowed: positive values on a log scale")));
            }
            if let Err(e) = base.with(p, v) {
                if e.no_equilibrium().is_none() {
                    return Err(scene_error(py, &e));
                }
            }
        }
        parsed.push((p, values));
    }
    if let [(a, _), (b, _)] = &parsed[..] {
        if a == b {
            return Err(bad(
                f64::NAN,
                format!(
                    "vary {} is given twice; allowed: two different parameters",
                    a.field()
                ),
            ));
        }
        if matches!(
            (a, b),
            (Parameter::GammaSl, Parameter::YoungAngleDeg)
                | (Parameter::YoungAngleDeg, Parameter::GammaSl)
        ) {
            return Err(bad(f64::NAN, "vary surface.gamma_sl and surface.young_angle_deg set the same number (gamma_sl = gamma_sv - cos theta_Y); allowed: vary one of them".into()));
        }
    }
    let points: usize = parsed.iter().map(|(_, v)| v.len()).product();
    if points > MAX_POINTS {
        return Err(bad(points as f64, format!("the sweep has {points} points; allowed: at most {MAX_POINTS} (split it into several sweeps)")));
    }
    let mut it = parsed.into_iter();
    let (inner, values) = it.next().expect("one parameter at least");
    Ok(Plan {
        inner,
        values,
        outer: it.next(),
        log,
        through_folds,
    })
}

/// Rows, results, folds and notes of a sweep.
type SweepOut<'py> = (
    Bound<'py, PyList>,
    Bound<'py, PyList>,
    Bound<'py, PyList>,
    Vec<String>,
);

/// Follow the sweep: (rows, results, folds, notes); the rows are dicts in
/// line and path order, `results[i]` the Result of row i (None unless it converged).
#[pyfunction]
#[pyo3(signature = (scene, vary, log=false, through_folds=false, threads=None))]
pub fn _sweep<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    vary: Vec<(String, Vec<f64>)>,
    log: bool,
    through_folds: bool,
    threads: Option<usize>,
) -> PyResult<SweepOut<'py>> {
    let base = scene_of(Some(scene))?;
    let plan = plan_of(py, &base, vary, log, through_folds)?;
    let outer: Vec<Option<f64>> = match &plan.outer {
        Some((_, v)) => v.iter().map(|&x| Some(x)).collect(),
        None => vec![None],
    };
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, outer.len());
    let lines: Vec<Line> = py.detach(|| {
        let next = AtomicUsize::new(0);
        let done: Mutex<Vec<Option<Line>>> = Mutex::new((0..outer.len()).map(|_| None).collect());
        std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= outer.len() {
                        break;
                    }
                    let line = catch_unwind(AssertUnwindSafe(|| plan.line(&base, i, outer[i])))
                        .unwrap_or_else(|_| Line {
                            points: plan
                                .values
                                .iter()
                                .map(|&v| {
                                    let mut p = Point::bare(v, outer[i], SOLVE_ERROR);
                                    p.message =
                                        Some("internal error; please report the scene".into());
                                    p
                                })
                                .collect(),
                            folds: Vec::new(),
                            notes: Vec::new(),
                        });
                    done.lock().unwrap_or_else(|p| p.into_inner())[i] = Some(line);
                });
            }
        });
        done.into_inner()
            .unwrap_or_else(|p| p.into_inner())
            .into_iter()
            .flatten()
            .collect()
    });
    let rows = PyList::empty(py);
    let results = PyList::empty(py);
    let folds = PyList::empty(py);
    let mut notes = Vec::new();
    let inner_field = plan.inner.field();
    let outer_field = plan.outer.as_ref().map(|(p, _)| p.field());
    for (li, line) in lines.into_iter().enumerate() {
        notes.extend(line.notes);
        for f in line.folds {
            let d = PyDict::new(py);
            d.set_item("line", f.line)?;
            if let Some(of) = outer_field {
                d.set_item(of, f.outer)?;
            }
            d.set_item("value", f.value)?;
            d.set_item("stable_before", f.stable_before)?;
            d.set_item("stable_after", f.stable_after)?;
            folds.append(d)?;
        }
        for (pi, p) in line.points.into_iter().enumerate() {
            let d = PyDict::new(py);
            d.set_item(inner_field, p.inner)?;
            if let Some(of) = outer_field {
                d.set_item(of, p.outer)?;
            }
            d.set_item("line", li)?;
            d.set_item("point", pi)?;
            d.set_item("status", &p.status)?;
            d.set_item(
                "reason",
                p.reason.as_ref().map(NoEquilibrium::name).or(p.refusal),
            )?;
            d.set_item("stable", p.stable)?;
            d.set_item("kkt_negative_eigenvalues", p.negatives)?;
            d.set_item("past_fold", p.past_fold)?;
            d.set_item("start", p.start)?;
            let rep = p.solved.as_ref().map(|(_, r)| r);
            for c in REPORT_COLUMNS {
                d.set_item(c, rep.and_then(|r| r.quantity(c)))?;
            }
            d.set_item("newton_iterations", p.newton_iterations)?;
            d.set_item("kkt_residual", p.kkt_residual)?;
            d.set_item("elements", rep.and_then(|r| r.elements))?;
            let errors = rep.and_then(|r| r.errors.as_ref());
            for q in QUANTITIES {
                d.set_item(format!("err_{q}"), errors.map(|e| e.of(q)))?;
            }
            d.set_item("errors_asymptotic", errors.map(|e| e.asymptotic))?;
            d.set_item("solve_ms", p.solve_ms)?;
            d.set_item("message", p.message.as_deref())?;
            match &p.reason {
                Some(r) => d.set_item(
                    "reason_details",
                    crate::convert::json_to_py(py, &serde_json::to_value(r).unwrap_or_default())?,
                )?,
                None => d.set_item("reason_details", py.None())?,
            }
            rows.append(d)?;
            match p.solved {
                Some((sol, rep)) => results.append(Py::new(py, PyRes::fe(sol, rep))?)?,
                None => results.append(py.None())?,
            }
        }
    }
    Ok((rows, results, folds, notes))
}
