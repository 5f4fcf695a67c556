//! The general membrane with gravity: the zero-gravity equilibrium of
//! [`super::zero_gravity`] (same laws, same volume) is the start, and the
//! workspace's path follower moves omega2 from 0 to the requested value by
//! pseudo-arclength, Newton on the seven unknowns of `gravity.rs` (and
//! omega2 on the arclength plane) at each step. A turning point of omega2
//! before the requested value is a fold: at this volume no equilibrium on
//! the branch from zero gravity exists past omega2_max (for a pendent drop
//! it detaches; the FE finds the same fold as V_max at fixed omega2).

use std::time::Instant;

use elastocap_model::{Kind, MembraneLaw, NoEquilibrium, Parameter};
use elastocap_path::{follow_arclength, Branch, End, Fold, OnPlane, Plane};

use super::gravity::{from_cap, MG};
use super::{
    acceptance, corrected, end_of_path, estimate, params, report, solve_zero, tolerance,
    unshootable, validate, GeneralReport, GeneralSettings, Params,
};
use crate::branch::{array, coords, step_in_coords};
use crate::newton::{self, Cause, NewtonFailure, NewtonParams};
use crate::rk::Tolerance;
use crate::settings::ShootSettings;
use crate::{ShootError, Stall};

/// Newton on the gravity system of `p` (its omega2).
fn solve_at<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry): (&LW, &LD),
    tol: Tolerance,
    x0: &[f64; MG],
    prm: &NewtonParams,
) -> Result<([f64; MG], usize), NewtonFailure> {
    let sys = p.system(wet, dry, tol);
    let f = |x: &[f64]| sys.gravity_residual(&array(x)).map(|r| r.to_vec());
    newton::solve(f, x0, prm).map(|s| (array(&s.x), s.iterations))
}

/// omega2 from 0 to the scene's, as a path-follower branch.
struct Gravity<'a, LW, LD> {
    p: Params,
    laws: (&'a LW, &'a LD),
    tol: Tolerance,
    prm: NewtonParams,
    iterations: usize,
    last: usize,
    failure: Option<NewtonFailure>,
}

impl<LW: MembraneLaw, LD: MembraneLaw> Branch for Gravity<'_, LW, LD> {
    type State = [f64; MG];
    type Failure = NewtonFailure;

    fn solve_at(&mut self, omega2: f64, guess: &[f64; MG]) -> Result<[f64; MG], NewtonFailure> {
        let p = Params { omega2, ..self.p };
        let out = solve_at(&p, self.laws, self.tol, guess, &self.prm);
        let it = match &out {
            Ok((_, it)) => *it,
            Err(e) => e.iterations,
        };
        self.iterations += it;
        self.last = it;
        match out {
            Ok((x, _)) => Ok(x),
            Err(e) => {
                self.failure = Some(e);
                Err(e)
            }
        }
    }

    fn coords(&self, x: &[f64; MG]) -> Vec<f64> {
        coords(x)
    }

    fn predict(&self, base: &[f64; MG], dy: &[f64]) -> [f64; MG] {
        step_in_coords(base, dy)
    }

    /// Newton on the seven residuals and the plane, omega2 the eighth unknown.
    fn solve_on(
        &mut self,
        plane: &Plane,
        guess: &[f64; MG],
        omega2_guess: f64,
    ) -> OnPlane<[f64; MG], NewtonFailure> {
        // a plane omega2 = const is a natural corrector
        if plane.normal.iter().all(|&n| n == 0.0) {
            let w = plane.point_lambda;
            return Some(self.solve_at(w, guess).map(|x| (x, w)));
        }
        let mut u0 = guess.to_vec();
        u0.push(omega2_guess);
        let (p, (wet, dry), tol) = (self.p, self.laws, self.tol);
        let f = |u: &[f64]| {
            let x = array(u);
            let at = Params { omega2: u[MG], ..p };
            let mut r = at.system(wet, dry, tol).gravity_residual(&x)?.to_vec();
            let y = coords(&x);
            r.push(plane.distance(&y, u[MG]));
            Ok(r)
        };
        let out = newton::solve(f, &u0, &self.prm);
        let it = match &out {
            Ok(s) => s.iterations,
            Err(e) => e.iterations,
        };
        self.iterations += it;
        self.last = it;
        Some(match out {
            Ok(s) => Ok((array(&s.x), s.x[MG])),
            Err(e) => {
                self.failure = Some(e);
                Err(e)
            }
        })
    }

    fn last_iterations(&self) -> usize {
        self.last
    }
}

/// The equilibrium of a drop of volume `volume` at Bond number `omega2`
/// (>= 0; the drop hangs below the membrane for `Kind::Pendent`) on a
/// membrane whose wet part follows `wet_law` and dry part `dry_law`; the
/// other arguments and the errors as for [`super::zero_gravity()`], plus a
/// continuation in omega2 that stops short (`NoEquilibrium` when the
/// contact circle reaches the clamp or Neumann's triangle opens on the
/// way, else `Stalled` with the omega2 reached). Heights are from the
/// clamp plane, the pressure is the liquid's at that level (P(z) = p -
/// omega2 z) and the energy (5.1) includes omega2 times the liquid's first
/// moment about it, as in [`crate::shoot`]. At omega2 = 0 it is the
/// zero-gravity equilibrium, and for an I2 law the equilibrium of
/// [`crate::shoot`].
#[allow(clippy::too_many_arguments)]
pub fn with_gravity<LW: MembraneLaw, LD: MembraneLaw>(
    kind: Kind,
    volume: f64,
    omega2: f64,
    gamma_sv: f64,
    gamma_sl: f64,
    wet_law: &LW,
    dry_law: &LD,
    settings: &GeneralSettings,
) -> Result<GeneralReport, ShootError> {
    let clock = Instant::now();
    let st = &settings.shoot;
    let (p, t0m) = validate(
        kind, volume, omega2, gamma_sv, gamma_sl, wet_law, dry_law, settings,
    )?;
    let tol = tolerance(st);
    let laws = (wet_law, dry_law);
    let z = solve_zero(&p, kind, t0m, wet_law, dry_law, st)?;
    let p0 = Params { omega2: 0.0, ..p };
    let cap = p0
        .system(wet_law, dry_law, tol)
        .shape(&z.x)
        .map_err(|_| unshootable())?;
    // the zero-gravity state in the gravity unknowns, polished there
    let (x0, it0) =
        solve_at(&p0, laws, tol, &from_cap(&cap), &params(st, st.max_newton)).map_err(|e| {
            ShootError::NoConvergence {
                residual: e.residual,
                iterations: z.iterations + e.iterations,
            }
        })?;
    let mut iterations = z.iterations + it0;
    let mut steps = z.steps;
    let x = if omega2 == 0.0 {
        x0
    } else {
        let mut b = Gravity {
            p,
            laws,
            tol,
            prm: params(st, st.max_newton.min(crate::solve::CORRECTOR_ITERATIONS)),
            iterations: 0,
            last: 0,
            failure: None,
        };
        // steps in scaled coordinates up to 0.5 (the crate's 0.15 is for
        // the volume path's sharper folds)
        let opts = elastocap_path::Options {
            max_step: 0.5,
            grow: 2.0,
            ..crate::solve::options(st, 0.25)
        };
        let path = follow_arclength(&mut b, x0, 0.0, &[omega2], &opts, false);
        iterations += b.iterations;
        steps += path.steps;
        match (&path.end, path.last()) {
            (End::Reached, Some(pt)) => pt.state,
            (End::Fold, _) if !path.folds.is_empty() => {
                return Err(at_fold(&p, laws, tol, &path.folds[0]));
            }
            (end, last) => {
                let (w, xl) = last.map_or((0.0, x0), |pt| (pt.lambda, pt.state));
                let stall = match end {
                    End::MaxSteps => Stall::Steps { steps: path.steps },
                    _ => Stall::Corrector(b.failure.map_or(Cause::IterationLimit, |f| f.cause)),
                };
                return Err(classify(&p, laws, tol, (w, &xl), b.failure, stall));
            }
        }
    };
    let sys = p.system(wet_law, dry_law, tol);
    let s = sys.gravity_shape(&x).map_err(|_| unshootable())?;
    let mut r = report(&sys, kind, t0m, &s, settings.profile_points).ok_or_else(unshootable)?;
    super::wrinkle_free(&r, "general membrane with gravity")?;
    r.newton_iterations = iterations;
    r.continuation_steps = steps;
    let mut checks = acceptance(&r, st);
    // the first integral, along the profile at the integrator's accuracy
    let vertical = (1e3 * st.newton_tol).max(1e-9).max(1e3 * st.rtol);
    let scale = r.t_s_wet.max(r.t_s_dry).max(1.0);
    if !(r.vertical_balance_residual / scale <= vertical) {
        checks.push(elastocap_model::CheckFailure {
            check: elastocap_model::Check::ForceBalance,
            value: r.vertical_balance_residual / scale,
            allowed: vertical,
        });
    }
    if !checks.is_empty() {
        return Err(ShootError::Rejected { checks });
    }
    if settings.estimate {
        r.errors = gravity_estimate(&p, laws, kind, t0m, &x, st, &r);
    }
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

/// The branch from zero gravity turns back at omega2_max < omega2: a fold,
/// its mechanism by the rule of `classify.rs` (the membrane wraps the
/// liquid: Engulfs; else a pendent drop Detaches, a sessile one Sinks).
fn at_fold<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry): (&LW, &LD),
    tol: Tolerance,
    fold: &Fold<[f64; MG]>,
) -> ShootError {
    let at = Params {
        omega2: fold.lambda,
        ..*p
    };
    let shape = at.system(wet, dry, tol).gravity_shape(&fold.state);
    let (wrapped, detail) = match &shape {
        Ok(s) => (
            p.j * s.theta_wm > WRAP && s.theta_d + p.j * s.theta_wm > WEDGE,
            format!(
                "general membrane with gravity at V = {}: the branch from zero gravity turns \
                 back at omega2 = {:.9} (theta_d = {:.3} deg, theta_wm = {:.3} deg, a = {:.4})",
                p.volume,
                fold.lambda,
                s.theta_d.to_degrees(),
                s.theta_wm.to_degrees(),
                s.a
            ),
        ),
        Err(e) => (false, format!("at the fold omega2 = {}: {e}", fold.lambda)),
    };
    let kind = if p.j > 0.0 {
        Kind::Sessile
    } else {
        Kind::Pendent
    };
    ShootError::NoEquilibrium {
        reason: NoEquilibrium::Fold {
            parameter: Parameter::Omega2,
            limit: fold.lambda,
            requested: p.omega2,
            mechanism: NoEquilibrium::fold_mechanism(kind, wrapped),
            limit_error: None,
        },
        detail,
    }
}

/// The Engulfs rule's angles (`membrane.rs`).
const WRAP: f64 = std::f64::consts::FRAC_PI_2;
const WEDGE: f64 = 150.0 * std::f64::consts::PI / 180.0;

/// Why the continuation in omega2 ended short, from the last converged
/// state (at omega2 = w) and the failure there (the rules of
/// `super::classify`).
fn classify<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry): (&LW, &LD),
    tol: Tolerance,
    (w, x): (f64, &[f64; MG]),
    failure: Option<NewtonFailure>,
    stall: Stall,
) -> ShootError {
    let shot = failure.and_then(|f| f.cause.shot());
    let at = Params { omega2: w, ..*p };
    let stalled = ShootError::Stalled {
        parameter: Some(Parameter::Omega2),
        reached: w,
        requested: p.omega2,
        stall,
    };
    let Ok(s) = at.system(wet, dry, tol).gravity_shape(x) else {
        return stalled;
    };
    end_of_path(
        &s,
        p.volume,
        format!(
            "general membrane with gravity, omega2 = {w:.6} of {}",
            p.omega2
        ),
        shot,
        (Parameter::Omega2, w, p.omega2),
        stalled,
    )
}

/// The estimate of `super::estimate` on the seven-unknown system.
#[allow(clippy::too_many_arguments)]
fn gravity_estimate<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry): (&LW, &LD),
    kind: Kind,
    t0m: f64,
    x: &[f64; MG],
    st: &ShootSettings,
    base: &GeneralReport,
) -> Option<elastocap_model::Errors> {
    let resolve = |lt: Tolerance, ntol: f64| {
        let prm = NewtonParams {
            tol: ntol,
            ..params(st, crate::solve::CORRECTOR_ITERATIONS)
        };
        let (xl, _) = solve_at(p, (wet, dry), lt, x, &prm).ok()?;
        let sys = p.system(wet, dry, lt);
        report(&sys, kind, t0m, &sys.gravity_shape(&xl).ok()?, 0)
    };
    let sys = p.system(wet, dry, tolerance(st));
    let corrected = corrected(
        x,
        st,
        |y| sys.gravity_residual(y),
        |y| report(&sys, kind, t0m, &sys.gravity_shape(y).ok()?, 0),
    );
    estimate(base, st, resolve, corrected)
}
