//! `elastocap.shoot`, `elastocap.verify` and the force-only family: the
//! CLI's own functions, their JSON the CLI's.

use elastocap_app::compare::{shooting_any, verification};
use elastocap_app::family::{members, A_RANGE, MAX_MEMBERS};
use elastocap_model::Quantity;
use pyo3::prelude::*;

use crate::convert::json_to_py;
use crate::errors::{invalid_argument, shoot_error, solve_error};
use crate::result::PyRes;
use crate::scene::scene_of;
use crate::solver::{detached, with_overrides};

/// Solve a scene by shooting the ODEs of Appendix C (the cross-check, as
/// `elastocap shoot`; a Mooney-Rivlin, neo-Hookean or swollen membrane by
/// the general-membrane equations (2.3)). No equilibrium raises
/// `NoEquilibrium` with the same typed reason as the FE's.
#[pyfunction]
#[pyo3(signature = (scene=None))]
pub fn shoot(py: Python<'_>, scene: Option<&Bound<'_, PyAny>>) -> PyResult<Py<PyRes>> {
    let scene = scene_of(scene)?;
    match detached(py, "shoot", || shooting_any(&scene))? {
        Ok(rep) => Py::new(py, PyRes::shooting(rep)),
        Err(e) => Err(shoot_error(py, &e)),
    }
}

/// The FE and shooting solutions side by side (`elastocap verify`).
#[pyclass(module = "elastocap", name = "Verification", frozen)]
pub struct PyVerification {
    json: serde_json::Value,
    fe: Py<PyRes>,
    shooting: Option<Py<PyRes>>,
    fe_outcome: String,
    shooting_outcome: String,
    all_pass: bool,
    same_reason: bool,
}

#[pymethods]
impl PyVerification {
    /// What `elastocap verify --json` prints.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }
    /// The FE result (an equilibrium or not: see its status).
    #[getter]
    fn fe(&self, py: Python<'_>) -> Py<PyRes> {
        self.fe.clone_ref(py)
    }
    /// The shooting result (None when shooting found no equilibrium).
    #[getter]
    fn shooting(&self, py: Python<'_>) -> Option<Py<PyRes>> {
        self.shooting.as_ref().map(|s| s.clone_ref(py))
    }
    /// "an equilibrium" or the FE's reason why not, in one line.
    #[getter]
    fn fe_outcome(&self) -> &str {
        &self.fe_outcome
    }
    /// "an equilibrium" or the shooting's reason why not.
    #[getter]
    fn shooting_outcome(&self) -> &str {
        &self.shooting_outcome
    }
    /// Every compared quantity agrees within 3 x (FE + shooting
    /// estimates) + 1e-8 max(1, |value|) (False without an equilibrium).
    #[getter]
    fn all_pass(&self) -> bool {
        self.all_pass
    }
    /// Neither solver found an equilibrium, for the same physical reason.
    #[getter]
    fn same_reason(&self) -> bool {
        self.same_reason
    }
    /// The rows of the comparison (quantity, fe, shooting, difference,
    /// allowed, fe_error_estimate, shooting_error_estimate, pass); empty
    /// without two equilibria.
    #[getter]
    fn comparison<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            self.json
                .get("comparison")
                .unwrap_or(&serde_json::Value::Array(vec![])),
        )
    }
    fn __repr__(&self) -> String {
        format!(
            "<Verification all_pass={} fe: {} / shooting: {}>",
            if self.all_pass { "True" } else { "False" },
            self.fe_outcome,
            self.shooting_outcome
        )
    }
}

/// Solve by both solvers and compare (`elastocap verify`).
#[pyfunction]
#[pyo3(signature = (scene=None, elements=None, tolerance=None))]
pub fn verify(
    py: Python<'_>,
    scene: Option<&Bound<'_, PyAny>>,
    elements: Option<i64>,
    tolerance: Option<f64>,
) -> PyResult<PyVerification> {
    let scene = with_overrides(py, scene_of(scene)?, elements, tolerance, "verify")?;
    let v = detached(py, "verify", || verification(&scene))?.map_err(|e| solve_error(py, &e))?;
    let json = v.to_json();
    let (fe_outcome, shooting_outcome) = (v.fe_line(), v.shooting_line());
    let (all_pass, same_reason) = (v.all_pass(), v.same_reason());
    let shooting = match v.shooting {
        Ok(rep) => Some(Py::new(py, PyRes::shooting(rep))?),
        Err(_) => None,
    };
    Ok(PyVerification {
        json,
        fe: Py::new(py, PyRes::fe(v.fe_solution, v.fe))?,
        shooting,
        fe_outcome,
        shooting_outcome,
        all_pass,
        same_reason,
    })
}

/// The force-only family's members as the CLI's JSON rows.
#[pyfunction]
#[pyo3(signature = (scene, start, end, count))]
pub fn _family<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    start: f64,
    end: f64,
    count: i64,
) -> PyResult<Bound<'py, PyAny>> {
    let scene = scene_of(Some(scene))?;
    let n = usize::try_from(count).unwrap_or(0);
    if !(start >= A_RANGE.0 && start < end && end <= A_RANGE.1 && (2..=MAX_MEMBERS).contains(&n)) {
        return Err(invalid_argument(
            py,
            Quantity::ContactReference.name(),
            start,
            "A0 < A1 in [0.001, 0.999] and 2 <= N <= 1000",
            format!(
                "contact_reference = ({start}, {end}, {count}) is not valid; allowed: {} <= start < end <= {} and 2 <= count <= {MAX_MEMBERS}",
                A_RANGE.0, A_RANGE.1
            ),
        ));
    }
    let m = detached(py, "family", || members(&scene, (start, end, n)))?;
    json_to_py(py, &serde_json::to_value(&m).unwrap_or_default())
}
