//! `sweep --plot DIR`: each reported quantity against the varied
//! parameter, read from the sweep's table and record (so merged sweeps
//! plot too). Folds are vertical reference lines, unstable parts dashed,
//! a grid is one curve per line with the outer value in the legend.

use std::path::{Path, PathBuf};

use elastocap_model::{Dimension, Parameter, Quantity};
use elastocap_plot::{Annotation, Axes, Curve, Dash, Figure, Marker, MarkerShape, RefLine, Style};

use super::record::Record;
use super::spec::SweepError;
use super::table::Table;
use crate::plot_args::PlotSpec;

/// One figure: its y label and the (quantity, symbol) curves; a figure of
/// several quantities has a `group` name for its file, one of a single
/// quantity is named after it.
struct QuantityFigure {
    group: Option<&'static str>,
    y_label: &'static str,
    curves: &'static [(Quantity, &'static str)],
}

impl QuantityFigure {
    /// The file stem.
    fn file(&self) -> &'static str {
        self.group.unwrap_or(self.curves[0].0.name())
    }

    /// Its quantities are tensions (T0 is a reference line).
    fn tensions(&self) -> bool {
        self.curves[0].0.dimension() == Dimension::Tension
    }
}

const FIGURES: [QuantityFigure; 7] = [
    QuantityFigure {
        group: Some("angles"),
        y_label: "$θ$ (deg)",
        curves: &[
            (Quantity::ThetaD, "$θ_d$"),
            (Quantity::ThetaWm, "$θ_{wm}$"),
            (Quantity::ThetaDm, "$θ_{dm}$"),
        ],
    },
    QuantityFigure {
        group: Some("tensions"),
        y_label: "$T̄$",
        curves: &[
            (Quantity::TWm, "$T̄_{wm}$"),
            (Quantity::TDm, "$T̄_{dm}$"),
            (Quantity::TM, "$T̄^m$"),
        ],
    },
    QuantityFigure {
        group: None,
        y_label: "$ā$",
        curves: &[(Quantity::ContactRadius, "$ā$")],
    },
    QuantityFigure {
        group: None,
        y_label: "$z̄_{\\mathrm{apex}}$",
        curves: &[(Quantity::ApexHeight, "$z̄_{\\mathrm{apex}}$")],
    },
    QuantityFigure {
        group: None,
        y_label: "$p̄$",
        curves: &[(Quantity::Pressure, "$p̄$")],
    },
    QuantityFigure {
        group: None,
        y_label: "$H̄_T$",
        curves: &[(Quantity::Energy, "$H̄_T$")],
    },
    QuantityFigure {
        group: Some("stretches"),
        y_label: "$λ_s$",
        curves: &[
            (Quantity::StretchSWet, "$λ_s$ wet"),
            (Quantity::StretchSDry, "$λ_s$ dry"),
        ],
    },
];

/// The paper's symbol of a parameter (plot markup), for legends.
pub fn symbol(p: Parameter) -> &'static str {
    match p {
        Parameter::Volume => "$V̄$",
        Parameter::Pretension => "$T̄_0$",
        Parameter::GammaSv => "$γ̄_{sv}$",
        Parameter::GammaSl => "$γ̄_{sl}$",
        Parameter::YoungAngleDeg => "$θ_Y$",
        Parameter::Omega2 => "$ω^2$",
        Parameter::Alpha0 => "$α_0$",
    }
}

/// A parameter's axis label: its symbol and unit.
pub fn axis_label(p: Parameter) -> String {
    match p {
        Parameter::YoungAngleDeg => "$θ_Y$ (deg)".into(),
        p => symbol(p).into(),
    }
}

/// A number for a label with a true minus sign.
fn signed(x: f64) -> String {
    short(x).replace('-', "\u{2212}")
}

/// A number for a label: four significant digits, no trailing zeros.
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The k-th curve's style: always solid (dashes are kept for unstable
/// parts), told apart in grey print by marker and grey level.
fn style(k: usize) -> Style {
    use MarkerShape::*;
    const MARKS: [Option<(MarkerShape, bool)>; 9] = [
        None,
        Some((Circle, false)),
        Some((Square, true)),
        Some((TriangleUp, false)),
        Some((Diamond, true)),
        Some((Cross, false)),
        Some((TriangleDown, true)),
        Some((Plus, false)),
        Some((Circle, true)),
    ];
    let grey = [0.0, 0.45][(k / MARKS.len()) % 2];
    let s = Style::line(Dash::Solid, grey, 1.0)
        .with_color(elastocap_plot::Color::Series { index: k, grey });
    match MARKS[k % MARKS.len()] {
        Some((shape, filled)) => s.with_marker(Marker::new(shape, filled)),
        None => s,
    }
}

/// A line of the table: its rows and its outer value.
struct Series {
    outer: Option<f64>,
    rows: Vec<usize>,
}

/// Write every figure into `dir`; returns the files written.
pub fn write(
    record: &Record,
    table: &Table,
    dir: &Path,
    spec: &PlotSpec,
) -> Result<Vec<PathBuf>, SweepError> {
    let bad = |path: &Path, message: String| SweepError::Plot {
        path: path.display().to_string(),
        message,
    };
    std::fs::create_dir_all(dir).map_err(|e| bad(dir, e.to_string()))?;
    let mut written = Vec::new();
    for (stem, figure) in figures(record, table).map_err(|m| bad(dir, m))? {
        let files = spec
            .write_all(&figure, dir, stem)
            .map_err(|(path, e)| bad(&path, e))?;
        written.extend(files);
    }
    Ok(written)
}

/// Every figure of a sweep (file stem, figure), from its record and table.
pub fn figures(record: &Record, table: &Table) -> Result<Vec<(&'static str, Figure)>, String> {
    let plan = &record.sweep;
    let inner = plan.inner.parameter;
    let outer = plan.outer.map(|o| o.parameter);
    let x = table.numbers(inner.field());
    let stable: Vec<bool> = {
        let c = table.column("stable");
        table
            .rows
            .iter()
            .map(|r| c.is_none_or(|c| r[c] != "false"))
            .collect()
    };
    let series = series_of(table, outer);
    if series.is_empty() {
        return Err("the sweep has no points".into());
    }
    // the fixed pre-tension, a reference line for the tensions
    let t0 = (inner != Parameter::Pretension && outer != Some(Parameter::Pretension))
        .then(|| record.base_scene().ok().map(|s| s.pretension()))
        .flatten();
    let fold_lines = fold_lines(record, inner, outer);
    let ends = branch_ends(record, &series, &x);
    let axes = |y_label: &str| {
        let mut ax = Axes::new(axis_label(inner), y_label);
        ax.log_x = plan.inner.log;
        ax.ref_lines.extend(fold_lines.iter().cloned());
        if plan.through_folds {
            ax.unstable_label = Some("unstable branch (beyond the fold)".into());
        }
        ax
    };
    let curve = |k: usize, label: String, rows: &[usize], q: Quantity| {
        let y = table.numbers(q.name());
        let points = rows.iter().map(|&i| [x[i], y[i]]).collect();
        Curve::new(label, points)
            .with_stability(rows.iter().map(|&i| stable[i]).collect())
            .with_style(style(k))
    };
    let mut out = Vec::new();
    for q in &FIGURES {
        let figure = if outer.is_none() {
            let mut ax = axes(q.y_label);
            let rows = &series[0].rows;
            for (k, (c, sym)) in q.curves.iter().enumerate() {
                let label = if q.curves.len() > 1 {
                    sym.to_string()
                } else {
                    String::new()
                };
                ax.curves.push(curve(k, label, rows, *c));
            }
            mark_ends(&mut ax, &ends, &x, &table.numbers(q.curves[0].0.name()));
            if q.tensions() {
                if let Some(t0) = t0 {
                    ax.ref_lines
                        .push(RefLine::horizontal(t0, format!("$T̄_0$ = {}", signed(t0))));
                }
            }
            Figure::single(ax)
        } else {
            let panels: Vec<Axes> = q
                .curves
                .iter()
                .map(|(c, sym)| {
                    let mut ax = axes(sym);
                    for (k, s) in series.iter().enumerate() {
                        ax.curves
                            .push(curve(k, outer_label(outer, s.outer), &s.rows, *c));
                    }
                    if q.tensions() {
                        if let Some(t0) = t0 {
                            ax.ref_lines
                                .push(RefLine::horizontal(t0, format!("$T̄_0$ = {}", signed(t0))));
                        }
                    }
                    mark_ends(&mut ax, &ends, &x, &table.numbers(c.name()));
                    ax
                })
                .collect();
            let n = panels.len();
            // more than two panels: one column, so each stays readable at print size
            if n > 2 {
                Figure::grid(panels, n, 1)
            } else {
                Figure::grid(panels, 1, n)
            }
        };
        out.push((q.file(), figure));
    }
    Ok(out)
}

/// The table's rows by line (a grid's line: one value of the outer
/// parameter), in order.
fn series_of(table: &Table, outer: Option<Parameter>) -> Vec<Series> {
    let line_of = table.numbers("line");
    let outer_of = outer.map(|o| table.numbers(o.field()));
    let mut series: Vec<Series> = Vec::new();
    for (i, l) in line_of.iter().enumerate() {
        match series.last_mut() {
            Some(s) if line_of[s.rows[0]] == *l => s.rows.push(i),
            _ => series.push(Series {
                outer: outer_of.as_ref().map(|o| o[i]),
                rows: vec![i],
            }),
        }
    }
    series
}

/// "symbol = value" of the outer parameter (empty for a path).
fn outer_label(outer: Option<Parameter>, v: Option<f64>) -> String {
    match (outer, v) {
        (Some(o), Some(v)) => format!("{} = {}", symbol(o), signed(v)),
        _ => String::new(),
    }
}

/// A vertical line at each fold the sweep found, labelled with its value.
fn fold_lines(record: &Record, inner: Parameter, outer: Option<Parameter>) -> Vec<RefLine> {
    record
        .folds
        .iter()
        .map(|f| {
            let name = if inner == Parameter::Volume {
                "$V̄_{\\mathrm{max}}$".to_string()
            } else {
                format!("{} (fold)", symbol(inner))
            };
            let mut label = format!("{name} = {}", signed(f.value));
            if outer.is_some() {
                label = format!("{label}, {}", outer_label(outer, f.outer_value));
            }
            RefLine::vertical(f.value, label)
        })
        .collect()
}

/// Where a line of a through-folds sweep ends before its last requested
/// value: the row of its last converged point and why the path stopped.
struct End {
    row: usize,
    why: String,
}

/// The ends of the lines that stop early: the row of the line's last
/// converged point and the typed reason its path ended (`end_message`),
/// else the first failure recorded after that point, else the line's notes.
fn branch_ends(record: &Record, series: &[Series], x: &[f64]) -> Vec<End> {
    if !record.sweep.through_folds {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (k, s) in series.iter().enumerate() {
        let Some(&last) = s.rows.iter().rev().find(|&&i| x[i].is_finite()) else {
            continue;
        };
        let line = record.lines.get(k);
        let typed = line.and_then(|l| l.end_message.clone());
        // the last failure of the line along its path
        let failure = record
            .failures
            .iter()
            .filter(|f| line.is_none_or(|l| f.line == l.line))
            .max_by_key(|f| f.point);
        let note = line.and_then(|l| l.notes.last());
        let why = match (typed, failure, note) {
            (Some(t), _, _) => t,
            (None, Some(f), _) => f.reason.clone().unwrap_or_else(|| f.status.clone()),
            (None, None, Some(n)) => n.clone(),
            (None, None, None) => continue,
        };
        out.push(End { row: last, why });
    }
    out
}

/// Marks each early end on `ax`: a point and why the branch ends there.
fn mark_ends(ax: &mut Axes, ends: &[End], x: &[f64], y: &[f64]) {
    for e in ends {
        let (Some(&xv), Some(&yv)) = (x.get(e.row), y.get(e.row)) else {
            continue;
        };
        if xv.is_finite() && yv.is_finite() {
            ax.annotations.push(
                Annotation {
                    marker: Some(Marker::new(MarkerShape::Diamond, false).sized(4.0)),
                    ..Annotation::new([xv, yv], format!("branch ends: {}", short_reason(&e.why)))
                }
                .toward(-10.0, 10.0),
            );
        }
    }
}

/// A failure reason short enough for a label.
fn short_reason(why: &str) -> String {
    let w = why.trim();
    if w.chars().count() <= 48 {
        w.to_string()
    } else {
        format!("{}…", w.chars().take(47).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn labels_are_short() {
        use super::short;
        assert_eq!(short(0.142123456), "0.1421");
        assert_eq!(short(1.5), "1.5");
        assert_eq!(short(10.0), "10");
        assert_eq!(short(2e-5), "2.000e-5");
    }
}
