//! `elastocap.solve`, `elastocap.Settings` and `elastocap.Solver`: FE
//! solves with the GIL released, panics caught as `SolveError`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Arc, Mutex};

use elastocap_fe::{Request, Settings, Solution, SolveError, Solver};
use elastocap_model::{Report, Scene, SceneError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{internal, scene_error, settings_error, solve_error};
use crate::result::{outcome_error, PyRes};
use crate::scene::scene_of;

/// Run `f` without the GIL; a panic becomes `SolveError`.
pub fn detached<T: Send>(py: Python<'_>, what: &str, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| catch_unwind(AssertUnwindSafe(f)))
        .map_err(|_| internal(py, what))
}

/// `scene` with the CLI's `--elements` / `--tolerance` overrides, if
/// `command` takes it (not a pinned scene).
pub fn with_overrides(
    py: Python<'_>,
    scene: Scene,
    elements: Option<i64>,
    tolerance: Option<f64>,
    command: &str,
) -> PyResult<Scene> {
    let s = crate::scene::fe_scene(py, scene, command)?;
    mesh_overrides(py, s, elements, tolerance)
}

/// `s` with `elements` and `tolerance` set (the mesh's part of
/// [`with_overrides`], for a scene already checked).
fn mesh_overrides(
    py: Python<'_>,
    mut s: Scene,
    elements: Option<i64>,
    tolerance: Option<f64>,
) -> PyResult<Scene> {
    if let Some(n) = elements {
        let r = match usize::try_from(n) {
            Ok(n) => s.with_elements(n),
            Err(_) => Err(SceneError::CountOutOfRange {
                field: "mesh.elements",
                value: n,
                allowed: "a whole number of elements from 24 to 1000000",
            }),
        };
        s = r.map_err(|e| scene_error(py, &e))?;
    }
    if let Some(t) = tolerance {
        s = s.with_tolerance(Some(t)).map_err(|e| scene_error(py, &e))?;
    }
    Ok(s)
}

/// A finished FE solve as a `Result`, or its exception when `check` and
/// the state is not an equilibrium.
pub fn finish(
    py: Python<'_>,
    out: Result<(Solution, Report), SolveError>,
    check: bool,
) -> PyResult<Py<PyRes>> {
    finish_keeping(py, out, check, |_| ())
}

/// [`finish`], `keep` shown the Result before `check` raises.
fn finish_keeping(
    py: Python<'_>,
    out: Result<(Solution, Report), SolveError>,
    check: bool,
    keep: impl FnOnce(&Bound<'_, PyRes>),
) -> PyResult<Py<PyRes>> {
    let (sol, rep) = out.map_err(|e| solve_error(py, &e))?;
    let res = Bound::new(py, PyRes::fe(sol, rep))?;
    keep(&res);
    if check && !res.get().converged() {
        return Err(outcome_error(py, &res));
    }
    Ok(res.unbind())
}

fn reported(r: Result<Solution, SolveError>) -> Result<(Solution, Report), SolveError> {
    r.map(|sol| {
        let rep = elastocap_fe::report::report(&sol);
        (sol, rep)
    })
}

/// Numerical settings of the FE solver (validated; None keeps the default).
#[pyclass(module = "elastocap", name = "Settings", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PySettings {
    pub inner: Settings,
}

#[pymethods]
impl PySettings {
    #[new]
    #[pyo3(signature = (tolerance=None, max_newton_iterations=None, inertia_correction=None, continuation=None, spacing_tolerance=None, max_reguides=None, error_estimate=None, verbose=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        tolerance: Option<f64>,
        max_newton_iterations: Option<usize>,
        inertia_correction: Option<bool>,
        continuation: Option<bool>,
        spacing_tolerance: Option<f64>,
        max_reguides: Option<usize>,
        error_estimate: Option<bool>,
        verbose: Option<bool>,
    ) -> PyResult<PySettings> {
        let mut s = Settings::default();
        if let Some(x) = tolerance {
            s = s.with_tolerance(x);
        }
        if let Some(x) = max_newton_iterations {
            s = s.with_max_newton_iterations(x);
        }
        if let Some(x) = inertia_correction {
            s = s.with_inertia_correction(x);
        }
        if let Some(x) = continuation {
            s = s.with_continuation(x);
        }
        if let Some(x) = spacing_tolerance {
            s = s.with_spacing_tolerance(x);
        }
        if let Some(x) = max_reguides {
            s = s.with_max_reguides(x);
        }
        if let Some(x) = error_estimate {
            s = s.with_error_estimate(x);
        }
        if let Some(x) = verbose {
            s = s.with_verbose(x);
        }
        s.validate().map_err(|e| settings_error(py, &e))?;
        Ok(PySettings { inner: s })
    }

    /// Newton stops at this scaled KKT residual (default 1e-10).
    #[getter]
    fn tolerance(&self) -> f64 {
        self.inner.tolerance()
    }
    /// Newton iterations of one run (default 200).
    #[getter]
    fn max_newton_iterations(&self) -> usize {
        self.inner.max_newton_iterations()
    }
    /// Shift the Hessian to the inertia of a minimum (default True).
    #[getter]
    fn inertia_correction(&self) -> bool {
        self.inner.inertia_correction()
    }
    /// Continue from an easier scene when the direct solve fails (default True).
    #[getter]
    fn continuation(&self) -> bool {
        self.inner.continuation()
    }
    /// Drop mesh re-guiding tolerance (default 0.002).
    #[getter]
    fn spacing_tolerance(&self) -> f64 {
        self.inner.spacing_tolerance()
    }
    /// Re-guidings per Newton run (default 12).
    #[getter]
    fn max_reguides(&self) -> usize {
        self.inner.max_reguides()
    }
    /// Estimate every number's discretization error (default True).
    #[getter]
    fn error_estimate(&self) -> bool {
        self.inner.error_estimate()
    }
    /// Print continuation steps on stderr (default False).
    #[getter]
    fn verbose(&self) -> bool {
        self.inner.verbose()
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let s = &slf.get().inner;
        let args = (
            s.tolerance(),
            s.max_newton_iterations(),
            s.inertia_correction(),
            s.continuation(),
            s.spacing_tolerance(),
            s.max_reguides(),
            s.error_estimate(),
            s.verbose(),
        )
            .into_pyobject(py)?;
        Ok((slf.get_type().into_any(), args))
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Settings(tolerance={:e}, max_newton_iterations={}, inertia_correction={}, continuation={}, spacing_tolerance={}, max_reguides={}, error_estimate={}, verbose={})",
            s.tolerance(),
            s.max_newton_iterations(),
            py_bool(s.inertia_correction()),
            py_bool(s.continuation()),
            s.spacing_tolerance(),
            s.max_reguides(),
            py_bool(s.error_estimate()),
            py_bool(s.verbose())
        )
    }
}

fn py_bool(b: bool) -> &'static str {
    if b {
        "True"
    } else {
        "False"
    }
}

fn settings_of(s: Option<PyRef<'_, PySettings>>) -> Settings {
    s.map_or_else(Settings::default, |s| s.inner.clone())
}

/// Solve a scene by the FE minimizer (as `elastocap solve`).
#[pyfunction]
#[pyo3(signature = (scene=None, elements=None, tolerance=None, *, settings=None, check=true))]
pub fn solve(
    py: Python<'_>,
    scene: Option<&Bound<'_, PyAny>>,
    elements: Option<i64>,
    tolerance: Option<f64>,
    settings: Option<PyRef<'_, PySettings>>,
    check: bool,
) -> PyResult<Py<PyRes>> {
    let scene = scene_of(scene)?;
    if scene.pin().is_some() {
        return solve_pinned(py, scene, elements, tolerance, settings_of(settings), check);
    }
    let scene = with_overrides(py, scene, elements, tolerance, "solve")?;
    let settings = settings_of(settings);
    let out = detached(py, "solve", || {
        let mut solver = Solver::new(settings)?;
        reported(solver.solve(&scene))
    })?;
    finish(py, out, check)
}

/// `solve` of a needle or pinned scene by the FE, as `elastocap solve`:
/// a pinned line held (or sliding at its bound), a needle's drop by the
/// plate pinned at the rim (`elastocap_fe::needle`; its profile in the
/// needle's units).
fn solve_pinned(
    py: Python<'_>,
    scene: Scene,
    elements: Option<i64>,
    tolerance: Option<f64>,
    settings: Settings,
    check: bool,
) -> PyResult<Py<PyRes>> {
    let s = mesh_overrides(py, scene, elements, tolerance)?;
    let needle = s.is_needle();
    let out = detached(py, "solve", || {
        let mut solver = Solver::new(settings)?;
        if needle {
            elastocap_fe::needle::solve(&mut solver, &s)
        } else {
            reported(solver.solve(&s))
        }
    })?;
    if !needle {
        return finish(py, out, check);
    }
    let (sol, rep) = out.map_err(|e| solve_error(py, &e))?;
    let res = Bound::new(py, PyRes::fe_needle(sol, rep))?;
    if check && !res.get().converged() {
        return Err(outcome_error(py, &res));
    }
    Ok(res.unbind())
}

/// An FE solver that keeps its mesh layout's symbolic factorization and
/// its last solution across solves (warm starts). Safe to share between
/// threads: calls on one solver run one at a time.
#[pyclass(module = "elastocap", name = "Solver", frozen)]
pub struct PySolver {
    inner: Mutex<Solver>,
    settings: Settings,
    /// the last Result this solver returned (whatever its status)
    last: Mutex<Option<Py<PyRes>>>,
}

impl PySolver {
    /// The solver (a solve on another thread holds it: wait without the GIL).
    fn lock(&self) -> std::sync::MutexGuard<'_, Solver> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn run(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut Solver) -> Result<Solution, SolveError> + Send,
    ) -> PyResult<Result<(Solution, Report), SolveError>> {
        detached(py, "Solver", || {
            let mut s = self.lock();
            let out = catch_unwind(AssertUnwindSafe(|| reported(f(&mut s))));
            match out {
                Ok(r) => Some(r),
                Err(_) => {
                    // a panic may leave the caches half-updated: start afresh
                    if let Ok(fresh) = Solver::new(self.settings.clone()) {
                        *s = fresh;
                    }
                    None
                }
            }
        })?
        .ok_or_else(|| internal(py, "Solver"))
    }

    /// [`finish`], the Result kept as this solver's last.
    fn finish(
        &self,
        py: Python<'_>,
        out: Result<(Solution, Report), SolveError>,
        check: bool,
    ) -> PyResult<Py<PyRes>> {
        finish_keeping(py, out, check, |res| {
            *self.last.lock().unwrap_or_else(|p| p.into_inner()) = Some(res.clone().unbind());
        })
    }
}

#[pymethods]
impl PySolver {
    #[new]
    #[pyo3(signature = (settings=None))]
    fn new(py: Python<'_>, settings: Option<PyRef<'_, PySettings>>) -> PyResult<PySolver> {
        let settings = settings_of(settings);
        let inner = Solver::new(settings.clone()).map_err(|e| settings_error(py, &e))?;
        Ok(PySolver {
            inner: Mutex::new(inner),
            settings,
            last: Mutex::new(None),
        })
    }

    /// Solve `scene`: cold, or warm from `start` (a Result of this or
    /// another FE solve; its mesh is kept). `frozen_contact_reference`
    /// holds A fixed (a member of the force-only family);
    /// `initial_angle_deg` is the cap guess's angle.
    #[pyo3(signature = (scene=None, elements=None, tolerance=None, *, start=None, initial_angle_deg=None, frozen_contact_reference=None, check=true))]
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        py: Python<'_>,
        scene: Option<&Bound<'_, PyAny>>,
        elements: Option<i64>,
        tolerance: Option<f64>,
        start: Option<PyRef<'_, PyRes>>,
        initial_angle_deg: Option<f64>,
        frozen_contact_reference: Option<f64>,
        check: bool,
    ) -> PyResult<Py<PyRes>> {
        let scene = with_overrides(py, scene_of(scene)?, elements, tolerance, "Solver.solve")?;
        let start: Option<Arc<Solution>> = match start {
            None => None,
            Some(r) => Some(r.solution.clone().ok_or_else(|| {
                crate::errors::invalid_argument(
                    py,
                    "start",
                    f64::NAN,
                    "an FE Result of this session (shooting and unpickled results carry no state)",
                    "start has no FE state to warm-start from; allowed: an FE Result of this session (shooting and unpickled results carry no state)".into(),
                )
            })?),
        };
        let out = self.run(py, |s| {
            let mut req = Request::new(&scene);
            if let Some(st) = start.as_deref() {
                req = req.with_start(st.state());
            }
            if let Some(d) = initial_angle_deg {
                req = req.with_initial_angle_deg(d);
            }
            if let Some(a) = frozen_contact_reference {
                req = req.with_frozen_contact_reference(a);
            }
            s.solve_request(&req)
        })?;
        self.finish(py, out, check)
    }

    /// Re-solve for a changed scene, warm-started from this solver's last
    /// solution when it converged on the same mesh layout (cold otherwise,
    /// or when the warm start does not converge).
    #[pyo3(signature = (scene, *, check=true))]
    fn update(&self, py: Python<'_>, scene: &Bound<'_, PyAny>, check: bool) -> PyResult<Py<PyRes>> {
        let scene = scene_of(Some(scene))?;
        let out = self.run(py, |s| s.update_scene(&scene))?;
        self.finish(py, out, check)
    }

    /// Symbolic analyses done (one per mesh layout).
    #[getter]
    fn symbolic_analyses(&self, py: Python<'_>) -> usize {
        py.detach(|| self.lock().symbolic_analyses())
    }

    /// The last solution this solver returned, as a Result (None before the first).
    #[getter]
    fn last(&self, py: Python<'_>) -> Option<Py<PyRes>> {
        let last = self.last.lock().unwrap_or_else(|p| p.into_inner());
        last.as_ref().map(|r| r.clone_ref(py))
    }

    #[getter]
    fn settings(&self) -> PySettings {
        PySettings {
            inner: self.settings.clone(),
        }
    }
}
