//! `elastocap figures`: the paper's figures 3 and 5–10 regenerated from the
//! scene files in `data/scenes/paper/`, with no hand steps. Every curve is a
//! warm-started FE path (`curve.rs`); each figure is written at print size
//! (SVG, PDF and/or PNG), its caption (with the parameters) to
//! `captions.md`, and the key values docs/validation.md quotes go to
//! `values.json`, with FE–shooting cross-checks of selected points.

mod context;
mod crosscheck;
mod curve;
pub(crate) mod error;
mod fig10;
mod fig3;
mod fig5;
mod fig8;
mod fig9;
mod labels;
mod options;
mod scenes;
pub(crate) mod shape;
mod values;
mod volume;

use std::path::{Path, PathBuf};
use std::time::Instant;

use elastocap_fe::{Settings, Solver};
use elastocap_plot::Figure;
use serde_json::json;

pub use context::Sample;
pub use error::FigureError;
pub use options::{Options, DEFAULT_POINTS, POINTS_RANGE};
pub use scenes::{default_dir, PaperScenes, FILES};

use crate::output::{self, CommandResult, Output};
use crate::plot_args::PlotSpec;
use context::{Ctx, Made};

/// Everything `generate` made.
#[derive(Debug, Clone)]
pub struct Generated {
    /// the files written
    pub files: Vec<PathBuf>,
    /// the contents of values.json
    pub values: serde_json::Value,
    /// every point of every curve, for cold-solve checks
    pub samples: Vec<Sample>,
    /// one line per checked statement
    pub summary: Vec<String>,
    /// every figure drawn (file stem, figure), at the default print size
    pub figures: Vec<(&'static str, Figure)>,
    /// wall time (s)
    pub seconds: f64,
}

type Maker = fn(&mut Ctx) -> Result<Made, FigureError>;

/// Make every figure and values.json.
pub fn generate(opts: &Options) -> Result<Generated, FigureError> {
    let clock = Instant::now();
    opts.validate()?;
    let scenes = PaperScenes::load(&opts.scenes, opts.elements)?;
    std::fs::create_dir_all(&opts.out).map_err(|source| FigureError::Io {
        path: opts.out.clone(),
        source,
    })?;
    let mut ctx = Ctx {
        opts: opts.clone(),
        scenes,
        solver: Solver::new(Settings::default()).expect("default settings are valid"),
        samples: Vec::new(),
        checks: Vec::new(),
    };
    let makers: [Maker; 6] = [
        fig3::make,
        fig5::make,
        volume::make,
        fig8::make,
        fig9::make,
        fig10::make,
    ];
    let mut values = serde_json::Map::new();
    let (mut files, mut summary, mut timing) = (Vec::new(), Vec::new(), Vec::new());
    let mut captions = String::from(CAPTIONS_HEAD);
    let mut figures = Vec::new();
    for make in makers {
        let t = Instant::now();
        let made = make(&mut ctx)?;
        let solved = t.elapsed().as_secs_f64();
        for (stem, fig, caption) in &made.figures {
            files.extend(write(fig, &opts.out, stem, &opts.plot)?);
            captions.push_str(&format!("**{stem}.** {caption}\n\n"));
            figures.push((*stem, fig.clone()));
        }
        timing.push(format!(
            "{}: {:.2} s ({:.2} s solving)",
            made.name,
            t.elapsed().as_secs_f64(),
            solved
        ));
        summary.extend(made.summary);
        values.insert(made.name.to_string(), made.values);
    }
    let t = Instant::now();
    let checks = crosscheck::run(&ctx.checks);
    summary.push(crosscheck::summary(&checks));
    timing.push(format!("cross-checks: {:.2} s", t.elapsed().as_secs_f64()));
    values.insert("cross_checks".into(), checks);
    values.insert(
        "settings".into(),
        json!({
            "elements": opts.elements,
            "points_per_curve": opts.points,
            "omega2_gamma_sv_young": "omega2 = 10, gamma_sv = 0.5, Young angle 75 deg unless a scene says otherwise",
            "scene_files": FILES,
            "tensions": if opts.normalize { "T / T0" } else { "T" },
        }),
    );
    summary.push(format!("timing: {}", timing.join("; ")));
    let values = serde_json::Value::Object(values);
    let path = opts.out.join("values.json");
    std::fs::write(&path, output::json(&values)).map_err(|source| FigureError::Io {
        path: path.clone(),
        source,
    })?;
    files.push(path);
    let path = opts.out.join("captions.md");
    std::fs::write(&path, captions).map_err(|source| FigureError::Io {
        path: path.clone(),
        source,
    })?;
    files.push(path);
    Ok(Generated {
        files,
        values,
        samples: ctx.samples,
        summary,
        figures,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// The head of captions.md.
const CAPTIONS_HEAD: &str =
    "# Captions\n\nWritten by `elastocap figures` with the figures beside this file; the \
parameters of each figure are here, not in the figure. Lengths in units of the clamp radius \
r0, tensions and surface energies in units of the drop's surface tension gamma (the paper's \
bars), angles in degrees.\n\n";

/// Render `fig` as `out/stem.ext` for each format of `spec`.
fn write(
    fig: &Figure,
    out: &Path,
    stem: &str,
    spec: &PlotSpec,
) -> Result<Vec<PathBuf>, FigureError> {
    spec.write_all(fig, out, stem)
        .map_err(|(path, message)| FigureError::Plot { path, message })
}

/// `elastocap figures`.
pub fn run(opts: &Options) -> CommandResult {
    let g = generate(opts)?;
    let mut o = Output::new();
    for line in &g.summary {
        o.line(line);
    }
    o.line(&format!(
        "wrote {} files to {} in {:.1} s ({} elements, {} points per curve)",
        g.files.len(),
        opts.out.display(),
        g.seconds,
        opts.elements,
        opts.points
    ));
    Ok(o)
}
