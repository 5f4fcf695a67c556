//! elastocap-fe: the equilibrium of a drop on a pre-stretched membrane as the
//! constrained minimum of the free energy H_T (5.1)–(5.3), by finite
//! elements and Newton's method on a sparse KKT system.
//!
//! One direction of flow: an [`elastocap_model::Scene`] becomes a
//! [`Problem`] once (its energy terms, its membrane law); the [`Solver`]
//! turns a problem into a [`Solution`] (with its [`Status`], acceptance
//! checks and error estimate); [`report`] and [`profile`] read solutions.
//! docs/architecture.md shows which module depends on which.
//!
//! High level: [`solve`].
//!
//! ```
//! let scene = elastocap_model::Scene::default_scene();
//! let (solution, report) = elastocap_fe::solve(&scene).unwrap();
//! assert!(solution.converged());
//! // theta_d with its estimated discretization error
//! let e = report.error_of(elastocap_model::Quantity::ThetaD);
//! assert!(report.theta_d_deg > 40.0 && e < 1e-3);
//! ```
//!
//! Low level: a [`Solver`] keeps the sparsity pattern and the symbolic
//! factorization of its mesh layout, and warm-starts each re-solve from
//! the last solution — a sweep costs one symbolic analysis:
//!
//! ```
//! use elastocap_fe::{Settings, Solver};
//! let scene = elastocap_model::Scene::default_scene();
//! let mut solver = Solver::new(Settings::default()).unwrap();
//! let first = solver.solve(&scene).unwrap();
//! for k in 1..=5 {
//!     let next = scene.with_volume(0.05 + 0.002 * k as f64).unwrap();
//!     let sol = solver.update_scene(&next).unwrap();
//!     assert!(sol.converged() && sol.mesh().layout == first.mesh().layout);
//! }
//! assert_eq!(solver.symbolic_analyses(), 1);
//! ```

// Element and sparse loops index several arrays with one counter.
#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)]
// `!(x <= allowed)` on purpose: a NaN fails the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod acceptance;
mod algebraic;
pub mod branches;
mod budget;
mod continuation;
mod coords;
pub mod curve_sensitivity;
mod estimate;
pub mod hysteresis_path;
mod mesh_quality;
pub mod needle;
mod newton;
pub mod path;
pub mod pinned_fold;
pub mod pinning;
mod plane_corrector;
mod problem;
pub mod profile;
pub mod report;
mod request;
pub mod sensitivity;
mod settings;
mod sliding;
mod solution;
mod solver;
pub mod triple_point;
mod wrinkling;

pub mod internals;
pub(crate) use internals::{assembly, energy, initial_guess, linear, mesh};

pub use elastocap_model::MembraneLaw;
pub use energy::EnergyTerm;
pub use problem::Problem;
pub use request::Request;
pub use settings::{Settings, SettingsError};
pub use solution::{
    Continuation, Correction, Estimate, Info, IterationRecord, Level, Outcome, Solution,
    SolveError, State, Status,
};
pub use solver::Solver;

use elastocap_model::{Report, Scene};

/// Solve `scene` cold with default settings, and report it (a needle's
/// drop by [`needle::solve`]: the report in the needle's units).
pub fn solve(scene: &Scene) -> Result<(Solution, Report), SolveError> {
    let mut solver = Solver::new(Settings::default())?;
    if let Some(elastocap_model::Pin::Rim) = scene.pin() {
        return needle::solve(&mut solver, scene);
    }
    let sol = solver.solve(scene)?;
    let rep = report::report(&sol);
    Ok((sol, rep))
}

/// The profile of [`solve`]'s solution of `scene` (a needle's drop in the
/// needle's units: [`needle::profile`]).
pub fn profile_of(scene: &Scene, sol: &Solution) -> elastocap_model::Profile {
    if scene.is_needle() {
        needle::profile(sol)
    } else {
        profile::profile(sol)
    }
}
