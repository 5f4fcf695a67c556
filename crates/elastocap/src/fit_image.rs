//! `elastocap fit-image`: side-view photographs to surface tension,
//! volume and contact angle (elastocap-photo), one frame or a folder in
//! order, with `--shard K/N` blocks, `--merge` of their parts and a
//! `--timeline` CSV. A thin front-end: the fits, the warm starts and the
//! fold live in the library.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use elastocap_image::{Expect, OutlineSettings, ReadLimits, Roi};
use elastocap_photo::{
    fit_paths_with, mark_fold, BatchSettings, FrameResult, FrameView, MembraneSetup, PhotoSettings,
};
use elastocap_plot::Format;
use indicatif::{ProgressBar, ProgressStyle};

use crate::output::{fail, json, print, println, BAD_INPUT, NO_EQUILIBRIUM};
use elastocap_app::fit_image::{frames, line, read_parts, shard, timeline};
use elastocap_app::plot_args::{check_dir, PlotSpec};

/// `fit-image`'s arguments.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// image files or folders of them (fitted in the order given, a folder's files by name)
    pub images: Vec<PathBuf>,
    /// the needle's outer diameter, mm (the scale from its walls)
    #[arg(long, value_name = "MM")]
    pub needle_diameter_mm: Option<f64>,
    /// the scale, px per mm (instead of the needle)
    #[arg(long, value_name = "PX")]
    pub px_per_mm: Option<f64>,
    /// the drop's density, kg/m^3 (needed for the surface tension)
    #[arg(long, value_name = "KG_M3")]
    pub density: Option<f64>,
    /// the surrounding fluid's density, kg/m^3
    #[arg(long, value_name = "KG_M3", default_value_t = 1.2)]
    pub outer_density: f64,
    /// gravity, m/s^2 (give the local value for < 0.05%)
    #[arg(long, value_name = "M_S2", default_value_t = 9.80665)]
    pub gravity: f64,
    /// search only this region of every frame: x,y,w,h px
    #[arg(long, value_name = "X,Y,W,H")]
    pub roi: Option<String>,
    /// print a JSON array, one object per image
    #[arg(long, conflicts_with = "jsonl")]
    pub json: bool,
    /// print one JSON object a line as each frame is done
    #[arg(long)]
    pub jsonl: bool,
    /// write one CSV row per frame
    #[arg(long, value_name = "FILE.csv")]
    pub timeline: Option<PathBuf>,
    /// seconds between frames (the timeline's time column)
    #[arg(long, value_name = "S")]
    pub interval_s: Option<f64>,
    /// fit only the K-th of N contiguous blocks of the frames (1-based)
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// threads fitting frames at once (default: the machine's cores; the rows are
    /// the same for any count)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=elastocap_app::sweep::MAX_THREADS as i64))]
    pub threads: Option<u32>,
    /// join the outputs (--json or --jsonl files) of the shards, in frame order
    #[arg(long, value_name = "PART", num_args = 1..)]
    pub merge: Vec<PathBuf>,
    /// per frame a figure in DIR: the image, edge points, fitted outline, needle or
    /// baseline, residuals and the fitted numbers (png by default; svg too)
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::plot_args::PlotArgs,
    /// the membrane form: the membrane scene (with [units]) whose [free] parameters
    /// the photograph determines (needs --measured and --px-per-mm)
    #[arg(long, value_name = "FILE.toml")]
    pub scene: Option<PathBuf>,
    /// the membrane form's measured file: its [free] table (names and bounds as
    /// `infer` reads them) and at most one [[experiment]] of scene overrides (the start)
    #[arg(long, value_name = "FILE.toml")]
    pub measured: Option<PathBuf>,
}

fn bad(message: impl std::fmt::Display) -> ExitCode {
    fail(BAD_INPUT, message)
}

fn write_file(path: &Path, text: &str, what: &str) -> Result<(), ExitCode> {
    std::fs::File::create(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|e| bad(format!("{what} {}: cannot write it ({e})", path.display())))
}

/// The membrane form's set-up from `--scene`, `--measured`, `--px-per-mm`.
fn membrane_setup(args: &Args) -> Result<Option<MembraneSetup>, ExitCode> {
    let (scene, measured) =
        match (&args.scene, &args.measured) {
            (None, None) => return Ok(None),
            (Some(s), Some(m)) => (s, m),
            (Some(_), None) => return Err(bad(
                "--scene needs --measured FREE.toml: its [free] table names the parameters the \
                 photograph determines (as `elastocap infer` reads it)",
            )),
            (None, Some(_)) => {
                return Err(bad(
                    "--measured needs --scene SCENE.toml: the membrane scene the photograph shows",
                ))
            }
        };
    if args.needle_diameter_mm.is_some() || args.density.is_some() {
        return Err(bad(
            "--needle-diameter-mm/--density: with --scene the scene's [units] give the densities \
             and gravity, and --px-per-mm the scale; leave them out",
        ));
    }
    MembraneSetup::from_files(scene, measured, args.px_per_mm)
        .map(Some)
        .map_err(bad)
}

/// Run the command.
pub fn run(args: &Args) -> Result<ExitCode, ExitCode> {
    let membrane = membrane_setup(args)?;
    let plot = plot_spec(args)?;
    if let Some(dt) = args.interval_s {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(bad(format!(
                "--interval-s = {dt} is not valid; allowed: seconds > 0"
            )));
        }
    }
    let rows = if !args.merge.is_empty() {
        merged_rows(args)?
    } else {
        fitted_rows(args, membrane, &plot)?
    };
    if let Some(path) = &args.timeline {
        write_file(path, &timeline(&rows), "--timeline")?;
    }
    if args.json {
        print(&json(&rows));
    } else if !args.jsonl {
        for r in &rows {
            println(&line(r));
        }
        if let Some(r) = rows.iter().find(|r| r.last_before_fold == Some(true)) {
            println(&format!(
                "the last frame before the fold (detachment): frame {} ({})",
                r.frame, r.image
            ));
        }
    }
    for r in rows.iter().filter(|r| r.status != "converged") {
        if args.json || args.jsonl {
            eprintln!("{}", r.message.as_deref().unwrap_or(&r.status));
        }
    }
    Ok(
        if rows.iter().any(|r| r.status == "failed" && is_input(r)) {
            ExitCode::from(BAD_INPUT)
        } else if rows.iter().all(|r| r.status == "converged") {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(NO_EQUILIBRIUM)
        },
    )
}

/// `--merge`: the parts' rows joined, the fold marked.
fn merged_rows(args: &Args) -> Result<Vec<FrameResult>, ExitCode> {
    if !args.images.is_empty() || args.shard.is_some() {
        return Err(bad(
            "--merge joins the parts' outputs: give no images and no --shard with it",
        ));
    }
    let mut rows = read_parts(&args.merge).map_err(bad)?;
    mark_fold(&mut rows);
    if args.jsonl {
        for r in &rows {
            println(&serde_json::to_string(r).expect("rows serialize"));
        }
    }
    Ok(rows)
}

/// The rows of the images fitted (this shard's), written as they finish
/// with `--jsonl`, each drawn with `--plot`.
fn fitted_rows(
    args: &Args,
    membrane: Option<MembraneSetup>,
    plot: &Option<(PathBuf, PlotSpec)>,
) -> Result<Vec<FrameResult>, ExitCode> {
    if args.images.is_empty() {
        return Err(bad(
            "fit-image: give at least one image (or --merge PART...)",
        ));
    }
    let settings = batch_settings(args, membrane)?;
    let all = frames(&args.images).map_err(bad)?;
    let (lo, hi) = match &args.shard {
        Some(s) => shard(s, all.len()).map_err(bad)?,
        None => (0, all.len()),
    };
    let frames = &all[lo..hi];
    let bar = if frames.len() > 1 && !args.jsonl {
        let b = ProgressBar::new(frames.len() as u64);
        if let Ok(s) = ProgressStyle::with_template(
            "{elapsed_precise} [{bar:32}] {pos}/{len} frames, eta {eta}",
        ) {
            b.set_style(s.progress_chars("=> "));
        }
        b
    } else {
        ProgressBar::hidden()
    };
    let jsonl = args.jsonl;
    let mut plot_error = None;
    let rows = fit_paths_with(frames, lo, &settings, |r, view| {
        bar.inc(1);
        if jsonl {
            println(&serde_json::to_string(r).expect("rows serialize"));
        }
        if let (Some((dir, spec)), Some(v), true) = (plot, view, plot_error.is_none()) {
            plot_error = plot_frame(dir, spec, r, &v).err();
        }
    });
    bar.finish_and_clear();
    if let Some(e) = plot_error {
        return Err(bad(e));
    }
    if rows.len() == 1 && rows[0].status != "converged" && !args.json && !args.jsonl {
        // one frame: its reason is the one line
        let r = &rows[0];
        let code = if r.status == "failed" && is_input(r) {
            BAD_INPUT
        } else {
            NO_EQUILIBRIUM
        };
        return Err(fail(code, r.message.as_deref().unwrap_or("failed")));
    }
    Ok(rows)
}

/// The settings of a batch: the outline (`--roi`, the scale), the
/// densities and gravity, the membrane form's set-up.
fn batch_settings(args: &Args, membrane: Option<MembraneSetup>) -> Result<BatchSettings, ExitCode> {
    let roi = match &args.roi {
        Some(t) => Some(t.parse::<Roi>().map_err(|e| bad(format!("--roi: {e}")))?),
        None => None,
    };
    let photo = PhotoSettings {
        density_kg_m3: args.density,
        outer_density_kg_m3: args.outer_density,
        gravity_m_s2: args.gravity,
        ..Default::default()
    };
    photo.check().map_err(bad)?;
    let outline = OutlineSettings {
        expect: if membrane.is_some() {
            Expect::Membrane
        } else {
            Expect::Auto
        },
        roi,
        needle_diameter_mm: args.needle_diameter_mm,
        px_per_mm: args.px_per_mm,
        ..Default::default()
    };
    Ok(BatchSettings {
        outline,
        photo,
        limits: ReadLimits::default(),
        interval_s: args.interval_s,
        membrane,
        threads: args.threads.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |n| n as usize,
        ),
    })
}

/// `--plot DIR` and the figure options, checked before any frame.
fn plot_spec(args: &Args) -> Result<Option<(PathBuf, PlotSpec)>, ExitCode> {
    let Some(dir) = &args.plot else {
        return Ok(None);
    };
    if !args.merge.is_empty() {
        return Err(bad(
            "--plot draws the frames fitted: it cannot go with --merge",
        ));
    }
    check_dir("--plot", dir).map_err(bad)?;
    let spec = args.figure.spec_for_dir(&[Format::Png]).map_err(bad)?;
    if spec.formats.contains(&Format::Pdf) {
        return Err(bad(
            "--format pdf: a frame's figure holds the photograph, which the PDF writer cannot \
             embed; allowed: png, svg",
        ));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| bad(format!("--plot {}: cannot create it ({e})", dir.display())))?;
    Ok(Some((dir.clone(), spec)))
}

/// One frame's figure, `DIR/NNNNN-STEM.EXT`.
fn plot_frame(dir: &Path, spec: &PlotSpec, row: &FrameResult, v: &FrameView) -> Result<(), String> {
    let Some(outline) = v.outline else {
        return Ok(());
    };
    let fig = match v.membrane {
        Some(m) => elastocap_photo::figure::membrane_figure(v.frame, outline, m, row),
        None => elastocap_photo::figure::frame_figure(v.frame, outline, v.fit, row),
    };
    let stem = Path::new(&row.image)
        .file_stem()
        .map_or("frame".into(), |s| s.to_string_lossy().into_owned());
    spec.write_all(&fig, dir, &format!("{:05}-{stem}", row.frame))
        .map(|_| ())
        .map_err(|(p, e)| format!("--plot {}: {e}", p.display()))
}

/// Whether a failed row's reason is the image itself (exit 2), not the fit.
fn is_input(r: &FrameResult) -> bool {
    r.message
        .as_deref()
        .is_some_and(|m| !m.contains("the profile fit failed"))
}
