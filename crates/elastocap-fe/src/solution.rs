//! What a solve returns: the [`Solution`] (the state and how it was
//! reached), its [`Status`] and, when a solve cannot start, a
//! [`SolveError`]. Nothing here depends on how the solution was found.

use std::sync::Arc;
use std::time::Duration;

use elastocap_model::{CheckFailure, Errors, NoEquilibrium, NotResolved, Scene, SceneError};

use crate::linear::{Inertia, LinearError};
use crate::mesh::Mesh;
pub use crate::newton::Correction;
use crate::problem::Problem;
use crate::settings::SettingsError;

pub use elastocap_model::Status;

/// Why a solve could not start (or ended in a state that cannot be
/// reported). Outcomes of a started solve — no equilibrium, a spent
/// budget — are a [`Status`], not an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// A scene derived during the solve (continuation, a sweep) is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("{field} = {value} is invalid; allowed: {allowed}")]
    Request {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("linear algebra: {0}")]
    Linear(#[from] LinearError),
    #[error(
        "the solve ended ({status}) in a state with non-finite values; the scene is outside \
         what the discretization can represent"
    )]
    NonFinite { status: Status },
}

/// One Newton iteration, for diagnostics.
#[derive(Debug, Clone, Copy)]
pub struct IterationRecord {
    pub kkt_residual: f64,
    pub energy: f64,
    pub delta: f64,
    pub step: f64,
    pub reguided: bool,
    /// (max - min)/mean of the drop's element lengths after the step
    pub spacing_spread: f64,
}

/// How a solve got there when the direct solve failed: a path from an
/// easier scene (smaller volume, higher pre-tension) to the requested one.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    pub from_volume: f64,
    pub from_pretension: f64,
    /// the scene the path reached (the requested one unless it stopped)
    pub reached_volume: f64,
    pub reached_pretension: f64,
    pub target_volume: f64,
    pub target_pretension: f64,
    /// accepted continuation steps
    pub steps: usize,
}

impl Continuation {
    /// One line for the output. A rigid substrate has no pre-tension (NaN
    /// here): the line then names the volumes only.
    pub fn describe(&self) -> String {
        use elastocap_model::error::Num;
        let at = |v: f64, t: f64| {
            if t.is_nan() {
                format!("V = {}", Num(v))
            } else {
                format!("V = {}, T0 = {}", Num(v), Num(t))
            }
        };
        format!(
            "continued from {} to {} in {} steps (target {})",
            at(self.from_volume, self.from_pretension),
            at(self.reached_volume, self.reached_pretension),
            self.steps,
            at(self.target_volume, self.target_pretension)
        )
    }
    /// True when the path reached the requested scene (the pre-tension is
    /// NaN on both sides for a rigid substrate).
    pub fn reached(&self) -> bool {
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        self.reached_volume == self.target_volume
            && same(self.reached_pretension, self.target_pretension)
    }
}

/// A coarser level of a solution: its element count, its report and the
/// algebraic floor of each quantity (`algebraic.rs`).
#[derive(Debug, Clone)]
pub struct Level {
    pub elements: usize,
    pub report: elastocap_model::Report,
    pub floors: std::collections::BTreeMap<String, f64>,
}

/// The state a solve ends in.
#[derive(Debug, Clone)]
pub struct Solution {
    /// the problem this state belongs to (its scene: [`Solution::scene`])
    pub problem: Arc<Problem>,
    pub mesh: Mesh,
    /// primal unknowns (see [`crate::mesh::Layout`])
    pub u: Vec<f64>,
    /// the volume multiplier (pressure at the clamp level)
    pub p: f64,
    pub status: Status,
    /// when `status` is [`Status::NoEquilibrium`]: the physical reason
    pub reason: Option<NoEquilibrium>,
    /// acceptance checks the state failed (then `status` is `Rejected`)
    pub checks_failed: Vec<CheckFailure>,
    /// when `status` is [`Status::NotResolved`]: what is not resolved and
    /// what to change
    pub not_resolved: Option<NotResolved>,
    pub iterations: usize,
    pub kkt_residual: f64,
    /// inertia of the KKT matrix at the returned state (no shift)
    pub kkt_inertia: Inertia,
    /// the KKT inertia is right: a strict constrained minimum
    pub stable: bool,
    pub energy: f64,
    pub reguides: usize,
    pub history: Vec<IterationRecord>,
    /// the pinned coordinate held: A on a membrane (`family`'s frozen A or
    /// a pinned line), a on a rigid plane (a pinned line)
    pub frozen_contact_reference: Option<f64>,
    /// a pinned line whose force passed a hysteresis bound: the state
    /// sliding there (held where its force is the bound's, `sliding.rs`)
    pub sliding: Option<elastocap_model::ContactState>,
    pub elapsed: Duration,
    /// set when the solve needed continuation from an easier scene
    pub continuation: Option<Continuation>,
    /// discretization error estimates (Richardson against the half mesh)
    pub errors: Option<Errors>,
    /// the converged coarser levels of the nested iteration, finest first
    /// (the error estimate compares with them)
    pub coarser: Vec<Level>,
    /// report the Richardson-extrapolated values (a solve to a tolerance
    /// that extrapolation met at fewer elements)
    pub extrapolated: bool,
    /// one more Newton correction at the returned state, when Newton
    /// converged there (the algebraic error of every reported number)
    pub correction: Option<Correction>,
}

impl Solution {
    /// A resolved equilibrium that passed every check.
    pub fn converged(&self) -> bool {
        self.status == Status::Converged
    }
    /// An equilibrium of the discrete problem, resolved or not (a start
    /// for warm solves and continuation).
    pub fn equilibrium(&self) -> bool {
        self.status.equilibrium()
    }
    /// The scene solved.
    pub fn scene(&self) -> &Scene {
        self.problem.scene()
    }
    /// A, the contact line's reference radius (NaN on a rigid substrate).
    pub fn contact_reference(&self) -> f64 {
        if self.problem.membrane.is_none() {
            return f64::NAN;
        }
        self.u[self.mesh.layout.contact_reference()]
    }
    /// Total element count.
    pub fn elements(&self) -> usize {
        self.mesh.layout.elements()
    }
    /// Names of the energy terms assembled.
    pub fn effects(&self) -> Vec<String> {
        self.problem.effects()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rigid_substrate_continuation_names_no_pretension() {
        let mut c = Continuation {
            from_volume: 0.0625,
            from_pretension: f64::NAN,
            reached_volume: 0.0755,
            reached_pretension: f64::NAN,
            target_volume: 2.0,
            target_pretension: f64::NAN,
            steps: 2,
        };
        let line = c.describe();
        assert_eq!(
            line,
            "continued from V = 0.0625 to V = 0.0755 in 2 steps (target V = 2)"
        );
        c.from_pretension = 3.0;
        c.reached_pretension = 2.0;
        c.target_pretension = 1.5;
        assert!(c
            .describe()
            .contains("V = 0.0625, T0 = 3 to V = 0.0755, T0 = 2"));
        assert!(!c.describe().contains("nan"));
    }
}
