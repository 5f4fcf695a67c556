//! `elastocap`: thin command line over the library crates.
//!
//! Exit codes: 0 converged; 1 the solve did not converge (the reason is
//! printed); 2 bad input (one line naming the field, the value and what is allowed).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use elastocap_model::{Report, Scene};

#[derive(Parser)]
#[command(
    name = "elastocap",
    version,
    about = "Equilibrium shapes of drops on pre-stretched nonlinear elastic membranes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Minimize the free energy H_T by finite elements (the built-in default scene without SCENE).
    Solve {
        /// scene file (TOML)
        scene: Option<PathBuf>,
        /// total element count (overrides the scene's [mesh] elements)
        #[arg(long)]
        elements: Option<usize>,
        /// print one JSON object instead of a table
        #[arg(long)]
        json: bool,
        /// write the drop, wet and dry curves as CSV
        #[arg(long, value_name = "FILE.csv")]
        profile: Option<PathBuf>,
        /// list the stationary points found from a spread of starts, lowest energy first
        #[arg(long)]
        all_branches: bool,
    },
    /// Solve the same scene by shooting the ODEs (Appendix C): the cross-check.
    Shoot {
        scene: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Solve the scene both ways (FE minimizer and shooting) and compare, quantity by quantity.
    Verify {
        scene: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// The force-only family of §4: the FE with the contact line's reference radius A frozen
    /// at N values in [A0, A1], each member compared with the shooting family member of the
    /// same drop angle (Appendix B with (3.7), (3.10), (3.15)).
    Family {
        scene: Option<PathBuf>,
        /// A0:A1:N
        #[arg(long, value_name = "A0:A1:N")]
        contact_reference: String,
        #[arg(long)]
        json: bool,
    },
    /// What accuracy costs: the FE on a ladder of meshes against the shooting
    /// solution, with the error of each quantity and the wall time.
    WorkPrecision {
        scene: Option<PathBuf>,
        /// comma-separated element counts
        #[arg(long, default_value = "100,200,400,800,1600,3200")]
        meshes: String,
        #[arg(long)]
        json: bool,
    },
    /// Print the built-in default scene file.
    DefaultScene,
}

/// The scene file, or the built-in default; a bad scene is reported here (exit 2).
fn load(scene: &Option<PathBuf>) -> Result<Scene, ExitCode> {
    match scene {
        None => Ok(Scene::default_scene()),
        Some(p) => Scene::from_file(p).map_err(|e| {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }),
    }
}

fn print_report(rep: &Report, json: bool) {
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(rep).expect("report serializes")
        );
    } else {
        print!("{}", rep.to_table());
    }
}

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(code) | Err(code) => code,
    }
}

/// One command; an early `Err` is an exit code already explained on stderr.
fn run(command: Command) -> Result<ExitCode, ExitCode> {
    let code = match command {
        Command::DefaultScene => {
            print!("{}", elastocap_model::scene::DEFAULT_SCENE_TOML);
            ExitCode::SUCCESS
        }
        Command::Solve {
            scene,
            elements,
            json,
            profile,
            all_branches,
        } => {
            let mut scene = load(&scene)?;
            if let Some(n) = elements {
                if !(elastocap_model::scene::MIN_ELEMENTS..=elastocap_model::scene::MAX_ELEMENTS)
                    .contains(&n)
                {
                    eprintln!(
                        "error: --elements = {n} is out of range; allowed: a whole number of elements from {} to {}",
                        elastocap_model::scene::MIN_ELEMENTS,
                        elastocap_model::scene::MAX_ELEMENTS
                    );
                    return Ok(ExitCode::from(2));
                }
                scene.elements = n;
            }
            if all_branches {
                return Ok(branches(&scene, json));
            }
            let (sol, rep) = match elastocap_fe::solve(&scene) {
                Ok(x) => x,
                Err(e) => {
                    eprintln!("error: {e}");
                    return Ok(ExitCode::from(1));
                }
            };
            if let Some(path) = profile {
                if let Err(e) = std::fs::write(&path, elastocap_fe::profile::csv(&sol)) {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    return Ok(ExitCode::from(2));
                }
            }
            if json {
                let mut v = serde_json::to_value(&rep).expect("report serializes");
                v["continuation"] = match &sol.continuation {
                    Some(c) => serde_json::Value::String(c.describe()),
                    None => serde_json::Value::Null,
                };
                println!("{}", serde_json::to_string_pretty(&v).expect("serializes"));
            } else {
                print_report(&rep, false);
                if let Some(c) = &sol.continuation {
                    println!("{:<26} {}", "continuation", c.describe());
                }
            }
            if sol.converged() {
                ExitCode::SUCCESS
            } else if let (elastocap_fe::Status::ContinuationStalled, Some(c)) =
                (sol.status, &sol.continuation)
            {
                eprintln!("error: {}", c.describe());
                ExitCode::from(1)
            } else if sol.status == elastocap_fe::Status::NeumannOpen {
                eprintln!(
                    "error: no equilibrium: the total tensions T_wm = {:.6}, T_dm = {:.6} and the liquid's 1 cannot close Neumann's triangle (2.27) (T_wm + T_dm < 1 or |T_dm - T_wm| > 1): the drop would engulf the membrane; raise membrane.pretension or the surface energies",
                    rep.t_m + scene.gamma_wet(),
                    rep.t_m + scene.gamma_dry()
                );
                ExitCode::from(1)
            } else {
                eprintln!(
                    "error: the solve did not converge ({}) after {} Newton iterations; last scaled KKT residual {:.3e}",
                    sol.status.as_str(),
                    sol.iterations,
                    sol.kkt_residual
                );
                ExitCode::from(1)
            }
        }
        Command::Verify { scene, json } => {
            let scene = load(&scene)?;
            compare::verify(&scene, json)
        }
        Command::Family {
            scene,
            contact_reference,
            json,
        } => {
            let scene = load(&scene)?;
            let range = match compare::parse_range(&contact_reference) {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("error: {e}");
                    return Ok(ExitCode::from(2));
                }
            };
            compare::family(&scene, range, json)
        }
        Command::WorkPrecision {
            scene,
            meshes,
            json,
        } => {
            let scene = load(&scene)?;
            let meshes: Result<Vec<usize>, _> = meshes
                .split(',')
                .map(|m| m.trim().parse::<usize>())
                .collect();
            match meshes {
                Ok(m)
                    if !m.is_empty()
                        && m.iter().all(|&n| {
                            (elastocap_model::scene::MIN_ELEMENTS
                                ..=elastocap_model::scene::MAX_ELEMENTS)
                                .contains(&n)
                        }) =>
                {
                    compare::work_precision(&scene, &m, json)
                }
                _ => {
                    eprintln!(
                        "error: --meshes is not valid; allowed: comma-separated element counts from {} to {}",
                        elastocap_model::scene::MIN_ELEMENTS,
                        elastocap_model::scene::MAX_ELEMENTS
                    );
                    ExitCode::from(2)
                }
            }
        }
        Command::Shoot { scene, json } => {
            let scene = load(&scene)?;
            match compare::shooting_report(&scene) {
                Ok(rep) => {
                    print_report(&rep, json);
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
    };
    Ok(code)
}

mod compare;

fn branches(scene: &Scene, json: bool) -> ExitCode {
    let points = elastocap_fe::branches::stationary_points(scene);
    if json {
        let v: Vec<serde_json::Value> = points
            .iter()
            .map(|p| {
                let mut v = serde_json::to_value(&p.report).expect("serializes");
                v["found_from"] = serde_json::json!(p.found_from);
                v
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&v).expect("serializes"));
    } else {
        println!(
            "{:>3} {:>18} {:>14} {:>14} {:>14} {:>8} {:>7}  found from",
            "#",
            "energy H_T",
            "theta_d [deg]",
            "theta_wm [deg]",
            "theta_dm [deg]",
            "neg.eig",
            "stable"
        );
        for (i, p) in points.iter().enumerate() {
            let r = &p.report;
            println!(
                "{:>3} {:>18.12} {:>14.6} {:>14.6} {:>14.6} {:>8} {:>7}  {}",
                i + 1,
                r.energy,
                r.theta_d_deg,
                r.theta_wm_deg,
                r.theta_dm_deg,
                r.kkt_negative_eigenvalues,
                r.stable,
                p.found_from.join("; ")
            );
        }
    }
    if points.is_empty() {
        eprintln!("error: no stationary point found from any start");
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
