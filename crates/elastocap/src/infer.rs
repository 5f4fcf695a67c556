//! `elastocap infer SCENE --measured FILE.toml`: fit the `[free]`
//! parameters to the measured drops (elastocap-infer), print the estimates
//! (table or JSON) and plot data vs fit.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use elastocap_infer::measured::Observable;
use elastocap_infer::residuals::RowKind;
use elastocap_infer::{FitOptions, Inference, Measured};
use elastocap_model::units::Conversion;
use elastocap_model::{Curve as Part, Scene};
use elastocap_plot::{Axes, Curve, Dash, Figure, Marker, MarkerShape, Style};

use crate::output::{self, fail, BAD_INPUT, NO_EQUILIBRIUM};

/// What `infer` reads and writes.
#[derive(Debug, Clone)]
pub struct Args {
    pub measured: PathBuf,
    pub json: bool,
    pub plot: Option<PathBuf>,
    pub max_iterations: usize,
    pub verbose: bool,
}

/// Run a fit. Exit 0 converged, 1 not (the status and why), 2 bad input.
pub fn run(scene: &Scene, units: Option<&Conversion>, args: &Args) -> ExitCode {
    let measured = match Measured::from_file_in(&args.measured, units.map(|c| &c.units)) {
        Ok(m) => m,
        Err(e) => return fail(BAD_INPUT, e),
    };
    let options = FitOptions {
        max_iterations: args.max_iterations,
        verbose: args.verbose,
    };
    let inf = match elastocap_infer::infer(scene, &measured, units.map(|c| &c.units), &options) {
        Ok(i) => i,
        Err(e) => return fail(BAD_INPUT, e),
    };
    if args.json {
        output::print(&output::json(&inf.report));
    } else {
        if let Some(c) = units {
            output::print(&c.to_table());
        }
        output::print(&inf.report.to_table());
    }
    if let Some(path) = &args.plot {
        if let Err(e) = plot(&inf, path) {
            return fail(BAD_INPUT, format!("cannot plot {}: {e}", path.display()));
        }
    }
    match inf.report.message {
        None => ExitCode::SUCCESS,
        Some(m) => fail(NO_EQUILIBRIUM, m),
    }
}

/// The plot label of a measured quantity.
fn symbol(kind: &RowKind) -> &'static str {
    match kind {
        RowKind::Quantity(Observable::ThetaD) => "θ_d",
        RowKind::Quantity(Observable::ThetaWm) => "θ_{wm}",
        RowKind::Quantity(Observable::ThetaDm) => "θ_{dm}",
        RowKind::Quantity(Observable::ContactRadius) => "a",
        RowKind::Quantity(Observable::ApexHeight) => "z_{apex}",
        RowKind::Quantity(Observable::CentreDeflection) => "z_{centre}",
        RowKind::ProfilePoint(..) => "profile",
    }
}

fn markers(shape: MarkerShape, filled: bool) -> Style {
    Style {
        width: 0.0,
        ..Style::default()
    }
    .with_marker(Marker::new(shape, filled).on_every_point())
}

/// The fitted shapes of every experiment with the measured points on them:
/// a profile's points, and the measured contact radius (on the fitted
/// triple point's height), apex height and centre deflection (at r = 0).
fn shape_panel(inf: &Inference, state: &elastocap_infer::residuals::State) -> Axes {
    let rows = &inf.model.rows;
    let mut shapes = Vec::new();
    for (e, sol) in state.solutions.iter().enumerate() {
        let rep = &state.reports[e];
        let prof = elastocap_fe::profile::profile(sol);
        shapes.push(elastocap_plot::Shape {
            j: prof.j,
            drop: prof.points(Part::Drop),
            wet: prof.points(Part::Wet),
            dry: prof.points(Part::Dry),
            theta_d_deg: rep.theta_d_deg,
            theta_wm_deg: rep.theta_wm_deg,
            theta_dm_deg: rep.theta_dm_deg,
            label: format!("fit, experiment {}", e + 1),
        });
    }
    let mut ax = elastocap_plot::shape_axes(&shapes, false);
    for e in 0..state.solutions.len() {
        let profile: Vec<[f64; 2]> = rows
            .iter()
            .filter(|r| r.experiment == e)
            .filter_map(|r| match r.kind {
                RowKind::ProfilePoint(_, q) => Some([q.r, q.z]),
                _ => None,
            })
            .collect();
        if !profile.is_empty() {
            ax.curves.push(
                Curve::new(format!("measured profile, experiment {}", e + 1), profile)
                    .with_style(markers(MarkerShape::Circle, false)),
            );
        }
        // the triple point's fitted height carries the measured radius
        let z_tp = state.solutions[e]
            .mesh
            .curves(&state.solutions[e].u)
            .wet
            .last()
            .map_or(0.0, |p| p[1]);
        let points: Vec<[f64; 2]> = rows
            .iter()
            .filter(|r| r.experiment == e)
            .filter_map(|r| match r.kind {
                // the shapes are drawn mirrored about r = 0: both sides
                RowKind::Quantity(Observable::ContactRadius) => {
                    Some(vec![[r.measured, z_tp], [-r.measured, z_tp]])
                }
                RowKind::Quantity(Observable::ApexHeight)
                | RowKind::Quantity(Observable::CentreDeflection) => Some(vec![[0.0, r.measured]]),
                _ => None,
            })
            .flatten()
            .collect();
        if !points.is_empty() {
            ax.curves.push(
                Curve::new(format!("measured, experiment {}", e + 1), points)
                    .with_style(markers(MarkerShape::Cross, false)),
            );
        }
    }
    ax
}

/// Data vs fit: the fitted shapes with the measured points on them, the
/// measured quantities with their error bars beside the fitted values, and
/// the normalized residuals.
pub fn plot(inf: &Inference, path: &Path) -> Result<(), String> {
    let Some(state) = &inf.fit.state else {
        return Err("no fitted state to plot (the start had no equilibrium)".into());
    };
    let rows = &inf.model.rows;
    let mut panels = vec![shape_panel(inf, state)];
    if !rows.iter().any(|r| matches!(r.kind, RowKind::Quantity(_))) {
        let mut fig = Figure::single(panels.remove(0));
        fig.size_px = [1200, 700];
        fig.fit_height().map_err(|e| e.to_string())?;
        return elastocap_plot::render(&fig, path).map_err(|e| e.to_string());
    }
    // the measured quantities: angles in one panel, lengths in another
    for (angles, y_label) in [(true, "angle [°]"), (false, "length / r₀")] {
        let idx: Vec<usize> = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| match r.kind {
                RowKind::Quantity(o) => {
                    matches!(
                        o,
                        Observable::ThetaD | Observable::ThetaWm | Observable::ThetaDm
                    ) == angles
                }
                _ => false,
            })
            .map(|(i, _)| i)
            .collect();
        if idx.is_empty() {
            continue;
        }
        let mut ax = Axes::new("measurement", y_label);
        let mut measured = Vec::new();
        let mut bars = Vec::new();
        let mut fitted = Vec::new();
        for (n, &i) in idx.iter().enumerate() {
            let x = n as f64 + 1.0;
            let r = &rows[i];
            measured.push([x, r.measured]);
            bars.extend([
                [x, r.measured - r.sd],
                [x, r.measured + r.sd],
                [f64::NAN, f64::NAN],
            ]);
            fitted.push([x + 0.15, state.fitted[i]]);
            ax.annotations.push(
                elastocap_plot::Annotation::new(
                    [x, r.measured],
                    format!("{}: {}", r.experiment + 1, symbol(&r.kind)),
                )
                .auto_placed(),
            );
        }
        ax.curves.push(
            Curve::new("measured ± sd", measured).with_style(markers(MarkerShape::Circle, true)),
        );
        ax.curves
            .push(Curve::new("", bars).with_style(Style::line(Dash::Solid, 0.0, 1.4)));
        ax.curves
            .push(Curve::new("fitted", fitted).with_style(markers(MarkerShape::Square, false)));
        ax.x_range = Some([0.3, idx.len() as f64 + 0.7]);
        panels.push(ax);
    }
    // every measurement's normalized residual, with the +-1 sd band
    let mut ax = Axes::new("measurement", "(fitted − measured) / sd");
    let pts: Vec<[f64; 2]> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| matches!(r.kind, RowKind::Quantity(_)))
        .enumerate()
        .map(|(n, (i, _))| [n as f64 + 1.0, state.r[i]])
        .collect();
    for (n, (i, r)) in rows
        .iter()
        .enumerate()
        .filter(|(_, r)| matches!(r.kind, RowKind::Quantity(_)))
        .enumerate()
    {
        ax.annotations.push(
            elastocap_plot::Annotation::new(
                [n as f64 + 1.0, state.r[i]],
                format!("{}: {}", r.experiment + 1, symbol(&r.kind)),
            )
            .auto_placed(),
        );
    }
    let count = pts.len();
    ax.curves.push(
        Curve::new("normalized residual", pts).with_style(markers(MarkerShape::Circle, true)),
    );
    for y in [-1.0, 0.0, 1.0] {
        ax.ref_lines
            .push(elastocap_plot::RefLine::horizontal(y, ""));
    }
    ax.x_range = Some([0.3, count as f64 + 0.7]);
    panels.push(ax);
    let cols = panels.len().max(1);
    let fig = Figure::grid(panels, 1, cols, [700 * cols as u32, 600]);
    elastocap_plot::render(&fig, path).map_err(|e| e.to_string())
}
