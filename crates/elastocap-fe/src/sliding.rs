//! A pinned line whose force passes a hysteresis bound slides: the state
//! it takes is the one held where its pinning force is the bound's,
//! f(x*) = f_R or f_A (x = A on a membrane, a on a rigid plane;
//! docs/pinned.md). On a plane that is the drop at theta_R or theta_A; on
//! a membrane the line's A moves until (5.8e)'s end-point term is the
//! bound's.
//!
//! x* is the root of f(x) - f_b by secant steps (kept inside a bracket
//! once one is found, bisection where a step leaves it) over pinned solves
//! on the pinned state's own mesh (one mesh family for every x: it is the
//! scene's default cap's), then solved with its levels and estimates. The
//! force falls as the line moves out (f(x) decreases with x on both
//! supports), so an advancing line searches outwards, a receding one
//! inwards.
//!
//! Error estimates. The levels of the final solve hold x* fixed; the true
//! sliding state's x* is off by e_x = e_f / |df/dx| (the force's
//! discretization error moved into the position), which moves every
//! quantity q by |dq/dx| e_x (dq/dx by a central difference over two more
//! pinned solves): added to each estimate, and e_x is the pinned
//! coordinate's. The force itself is f_b by construction (its estimate:
//! the root's residual plus its algebraic floor). The Richardson-
//! extrapolated values hold x* too, so a sliding state reports its raw
//! values.

use elastocap_model::{ContactState, Quantity, Status};

use crate::request::Request;
use crate::solution::{Outcome, Solution, SolveError};

/// What sliding asks of a solver: the state of a request with its pinned
/// line held where the scene pins it.
pub(crate) trait HeldSolve {
    /// The held state of `req`: with the solver's own error estimate, or
    /// (`probe`) without one (a root search's step).
    fn held(&mut self, req: &Request, probe: bool) -> Result<Solution, SolveError>;
}

/// Largest secant steps of the root search.
const MAX_STEPS: usize = 60;
/// The first step of the search, relative to the pinned coordinate.
const FIRST_STEP: f64 = 0.02;
/// The relative step of the central difference dq/dx.
const DIFFERENCE_STEP: f64 = 1e-4;

/// `sol` (the held state of `req`) when its line holds, else the state
/// sliding at the bound its force passed.
pub(crate) fn slide(
    solver: &mut impl HeldSolve,
    req: &Request,
    sol: Solution,
) -> Result<Solution, SolveError> {
    let (Some(h), Some(_)) = (req.scene.hysteresis(), sol.problem().pin) else {
        return Ok(sol);
    };
    if !sol.converged() || sol.state().frozen_contact_reference().is_none() {
        return Ok(sol);
    }
    let state = h.state(force(&sol));
    if h.bound_force(state).is_none() {
        return Ok(sol);
    }
    slide_to(solver, req, sol, state)
}

/// The state sliding at `state`'s bound from `sol`, the held state of
/// `req` (converged; its scene has the bound): x* searched from the held
/// position (a hysteresis path's sliding step, whatever `sol`'s own force).
pub(crate) fn slide_to(
    solver: &mut impl HeldSolve,
    req: &Request,
    sol: Solution,
    state: ContactState,
) -> Result<Solution, SolveError> {
    let (Some(h), Some(x0)) = (req.scene.hysteresis(), sol.problem().pin) else {
        return Ok(sol);
    };
    let Some(fb) = h.bound_force(state) else {
        return Ok(sol);
    };
    let f0 = force(&sol);
    let n = sol.elements();
    // f falls as the line moves out: the root lies outwards where f0 > f_b
    // (a path's sliding line may have to turn back: inwards then)
    let towards = if f0 > fb {
        ContactState::Advancing
    } else {
        ContactState::Receding
    };
    let Some(x) = find_root(solver, req, n, (x0, fb), f0 - fb, towards)? else {
        let mut out = sol;
        out.outcome = stalled();
        out.estimate.errors = None;
        return Ok(out);
    };
    // the sliding state with its levels, and its force's slope in x
    let at = req.scene.with_pin(Some(x))?;
    let mut out = solver.held(
        &Request {
            scene: &at,
            start: None,
            elements: Some(n),
            ..*req
        },
        false,
    )?;
    if !out.converged() {
        return Ok(out);
    }
    out.outcome = Outcome::converged().with_sliding(state);
    let dx = DIFFERENCE_STEP * x;
    let (hi, lo) = (
        held_at(solver, req, n, x + dx)?,
        held_at(solver, req, n, x - dx)?,
    );
    let (Some(hi), Some(lo)) = (hi, lo) else {
        out.outcome = stalled().with_sliding(state);
        return Ok(out);
    };
    propagate(&mut out, &hi, &lo, 2.0 * dx, fb);
    Ok(out)
}

/// The pinning force of a held state.
fn force(sol: &Solution) -> f64 {
    crate::report::report(sol)
        .contact
        .map_or(f64::NAN, |c| c.pinning_force)
}

/// A continuation that stalled (the root search, or its slope).
fn stalled() -> Outcome {
    Outcome::plain(Status::ContinuationStalled)
}

/// The state held at x on `n` elements (no estimate), `None` when that
/// solve finds no equilibrium.
fn held_at(
    solver: &mut impl HeldSolve,
    req: &Request,
    n: usize,
    x: f64,
) -> Result<Option<Solution>, SolveError> {
    if !(x > 0.0 && x < 1.0) {
        return Ok(None);
    }
    let at = req.scene.with_pin(Some(x))?;
    let s = solver.held(
        &Request {
            scene: &at,
            start: None,
            elements: Some(n),
            ..*req
        },
        true,
    )?;
    Ok(s.equilibrium().then_some(s))
}

/// x* with f(x*) = f_b from (x0, g0 = f(x0) - f_b); `None` when the search
/// leaves (0, 1) or a held solve fails.
fn find_root(
    solver: &mut impl HeldSolve,
    req: &Request,
    n: usize,
    (x0, fb): (f64, f64),
    g0: f64,
    state: ContactState,
) -> Result<Option<f64>, SolveError> {
    let out = if state == ContactState::Advancing {
        1.0
    } else {
        -1.0
    };
    let tol = 1e-12 * fb.abs().max(1.0);
    let (mut xa, mut ga) = (x0, g0);
    let mut xb = x0 * (1.0 + out * FIRST_STEP);
    // the bracket (x, g) pairs with g of opposite signs, once found
    let mut bracket: Option<((f64, f64), (f64, f64))> = None;
    for _ in 0..MAX_STEPS {
        let Some(s) = held_at(solver, req, n, xb)? else {
            return Ok(None);
        };
        let gb = force(&s) - fb;
        if !gb.is_finite() {
            return Ok(None);
        }
        if gb.abs() <= tol {
            return Ok(Some(xb));
        }
        // keep a bracket: the newest point and the last of the other sign
        bracket = match bracket {
            _ if ga.signum() != gb.signum() => Some(((xa, ga), (xb, gb))),
            Some((p, q)) => {
                if p.1.signum() == gb.signum() {
                    Some(((xb, gb), q))
                } else {
                    Some((p, (xb, gb)))
                }
            }
            None => None,
        };
        let secant = xb - gb * (xb - xa) / (gb - ga);
        let next = match bracket {
            Some((p, q)) => {
                let (lo, hi) = (p.0.min(q.0), p.0.max(q.0));
                if secant > lo && secant < hi {
                    secant
                } else {
                    0.5 * (lo + hi)
                }
            }
            // no sign change yet: the secant, or a doubled step when it
            // points back (the force's slope not yet seen)
            None if secant.is_finite() && (secant - xb) * out > 0.0 => {
                secant.min(xb + 4.0 * (xb - x0)).max(xb - 4.0 * (x0 - xb))
            }
            None => xb + 2.0 * (xb - x0),
        };
        if (next - xb).abs() <= 4.0 * f64::EPSILON * xb {
            return Ok(Some(xb));
        }
        (xa, ga) = (xb, gb);
        xb = next;
    }
    Ok(None)
}

/// The sliding state's estimates: every quantity's plus its shift under
/// the position's error e_x = e_f / |df/dx| (dq/dx from the held states
/// `hi`, `lo`, `step` apart); the pinned coordinate's e_x; the force's
/// the root's residual and its floor. Raw values only.
fn propagate(out: &mut Solution, hi: &Solution, lo: &Solution, step: f64, fb: f64) {
    out.estimate.extrapolated = false;
    let rep = crate::report::report(out);
    let (rh, rl) = (crate::report::report(hi), crate::report::report(lo));
    let Some(e) = out.estimate.errors.as_mut() else {
        return;
    };
    let slope = |q: Quantity| {
        let d = (q.of(&rh) - q.of(&rl)) / step;
        if d.is_finite() {
            d
        } else {
            0.0
        }
    };
    let df = slope(Quantity::PinningForce);
    let f = rep.contact.map_or(f64::NAN, |c| c.pinning_force);
    let e_x = e.get(Quantity::PinningForce) / df.abs();
    let coordinate = if out.state.problem.membrane.is_some() {
        Quantity::ContactReference
    } else {
        Quantity::ContactRadius
    };
    for (name, v) in e.estimates.iter_mut() {
        let q = Quantity::from_name(name);
        *v = if q == Some(Quantity::PinningForce) {
            (f - fb).abs() + e.algebraic.get(name).copied().unwrap_or(0.0)
        } else if q == Some(coordinate) {
            *v + e_x
        } else {
            *v + q.map_or(0.0, slope).abs() * e_x
        };
    }
    e.extrapolated = None;
    e.extrapolated_errors = None;
    e.method = format!(
        "{}; sliding: the line's position error moved into every quantity",
        e.method
    );
}
