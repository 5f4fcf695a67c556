//! `elastocap solve`: one scene by the FE minimizer — the report (table or
//! JSON, every number with its error estimate), the profile and the shape
//! plot of a converged state, and the stationary points of
//! `--all-branches`.

use std::path::{Path, PathBuf};

use elastocap_fe::{Solution, SolveError, Status};
use elastocap_model::{Report, Scene};

use crate::output::{self, AppError, CommandResult, Exit, Output};

/// What `solve` writes besides the report.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// print the report as JSON
    pub json: bool,
    /// write the profile (CSV) here
    pub profile: Option<PathBuf>,
    /// draw the shape here
    pub plot: Option<PathBuf>,
    /// the figure options of `--plot` (checked before the solve)
    pub plot_spec: crate::plot_args::PlotSpec,
    /// the scene's `[units]` conversion: printed, and SI values beside the results
    pub units: Option<elastocap_model::units::Conversion>,
}

/// The one line that says why a solve is not an equilibrium.
pub fn why_not(sol: &Solution, rep: &Report) -> String {
    match sol.status() {
        Status::NoEquilibrium => match &sol.outcome().reason() {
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
        Status::NotResolved => match &sol.outcome().not_resolved() {
            Some(n) => format!("not resolved: {n}"),
            None => "not resolved: the mesh does not resolve the state".into(),
        },
        Status::ContinuationStalled => format!(
            "the solve did not converge (continuation stalled{}) after {} Newton iterations; last scaled KKT residual {:.3e}",
            sol.info().continuation()
                .map_or(String::new(), |c| format!(": {}", c.describe())),
            sol.info().iterations(),
            sol.info().kkt_residual()
        ),
        s => format!(
            "the solve did not converge ({s}) after {} Newton iterations; last scaled KKT residual {:.3e}",
            sol.info().iterations(), sol.info().kkt_residual()
        ),
    }
}

/// The report as JSON with the continuation line.
pub fn report_json(sol: &Solution, rep: &Report) -> serde_json::Value {
    let mut v = serde_json::to_value(rep).expect("report serializes");
    v["continuation"] = match &sol.info().continuation() {
        Some(c) => serde_json::Value::String(c.describe()),
        None => serde_json::Value::Null,
    };
    v
}

/// The legend text of a solved drop: kind, volume, the membrane's
/// pre-tension and material (a rigid plane has neither).
pub fn shape_label(sol: &Solution, rep: &Report) -> String {
    let scene = sol.scene();
    let num = |x: f64| elastocap_model::error::Num(x).to_string();
    let mut label = format!("{} drop, $V̄$ = {}", rep.kind, num(rep.volume));
    if let Some(m) = scene.material().filter(|_| !scene.is_rigid()) {
        label.push_str(&format!(
            ", $T̄_0$ = {}, {}",
            num(rep.pretension),
            material_name(m.name())
        ));
    }
    label
}

/// A material's name in words.
fn material_name(name: &str) -> &str {
    match name {
        "i2" => "I2 membrane",
        "mooney-rivlin" => "Mooney–Rivlin membrane",
        "neo-hookean" => "neo-Hookean membrane",
        other => other,
    }
}

/// The equilibrium of `scene` to scale as a figure (a needle's drop in the
/// needle's units under its tip and walls).
pub fn shape_figure(scene: &Scene, sol: &Solution, rep: &Report) -> elastocap_plot::Figure {
    let shape = if scene.is_needle() {
        let wo = rep.contact.map_or(f64::NAN, |c| c.worthington);
        let num = |x: f64| elastocap_model::error::Num(x).to_string();
        let label = format!(
            "drop from a needle, $V̄$ = {}, $Wo$ = {}",
            num(rep.volume),
            num((wo * 1e4).round() / 1e4)
        );
        crate::figures::shape::needle_shape(sol, rep, label)
    } else {
        crate::figures::shape::shape(sol, rep, shape_label(sol, rep))
    };
    elastocap_plot::shape_figure(&[shape], true)
}

/// The equilibrium to scale, written to `path`.
pub fn shape_plot(
    scene: &Scene,
    sol: &Solution,
    rep: &Report,
    path: &Path,
    spec: &crate::plot_args::PlotSpec,
) -> Result<(), String> {
    spec.write_file(&shape_figure(scene, sol, rep), path)
}

/// Why `path` cannot be written (checked before a solve, so that a long
/// solve is not wasted on a typo): its folder must exist and take a new
/// file, and `path` must not be a folder or a read-only file. Nothing is
/// left behind.
pub fn writable(path: &Path) -> Result<(), String> {
    if path.is_dir() {
        return Err("it is a folder; give a file name".into());
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(format!(
            "its folder {} does not exist; create it or write elsewhere",
            dir.display()
        ));
    }
    if path.exists() {
        // opening for writing without truncating changes nothing
        return std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map(|_| ())
            .map_err(|e| e.to_string());
    }
    let probe = dir.join(format!(".elastocap-write-check-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(format!(
            "its folder {} takes no new file: {e}",
            dir.display()
        )),
    }
}

/// `--profile` and `--plot` can be written (checked before the solve).
fn check_files(out: &Outputs) -> Result<(), AppError> {
    for (flag, path) in [("--profile", &out.profile), ("--plot", &out.plot)] {
        if let Some(p) = path {
            if let Err(why) = writable(p) {
                return Err(AppError::BadInput(format!(
                    "{flag} {}: cannot write there: {why}",
                    p.display()
                )));
            }
        }
    }
    Ok(())
}

/// The FE solve of `scene`, its error typed (a bad request is bad input).
fn fe_solve(scene: &Scene) -> Result<(Solution, Report), AppError> {
    elastocap_fe::solve(scene).map_err(|e| match e {
        e @ SolveError::Request { .. } => AppError::BadInput(e.to_string()),
        e => AppError::Failed(e.to_string()),
    })
}

/// Solve and write everything asked for.
pub fn run(scene: &Scene, out: &Outputs) -> CommandResult {
    check_files(out)?;
    let (sol, rep) = fe_solve(scene)?;
    Ok(emit(scene, &sol, &rep, out))
}

/// `solve` of a scene with a pinned line on a membrane or a rigid plane:
/// the FE's pinned solve (`elastocap_fe::pinning`; sliding at a hysteresis
/// bound where its force passes one), written as any FE solve; a needle's
/// drop by the FE's plate pinned at the rim (`elastocap_fe::needle`: the
/// largest volume, Gibbs' criterion; its profile and plot in the needle's
/// units). `None` for a free line.
pub fn pinned(scene: &Scene, out: &Outputs, all_branches: bool) -> Option<CommandResult> {
    scene.pin()?;
    if all_branches {
        return Some(Err(AppError::BadInput(
            "solve --all-branches: its starts are free lines, not a pinned one; allowed: solve \
             a pinned scene without --all-branches (docs/pinned.md)"
                .into(),
        )));
    }
    Some(run(scene, out))
}

/// The report of a solve of `scene` (table or JSON, with SI beside it),
/// and its profile and plot when it converged.
fn emit(scene: &Scene, sol: &Solution, rep: &Report, out: &Outputs) -> Output {
    let mut o = Output::new();
    if out.json {
        let mut v = report_json(sol, rep);
        if let Some(c) = &out.units {
            v["units"] = serde_json::to_value(c).expect("serializes");
            v["si"] = serde_json::to_value(c.units.si(rep)).expect("serializes");
        }
        o.push(&output::json(&v));
    } else {
        if let Some(c) = &out.units {
            o.push(&c.to_table());
        }
        o.push(&rep.to_table());
        if let Some(c) = &out.units {
            o.push(&c.units.si(rep).to_table());
        }
        if let Some(c) = &sol.info().continuation() {
            o.line(&format!("{:<26} {}", "continuation", c.describe()));
        }
    }
    if !sol.converged() {
        if out.profile.is_some() || out.plot.is_some() {
            log::warn!("note: no profile or plot written: the state is not an equilibrium");
        }
        return o.ended(Exit::NoEquilibrium, why_not(sol, rep));
    }
    if let Some(path) = &out.profile {
        if let Err(source) = std::fs::write(path, elastocap_fe::profile_of(scene, sol).to_csv()) {
            return o.failed(AppError::Write {
                path: path.clone(),
                source,
            });
        }
    }
    if let Some(path) = &out.plot {
        if let Err(message) = shape_plot(scene, sol, rep, path, &out.plot_spec) {
            return o.failed(AppError::Plot {
                path: path.clone(),
                message,
            });
        }
    }
    o
}

/// `--all-branches`: the stationary points, lowest energy first.
pub fn all_branches(scene: &Scene, out: &Outputs) -> CommandResult {
    if out.profile.is_some() || out.plot.is_some() {
        return Err(AppError::BadInput(
            "--profile and --plot write one solution; --all-branches lists several: use --json for every stationary point, or solve without --all-branches".into(),
        ));
    }
    let points = elastocap_fe::branches::stationary_points(scene);
    let mut o = Output::new();
    if out.json {
        let v: Vec<serde_json::Value> = points
            .iter()
            .map(|p| {
                let mut v = serde_json::to_value(&p.report).expect("serializes");
                v["found_from"] = serde_json::json!(p.found_from);
                v
            })
            .collect();
        o.push(&output::json(&v));
    } else {
        o.line(&format!(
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
            o.line(&format!(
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
    Ok(if points.is_empty() {
        o.ended(
            Exit::NoEquilibrium,
            "no stationary point found from any start",
        )
    } else {
        o
    })
}
