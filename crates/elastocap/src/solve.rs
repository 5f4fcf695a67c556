//! `elastocap solve`: one scene by the FE minimizer — the report (table or
//! JSON, every number with its error estimate), the profile and the shape
//! plot of a converged state, and the stationary points of
//! `--all-branches`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use elastocap_fe::{Solution, SolveError, Status};
use elastocap_model::{Curve, Report, Scene};

use crate::output::{self, fail, BAD_INPUT, NO_EQUILIBRIUM};

/// What `solve` writes besides the report.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    pub json: bool,
    pub profile: Option<PathBuf>,
    pub plot: Option<PathBuf>,
    /// the scene's `[units]` conversion: printed, and SI values beside the results
    pub units: Option<elastocap_model::units::Conversion>,
}

/// The one line that says why a solve is not an equilibrium.
pub fn why_not(sol: &Solution, rep: &Report) -> String {
    match sol.status {
        Status::NoEquilibrium => match &sol.reason {
            Some(r) => format!("no equilibrium: {r}"),
            None => "no equilibrium".into(),
        },
        Status::Rejected => format!(
            "the state the solver reached failed its acceptance checks ({}); it is not reported as an equilibrium: refine the mesh (--elements) or report the scene",
            rep.checks_failed
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join("; ")
        ),
        Status::NotResolved => match &sol.not_resolved {
            Some(n) => format!("not resolved: {n}"),
            None => "not resolved: the mesh does not resolve the state".into(),
        },
        Status::ContinuationStalled => format!(
            "the solve did not converge (continuation stalled{}) after {} Newton iterations; last scaled KKT residual {:.3e}",
            sol.continuation
                .as_ref()
                .map_or(String::new(), |c| format!(": {}", c.describe())),
            sol.iterations,
            sol.kkt_residual
        ),
        s => format!(
            "the solve did not converge ({s}) after {} Newton iterations; last scaled KKT residual {:.3e}",
            sol.iterations, sol.kkt_residual
        ),
    }
}

/// The report as JSON with the continuation line.
pub fn report_json(sol: &Solution, rep: &Report) -> serde_json::Value {
    let mut v = serde_json::to_value(rep).expect("report serializes");
    v["continuation"] = match &sol.continuation {
        Some(c) => serde_json::Value::String(c.describe()),
        None => serde_json::Value::Null,
    };
    v
}

/// The equilibrium to scale as a figure.
pub fn shape_plot(sol: &Solution, rep: &Report, path: &Path) -> Result<(), String> {
    let prof = elastocap_fe::profile::profile(sol);
    let shape = elastocap_plot::Shape {
        j: prof.j,
        drop: prof.points(Curve::Drop),
        wet: prof.points(Curve::Wet),
        dry: prof.points(Curve::Dry),
        theta_d_deg: rep.theta_d_deg,
        theta_wm_deg: rep.theta_wm_deg,
        theta_dm_deg: rep.theta_dm_deg,
        label: format!(
            "{} drop, V̄ = {}, T̄₀ = {}",
            rep.kind,
            elastocap_model::error::Num(rep.volume),
            elastocap_model::error::Num(rep.pretension)
        ),
    };
    let fig = elastocap_plot::shape_figure(&[shape], true, 1200);
    elastocap_plot::render(&fig, path).map_err(|e| e.to_string())
}

/// Solve and write everything asked for.
pub fn run(scene: &Scene, out: &Outputs) -> ExitCode {
    let (sol, rep) = match elastocap_fe::solve(scene) {
        Ok(x) => x,
        Err(e @ SolveError::Request { .. }) => return fail(BAD_INPUT, e),
        Err(e) => return fail(NO_EQUILIBRIUM, e),
    };
    if out.json {
        let mut v = report_json(&sol, &rep);
        if let Some(c) = &out.units {
            v["units"] = serde_json::to_value(c).expect("serializes");
            v["si"] = serde_json::to_value(c.units.si(&rep)).expect("serializes");
        }
        output::print(&output::json(&v));
    } else {
        if let Some(c) = &out.units {
            output::print(&c.to_table());
        }
        output::print(&rep.to_table());
        if let Some(c) = &out.units {
            output::print(&c.units.si(&rep).to_table());
        }
        if let Some(c) = &sol.continuation {
            output::println(&format!("{:<26} {}", "continuation", c.describe()));
        }
    }
    if !sol.converged() {
        if out.profile.is_some() || out.plot.is_some() {
            eprintln!("note: no profile or plot written: the state is not an equilibrium");
        }
        return fail(NO_EQUILIBRIUM, why_not(&sol, &rep));
    }
    if let Some(path) = &out.profile {
        if let Err(e) = std::fs::write(path, elastocap_fe::profile::csv(&sol)) {
            return fail(BAD_INPUT, format!("cannot write {}: {e}", path.display()));
        }
    }
    if let Some(path) = &out.plot {
        if let Err(e) = shape_plot(&sol, &rep, path) {
            return fail(BAD_INPUT, format!("cannot plot {}: {e}", path.display()));
        }
    }
    ExitCode::SUCCESS
}

/// `--all-branches`: the stationary points, lowest energy first.
pub fn all_branches(scene: &Scene, out: &Outputs) -> ExitCode {
    if out.profile.is_some() || out.plot.is_some() {
        return fail(
            BAD_INPUT,
            "--profile and --plot write one solution; --all-branches lists several: use --json for every stationary point, or solve without --all-branches",
        );
    }
    let points = elastocap_fe::branches::stationary_points(scene);
    if out.json {
        let v: Vec<serde_json::Value> = points
            .iter()
            .map(|p| {
                let mut v = serde_json::to_value(&p.report).expect("serializes");
                v["found_from"] = serde_json::json!(p.found_from);
                v
            })
            .collect();
        output::print(&output::json(&v));
    } else {
        output::println(&format!(
            "{:>3} {:>18} {:>14} {:>14} {:>14} {:>8} {:>7}  found from",
            "#",
            "energy H_T",
            "theta_d [deg]",
            "theta_wm [deg]",
            "theta_dm [deg]",
            "neg.eig",
            "stable"
        ));
        for (i, p) in points.iter().enumerate() {
            let r = &p.report;
            output::println(&format!(
                "{:>3} {:>18.12} {:>14.6} {:>14.6} {:>14.6} {:>8} {:>7}  {}",
                i + 1,
                r.energy,
                r.theta_d_deg,
                r.theta_wm_deg,
                r.theta_dm_deg,
                r.kkt_negative_eigenvalues
                    .map_or("-".into(), |n| n.to_string()),
                r.stable,
                p.found_from.join("; ")
            ));
        }
    }
    if points.is_empty() {
        fail(NO_EQUILIBRIUM, "no stationary point found from any start")
    } else {
        ExitCode::SUCCESS
    }
}
