//! `shoot` and `verify`: the shooting cross-check, and the FE and shooting
//! solutions side by side, judged against their own error estimates.

use std::process::ExitCode;

use elastocap_fe::{Solution, SolveError};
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
    comparison: &'a [Row],
    fe_stretch_jump: f64,
    fe_force_balance_residual: f64,
    all_pass: bool,
}

/// Both solvers on one scene: what `verify` prints.
#[derive(Debug)]
pub struct Verified {
    pub fe_solution: Solution,
    pub fe: Report,
    pub shooting: Result<Report, ShootError>,
    /// the quantity-by-quantity comparison when both found an equilibrium
    pub comparison: Option<Vec<Row>>,
}

impl Verified {
    /// Every quantity agrees within the estimates (false without an equilibrium).
    pub fn all_pass(&self) -> bool {
        self.comparison
            .as_ref()
            .is_some_and(|rows| rows.iter().all(|r| r.pass))
    }

    /// Neither found an equilibrium, for the same physical reason.
    pub fn same_reason(&self) -> bool {
        match (
            &self.fe_solution.reason,
            self.shooting.as_ref().err().and_then(|e| e.reason()),
        ) {
            (Some(a), Some(b)) => a.name() == b.name(),
            _ => false,
        }
    }

    /// The FE's outcome in one line ("an equilibrium" or why not).
    pub fn fe_line(&self) -> String {
        if self.fe_solution.converged() {
            "an equilibrium".to_string()
        } else {
            crate::solve::why_not(&self.fe_solution, &self.fe)
        }
    }

    /// The shooting's outcome in one line.
    pub fn shooting_line(&self) -> String {
        match &self.shooting {
            Ok(_) => "an equilibrium".to_string(),
            Err(e) => e.to_string(),
        }
    }

    /// Both reports and the comparison, when both found an equilibrium
    /// (serialized in field order by `verify --json`).
    fn both(&self) -> Option<Verification<'_>> {
        match (&self.comparison, &self.shooting) {
            (Some(rows), Ok(sh)) => Some(Verification {
                fe: &self.fe,
                shooting: sh,
                fe_stretch_jump: self.fe.stretch_jump,
                fe_force_balance_residual: self.fe.force_balance_residual,
                comparison: rows,
                all_pass: self.all_pass(),
            }),
            _ => None,
        }
    }

    /// What `verify --json` prints.
    pub fn to_json(&self) -> serde_json::Value {
        match self.both() {
            Some(v) => serde_json::to_value(v).expect("serializes"),
            None => serde_json::json!({
                "fe": self.fe_line(),
                "shooting": self.shooting_line(),
                "fe_reason": self.fe_solution.reason,
                "shooting_reason": self.shooting.as_ref().err().and_then(|e| e.reason()),
                "same_reason": self.same_reason(),
                "all_pass": false,
            }),
        }
    }
}

/// Solve `scene` by the FE minimizer and by shooting and compare them.
pub fn verification(scene: &Scene) -> Result<Verified, SolveError> {
    let (fe_solution, fe) = elastocap_fe::solve(scene)?;
    let shooting = shooting_report(scene);
    let comparison = match &shooting {
        Ok(sh) if fe_solution.converged() => Some(compare(&fe, sh)),
        _ => None,
    };
    Ok(Verified {
        fe_solution,
        fe,
        shooting,
        comparison,
    })
}

/// `elastocap verify`: both solvers, every quantity judged against the
/// solvers' own error estimates; when neither finds an equilibrium, whether
/// they give the same physical reason.
pub fn verify(scene: &Scene, json: bool) -> ExitCode {
    let v = match verification(scene) {
        Ok(v) => v,
        Err(e) => return fail(NO_EQUILIBRIUM, format!("FE: {e}")),
    };
    let fe = &v.fe;
    let Some(rows) = &v.comparison else {
        if json {
            output::print(&output::json(&v.to_json()));
        } else {
            output::println(&format!("FE:       {}", v.fe_line()));
            output::println(&format!("shooting: {}", v.shooting_line()));
            output::println(if v.same_reason() {
                "no equilibrium: both solvers give the same physical reason"
            } else {
                "THE SOLVERS DISAGREE on whether (or why) an equilibrium exists"
            });
        }
        return ExitCode::from(NO_EQUILIBRIUM);
    };
    let all_pass = v.all_pass();
    if json {
        output::print(&output::json(&v.both()));
    } else {
        output::println(&format!(
            "{:<18} {:>20} {:>20} {:>11} {:>9} {:>9}  pass",
            "quantity", "FE", "shooting", "difference", "allowed", "FE error"
        ));
        for r in rows {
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
