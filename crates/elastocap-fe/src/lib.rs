//! elastocap-fe: the equilibrium of a drop on a pre-stretched membrane as the
//! constrained minimum of the free energy H_T (5.1)–(5.3), by finite
//! elements and Newton's method on a sparse KKT system.
//!
//! - [`mesh`]: unknowns and node maps (the contact line's reference radius A is one of them);
//! - [`energy`]: one type per physical term of H_T, each adding value, gradient and Hessian;
//! - [`problem`]: the terms a scene switches on, and the volume constraint;
//! - [`assembly`], [`linear`]: sparse pattern, faer LDL^T with inertia;
//! - [`newton`]: inertia-controlled Newton with a feasible line search;
//! - [`mesh_quality`]: the states a step may reach (no folds, nothing past the clamp);
//! - [`continuation`]: continuation in volume / pre-tension and fold detection;
//! - [`branches`]: stationary points from a spread of starts (`--all-branches`);
//! - [`initial_guess`], [`triple_point`], [`report`], [`profile`].
//!
//! High level: [`solve`]. Low level: [`Solver`] (reuses the symbolic
//! factorization across solves and accepts a warm start).

// Element and sparse loops index several arrays with one counter.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod branches;
pub mod continuation;
pub mod energy;
pub mod initial_guess;
pub mod linear;
pub mod mesh;
pub mod mesh_quality;
pub mod newton;
pub mod problem;
pub mod profile;
pub mod report;
pub mod triple_point;

pub use continuation::Continuation;
pub use newton::{Settings, Solution, SolveError, Solver, Status};

use elastocap_model::{Report, Scene};

/// Solve `scene` from the default initial guess with default settings.
pub fn solve(scene: &Scene) -> Result<(Solution, Report), SolveError> {
    let mut solver = Solver::new(Settings::from_scene(scene));
    let sol = solver.solve(scene, None)?;
    let rep = report::report(&sol);
    Ok((sol, rep))
}
