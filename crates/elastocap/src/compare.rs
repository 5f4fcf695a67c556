//! `shoot` and `verify`: the shooting cross-check, and the FE and shooting
//! solutions side by side, judged against their own error estimates.

use std::process::ExitCode;

use elastocap_model::{Report, Scene};
use elastocap_shoot::{ShootError, ShootSettings};
use serde::Serialize;

use crate::output::{self, fail, BAD_INPUT, NO_EQUILIBRIUM};

/// One compared quantity.
#[derive(Debug, Serialize)]
pub struct Row {
    pub quantity: &'static str,
    pub fe: f64,
    pub shooting: f64,
    /// |fe - shooting| in the quantity's unit (degrees for angles)
    pub difference: f64,
    /// what the solvers' own error estimates allow: 3 (e_fe + e_shooting)
    /// plus a floor of 1e-8 max(1, |value|) (for quantities near zero)
    pub allowed: f64,
    pub fe_error_estimate: f64,
    pub shooting_error_estimate: f64,
    pub pass: bool,
}

/// Quantities compared by `verify`.
pub const COMPARED: [&str; 12] = [
    "theta_d_deg",
    "theta_wm_deg",
    "theta_dm_deg",
    "t_wm",
    "t_dm",
    "t_m",
    "contact_radius",
    "contact_reference",
    "apex_height",
    "apex_curvature",
    "pressure",
    "energy",
];

/// Safety factor on the error estimates.
pub const ESTIMATE_FACTOR: f64 = 3.0;

/// The FE report against the shooting report, quantity by quantity.
pub fn compare(fe: &Report, sh: &Report) -> Vec<Row> {
    COMPARED
        .iter()
        .map(|&q| {
            let (a, b) = (
                fe.quantity(q).unwrap_or(f64::NAN),
                sh.quantity(q).unwrap_or(f64::NAN),
            );
            let (ea, eb) = (fe.error_of(q), sh.error_of(q));
            let est = |e: f64| if e.is_finite() { e } else { 0.0 };
            let allowed = ESTIMATE_FACTOR * (est(ea) + est(eb)) + 1e-8 * b.abs().max(1.0);
            let difference = (a - b).abs();
            Row {
                quantity: q,
                fe: a,
                shooting: b,
                difference,
                allowed,
                fe_error_estimate: ea,
                shooting_error_estimate: eb,
                pass: difference <= allowed && ea.is_finite(),
            }
        })
        .collect()
}

/// The shooting solution (Appendix C).
pub fn shooting_report(scene: &Scene) -> Result<Report, ShootError> {
    elastocap_shoot::shoot(scene, &ShootSettings::default())
}

/// Exit code of a shooting failure: 2 for bad input, 1 otherwise.
fn shoot_code(e: &ShootError) -> u8 {
    if e.status().is_none() {
        BAD_INPUT
    } else {
        NO_EQUILIBRIUM
    }
}

/// `elastocap shoot`.
pub fn shoot(scene: &Scene, json: bool) -> ExitCode {
    match shooting_report(scene) {
        Ok(rep) => {
            if json {
                output::print(&output::json(&rep));
            } else {
                output::print(&rep.to_table());
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(shoot_code(&e), format!("shooting: {e}")),
    }
}

#[derive(Debug, Serialize)]
struct Verification<'a> {
    fe: &'a Report,
    shooting: &'a Report,
    comparison: Vec<Row>,
    fe_stretch_jump: f64,
    fe_force_balance_residual: f64,
    all_pass: bool,
}

/// `elastocap verify`: both solvers, every quantity judged against the
/// solvers' own error estimates; when neither finds an equilibrium, whether
/// they give the same physical reason.
pub fn verify(scene: &Scene, json: bool) -> ExitCode {
    let fe = elastocap_fe::solve(scene);
    let sh = shooting_report(scene);
    let (fe_sol, fe) = match fe {
        Ok(x) => x,
        Err(e) => return fail(NO_EQUILIBRIUM, format!("FE: {e}")),
    };
    if !fe_sol.converged() || sh.is_err() {
        let fe_line = if fe_sol.converged() {
            "an equilibrium".to_string()
        } else {
            crate::solve::why_not(&fe_sol, &fe)
        };
        let sh_line = match &sh {
            Ok(_) => "an equilibrium".to_string(),
            Err(e) => e.to_string(),
        };
        let same = match (&fe_sol.reason, sh.as_ref().err().and_then(|e| e.reason())) {
            (Some(a), Some(b)) => a.name() == b.name(),
            _ => false,
        };
        if json {
            output::print(&output::json(&serde_json::json!({
                "fe": fe_line,
                "shooting": sh_line,
                "fe_reason": fe_sol.reason,
                "shooting_reason": sh.as_ref().err().and_then(|e| e.reason()),
                "same_reason": same,
                "all_pass": false,
            })));
        } else {
            output::println(&format!("FE:       {fe_line}"));
            output::println(&format!("shooting: {sh_line}"));
            output::println(if same {
                "no equilibrium: both solvers give the same physical reason"
            } else {
                "THE SOLVERS DISAGREE on whether (or why) an equilibrium exists"
            });
        }
        return ExitCode::from(NO_EQUILIBRIUM);
    }
    let sh = sh.expect("checked");
    let rows = compare(&fe, &sh);
    let all_pass = rows.iter().all(|r| r.pass);
    if json {
        let v = Verification {
            fe: &fe,
            shooting: &sh,
            fe_stretch_jump: fe.stretch_jump,
            fe_force_balance_residual: fe.force_balance_residual,
            comparison: rows,
            all_pass,
        };
        output::print(&output::json(&v));
    } else {
        output::println(&format!(
            "{:<18} {:>20} {:>20} {:>11} {:>9} {:>9}  pass",
            "quantity", "FE", "shooting", "difference", "allowed", "FE error"
        ));
        for r in &rows {
            output::println(&format!(
                "{:<18} {:>20.12} {:>20.12} {:>11.2e} {:>9.1e} {:>9.1e}  {}",
                r.quantity,
                r.fe,
                r.shooting,
                r.difference,
                r.allowed,
                r.fe_error_estimate,
                if r.pass { "yes" } else { "NO" }
            ));
        }
        output::println(&format!(
            "(differences in the quantity's unit, degrees for angles; allowed = {ESTIMATE_FACTOR} x (FE + shooting error estimates) + 1e-8 max(1, |value|); FE at {} elements, {})",
            fe.elements.unwrap_or(0),
            fe.errors.as_ref().map_or("no estimate".to_string(), |e| e.method.clone())
        ));
        output::println(&format!(
            "FE stretch jump {:.2e}, FE (2.27) residual {:.2e}, FE KKT residual {:.2e}, stable {}",
            fe.stretch_jump, fe.force_balance_residual, fe.kkt_residual, fe.stable
        ));
        output::println(if all_pass {
            "all quantities agree within the error estimates"
        } else {
            "SOME QUANTITIES DISAGREE"
        });
    }
    if all_pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(NO_EQUILIBRIUM)
    }
}
