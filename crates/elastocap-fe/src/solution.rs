//! What a solve returns: the [`Solution`] (the state and how it was
//! reached), its [`Status`] and, when a solve cannot start, a
//! [`SolveError`]. Nothing here depends on how the solution was found.

use std::sync::Arc;
use std::time::Duration;

use elastocap_model::{CheckFailure, Errors, NoEquilibrium, NotResolved, Scene, SceneError};

use crate::linear::{Inertia, LinearError};
use crate::mesh::Mesh;
use crate::problem::Problem;
use crate::settings::SettingsError;

pub use elastocap_model::Status;

/// Why a solve could not start (or ended in a state that cannot be
/// reported). Outcomes of a started solve — no equilibrium, a spent
/// budget — are a [`Status`], not an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error(transparent)]
    /// The solver settings are out of range.
    Settings(#[from] SettingsError),
    /// A scene derived during the solve (continuation, a sweep) is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("{field} = {value} is invalid; allowed: {allowed}")]
    /// An input of the request (or of a path, hysteresis or sensitivity
    /// call) is out of range.
    Request {
        /// the input's name
        field: &'static str,
        /// the rejected value (NaN when the input is not a number)
        value: f64,
        /// what is allowed, as text
        allowed: &'static str,
    },
    #[error("linear algebra: {0}")]
    /// A sparse LDL^T factorization failed.
    Linear(#[from] LinearError),
    #[error(
        "the solve ended ({status}) in a state with non-finite values; the scene is outside \
         what the discretization can represent"
    )]
    /// The solve ended in a state with non-finite values: the scene is
    /// outside what the discretization can represent.
    NonFinite {
        /// how the solve ended
        status: Status,
    },
}

/// One Newton iteration, for diagnostics.
#[derive(Debug, Clone, Copy)]
pub struct IterationRecord {
    /// the scaled KKT residual after the step
    pub kkt_residual: f64,
    /// the energy E_T (eq. 5.1: H_T without the constraint term) after the step, by gamma r0^2
    pub energy: f64,
    /// the Hessian shift delta of the inertia correction (0: none)
    pub delta: f64,
    /// the line-search step length taken (1: a full Newton step; 0: a
    /// re-guiding without a step)
    pub step: f64,
    /// the drop mesh was re-guided at this iteration
    pub reguided: bool,
    /// (max - min)/mean of the drop's element lengths after the step
    pub spacing_spread: f64,
}

/// How a solve got there when the direct solve failed: a path from an
/// easier scene (smaller volume, higher pre-tension) to the requested one.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// the volume V / r0^3 of the easier scene the path started from
    pub from_volume: f64,
    /// the pre-tension T0 / gamma the path started from (NaN on a rigid substrate)
    pub from_pretension: f64,
    /// the scene the path reached (the requested one unless it stopped)
    pub reached_volume: f64,
    /// the pre-tension T0 / gamma the path reached (NaN on a rigid substrate)
    pub reached_pretension: f64,
    /// the requested volume V / r0^3
    pub target_volume: f64,
    /// the requested pre-tension T0 / gamma (NaN on a rigid substrate)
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
    /// the level's total element count
    pub elements: usize,
    /// the level's report
    pub report: elastocap_model::Report,
    /// the algebraic floor of each reported quantity, by quantity name
    pub floors: std::collections::BTreeMap<String, f64>,
}

/// One more Newton correction at a converged state: (du, dp) =
/// -K^-1 (grad L, V - V0). Its first-order effect on a reported quantity is
/// what the remaining residual still moves it by (`algebraic.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    /// the correction of the primal unknowns
    pub du: Vec<f64>,
    /// the correction of the volume multiplier
    pub dp: f64,
}

/// The state a solve ends in: what a warm start needs (the problem, the
/// mesh, the unknowns and the held contact coordinate).
#[derive(Debug, Clone)]
pub struct State {
    pub(crate) problem: Arc<Problem>,
    pub(crate) mesh: Mesh,
    pub(crate) u: Vec<f64>,
    pub(crate) p: f64,
    pub(crate) frozen_contact_reference: Option<f64>,
}

impl State {
    /// The problem this state belongs to.
    pub fn problem(&self) -> &Arc<Problem> {
        &self.problem
    }
    /// The scene solved.
    pub fn scene(&self) -> &Scene {
        self.problem.scene()
    }
    /// The mesh the unknowns live on.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    /// The primal unknowns (see [`crate::mesh::Layout`]).
    pub fn u(&self) -> &[f64] {
        &self.u
    }
    /// The volume multiplier (the pressure at the clamp level).
    pub fn p(&self) -> f64 {
        self.p
    }
    /// The pinned coordinate held: A on a membrane (`family`'s frozen A
    /// or a pinned line), a on a rigid plane (a pinned line).
    pub fn frozen_contact_reference(&self) -> Option<f64> {
        self.frozen_contact_reference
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
}

/// What a [`Status`] carries.
#[derive(Debug, Clone, PartialEq)]
enum End {
    /// a status that carries nothing more ([`Outcome::of`])
    Plain(Status),
    NoEquilibrium(NoEquilibrium),
    Rejected(Vec<CheckFailure>),
    NotResolved(NotResolved),
}

/// How a solve ended: its [`Status`], with the physical reason of
/// `no equilibrium`, the checks a `rejected` state failed or what a `not
/// resolved` one lacks — consistent by construction (no reason without
/// `NoEquilibrium`, no failed check on a converged state) — and, for a
/// pinned line past a hysteresis bound, the state it slides in.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    end: End,
    sliding: Option<elastocap_model::ContactState>,
}

impl Outcome {
    /// A resolved equilibrium that passed every check.
    pub fn converged() -> Outcome {
        Outcome::plain(Status::Converged)
    }
    /// An outcome whose status carries nothing more (a budget spent, a
    /// failed line search or inertia correction, a stalled continuation,
    /// or converged); `None` for the statuses that need their payload
    /// ([`Outcome::no_equilibrium`], [`Outcome::rejected`],
    /// [`Outcome::not_resolved`]).
    pub fn of(status: Status) -> Option<Outcome> {
        match status {
            Status::NoEquilibrium | Status::Rejected | Status::NotResolved => None,
            _ => Some(Outcome {
                end: End::Plain(status),
                sliding: None,
            }),
        }
    }
    /// No equilibrium exists, for `reason`.
    pub fn no_equilibrium(reason: NoEquilibrium) -> Outcome {
        Outcome {
            end: End::NoEquilibrium(reason),
            sliding: None,
        }
    }
    /// A stationary state that failed the acceptance checks `failed`;
    /// `None` when none failed.
    pub fn rejected(failed: Vec<CheckFailure>) -> Option<Outcome> {
        (!failed.is_empty()).then_some(Outcome {
            end: End::Rejected(failed),
            sliding: None,
        })
    }
    /// An equilibrium the mesh does not resolve, and what to change.
    pub fn unresolved(what: NotResolved) -> Outcome {
        Outcome {
            end: End::NotResolved(what),
            sliding: None,
        }
    }
    /// This outcome, its line sliding in `state`.
    pub fn with_sliding(mut self, state: elastocap_model::ContactState) -> Outcome {
        self.sliding = Some(state);
        self
    }
    /// An outcome of a status without payload (Newton's, a walk's, a
    /// spent budget).
    pub(crate) fn plain(status: Status) -> Outcome {
        debug_assert!(Outcome::of(status).is_some());
        Outcome {
            end: End::Plain(status),
            sliding: None,
        }
    }
    /// The status.
    pub fn status(&self) -> Status {
        match &self.end {
            End::Plain(s) => *s,
            End::NoEquilibrium(_) => Status::NoEquilibrium,
            End::Rejected(_) => Status::Rejected,
            End::NotResolved(_) => Status::NotResolved,
        }
    }
    /// When the status is [`Status::NoEquilibrium`]: the physical reason.
    pub fn reason(&self) -> Option<&NoEquilibrium> {
        match &self.end {
            End::NoEquilibrium(r) => Some(r),
            _ => None,
        }
    }
    /// The acceptance checks the state failed (some exactly when the
    /// status is [`Status::Rejected`]).
    pub fn checks_failed(&self) -> &[CheckFailure] {
        match &self.end {
            End::Rejected(c) => c,
            _ => &[],
        }
    }
    /// When the status is [`Status::NotResolved`]: what is not resolved
    /// and what to change.
    pub fn not_resolved(&self) -> Option<&NotResolved> {
        match &self.end {
            End::NotResolved(n) => Some(n),
            _ => None,
        }
    }
    /// A pinned line whose force passed a hysteresis bound: the state
    /// sliding there (held where its force is the bound's, `sliding.rs`).
    pub fn sliding(&self) -> Option<elastocap_model::ContactState> {
        self.sliding
    }
    /// The reason, to refine (a fold's limit extrapolated).
    pub(crate) fn reason_mut(&mut self) -> Option<&mut NoEquilibrium> {
        match &mut self.end {
            End::NoEquilibrium(r) => Some(r),
            _ => None,
        }
    }
    /// What is not resolved, to amend (refinement's budget spent).
    pub(crate) fn not_resolved_mut(&mut self) -> Option<&mut NotResolved> {
        match &mut self.end {
            End::NotResolved(n) => Some(n),
            _ => None,
        }
    }
}

/// How a solve got there: Newton's iterations, residual and inertia, the
/// energy, the iteration history, the time taken, the continuation it
/// needed and the last Newton correction.
#[derive(Debug, Clone)]
pub struct Info {
    pub(crate) iterations: usize,
    pub(crate) kkt_residual: f64,
    pub(crate) kkt_inertia: Inertia,
    pub(crate) stable: bool,
    pub(crate) energy: f64,
    pub(crate) reguides: usize,
    pub(crate) history: Vec<IterationRecord>,
    pub(crate) elapsed: Duration,
    pub(crate) continuation: Option<Continuation>,
    pub(crate) correction: Option<Correction>,
}

impl Info {
    /// Newton iterations spent (every level and continuation step).
    pub fn iterations(&self) -> usize {
        self.iterations
    }
    /// The scaled KKT residual at the returned state.
    pub fn kkt_residual(&self) -> f64 {
        self.kkt_residual
    }
    /// The inertia of the KKT matrix at the returned state (no shift).
    pub fn kkt_inertia(&self) -> Inertia {
        self.kkt_inertia
    }
    /// The KKT inertia is a minimum's: a strict constrained minimum.
    pub fn stable(&self) -> bool {
        self.stable
    }
    /// The free energy H_T at the returned state.
    pub fn energy(&self) -> f64 {
        self.energy
    }
    /// Newton steps after which the mesh was re-guided (its nodes
    /// redistributed along the shape).
    pub fn reguides(&self) -> usize {
        self.reguides
    }
    /// The last Newton run's iterations, for diagnostics.
    pub fn history(&self) -> &[IterationRecord] {
        &self.history
    }
    /// The wall-clock time of the solve.
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }
    /// Set when the solve needed continuation from an easier scene.
    pub fn continuation(&self) -> Option<&Continuation> {
        self.continuation.as_ref()
    }
    /// One more Newton correction at the returned state, when Newton
    /// converged there (the algebraic error of every reported number).
    pub fn correction(&self) -> Option<&Correction> {
        self.correction.as_ref()
    }
}

/// The discretization error estimate of a solution: Richardson against
/// its coarser levels.
#[derive(Debug, Clone, Default)]
pub struct Estimate {
    pub(crate) errors: Option<Errors>,
    pub(crate) coarser: Vec<Level>,
    pub(crate) extrapolated: bool,
}

impl Estimate {
    /// The estimates of every reported quantity (`None`: not estimated).
    pub fn errors(&self) -> Option<&Errors> {
        self.errors.as_ref()
    }
    /// The converged coarser levels the estimate compares with, finest first.
    pub fn coarser(&self) -> &[Level] {
        &self.coarser
    }
    /// The report gives the Richardson-extrapolated values (a solve to a
    /// tolerance that extrapolation met at fewer elements, or a rigid plane).
    pub fn extrapolated(&self) -> bool {
        self.extrapolated
    }
}

/// What a solve returns: the [`State`], its [`Outcome`], the [`Info`] of
/// how it was reached and the error [`Estimate`].
#[derive(Debug, Clone)]
pub struct Solution {
    pub(crate) state: State,
    pub(crate) outcome: Outcome,
    pub(crate) info: Info,
    pub(crate) estimate: Estimate,
}

impl Solution {
    /// A Newton run's end on `state`: its status (`rejected` by the check
    /// [`elastocap_model::Check::Finite`] when a value is not finite), its
    /// `info`, no estimate yet.
    pub(crate) fn from_run(state: State, status: Status, info: Info) -> Solution {
        let finite = state
            .u
            .iter()
            .chain([&state.p, &info.energy, &info.kkt_residual])
            .all(|x| x.is_finite());
        let outcome = if finite {
            Outcome::of(status)
        } else {
            Outcome::rejected(vec![CheckFailure {
                check: elastocap_model::Check::Finite,
                value: f64::NAN,
                allowed: 0.0,
            }])
        };
        Solution {
            state,
            // (a Newton run ends in a status without payload)
            outcome: outcome.unwrap_or_else(|| Outcome::plain(Status::ContinuationStalled)),
            info,
            estimate: Estimate::default(),
        }
    }
    /// The state (what a warm start needs).
    pub fn state(&self) -> &State {
        &self.state
    }
    /// The state, the rest dropped.
    pub fn into_state(self) -> State {
        self.state
    }
    /// How the solve ended.
    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }
    /// How the solve got there.
    pub fn info(&self) -> &Info {
        &self.info
    }
    /// The discretization error estimate.
    pub fn estimate(&self) -> &Estimate {
        &self.estimate
    }
    /// The status (of [`Solution::outcome`]).
    pub fn status(&self) -> Status {
        self.outcome.status()
    }
    /// A resolved equilibrium that passed every check.
    pub fn converged(&self) -> bool {
        self.status() == Status::Converged
    }
    /// An equilibrium of the discrete problem, resolved or not (a start
    /// for warm solves and continuation).
    pub fn equilibrium(&self) -> bool {
        self.status().equilibrium()
    }
    /// The problem solved (of [`Solution::state`]).
    pub fn problem(&self) -> &Arc<Problem> {
        &self.state.problem
    }
    /// The scene solved.
    pub fn scene(&self) -> &Scene {
        self.state.scene()
    }
    /// The mesh (of [`Solution::state`]).
    pub fn mesh(&self) -> &Mesh {
        &self.state.mesh
    }
    /// The primal unknowns (of [`Solution::state`]).
    pub fn u(&self) -> &[f64] {
        &self.state.u
    }
    /// The volume multiplier (of [`Solution::state`]).
    pub fn p(&self) -> f64 {
        self.state.p
    }
    /// A, the contact line's reference radius (NaN on a rigid substrate).
    pub fn contact_reference(&self) -> f64 {
        self.state.contact_reference()
    }
    /// Total element count.
    pub fn elements(&self) -> usize {
        self.state.elements()
    }
    /// Names of the energy terms assembled.
    pub fn effects(&self) -> Vec<String> {
        self.state.problem.effects()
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
