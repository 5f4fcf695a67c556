//! How a shooting solve fails, typed: the physical reason when no
//! equilibrium exists ([`NoEquilibrium`], the model's, shared with the FE),
//! the spent budget, or a continuation that stalled without a physical
//! reason. Every message is one line: what happened and what to change.

use std::fmt;

use elastocap_model::error::Num;
use elastocap_model::{CheckFailure, FoldMechanism, NoEquilibrium, Parameter, Status};
use thiserror::Error;

use crate::newton::Cause;

/// Why a continuation stopped short of its target without a physical reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stall {
    /// the last corrector failed this way and the step shrank to nothing
    Corrector(Cause),
    /// the stage took `ShootSettings::max_continuation_steps` steps
    Steps {
        /// the steps taken
        steps: usize,
    },
    /// two successive points coincide: the path has no direction
    Secant,
}

impl fmt::Display for Stall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stall::Corrector(c) => write!(f, "the corrector failed ({c})"),
            Stall::Steps { steps } => write!(f, "{steps} continuation steps taken"),
            Stall::Secant => f.write_str("the path lost its direction (zero secant)"),
        }
    }
}

/// Why no shooting solution was returned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShootError {
    /// The scene's membrane law is not I2 (Appendix C assumes uniform
    /// equibiaxial tension); the general-membrane shooting or the FE solves it.
    #[error(
        "membrane.material = {material}: the shooting solver handles I2 membranes only \
         (uniform equibiaxial tension, (2.11)); use material = \"i2\" or the FE solver"
    )]
    UnsupportedMaterial {
        /// the scene's `membrane.material`
        material: String,
    },
    /// A [`crate::ShootSettings`] field out of its range.
    #[error("setting {field} = {value} is invalid; allowed: {allowed}")]
    InvalidSettings {
        /// the settings field
        field: &'static str,
        /// the value given
        value: f64,
        /// its range
        allowed: &'static str,
    },
    /// A function argument that is no valid scene value (the rigid plane's
    /// volume or angle, the general membranes' arguments, V_max's scene).
    #[error("{field} = {value} is invalid; allowed: {allowed}")]
    InvalidScene {
        /// the scene field the argument stands for
        field: &'static str,
        /// the value given
        value: f64,
        /// its range
        allowed: &'static str,
    },
    /// Newton did not converge in the iterations it was allowed: the whole
    /// solve's `[solver] max_iterations`, or (a path that stalled) its
    /// correctors' per-solve limit.
    #[error(
        "shooting did not converge: residual {residual:.3e} after {iterations} Newton \
         iterations; raise [solver] max_iterations (or [solver] time_limit_s), or reach the \
         scene in smaller steps (solve a smaller drop.volume or gravity.omega2 first)"
    )]
    NoConvergence {
        /// the max-norm of the last shooting residual
        residual: f64,
        /// Newton iterations used
        iterations: usize,
    },
    /// No equilibrium on the branch from small drops: the physical reason
    /// (typed, the same variant as the FE's) and the state for humans.
    #[error("{}", no_equilibrium_message(reason, detail))]
    NoEquilibrium {
        /// the physical reason (fold, clamp, Neumann's triangle, wrinkles, ...)
        reason: NoEquilibrium,
        /// the state where the branch ended, in words
        detail: String,
    },
    /// The solve ran past `[solver] time_limit_s`.
    #[error(
        "the shooting solve exceeded [solver] time_limit_s = {seconds} s; raise \
         [solver] time_limit_s"
    )]
    TimeLimit {
        /// the limit (s)
        seconds: f64,
    },
    /// A continuation stopped without a physical reason. `parameter` is the
    /// scene parameter it varied (`None`: the family's drop angle theta_d).
    #[error(
        "continuation in {} stalled at {} ({} requested) with no physical reason found: \
         {stall}; raise [solver] max_iterations, or reach the scene in smaller steps of \
         drop.volume or gravity.omega2",
        parameter.map_or("theta_d", |p| p.field()), Num(*reached), Num(*requested)
    )]
    Stalled {
        /// the varied parameter (`None`: theta_d of the family)
        parameter: Option<Parameter>,
        /// the value reached
        reached: f64,
        /// the value requested
        requested: f64,
        /// how the path follower stopped
        stall: Stall,
    },
    /// A converged state that failed an acceptance check.
    #[error(
        "the converged shooting state failed its acceptance checks: {}",
        checks.iter().map(|c| c.to_string()).collect::<Vec<_>>().join("; ")
    )]
    Rejected {
        /// the checks that failed, with value and allowed
        checks: Vec<CheckFailure>,
    },
}

impl ShootError {
    /// The JSON status of this outcome (`None`: bad input, nothing solved).
    pub fn status(&self) -> Option<Status> {
        match self {
            ShootError::UnsupportedMaterial { .. }
            | ShootError::InvalidSettings { .. }
            | ShootError::InvalidScene { .. } => None,
            ShootError::NoConvergence { .. } => Some(Status::MaxIterations),
            ShootError::NoEquilibrium { .. } => Some(Status::NoEquilibrium),
            ShootError::TimeLimit { .. } => Some(Status::TimeLimit),
            ShootError::Stalled { .. } => Some(Status::ContinuationStalled),
            ShootError::Rejected { .. } => Some(Status::Rejected),
        }
    }

    /// The physical reason, when no equilibrium exists.
    pub fn reason(&self) -> Option<&NoEquilibrium> {
        match self {
            ShootError::NoEquilibrium { reason, .. } => Some(reason),
            _ => None,
        }
    }

    /// The user's budget (iterations or time) is spent: final, nothing
    /// else may be tried.
    pub fn budget_spent(&self) -> bool {
        matches!(
            self,
            ShootError::NoConvergence { .. } | ShootError::TimeLimit { .. }
        )
    }
}

/// One line: the physical reason, what to change, and the state.
fn no_equilibrium_message(reason: &NoEquilibrium, detail: &str) -> String {
    let what = match *reason {
        NoEquilibrium::Fold {
            parameter,
            limit,
            requested,
            mechanism,
            ..
        } => {
            let (mech, advice) = match mechanism {
                FoldMechanism::Detaches => (
                    "the pendent drop would detach: its weight exceeds what the contact line holds",
                    "use a smaller volume, a higher pretension or weaker gravity",
                ),
                FoldMechanism::Sinks => (
                    "the sessile drop sinks into a deepening pouch whose contact circle closes \
                     over the liquid",
                    "use a smaller volume, a higher pretension or weaker gravity",
                ),
                FoldMechanism::Engulfs => (
                    "the drop would engulf the membrane: Neumann's triangle (2.27) is at the \
                     edge of closing and the membrane wraps the liquid",
                    "raise the pretension (T^m must stay above the triangle's closing \
                     threshold) or use a smaller volume or weaker gravity",
                ),
            };
            // the side of the fold the requested value lies on (a branch
            // followed down in a parameter turns back at a minimum)
            let below = requested < limit;
            let how = match (parameter, below) {
                (Parameter::Volume, false) => "V_max",
                (Parameter::Volume, true) => "V_min",
                (Parameter::Omega2, false) => "omega2_max",
                (Parameter::Omega2, true) => "omega2_min",
                _ => parameter.symbol(),
            };
            let path = match parameter {
                Parameter::Omega2 => "switching gravity on, the branch from the zero-gravity drop",
                _ => "the branch from small drops",
            };
            format!(
                "no equilibrium {} {how} = {} ({} = {} requested): {path} turns back at a \
                 fold there; {mech}; {advice}",
                if below { "below" } else { "above" },
                Num(limit),
                parameter.field(),
                Num(requested)
            )
        }
        NoEquilibrium::ReachesClamp {
            parameter,
            reached,
            requested,
            contact_radius,
        } => format!(
            "the contact circle reaches the clamp (a = {} at {} = {}, {} requested): the liquid \
             would spill over the clamped edge; use a smaller volume{}",
            Num(contact_radius),
            parameter.field(),
            Num(reached),
            Num(requested),
            match parameter {
                Parameter::Omega2 => " or weaker gravity",
                Parameter::Alpha0 => " or a stiffer membrane (a larger alpha0)",
                _ => " or a higher pretension",
            }
        ),
        NoEquilibrium::NeumannOpen { t_wm, t_dm } => format!(
            "Neumann's triangle (2.27) cannot close: the total tensions T_wm = {}, T_dm = {} and \
             the liquid-air tension 1 form no triangle at any stretch the drop can give the \
             membrane, so the drop would engulf the membrane; raise the pretension (without \
             surface energies T^m must reach 0.5) or the surface energies",
            Num(t_wm),
            Num(t_dm)
        ),
        NoEquilibrium::Compression { .. }
        | NoEquilibrium::CompleteWetting { .. }
        | NoEquilibrium::LeavesPin { .. }
        | NoEquilibrium::Touches { .. }
        | NoEquilibrium::Wrinkles { .. } => reason.to_string(),
    };
    if detail.is_empty() {
        what
    } else {
        format!("{what} [{detail}]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fold_message_says_on_which_side_the_request_lies() {
        let e = |parameter, limit, requested| {
            ShootError::NoEquilibrium {
                reason: NoEquilibrium::Fold {
                    parameter,
                    limit,
                    requested,
                    mechanism: FoldMechanism::Detaches,
                    limit_error: None,
                },
                detail: String::new(),
            }
            .to_string()
        };
        let m = e(Parameter::Pretension, 1.2059, 1.2);
        assert!(m.starts_with("no equilibrium below T0 = 1.2059"), "{m}");
        let m = e(Parameter::Volume, 0.0759, 2.0);
        assert!(m.starts_with("no equilibrium above V_max = 0.0759"), "{m}");
        let m = e(Parameter::Omega2, 3.0, 1.0);
        assert!(m.starts_with("no equilibrium below omega2_min = 3"), "{m}");
    }
}
