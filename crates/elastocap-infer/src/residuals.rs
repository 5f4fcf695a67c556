//! The forward model of a fit: one warm-started FE [`Solver`] per
//! experiment, kept across the iterations, and the normalized residuals
//! (model - measured) / sd of every measurement and profile point.

use elastocap_fe::{Settings, Solution, Solver};
use elastocap_model::Report;

use crate::free::Setup;
use crate::measured::{Measured, Observable, ProfilePoint};
use crate::profile_fit::{closest, Closest, Polylines};

/// What one residual measures.
#[derive(Debug, Clone, PartialEq)]
pub enum RowKind {
    /// a measured quantity
    Quantity(Observable),
    /// a profile point (its index in the experiment's profile)
    ProfilePoint(usize, ProfilePoint),
}

/// One residual's data.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// 0-based
    pub experiment: usize,
    /// what the row measures
    pub kind: RowKind,
    /// the measured value (0 for a profile point: its distance to the curve)
    pub measured: f64,
    /// its standard deviation
    pub sd: f64,
}

impl Row {
    /// "theta_d_deg" or `"profile[12]"`.
    pub fn label(&self) -> String {
        match &self.kind {
            RowKind::Quantity(o) => o.key().to_string(),
            RowKind::ProfilePoint(i, _) => format!("profile[{i}]"),
        }
    }
}

/// The residual rows of a measured file, experiment by experiment.
pub fn rows(measured: &Measured) -> Vec<Row> {
    let mut out = Vec::new();
    for (e, x) in measured.experiments.iter().enumerate() {
        for m in &x.measurements {
            out.push(Row {
                experiment: e,
                kind: RowKind::Quantity(m.observable),
                measured: m.value,
                sd: m.sd,
            });
        }
        if let Some(p) = &x.profile {
            for (i, q) in p.points.iter().enumerate() {
                out.push(Row {
                    experiment: e,
                    kind: RowKind::ProfilePoint(i, *q),
                    measured: 0.0,
                    sd: p.sd,
                });
            }
        }
    }
    out
}

/// A forward solve that gave no equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct ForwardFailure {
    /// 0-based
    pub experiment: usize,
    /// the solve's status and reason, in words
    pub reason: String,
}

/// The model at one parameter vector.
#[derive(Debug, Clone)]
pub struct State {
    /// the parameter vector (nondimensional, the unknowns' order)
    pub x: Vec<f64>,
    /// each experiment's FE solution at `x`
    pub solutions: Vec<Solution>,
    /// each experiment's report at `x`
    pub reports: Vec<Report>,
    /// the model's value of each row (signed distance for profile points)
    pub fitted: Vec<f64>,
    /// (fitted - measured) / sd
    pub r: Vec<f64>,
    /// the closest points of the profile rows (`None` for quantities)
    pub closest: Vec<Option<Closest>>,
}

impl State {
    /// 1/2 |r|^2.
    pub fn cost(&self) -> f64 {
        0.5 * self.r.iter().map(|r| r * r).sum::<f64>()
    }
}

/// The experiments' solvers and the residual rows.
pub struct Model {
    /// the unknowns and the experiments' scenes
    pub setup: Setup,
    /// the residual rows, experiment by experiment
    pub rows: Vec<Row>,
    pub(crate) solvers: Vec<Solver>,
    /// forward solves done (each cold or warm FE solve)
    pub solves: usize,
}

/// The solver settings of a fit: no error estimate of the forward solves
/// (the estimates' own discretization error is made from coarser meshes at
/// the solution, discretization.rs).
pub fn settings() -> Settings {
    Settings::default().with_error_estimate(false)
}

/// The centre of the membrane, z (the wet curve's first node).
pub fn centre_deflection(sol: &Solution) -> f64 {
    sol.mesh().curves(sol.u()).wet[0][1]
}

/// The solution's curves as polylines.
pub fn polylines(sol: &Solution) -> Polylines {
    let c = sol.mesh().curves(sol.u());
    Polylines::new(&c.drop, &c.wet, &c.dry)
}

impl Model {
    /// The model of `setup` with the rows of `measured` (fresh solvers).
    pub fn new(setup: Setup, measured: &Measured) -> Model {
        Model::with_rows(setup, rows(measured))
    }

    /// The model of `setup` with the residual rows `rows` (fresh solvers).
    pub fn with_rows(setup: Setup, rows: Vec<Row>) -> Model {
        let solvers = (0..setup.scenes.len())
            .map(|_| Solver::new(settings()).expect("valid settings"))
            .collect();
        Model {
            setup,
            rows,
            solvers,
            solves: 0,
        }
    }

    /// Solve every experiment at `x` (warm-started from each solver's last
    /// solution; a cold solve when the warm one fails) and evaluate the
    /// residuals.
    pub fn evaluate(&mut self, x: &[f64]) -> Result<State, ForwardFailure> {
        let mut solutions = Vec::with_capacity(self.solvers.len());
        for e in 0..self.solvers.len() {
            let scene = self.setup.scene_at(x, e).map_err(|err| ForwardFailure {
                experiment: e,
                reason: format!("the parameters leave the scene's valid range: {err}"),
            })?;
            self.solves += 1;
            let sol = self.solvers[e]
                .update_scene(&scene)
                .map_err(|err| ForwardFailure {
                    experiment: e,
                    reason: err.to_string(),
                })?;
            if !sol.converged() {
                return Err(ForwardFailure {
                    experiment: e,
                    reason: match &sol.outcome().reason() {
                        Some(r) => format!("no equilibrium: {r}"),
                        None => format!("the forward solve ended {}", sol.status()),
                    },
                });
            }
            solutions.push(sol);
        }
        let reports: Vec<Report> = solutions.iter().map(elastocap_fe::report::report).collect();
        let lines: Vec<Option<Polylines>> = (0..solutions.len())
            .map(|e| {
                self.rows
                    .iter()
                    .any(|r| r.experiment == e && matches!(r.kind, RowKind::ProfilePoint(..)))
                    .then(|| polylines(&solutions[e]))
            })
            .collect();
        let mut fitted = Vec::with_capacity(self.rows.len());
        let mut closest_points = Vec::with_capacity(self.rows.len());
        for row in &self.rows {
            let e = row.experiment;
            let (v, c) = match &row.kind {
                RowKind::Quantity(Observable::CentreDeflection) => {
                    (centre_deflection(&solutions[e]), None)
                }
                RowKind::Quantity(o) => (
                    reports[e]
                        .quantity(o.quantity().expect("a report quantity"))
                        .expect("known quantity"),
                    None,
                ),
                RowKind::ProfilePoint(_, q) => {
                    let c = closest(q, lines[e].as_ref().expect("made for profile rows"));
                    (c.signed_distance, Some(c))
                }
            };
            fitted.push(v);
            closest_points.push(c);
        }
        let r = fitted
            .iter()
            .zip(&self.rows)
            .map(|(f, row)| (f - row.measured) / row.sd)
            .collect();
        Ok(State {
            x: x.to_vec(),
            solutions,
            reports,
            fitted,
            r,
            closest: closest_points,
        })
    }
}
