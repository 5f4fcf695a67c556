//! How a continuation stage ended, typed. The rules, shared with the FE so
//! that both solvers give the same variant for the same scene:
//!
//! (a) Neumann's triangle cannot close (the zero-gravity closed form, or a
//!     shot whose tensions T^m + gamma_sl + gamma_sv, T^m + 2 gamma_sv
//!     cannot close with 1) -> `NeumannOpen`;
//! (b) the branch ends because the contact circle reaches the clamp
//!     (a >= 0.98 at the last state, or shots fail with a >= 1) ->
//!     `ReachesClamp`;
//! (c) lambda turns back at a located fold -> `Fold`, mechanism `Engulfs`
//!     when the membrane wraps the liquid (`Shooting::wrapped`), else
//!     `Detaches` (pendent) / `Sinks` (sessile).
//!
//! A spent budget is final (`Work::error`); any other end is numerical:
//! `NoConvergence` when the last corrector ran out of iterations, else
//! `Stalled`.

use elastocap_model::NoEquilibrium;
use elastocap_path::{End, Fold, Path};

use crate::branch::ShootBranch;
use crate::error::Stall;
use crate::newton::{Cause, NewtonFailure};
use crate::shape::Shot;
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::ShootError;

/// A contact radius this close to the clamp (r = 1) counts as reaching it.
pub const CLAMP_REACHED: f64 = 0.98;

/// The state at the target, or why the stage did not reach it.
/// `start` is the stage's first point (lambda, state).
pub fn finish<S: Shooting<N>, const N: usize>(
    b: &ShootBranch<'_, S, N>,
    path: &Path<[f64; N], NewtonFailure>,
    start: (f64, [f64; N]),
    target: f64,
) -> Result<[f64; N], ShootError> {
    if let Some(e) = b.work.error() {
        return Err(e);
    }
    let last = path.points.last().map_or(start, |p| (p.lambda, p.state));
    let failure = b.last_failure;
    match &path.end {
        End::Reached => match path.points.iter().find(|p| p.target && p.lambda == target) {
            Some(p) => Ok(p.state),
            // the follower dropped a target whose landing corrector failed
            None => Err(stalled(&b.system, b.work, last, failure, target, None)),
        },
        End::Fold => match path.folds.last() {
            Some(f) => Err(at_fold(&b.system, f, target)),
            None => Err(stalled(&b.system, b.work, last, failure, target, None)),
        },
        End::Stalled { failure: f, .. } => Err(stalled(
            &b.system,
            b.work,
            last,
            f.or(failure),
            target,
            None,
        )),
        End::MaxSteps => Err(stalled(
            &b.system,
            b.work,
            last,
            None,
            target,
            Some(Stall::Steps { steps: path.steps }),
        )),
        End::Expired => Err(b.work.error().unwrap_or(ShootError::NoConvergence {
            residual: b.work.last_residual,
            iterations: b.work.used,
        })),
    }
}

/// Rules (b), (c) at a located fold.
pub fn at_fold<S: Shooting<N>, const N: usize>(
    sys: &S,
    fold: &Fold<[f64; N]>,
    target: f64,
) -> ShootError {
    let stage = sys.stage();
    let (l, x) = (fold.lambda, &fold.state);
    let detail = format!("at the fold: {}", sys.describe(l, x));
    let Some(parameter) = stage.parameter() else {
        return ShootError::Stalled {
            parameter: None,
            reached: stage.value(l),
            requested: stage.value(target),
            stall: Stall::Secant,
        };
    };
    let a = sys.contact_radius(l, x).unwrap_or(0.0);
    let reason = if a >= CLAMP_REACHED {
        NoEquilibrium::ReachesClamp {
            parameter,
            reached: stage.value(l),
            requested: stage.value(target),
            contact_radius: a,
        }
    } else {
        NoEquilibrium::Fold {
            parameter,
            limit: stage.value(l),
            requested: stage.value(target),
            mechanism: NoEquilibrium::fold_mechanism(sys.kind(), sys.wrapped(l, x)),
            limit_error: None,
        }
    };
    ShootError::NoEquilibrium { reason, detail }
}

/// Rules (a), (b) at the last state of a path that stopped; otherwise a
/// numerical end.
fn stalled<S: Shooting<N>, const N: usize>(
    sys: &S,
    work: &Work,
    last: (f64, [f64; N]),
    failure: Option<NewtonFailure>,
    target: f64,
    stall: Option<Stall>,
) -> ShootError {
    let stage = sys.stage();
    let (l, x) = last;
    let cause = failure.map(|f| f.cause);
    let shot = cause.and_then(|c| c.shot());
    let detail = format!("last state: {}", sys.describe(l, &x));
    if let Some(parameter) = stage.parameter() {
        if let Some(Shot::TriangleOpen { t_wm, t_dm }) = shot {
            return ShootError::NoEquilibrium {
                reason: NoEquilibrium::NeumannOpen { t_wm, t_dm },
                detail,
            };
        }
        let a = sys.contact_radius(l, &x).unwrap_or(0.0);
        // the last state's a, or the trial's that reached the clamp radius
        let reach = match shot {
            _ if a >= CLAMP_REACHED => Some(a),
            Some(Shot::ContactOutside { a: t }) if t >= 1.0 => Some(t),
            Some(s) if s.reaches_clamp() => Some(1.0),
            _ => None,
        };
        if let Some(contact_radius) = reach {
            return ShootError::NoEquilibrium {
                reason: NoEquilibrium::ReachesClamp {
                    parameter,
                    reached: stage.value(l),
                    requested: stage.value(target),
                    contact_radius,
                },
                detail,
            };
        }
    }
    match (stall, failure) {
        (None, Some(f)) if f.cause == Cause::IterationLimit => ShootError::NoConvergence {
            residual: f.residual,
            iterations: work.used,
        },
        (s, f) => ShootError::Stalled {
            parameter: stage.parameter(),
            reached: stage.value(l),
            requested: stage.value(target),
            stall: s.unwrap_or(match f {
                Some(f) => Stall::Corrector(f.cause),
                None => Stall::Secant,
            }),
        },
    }
}

/// A failed Newton solve from a start guess at (omega2, V), typed like the
/// end of a stage in the volume.
pub fn failed_start<S: Shooting<N>, const N: usize>(
    sys: &S,
    work: &Work,
    (omega2, volume): (f64, f64),
    x: [f64; N],
    failure: NewtonFailure,
) -> ShootError {
    if let Some(e) = work.error() {
        return e;
    }
    let sys = sys.at(Stage::Volume { omega2 });
    let l = volume.ln();
    stalled(&sys, work, (l, x), Some(failure), l, None)
}
