//! `elastocap`: the command line.
//!
//! Parse -> call -> print: the commands' logic is `elastocap_app`, which
//! returns each command's output (or error) as a value; only this file
//! prints it and decides the exit code.
//!
//! Exit codes: 0 converged; 1 no equilibrium or not converged (the reason is
//! printed); 2 bad input (one line naming the field, the value and what is
//! allowed), or the results could not be written; 3 no verdict (`verify`).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use elastocap::output::{self, fail, BAD_INPUT};
use elastocap::plot_args::PlotArgs;
use elastocap::{arg_values, fit_image, log_sink, progress, sweep_args};
use elastocap_app::load::{self, Overrides};
use elastocap_app::output::{AppError, CommandResult, Output};
use elastocap_app::{compare, family, figures, infer, solve, sweep, work_precision};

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
    #[arg(long, value_parser = arg_values::element_count)]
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
        /// draw the equilibrium to scale (PNG, SVG or PDF by the extension)
        #[arg(long, value_name = "FILE.pdf|FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
        #[command(flatten)]
        figure: PlotArgs,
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
    /// What accuracy costs: error against solve time for the FE (raw and
    /// extrapolated, over a ladder of meshes) and the shooting solver (over
    /// its tolerances), against a tight shooting reference.
    WorkPrecision {
        scene: Option<PathBuf>,
        /// comma-separated element counts of the FE ladder
        #[arg(long, default_value = "50,100,200,400,800,1600,3200,6400,12800,25600")]
        meshes: String,
        /// comma-separated shooting tolerances (rtol = atol)
        #[arg(
            long,
            default_value = "1e-4,1e-5,1e-6,1e-7,1e-8,1e-9,1e-10,1e-11,1e-12"
        )]
        rtols: String,
        /// tolerance of the shooting reference
        #[arg(long, default_value_t = work_precision::REFERENCE_RTOL)]
        reference_rtol: f64,
        /// runs of a short solve (the median time is kept)
        #[arg(long, default_value_t = 7)]
        repeats: usize,
        /// skip the `--tolerance` solves of the "needed" table
        #[arg(long)]
        no_tolerance_route: bool,
        /// draw the diagram (PNG, SVG or PDF by the extension; may be repeated)
        #[arg(long, value_name = "FILE.pdf|FILE.svg|FILE.png")]
        plot: Vec<PathBuf>,
        #[command(flatten)]
        figure: PlotArgs,
        /// also write every point as JSON to this file
        #[arg(long, value_name = "FILE.json")]
        save_json: Option<PathBuf>,
        /// print every point as JSON instead of Markdown tables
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
        /// draw data vs fit (PNG, SVG or PDF by the extension)
        #[arg(long, value_name = "FILE.pdf|FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
        #[command(flatten)]
        figure: PlotArgs,
        /// Gauss-Newton iterations at most
        #[arg(long, default_value_t = 50)]
        max_iterations: usize,
        /// one line per iteration on stderr
        #[arg(long)]
        verbose: bool,
    },
    /// Follow the scene through the values of one parameter (a path), or two (a grid of
    /// paths): sweep.csv, sweep.json and, with --plot, figures. `sweep --merge DIR...`
    /// joins the parts of a sharded grid; `sweep --rerun DIR/sweep.json` repeats a run.
    Sweep(sweep_args::Args),
    /// Regenerate the paper's figures 3 and 5-10 from the scene files in
    /// data/scenes/paper/ (warm-started paths), with values.json of the key values.
    Figures {
        /// output folder
        #[arg(long, default_value = "docs/figures")]
        out: PathBuf,
        #[command(flatten)]
        figure: PlotArgs,
        /// draw the tensions of Figs 9(a) and 10(b) as T / T0 (the paper draws T)
        #[arg(long)]
        normalize: bool,
        /// elements of every solve (default 400)
        #[arg(long)]
        elements: Option<usize>,
        /// folder of the paper scene files (default data/scenes/paper)
        #[arg(long)]
        scenes: Option<PathBuf>,
    },
    /// Fit side-view photographs of drops (pendant from a needle, sessile on a plane):
    /// surface tension, volume, area, Bond and Worthington numbers, contact angle, each with
    /// a standard error; frames in order, `--shard K/N` and `--merge` (docs/photographs.md).
    FitImage(fit_image::Args),
    /// Print the built-in default scene file.
    DefaultScene,
}

fn main() -> ExitCode {
    log_sink::install();
    let cli = match parse() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let code = match cli.command {
        Command::FitImage(args) => match fit_image::run(&args) {
            Ok(code) | Err(code) => code,
        },
        command => output::show(run(command)),
    };
    // the exit code decided here: a closed pipe (`| head`) is quiet and
    // not a failure; any other failed write of the results is
    match output::write_error() {
        None => code,
        Some((std::io::ErrorKind::BrokenPipe, _)) => ExitCode::SUCCESS,
        Some((_, message)) => fail(
            BAD_INPUT,
            format!("cannot write the results to stdout: {message}"),
        ),
    }
}

/// The arguments, or their error in one line (exit 2): clap's message and
/// where the options are listed. Help and version print as clap prints
/// them; a negative number is a value (`--elements -1` is out of range,
/// not an unknown argument).
fn parse() -> Result<Cli, ExitCode> {
    use clap::{CommandFactory, FromArgMatches};
    let mut cmd = Cli::command();
    let names: Vec<String> = cmd
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    for name in &names {
        cmd = cmd.mut_subcommand(name, |s| s.allow_negative_numbers(true));
    }
    let parsed = cmd
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m));
    parsed.map_err(|e| {
        if !e.use_stderr()
            || e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
        {
            e.exit()
        }
        let text = e.render().to_string();
        let first = text.lines().next().unwrap_or("error: bad arguments");
        let first = first.strip_prefix("error: ").unwrap_or(first);
        let command = match std::env::args().nth(1) {
            Some(c) if names.contains(&c) => format!("elastocap {c}"),
            _ => "elastocap".to_string(),
        };
        fail(
            BAD_INPUT,
            format!("{first} (`{command} --help` lists the options)"),
        )
    })
}

/// A comma-separated list; `None` when an item does not parse.
fn list<T: std::str::FromStr>(text: &str) -> Option<Vec<T>> {
    text.split(',').map(|x| x.trim().parse().ok()).collect()
}

/// Bad input said in one line.
fn bad(message: String) -> AppError {
    AppError::BadInput(message)
}

/// One command (all but `fit-image`): its output or its error.
fn run(command: Command) -> CommandResult {
    match command {
        Command::DefaultScene => Ok(Output::success(elastocap_model::scene::DEFAULT_SCENE_TOML)),
        Command::Solve {
            scene,
            mesh,
            json,
            profile,
            plot,
            figure,
            all_branches,
        } => {
            let plot_spec = figure.spec_for_files(plot.as_slice()).map_err(bad)?;
            let (scene, units) = load::scene_file(&scene, mesh.into())?;
            let out = solve::Outputs {
                json,
                profile,
                plot,
                plot_spec,
                units,
            };
            solve_scene(&scene, &out, all_branches)
        }
        Command::Infer {
            scene,
            measured,
            json,
            plot,
            figure,
            max_iterations,
            verbose,
        } => {
            let plot_spec = figure.spec_for_files(plot.as_slice()).map_err(bad)?;
            let (scene, units) = load::scene_file(&scene, Overrides::default())?;
            load::fe_supported(&scene, "infer")?;
            let args = infer::Args {
                measured,
                json,
                plot,
                plot_spec,
                max_iterations,
                verbose,
            };
            infer::run(&scene, units.as_ref(), &args)
        }
        Command::FitImage(_) => unreachable!("fit-image is run by main"),
        Command::Sweep(args) => sweep::run(
            &(&args).into(),
            &std::env::args().collect::<Vec<_>>(),
            &progress::Bar::new(),
        ),
        Command::Figures {
            out,
            figure,
            normalize,
            elements,
            scenes,
        } => {
            let mut opts = figures::Options::new(out);
            opts.plot = figure
                .spec_for_dir(&[elastocap_plot::Format::Svg, elastocap_plot::Format::Png])
                .map_err(bad)?;
            elastocap_app::plot_args::check_dir("--out", &opts.out).map_err(bad)?;
            opts.normalize = normalize;
            opts.elements = elements.unwrap_or(opts.elements);
            opts.scenes = scenes.unwrap_or(opts.scenes);
            figures::run(&opts)
        }
        Command::Shoot { scene, json } => {
            let (scene, units) = load::scene_file(&scene, Overrides::default())?;
            // SI beside the results of the scenes only `shoot` solves yet
            let units = units.filter(|_| scene.fe_unsupported().is_some());
            Ok(compare::shoot(&scene, json, units.as_ref()))
        }
        Command::Verify { scene, mesh, json } => {
            let scene = load::scene(&scene, mesh.into())?;
            if scene.fe_unsupported().is_some() {
                return elastocap_app::verify_pinned::verify_pinned(&scene, json);
            }
            compare::verify(&scene, json)
        }
        Command::Family {
            scene,
            contact_reference,
            json,
        } => {
            let scene = load::scene(&scene, Overrides::default())?;
            load::fe_supported(&scene, "family")?;
            let range = family::parse_range(&contact_reference)?;
            Ok(family::run(&scene, range, json))
        }
        Command::WorkPrecision {
            scene,
            meshes,
            rtols,
            reference_rtol,
            repeats,
            no_tolerance_route,
            plot,
            figure,
            save_json,
            json,
        } => {
            let plot_spec = figure.spec_for_files(&plot).map_err(bad)?;
            let scene = load::scene(&scene, Overrides::default())?;
            load::fe_supported(&scene, "work-precision")?;
            let mut opts = work_precision_options(&meshes, &rtols, reference_rtol, repeats)?;
            opts.tolerance_route = !no_tolerance_route;
            let out = work_precision::Outputs {
                plots: plot,
                plot_spec,
                json_file: save_json,
                json,
            };
            work_precision::run(&scene, &opts, &out)
        }
    }
}

/// `solve`: a pinned line's constrained minimum, every branch, or the one
/// from small drops.
fn solve_scene(
    scene: &elastocap_model::Scene,
    out: &solve::Outputs,
    all_branches: bool,
) -> CommandResult {
    // a pinned line (on a membrane, a plane, a needle's rim): the FE's
    // constrained minimum
    if let Some(result) = solve::pinned(scene, out, all_branches) {
        return result;
    }
    if all_branches {
        solve::all_branches(scene, out)
    } else {
        solve::run(scene, out)
    }
}

/// The checked options of `work-precision` (the tolerance route on).
fn work_precision_options(
    meshes: &str,
    rtols: &str,
    reference_rtol: f64,
    repeats: usize,
) -> Result<work_precision::Options, AppError> {
    let (lo, hi) = (
        elastocap_model::scene::MIN_ELEMENTS,
        elastocap_model::scene::MAX_ELEMENTS,
    );
    let meshes: Vec<usize> = list(meshes)
        .filter(|m| !m.is_empty() && m.iter().all(|n| (lo..=hi).contains(n)))
        .ok_or_else(|| AppError::Invalid {
            field: "--meshes".into(),
            value: format!("{meshes:?}"),
            allowed: format!("comma-separated element counts from {lo} to {hi}"),
        })?;
    let tol_ok = |t: &f64| (1e-15..=1e-3).contains(t);
    let rtols: Vec<f64> = list(rtols)
        .filter(|r| !r.is_empty() && r.iter().all(tol_ok))
        .ok_or_else(|| AppError::Invalid {
            field: "--rtols".into(),
            value: format!("{rtols:?}"),
            allowed: "comma-separated tolerances from 1e-15 to 1e-3".into(),
        })?;
    if !tol_ok(&reference_rtol) {
        return Err(AppError::OutOfRange {
            field: "--reference-rtol".into(),
            value: reference_rtol.to_string(),
            allowed: "1e-15 to 1e-3".into(),
        });
    }
    if !(1..=100).contains(&repeats) {
        return Err(AppError::OutOfRange {
            field: "--repeats".into(),
            value: repeats.to_string(),
            allowed: "1 to 100".into(),
        });
    }
    Ok(work_precision::Options {
        meshes,
        rtols,
        reference_rtol,
        repeats,
        tolerance_route: true,
    })
}
