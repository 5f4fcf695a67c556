//! Fig 9: a sessile drop of V = 0.05 against the pre-tension T0: (a) the
//! membrane tensions, (b) the angles, with an inset of the angles against
//! T_wm. As T0 grows the rigid substrate is recovered: theta_d -> Young
//! angle, theta_wm, theta_dm -> 0 (checked on to T0 = 1000).

use elastocap_model::{Parameter, Quantity};
use elastocap_plot::{Axes, Curve, Figure, Inset, LegendPosition, RefLine};
use serde_json::json;

use super::context::{Ctx, Made};
use super::curve::{logspace, with_values, Point, Traced};
use super::error::FigureError;
use super::labels::{self, line, num};
use super::values::{of_report, with};

/// The pre-tension range of the figure (above 2 gamma_sv = 1).
pub const PRETENSIONS: (f64, f64) = (1.1, 20.0);
/// Pre-tensions of the rigid-limit check (not drawn).
pub const LIMIT: [f64; 6] = [20.0, 50.0, 100.0, 200.0, 500.0, 1000.0];
/// The inset's T_wm range (where the angles change fast).
const INSET_T_WM: f64 = 4.0;

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let scene = ctx.scenes.pretension.clone();
    let grid = with_values(
        logspace(PRETENSIONS.0, PRETENSIONS.1, ctx.opts.points),
        &[scene.pretension()],
    );
    let t = ctx.trace(
        "fig9",
        "sessile",
        &scene,
        Parameter::Pretension,
        &grid,
        true,
    )?;
    let lim = ctx.trace(
        "fig9",
        "rigid limit",
        &scene,
        Parameter::Pretension,
        &LIMIT,
        true,
    )?;
    for target in [PRETENSIONS.0, PRETENSIONS.1] {
        if let Some(p) = t.nearest(target) {
            ctx.cross_check(format!("fig9 T0 = {}", num(p.value)), p);
        }
    }
    let young = scene
        .surface()
        .map_or(90.0, |s| s.young_angle().to_degrees());

    // (a) tensions: T as the paper draws it (log-log: T0 grows 20-fold),
    // or T / T0 with --normalize
    let normalize = ctx.opts.normalize;
    let mut a = Axes::new(
        labels::T0,
        if normalize {
            labels::TENSIONS_OVER_T0
        } else {
            labels::TENSIONS
        },
    );
    let tension = |q: Quantity| {
        t.xy(move |p| {
            let v = p.report.value(q);
            [p.value, if normalize { v / p.value } else { v }]
        })
    };
    a.curves
        .push(Curve::new(labels::T_WM, tension(Quantity::TWm)).with_style(line(0, 0.0)));
    a.curves
        .push(Curve::new(labels::T_DM, tension(Quantity::TDm)).with_style(line(1, 0.0)));
    if normalize {
        a.ref_lines.push(RefLine::horizontal(1.0, "$T̄ = T̄_0$"));
    } else {
        // T grows with T0 twenty-fold: log-log (T_dm lies within 1-5 % of T0)
        a.log_y = true;
    }
    a.log_x = true;
    a.legend = LegendPosition::Best;

    // (b) angles, inset against T_wm
    let mut b = Axes::new(labels::T0, labels::ANGLES);
    let mut inset = Axes::new(labels::T_WM, "$θ$ (deg)");
    let names = [
        (Quantity::ThetaD, labels::THETA_D),
        (Quantity::ThetaWm, labels::THETA_WM),
        (Quantity::ThetaDm, labels::THETA_DM),
    ];
    for (k, (q, name)) in names.into_iter().enumerate() {
        b.curves
            .push(Curve::new(name, t.series(q)).with_style(line(k, 0.0)));
        let pts = t.xy(|p| {
            if p.report.t_wm <= INSET_T_WM {
                [p.report.t_wm, p.report.value(q)]
            } else {
                [f64::NAN, f64::NAN]
            }
        });
        inset
            .curves
            .push(Curve::new("", pts).with_style(line(k, 0.0)));
    }
    b.ref_lines.push(RefLine::horizontal(
        young,
        format!("$θ_{{dY}}$ = {}°", num(young)),
    ));
    b.log_x = true;
    b.y_range = Some([0.0, 100.0]);
    b.legend = LegendPosition::Best;
    inset.legend = LegendPosition::None;
    inset.y_range = Some([0.0, 80.0]);
    // between theta_d (above) and theta_wm, theta_dm (below)
    b.inset = Some(Inset {
        axes: Box::new(inset),
        rect: [0.45, 0.2, 0.98, 0.6],
    });

    let (values, summary) = key_values(&t, &lim, young, scene.pretension());
    let caption = format!(
        "A sessile drop of $V̄$ = {} against the membrane pre-tension $T̄_0$: (a) the wet and dry membrane tensions {}, (b) the drop angle $θ_d$ and the membrane angles $θ_{{wm}}$, $θ_{{dm}}$, with the inset plotting them against $T̄_{{wm}}$. As $T̄_0$ grows the rigid substrate is recovered: $θ_d$ tends to the Young angle $θ_{{dY}}$ = {}° (dashed), the membrane angles to 0. $γ̄_{{sv}}$ = {}, $γ̄_{{sl}}$ = {}.",
        num(scene.volume()),
        if normalize { "relative to $T̄_0$ (dashed: $T̄ = T̄_0$)" } else { "($T̄_{dm}$ within a few per cent of $T̄_0$)" },
        num(young),
        num(scene.gamma_sv()),
        labels::fixed(scene.gamma_sl(), 4)
    );
    Ok(Made {
        name: "fig9",
        figures: vec![("fig9", Figure::grid(vec![a, b], 1, 2), caption)],
        values,
        summary,
    })
}

/// The pre-tension where theta_wm falls below theta_d (and T_wm there).
fn crossover(t: &Traced) -> Option<(f64, f64)> {
    let pts: Vec<&Point> = t.points().collect();
    pts.windows(2).find_map(|w| {
        let d0 = w[0].report.theta_wm_deg - w[0].report.theta_d_deg;
        let d1 = w[1].report.theta_wm_deg - w[1].report.theta_d_deg;
        (d0 > 0.0 && d1 <= 0.0).then(|| {
            let s = d0 / (d0 - d1);
            (
                w[0].value + s * (w[1].value - w[0].value),
                w[0].report.t_wm + s * (w[1].report.t_wm - w[0].report.t_wm),
            )
        })
    })
}

fn key_values(
    t: &Traced,
    lim: &Traced,
    young: f64,
    t0_scene: f64,
) -> (serde_json::Value, Vec<String>) {
    let row = |p: &Point| {
        let row = json!({
            "pretension": p.value,
            "young_minus_theta_d_deg": young - p.report.theta_d_deg,
            "t_wm_below_t0_percent": 100.0 * (p.value - p.report.t_wm) / p.value,
            "t_dm_above_t0_percent": 100.0 * (p.report.t_dm - p.value) / p.value,
        });
        with(row, of_report(&p.report, &Quantity::ANGLES))
    };
    let low = t.points().next();
    let at_scene = t.nearest(t0_scene);
    let limit_rows: Vec<_> = lim.points().map(row).collect();
    let far = lim.points().last();
    let cross = crossover(t);
    let values = json!({
        "young_angle_deg": young,
        "pretensions": [PRETENSIONS.0, PRETENSIONS.1],
        "points": t.points().count(),
        "missed": t.missed().count(),
        "lowest": low.map(row),
        "at_scene_pretension": at_scene.filter(|p| p.value == t0_scene).map(row),
        "rigid_limit": limit_rows,
        "young_minus_theta_d_times_t0": far.map(|p| (young - p.report.theta_d_deg) * p.value),
        "theta_wm_equals_theta_d_at": cross.map(|(t0, twm)| json!({"pretension": t0, (Quantity::TWm.name()): twm})),
    });
    let mut summary = Vec::new();
    if let Some(p) = far {
        summary.push(format!(
            "fig9: at T0 = {} theta_d = {:.3} deg (Young {} deg; gap x T0 = {:.1} deg), theta_wm = {:.4} deg, theta_dm = {:.4} deg: the rigid limit is recovered",
            num(p.value),
            p.report.theta_d_deg,
            num(young),
            (young - p.report.theta_d_deg) * p.value,
            p.report.theta_wm_deg,
            p.report.theta_dm_deg
        ));
    }
    if let Some((t0, twm)) = cross {
        summary.push(format!(
            "fig9 inset: theta_wm > theta_d below T_wm = {twm:.3} (T0 = {t0:.3})"
        ));
    }
    (values, summary)
}
