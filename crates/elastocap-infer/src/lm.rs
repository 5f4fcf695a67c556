//! The outer loop: bounded Gauss–Newton / Levenberg–Marquardt with a
//! trust-region box. Each step is the QP of [`crate::step`]; a step is
//! accepted when the actual reduction of 1/2 chi^2 is at least 1e-4 of the
//! predicted one, and the box radius grows (x2) after a very good step that
//! hit it and shrinks (to a quarter of the step) after a poor or rejected
//! one (or a forward solve that found no equilibrium at the trial point).
//! Converged when the next step changes no parameter by more than
//! [`STEP_TOLERANCE`] of its standard error (the data cannot see such a
//! change), or the predicted reduction is below 1e-12 (1 + chi^2 / 2).

use nalgebra::DMatrix;

use crate::covariance::covariance;
use crate::free::Constraint;
use crate::identifiability::{check, Unidentifiable};
use crate::residuals::{Model, State};
use crate::step::{solve_step, Step};

/// A step smaller than this many standard errors in every parameter ends the fit.
pub const STEP_TOLERANCE: f64 = 1e-3;

/// How a fit ended.
#[derive(Debug, Clone, PartialEq)]
pub enum FitStatus {
    /// the step fell below [`STEP_TOLERANCE`] standard errors in every
    /// parameter (or the trust region vanished at a stationary point)
    Converged,
    /// [`FitOptions::max_iterations`] spent
    MaxIterations,
    /// a forward solve found no equilibrium (at the start, or at every
    /// trial point down to a vanishing trust region)
    ForwardSolveFailed {
        /// 1-based
        experiment: usize,
        /// the solve's status and reason, in words
        reason: String,
    },
    /// the step QP could not be solved
    StepFailed {
        /// the QP's failure, in words
        reason: String,
    },
    /// the data cannot determine the unknowns (the weak combination and what would separate it)
    Unidentifiable(Unidentifiable),
    /// converged, but an estimate's discretization error exceeds
    /// [`crate::discretization::MAX_BIAS`] of its standard error, or the
    /// error could not be estimated
    MeshTooCoarse {
        /// which estimate, and the element count that would do
        reason: String,
    },
    /// converged, but the data contradict the model: the chi^2 p-value is
    /// below [`crate::goodness::MIN_P_VALUE`] (`worst`: the largest
    /// normalized residuals, labelled "experiment k quantity")
    PoorFit {
        /// the sum of squared normalized residuals
        chi2: f64,
        /// data - parameters not held by an active bound
        degrees_of_freedom: i64,
        /// P(X >= chi^2), X ~ chi^2(degrees_of_freedom)
        p_value: f64,
        /// the largest normalized residuals, largest first
        worst: Vec<(String, f64)>,
    },
}

impl FitStatus {
    /// The JSON `status` string.
    pub fn as_str(&self) -> &'static str {
        match self {
            FitStatus::Converged => "converged",
            FitStatus::MaxIterations => "maximum iterations reached",
            FitStatus::ForwardSolveFailed { .. } => "forward solve failed",
            FitStatus::StepFailed { .. } => "step failed",
            FitStatus::Unidentifiable(_) => "unidentifiable",
            FitStatus::MeshTooCoarse { .. } => "mesh too coarse",
            FitStatus::PoorFit { .. } => "poor fit",
        }
    }
    /// One line saying why the fit did not converge (`None` when it did).
    pub fn message(&self) -> Option<String> {
        match self {
            FitStatus::Converged => None,
            FitStatus::MaxIterations => Some(
                "the fit reached its iteration limit (--max-iterations) before converging; \
                 start closer (the scene's values are the start) or raise the limit"
                    .into(),
            ),
            FitStatus::ForwardSolveFailed { experiment, reason } => Some(format!(
                "experiment {experiment}: the forward solve failed ({reason}); start from \
                 values with an equilibrium or narrow the bounds in [free]"
            )),
            FitStatus::StepFailed { reason } => Some(reason.clone()),
            FitStatus::Unidentifiable(u) => Some(u.message()),
            FitStatus::MeshTooCoarse { reason } => Some(reason.clone()),
            FitStatus::PoorFit {
                chi2,
                degrees_of_freedom,
                p_value,
                worst,
            } => Some(format!(
                "poor fit: chi^2 = {chi2:.4} with {degrees_of_freedom} degrees of freedom has \
                 p-value {p_value:.2e} < {:.0e}: the model cannot explain the data within \
                 their stated sd (largest residuals: {}); check the measurements and their sd, \
                 the scene's fixed values (volume, gravity, kind, material), or free more \
                 parameters; the estimates and std errors it reports do not hold as measurements",
                crate::goodness::MIN_P_VALUE,
                worst
                    .iter()
                    .map(|(label, r)| format!("{label} {r:+.1} sd"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    }
}

/// Options of a fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Gauss–Newton iterations at most (default 50)
    pub max_iterations: usize,
    /// print one line per iteration on stderr
    pub verbose: bool,
}

impl Default for FitOptions {
    fn default() -> FitOptions {
        FitOptions {
            max_iterations: 50,
            verbose: false,
        }
    }
}

/// The outcome of the loop.
#[derive(Debug, Clone)]
pub struct Fit {
    /// how the fit ended
    pub status: FitStatus,
    /// the last accepted state (`None` when the start had no equilibrium)
    pub state: Option<State>,
    /// d(normalized residual)/d(unknown) at the last state
    pub jacobian: Option<DMatrix<f64>>,
    /// the constraints active at the solution and their multipliers
    pub active: Vec<(Constraint, f64)>,
    /// accepted Gauss–Newton steps
    pub iterations: usize,
    /// 1/2 chi^2 after each accepted step (the start first)
    pub history: Vec<f64>,
}

fn column_norms(j: &DMatrix<f64>) -> Vec<f64> {
    (0..j.ncols()).map(|k| j.column(k).norm()).collect()
}

/// The identifiability check on the unknowns not fixed by an active simple
/// bound; a refusal carries advice derived from the sensitivities at
/// `state` (what addition would separate the parameters, separation.rs).
fn identifiable(
    model: &mut Model,
    j: &DMatrix<f64>,
    state: &State,
    fixed: &[usize],
) -> Result<(), Unidentifiable> {
    let x = &state.x;
    let names: Vec<String> = model
        .setup
        .unknowns
        .iter()
        .map(|u| u.name.clone())
        .collect();
    let cols: Vec<usize> = (0..x.len()).filter(|k| !fixed.contains(k)).collect();
    check(j, &cols, &names, &model.setup.ranges(x)).map_err(|u| {
        let found = crate::separation::candidates(model, state, j, &cols);
        u.with_advice(crate::separation::advice(&found))
    })
}

/// Fit the model from the setup's start.
pub fn fit(model: &mut Model, options: &FitOptions) -> Fit {
    let mut out = Fit {
        status: FitStatus::MaxIterations,
        state: None,
        jacobian: None,
        active: Vec::new(),
        iterations: 0,
        history: Vec::new(),
    };
    let Some((mut state, mut j)) = begin(model, &mut out) else {
        return out;
    };
    let n = state.x.len();
    let mut scale: Vec<f64> = column_norms(&j).iter().map(|s| s.max(1e-12)).collect();
    let mut trust = Trust::new(state.cost());
    loop {
        let x = state.x.clone();
        let cons = model.setup.constraints(&x);
        let ranges = model.setup.ranges(&x);
        // the box: the trust radius, and at most `frac` of a physical range per step
        let radii: Vec<f64> = (0..n)
            .map(|k| trust.radius.min(trust.frac * ranges[k] * scale[k]))
            .collect();
        let step = match solve_step(&j, &state.r, &cons, &scale, &radii, trust.mu) {
            Ok(s) => s,
            Err(e) => {
                out.status = FitStatus::StepFailed {
                    reason: e.to_string(),
                };
                break;
            }
        };
        let active_rows: Vec<Vec<(usize, f64)>> = step
            .active
            .iter()
            .map(|&(i, _)| cons[i].coeffs.clone())
            .collect();
        out.active = step
            .active
            .iter()
            .map(|&(i, l)| (cons[i].clone(), l))
            .collect();
        let negligible = negligible(&j, &active_rows, &step.d, &x);
        let cost = state.cost();
        if options.verbose {
            log_iteration(out.iterations, cost, &x, &step, trust.radius);
        }
        if (negligible && !step.box_active) || step.predicted <= 1e-12 * (1.0 + cost) {
            out.status = FitStatus::Converged;
            break;
        }
        if out.iterations >= options.max_iterations {
            out.status = FitStatus::MaxIterations;
            break;
        }
        out.iterations += 1;
        let mut xn: Vec<f64> = x.iter().zip(&step.d).map(|(a, d)| a + d).collect();
        // an active bound on one unknown is met exactly (the polished QP
        // puts it there up to rounding)
        for &(i, _) in &step.active {
            if let Some((k, at)) = cons[i].boundary(&x) {
                xn[k] = at;
            }
        }
        let dmax = (0..n).fold(0.0f64, |m, k| m.max((step.d[k] * scale[k]).abs()));
        match model.evaluate(&xn) {
            Err(f) => {
                trust.reject(dmax);
                if trust.radius < 1e-10 {
                    out.status = FitStatus::ForwardSolveFailed {
                        experiment: f.experiment + 1,
                        reason: f.reason,
                    };
                    break;
                }
            }
            Ok(trial) => {
                let actual = cost - trial.cost();
                let rho = actual / step.predicted;
                if rho > 1e-4 {
                    let jn = match model.jacobian(&trial) {
                        Ok(j) => j,
                        Err(f) => {
                            out.status = FitStatus::ForwardSolveFailed {
                                experiment: f.experiment + 1,
                                reason: f.reason,
                            };
                            break;
                        }
                    };
                    state = trial;
                    j = jn;
                    for (s, c) in scale.iter_mut().zip(column_norms(&j)) {
                        *s = s.max(c);
                    }
                    out.history.push(state.cost());
                    if rho > 0.75 {
                        trust.widen(step.box_active);
                    } else if rho < 0.25 {
                        trust.shrink(dmax);
                    }
                } else {
                    trust.reject(dmax);
                }
                if trust.radius < 1e-12 {
                    out.status = FitStatus::Converged;
                    break;
                }
            }
        }
    }
    finish(model, &mut out, state, j);
    out
}

/// One line per iteration (`FitOptions::verbose`).
fn log_iteration(iteration: usize, cost: f64, x: &[f64], step: &Step, radius: f64) {
    log::info!(
        "infer: iteration {}, chi2 {:.6e}, x {:?}, step {:?}, predicted {:.3e}, radius {:.3e}",
        iteration,
        2.0 * cost,
        x,
        step.d,
        step.predicted,
        radius
    );
}

/// Every component of the step `d` from `x` is below [`STEP_TOLERANCE`] of
/// its standard error (or, where there is none, at the rounding of `x`).
fn negligible(j: &DMatrix<f64>, active_rows: &[Vec<(usize, f64)>], d: &[f64], x: &[f64]) -> bool {
    let sigma = covariance(j, active_rows).map(|c| c.std_error);
    (0..x.len()).all(|k| {
        let s = sigma.as_ref().and_then(|s| s[k]);
        let d = d[k].abs();
        match s {
            Some(s) => d <= STEP_TOLERANCE * s,
            None => d <= 1e-12 * (1.0 + x[k].abs()),
        }
    })
}

/// The start: its state and Jacobian, and the check that the data
/// determine the free parameters there (`None`: `out` says why not).
fn begin(model: &mut Model, out: &mut Fit) -> Option<(State, DMatrix<f64>)> {
    let x0 = model.setup.start();
    let state = match model.evaluate(&x0) {
        Ok(s) => s,
        Err(f) => {
            out.status = FitStatus::ForwardSolveFailed {
                experiment: f.experiment + 1,
                reason: format!("at the start: {}", f.reason),
            };
            return None;
        }
    };
    let j = match model.jacobian(&state) {
        Ok(j) => j,
        Err(f) => {
            out.status = FitStatus::ForwardSolveFailed {
                experiment: f.experiment + 1,
                reason: f.reason,
            };
            out.state = Some(state);
            return None;
        }
    };
    out.history.push(state.cost());
    if let Err(u) = identifiable(model, &j, &state, &[]) {
        out.status = FitStatus::Unidentifiable(u);
        out.state = Some(state);
        out.jacobian = Some(j);
        return None;
    }
    Some((state, j))
}

/// The end: a converged fit is checked for identifiability with the
/// parameters held by active bounds fixed; `out` keeps the last state.
fn finish(model: &mut Model, out: &mut Fit, state: State, j: DMatrix<f64>) {
    if out.status == FitStatus::Converged {
        let fixed: Vec<usize> = out
            .active
            .iter()
            .filter_map(|(c, _)| c.boundary(&state.x).map(|(k, _)| k))
            .collect();
        if let Err(u) = identifiable(model, &j, &state, &fixed) {
            out.status = FitStatus::Unidentifiable(u);
        }
    }
    out.state = Some(state);
    out.jacobian = Some(j);
}

/// The trust region of the loop: its radius (in scaled parameters), the
/// Levenberg–Marquardt damping `mu`, and `frac`, the largest part of a
/// parameter's physical range one step may take (0.1 at first, up to 0.5
/// after very good steps).
struct Trust {
    radius: f64,
    mu: f64,
    frac: f64,
}

impl Trust {
    /// The start at a state of cost `cost` (1/2 chi^2).
    fn new(cost: f64) -> Trust {
        Trust {
            radius: (0.5 * (2.0 * cost).sqrt()).max(1.0),
            mu: 1e-6,
            frac: 0.1,
        }
    }
    /// A very good step: less damping; a step held by the box widens it.
    fn widen(&mut self, box_active: bool) {
        self.mu = (self.mu / 3.0).max(1e-12);
        if box_active {
            self.radius *= 2.0;
            self.frac = (2.0 * self.frac).min(0.5);
        }
    }
    /// A poor step (of largest scaled length `dmax`): a smaller region.
    fn shrink(&mut self, dmax: f64) {
        self.radius = 0.25 * dmax;
        self.frac = (0.5 * self.frac).max(1e-6);
        self.mu *= 2.0;
    }
    /// A step refused (no equilibrium there, or no decrease).
    fn reject(&mut self, dmax: f64) {
        self.radius = 0.25 * dmax;
        self.frac = (0.25 * self.frac).max(1e-6);
        self.mu *= 4.0;
    }
}
