//! Figs 6 and 7: the drop and membrane angles and the membrane tensions
//! against the drop volume at T0 = 1.5, sessile (a) and pendent (b). The
//! pendent branch ends at its fold V_max (the drop detaches), marked.

use elastocap_model::{Kind, Parameter, Quantity, Scene};
use elastocap_plot::{Axes, Band, Curve, Dash, Figure, LegendPosition, RefLine, Style};
use serde_json::json;

use super::context::{Ctx, Made};
use super::curve::{linspace, Traced};
use super::error::FigureError;
use super::labels::{self, line, num};
use super::values::{by_quantity, with};

/// The volume range of Figs 6 and 7 (the pendent curves stop at the fold).
pub const VOLUMES: (f64, f64) = (0.0025, 0.15);
/// The drawn volume axis (room for the fold's label).
const AXIS: [f64; 2] = [0.0, 0.16];
/// Tension axis of both panels of Fig 7 (the 20 % guide line inside).
const TENSION_AXIS: [f64; 2] = [1.15, 1.6];
/// The paper's guide lines of Fig 7 as fractions of T0: T_wm within
/// 15–20 % below T0, T_dm within 1–5 % above it (§6.1).
pub const GUIDES: [f64; 4] = [0.80, 0.85, 1.01, 1.05];

/// Points between the last one before a fold and the fold, so the curve
/// ends at V_max: each closes 60 % of the remaining gap.
fn extend_to_fold(ctx: &mut Ctx, scene: &Scene, t: &mut Traced) -> Result<(), FigureError> {
    let Some(fold) = t.fold else {
        return Ok(());
    };
    let Some(last) = t
        .points()
        .filter(|p| p.value < fold)
        .last()
        .map(|p| p.value)
    else {
        return Ok(());
    };
    let tail: Vec<f64> = (1..=4)
        .map(|k| fold - (fold - last) * 0.4f64.powi(k))
        .collect();
    let more = ctx.trace(
        "fig6-7",
        "to the fold",
        scene,
        Parameter::Volume,
        &tail,
        false,
    )?;
    let at = t
        .entries
        .iter()
        .position(|e| e.as_ref().map_or(true, |p| p.value > last))
        .unwrap_or(t.entries.len());
    let found: Vec<_> = more.entries.into_iter().filter(|e| e.is_ok()).collect();
    t.entries.splice(at..at, found);
    Ok(())
}

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let grid = linspace(VOLUMES.0, VOLUMES.1, ctx.opts.points);
    let mut angle_panels = Vec::new();
    let mut tension_panels = Vec::new();
    let mut out = serde_json::Map::new();
    let mut summary = Vec::new();
    for (k, scene) in [ctx.scenes.sessile.clone(), ctx.scenes.pendent.clone()]
        .iter()
        .enumerate()
    {
        let kind = scene.kind().name();
        let mut t = ctx.trace("fig6-7", kind, scene, Parameter::Volume, &grid, false)?;
        extend_to_fold(ctx, scene, &mut t)?;
        if let Some(p) = t.nearest(0.05) {
            ctx.cross_check(format!("fig6-7 {kind} V = {}", num(p.value)), p);
        }
        let _ = k;
        angle_panels.push(angles(&t, scene));
        tension_panels.push(tensions(&t, scene));
        let mut v = key_values(&t, scene);
        if scene.kind() == Kind::Pendent && ctx.opts.cross_check {
            let sh = elastocap_shoot::pendent_max_volume(scene, &Default::default());
            v["fold_v_max_shooting"] = json!(sh.ok().map(|m| m.volume));
        }
        summary.push(format!(
            "fig7 {kind}: T_dm - T0 within {:.2}..{:.2} % of T0, T0 - T_wm within {:.1}..{:.1} % (paper: 1-5 % and 15-20 %){}",
            v["t_dm_above_t0_percent"][0].as_f64().unwrap_or(f64::NAN),
            v["t_dm_above_t0_percent"][1].as_f64().unwrap_or(f64::NAN),
            v["t_wm_below_t0_percent"][0].as_f64().unwrap_or(f64::NAN),
            v["t_wm_below_t0_percent"][1].as_f64().unwrap_or(f64::NAN),
            t.fold.map_or(String::new(), |f| format!("; fold at V_max = {f:.5}")),
        ));
        out.insert(kind.to_string(), v);
    }
    let t0 = ctx.scenes.sessile.pretension();
    let fold = out
        .get("pendent")
        .and_then(|v| v["fold_v_max"].as_f64())
        .map_or(String::new(), |f| {
            format!(" The pendent branch ends at its fold $V̄_{{\\mathrm{{max}}}}$ = {f:.4} (dashed vertical line): a larger pendent drop has no equilibrium.")
        });
    let c6 = format!(
        "The drop angle $θ_d$ and the wet and dry membrane angles $θ_{{wm}}$, $θ_{{dm}}$ against the drop volume $V̄$ for (a) a sessile and (b) a pendent drop; membrane pre-tension $T̄_0$ = {}.{fold}",
        num(t0)
    );
    let c7 = format!(
        "The wet and dry membrane tensions $T̄_{{wm}}$, $T̄_{{dm}}$ against the drop volume $V̄$ for (a) a sessile and (b) a pendent drop; $T̄_0$ = {t}. The numbered dotted guide lines are (1) 0.80 $T̄_0$, (2) 0.85 $T̄_0$, (3) 1.01 $T̄_0$ and (4) 1.05 $T̄_0$: the grey bands are the paper's \"within 15–20 % of $T̄_0$\" for $T̄_{{wm}}$ and \"within 1–5 %\" for $T̄_{{dm}}$.{fold}",
        t = num(t0)
    );
    Ok(Made {
        name: "fig6_fig7",
        figures: vec![
            ("fig6", Figure::grid(angle_panels, 1, 2), c6),
            ("fig7", Figure::grid(tension_panels, 1, 2), c7),
        ],
        values: serde_json::Value::Object(out),
        summary,
    })
}

/// The fold as a vertical dashed line, and the x range to show it.
fn fold_line(ax: &mut Axes, t: &Traced) {
    if let Some(f) = t.fold {
        ax.ref_lines.push(RefLine::vertical(
            f,
            format!("$V̄_{{\\mathrm{{max}}}}$ = {}", labels::fixed(f, 4)),
        ));
    }
    ax.x_range = Some(AXIS);
}

fn angles(t: &Traced, scene: &Scene) -> Axes {
    let mut ax = Axes::new(labels::V, labels::ANGLES);
    for (k, (q, name)) in [
        (Quantity::ThetaD, labels::THETA_D),
        (Quantity::ThetaWm, labels::THETA_WM),
        (Quantity::ThetaDm, labels::THETA_DM),
    ]
    .into_iter()
    .enumerate()
    {
        ax.curves
            .push(Curve::new(name, t.series(q)).with_style(line(k, 0.0)));
    }
    if scene.kind() == Kind::Pendent {
        ax.ref_lines.push(RefLine::horizontal(0.0, ""));
    }
    fold_line(&mut ax, t);
    ax.legend = LegendPosition::Best;
    ax
}

fn tensions(t: &Traced, scene: &Scene) -> Axes {
    let mut ax = Axes::new(labels::V, labels::TENSIONS);
    ax.curves
        .push(Curve::new(labels::T_WM, t.series(Quantity::TWm)).with_style(line(0, 0.0)));
    ax.curves
        .push(Curve::new(labels::T_DM, t.series(Quantity::TDm)).with_style(line(1, 0.0)));
    let t0 = scene.pretension();
    ax.ref_lines.push(RefLine::horizontal(
        t0,
        format!("{} = {}", labels::T0, num(t0)),
    ));
    // the paper's numbered guide lines and the bands between them
    for (k, f) in GUIDES.into_iter().enumerate() {
        ax.ref_lines.push(
            RefLine::horizontal(f * t0, format!("({}) {}", k + 1, labels::fixed(f * t0, 3)))
                .with_style(Style::line(Dash::Dotted, 0.3, 0.6)),
        );
    }
    ax.bands
        .push(Band::horizontal(GUIDES[0] * t0, GUIDES[1] * t0));
    ax.bands
        .push(Band::horizontal(GUIDES[2] * t0, GUIDES[3] * t0));
    fold_line(&mut ax, t);
    ax.y_range = Some(TENSION_AXIS);
    ax
}

/// Min and max of `f` over the points.
fn range(t: &Traced, f: impl Fn(&super::curve::Point) -> f64) -> [f64; 2] {
    t.points()
        .map(f)
        .fold([f64::INFINITY, f64::NEG_INFINITY], |r, x| {
            [r[0].min(x), r[1].max(x)]
        })
}

/// Whether `f` only rises (+1), only falls (-1) along the curve, or neither (0).
fn monotone(t: &Traced, f: impl Fn(&super::curve::Point) -> f64) -> i32 {
    let v: Vec<f64> = t.points().map(f).collect();
    let up = v.windows(2).all(|w| w[1] > w[0]);
    let down = v.windows(2).all(|w| w[1] < w[0]);
    if up {
        1
    } else if down {
        -1
    } else {
        0
    }
}

fn key_values(t: &Traced, scene: &Scene) -> serde_json::Value {
    let t0 = scene.pretension();
    let first = t.points().next();
    let last = t.points().last();
    let values = json!({
        "pretension": t0,
        "volumes": [VOLUMES.0, VOLUMES.1],
        "points": t.points().count(),
        "missed": t.missed().map(|m| json!({"volume": m.value, "status": m.status})).collect::<Vec<_>>(),
        "fold_v_max": t.fold,
        "last_volume": last.map(|p| p.value),
        "t_dm_above_t0_percent": range(t, |p| 100.0 * (p.report.t_dm - t0) / t0),
        "t_wm_below_t0_percent": range(t, |p| 100.0 * (t0 - p.report.t_wm) / t0),
        "t_dm_minus_t_wm": range(t, |p| p.report.t_dm - p.report.t_wm),
        "t_wm_below_t0_under_15_percent_from_volume": t
            .points()
            .find(|p| (t0 - p.report.t_wm) / t0 < 0.15)
            .map(|p| p.value),
        "t_dm_above_t0_over_1_percent_from_volume": t
            .points()
            .find(|p| (p.report.t_dm - t0) / t0 > 0.01)
            .map(|p| p.value),
        "cos_young": scene.surface().map(|s| s.cos_young()),
        "monotone": with(json!({
            "theta_d": monotone(t, |p| p.report.theta_d_deg),
            "theta_wm": monotone(t, |p| p.report.theta_wm_deg),
            "abs_theta_wm": monotone(t, |p| p.report.theta_wm_deg.abs()),
            "theta_dm": monotone(t, |p| p.report.theta_dm_deg),
        }), by_quantity(&[Quantity::TWm, Quantity::TDm], |q| monotone(t, |p| p.report.value(q)))),
    });
    // the angles at the first and the last point
    let ends = |q| {
        [
            first.map(|p| p.report.value(q)),
            last.map(|p| p.report.value(q)),
        ]
    };
    with(values, by_quantity(&Quantity::ANGLES, ends))
}
