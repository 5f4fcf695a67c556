//! `elastocap verify` of a scene with a needle's rim or a pinned line
//! (issue 20): the shooting's state against the FE's, compared as `verify`
//! compares any scene:
//! - a line that stays pinned (on a membrane or a rigid plane) is the FE's
//!   pinned solve of the scene itself (the constraint A = A_pin or a =
//!   a_pin, `elastocap_fe::pinning`); its pinning force (the KKT
//!   multiplier), signed stretch jump and drop area are compared too, and
//!   the FE's -(dH_T/dA) / (2 pi a) by a central difference of two more
//!   pinned solves is printed beside it (the multiplier's meaning);
//! - a line sliding on a rigid plane is the free drop whose Young angle is
//!   the bound reached.
//!
//! A needle's rim or a line sliding on a membrane have no FE counterpart
//! yet: refused (one line, exit 2) naming `shoot`, as `verify` refuses
//! scenes the shooting does not solve.

use std::process::ExitCode;

use elastocap_fe::{Request, Settings, Solver};
use elastocap_model::{ContactState, Parameter, Pin, Report, Scene};
use serde::Serialize;

use crate::compare::{compare, Outcome, Row, ESTIMATE_FACTOR};
use crate::output::{self, fail, BAD_INPUT, NO_EQUILIBRIUM};

/// The step in A (a on a plane) of the FE's central difference of H_T.
pub const FORCE_STEP: f64 = 1e-3;

/// The FE state that is the shooting's, or why there is none.
enum Counterpart {
    /// the FE's pinned solve at A_pin or a_pin
    Pinned(f64),
    /// the free drop at Young angle `deg` (the line sliding on a plane)
    Young(f64),
}

fn counterpart(scene: &Scene, sh: &Report) -> Result<Counterpart, String> {
    let state = sh.contact_state();
    match (scene.pin(), state) {
        (Some(Pin::Reference(a) | Pin::Radius(a)), ContactState::Pinned) => {
            Ok(Counterpart::Pinned(a))
        }
        (Some(Pin::Radius(_)), ContactState::Receding | ContactState::Advancing) => scene
            .hysteresis()
            .and_then(|h| h.bound_angle_deg(state))
            .map(Counterpart::Young)
            .ok_or_else(|| "the line's bound angle is missing".into()),
        (Some(Pin::Rim), _) => Err("a needle's rim".into()),
        (Some(Pin::Radius(_)), s) => Err(format!("a line {s} on a rigid plane")),
        (Some(Pin::Reference(_)), s) => Err(format!("a line {s} on a membrane")),
        (None, _) => Err("a free line".into()),
    }
}

/// The contact quantities compared beside [`compare`]'s (those both
/// reports have).
const CONTACT_COMPARED: [&str; 3] = ["pinning_force", "stretch_jump_signed", "drop_area"];

/// One row of a contact quantity.
fn contact_row(q: &'static str, fe: &Report, sh: &Report) -> Option<Row> {
    let (a, b) = (fe.quantity(q)?, sh.quantity(q)?);
    if a.is_nan() && b.is_nan() {
        return None;
    }
    let est = |e: f64| if e.is_finite() { e } else { 0.0 };
    let (ea, eb) = (fe.error_of(q), sh.error_of(q));
    let allowed = ESTIMATE_FACTOR * (est(ea) + est(eb)) + 1e-8 * b.abs().max(1.0);
    Some(Row {
        quantity: q,
        fe: a,
        shooting: b,
        difference: (a - b).abs(),
        allowed,
        fe_error_estimate: ea,
        shooting_error_estimate: eb,
        pass: (a - b).abs() <= allowed && ea.is_finite(),
    })
}

#[derive(Serialize)]
struct PinnedVerification<'a> {
    outcome: Outcome,
    /// what the FE solved: the scene's pinned line or the free drop at the bound angle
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
                    "verify: no FE counterpart of {what} yet (the finite elements hold a pinned \
                     line, but have no needle rim and no line sliding on a membrane); allowed: \
                     `elastocap shoot SCENE` or `elastocap solve SCENE` (the shooting's result \
                     with its error estimates; docs/pinned.md)"
                ),
            )
        }
    };
    let free = scene.with_pin(None).unwrap_or_else(|_| scene.clone());
    let mut solver = Solver::new(Settings::default()).expect("default settings are valid");
    // the scene pinned at x (its own mesh family: the default cap's)
    let solve = |solver: &mut Solver, x: f64| {
        let pinned = scene.with_pin(Some(x)).ok()?;
        solver
            .solve_request(&Request::new(&pinned))
            .ok()
            .filter(|s| s.converged())
            .map(|s| (elastocap_fe::report::report(&s), s))
    };
    let (label, fe) = match cp {
        Counterpart::Pinned(a) => (
            format!("the FE's pinned line at {} = {a}", scene.pin().map_or("A", |p| {
                if matches!(p, Pin::Radius(_)) { "a" } else { "A" }
            })),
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
    if let Counterpart::Pinned(a) = cp {
        rows.extend(CONTACT_COMPARED.iter().filter_map(|q| contact_row(q, &fe, &sh)));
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
