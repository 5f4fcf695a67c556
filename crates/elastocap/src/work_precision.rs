//! `elastocap work-precision`: what accuracy costs — the FE on a ladder of
//! meshes against the shooting solution, with the error of each quantity,
//! the FE's own error estimate and the solve time.

use std::process::ExitCode;

use elastocap_model::Scene;
use serde::Serialize;

use crate::compare::shooting_report;
use crate::output::{self, fail, NO_EQUILIBRIUM};

/// One rung of the work-precision ladder.
#[derive(Debug, Serialize)]
pub struct Rung {
    pub elements: usize,
    /// the solve itself, in seconds (not process start-up)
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
    /// the FE's own estimate of its theta_d error (rad)
    pub theta_d_estimate: f64,
    pub stretch_jump: f64,
}

/// The FE at each element count against the shooting solution.
pub fn run(scene: &Scene, meshes: &[usize], json: bool) -> ExitCode {
    let sh = match shooting_report(scene) {
        Ok(r) => r,
        Err(e) => return fail(NO_EQUILIBRIUM, format!("reference: {e}")),
    };
    let mut rungs = Vec::new();
    for &n in meshes {
        let s = match scene.with_elements(n) {
            Ok(s) => s,
            Err(e) => return fail(crate::output::BAD_INPUT, e),
        };
        let (sol, fe) = match elastocap_fe::solve(&s) {
            Ok(x) if x.0.converged() => x,
            Ok((sol, rep)) => {
                return fail(
                    NO_EQUILIBRIUM,
                    format!("{n} elements: {}", crate::solve::why_not(&sol, &rep)),
                )
            }
            Err(e) => return fail(NO_EQUILIBRIUM, format!("{n} elements: {e}")),
        };
        let rad = |a: f64, b: f64| (a - b).abs().to_radians();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        rungs.push(Rung {
            elements: n,
            seconds: sol.elapsed.as_secs_f64(),
            newton_iterations: fe.newton_iterations,
            theta_d: rad(fe.theta_d_deg, sh.theta_d_deg),
            theta_wm: rad(fe.theta_wm_deg, sh.theta_wm_deg),
            theta_dm: rad(fe.theta_dm_deg, sh.theta_dm_deg),
            t_wm: rel(fe.t_wm, sh.t_wm),
            t_dm: rel(fe.t_dm, sh.t_dm),
            contact_radius: rel(fe.contact_radius, sh.contact_radius),
            energy: rel(fe.energy, sh.energy),
            theta_d_estimate: fe.error_of("theta_d_deg").to_radians(),
            stretch_jump: fe.stretch_jump,
        });
    }
    if json {
        output::print(&output::json(&rungs));
    } else {
        output::println(&format!(
            "{:>9} {:>9} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
            "elements",
            "time [s]",
            "its",
            "theta_d",
            "estimate",
            "theta_wm",
            "theta_dm",
            "t_wm",
            "t_dm",
            "a",
            "H_T",
            "jump"
        ));
        for r in &rungs {
            output::println(&format!(
                "{:>9} {:>9.4} {:>5} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e}",
                r.elements, r.seconds, r.newton_iterations, r.theta_d, r.theta_d_estimate, r.theta_wm, r.theta_dm, r.t_wm, r.t_dm, r.contact_radius, r.energy, r.stretch_jump
            ));
        }
        output::println("(FE minus shooting: angles in rad, others relative; estimate = the FE's own theta_d error estimate; the stretch jump is the FE's own)");
    }
    ExitCode::SUCCESS
}
