//! `elastocap verify` of a scene only the shooting solves (a needle's rim,
//! a pinned line; issue 20): the FE has no pinned line yet, but two of
//! the shooting's states are FE states too, and are compared as `verify`
//! compares any scene:
//! - a line that stays pinned on a membrane is the FE's force-only family
//!   member at the same A (`Request::with_frozen_contact_reference`); its
//!   pinning force f = (T0^m / 2) lambda_phi (lambda_s,wet^2 -
//!   lambda_s,dry^2) (docs/pinned.md) is compared too, and the FE's
//!   -(dH_T/dA) / (2 pi a) by a central difference of two more members is
//!   printed beside it (the multiplier's meaning);
//! - a line sliding on a rigid plane is the free drop whose Young angle is
//!   the bound reached.
//!
//! A needle's rim, a line pinned on a rigid plane or one sliding on a
//! membrane have no FE counterpart yet: refused (one line, exit 2) naming
//! `shoot`, as `verify` refuses scenes the shooting does not solve.

use std::process::ExitCode;

use elastocap_fe::{Request, Settings, Solver};
use elastocap_model::{ContactState, Parameter, Pin, Report, Scene};
use serde::Serialize;

use crate::compare::{compare, Outcome, Row, ESTIMATE_FACTOR};
use crate::output::{self, fail, BAD_INPUT, NO_EQUILIBRIUM};

/// The step in A of the FE's central difference of H_T.
pub const FORCE_STEP: f64 = 1e-3;

/// The FE state that is the shooting's, or why there is none.
enum Counterpart {
    /// the family member at A_pin (the line pinned on a membrane)
    Frozen(f64),
    /// the free drop at Young angle `deg` (the line sliding on a plane)
    Young(f64),
}

fn counterpart(scene: &Scene, sh: &Report) -> Result<Counterpart, String> {
    let state = sh.contact_state();
    match (scene.pin(), state) {
        (Some(Pin::Reference(a)), ContactState::Pinned) => Ok(Counterpart::Frozen(a)),
        (Some(Pin::Radius(_)), ContactState::Receding | ContactState::Advancing) => scene
            .hysteresis()
            .and_then(|h| h.bound_angle_deg(state))
            .map(Counterpart::Young)
            .ok_or_else(|| "the line's bound angle is missing".into()),
        (Some(Pin::Rim), _) => Err("a needle's rim".into()),
        (Some(Pin::Radius(_)), _) => Err("a line pinned on a rigid plane".into()),
        (Some(Pin::Reference(_)), s) => Err(format!("a line {s} on a membrane")),
        (None, _) => Err("a free line".into()),
    }
}

/// FE's pinning force from its stretches at the line (I2).
fn fe_force(scene: &Scene, fe: &Report) -> (f64, f64) {
    let Some(cl) = fe.contact_line else {
        return (f64::NAN, f64::NAN);
    };
    let t0m = scene.mechanical_pretension();
    let lp = cl.wet.stretch_phi;
    let (lw, ld) = (cl.wet.stretch_s, cl.dry.stretch_s);
    let f = 0.5 * t0m * lp * (lw * lw - ld * ld);
    let e = t0m * lp * (lw * fe.error_of("stretch_s_wet") + ld * fe.error_of("stretch_s_dry"));
    (f, e)
}

#[derive(Serialize)]
struct PinnedVerification<'a> {
    outcome: Outcome,
    /// what the FE solved: the family member at A or the free drop at the bound angle
    fe_counterpart: String,
    fe: &'a Report,
    shooting: &'a Report,
    comparison: &'a [Row],
    /// the FE's -(dH_T/dA) / (2 pi a) by a central difference (step FORCE_STEP)
    fe_energy_derivative_force: Option<f64>,
    all_pass: bool,
}

/// `verify` of a scene with [`Scene::fe_unsupported`].
pub fn verify_pinned(scene: &Scene, json: bool) -> ExitCode {
    let sh = match crate::compare::shooting_any(scene) {
        Ok(r) => r,
        Err(e) => return fail(NO_EQUILIBRIUM, format!("shooting: {e}")),
    };
    let cp = match counterpart(scene, &sh) {
        Ok(c) => c,
        Err(what) => {
            return fail(
                BAD_INPUT,
                format!(
                    "verify: no FE counterpart of {what} yet (the finite elements solve no pinned \
                     line); allowed: `elastocap shoot SCENE` or `elastocap solve SCENE` (the \
                     shooting's result with its error estimates; docs/pinned.md)"
                ),
            )
        }
    };
    let free = scene.with_pin(None).unwrap_or_else(|_| scene.clone());
    let mut solver = Solver::new(Settings::default()).expect("default settings are valid");
    let solve = |solver: &mut Solver, a: f64| {
        solver
            .solve_request(&Request::new(&free).with_frozen_contact_reference(a))
            .ok()
            .filter(|s| s.converged())
            .map(|s| (elastocap_fe::report::report(&s), s))
    };
    let (label, fe) = match cp {
        Counterpart::Frozen(a) => (
            format!("the force-only family member at A = {a}"),
            solve(&mut solver, a).map(|x| x.0),
        ),
        Counterpart::Young(deg) => (
            format!("the free drop at Young angle {deg} deg (the bound reached)"),
            free.with(Parameter::YoungAngleDeg, deg)
                .ok()
                .and_then(|s| elastocap_fe::solve(&s).ok())
                .filter(|(s, _)| s.converged())
                .map(|x| x.1),
        ),
    };
    let Some(fe) = fe else {
        return fail(
            crate::output::INCONCLUSIVE,
            format!("verify: no verdict: the FE found no equilibrium as {label}"),
        );
    };
    let mut fe = fe;
    if let Counterpart::Young(deg) = cp {
        // the FE drop wets at gamma_sl' = gamma_sv - cos theta_b: back to
        // the scene's gamma_sl, H_T changes by (gamma_sl - gamma_sl') pi a^2
        let cos_y = scene.surface().map_or(0.0, |s| s.cos_young());
        let a = fe.contact_radius;
        fe.energy -= (cos_y - deg.to_radians().cos()) * std::f64::consts::PI * a * a;
    }
    let mut rows = compare(&fe, &sh);
    let mut by_energy = None;
    if let Counterpart::Frozen(a) = cp {
        let (f, e) = fe_force(scene, &fe);
        let c = sh.contact.expect("a pinned report has its contact fields");
        let sh_e = sh.error_of("pinning_force");
        let allowed = ESTIMATE_FACTOR * (e + if sh_e.is_finite() { sh_e } else { 0.0 })
            + 1e-8 * c.pinning_force.abs().max(1.0);
        rows.push(Row {
            quantity: "pinning_force",
            fe: f,
            shooting: c.pinning_force,
            difference: (f - c.pinning_force).abs(),
            allowed,
            fe_error_estimate: e,
            shooting_error_estimate: sh_e,
            pass: (f - c.pinning_force).abs() <= allowed && e.is_finite(),
        });
        let h = FORCE_STEP;
        if let (Some(hi), Some(lo)) = (solve(&mut solver, a + h), solve(&mut solver, a - h)) {
            by_energy = Some(
                -(hi.0.energy - lo.0.energy)
                    / (2.0 * h)
                    / (2.0 * std::f64::consts::PI * fe.contact_radius),
            );
        }
    }
    let all_pass = rows.iter().all(|r| r.pass);
    let outcome = if all_pass {
        Outcome::Agree
    } else {
        Outcome::QuantitiesDiffer
    };
    if json {
        let v = PinnedVerification {
            outcome,
            fe_counterpart: label,
            fe: &fe,
            shooting: &sh,
            comparison: &rows,
            fe_energy_derivative_force: by_energy,
            all_pass,
        };
        output::print(&output::json(&v));
    } else {
        output::println(&format!(
            "FE: {label}; shooting: contact_state = {}",
            sh.contact_state()
        ));
        crate::compare::print_rows(&rows);
        if let Some(f) = by_energy {
            output::println(&format!(
                "FE -(dH_T/dA) / (2 pi a) by a central difference (dA = {FORCE_STEP}): {f:.8} \
                 (the multiplier of A = A_pin per unit length)"
            ));
        }
        output::println(outcome.line());
    }
    ExitCode::from(outcome.code())
}
