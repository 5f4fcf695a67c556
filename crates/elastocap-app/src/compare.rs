//! `shoot` and `verify`: the shooting cross-check, and the FE and shooting
//! solutions side by side, judged against their own error estimates.

use elastocap_fe::{Solution, SolveError};
use elastocap_model::{Material, Quantity, Report, Scene};
use elastocap_shoot::general::{GeneralQuantity, GeneralReport, GeneralSettings};
use elastocap_shoot::{ShootError, ShootSettings};
use serde::Serialize;

use crate::output::{self, AppError, CommandResult, Exit, Output};

/// One compared quantity.
#[derive(Debug, Serialize)]
pub struct Row {
    /// the quantity
    pub quantity: Quantity,
    /// the FE's value
    pub fe: f64,
    /// the shooting's value
    pub shooting: f64,
    /// |fe - shooting| in the quantity's unit (degrees for angles)
    pub difference: f64,
    /// what the solvers' own error estimates allow: 3 (e_fe + e_shooting)
    /// plus a floor of 1e-8 max(1, |value|) (for quantities near zero)
    pub allowed: f64,
    /// the FE's own error estimate
    pub fe_error_estimate: f64,
    /// the shooting's own error estimate
    pub shooting_error_estimate: f64,
    /// the difference is within `allowed`
    pub pass: bool,
}

/// Quantities compared by `verify`: those with an estimate but the
/// stretches (compared against the general-membrane shooting only).
pub fn compared() -> impl Iterator<Item = Quantity> {
    Quantity::ESTIMATED
        .into_iter()
        .filter(|q| !matches!(q, Quantity::StretchSWet | Quantity::StretchSDry))
}

/// Safety factor on the error estimates.
pub const ESTIMATE_FACTOR: f64 = 3.0;

/// The FE report against the shooting report, quantity by quantity.
pub fn compare(fe: &Report, sh: &Report) -> Vec<Row> {
    // a rigid substrate has no membrane quantities (NaN in both reports)
    let rigid = fe.pretension.is_nan();
    compared()
        .filter(|q| !(rigid && q.membrane_only()))
        .map(|q| row(q, fe.value(q), sh.value(q), fe.error_of(q), sh.error_of(q)))
        .collect()
}

/// Quantities compared against the general-membrane shooting: those with
/// an estimate but T^m (the general membrane's T_s^m and T_phi^m differ);
/// the meridional total tensions T_s stand for t_wm, t_dm
/// ([`GeneralReport::value`]).
pub fn compared_general() -> impl Iterator<Item = Quantity> {
    Quantity::ESTIMATED
        .into_iter()
        .filter(|&q| q != Quantity::TM)
}

/// One row from two values and their error estimates.
fn row(quantity: Quantity, a: f64, b: f64, ea: f64, eb: f64) -> Row {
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
    compared_general()
        .map(|q| row(q, fe.value(q), g.value(q), fe.error_of(q), g.error_of(q)))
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

/// Exit class of a shooting failure: bad input, or no equilibrium.
pub fn shoot_exit(e: &ShootError) -> Exit {
    if e.status().is_none() {
        Exit::BadInput
    } else {
        Exit::NoEquilibrium
    }
}

/// The shooting of any scene as a [`Report`]: Appendix C for a uniform
/// (I2) tension, the general-membrane shooting of (2.3) otherwise (as
/// `verify` uses).
pub fn shooting_any(scene: &Scene) -> Result<Report, ShootError> {
    match general_reference(scene) {
        Some(g) => g.map(|g| general_as_report(scene, &g)),
        None => shooting_report(scene),
    }
}

/// A report with no state: the scene's identity, how the solve ended and
/// why, every quantity NaN (JSON `null`): the shape `solve --json` prints.
pub fn unsolved_report(
    method: &str,
    scene: &Scene,
    status: elastocap_model::Status,
    reason: Option<elastocap_model::NoEquilibrium>,
) -> Report {
    let nan = f64::NAN;
    Report {
        method: method.into(),
        status,
        reason,
        checks_failed: Vec::new(),
        not_resolved: None,
        kind: scene.kind().name().into(),
        volume: scene.volume(),
        pretension: scene.pretension(),
        theta_d_deg: nan,
        theta_wm_deg: nan,
        theta_dm_deg: nan,
        t_wm: nan,
        t_dm: nan,
        t_m: nan,
        contact_radius: nan,
        contact_reference: nan,
        apex_height: nan,
        apex_curvature: nan,
        pressure: nan,
        energy: nan,
        stretch_s_wet: nan,
        stretch_s_dry: nan,
        stretch_jump: nan,
        force_balance_residual: nan,
        tm_variation: nan,
        pretension_residual: nan,
        lambda0: scene.pre_stretch(),
        contact_line: None,
        contact_residual: nan,
        meridional_residual: nan,
        newton_iterations: 0,
        kkt_residual: nan,
        stable: false,
        kkt_negative_eigenvalues: None,
        elements: None,
        effects: scene.effects(),
        errors: None,
        solve_ms: 0.0,
        extrapolated: false,
        contact: None,
    }
}

/// The report of a shooting that returned no state (`None`: bad input,
/// nothing was solved).
pub fn shooting_refusal(scene: &Scene, e: &ShootError) -> Option<Report> {
    let status = e.status()?;
    let mut rep = unsolved_report(
        if general_reference(scene).is_some() {
            GENERAL_METHOD
        } else {
            "shooting"
        },
        scene,
        status,
        e.reason().cloned(),
    );
    if let ShootError::Rejected { checks } = e {
        rep.checks_failed = checks.clone();
    }
    Some(rep)
}

/// `method` of a report from the general-membrane shooting.
pub const GENERAL_METHOD: &str = "general-membrane shooting";

/// The general-membrane shooting's numbers as a [`Report`]: the
/// meridional total tensions T_s for t_wm and t_dm, the mean of the two
/// sides' T_s^m for t_m (as the FE reports it), both sides of the contact
/// line in `contact_line`, and (5.9)'s residual in `contact_residual`.
pub fn general_as_report(scene: &Scene, g: &GeneralReport) -> Report {
    let nan = f64::NAN;
    let side = |wet: bool| elastocap_model::report::MembraneSide {
        stretch_s: if wet {
            g.stretch_s_wet
        } else {
            g.stretch_s_dry
        },
        stretch_phi: g.stretch_phi,
        stretch_s_total: scene.pre_stretch().map(|l| {
            l * if wet {
                g.stretch_s_wet
            } else {
                g.stretch_s_dry
            }
        }),
        stretch_phi_total: scene.pre_stretch().map(|l| l * g.stretch_phi),
        t_s_m: if wet { g.t_s_m_wet } else { g.t_s_m_dry },
        t_phi_m: if wet { g.t_phi_m_wet } else { g.t_phi_m_dry },
        t_s: if wet { g.t_s_wet } else { g.t_s_dry },
        t_phi: if wet { g.t_phi_wet } else { g.t_phi_dry },
    };
    let errors = g.errors.as_ref().map(|e| {
        let mut estimates = std::collections::BTreeMap::new();
        for q in compared_general() {
            let x = GeneralQuantity::counterpart(q).and_then(|g| e.estimates.get(g.name()));
            if let Some(&x) = x {
                estimates.insert(q.to_string(), x);
            }
        }
        let t_m = 0.5 * (g.error(GeneralQuantity::TSMWet) + g.error(GeneralQuantity::TSMDry));
        estimates.insert(Quantity::TM.to_string(), t_m);
        elastocap_model::Errors {
            estimates,
            ..e.clone()
        }
    });
    Report {
        method: GENERAL_METHOD.into(),
        status: elastocap_model::Status::Converged,
        reason: None,
        checks_failed: Vec::new(),
        not_resolved: None,
        kind: scene.kind().name().into(),
        volume: g.volume,
        pretension: g.pretension,
        theta_d_deg: g.theta_d_deg,
        theta_wm_deg: g.theta_wm_deg,
        theta_dm_deg: g.theta_dm_deg,
        t_wm: g.t_s_wet,
        t_dm: g.t_s_dry,
        t_m: 0.5 * (g.t_s_m_wet + g.t_s_m_dry),
        contact_radius: g.contact_radius,
        contact_reference: g.contact_reference,
        apex_height: g.apex_height,
        apex_curvature: g.apex_curvature,
        pressure: g.pressure,
        energy: g.energy,
        stretch_s_wet: g.stretch_s_wet,
        stretch_s_dry: g.stretch_s_dry,
        stretch_jump: g.stretch_jump,
        force_balance_residual: g.force_balance_residual,
        // I2-only checks
        tm_variation: nan,
        pretension_residual: nan,
        lambda0: scene.pre_stretch(),
        contact_line: Some(elastocap_model::report::ContactLine {
            wet: side(true),
            dry: side(false),
        }),
        contact_residual: g.contact_invariant_residual,
        meridional_residual: nan,
        newton_iterations: g.newton_iterations,
        kkt_residual: g.shooting_residual,
        // the branch from the zero-gravity drop, ended at its first fold
        // in omega2 (with_gravity.rs), as Appendix C's shooting is
        stable: true,
        kkt_negative_eigenvalues: None,
        elements: None,
        effects: scene.effects(),
        errors,
        solve_ms: g.solve_ms,
        extrapolated: false,
        contact: None,
    }
}

/// `elastocap shoot`: every scene with a membrane law the shooting
/// describes (Appendix C for I2, the general-membrane equations (2.3)
/// otherwise). A refusal prints, with `--json`, the shape of `solve --json`:
/// the status, the typed reason and `null` quantities.
pub fn shoot(
    scene: &Scene,
    json: bool,
    units: Option<&elastocap_model::units::Conversion>,
) -> Output {
    let mut o = Output::new();
    match shooting_any(scene) {
        Ok(rep) => {
            if json {
                match units {
                    None => o.push(&output::json(&rep)),
                    Some(c) => {
                        let mut v = serde_json::to_value(&rep).expect("report serializes");
                        v["units"] = serde_json::to_value(c).expect("serializes");
                        v["si"] = serde_json::to_value(c.units.si(&rep)).expect("serializes");
                        o.push(&output::json(&v));
                    }
                }
            } else {
                if let Some(c) = units {
                    o.push(&c.to_table());
                }
                o.push(&rep.to_table());
                if let Some(c) = units {
                    o.push(&c.units.si(&rep).to_table());
                }
            }
            o
        }
        Err(e) => {
            if json {
                if let Some(rep) = shooting_refusal(scene, &e) {
                    o.push(&output::json(&rep));
                }
            }
            o.ended(shoot_exit(&e), format!("shooting: {e}"))
        }
    }
}

/// How one solver's attempt ended, as `verify` judges it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ended {
    Equilibrium,
    /// no equilibrium, for a typed physical reason
    NoEquilibrium,
    /// the iteration or time budget ran out
    OutOfBudget,
    /// neither an equilibrium nor a physical reason (stalled, rejected, ...)
    Failed,
    /// an equilibrium of the FE's mesh that the mesh does not resolve
    NotResolved,
}

fn fe_ended(sol: &Solution) -> Ended {
    if sol.converged() {
        Ended::Equilibrium
    } else if sol.status() == elastocap_model::Status::NotResolved {
        Ended::NotResolved
    } else if sol.status() == elastocap_model::Status::NoEquilibrium
        && sol.outcome().reason().is_some()
    {
        Ended::NoEquilibrium
    } else if sol.status().budget_spent() {
        Ended::OutOfBudget
    } else {
        Ended::Failed
    }
}

fn shooting_ended<T>(sh: &Result<T, ShootError>) -> Ended {
    match sh {
        Ok(_) => Ended::Equilibrium,
        Err(e) if e.reason().is_some() => Ended::NoEquilibrium,
        Err(e) if e.budget_spent() => Ended::OutOfBudget,
        Err(_) => Ended::Failed,
    }
}

/// What `verify` concludes (the JSON `outcome`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// both found an equilibrium; every quantity agrees within the estimates (exit 0)
    Agree,
    /// both found an equilibrium; some quantity differs beyond them (exit 1)
    QuantitiesDiffer,
    /// neither found an equilibrium, for the same physical reason (exit 1)
    SameReason,
    /// they disagree on whether, or why, an equilibrium exists (exit 1)
    Disagree,
    /// both ran out of their budget (`[solver]` max_iterations or
    /// time_limit_s): no verdict (exit 3)
    BothOutOfBudget,
    /// neither reached an equilibrium or a physical reason for none (out
    /// of budget, stalled, rejected): no verdict (exit 3)
    BothFailed,
    /// the FE failed so (the shooting did not): nothing to compare against (exit 3)
    FeFailed,
    /// the FE's state is not resolved by its mesh: its numbers carry no
    /// trusted estimate to compare within (exit 3)
    FeNotResolved,
    /// the shooting failed so (the FE did not): nothing to compare against (exit 3)
    ShootingFailed,
}

impl Outcome {
    /// The outcome of two attempts (`all_pass` when both found an equilibrium).
    fn of(fe: Ended, sh: Ended, same_reason: bool, all_pass: bool) -> Outcome {
        use Ended::*;
        let failed = |e| matches!(e, OutOfBudget | Failed);
        match (fe, sh) {
            (Equilibrium, Equilibrium) if all_pass => Outcome::Agree,
            (Equilibrium, Equilibrium) => Outcome::QuantitiesDiffer,
            (NoEquilibrium, NoEquilibrium) if same_reason => Outcome::SameReason,
            (OutOfBudget, OutOfBudget) => Outcome::BothOutOfBudget,
            (NotResolved, _) => Outcome::FeNotResolved,
            (a, b) if failed(a) && failed(b) => Outcome::BothFailed,
            (a, _) if failed(a) => Outcome::FeFailed,
            (_, b) if failed(b) => Outcome::ShootingFailed,
            _ => Outcome::Disagree,
        }
    }

    /// The exit class: success (agree), no equilibrium (a verdict
    /// against), inconclusive (no verdict).
    pub fn exit(self) -> Exit {
        match self {
            Outcome::Agree => Exit::Success,
            Outcome::QuantitiesDiffer | Outcome::SameReason | Outcome::Disagree => {
                Exit::NoEquilibrium
            }
            _ => Exit::Inconclusive,
        }
    }

    /// The exit code: 0 agree, 1 a verdict against, 3 no verdict.
    pub fn code(self) -> u8 {
        self.exit().code()
    }

    /// The last line of `verify`'s text output.
    pub fn line(self) -> &'static str {
        match self {
            Outcome::Agree => "all quantities agree within the error estimates",
            Outcome::QuantitiesDiffer => "SOME QUANTITIES DISAGREE",
            Outcome::SameReason => "no equilibrium: both solvers give the same physical reason",
            Outcome::Disagree => "THE SOLVERS DISAGREE on whether (or why) an equilibrium exists",
            Outcome::BothOutOfBudget => {
                "no verdict: both solvers ran out of budget before an answer; raise [solver] \
                 max_iterations (or time_limit_s) and verify again"
            }
            Outcome::BothFailed => {
                "no verdict: both solvers failed (neither reached an equilibrium nor a \
                 physical reason for none)"
            }
            Outcome::FeFailed => {
                "no verdict: the FE failed (no equilibrium and no physical reason), so there \
                 is nothing to compare the shooting against"
            }
            Outcome::FeNotResolved => {
                "no verdict: the FE's state is not resolved by its mesh (its estimates are not \
                 trusted); give more elements (--elements N or [mesh] elements), or none (a \
                 plain solve refines until resolved)"
            }
            Outcome::ShootingFailed => {
                "no verdict: the shooting failed (no equilibrium and no physical reason), so \
                 there is nothing to compare the FE against"
            }
        }
    }
}

#[derive(Debug, Serialize)]
struct Verification<'a> {
    outcome: Outcome,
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
    /// the FE solve
    pub fe_solution: Solution,
    /// the FE's report
    pub fe: Report,
    /// the shooting's report, or why it has none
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

    /// What the comparison concludes.
    pub fn outcome(&self) -> Outcome {
        Outcome::of(
            fe_ended(&self.fe_solution),
            shooting_ended(&self.shooting),
            self.same_reason(),
            self.all_pass(),
        )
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
                outcome: self.outcome(),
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
                "outcome": self.outcome(),
                "fe": self.fe_line(),
                "shooting": self.shooting_line(),
                "fe_reason": self.fe_solution.outcome().reason(),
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
pub fn verify(scene: &Scene, json: bool) -> CommandResult {
    if let Some(general) = general_reference(scene) {
        return verify_general(scene, general, json);
    }
    let v = verification(scene).map_err(|e| AppError::Failed(format!("FE: {e}")))?;
    // a scene the shooting refuses: nothing to compare against, not a
    // disagreement
    if let Err(e) = &v.shooting {
        if e.status().is_none() {
            return Err(AppError::BadInput(format!(
                "verify: no shooting cross-check for this scene ({e}); `elastocap solve` gives the FE result with its error estimates"
            )));
        }
    }
    let fe = &v.fe;
    let outcome = v.outcome();
    let mut o = Output::new();
    let Some(rows) = &v.comparison else {
        if json {
            o.push(&output::json(&v.to_json()));
        } else {
            print_outcomes(
                &mut o,
                "shooting",
                &v.fe_line(),
                &v.shooting_line(),
                outcome,
            );
        }
        return Ok(o.with_exit(outcome.exit()));
    };
    if json {
        o.push(&output::json(&v.both()));
    } else {
        print_rows(&mut o, rows);
        print_allowed(&mut o, fe, "");
        o.line(&format!(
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
    Ok(verdict(o, outcome, json))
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
    match (
        &fe.outcome().reason(),
        sh.as_ref().err().and_then(|e| e.reason()),
    ) {
        (Some(a), Some(b)) => a.name() == b.name(),
        _ => false,
    }
}

/// `verify` without two equilibria: both outcomes, aligned after their
/// labels, and what they conclude.
fn print_outcomes(
    o: &mut Output,
    shooting_label: &str,
    fe_line: &str,
    sh_line: &str,
    outcome: Outcome,
) {
    let w = shooting_label.len() + 2;
    o.line(&format!("{:<w$}{fe_line}", "FE:"));
    o.line(&format!("{:<w$}{sh_line}", format!("{shooting_label}:")));
    o.line(outcome.line());
}

/// The last line of `verify` (text) and its exit class.
fn verdict(mut o: Output, outcome: Outcome, json: bool) -> Output {
    if !json {
        o.line(outcome.line());
    }
    o.with_exit(outcome.exit())
}

/// What the comparison table's `allowed` column means, and the FE mesh.
fn print_allowed(o: &mut Output, fe: &Report, extra: &str) {
    o.line(&format!(
        "(differences in the quantity's unit, degrees for angles; allowed = {ESTIMATE_FACTOR} x (FE + shooting error estimates) + 1e-8 max(1, |value|); FE at {} elements, {}{extra})",
        fe.elements.unwrap_or(0),
        fe.errors.as_ref().map_or("no estimate".to_string(), |e| e.method.clone())
    ));
}

/// The comparison table of `verify`.
pub(crate) fn print_rows(o: &mut Output, rows: &[Row]) {
    o.line(&format!(
        "{:<18} {:>20} {:>20} {:>11} {:>9} {:>9}  pass",
        "quantity", "FE", "shooting", "difference", "allowed", "FE error"
    ));
    for r in rows {
        o.line(&format!(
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
    outcome: Outcome,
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
) -> CommandResult {
    let (fe_sol, fe) =
        elastocap_fe::solve(scene).map_err(|e| AppError::Failed(format!("FE: {e}")))?;
    let mut o = Output::new();
    let g = match (fe_sol.converged(), general) {
        (true, Ok(g)) => g,
        (_, general) => {
            let fe_line = fe_outcome(&fe_sol, &fe);
            let sh_line = shooting_outcome(&general);
            let same = same_reason(&fe_sol, &general);
            let outcome = Outcome::of(fe_ended(&fe_sol), shooting_ended(&general), same, false);
            if json {
                o.push(&output::json(&serde_json::json!({
                    "outcome": outcome,
                    "fe": fe_line,
                    "shooting": sh_line,
                    "same_reason": same,
                    "all_pass": false,
                })));
            } else {
                print_outcomes(
                    &mut o,
                    "general-membrane shooting",
                    &fe_line,
                    &sh_line,
                    outcome,
                );
            }
            return Ok(o.with_exit(outcome.exit()));
        }
    };
    let rows = compare_general(&fe, &g);
    let all_pass = rows.iter().all(|r| r.pass);
    let outcome = Outcome::of(Ended::Equilibrium, Ended::Equilibrium, false, all_pass);
    if json {
        o.push(&output::json(&GeneralVerification {
            outcome,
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
        o.line(&if g.omega2 == 0.0 {
            "shooting: the general-membrane equations (2.3) at zero gravity, the same wet and dry laws"
                .to_string()
        } else {
            format!(
                "shooting: the general-membrane equations (2.3) with gravity omega2 = {}, the same wet and dry laws",
                g.omega2
            )
        });
        print_rows(&mut o, &rows);
        print_allowed(
            &mut o,
            &fe,
            "; t_wm, t_dm against the meridional total tensions T_s",
        );
        o.line(&format!(
            "FE (5.9) residual {:.2e}, shooting (5.9) residual {:.2e}, FE stretch jump {:.2e}, shooting stretch jump {:.2e}",
            fe.contact_residual, g.contact_invariant_residual, fe.stretch_jump, g.stretch_jump
        ));
    }
    Ok(verdict(o, outcome, json))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_quantity_reads_the_report_field_its_name_is_the_json_key_of() {
        let scene = Scene::default_scene();
        let mut rep = unsolved_report("fe", &scene, elastocap_model::Status::Converged, None);
        rep.contact = Some(elastocap_model::ContactReport::empty(
            elastocap_model::ContactState::Pinned,
        ));
        let mut v = serde_json::to_value(&rep).unwrap();
        for (k, q) in Quantity::ALL.iter().enumerate() {
            assert!(v.get(q.name()).is_some(), "{q} is no JSON key of a report");
            v[q.name()] = serde_json::json!(k as f64 + 0.5);
        }
        let rep: Report = serde_json::from_value(v).unwrap();
        for (k, q) in Quantity::ALL.iter().enumerate() {
            assert_eq!(q.of(&rep), k as f64 + 0.5, "{q}");
            assert_eq!(rep.quantity(q.name()), Some(k as f64 + 0.5));
        }
        // verify's rows name their quantities as before
        assert_eq!(
            compared().map(Quantity::name).collect::<Vec<_>>(),
            [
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
                "energy"
            ]
        );
        assert_eq!(format!("{:<14}|", Quantity::TWm), "t_wm          |");
    }

    #[test]
    fn outcomes_say_what_happened() {
        use Ended::*;
        let of = |fe, sh, same| Outcome::of(fe, sh, same, true);
        assert_eq!(of(Equilibrium, Equilibrium, false), Outcome::Agree);
        assert_eq!(
            Outcome::of(Equilibrium, Equilibrium, false, false),
            Outcome::QuantitiesDiffer
        );
        assert_eq!(of(NoEquilibrium, NoEquilibrium, true), Outcome::SameReason);
        assert_eq!(of(NoEquilibrium, NoEquilibrium, false), Outcome::Disagree);
        assert_eq!(of(Equilibrium, NoEquilibrium, false), Outcome::Disagree);
        assert_eq!(of(NoEquilibrium, Equilibrium, false), Outcome::Disagree);
        assert_eq!(
            of(OutOfBudget, OutOfBudget, false),
            Outcome::BothOutOfBudget
        );
        assert_eq!(of(Failed, Failed, false), Outcome::BothFailed);
        assert_eq!(of(OutOfBudget, Failed, false), Outcome::BothFailed);
        assert_eq!(of(Failed, Equilibrium, false), Outcome::FeFailed);
        assert_eq!(of(NotResolved, Equilibrium, false), Outcome::FeNotResolved);
        assert_eq!(
            of(NotResolved, NoEquilibrium, false),
            Outcome::FeNotResolved
        );
        assert_eq!(
            of(NoEquilibrium, OutOfBudget, false),
            Outcome::ShootingFailed
        );
        // exit codes: a verdict 0 or 1, no verdict 3
        assert_eq!(Outcome::Agree.code(), 0);
        for o in [
            Outcome::SameReason,
            Outcome::Disagree,
            Outcome::QuantitiesDiffer,
        ] {
            assert_eq!(o.code(), 1);
        }
        for o in [
            Outcome::BothOutOfBudget,
            Outcome::BothFailed,
            Outcome::FeFailed,
            Outcome::FeNotResolved,
            Outcome::ShootingFailed,
        ] {
            assert_eq!(o.code(), 3);
            assert!(o.line().starts_with("no verdict"), "{o:?}");
            assert!(!o.line().contains("DISAGREE"));
        }
    }
}
