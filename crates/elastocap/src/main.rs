//! `elastocap`: the command line.
//!
//! Exit codes: 0 converged; 1 no equilibrium or not converged (the reason is
//! printed); 2 bad input (one line naming the field, the value and what is allowed).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use elastocap::load::{self, Overrides};
use elastocap::output::{fail, BAD_INPUT};
use elastocap::{compare, family, infer, solve, work_precision};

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

#[derive(clap::Args, Clone, Copy)]
struct MeshArgs {
    /// total element count (overrides the scene's [mesh] elements)
    #[arg(long)]
    elements: Option<usize>,
    /// refine until the estimated angle error is below this (radians; overrides [mesh] tolerance)
    #[arg(long)]
    tolerance: Option<f64>,
}

impl From<MeshArgs> for Overrides {
    fn from(m: MeshArgs) -> Overrides {
        Overrides {
            elements: m.elements,
            tolerance: m.tolerance,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Minimize the free energy H_T by finite elements (the built-in default scene without SCENE).
    Solve {
        /// scene file (TOML)
        scene: Option<PathBuf>,
        #[command(flatten)]
        mesh: MeshArgs,
        /// print one JSON object instead of a table
        #[arg(long)]
        json: bool,
        /// write the drop, wet and dry curves as CSV
        #[arg(long, value_name = "FILE.csv")]
        profile: Option<PathBuf>,
        /// draw the equilibrium to scale (PNG or SVG by the extension)
        #[arg(long, value_name = "FILE.png|FILE.svg")]
        plot: Option<PathBuf>,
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
    /// Solve the scene both ways and compare, quantity by quantity, against the error estimates.
    Verify {
        scene: Option<PathBuf>,
        #[command(flatten)]
        mesh: MeshArgs,
        #[arg(long)]
        json: bool,
    },
    /// The force-only family of §4: the FE with the contact line's reference radius A frozen
    /// at N values in [A0, A1], each member beside the shooting family member of the same A.
    Family {
        scene: Option<PathBuf>,
        /// A0:A1:N
        #[arg(long, value_name = "A0:A1:N")]
        contact_reference: String,
        #[arg(long)]
        json: bool,
    },
    /// What accuracy costs: the FE on a ladder of meshes against the shooting
    /// solution, with the error of each quantity and the solve time.
    WorkPrecision {
        scene: Option<PathBuf>,
        /// comma-separated element counts
        #[arg(long, default_value = "100,200,400,800,1600,3200")]
        meshes: String,
        #[arg(long)]
        json: bool,
    },
    /// Fit the [free] parameters of SCENE to measured drops (angles, radii, heights or a
    /// profile): bounded Gauss-Newton with QP steps; estimates with standard errors.
    Infer {
        scene: Option<PathBuf>,
        /// the measurements and the free parameters (TOML, docs/inverse.md)
        #[arg(long, value_name = "FILE.toml")]
        measured: PathBuf,
        #[arg(long)]
        json: bool,
        /// draw data vs fit (PNG or SVG by the extension)
        #[arg(long, value_name = "FILE.png|FILE.svg")]
        plot: Option<PathBuf>,
        /// Gauss-Newton iterations at most
        #[arg(long, default_value_t = 50)]
        max_iterations: usize,
        /// one line per iteration on stderr
        #[arg(long)]
        verbose: bool,
    },
    /// Print the built-in default scene file.
    DefaultScene,
}

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(code) | Err(code) => code,
    }
}

/// One command; an early `Err` is an exit code already explained on stderr.
fn run(command: Command) -> Result<ExitCode, ExitCode> {
    Ok(match command {
        Command::DefaultScene => {
            elastocap::output::print(elastocap_model::scene::DEFAULT_SCENE_TOML);
            ExitCode::SUCCESS
        }
        Command::Solve {
            scene,
            mesh,
            json,
            profile,
            plot,
            all_branches,
        } => {
            let path = scene;
            let scene = load::scene(&path, mesh.into())?;
            let units = load::units(&path)?;
            let out = solve::Outputs {
                json,
                profile,
                plot,
                units,
            };
            if all_branches {
                solve::all_branches(&scene, &out)
            } else {
                solve::run(&scene, &out)
            }
        }
        Command::Infer {
            scene,
            measured,
            json,
            plot,
            max_iterations,
            verbose,
        } => {
            let path = scene;
            let scene = load::scene(&path, Overrides::default())?;
            let units = load::units(&path)?;
            let args = infer::Args {
                measured,
                json,
                plot,
                max_iterations,
                verbose,
            };
            infer::run(&scene, units.as_ref(), &args)
        }
        Command::Shoot { scene, json } => {
            compare::shoot(&load::scene(&scene, Overrides::default())?, json)
        }
        Command::Verify { scene, mesh, json } => {
            compare::verify(&load::scene(&scene, mesh.into())?, json)
        }
        Command::Family {
            scene,
            contact_reference,
            json,
        } => {
            let scene = load::scene(&scene, Overrides::default())?;
            match family::parse_range(&contact_reference) {
                Ok(r) => family::run(&scene, r, json),
                Err(e) => fail(BAD_INPUT, e),
            }
        }
        Command::WorkPrecision {
            scene,
            meshes,
            json,
        } => {
            let scene = load::scene(&scene, Overrides::default())?;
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
                    work_precision::run(&scene, &m, json)
                }
                _ => fail(
                    BAD_INPUT,
                    format!(
                        "--meshes is not valid; allowed: comma-separated element counts from {} to {}",
                        elastocap_model::scene::MIN_ELEMENTS,
                        elastocap_model::scene::MAX_ELEMENTS
                    ),
                ),
            }
        }
    })
}
