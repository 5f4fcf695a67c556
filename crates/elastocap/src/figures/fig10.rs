//! Fig 10: the effect of the membrane's surface energies — gamma_sv = 0 and
//! gamma_sl in {0, 0.25, 0.5, 0.75} (solid, dashed, dash-dot, dotted, the
//! paper's convention), V = 0.05, against T0: (a) angles, (b) tensions,
//! (c) contact radius.

use elastocap_model::Parameter;
use elastocap_plot::{Annotation, Axes, Curve, Figure, LegendPosition};
use serde_json::json;

use super::curve::{logspace, with_values, Traced};
use super::labels::{self, line, num};
use super::{Ctx, FigureError, Made};

/// The membrane–liquid energies of the figure.
pub const GAMMA_SL: [f64; 4] = [0.0, 0.25, 0.5, 0.75];
/// The pre-tension range.
pub const PRETENSIONS: (f64, f64) = (1.0, 20.0);
/// The paper's statement: theta_d changes by about this much over gamma_sl in [0, 0.75].
pub const PAPER_CHANGE_DEG: f64 = 40.0;

/// The pre-tension of the cross-checked point (on the grid).
const CHECKED_PRETENSION: f64 = 2.0;

/// Grey levels of the three angles (the dash tells gamma_sl).
const GREYS: [f64; 3] = [0.0, 0.35, 0.6];

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let base = ctx.scenes.surface_energies.clone();
    let grid = with_values(
        logspace(PRETENSIONS.0, PRETENSIONS.1, ctx.opts.points),
        &[CHECKED_PRETENSION],
    );
    let mut traced = Vec::new();
    for g in GAMMA_SL {
        let scene = base
            .with(Parameter::GammaSl, g)
            .map_err(|source| FigureError::Scene {
                path: "surface-energies.toml (gamma_sl)".into(),
                source,
            })?;
        let t = ctx.trace(
            "fig10",
            &format!("gamma_sl = {}", num(g)),
            &scene,
            Parameter::Pretension,
            &grid,
            true,
        )?;
        if g == 0.75 {
            if let Some(p) = t.nearest(CHECKED_PRETENSION) {
                ctx.cross_check(format!("fig10 gamma_sl = 0.75, T0 = {}", num(p.value)), p);
            }
        }
        traced.push((g, t));
    }

    let mut a = Axes::new(labels::T0, labels::ANGLES);
    let mut b = Axes::new(labels::T0, labels::TENSIONS_OVER_T0);
    let mut c = Axes::new(labels::T0, labels::A);
    for (ax, title) in [(&mut a, "(a)"), (&mut b, "(b)"), (&mut c, "(c)")] {
        ax.title = title.into();
        ax.log_x = true;
    }
    for (k, (g, t)) in traced.iter().enumerate() {
        let legend = format!("γ̄_{{sl}} = {}", num(*g));
        for (i, q) in ["theta_d_deg", "theta_wm_deg", "theta_dm_deg"]
            .into_iter()
            .enumerate()
        {
            let label = if i == 0 {
                legend.clone()
            } else {
                String::new()
            };
            a.curves
                .push(Curve::new(label, t.series(q)).with_style(line(k, GREYS[i])));
        }
        let ratio = |q: &'static str| {
            t.xy(move |p| [p.value, p.report.quantity(q).unwrap_or(f64::NAN) / p.value])
        };
        b.curves
            .push(Curve::new(legend.clone(), ratio("t_wm")).with_style(line(k, 0.0)));
        b.curves
            .push(Curve::new("", ratio("t_dm")).with_style(line(k, 0.6)));
        c.curves
            .push(Curve::new(legend, t.series("contact_radius")).with_style(line(k, 0.0)));
    }
    // name the groups of curves where they are apart: above the topmost of each group
    let label_at = |i: usize, t0: f64, q: &str, name: &str, dy: f64| -> Option<Annotation> {
        let p = traced[i].1.nearest(t0)?;
        let y = p.report.quantity(q)? / if q.starts_with("t_") { p.value } else { 1.0 };
        Some(
            Annotation {
                marker: None,
                ..Annotation::new([p.value, y], name)
            }
            .offset(4.0, dy),
        )
    };
    let last = traced.len() - 1;
    a.annotations.extend(
        [
            label_at(last, 3.0, "theta_d_deg", labels::THETA_D, 10.0),
            label_at(0, 3.0, "theta_wm_deg", labels::THETA_WM, 8.0),
            label_at(last, 1.6, "theta_dm_deg", labels::THETA_DM, 8.0),
        ]
        .into_iter()
        .flatten(),
    );
    b.annotations.extend(
        [
            label_at(last, 1.6, "t_wm", "T̄_{wm} / T̄_0", 8.0),
            label_at(0, 3.0, "t_dm", "T̄_{dm} / T̄_0 (grey)", -16.0),
        ]
        .into_iter()
        .flatten(),
    );
    a.y_range = Some([0.0, 170.0]);
    a.legend = LegendPosition::UpperLeft;
    b.legend = LegendPosition::UpperRight;
    b.y_range = Some([0.94, 1.8]);
    c.legend = LegendPosition::Best;

    let (values, summary) = key_values(&traced, &grid, base.gamma_sv());
    Ok(Made {
        name: "fig10",
        figures: vec![("fig10", Figure::grid(vec![a, b, c], 1, 3, [1800, 580]))],
        values,
        summary,
    })
}

/// Quantity `q` of the curve of `gamma_sl[i]` at pre-tension `t0`.
fn at(traced: &[(f64, Traced)], i: usize, t0: f64, q: &str) -> Option<f64> {
    traced[i]
        .1
        .points()
        .find(|p| p.value == t0)
        .and_then(|p| p.report.quantity(q))
}

fn key_values(
    traced: &[(f64, Traced)],
    grid: &[f64],
    gamma_sv: f64,
) -> (serde_json::Value, Vec<String>) {
    let last = traced.len() - 1;
    let change = |i: usize, j: usize, t0: f64, q: &str| -> Option<f64> {
        Some(at(traced, j, t0, q)? - at(traced, i, t0, q)?)
    };
    let rows: Vec<serde_json::Value> = grid
        .iter()
        .filter_map(|&k| {
            Some(json!({
                "pretension": k,
                "theta_d_change_0_to_075": change(0, last, k, "theta_d_deg")?,
                "theta_d_change_0_to_05": change(0, 2, k, "theta_d_deg"),
                "theta_d_change_025_to_075": change(1, last, k, "theta_d_deg"),
                "theta_wm_change": change(0, last, k, "theta_wm_deg"),
                "theta_dm_change": change(0, last, k, "theta_dm_deg"),
                "t_wm_change_percent": Some(100.0 * change(0, last, k, "t_wm")? / at(traced, 0, k, "t_wm")?),
                "t_dm_spread_percent": Some(100.0 * change(0, last, k, "t_dm")? / at(traced, 0, k, "t_dm")?),
                "contact_radius_change": change(0, last, k, "contact_radius"),
            }))
        })
        .collect();
    let d: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            (
                r["pretension"].as_f64().unwrap_or(f64::NAN),
                r["theta_d_change_0_to_075"].as_f64().unwrap_or(f64::NAN),
            )
        })
        .collect();
    let (dmin, dmax) = d
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x.1), b.max(x.1))
        });
    // the pre-tensions where the change is within 5 deg of the paper's 40 deg
    let near: Vec<f64> = d
        .iter()
        .filter(|x| (x.1 - PAPER_CHANGE_DEG).abs() <= 5.0)
        .map(|x| x.0)
        .collect();
    // the rigid substrate's change: Young angles from (6.1), cos theta_Y = gamma_sv - gamma_sl
    let young = |g: f64| (gamma_sv - g).acos().to_degrees();
    let rigid = young(GAMMA_SL[last]) - young(GAMMA_SL[0]);
    let values = json!({
        "gamma_sv": gamma_sv,
        "gamma_sl": GAMMA_SL,
        "pretensions": [PRETENSIONS.0, PRETENSIONS.1],
        "missed": traced.iter().map(|(g, t)| json!({"gamma_sl": g, "missed": t.missed().count()})).collect::<Vec<_>>(),
        "theta_d_change_range_deg": [dmin, dmax],
        "rigid_limit_change_deg": rigid,
        "pretensions_with_change_within_5_deg_of_40": near,
        "by_pretension": rows,
    });
    let summary = vec![format!(
        "fig10: theta_d changes by {dmin:.1}..{dmax:.1} deg over gamma_sl in [0, 0.75] for T0 in [{}, {}] (rigid limit {rigid:.2} deg; the paper says ~40 deg: within 5 deg of it at {} of {} pre-tensions)",
        num(PRETENSIONS.0),
        num(PRETENSIONS.1),
        near.len(),
        d.len()
    )];
    (values, summary)
}
