//! Fig 10: the effect of the membrane's surface energies — gamma_sv = 0 and
//! gamma_sl in {0, 0.25, 0.5, 0.75} (solid, dashed, dash-dot, dotted, the
//! paper's convention), V = 0.05, against T0: (a) angles, (b) tensions,
//! (c) contact radius.

use elastocap_model::{Parameter, Quantity, Scene};
use elastocap_plot::{Axes, Curve, Dash, Figure, LegendPosition, Marker, MarkerShape, Style};
use serde_json::json;

use super::context::{Ctx, Made};
use super::curve::{logspace, with_values, Traced};
use super::error::FigureError;
use super::labels::{self, line, num};

/// The membrane–liquid energies of the figure.
pub const GAMMA_SL: [f64; 4] = [0.0, 0.25, 0.5, 0.75];
/// The pre-tension range.
pub const PRETENSIONS: (f64, f64) = (1.0, 20.0);
/// The paper's statement: theta_d changes by about this much over gamma_sl in [0, 0.75].
pub const PAPER_CHANGE_DEG: f64 = 40.0;

/// The pre-tension of the cross-checked point (on the grid).
const CHECKED_PRETENSION: f64 = 2.0;

/// Markers of the gamma_sl series in (b) when drawn in T.
const SERIES_MARKS: [Option<MarkerShape>; 4] = [
    None,
    Some(MarkerShape::Square),
    Some(MarkerShape::TriangleUp),
    Some(MarkerShape::Diamond),
];

/// Grey levels of the three angles (the dash tells gamma_sl).
const GREYS: [f64; 3] = [0.0, 0.4, 0.62];

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let base = ctx.scenes.surface_energies.clone();
    let grid = with_values(
        logspace(PRETENSIONS.0, PRETENSIONS.1, ctx.opts.points),
        &[CHECKED_PRETENSION],
    );
    let traced = trace_curves(ctx, &base, &grid)?;
    let normalize = ctx.opts.normalize;
    let fig = drawn(&traced, base.gamma_sv(), normalize);
    let caption = caption(&base, normalize);
    let (values, summary) = key_values(&traced, &grid, base.gamma_sv());
    Ok(Made {
        name: "fig10",
        figures: vec![("fig10", fig, caption)],
        values,
        summary,
    })
}

/// One curve against T0 over `grid` for each gamma_sl of [`GAMMA_SL`].
fn trace_curves(
    ctx: &mut Ctx,
    base: &Scene,
    grid: &[f64],
) -> Result<Vec<(f64, Traced)>, FigureError> {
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
            grid,
            true,
        )?;
        if g == 0.75 {
            if let Some(p) = t.nearest(CHECKED_PRETENSION) {
                ctx.cross_check(format!("fig10 gamma_sl = 0.75, T0 = {}", num(p.value)), p);
            }
        }
        traced.push((g, t));
    }
    Ok(traced)
}

/// The three angles told apart by grey and marker (gamma_sl by the dash).
fn angle_marks() -> [Option<Marker>; 3] {
    [
        None,
        Some(Marker::new(MarkerShape::Circle, false).sized(2.8)),
        Some(Marker::new(MarkerShape::TriangleUp, true).sized(2.8)),
    ]
}

/// `st` with marker `m` every 18 pt (none without one).
fn with_mark(st: Style, m: Option<Marker>) -> Style {
    match m {
        Some(m) => st.with_marker(Marker {
            every_pt: 18.0,
            ..m
        }),
        None => st,
    }
}

/// The figure: (a) angles, (b) tensions (in T, or T / T0 with
/// `normalize`), (c) contact radius against T0, one dash per gamma_sl.
fn drawn(traced: &[(f64, Traced)], gamma_sv: f64, normalize: bool) -> Figure {
    let mut a = Axes::new(labels::T0, labels::ANGLES);
    let mut b = Axes::new(
        labels::T0,
        if normalize {
            labels::TENSIONS_OVER_T0
        } else {
            labels::TENSIONS
        },
    );
    let mut c = Axes::new(labels::T0, labels::A);
    for ax in [&mut a, &mut b, &mut c] {
        ax.log_x = true;
    }
    // T spans the 20-fold range of T0: log-log, as T / T0 is linear
    b.log_y = !normalize;
    let angle_marks = angle_marks();
    for (k, (g, t)) in traced.iter().enumerate() {
        for (i, q) in Quantity::ANGLES.into_iter().enumerate() {
            a.curves.push(
                Curve::new("", t.series(q))
                    .with_style(with_mark(line(k, GREYS[i]), angle_marks[i])),
            );
        }
        let tension = |q: Quantity| {
            t.xy(move |p| {
                let v = p.report.value(q);
                [p.value, if normalize { v / p.value } else { v }]
            })
        };
        // in T (not T / T0) the curves of the four gamma_sl merge at large
        // T0: each gets its own marker as well as its dash
        let series = |st: Style| match (normalize, SERIES_MARKS[k % SERIES_MARKS.len()]) {
            (false, Some(m)) => st.with_marker(Marker {
                every_pt: 16.0,
                ..Marker::new(m, true).sized(2.6)
            }),
            _ => st,
        };
        b.curves
            .push(Curve::new("", tension(Quantity::TWm)).with_style(series(line(k, 0.0))));
        // with gamma_sv = gamma_sl = 0 the two tensions are equal (T_dm - T_wm
        // = gamma_sv - gamma_sl): the dry one gets markers so both show
        let dry = if *g == 0.0 && gamma_sv == 0.0 {
            line(k, 0.55).with_marker(Marker {
                every_pt: 12.0,
                ..Marker::new(MarkerShape::Circle, false).sized(2.8)
            })
        } else {
            series(line(k, 0.55))
        };
        b.curves
            .push(Curve::new("", tension(Quantity::TDm)).with_style(dry));
        c.curves
            .push(Curve::new("", t.series(Quantity::ContactRadius)).with_style(line(k, 0.0)));
    }
    keys(&mut a, &mut b, gamma_sv);
    a.y_range = Some([0.0, 170.0]);
    c.legend = LegendPosition::None;
    let mut fig = Figure::grid(vec![a, b, c], 1, 3);
    // the dash of each gamma_sl, shared by the three panels
    fig.legend = traced
        .iter()
        .enumerate()
        .map(|(k, (g, _))| Curve::key(format!("$γ̄_{{sl}}$ = {}", num(*g)), line(k, 0.0)))
        .collect();
    fig
}

/// The keys of (a) and (b): angles and tensions by grey and marker.
fn keys(a: &mut Axes, b: &mut Axes, gamma_sv: f64) {
    let key = |label: &str, st: Style| Curve::key(label, st);
    for (i, name) in [labels::THETA_D, labels::THETA_WM, labels::THETA_DM]
        .iter()
        .enumerate()
    {
        a.curves.push(key(
            name,
            with_mark(
                elastocap_plot::Style::line(Dash::Solid, GREYS[i], 1.0),
                angle_marks()[i],
            ),
        ));
    }
    b.curves.push(key(
        labels::T_WM,
        elastocap_plot::Style::line(Dash::Solid, 0.0, 1.0),
    ));
    b.curves.push(key(
        labels::T_DM,
        elastocap_plot::Style::line(Dash::Solid, 0.55, 1.0),
    ));
    if gamma_sv == 0.0 && GAMMA_SL.contains(&0.0) {
        b.curves.push(key(
            "$T̄_{dm} = T̄_{wm}$ at $γ̄_{sl}$ = 0",
            Style::markers(Marker::new(MarkerShape::Circle, false).sized(2.8)),
        ));
    }
}

/// The figure's caption.
fn caption(base: &Scene, normalize: bool) -> String {
    format!(
        "The membrane's surface energies: $γ̄_{{sv}}$ = {} and $γ̄_{{sl}}$ = {} (solid, dashed, dash-dot, dotted, the paper's convention), a sessile drop of $V̄$ = {}, against the pre-tension $T̄_0$: (a) the drop angle $θ_d$ (black) and the membrane angles $θ_{{wm}}$ (grey, open circles), $θ_{{dm}}$ (light grey, triangles); (b) the wet (black) and dry (grey) membrane tensions{}; at $γ̄_{{sl}}$ = 0 they are equal ($T̄_{{dm}} − T̄_{{wm}} = γ̄_{{sv}} − γ̄_{{sl}}$), the dry one drawn with circles on the wet one; (c) the contact radius $ā$.",
        num(base.gamma_sv()),
        GAMMA_SL.iter().map(|g| num(*g)).collect::<Vec<_>>().join(", "),
        num(base.volume()),
        if normalize {
            " relative to $T̄_0$"
        } else {
            ", where the curves of the four $γ̄_{sl}$ merge as $T̄_0$ grows, with filled markers as well (none, squares, triangles, diamonds for $γ̄_{sl}$ = 0 … 0.75)"
        }
    )
}

/// Quantity `q` of the curve of `gamma_sl[i]` at pre-tension `t0`.
fn at(traced: &[(f64, Traced)], i: usize, t0: f64, q: Quantity) -> Option<f64> {
    traced[i]
        .1
        .points()
        .find(|p| p.value == t0)
        .map(|p| p.report.value(q))
}

fn key_values(
    traced: &[(f64, Traced)],
    grid: &[f64],
    gamma_sv: f64,
) -> (serde_json::Value, Vec<String>) {
    let last = traced.len() - 1;
    let change = |i: usize, j: usize, t0: f64, q: Quantity| -> Option<f64> {
        Some(at(traced, j, t0, q)? - at(traced, i, t0, q)?)
    };
    let rows: Vec<serde_json::Value> = grid
        .iter()
        .filter_map(|&k| {
            Some(json!({
                "pretension": k,
                "theta_d_change_0_to_075": change(0, last, k, Quantity::ThetaD)?,
                "theta_d_change_0_to_05": change(0, 2, k, Quantity::ThetaD),
                "theta_d_change_025_to_075": change(1, last, k, Quantity::ThetaD),
                "theta_wm_change": change(0, last, k, Quantity::ThetaWm),
                "theta_dm_change": change(0, last, k, Quantity::ThetaDm),
                "t_wm_change_percent": Some(100.0 * change(0, last, k, Quantity::TWm)? / at(traced, 0, k, Quantity::TWm)?),
                "t_dm_spread_percent": Some(100.0 * change(0, last, k, Quantity::TDm)? / at(traced, 0, k, Quantity::TDm)?),
                "contact_radius_change": change(0, last, k, Quantity::ContactRadius),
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
