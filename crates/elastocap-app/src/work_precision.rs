//! `elastocap work-precision`: what accuracy costs. Error against solve time
//! for the FE over a ladder of meshes (its raw values and its Richardson
//! values `errors.extrapolated`, each with its own error estimate) and for
//! the shooting solver over its tolerances, for theta_d, T_wm and the
//! contact radius a. Errors are measured against the shooting solver at its
//! tightest setting; times are each solve's own `solve_ms` (the median of a
//! few repeats for short solves). Also: which setting reaches 1e-3, 1e-6
//! and 1e-9 rad in theta_d, and what it costs.

use std::path::{Path, PathBuf};

use elastocap_fe::Solution;
use elastocap_model::{Dimension, Quantity, Report, Scene};
use elastocap_plot::{
    Axes, Curve, Dash, Figure, LegendPosition, Marker, MarkerShape, RefLine, Style,
};
use elastocap_shoot::ShootSettings;
use serde::Serialize;

use crate::output::{self, AppError, CommandResult, Output};

/// Default mesh ladder (element counts).
pub const DEFAULT_MESHES: [usize; 10] = [50, 100, 200, 400, 800, 1600, 3200, 6400, 12800, 25600];
/// Default shooting tolerances (rtol = atol).
pub const DEFAULT_RTOLS: [f64; 9] = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
/// Default tolerance of the reference solve.
pub const REFERENCE_RTOL: f64 = 1e-15;
/// theta_d targets of the "what a user needs" table (rad).
pub const TARGETS: [f64; 3] = [1e-3, 1e-6, 1e-9];
/// An error counts as resolved when it is this many times the reference's estimate.
pub const RESOLVED_FACTOR: f64 = 10.0;
/// Solves shorter than this (ms) are repeated, the median kept.
pub const REPEAT_BELOW_MS: f64 = 200.0;

/// What to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// the FE's mesh ladder (element counts)
    pub meshes: Vec<usize>,
    /// shooting tolerances (rtol = atol)
    pub rtols: Vec<f64>,
    /// the reference shooting solve's tolerance (rtol = atol)
    pub reference_rtol: f64,
    /// at most this many runs of a short solve (the median is kept)
    pub repeats: usize,
    /// also solve with `--tolerance` at each target (the "needed" table)
    pub tolerance_route: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            meshes: DEFAULT_MESHES.to_vec(),
            rtols: DEFAULT_RTOLS.to_vec(),
            reference_rtol: REFERENCE_RTOL,
            repeats: 7,
            tolerance_route: true,
        }
    }
}

/// The quantities of the diagram (an angle's error absolute in rad, the
/// others' relative).
pub const DIAGRAM: [Quantity; 3] = [Quantity::ThetaD, Quantity::TWm, Quantity::ContactRadius];

/// The diagram measures quantity `i` in radians (an angle), absolute.
fn in_radians(i: usize) -> bool {
    DIAGRAM[i].dimension() == Dimension::Angle
}

/// One quantity of one point, in the diagram's unit: rad for theta_d,
/// relative to the reference for T_wm and a.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Value {
    /// the value itself (rad for theta_d)
    pub value: f64,
    /// |value - reference|
    pub error: f64,
    /// the solver's own estimate of that error (NaN/null when none)
    pub estimate: f64,
    /// error >= RESOLVED_FACTOR x the reference's own estimate
    pub resolved: bool,
}

/// theta_d, T_wm and a of one point.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quantities {
    /// the drop angle theta_d (rad, absolute)
    pub theta_d: Value,
    /// the wet-membrane tension T_wm (relative)
    pub t_wm: Value,
    /// the contact radius a (relative)
    pub contact_radius: Value,
}

impl Quantities {
    /// The value of a quantity of the [`DIAGRAM`] (theta_d, T_wm, else a).
    pub fn get(&self, q: Quantity) -> &Value {
        match q {
            Quantity::ThetaD => &self.theta_d,
            Quantity::TWm => &self.t_wm,
            _ => &self.contact_radius,
        }
    }
}

/// One FE solve: its raw and its extrapolated values.
#[derive(Debug, Clone, Serialize)]
pub struct FePoint {
    /// the element count
    pub elements: usize,
    /// median `solve_ms` of `repeats` cold solves
    pub solve_ms: f64,
    /// how many solves the median is of
    pub repeats: usize,
    /// Newton iterations of the solve
    pub newton_iterations: usize,
    /// every quantity converging at order 2 (`errors.asymptotic`)
    pub asymptotic: bool,
    /// the discrete solution's own values
    pub raw: Quantities,
    /// `errors.extrapolated`; estimate |X_h - X_2h| / 15 with X_2h the
    /// extrapolation of the two coarser levels (order 4, measured) where
    /// the quantity converges at order 2, else the raw estimate
    pub extrapolated: Quantities,
}

/// One shooting solve.
#[derive(Debug, Clone, Serialize)]
pub struct ShootPoint {
    /// the integrator's relative tolerance
    pub rtol: f64,
    /// its absolute tolerance (= rtol)
    pub atol: f64,
    /// median `solve_ms` of `repeats` solves
    pub solve_ms: f64,
    /// how many solves the median is of
    pub repeats: usize,
    /// Newton iterations of the solve
    pub newton_iterations: usize,
    /// its values
    pub values: Quantities,
}

/// The reference solve and its own estimates (diagram units).
#[derive(Debug, Clone, Serialize)]
pub struct Reference {
    /// the reference solver (`shooting`)
    pub method: &'static str,
    /// its tolerance (rtol = atol)
    pub rtol: f64,
    /// its solve time (ms)
    pub solve_ms: f64,
    /// its theta_d (rad)
    pub theta_d_rad: f64,
    /// its T_wm
    pub t_wm: f64,
    /// its contact radius a
    pub contact_radius: f64,
    /// its own error estimates (diagram units)
    pub estimates: Estimates,
    /// largest ratio reference estimate / plotted error over all points
    pub worst_ratio: f64,
    /// every plotted error is at least RESOLVED_FACTOR x the reference's estimate
    pub far_below_every_error: bool,
}

/// The reference's own error estimates, in the diagram's units.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Estimates {
    /// of theta_d (rad)
    pub theta_d: f64,
    /// of T_wm (relative)
    pub t_wm: f64,
    /// of a (relative)
    pub contact_radius: f64,
}

impl Estimates {
    fn get(&self, q: Quantity) -> f64 {
        match q {
            Quantity::ThetaD => self.theta_d,
            Quantity::TWm => self.t_wm,
            _ => self.contact_radius,
        }
    }
}

/// The cheapest setting of one method reaching a theta_d target.
#[derive(Debug, Clone, Serialize)]
pub struct Choice {
    /// the setting ("400 elements", "rtol 1e-8", "--tolerance ...")
    pub setting: String,
    /// its solve time (ms)
    pub solve_ms: f64,
    /// theta_d error against the reference (rad)
    pub error: f64,
    /// the solver's own estimate of it (rad)
    pub estimate: f64,
}

/// What a user needs for one theta_d target.
#[derive(Debug, Clone, Serialize)]
pub struct Needed {
    /// the theta_d target (rad)
    pub target_rad: f64,
    /// the cheapest ladder mesh whose raw theta_d is within the target
    pub fe_raw: Option<Choice>,
    /// `--tolerance target` (the solver refines on its own estimate)
    pub fe_tolerance: Option<Choice>,
    /// the cheapest ladder mesh whose extrapolated theta_d is within the target
    pub fe_extrapolated: Option<Choice>,
    /// the cheapest ladder mesh whose extrapolated theta_d estimate is
    /// within the target (what a user who trusts the estimate picks)
    pub fe_extrapolated_by_estimate: Option<Choice>,
    /// the loosest shooting tolerance within the target
    pub shooting: Option<Choice>,
}

/// Everything the command measured.
#[derive(Debug, Clone, Serialize)]
pub struct WorkPrecision {
    /// the scene, in one line
    pub scene: String,
    /// the reference solve
    pub reference: Reference,
    /// the FE points, by mesh
    pub fe: Vec<FePoint>,
    /// the shooting points, by tolerance
    pub shooting: Vec<ShootPoint>,
    /// what each target needs, by method
    pub needed: Vec<Needed>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs `f` (which returns its own time in ms with its result) once, and
/// again up to `repeats` times when it is short; the last result and the
/// median time.
fn timed<T, E>(
    repeats: usize,
    mut f: impl FnMut() -> Result<(T, f64), E>,
) -> Result<(T, f64, usize), E> {
    let (mut out, ms) = f()?;
    let mut times = vec![ms];
    while times.len() < repeats.max(1) && median(times.clone()) < REPEAT_BELOW_MS {
        let (o, ms) = f()?;
        out = o;
        times.push(ms);
    }
    let n = times.len();
    Ok((out, median(times), n))
}

/// The shooting settings of one rung.
pub fn shoot_settings(rtol: f64) -> ShootSettings {
    ShootSettings {
        rtol,
        atol: rtol,
        ..ShootSettings::default()
    }
}

/// The reference's values in diagram units.
struct Ref {
    values: [f64; 3],
    estimates: Estimates,
}

impl Ref {
    fn of(rep: &Report) -> Ref {
        let v = |i: usize| raw_value(rep, i);
        let values = [v(0), v(1), v(2)];
        let est = |i: usize| scaled_estimate(rep.error_of(DIAGRAM[i]), i, &values);
        Ref {
            values,
            estimates: Estimates {
                theta_d: est(0),
                t_wm: est(1),
                contact_radius: est(2),
            },
        }
    }

    /// A value of quantity `i` (diagram units) with its estimate.
    fn value(&self, i: usize, value: f64, estimate: f64) -> Value {
        let error = if in_radians(i) {
            (value - self.values[i]).abs()
        } else {
            (value - self.values[i]).abs() / self.values[i].abs()
        };
        let r = self.estimates.get(DIAGRAM[i]);
        Value {
            value,
            error,
            estimate,
            resolved: error >= RESOLVED_FACTOR * r,
        }
    }

    fn quantities(&self, values: [f64; 3], estimates: [f64; 3]) -> Quantities {
        Quantities {
            theta_d: self.value(0, values[0], estimates[0]),
            t_wm: self.value(1, values[1], estimates[1]),
            contact_radius: self.value(2, values[2], estimates[2]),
        }
    }

    /// A report's values and own estimates.
    fn report(&self, rep: &Report) -> Quantities {
        let values = [0, 1, 2].map(|i| raw_value(rep, i));
        let est = [0, 1, 2].map(|i| scaled_estimate(rep.error_of(DIAGRAM[i]), i, &values));
        self.quantities(values, est)
    }
}

/// Quantity `i` of a report (theta_d in rad).
fn raw_value(rep: &Report, i: usize) -> f64 {
    let v = rep.value(DIAGRAM[i]);
    if in_radians(i) {
        v.to_radians()
    } else {
        v
    }
}

/// An estimate in the report's unit turned into diagram units.
fn scaled_estimate(e: f64, i: usize, values: &[f64; 3]) -> f64 {
    if in_radians(i) {
        e.to_radians()
    } else {
        e / values[i].abs()
    }
}

/// The extrapolated theta_d (rad), T_wm and a of a converged FE solve
/// (`errors.extrapolated`) and the library's estimates of their errors
/// (`errors.extrapolated_errors`; rad for theta_d, relative for the
/// others); NaN where the solve has no coarser levels.
pub fn extrapolation(_sol: &Solution, rep: &Report) -> ([f64; 3], [f64; 3]) {
    let errors = rep.errors.as_ref();
    let ex = errors.and_then(|e| e.extrapolated.as_ref());
    let ee = errors.and_then(|e| e.extrapolated_errors.as_ref());
    let mut values = [f64::NAN; 3];
    let mut est = [f64::NAN; 3];
    for (i, q) in DIAGRAM.iter().enumerate() {
        let x = ex
            .and_then(|m| m.get(q.name()))
            .copied()
            .unwrap_or(f64::NAN);
        let e = ee
            .and_then(|m| m.get(q.name()))
            .copied()
            .unwrap_or(f64::NAN);
        if in_radians(i) {
            values[i] = x.to_radians();
            est[i] = e.to_radians();
        } else {
            values[i] = x;
            est[i] = e / x.abs();
        }
    }
    (values, est)
}

fn extrapolated(reference: &Ref, sol: &Solution, rep: &Report) -> Quantities {
    let (values, est) = extrapolation(sol, rep);
    reference.quantities(values, est)
}

/// A converged FE solve of `scene` (cold, a fresh solver).
fn fe_solve(scene: &Scene) -> Result<((Solution, Report), f64), String> {
    match elastocap_fe::solve(scene) {
        // the error against the cost at every mesh of the ladder, resolved or not
        Ok((sol, rep)) if sol.equilibrium() => {
            let ms = rep.solve_ms;
            Ok(((sol, rep), ms))
        }
        Ok((sol, rep)) => Err(crate::solve::why_not(&sol, &rep)),
        Err(e) => Err(e.to_string()),
    }
}

fn shoot_solve(scene: &Scene, rtol: f64) -> Result<(Report, f64), String> {
    elastocap_shoot::shoot(scene, &shoot_settings(rtol))
        .map(|r| {
            let ms = r.solve_ms;
            (r, ms)
        })
        .map_err(|e| e.to_string())
}

fn label(scene: &Scene, rep: &Report) -> String {
    let young = scene.surface().map_or(String::new(), |s| {
        let deg = (s.young_angle().to_degrees() * 1e6).round() / 1e6;
        format!(", θ_Y = {}°", elastocap_model::error::Num(deg))
    });
    format!(
        "{} drop, V̄ = {}, T̄₀ = {}{young}",
        rep.kind,
        elastocap_model::error::Num(rep.volume),
        elastocap_model::error::Num(rep.pretension)
    )
}

/// Measure everything (no output).
pub fn measure(scene: &Scene, opts: &Options) -> Result<WorkPrecision, String> {
    let (ref_rep, ref_ms) = shoot_solve(scene, opts.reference_rtol)
        .map_err(|e| format!("reference (shooting, rtol {:e}): {e}", opts.reference_rtol))?;
    let reference = Ref::of(&ref_rep);
    let fe = fe_points(scene, opts, &reference)?;
    let shooting = shooting_points(scene, opts, &reference)?;
    let needed = TARGETS
        .iter()
        .map(|&target| needed_for(target, (scene, opts), &reference, &fe, &shooting))
        .collect::<Result<Vec<_>, _>>()?;
    let worst = worst_ratio(&reference, &fe, &shooting);
    Ok(WorkPrecision {
        scene: label(scene, &ref_rep),
        reference: Reference {
            method: "shooting",
            rtol: opts.reference_rtol,
            solve_ms: ref_ms,
            theta_d_rad: reference.values[0],
            t_wm: reference.values[1],
            contact_radius: reference.values[2],
            estimates: reference.estimates,
            worst_ratio: worst,
            far_below_every_error: worst <= 1.0 / RESOLVED_FACTOR,
        },
        fe,
        shooting,
        needed,
    })
}

/// The FE solves at each element count of `opts.meshes`, timed.
fn fe_points(scene: &Scene, opts: &Options, reference: &Ref) -> Result<Vec<FePoint>, String> {
    let mut fe = Vec::new();
    for &n in &opts.meshes {
        let s = scene.with_elements(n).map_err(|e| e.to_string())?;
        let ((sol, rep), ms, repeats) =
            timed(opts.repeats, || fe_solve(&s)).map_err(|e| format!("{n} elements: {e}"))?;
        fe.push(FePoint {
            elements: n,
            solve_ms: ms,
            repeats,
            newton_iterations: rep.newton_iterations,
            asymptotic: rep.errors.as_ref().is_some_and(|e| e.asymptotic),
            raw: reference.report(&rep),
            extrapolated: extrapolated(reference, &sol, &rep),
        });
    }
    Ok(fe)
}

/// The shooting solves at each tolerance of `opts.rtols`, timed.
fn shooting_points(
    scene: &Scene,
    opts: &Options,
    reference: &Ref,
) -> Result<Vec<ShootPoint>, String> {
    let mut shooting = Vec::new();
    for &rtol in &opts.rtols {
        let (rep, ms, repeats) = timed(opts.repeats, || shoot_solve(scene, rtol))
            .map_err(|e| format!("shooting at rtol {rtol:e}: {e}"))?;
        shooting.push(ShootPoint {
            rtol,
            atol: rtol,
            solve_ms: ms,
            repeats,
            newton_iterations: rep.newton_iterations,
            values: reference.report(&rep),
        });
    }
    Ok(shooting)
}

/// The cheapest of `pts` (setting, time, theta_d) whose error (or, with
/// `estimate`, whose own estimate) is at most `target`.
fn cheapest(pts: Vec<(String, f64, Value)>, target: f64, estimate: bool) -> Option<Choice> {
    pts.into_iter()
        .filter(|(_, _, v)| {
            if estimate {
                v.estimate <= target
            } else {
                v.error <= target
            }
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(setting, solve_ms, v)| Choice {
            setting,
            solve_ms,
            error: v.error,
            estimate: v.estimate,
        })
}

/// What each route needs to reach the angle accuracy `target` (rad).
fn needed_for(
    target: f64,
    (scene, opts): (&Scene, &Options),
    reference: &Ref,
    fe: &[FePoint],
    shooting: &[ShootPoint],
) -> Result<Needed, String> {
    let elements = |p: &FePoint| format!("{} elements", p.elements);
    let raw: Vec<_> = fe
        .iter()
        .map(|p| (elements(p), p.solve_ms, p.raw.theta_d))
        .collect();
    let ex: Vec<_> = fe
        .iter()
        .map(|p| (elements(p), p.solve_ms, p.extrapolated.theta_d))
        .collect();
    let sh: Vec<_> = shooting
        .iter()
        .map(|p| (format!("rtol {:e}", p.rtol), p.solve_ms, p.values.theta_d))
        .collect();
    let fe_tolerance = if opts.tolerance_route {
        tolerance_route(scene, opts, reference, target)?
    } else {
        None
    };
    Ok(Needed {
        target_rad: target,
        fe_raw: cheapest(raw, target, false),
        fe_tolerance,
        fe_extrapolated: cheapest(ex.clone(), target, false),
        fe_extrapolated_by_estimate: cheapest(ex, target, true),
        shooting: cheapest(sh, target, false),
    })
}

/// The FE refined by itself to `--tolerance target` (`None` if it fails).
fn tolerance_route(
    scene: &Scene,
    opts: &Options,
    reference: &Ref,
    target: f64,
) -> Result<Option<Choice>, String> {
    let s = scene
        .with_tolerance(Some(target))
        .map_err(|e| e.to_string())?;
    Ok(match timed(opts.repeats, || fe_solve(&s)) {
        Ok(((_, rep), ms, _)) => {
            let q = reference.report(&rep);
            Some(Choice {
                setting: format!(
                    "--tolerance {target:e} ({} elements)",
                    rep.elements.unwrap_or(0)
                ),
                solve_ms: ms,
                error: q.theta_d.error,
                estimate: q.theta_d.estimate,
            })
        }
        Err(_) => None,
    })
}

/// The largest ratio of the reference's own error estimate to an error it
/// measures (the reference must lie far below every error).
fn worst_ratio(reference: &Ref, fe: &[FePoint], shooting: &[ShootPoint]) -> f64 {
    let mut worst: f64 = 0.0;
    for name in DIAGRAM {
        let r = reference.estimates.get(name);
        let errors = fe
            .iter()
            .flat_map(|p| [p.raw.get(name).error, p.extrapolated.get(name).error])
            .chain(shooting.iter().map(|p| p.values.get(name).error));
        for e in errors {
            if e > 0.0 {
                worst = worst.max(r / e);
            }
        }
    }
    worst
}

/// Panel titles and y labels of the three quantities.
/// Each panel's y label: the error of one quantity against the reference.
const PANELS: [&str; 3] = [
    "$|θ_d − θ_{d,\\mathrm{ref}}|$ (rad)",
    "$|T̄_{wm} − T̄_{wm,\\mathrm{ref}}| / T̄_{wm,\\mathrm{ref}}$",
    "$|a − a_{\\mathrm{ref}}| / a_{\\mathrm{ref}}$",
];

fn style(dash: Dash, grey: f64, shape: MarkerShape, filled: bool, size: f64, width: f64) -> Style {
    let mut m = Marker::new(shape, filled).on_every_point();
    m.size = size;
    Style::line(dash, grey, width).with_marker(m)
}

/// The diagram: three log–log panels, error against solve time.
pub fn figure(wp: &WorkPrecision) -> Figure {
    let shooting_label = match (wp.shooting.first(), wp.shooting.last()) {
        (Some(a), Some(b)) if wp.shooting.len() > 1 => {
            format!("shooting, rtol {:e} … {:e}", a.rtol, b.rtol)
        }
        (Some(a), _) => format!("shooting, rtol {:e}", a.rtol),
        _ => "shooting".into(),
    };
    let mut panels = Vec::new();
    for (k, name) in DIAGRAM.into_iter().enumerate() {
        let mut ax = Axes::new("solve time (ms)", PANELS[k]);
        ax.log_x = true;
        ax.log_y = true;
        ax.legend = if k == 0 {
            LegendPosition::Best
        } else {
            LegendPosition::None
        };
        let fe = |f: &dyn Fn(&FePoint) -> f64| -> Vec<[f64; 2]> {
            wp.fe.iter().map(|p| [p.solve_ms, f(p)]).collect()
        };
        let sh = |f: &dyn Fn(&ShootPoint) -> f64| -> Vec<[f64; 2]> {
            wp.shooting.iter().map(|p| [p.solve_ms, f(p)]).collect()
        };
        let series = [
            (
                "FE",
                fe(&|p| p.raw.get(name).error),
                style(Dash::Solid, 0.0, MarkerShape::Circle, true, 3.2, 1.0),
            ),
            (
                "FE, its estimate",
                fe(&|p| p.raw.get(name).estimate),
                style(Dash::Solid, 0.0, MarkerShape::Circle, false, 5.5, 0.0),
            ),
            (
                "FE extrapolated",
                fe(&|p| p.extrapolated.get(name).error),
                style(Dash::Dashed, 0.35, MarkerShape::Square, true, 3.2, 1.0),
            ),
            (
                "FE extrapolated, its estimate",
                fe(&|p| p.extrapolated.get(name).estimate),
                style(Dash::Solid, 0.35, MarkerShape::Square, false, 5.5, 0.0),
            ),
            (
                shooting_label.as_str(),
                sh(&|p| p.values.get(name).error),
                style(Dash::DashDot, 0.55, MarkerShape::TriangleUp, true, 3.6, 1.0),
            ),
            (
                "shooting, its estimate",
                sh(&|p| p.values.get(name).estimate),
                style(Dash::Solid, 0.55, MarkerShape::TriangleUp, false, 6.0, 0.0),
            ),
        ];
        for (label, points, st) in series {
            ax.curves.push(Curve::new(label, points).with_style(st));
        }
        let r = wp.reference.estimates.get(name);
        if r > 0.0 {
            ax.ref_lines
                .push(RefLine::horizontal(r, "reference's own estimate"));
        }
        panels.push(ax);
    }
    // one column: three log-log panels side by side are too small at print size
    Figure::grid(panels, 3, 1)
}

/// Write the diagram (the format from the extension).
pub fn plot(
    wp: &WorkPrecision,
    path: &Path,
    spec: &crate::plot_args::PlotSpec,
) -> Result<(), String> {
    spec.write_file(&figure(wp), path)
}

fn e(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "-".into()
    }
}

fn ms(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}")
    } else if x >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

fn choice(c: &Option<Choice>, absent: &str) -> String {
    c.as_ref().map_or(absent.into(), |c| {
        format!(
            "{}: {} ms (error {}, estimate {})",
            c.setting,
            ms(c.solve_ms),
            e(c.error),
            e(c.estimate)
        )
    })
}

/// The results as Markdown tables (docs/performance.md takes them as they are).
pub fn markdown(wp: &WorkPrecision) -> String {
    let r = &wp.reference;
    let mut s = format!(
        "{}. Reference: shooting at rtol {:e} ({} ms); its own estimates: θ_d {} rad, T_wm {}, a {} (relative); {}.\n\n",
        wp.scene,
        r.rtol,
        ms(r.solve_ms),
        e(r.estimates.theta_d),
        e(r.estimates.t_wm),
        e(r.estimates.contact_radius),
        if r.far_below_every_error {
            format!("every error below is at least {RESOLVED_FACTOR} times larger")
        } else {
            format!(
                "errors marked * are within {RESOLVED_FACTOR} times the reference's estimate (worst: {:.2} times): there the reference does not resolve them",
                1.0 / r.worst_ratio
            )
        }
    );
    s.push_str("| θ_d target [rad] | FE: cheapest mesh | FE: `--tolerance` | FE extrapolated: cheapest mesh | FE extrapolated: cheapest by its estimate | shooting: loosest rtol |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- |\n");
    let none = "not on the ladder";
    for n in &wp.needed {
        s.push_str(&format!(
            "| {:e} | {} | {} | {} | {} | {} |\n",
            n.target_rad,
            choice(&n.fe_raw, none),
            choice(&n.fe_tolerance, "not run"),
            choice(&n.fe_extrapolated, none),
            choice(&n.fe_extrapolated_by_estimate, none),
            choice(&n.shooting, none)
        ));
    }
    s.push('\n');
    s.push_str("| method | setting | time [ms] | its | θ_d error [rad] | θ_d estimate | T_wm error (rel) | T_wm estimate | a error (rel) | a estimate |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    let row =
        |s: &mut String, method: &str, setting: String, t: f64, its: usize, q: &Quantities| {
            let v = |x: &Value| {
                let mark = if x.resolved { "" } else { "*" };
                format!("{}{mark} | {}", e(x.error), e(x.estimate))
            };
            s.push_str(&format!(
                "| {method} | {setting} | {} | {its} | {} | {} | {} |\n",
                ms(t),
                v(&q.theta_d),
                v(&q.t_wm),
                v(&q.contact_radius)
            ));
        };
    for p in &wp.fe {
        row(
            &mut s,
            "FE",
            format!("{} elements", p.elements),
            p.solve_ms,
            p.newton_iterations,
            &p.raw,
        );
    }
    for p in &wp.fe {
        row(
            &mut s,
            "FE extrapolated",
            format!("{} elements", p.elements),
            p.solve_ms,
            p.newton_iterations,
            &p.extrapolated,
        );
    }
    for p in &wp.shooting {
        row(
            &mut s,
            "shooting",
            format!("rtol {:e}", p.rtol),
            p.solve_ms,
            p.newton_iterations,
            &p.values,
        );
    }
    if wp
        .fe
        .iter()
        .flat_map(|p| [&p.raw, &p.extrapolated])
        .chain(wp.shooting.iter().map(|p| &p.values))
        .any(|q| !(q.theta_d.resolved && q.t_wm.resolved && q.contact_radius.resolved))
    {
        s.push_str(&format!(
            "\n\\* within {RESOLVED_FACTOR} x the reference's own estimate: not resolved by the reference.\n"
        ));
    }
    s
}

/// Where `run` writes besides stdout.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// diagrams (PNG, SVG or PDF by the extension)
    pub plots: Vec<PathBuf>,
    /// their size, lettering and colours (checked before the run)
    pub plot_spec: crate::plot_args::PlotSpec,
    /// the JSON, also when stdout gets the Markdown tables
    pub json_file: Option<PathBuf>,
    /// stdout gets the JSON instead of the Markdown tables
    pub json: bool,
}

/// `elastocap work-precision`.
pub fn run(scene: &Scene, opts: &Options, out: &Outputs) -> CommandResult {
    let wp = measure(scene, opts).map_err(AppError::Failed)?;
    for p in &out.plots {
        plot(&wp, p, &out.plot_spec).map_err(|message| AppError::Plot {
            path: p.clone(),
            message,
        })?;
    }
    if let Some(p) = &out.json_file {
        std::fs::write(p, output::json(&wp)).map_err(|source| AppError::Write {
            path: p.clone(),
            source,
        })?;
    }
    Ok(Output::success(if out.json {
        output::json(&wp)
    } else {
        markdown(&wp)
    }))
}
