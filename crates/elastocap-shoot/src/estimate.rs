//! A-posteriori error estimates of the reported numbers.
//!
//! Three terms per quantity q, added:
//!
//! 1. the integrator's: the converged state is re-solved (Newton from it,
//!    same scene) with the integrator's tolerances loosened by L = 1e2 and
//!    1e3. For DOPRI5 with local extrapolation and step control the global
//!    error is proportional to the tolerance (local error ~ tol h over
//!    ~ tol^-1/5 steps of length h ~ tol^1/5), so q(L tol) - q(tol) is about
//!    (L - 1) e(tol): e ~ |q(L tol) - q(tol)| / (L - 1), the larger of the
//!    two levels (one level alone can cancel for one quantity);
//! 2. Newton's: the change of q under the Newton step still pending at the
//!    converged state (its residual is <= newton_tol, not 0);
//! 3. roundoff: 4 eps |q|, and for the angles eps max(T_wm, T_dm, 1) rad,
//!    the roundoff of the closure cosines of (2.27), which form
//!    T_dm^2 - T_wm^2 from the squares (it matters at T0 >= 1e5).
//!
//! Measured against solves at rtol = 1e-14 over ten scenes and tolerances
//! 1e-7 to 1e-12 (`tests/estimate.rs`, docs/shooting.md), the estimate is
//! within a factor 10 of the true error.

use std::collections::BTreeMap;

use elastocap_model::{Budget, Dimension, Errors, Quantity, Report};
use elastocap_path::{follow_arclength, Branch};

use crate::branch::ShootBranch;
use crate::membrane::Membrane;
use crate::newton::{self, NewtonParams};
use crate::report::fill;
use crate::rk::Tolerance;
use crate::shape::M;
use crate::solve::{newton_params, options, CORRECTOR_ITERATIONS};
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::ShootSettings;

/// Factors by which the re-solves loosen the integrator tolerances.
pub const LEVELS: [f64; 2] = [1e2, 1e3];

/// Tolerances loosened by `level` (at most 1e-3).
pub fn loosened(tol: Tolerance, level: f64) -> Tolerance {
    Tolerance {
        rtol: (tol.rtol * level).min(1e-3),
        atol: (tol.atol * level).min(1e-3),
    }
}

/// Newton parameters of a loosened solve: converged well below its own
/// error ~ loose.rtol; not charged to the scene's budget.
fn loose_params(st: &ShootSettings, loose: Tolerance) -> NewtonParams {
    NewtonParams {
        tol: st.newton_tol.max(1e-2 * loose.rtol),
        ..newton_params(st, CORRECTOR_ITERATIONS)
    }
}

/// Newton from `x` at lambda on the (loosened) system `sys`.
fn resolve<S: Shooting<N>, const N: usize>(
    sys: S,
    lambda: f64,
    x: &[f64; N],
    prm: NewtonParams,
) -> Option<[f64; N]> {
    let mut work = Work::new(Budget::default());
    ShootBranch::new(sys, &mut work, prm)
        .solve_at(lambda, x)
        .ok()
}

/// The estimates from the base report, the same state's reports at loosened
/// tolerances (with their rtol) and after the pending Newton step.
fn combine(
    base: &Report,
    loose: &[(f64, Report)],
    corrected: Option<&Report>,
    rtol: f64,
) -> Errors {
    let mut estimates = BTreeMap::new();
    let closure = (f64::EPSILON * base.t_wm.max(base.t_dm).max(1.0)).to_degrees();
    // a pinned line's numbers where they apply (absent for a free line)
    let contact = Quantity::CONTACT
        .into_iter()
        .filter(|q| q.of(base).is_finite());
    for q in Quantity::ESTIMATED.into_iter().chain(contact) {
        let v = q.of(base);
        let angle = if q.dimension() == Dimension::Angle {
            closure
        } else {
            0.0
        };
        let of = |r: &Report| (q.of(r) - v).abs();
        let integrator = loose
            .iter()
            .map(|(lt, r)| of(r) / (lt / rtol - 1.0))
            .fold(0.0, f64::max);
        let newton = corrected.map_or(0.0, of);
        estimates.insert(
            q.to_string(),
            integrator + newton + 4.0 * f64::EPSILON * v.abs() + angle,
        );
    }
    let levels: Vec<String> = loose.iter().map(|(lt, _)| format!("{lt:e}")).collect();
    Errors {
        method: format!(
            "shooting, rtol {rtol:e} vs {}{}",
            levels.join(" and "),
            if corrected.is_some() {
                ", + pending Newton step"
            } else {
                ""
            }
        ),
        estimates,
        observed_order: None,
        // the error law (proportional to the tolerance) is the
        // integrator's, checked in tests/estimate.rs, not observed per solve
        asymptotic: true,
        extrapolated: None,
        extrapolated_errors: None,
        ..Default::default()
    }
}

/// Error estimates of an equilibrium `x` of `sys` at lambda; `report_of`
/// gives the (unchecked) report of a state of a system like `sys`.
pub fn natural<S: Shooting<N> + Clone, const N: usize>(
    sys: &S,
    lambda: f64,
    x: &[f64; N],
    st: &ShootSettings,
    base: &Report,
    report_of: impl Fn(&S, &[f64; N]) -> Option<Report>,
) -> Option<Errors> {
    let tol = sys.tol();
    let mut loose = Vec::new();
    for level in LEVELS {
        let lt = loosened(tol, level);
        let ls = sys.with_tol(lt);
        let xl = resolve(ls.clone(), lambda, x, loose_params(st, lt))?;
        loose.push((lt.rtol, report_of(&ls, &xl)?));
    }
    let f = |u: &[f64]| {
        let mut y = [0.0; N];
        y.copy_from_slice(u);
        sys.residual(lambda, &y).map(|r| r.to_vec())
    };
    let corrected = newton::correction(f, x, &newton_params(st, 1)).and_then(|d| {
        let mut y = *x;
        for (a, b) in y.iter_mut().zip(&d) {
            *a += b;
        }
        report_of(sys, &y)
    });
    Some(combine(base, &loose, corrected.as_ref(), tol.rtol))
}

/// The (unchecked) report of a membrane state of `sys`, a
/// `Stage::Gravity { volume }` system, at lambda = omega2.
pub fn membrane_report(sys: &Membrane, omega2: f64, x: &[f64; M]) -> Option<Report> {
    let pb = sys.problem(omega2);
    let shape = pb.shape(x).ok()?;
    let scene = sys.scene.with_volume(pb.volume).ok()?;
    Some(fill(&scene, &pb, &shape, 0))
}

/// The error estimates at a fold in V (V_max among them, as "volume"): the
/// fold is located again with each loosened integrator, from `before`
/// (lambda = ln V, state), the last path point before the fold. A fold is
/// singular in V, so neither a re-solve at fixed V nor a Newton step
/// applies. A fourth term is the fold's location along the branch: its
/// lambda is maximized, which places the fold state only to
/// ds ~ sqrt(dl / c) for a resolution dl of lambda (4 eps |lambda|) on
/// lambda = lambda_f - c s^2; with the secant slope through `before`,
/// |dq| ~ |q_f - q_before| sqrt(dl / (lambda_f - lambda_before)).
pub fn fold(
    sys: &Membrane,
    omega2: f64,
    before: (f64, [f64; M]),
    (lambda_f, vmax): (f64, f64),
    st: &ShootSettings,
    base: &Report,
) -> Option<Errors> {
    let tol = sys.tol;
    let mut loose = Vec::new();
    let mut volume: f64 = 0.0;
    for level in LEVELS {
        let lt = loosened(tol, level);
        let ls = Membrane {
            tol: lt,
            stage: Stage::Volume { omega2 },
            ..sys.clone()
        };
        let prm = loose_params(st, lt);
        let x0 = resolve(ls.clone(), before.0, &before.1, prm)?;
        let mut work = Work::new(Budget::default());
        let mut b = ShootBranch::new(ls.clone(), &mut work, prm);
        let far = 20f64.ln();
        // `before` lies just below the fold: a first step of a quarter of the way
        let first = (0.25 * (lambda_f - before.0) / (far - before.0)).clamp(1e-9, 0.01);
        let path = follow_arclength(&mut b, x0, before.0, &[far], &options(st, first), false);
        let f = path.folds.first()?;
        let v = f.lambda.exp();
        volume = volume.max((v - vmax).abs() / (lt.rtol / tol.rtol - 1.0));
        let at = ls.at(Stage::Gravity { volume: v });
        loose.push((lt.rtol, membrane_report(&at, omega2, &f.state)?));
    }
    let mut e = combine(base, &loose, None, tol.rtol);
    e.set(Quantity::Volume, volume + 4.0 * f64::EPSILON * vmax);
    // the fold's location along the branch
    let at = sys.at(Stage::Gravity {
        volume: before.0.exp(),
    });
    let prior = membrane_report(&at, omega2, &before.1)?;
    let drop = lambda_f - before.0;
    if drop > 0.0 {
        let k = (4.0 * f64::EPSILON * lambda_f.abs().max(1.0) / drop).sqrt();
        // (V_max itself is stationary there: second order in the location)
        let volume = Quantity::Volume.name();
        for (q, est) in e.estimates.iter_mut().filter(|(q, _)| *q != volume) {
            if let (Some(a), Some(b)) = (base.quantity(q), prior.quantity(q)) {
                *est += k * (a - b).abs();
            }
        }
    }
    e.method.push_str(", fold relocated");
    Some(e)
}
