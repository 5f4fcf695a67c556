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
    /// Print the built-in default scene file.
    DefaultScene,
}

fn load(scene: &Option<PathBuf>) -> Result<Scene, String> {
    match scene {
        None => Ok(Scene::default_scene()),
        Some(p) => Scene::from_file(p).map_err(|e| e.to_string()),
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
    let cli = Cli::parse();
    match cli.command {
        Command::DefaultScene => {
            print!("{}", elastocap_model::scene::DEFAULT_SCENE_TOML);
            ExitCode::SUCCESS
        }
        Command::Solve {
            scene,
            elements,
            json,
            profile,
        } => {
            let mut scene = match load(&scene) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            if let Some(n) = elements {
                if n < elastocap_model::scene::MIN_ELEMENTS {
                    eprintln!(
                        "error: --elements = {n} is out of range; allowed: at least {}",
                        elastocap_model::scene::MIN_ELEMENTS
                    );
                    return ExitCode::from(2);
                }
                scene.elements = n;
            }
            let (sol, rep) = match elastocap_fe::solve(&scene) {
                Ok(x) => x,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(1);
                }
            };
            if let Some(path) = profile {
                if let Err(e) = std::fs::write(&path, elastocap_fe::profile::csv(&sol)) {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    return ExitCode::from(2);
                }
            }
            print_report(&rep, json);
            if sol.converged() {
                ExitCode::SUCCESS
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
            let scene = match load(&scene) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            compare::verify(&scene, json)
        }
        Command::Family {
            scene,
            contact_reference,
            json,
        } => {
            let scene = match load(&scene) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let range = match compare::parse_range(&contact_reference) {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            compare::family(&scene, range, json)
        }
        Command::Shoot { scene, json } => {
            let scene = match load(&scene) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            match shoot(&scene) {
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
    }
}

mod compare;

fn shoot(scene: &Scene) -> Result<Report, String> {
    elastocap_shoot::shoot(scene, &elastocap_shoot::ShootSettings::default())
        .map_err(|e| e.to_string())
}
