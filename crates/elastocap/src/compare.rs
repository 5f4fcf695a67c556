//! `shoot` and `verify`: the shooting cross-check, and the FE and shooting
//! solutions side by side, judged against their own error estimates.

use std::process::ExitCode;

use elastocap_fe::{Solution, SolveError};
use elastocap_model::{Material, Report, Scene};
use elastocap_shoot::general::{GeneralReport, GeneralSettings};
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
    // a rigid substrate has no membrane quantities (NaN in both reports)
    let rigid = fe.pretension.is_nan();
    COMPARED
        .iter()
        .filter(|q| !(rigid && elastocap_model::report::MEMBRANE_QUANTITIES.contains(q)))
        .map(|&q| {
            row(
                q,
                fe.quantity(q).unwrap_or(f64::NAN),
                sh.quantity(q).unwrap_or(f64::NAN),
                fe.error_of(q),
                sh.error_of(q),
            )
        })
        .collect()
}

/// Quantities compared against the general-membrane shooting (FE report
/// name, `GeneralReport` name): the meridional total tensions T_s stand for
/// t_wm, t_dm.
pub const COMPARED_GENERAL: [(&str, &str); 13] = [
    ("theta_d_deg", "theta_d_deg"),
    ("theta_wm_deg", "theta_wm_deg"),
    ("theta_dm_deg", "theta_dm_deg"),
    ("t_wm", "t_s_wet"),
    ("t_dm", "t_s_dry"),
    ("contact_radius", "contact_radius"),
    ("contact_reference", "contact_reference"),
    ("apex_height", "apex_height"),
    ("apex_curvature", "apex_curvature"),
    ("pressure", "pressure"),
    ("energy", "energy"),
    ("stretch_s_wet", "stretch_s_wet"),
    ("stretch_s_dry", "stretch_s_dry"),
];

/// One row from two values and their error estimates.
fn row(quantity: &'static str, a: f64, b: f64, ea: f64, eb: f64) -> Row {
    let est = |e: f64| if e.is_finite() { e } else { 0.0 };
    let allowed = ESTIMATE_FACTOR * (est(ea) + est(eb)) + 1e-8 * b.abs().max(1.0);
    let difference = (a - b).abs();
    Row {
        quantity,
        fe: a,
        shooting: b,
        difference,
        allowed,
        fe_error_estimate: ea,
        shooting_error_estimate: eb,
        pass: difference <= allowed && ea.is_finite(),
    }
}

/// The FE report against the general-membrane shooting, with or without
/// gravity (issue 11, check (e)).
pub fn compare_general(fe: &Report, g: &GeneralReport) -> Vec<Row> {
    COMPARED_GENERAL
        .iter()
        .map(|&(q, gq)| {
            row(
                q,
                fe.quantity(q).unwrap_or(f64::NAN),
                g.quantity(gq).unwrap_or(f64::NAN),
                fe.error_of(q),
                g.error_of(gq),
            )
        })
        .collect()
}

/// The scene's membrane is one the shooting of Appendix C does not
/// describe (T_s != T_phi, or a swollen wet part) but the general-membrane
/// shooting of (2.3) does: `Some(result)` of that shooting (at zero gravity
/// `general::zero_gravity`, else `general::with_gravity`, continued in
/// omega2 from it), `None` for every other scene.
pub fn general_reference(scene: &Scene) -> Option<Result<GeneralReport, ShootError>> {
    if !general_reference_needed(scene) {
        return None;
    }
    let m = scene.membrane()?;
    let (wet, dry, st) = (m.wet_law(), m.law(), GeneralSettings::default());
    let (kind, v, gsv, gsl) = (
        scene.kind(),
        scene.volume(),
        scene.gamma_sv(),
        scene.gamma_sl(),
    );
    Some(match scene.omega2() {
        None => elastocap_shoot::general::zero_gravity(kind, v, gsv, gsl, &wet, &dry, &st),
        Some(w) => elastocap_shoot::general::with_gravity(kind, v, w, gsv, gsl, &wet, &dry, &st),
    })
}

/// Whether `scene`'s membrane is one only the general-membrane shooting
/// describes (T_s != T_phi, or a swollen wet part).
pub fn general_reference_needed(scene: &Scene) -> bool {
    scene
        .membrane()
        .is_some_and(|m| m.swollen() || !matches!(m.material(), Material::I2 { .. }))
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
        same_reason(&self.fe_solution, &self.shooting)
    }

    /// The FE's outcome in one line ("an equilibrium" or why not).
    pub fn fe_line(&self) -> String {
        fe_outcome(&self.fe_solution, &self.fe)
    }

    /// The shooting's outcome in one line.
    pub fn shooting_line(&self) -> String {
        shooting_outcome(&self.shooting)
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
    if let Some(general) = general_reference(scene) {
        return verify_general(scene, general, json);
    }
    let v = match verification(scene) {
        Ok(v) => v,
        Err(e) => return fail(NO_EQUILIBRIUM, format!("FE: {e}")),
    };
    // a scene the shooting refuses: nothing to compare against, not a
    // disagreement
    if let Err(e) = &v.shooting {
        if e.status().is_none() {
            return fail(
                BAD_INPUT,
                format!(
                    "verify: no shooting cross-check for this scene ({e}); `elastocap solve` gives the FE result with its error estimates"
                ),
            );
        }
    }
    let fe = &v.fe;
    let Some(rows) = &v.comparison else {
        if json {
            output::print(&output::json(&v.to_json()));
        } else {
            print_no_equilibrium(
                "shooting",
                &v.fe_line(),
                &v.shooting_line(),
                v.same_reason(),
            );
        }
        return ExitCode::from(NO_EQUILIBRIUM);
    };
    let all_pass = v.all_pass();
    if json {
        output::print(&output::json(&v.both()));
    } else {
        print_rows(rows);
        print_allowed(fe, "");
        output::println(&format!(
            "{}FE (2.27) residual {:.2e}, FE KKT residual {:.2e}, stable {}",
            // a rigid substrate has no membrane stretch
            if fe.stretch_jump.is_nan() {
                String::new()
            } else {
                format!("FE stretch jump {:.2e}, ", fe.stretch_jump)
            },
            fe.force_balance_residual,
            fe.kkt_residual,
            fe.stable
        ));
    }
    verdict(all_pass, json)
}

/// The FE's outcome in one line ("an equilibrium" or why not).
fn fe_outcome(sol: &Solution, rep: &Report) -> String {
    if sol.converged() {
        "an equilibrium".to_string()
    } else {
        crate::solve::why_not(sol, rep)
    }
}

/// A shooting outcome in one line ("an equilibrium" or why not).
fn shooting_outcome<T>(sh: &Result<T, ShootError>) -> String {
    match sh {
        Ok(_) => "an equilibrium".to_string(),
        Err(e) => e.to_string(),
    }
}

/// Neither solver found an equilibrium, for the same physical reason.
fn same_reason<T>(fe: &Solution, sh: &Result<T, ShootError>) -> bool {
    match (&fe.reason, sh.as_ref().err().and_then(|e| e.reason())) {
        (Some(a), Some(b)) => a.name() == b.name(),
        _ => false,
    }
}

/// `verify` without an equilibrium: both outcomes, aligned after their
/// labels, and whether the physical reasons agree.
fn print_no_equilibrium(shooting_label: &str, fe_line: &str, sh_line: &str, same: bool) {
    let w = shooting_label.len() + 2;
    output::println(&format!("{:<w$}{fe_line}", "FE:"));
    output::println(&format!("{:<w$}{sh_line}", format!("{shooting_label}:")));
    output::println(if same {
        "no equilibrium: both solvers give the same physical reason"
    } else {
        "THE SOLVERS DISAGREE on whether (or why) an equilibrium exists"
    });
}

/// The last line of `verify` (text) and its exit code.
fn verdict(all_pass: bool, json: bool) -> ExitCode {
    if !json {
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

/// What the comparison table's `allowed` column means, and the FE mesh.
fn print_allowed(fe: &Report, extra: &str) {
    output::println(&format!(
        "(differences in the quantity's unit, degrees for angles; allowed = {ESTIMATE_FACTOR} x (FE + shooting error estimates) + 1e-8 max(1, |value|); FE at {} elements, {}{extra})",
        fe.elements.unwrap_or(0),
        fe.errors.as_ref().map_or("no estimate".to_string(), |e| e.method.clone())
    ));
}

/// The comparison table of `verify`.
fn print_rows(rows: &[Row]) {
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
}

#[derive(Debug, Serialize)]
struct GeneralVerification<'a> {
    fe: &'a Report,
    /// the general-membrane shooting's numbers (its report is not a `Report`)
    shooting_method: &'static str,
    shooting_omega2: f64,
    comparison: Vec<Row>,
    fe_contact_residual: f64,
    shooting_contact_residual: f64,
    all_pass: bool,
}

/// `verify` of a general (or swollen) membrane: the FE against the
/// shooting of the membrane equations (2.3) with the same laws and gravity
/// (`elastocap_shoot::general`), quantity by quantity.
fn verify_general(
    scene: &Scene,
    general: Result<GeneralReport, ShootError>,
    json: bool,
) -> ExitCode {
    let (fe_sol, fe) = match elastocap_fe::solve(scene) {
        Ok(x) => x,
        Err(e) => return fail(NO_EQUILIBRIUM, format!("FE: {e}")),
    };
    let g = match (fe_sol.converged(), general) {
        (true, Ok(g)) => g,
        (_, general) => {
            let fe_line = fe_outcome(&fe_sol, &fe);
            let sh_line = shooting_outcome(&general);
            let same = same_reason(&fe_sol, &general);
            if json {
                output::print(&output::json(&serde_json::json!({
                    "fe": fe_line,
                    "shooting": sh_line,
                    "same_reason": same,
                    "all_pass": false,
                })));
            } else {
                print_no_equilibrium("general-membrane shooting", &fe_line, &sh_line, same);
            }
            return ExitCode::from(NO_EQUILIBRIUM);
        }
    };
    let rows = compare_general(&fe, &g);
    let all_pass = rows.iter().all(|r| r.pass);
    if json {
        output::print(&output::json(&GeneralVerification {
            fe: &fe,
            shooting_method: if g.omega2 == 0.0 {
                "general-membrane shooting at zero gravity, (2.3) with (5.9)"
            } else {
                "general-membrane shooting with gravity, (2.3) with the hydrostatic load and (5.9), continued in omega2 from zero gravity"
            },
            shooting_omega2: g.omega2,
            fe_contact_residual: fe.contact_residual,
            shooting_contact_residual: g.contact_invariant_residual,
            comparison: rows,
            all_pass,
        }));
    } else {
        output::println(&if g.omega2 == 0.0 {
            "shooting: the general-membrane equations (2.3) at zero gravity, the same wet and dry laws"
                .to_string()
        } else {
            format!(
                "shooting: the general-membrane equations (2.3) with gravity omega2 = {}, the same wet and dry laws",
                g.omega2
            )
        });
        print_rows(&rows);
        print_allowed(
            &fe,
            "; t_wm, t_dm against the meridional total tensions T_s",
        );
        output::println(&format!(
            "FE (5.9) residual {:.2e}, shooting (5.9) residual {:.2e}, FE stretch jump {:.2e}, shooting stretch jump {:.2e}",
            fe.contact_residual, g.contact_invariant_residual, fe.stretch_jump, g.stretch_jump
        ));
    }
    verdict(all_pass, json)
}
