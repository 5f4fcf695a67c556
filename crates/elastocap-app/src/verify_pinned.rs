//! `elastocap verify` of a scene with a needle's rim or a pinned line
//! (issue 20): the shooting's state against the FE's, compared as `verify`
//! compares any scene:
//! - a line that stays pinned (on a membrane or a rigid plane) is the FE's
//!   pinned solve of the scene itself (the constraint A = A_pin or a =
//!   a_pin, `elastocap_fe::pinning`); its pinning force (the KKT
//!   multiplier), signed stretch jump and drop area are compared too, and
//!   the FE's -(dH_T/dA) / (2 pi a) by a central difference of two more
//!   pinned solves is printed beside it (the multiplier's meaning);
//! - a line whose force passes a hysteresis bound is the FE's sliding
//!   state (held where its force is the bound's), its state compared too.
//!
//! - a needle's drop is the FE's pendent drop under a plate pinned at the
//!   rim (`elastocap_fe::needle`, lengths scaled into the FE's clamp).

use elastocap_fe::{Request, Settings, Solver};
use elastocap_model::{ContactState, Pin, Quantity, Report, Scene};
use serde::Serialize;

use crate::compare::{compare, Outcome, Row, ESTIMATE_FACTOR};
use crate::output::{self, AppError, CommandResult, Output};

/// The step in A (a on a plane) of the FE's central difference of H_T.
pub const FORCE_STEP: f64 = 1e-3;

/// The FE's counterpart of the shooting's state: the scene's own pinned
/// line (held, or sliding at the bound its force passed), at the pinned
/// coordinate A or a (`None`: a needle's rim, the FE's plate pinned
/// there); or why there is none.
fn counterpart(scene: &Scene) -> Result<Option<f64>, String> {
    match scene.pin() {
        Some(Pin::Reference(a) | Pin::Radius(a)) => Ok(Some(a)),
        Some(Pin::Rim) => Ok(None),
        None => Err("a free line".into()),
    }
}

/// The contact quantities compared beside [`compare`]'s (those both
/// reports have).
const CONTACT_COMPARED: [Quantity; 3] = [
    Quantity::PinningForce,
    Quantity::StretchJumpSigned,
    Quantity::DropArea,
];

/// A needle's quantities compared besides.
const NEEDLE_COMPARED: [Quantity; 2] = [Quantity::MaxVolume, Quantity::Worthington];

/// One row of a contact quantity.
fn contact_row(q: Quantity, fe: &Report, sh: &Report) -> Option<Row> {
    let (a, b) = (fe.value(q), sh.value(q));
    // (a quantity one of them does not report: the shooting's sliding
    // plane has no drop area)
    if a.is_nan() || b.is_nan() {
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
pub fn verify_pinned(scene: &Scene, json: bool) -> CommandResult {
    let sh = crate::compare::shooting_any(scene)
        .map_err(|e| AppError::Failed(format!("shooting: {e}")))?;
    let a = match counterpart(scene) {
        Ok(Some(a)) => a,
        Ok(None) => return verify_needle(scene, &sh, json),
        Err(what) => {
            return Err(AppError::BadInput(format!(
                "verify: no FE counterpart of {what}; allowed: a scene with a pinned line \
                 or a needle (docs/pinned.md)"
            )))
        }
    };
    let coordinate = if scene.is_rigid() { "a" } else { "A" };
    let mut solver = Solver::new(Settings::default()).expect("default settings are valid");
    // the scene pinned at x (its own mesh family: the default cap's)
    let solve = |solver: &mut Solver, x: f64| {
        let pinned = scene.with_pin(Some(x)).ok()?;
        solver
            .solve_request(&Request::new(&pinned))
            .ok()
            .filter(|s| s.converged())
            .map(|s| elastocap_fe::report::report(&s))
    };
    let label = format!("the FE's line pinned at {coordinate} = {a}");
    let Some(fe) = solve(&mut solver, a) else {
        return Err(AppError::NoVerdict(format!(
            "verify: no verdict: the FE found no equilibrium as {label}"
        )));
    };
    let label = format!("{label}, {}", fe.contact_state());
    let mut rows = compare(&fe, &sh);
    rows.extend(
        CONTACT_COMPARED
            .iter()
            .filter_map(|&q| contact_row(q, &fe, &sh)),
    );
    // the multiplier's meaning: -(dH_T/dx) / (2 pi a) of two more held lines
    let mut by_energy = None;
    if fe.contact_state() == ContactState::Pinned {
        let h = FORCE_STEP;
        if let (Some(hi), Some(lo)) = (solve(&mut solver, a + h), solve(&mut solver, a - h)) {
            let held = |r: &Report| r.contact_state() == ContactState::Pinned;
            if held(&hi) && held(&lo) {
                by_energy = Some(
                    -(hi.energy - lo.energy)
                        / (2.0 * h)
                        / (2.0 * std::f64::consts::PI * fe.contact_radius),
                );
            }
        }
    }
    let same_state = fe.contact_state() == sh.contact_state();
    let all_pass = same_state && rows.iter().all(|r| r.pass);
    let outcome = if all_pass {
        Outcome::Agree
    } else {
        Outcome::QuantitiesDiffer
    };
    let mut o = Output::new();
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
        o.push(&output::json(&v));
    } else {
        o.line(&format!(
            "FE: {label}; shooting: contact_state = {}{}",
            sh.contact_state(),
            if same_state {
                ""
            } else {
                " (the states differ)"
            }
        ));
        crate::compare::print_rows(&mut o, &rows);
        if let Some(f) = by_energy {
            o.line(&format!(
                "FE -(dH_T/dA) / (2 pi a) by a central difference (dA = {FORCE_STEP}): {f:.8} \
                 (the multiplier of A = A_pin per unit length)"
            ));
        }
        o.line(outcome.line());
    }
    Ok(o.with_exit(outcome.exit()))
}

/// `verify` of a needle scene: the FE's plate pinned at the rim
/// (`elastocap_fe::needle`) against the shooting's needle.
fn verify_needle(scene: &Scene, sh: &Report, json: bool) -> CommandResult {
    let mut solver = Solver::new(Settings::default()).expect("default settings are valid");
    let fe = match elastocap_fe::needle::solve(&mut solver, scene) {
        Ok((s, r)) if s.converged() => r,
        _ => {
            return Err(AppError::NoVerdict(
                "verify: no verdict: the FE found no equilibrium of the needle's drop".into(),
            ))
        }
    };
    let mut rows = compare(&fe, sh);
    rows.extend(
        CONTACT_COMPARED
            .iter()
            .chain(&NEEDLE_COMPARED)
            .filter_map(|&q| contact_row(q, &fe, sh)),
    );
    let all_pass = rows.iter().all(|r| r.pass);
    let outcome = if all_pass {
        Outcome::Agree
    } else {
        Outcome::QuantitiesDiffer
    };
    let label = "the FE's plate pinned at the rim (lengths scaled into its clamp)".to_string();
    let mut o = Output::new();
    if json {
        let v = PinnedVerification {
            outcome,
            fe_counterpart: label,
            fe: &fe,
            shooting: sh,
            comparison: &rows,
            fe_energy_derivative_force: None,
            all_pass,
        };
        o.push(&output::json(&v));
    } else {
        o.line(&format!("FE: {label}; shooting: the needle's drop"));
        crate::compare::print_rows(&mut o, &rows);
        o.line(outcome.line());
    }
    Ok(o.with_exit(outcome.exit()))
}
