//! `elastocap infer SCENE --measured FILE.toml`: fit the `[free]`
//! parameters to the measured drops (elastocap-infer), print the estimates
//! (table or JSON) and plot data vs fit.

use std::path::PathBuf;

use elastocap_infer::measured::Observable;
use elastocap_infer::residuals::RowKind;
use elastocap_infer::{FitOptions, Inference, Measured};
use elastocap_model::units::Conversion;
use elastocap_model::Scene;
use elastocap_plot::{Axes, Curve, Dash, Figure, Marker, MarkerShape, Style, TickMark};

use crate::output::{self, AppError, CommandResult, Exit, Output};

/// What `infer` reads and writes.
#[derive(Debug, Clone)]
pub struct Args {
    /// the measurements (TOML: the measured quantities and `[free]`)
    pub measured: PathBuf,
    /// print the result as JSON
    pub json: bool,
    /// draw the fit into this folder
    pub plot: Option<PathBuf>,
    /// the figure options of `--plot` (checked before the fit)
    pub plot_spec: crate::plot_args::PlotSpec,
    /// the fit's iteration limit
    pub max_iterations: usize,
    /// log one line per iteration
    pub verbose: bool,
}

/// Run a fit: converged, or not (the status and why); bad input.
pub fn run(scene: &Scene, units: Option<&Conversion>, args: &Args) -> CommandResult {
    let measured = Measured::from_file_in(&args.measured, units.map(|c| &c.units))
        .map_err(elastocap_infer::InferError::from)?;
    let options = FitOptions {
        max_iterations: args.max_iterations,
        verbose: args.verbose,
    };
    let inf = elastocap_infer::infer(scene, &measured, units.map(|c| &c.units), &options)?;
    let mut o = Output::new();
    if args.json {
        o.push(&output::json(&inf.report));
    } else {
        if let Some(c) = units {
            o.push(&c.to_table());
        }
        o.push(&inf.report.to_table());
    }
    if let Some(path) = &args.plot {
        if let Err(message) = figure(&inf).and_then(|f| args.plot_spec.write_file(&f, path)) {
            return Ok(o.failed(AppError::Plot {
                path: path.clone(),
                message,
            }));
        }
    }
    Ok(match inf.report.message {
        None => o,
        Some(m) => o.ended(Exit::NoEquilibrium, m),
    })
}

/// The plot label of a measured quantity.
fn symbol(kind: &RowKind) -> &'static str {
    match kind {
        RowKind::Quantity(Observable::ThetaD) => "$θ_d$",
        RowKind::Quantity(Observable::ThetaWm) => "$θ_{wm}$",
        RowKind::Quantity(Observable::ThetaDm) => "$θ_{dm}$",
        RowKind::Quantity(Observable::ContactRadius) => "$a$",
        RowKind::Quantity(Observable::ApexHeight) => "$z_{\\mathrm{apex}}$",
        RowKind::Quantity(Observable::CentreDeflection) => "$z_{\\mathrm{centre}}$",
        RowKind::ProfilePoint(..) => "profile",
    }
}

fn markers(shape: MarkerShape, filled: bool) -> Style {
    Style::markers(Marker::new(shape, filled).on_every_point())
}

/// The fitted parameters as legend lines: `$T̄_0$ = 1.52 ± 0.03`.
fn fitted_values(inf: &Inference) -> Vec<Curve> {
    inf.report
        .estimates
        .iter()
        .map(|(name, e)| {
            let sym = name
                .parse::<elastocap_model::Parameter>()
                .map_or(name.clone(), |p| crate::sweep::symbol(p).to_string());
            let num = |x: f64| {
                format!("{:.4}", x)
                    .trim_end_matches('0')
                    .trim_end_matches('.')
                    .to_string()
            };
            let value = match e.std_error {
                Some(se) => format!("{} ± {}", num(e.value), elastocap_model::error::Num(se)),
                None => num(e.value),
            };
            Curve::key(
                format!("fit: {sym} = {value}").replace('-', "\u{2212}"),
                Style {
                    width: 0.0,
                    ..Style::default()
                },
            )
        })
        .collect()
}

/// The fitted shapes of every experiment with the measured points on them:
/// a profile's points, and the measured contact radius (on the fitted
/// triple point's height), apex height and centre deflection (at r = 0).
fn shape_panel(inf: &Inference, state: &elastocap_infer::residuals::State) -> Axes {
    let rows = &inf.model.rows;
    let mut shapes = Vec::new();
    for (e, sol) in state.solutions.iter().enumerate() {
        let rep = &state.reports[e];
        let label = if state.solutions.len() == 1 {
            "fitted drop".into()
        } else {
            format!("fit, experiment {}", e + 1)
        };
        shapes.push(crate::figures::shape::shape(sol, rep, label));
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
            .mesh()
            .curves(state.solutions[e].u())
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
    ax.curves.extend(fitted_values(inf));
    ax
}

/// Data vs fit: the fitted shapes with the measured points on them (and the
/// fitted parameters), the measured quantities with their error bars beside
/// the fitted values, and the normalized residuals, one labelled tick per
/// measurement.
pub fn figure(inf: &Inference) -> Result<Figure, String> {
    let Some(state) = &inf.fit.state else {
        return Err("no fitted state to plot (the start had no equilibrium)".into());
    };
    let rows = &inf.model.rows;
    let mut panels = vec![shape_panel(inf, state)];
    if !rows.iter().any(|r| matches!(r.kind, RowKind::Quantity(_))) {
        return Ok(Figure::single(panels.remove(0)));
    }
    let several = rows.iter().any(|r| r.experiment > 0);
    let tick = |n: usize, r: &elastocap_infer::residuals::Row| TickMark {
        at: n as f64 + 1.0,
        label: if several {
            format!("{} ({})", symbol(&r.kind), r.experiment + 1)
        } else {
            symbol(&r.kind).to_string()
        },
    };
    // the measured quantities: angles in one panel, lengths in another
    for (angles, y_label) in [(true, "angle (deg)"), (false, "length ($r_0$)")] {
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
        let mut ticks = Vec::new();
        for (n, &i) in idx.iter().enumerate() {
            let x = n as f64 + 1.0;
            let r = &rows[i];
            measured.push([x - 0.12, r.measured]);
            bars.extend([
                [x - 0.12, r.measured - r.sd],
                [x - 0.12, r.measured + r.sd],
                [f64::NAN, f64::NAN],
            ]);
            fitted.push([x + 0.12, state.fitted[i]]);
            ticks.push(tick(n, r));
        }
        ax.curves.push(
            Curve::new("measured ± sd", measured).with_style(markers(MarkerShape::Circle, true)),
        );
        ax.curves
            .push(Curve::new("", bars).with_style(Style::line(Dash::Solid, 0.0, 0.8)));
        ax.curves
            .push(Curve::new("fitted", fitted).with_style(markers(MarkerShape::Square, false)));
        ax.x_range = Some([0.4, idx.len() as f64 + 0.6]);
        ax.x_ticks = Some(ticks);
        panels.push(ax);
    }
    // every measurement's normalized residual, with the +-1 sd lines
    let mut ax = Axes::new("measurement", "(fitted − measured) / sd");
    let quantities: Vec<(usize, &elastocap_infer::residuals::Row)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| matches!(r.kind, RowKind::Quantity(_)))
        .collect();
    let pts: Vec<[f64; 2]> = quantities
        .iter()
        .enumerate()
        .map(|(n, (i, _))| [n as f64 + 1.0, state.r[*i]])
        .collect();
    ax.x_ticks = Some(
        quantities
            .iter()
            .enumerate()
            .map(|(n, (_, r))| tick(n, r))
            .collect(),
    );
    let count = pts.len();
    ax.curves.push(
        Curve::new("normalized residual", pts).with_style(markers(MarkerShape::Circle, true)),
    );
    for y in [-1.0, 0.0, 1.0] {
        ax.ref_lines
            .push(elastocap_plot::RefLine::horizontal(y, ""));
    }
    ax.x_range = Some([0.4, count as f64 + 0.6]);
    panels.push(ax);
    // one column: the shape on top, the measurement panels low and wide below it
    for ax in panels.iter_mut().skip(1) {
        ax.aspect = Some(0.36);
    }
    let n = panels.len();
    Ok(Figure::grid(panels, n, 1))
}
