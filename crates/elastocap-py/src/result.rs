//! `elastocap.Result` (one report, every field an attribute, `to_dict()`
//! the CLI's JSON) and `elastocap.Errors` (its error estimates).

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use elastocap_fe::Solution;
use elastocap_model::{Errors, Profile, Quantity, Report, Status};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::json_to_py;
use crate::errors::{raise, reason_attrs};

/// One solve's report. Angles in degrees, lengths by the clamp radius r0,
/// tensions by the liquid-air tension; `to_dict()` is the CLI's `--json`.
#[pyclass(module = "elastocap", name = "Result", frozen)]
pub struct PyRes {
    pub report: Report,
    /// what the CLI prints with `--json`
    pub json: serde_json::Value,
    /// the FE state (profile, warm starts); None for shooting and unpickled results
    pub solution: Option<Arc<Solution>>,
    /// why the state is not an equilibrium (the CLI's line), when it is not
    why: Option<String>,
    profile: OnceLock<Option<Profile>>,
}

impl PyRes {
    /// An FE result, reported as the CLI reports it.
    pub fn fe(sol: Solution, rep: Report) -> PyRes {
        let json = elastocap_app::solve::report_json(&sol, &rep);
        let why = (!sol.converged()).then(|| elastocap_app::solve::why_not(&sol, &rep));
        PyRes {
            report: rep,
            json,
            solution: Some(Arc::new(sol)),
            why,
            profile: OnceLock::new(),
        }
    }

    /// An FE needle drop (`elastocap_fe::needle::solve`): reported as the
    /// CLI reports it, its profile in the needle's units (lengths by its
    /// outer radius, as `solve --profile`); its state (the plate's, lengths
    /// scaled) is not kept, so it gives no warm start.
    pub fn fe_needle(sol: Solution, rep: Report) -> PyRes {
        let profile = OnceLock::new();
        if sol.converged() {
            let _ = profile.set(Some(elastocap_fe::needle::profile(&sol)));
        }
        PyRes {
            solution: None,
            profile,
            ..PyRes::fe(sol, rep)
        }
    }

    /// A shooting report (`elastocap shoot --json`).
    pub fn shooting(rep: Report) -> PyRes {
        PyRes {
            json: serde_json::to_value(&rep).unwrap_or_default(),
            report: rep,
            solution: None,
            why: None,
            profile: OnceLock::new(),
        }
    }

    pub fn converged(&self) -> bool {
        self.report.status.converged()
    }

    fn profile_data(&self) -> Option<&Profile> {
        self.profile
            .get_or_init(|| {
                self.solution
                    .as_ref()
                    .map(|s| elastocap_fe::profile::profile(s))
            })
            .as_ref()
    }
}

/// The exception of a result that is not an equilibrium: `NoEquilibrium`
/// with the reason, else `NotConverged` with the status.
pub fn outcome_error(py: Python<'_>, res: &Bound<'_, PyRes>) -> PyErr {
    let r = res.get();
    let message = r.why.clone().unwrap_or_else(|| match &r.report.reason {
        Some(reason) => format!("no equilibrium: {reason}"),
        None => format!("the solve did not converge ({})", r.report.status),
    });
    let mut attrs = vec![
        ("result", res.clone().into_any()),
        (
            "method",
            pyo3::types::PyString::new(py, &r.report.method).into_any(),
        ),
    ];
    if r.report.status == Status::NoEquilibrium {
        if let Some(reason) = &r.report.reason {
            attrs.extend(reason_attrs(py, reason));
        }
        return raise(py, "NoEquilibrium", message, attrs);
    }
    attrs.push((
        "status",
        pyo3::types::PyString::new(py, r.report.status.as_str()).into_any(),
    ));
    if let Ok(c) = json_to_py(
        py,
        &serde_json::to_value(&r.report.checks_failed).unwrap_or_default(),
    ) {
        attrs.push(("checks_failed", c));
    }
    raise(py, "NotConverged", message, attrs)
}

fn to_toml_text<T: serde::Serialize>(x: &T) -> Option<String> {
    toml::to_string(x).ok()
}

fn map<'py>(py: Python<'py>, m: &BTreeMap<String, f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in m {
        d.set_item(k, v)?;
    }
    Ok(d)
}

#[pymethods]
impl PyRes {
    /// The report as the CLI's `--json` writes it (NaN as None).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }

    /// The equilibrium's shape, node by node, as numpy arrays of one
    /// length n (every node of the drop, then the wet membrane, then the
    /// dry membrane): `part` ("drop", "wet", "dry"), `s` (arc length from
    /// the curve's start: apex, centre, triple point), `r`, `z` (z up from
    /// the clamp plane), `R` (reference radius), `lambda_s`, `lambda_phi`
    /// (stretches from the pre-stretched state), `t_s`, `t_phi`
    /// (mechanical tensions T^m), `lambda_s_total`, `lambda_phi_total`
    /// (stretches from the unstretched state, NaN when lambda_0 is not
    /// known). Lengths by r0, tensions by the liquid-air tension; membrane
    /// columns are NaN on the drop. Only an
    /// FE equilibrium has a profile.
    fn profile<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let py = slf.py();
        let me = slf.get();
        if !me.converged() {
            return Err(outcome_error(py, slf));
        }
        let Some(p) = me.profile_data() else {
            return Err(raise(
                py,
                "ElastocapError",
                "a shooting result has no profile; solve the scene with elastocap.solve".into(),
                vec![],
            ));
        };
        let d = PyDict::new(py);
        let parts: Vec<&str> = p.rows.iter().map(|r| r.curve.name()).collect();
        d.set_item(
            "part",
            py.import("numpy")?.call_method1("asarray", (parts,))?,
        )?;
        let col = |f: &dyn Fn(&elastocap_model::ProfileRow) -> f64| {
            PyArray1::from_vec(py, p.rows.iter().map(f).collect())
        };
        let o = |x: Option<f64>| x.unwrap_or(f64::NAN);
        d.set_item("s", col(&|r| r.s))?;
        d.set_item("r", col(&|r| r.r))?;
        d.set_item("z", col(&|r| r.z))?;
        d.set_item("R", col(&|r| o(r.r_ref)))?;
        d.set_item("lambda_s", col(&|r| o(r.lambda_s)))?;
        d.set_item("lambda_phi", col(&|r| o(r.lambda_phi)))?;
        d.set_item("t_s", col(&|r| o(r.t_s)))?;
        d.set_item("t_phi", col(&|r| o(r.t_phi)))?;
        d.set_item("lambda_s_total", col(&|r| o(r.lambda_s_total)))?;
        d.set_item("lambda_phi_total", col(&|r| o(r.lambda_phi_total)))?;
        Ok(d)
    }

    /// The profile as the CLI's `--profile` CSV text.
    fn profile_csv(slf: &Bound<'_, Self>) -> PyResult<String> {
        let me = slf.get();
        if !me.converged() {
            return Err(outcome_error(slf.py(), slf));
        }
        match me.profile_data() {
            Some(p) => Ok(p.to_csv()),
            None => Err(raise(
                slf.py(),
                "ElastocapError",
                "a shooting result has no profile; solve the scene with elastocap.solve".into(),
                vec![],
            )),
        }
    }

    /// The error estimate of quantity `q` (NaN when it has none); a name
    /// that is no reported quantity raises KeyError (as `errors[q]`).
    fn error_of(&self, q: &str) -> PyResult<f64> {
        let q: Quantity = q
            .parse()
            .map_err(|e: elastocap_model::quantity::UnknownQuantity| {
                pyo3::exceptions::PyKeyError::new_err(e.to_string())
            })?;
        Ok(self.report.error_of(q))
    }

    /// True for an equilibrium that passed every acceptance check.
    #[getter(converged)]
    fn is_converged(&self) -> bool {
        self.converged()
    }
    /// "fe" or "shooting".
    #[getter]
    fn method(&self) -> &str {
        &self.report.method
    }
    /// "converged", "no equilibrium", "maximum iterations reached", ...
    #[getter]
    fn status(&self) -> &'static str {
        self.report.status.as_str()
    }
    /// The typed no-equilibrium reason as the JSON writes it (None when there is none).
    #[getter]
    fn reason<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            self.json.get("reason").unwrap_or(&serde_json::Value::Null),
        )
    }
    /// The acceptance checks the state failed (check, value, allowed).
    #[getter]
    fn checks_failed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &serde_json::to_value(&self.report.checks_failed).unwrap_or_default(),
        )
    }
    /// "sessile" or "pendent".
    #[getter]
    fn kind(&self) -> &str {
        &self.report.kind
    }
    /// V / r0^3.
    #[getter]
    fn volume(&self) -> f64 {
        self.report.volume
    }
    /// T0.
    #[getter]
    fn pretension(&self) -> Option<f64> {
        present(self.report.pretension)
    }
    /// Drop angle with the horizontal at the triple point [deg].
    #[getter]
    fn theta_d_deg(&self) -> f64 {
        self.report.theta_d_deg
    }
    /// Wet-membrane angle at the triple point [deg] (< 0: a bulge).
    #[getter]
    fn theta_wm_deg(&self) -> Option<f64> {
        present(self.report.theta_wm_deg)
    }
    /// Dry-membrane angle at the triple point [deg].
    #[getter]
    fn theta_dm_deg(&self) -> Option<f64> {
        present(self.report.theta_dm_deg)
    }
    /// Total wet-membrane tension T_wm.
    #[getter]
    fn t_wm(&self) -> Option<f64> {
        present(self.report.t_wm)
    }
    /// Total dry-membrane tension T_dm.
    #[getter]
    fn t_dm(&self) -> Option<f64> {
        present(self.report.t_dm)
    }
    /// Mechanical tension T^m at the triple point.
    #[getter]
    fn t_m(&self) -> Option<f64> {
        present(self.report.t_m)
    }
    /// a: current radius of the contact circle.
    #[getter]
    fn contact_radius(&self) -> f64 {
        self.report.contact_radius
    }
    /// A: reference radius of the contact circle.
    #[getter]
    fn contact_reference(&self) -> Option<f64> {
        present(self.report.contact_reference)
    }
    /// Signed height z of the apex above the clamp plane.
    #[getter]
    fn apex_height(&self) -> f64 {
        self.report.apex_height
    }
    /// beta = 1/b, the apex curvature.
    #[getter]
    fn apex_curvature(&self) -> f64 {
        self.report.apex_curvature
    }
    /// The volume multiplier p (liquid pressure at z = 0).
    #[getter]
    fn pressure(&self) -> f64 {
        self.report.pressure
    }
    /// H_T at the solution.
    #[getter]
    fn energy(&self) -> f64 {
        self.report.energy
    }
    /// Meridional stretch on the wet side of the triple point.
    #[getter]
    fn stretch_s_wet(&self) -> Option<f64> {
        present(self.report.stretch_s_wet)
    }
    /// Meridional stretch on the dry side of the triple point.
    #[getter]
    fn stretch_s_dry(&self) -> Option<f64> {
        present(self.report.stretch_s_dry)
    }
    /// |wet - dry| / dry; (5.12) says 0.
    #[getter]
    fn stretch_jump(&self) -> Option<f64> {
        present(self.report.stretch_jump)
    }
    /// |(2.27)| with the reported angles and tensions.
    #[getter]
    fn force_balance_residual(&self) -> f64 {
        self.report.force_balance_residual
    }
    /// Spread of the element-wise T^m over the membrane, relative.
    #[getter]
    fn tm_variation(&self) -> Option<f64> {
        present(self.report.tm_variation)
    }
    /// Residual of (3.15), relative to T0.
    #[getter]
    fn pretension_residual(&self) -> Option<f64> {
        present(self.report.pretension_residual)
    }
    /// Newton iterations of the whole solve.
    #[getter]
    fn newton_iterations(&self) -> usize {
        self.report.newton_iterations
    }
    /// The scaled KKT residual reached.
    #[getter]
    fn kkt_residual(&self) -> f64 {
        self.report.kkt_residual
    }
    /// A minimum of H_T at fixed volume (FE: the KKT inertia; shooting: the branch).
    #[getter]
    fn stable(&self) -> bool {
        self.report.stable
    }
    /// Negative eigenvalues of the KKT matrix (1 at a minimum; None for shooting).
    #[getter]
    fn kkt_negative_eigenvalues(&self) -> Option<usize> {
        self.report.kkt_negative_eigenvalues
    }
    /// Element count (None for shooting).
    #[getter]
    fn elements(&self) -> Option<usize> {
        self.report.elements
    }
    /// The energy terms assembled.
    #[getter]
    fn effects(&self) -> Vec<String> {
        self.report.effects.clone()
    }
    /// The a-posteriori error estimates (None when there are none).
    #[getter]
    fn errors(&self) -> Option<PyErrors> {
        self.report.errors.clone().map(|inner| PyErrors { inner })
    }
    /// Wall time of the solve itself [ms].
    #[getter]
    fn solve_ms(&self) -> f64 {
        self.report.solve_ms
    }
    /// The quantities are Richardson-extrapolated values.
    #[getter]
    fn extrapolated(&self) -> bool {
        self.report.extrapolated
    }
    /// How continuation from an easier scene got there (FE; None when not needed).
    #[getter]
    fn continuation(&self) -> Option<String> {
        self.json
            .get("continuation")
            .and_then(|c| c.as_str())
            .map(String::from)
    }

    /// Any other field of the JSON report, as `to_dict()` has it.
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.json.get(name) {
            Some(v) => json_to_py(py, v),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'Result' object has no attribute '{name}'"
            ))),
        }
    }

    fn __repr__(&self) -> String {
        let r = &self.report;
        if r.status.converged() {
            format!(
                "<Result {} {} V={} T0={}: theta_d={:.6} deg, a={:.6}, {}>",
                r.method, r.kind, r.volume, r.pretension, r.theta_d_deg, r.contact_radius, r.status
            )
        } else {
            format!(
                "<Result {} {} V={} T0={}: {}>",
                r.method, r.kind, r.volume, r.pretension, r.status
            )
        }
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let ctor = slf.get_type().getattr("_from_state")?;
        // TOML keeps every float exactly (and NaN); the JSON is rebuilt from it
        let continuation = me
            .json
            .get("continuation")
            .and_then(|c| c.as_str())
            .map(String::from);
        let state = (
            to_toml_text(&me.report),
            continuation,
            me.profile_data().and_then(to_toml_text),
            me.why.clone(),
        );
        Ok((ctor, PyTuple::new(py, [state.into_pyobject(py)?])?))
    }

    /// Rebuild a pickled result (no FE state: no warm start from it).
    #[staticmethod]
    fn _from_state(
        py: Python<'_>,
        state: (
            Option<String>,
            Option<String>,
            Option<String>,
            Option<String>,
        ),
    ) -> PyResult<PyRes> {
        let bad = |what: &str| {
            raise(
                py,
                "ElastocapError",
                format!("cannot unpickle a Result: {what}"),
                vec![],
            )
        };
        let (report, continuation, profile, why) = state;
        let report: Report = toml::from_str(&report.ok_or_else(|| bad("no report"))?)
            .map_err(|e| bad(&e.to_string()))?;
        // as `report_json` made it: the report and, for the FE, the continuation line
        let mut json = serde_json::to_value(&report).unwrap_or_default();
        if let (true, Some(o)) = (report.method == "fe", json.as_object_mut()) {
            o.insert(
                "continuation".into(),
                continuation.map_or(serde_json::Value::Null, serde_json::Value::String),
            );
        }
        let profile = match profile {
            Some(p) => Some(toml::from_str::<Profile>(&p).map_err(|e| bad(&e.to_string()))?),
            None => None,
        };
        Ok(PyRes {
            report,
            json,
            solution: None,
            why,
            profile: OnceLock::from(profile),
        })
    }
}

/// Error estimates: `errors["theta_d_deg"]` is the estimated
/// |value - exact| of that quantity in its unit (degrees for angles).
#[pyclass(module = "elastocap", name = "Errors", frozen)]
pub struct PyErrors {
    inner: Errors,
}

#[pymethods]
impl PyErrors {
    /// How the estimate was made, e.g. "richardson 400/200/100 elements".
    #[getter]
    fn method(&self) -> &str {
        &self.inner.method
    }
    /// Quantity -> estimated error.
    #[getter]
    fn estimates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        map(py, &self.inner.estimates)
    }
    /// Convergence order observed from three meshes (None with two).
    #[getter]
    fn observed_order(&self) -> Option<f64> {
        self.inner.observed_order
    }
    /// Every quantity converges at the scheme's order 2 (the estimate can be trusted).
    #[getter]
    fn asymptotic(&self) -> bool {
        self.inner.asymptotic
    }
    /// The Richardson-extrapolated values, when made.
    #[getter]
    fn extrapolated<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .extrapolated
            .as_ref()
            .map(|m| map(py, m))
            .transpose()
    }
    /// The estimated errors of the extrapolated values, when made.
    #[getter]
    fn extrapolated_errors<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .extrapolated_errors
            .as_ref()
            .map(|m| map(py, m))
            .transpose()
    }
    /// The JSON `errors` object.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(&self.inner).unwrap_or_default())
    }
    /// The estimate of `q`, or `default` when there is none.
    #[pyo3(signature = (q, default=None))]
    fn get(&self, q: &str, default: Option<f64>) -> Option<f64> {
        self.inner.estimates.get(q).copied().or(default)
    }
    fn keys(&self) -> Vec<String> {
        self.inner.estimates.keys().cloned().collect()
    }
    fn items(&self) -> Vec<(String, f64)> {
        self.inner
            .estimates
            .iter()
            .map(|(k, v)| (k.clone(), *v))
            .collect()
    }
    fn __getitem__(&self, q: &str) -> PyResult<f64> {
        self.inner
            .estimates
            .get(q)
            .copied()
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(q.to_string()))
    }
    fn __contains__(&self, q: &str) -> bool {
        self.inner.estimates.contains_key(q)
    }
    fn __len__(&self) -> usize {
        self.inner.estimates.len()
    }
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(pyo3::types::PyList::new(py, self.keys())?
            .try_iter()?
            .into_any())
    }
    fn __repr__(&self) -> String {
        format!(
            "<Errors {} (asymptotic: {}), {} {:.2e}>",
            self.inner.method,
            self.inner.asymptotic,
            Quantity::ThetaD,
            self.inner.get(Quantity::ThetaD)
        )
    }
}

/// A quantity the scene does not have (NaN in the report: a rigid
/// substrate's membrane numbers, an I2-only check on another material) is
/// None, as `null` in the JSON.
fn present(x: f64) -> Option<f64> {
    (!x.is_nan()).then_some(x)
}
