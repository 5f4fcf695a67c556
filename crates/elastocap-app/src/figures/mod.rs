//! `elastocap figures`: the paper's figures 3 and 5–10 regenerated from the
//! scene files in `data/scenes/paper/`, with no hand steps. Every curve is a
//! warm-started FE path (`curve.rs`); each figure is written at print size
//! (SVG, PDF and/or PNG), its caption (with the parameters) to
//! `captions.md`, and the key values docs/validation.md quotes go to
//! `values.json`, with FE–shooting cross-checks of selected points.

mod crosscheck;
mod curve;
mod error;
mod fig10;
mod fig3;
mod fig5;
mod fig8;
mod fig9;
mod labels;
mod scenes;
pub(crate) mod shape;
mod volume;

use std::path::{Path, PathBuf};
use std::time::Instant;

use elastocap_fe::{Settings, Solver};
use elastocap_model::{Parameter, Report, Scene};
use elastocap_plot::Figure;
use serde_json::json;

pub use error::FigureError;
pub use scenes::{default_dir, PaperScenes, FILES};

use crate::output::{self, CommandResult, Output};
use crate::plot_args::PlotSpec;
use curve::{Point, Traced};

/// Points per curve of the command (the paper's curves are smooth at this density).
pub const DEFAULT_POINTS: usize = 60;
/// Allowed points per curve.
pub const POINTS_RANGE: (usize, usize) = (4, 400);

/// What to generate, and where.
#[derive(Debug, Clone)]
pub struct Options {
    /// output folder (figures and values.json)
    pub out: PathBuf,
    /// folder of the paper scene files
    pub scenes: PathBuf,
    /// size, lettering, colours and formats of the figures
    pub plot: PlotSpec,
    /// tensions of Figs 9(a) and 10(b) as T / T0 (the paper draws T)
    pub normalize: bool,
    /// elements of every solve
    pub elements: usize,
    /// points per curve: [`DEFAULT_POINTS`] for the command, fewer in tests
    pub points: usize,
    /// compare selected points with the shooting solver
    pub cross_check: bool,
}

impl Options {
    /// The command's defaults, writing to `out`.
    pub fn new(out: impl Into<PathBuf>) -> Options {
        Options {
            out: out.into(),
            scenes: default_dir(),
            plot: PlotSpec::default(),
            normalize: false,
            elements: elastocap_model::scene::DEFAULT_ELEMENTS,
            points: DEFAULT_POINTS,
            cross_check: true,
        }
    }

    fn validate(&self) -> Result<(), FigureError> {
        use elastocap_model::scene::{MAX_ELEMENTS, MIN_ELEMENTS};
        if !(MIN_ELEMENTS..=MAX_ELEMENTS).contains(&self.elements) {
            return Err(FigureError::Option {
                option: "--elements",
                value: self.elements.to_string(),
                allowed: format!(
                    "a whole number of elements from {MIN_ELEMENTS} to {MAX_ELEMENTS}"
                ),
            });
        }
        if !(POINTS_RANGE.0..=POINTS_RANGE.1).contains(&self.points) {
            return Err(FigureError::Option {
                option: "points",
                value: self.points.to_string(),
                allowed: format!("{} to {} points per curve", POINTS_RANGE.0, POINTS_RANGE.1),
            });
        }
        Ok(())
    }
}

/// A point of a figure's data: its scene (with the element count) and
/// report, to be checked against a cold solve.
#[derive(Debug, Clone)]
pub struct Sample {
    pub figure: &'static str,
    pub curve: String,
    pub scene: Scene,
    /// the force-only family members of Fig 3 hold A here
    pub frozen_contact_reference: Option<f64>,
    pub report: Report,
}

/// Everything `generate` made.
#[derive(Debug, Clone)]
pub struct Generated {
    pub files: Vec<PathBuf>,
    /// the contents of values.json
    pub values: serde_json::Value,
    pub samples: Vec<Sample>,
    /// one line per checked statement
    pub summary: Vec<String>,
    /// every figure drawn (file stem, figure), at the default print size
    pub figures: Vec<(&'static str, Figure)>,
    pub seconds: f64,
}

/// What one figure made: images (file stem, figure, caption), key values, summary lines.
struct Made {
    name: &'static str,
    figures: Vec<(&'static str, Figure, String)>,
    values: serde_json::Value,
    summary: Vec<String>,
}

/// Shared state of one run: the scenes, one solver (its symbolic
/// factorizations reused across curves), the samples and pending checks.
struct Ctx {
    opts: Options,
    scenes: PaperScenes,
    solver: Solver,
    samples: Vec<Sample>,
    checks: Vec<crosscheck::Pending>,
}

impl Ctx {
    /// Follow `scene` through `values` of `p`, keeping every point as a sample.
    fn trace(
        &mut self,
        figure: &'static str,
        curve: &str,
        scene: &Scene,
        p: Parameter,
        values: &[f64],
        log: bool,
    ) -> Result<Traced, FigureError> {
        let t = curve::trace(&mut self.solver, scene, p, values, log)
            .map_err(|source| FigureError::Solve { figure, source })?;
        for pt in t.points() {
            self.samples.push(Sample {
                figure,
                curve: curve.to_string(),
                scene: pt.solution.scene().clone(),
                frozen_contact_reference: None,
                report: pt.report.clone(),
            });
        }
        Ok(t)
    }

    /// Compare `p` with the shooting solver at the end of the run.
    fn cross_check(&mut self, label: impl Into<String>, p: &Point) {
        if self.opts.cross_check {
            self.checks.push(crosscheck::Pending {
                label: label.into(),
                scene: p.solution.scene().clone(),
                fe: p.report.clone(),
            });
        }
    }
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

/// A missed point that a figure needs, as an error.
fn missing(figure: &'static str, t: &Traced, value: f64) -> FigureError {
    let why = t
        .missed()
        .find(|m| m.value == value)
        .map_or("not reached".to_string(), |m| match &m.reason {
            Some(r) => r.to_string(),
            None => m.status.clone(),
        });
    FigureError::Missing {
        figure,
        at: format!("{} = {}", t.parameter, labels::num(value)),
        why,
    }
}
