//! `verify` and `family`: the FE minimizer side by side with the shooting solution.

use std::process::ExitCode;

use elastocap_fe::{Settings, Solver};
use elastocap_model::{Report, Scene};
use serde::Serialize;

/// One compared quantity.
#[derive(Debug, Serialize)]
pub struct Row {
    pub quantity: &'static str,
    pub fe: f64,
    pub shooting: f64,
    /// |fe - shooting| in radians for angles, relative otherwise
    pub difference: f64,
    pub tolerance: f64,
    pub pass: bool,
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

/// Tolerances of the FE at its default mesh (docs/theory.md §6): 1e-4 rad on
/// angles, 1e-5 relative on tensions and radii, 1e-4 relative on p, beta, H_T.
pub fn compare(fe: &Report, sh: &Report) -> Vec<Row> {
    let ang = |q, a: f64, b: f64| Row {
        quantity: q,
        fe: a,
        shooting: b,
        difference: (a - b).abs().to_radians(),
        tolerance: 1e-4,
        pass: (a - b).abs().to_radians() <= 1e-4,
    };
    let rel = |q, a: f64, b: f64, tol: f64| {
        let d = (a - b).abs() / b.abs().max(1e-300);
        Row {
            quantity: q,
            fe: a,
            shooting: b,
            difference: d,
            tolerance: tol,
            pass: d <= tol,
        }
    };
    vec![
        ang("theta_d_deg", fe.theta_d_deg, sh.theta_d_deg),
        ang("theta_wm_deg", fe.theta_wm_deg, sh.theta_wm_deg),
        ang("theta_dm_deg", fe.theta_dm_deg, sh.theta_dm_deg),
        rel("t_wm", fe.t_wm, sh.t_wm, 1e-5),
        rel("t_dm", fe.t_dm, sh.t_dm, 1e-5),
        rel("t_m", fe.t_m, sh.t_m, 1e-4),
        rel("contact_radius", fe.contact_radius, sh.contact_radius, 1e-5),
        rel(
            "contact_reference",
            fe.contact_reference,
            sh.contact_reference,
            1e-4,
        ),
        rel("apex_curvature", fe.apex_curvature, sh.apex_curvature, 1e-4),
        rel("pressure", fe.pressure, sh.pressure, 1e-4),
        rel("energy", fe.energy, sh.energy, 1e-5),
    ]
}

/// The FE report of a converged solve, or why there is none.
fn fe_report(scene: &Scene) -> Result<Report, String> {
    match elastocap_fe::solve(scene) {
        Ok((sol, rep)) if sol.converged() => Ok(rep),
        Ok((sol, _)) => Err(format!(
            "the FE solve did not converge ({}), last scaled KKT residual {:.3e}",
            sol.status.as_str(),
            sol.kkt_residual
        )),
        Err(e) => Err(e.to_string()),
    }
}

/// The shooting solution (Appendix C), or why there is none.
pub(crate) fn shooting_report(scene: &Scene) -> Result<Report, String> {
    elastocap_shoot::shoot(scene, &elastocap_shoot::ShootSettings::default())
        .map_err(|e| format!("shooting: {e}"))
}

pub fn verify(scene: &Scene, json: bool) -> ExitCode {
    let (fe, sh) = match (fe_report(scene), shooting_report(scene)) {
        (Ok(fe), Ok(sh)) => (fe, sh),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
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
        println!("{}", serde_json::to_string_pretty(&v).expect("serializes"));
    } else {
        println!(
            "{:<18} {:>20} {:>20} {:>11} {:>9}  pass",
            "quantity", "FE", "shooting", "difference", "tolerance"
        );
        for r in &rows {
            println!(
                "{:<18} {:>20.12} {:>20.12} {:>11.2e} {:>9.0e}  {}",
                r.quantity,
                r.fe,
                r.shooting,
                r.difference,
                r.tolerance,
                if r.pass { "yes" } else { "NO" }
            );
        }
        println!(
            "(angle differences in rad, others relative; FE at {} elements)",
            fe.elements
        );
        println!(
            "FE stretch jump {:.2e}, FE (2.27) residual {:.2e}, FE KKT residual {:.2e}, stable {}",
            fe.stretch_jump, fe.force_balance_residual, fe.kkt_residual, fe.stable
        );
        println!(
            "{}",
            if all_pass {
                "all quantities agree"
            } else {
                "SOME QUANTITIES DISAGREE"
            }
        );
    }
    if all_pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Parse "A0:A1:N".
pub fn parse_range(text: &str) -> Result<(f64, f64, usize), String> {
    let bad = || {
        format!("--contact-reference = {text:?} is not valid; allowed: A0:A1:N with 0 < A0 < A1 < 1 and N >= 2")
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let a0: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let a1: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(a0 > 0.0 && a0 < a1 && a1 < 1.0 && n >= 2) {
        return Err(bad());
    }
    Ok((a0, a1, n))
}

/// One member of the force-only family.
#[derive(Debug, Serialize)]
pub struct Member {
    pub contact_reference: f64,
    pub theta_d_deg: f64,
    pub stretch_jump: f64,
    /// (lambda_s,wet - lambda_s,dry) / lambda_s,dry, signed
    pub stretch_jump_signed: f64,
    pub energy: f64,
    pub force_balance_residual: f64,
    pub status: String,
    /// the shooting family member with the same drop angle
    pub shooting_contact_reference: Option<f64>,
    pub shooting_energy: Option<f64>,
    pub shooting_stretch_jump: Option<f64>,
}

/// The FE family with frozen A (warm-started member to member, one symbolic factorization).
pub fn family_members(scene: &Scene, (a0, a1, n): (f64, f64, usize)) -> Vec<Member> {
    let mut settings = Settings::from_scene(scene);
    let mut solver = Solver::new(settings.clone());
    let mut prev: Option<elastocap_fe::Solution> = None;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let a = a0 + (a1 - a0) * k as f64 / (n - 1) as f64;
        settings.frozen_contact_reference = Some(a);
        solver.settings = settings.clone();
        let sol = match solver.solve(scene, prev.as_ref().filter(|p| p.converged())) {
            Ok(s) => s,
            Err(e) => {
                out.push(Member {
                    contact_reference: a,
                    theta_d_deg: f64::NAN,
                    stretch_jump: f64::NAN,
                    stretch_jump_signed: f64::NAN,
                    energy: f64::NAN,
                    force_balance_residual: f64::NAN,
                    status: e.to_string(),
                    shooting_contact_reference: None,
                    shooting_energy: None,
                    shooting_stretch_jump: None,
                });
                continue;
            }
        };
        let rep = elastocap_fe::report::report(&sol);
        let sh = elastocap_shoot::shoot_family_member(
            scene,
            rep.theta_d_deg.to_radians(),
            &elastocap_shoot::ShootSettings::default(),
        )
        .ok();
        out.push(Member {
            contact_reference: a,
            theta_d_deg: rep.theta_d_deg,
            stretch_jump: rep.stretch_jump,
            stretch_jump_signed: (rep.stretch_s_wet - rep.stretch_s_dry) / rep.stretch_s_dry,
            energy: rep.energy,
            force_balance_residual: rep.force_balance_residual,
            status: rep.status.clone(),
            shooting_contact_reference: sh.as_ref().map(|m| m.contact_reference),
            shooting_energy: sh.as_ref().map(|m| m.energy),
            shooting_stretch_jump: sh.as_ref().map(|m| m.stretch_jump),
        });
        prev = Some(sol);
    }
    out
}

pub fn family(scene: &Scene, range: (f64, f64, usize), json: bool) -> ExitCode {
    let members = family_members(scene, range);
    let ok = members.iter().all(|m| m.status == "converged");
    if json {
        // serde_json writes the NaN fields of failed members as null
        println!(
            "{}",
            serde_json::to_string_pretty(&members).expect("serializes")
        );
    } else {
        println!(
            "{:>10} {:>14} {:>12} {:>18} {:>10} | {:>12} {:>18}",
            "A",
            "theta_d [deg]",
            "stretch jump",
            "energy H_T",
            "(2.27)",
            "shooting A",
            "shooting H_T"
        );
        for m in &members {
            println!(
                "{:>10.6} {:>14.6} {:>12.3e} {:>18.12} {:>10.1e} | {:>12} {:>18}",
                m.contact_reference,
                m.theta_d_deg,
                m.stretch_jump,
                m.energy,
                m.force_balance_residual,
                m.shooting_contact_reference
                    .map_or("-".into(), |x| format!("{x:.6}")),
                m.shooting_energy.map_or("-".into(), |x| format!("{x:.12}")),
            );
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        eprintln!("error: some family members did not converge (see their status)");
        ExitCode::from(1)
    }
}

/// One rung of the work-precision ladder.
#[derive(Debug, Serialize)]
pub struct Rung {
    pub elements: usize,
    pub seconds: f64,
    pub newton_iterations: usize,
    /// |FE - shooting|: angles in rad, the rest relative
    pub theta_d: f64,
    pub theta_wm: f64,
    pub theta_dm: f64,
    pub t_wm: f64,
    pub t_dm: f64,
    pub contact_radius: f64,
    pub energy: f64,
    pub stretch_jump: f64,
}

/// The FE at each element count against the shooting solution, with wall times.
pub fn work_precision(scene: &Scene, meshes: &[usize], json: bool) -> ExitCode {
    let sh = match shooting_report(scene) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: reference: {e}");
            return ExitCode::from(1);
        }
    };
    let mut rungs = Vec::new();
    for &n in meshes {
        let mut s = scene.clone();
        s.elements = n;
        let t = std::time::Instant::now();
        let fe = match fe_report(&s) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {n} elements: {e}");
                return ExitCode::from(1);
            }
        };
        let seconds = t.elapsed().as_secs_f64();
        let d = compare(&fe, &sh);
        let get = |q: &str| {
            d.iter()
                .find(|r| r.quantity == q)
                .map_or(f64::NAN, |r| r.difference)
        };
        rungs.push(Rung {
            elements: n,
            seconds,
            newton_iterations: fe.newton_iterations,
            theta_d: get("theta_d_deg"),
            theta_wm: get("theta_wm_deg"),
            theta_dm: get("theta_dm_deg"),
            t_wm: get("t_wm"),
            t_dm: get("t_dm"),
            contact_radius: get("contact_radius"),
            energy: get("energy"),
            stretch_jump: fe.stretch_jump,
        });
    }
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rungs).expect("serializes")
        );
    } else {
        println!(
            "{:>9} {:>9} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
            "elements",
            "time [s]",
            "its",
            "theta_d",
            "theta_wm",
            "theta_dm",
            "t_wm",
            "t_dm",
            "a",
            "H_T",
            "jump"
        );
        for r in &rungs {
            println!(
                "{:>9} {:>9.4} {:>5} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e}",
                r.elements, r.seconds, r.newton_iterations, r.theta_d, r.theta_wm, r.theta_dm, r.t_wm, r.t_dm, r.contact_radius, r.energy, r.stretch_jump
            );
        }
        println!(
            "(FE minus shooting: angles in rad, others relative; the stretch jump is the FE's own)"
        );
    }
    ExitCode::SUCCESS
}
