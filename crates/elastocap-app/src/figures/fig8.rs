//! Fig 8: the meridional and circumferential stretches along the membrane
//! under a sessile drop of V = 0.0025 at T0 = 1.5. Our profile measures
//! stretches from the pre-stretched state (lambda_s, lambda_phi), which need
//! no material constant; the paper's hats are from the unstretched state,
//! lambda-hat = lambda_0 lambda with lambda_0^2 = (T0 - 2 gamma_sv) / alpha0
//! (3.14), and are drawn when the scene gives membrane.alpha0.

use elastocap_model::{Curve as Part, Parameter, Quantity, Scene};
use elastocap_plot::{Axes, Curve, Figure, LegendPosition, RefLine};
use serde_json::json;

use super::context::{missing, Ctx, Made};
use super::curve::logspace;
use super::error::FigureError;
use super::labels::{self, line, num};

/// The largest stretch the paper quotes (§6: "as large as 15%").
pub const PAPER_STRETCH: f64 = 1.15;
/// Volumes at which the stretch at the triple point is also reported.
const VOLUMES: (f64, f64, usize) = (0.0025, 0.15, 12);

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let scene = ctx.scenes.stretches.clone();
    let v = scene.volume();
    let t = ctx.trace("fig8", "sessile", &scene, Parameter::Volume, &[v], false)?;
    let p = t.points().next().ok_or_else(|| missing("fig8", &t, v))?;
    ctx.cross_check(format!("fig8 sessile V = {}", num(v)), p);
    let prof = elastocap_fe::profile::profile(&p.solution);
    let lambda0 = scene.pre_stretch();
    let scale = lambda0.unwrap_or(1.0);
    let (s_name, phi_name) = if lambda0.is_some() {
        ("$λ̂_s$", "$λ̂_φ$")
    } else {
        ("$λ_s$", "$λ_φ$")
    };
    let series = |f: fn(&elastocap_model::ProfileRow) -> Option<f64>| -> Vec<[f64; 2]> {
        let mut pts = Vec::new();
        for part in [Part::Wet, Part::Dry] {
            pts.extend(
                prof.rows
                    .iter()
                    .filter(|r| r.curve == part)
                    .map(|r| [r.r, f(r).unwrap_or(f64::NAN) * scale]),
            );
        }
        pts
    };
    let ls = series(|r| r.lambda_s);
    let lphi = series(|r| r.lambda_phi);
    let product: Vec<[f64; 2]> = ls
        .iter()
        .zip(&lphi)
        .map(|(a, b)| [a[0], a[1] * b[1] / (scale * scale)])
        .collect();
    let a = p.report.contact_radius;
    let ax = stretch_axes([&ls, &lphi, &product], (s_name, phi_name), a);
    let (at_tp, reach) = triple_point_stretch(ctx, &scene)?;

    // the nodal values average the elements beside a node; the triple
    // point's own (one-sided) value is the largest
    let max_s = ls
        .iter()
        .map(|x| x[1])
        .fold(p.report.stretch_s_wet * scale, f64::max);
    let min_phi = lphi.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
    let (pmin, pmax) = product
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x[1]), b.max(x[1]))
        });
    // the lambda_0 (and alpha0) that would make the largest hat stretch 1.15
    let raw_max = max_s / scale;
    let lambda0_for_paper = PAPER_STRETCH / raw_max;
    let alpha0_for_paper = scene.mechanical_pretension() / lambda0_for_paper.powi(2);
    let values = json!({
        "volume": v,
        "pretension": scene.pretension(),
        "stretches_from": if lambda0.is_some() { "unstretched state (hats)" } else { "pre-stretched state" },
        "lambda0": lambda0,
        "max_lambda_s": max_s,
        "max_lambda_s_at_r": ls.iter().max_by(|a, b| a[1].total_cmp(&b[1])).map(|x| x[0]),
        "lambda_s_triple_point": p.report.stretch_s_wet * scale,
        "min_lambda_phi": min_phi,
        (Quantity::ContactRadius.name()): a,
        "lambda_s_lambda_phi_range": [pmin, pmax],
        "t_m_over_t0m": p.report.t_m / scene.mechanical_pretension(),
        "element_t_m_variation": p.report.tm_variation,
        "for_paper_15_percent": {
            "lambda0": lambda0_for_paper,
            "alpha0": alpha0_for_paper,
        },
        "triple_point_stretch_vs_volume": at_tp,
        "volume_where_pre_stretched_lambda_s_reaches_1_15": reach,
    });
    let summary = vec![format!(
        "fig8: at V = {} the largest lambda_s (from the {}) is {:.4} (+{:.1} %), min lambda_phi {:.4}; \
         a hat stretch of 1.15 needs lambda_0 = {:.4} (alpha0 = {:.3}); the pre-stretched lambda_s at the triple point reaches 1.15 at V = {}",
        num(v),
        values["stretches_from"].as_str().unwrap_or("?"),
        max_s,
        100.0 * (max_s - 1.0),
        min_phi,
        lambda0_for_paper,
        alpha0_for_paper,
        reach.map_or("(not in range)".to_string(), |x| format!("{x:.4}")),
    )];
    let fig = Figure::single(ax);
    let caption = format!(
        "The meridional and circumferential stretches {s_name}, {phi_name} along the wet ($r < ā$) and dry membrane under a sessile drop of $V̄$ = {} on a membrane of pre-tension $T̄_0$ = {}, {}; the dotted curve is their product, the mechanical tension relative to the pre-stretched state. The dashed vertical line marks the contact radius $ā$.",
        num(v),
        num(scene.pretension()),
        if lambda0.is_some() { "from the unstretched state (the paper's hats)" } else { "from the pre-stretched state" }
    );
    Ok(Made {
        name: "fig8",
        figures: vec![("fig8", fig, caption)],
        values,
        summary,
    })
}

/// The stretches lambda_s, lambda_phi and their product along the
/// membrane, the contact radius `a` marked.
fn stretch_axes(
    [ls, lphi, product]: [&[[f64; 2]]; 3],
    (s_name, phi_name): (&str, &str),
    a: f64,
) -> Axes {
    let mut ax = Axes::new("$r/r_0$", format!("{s_name}, {phi_name}"));
    ax.curves
        .push(Curve::new(s_name, ls.to_vec()).with_style(line(0, 0.0)));
    ax.curves
        .push(Curve::new(phi_name, lphi.to_vec()).with_style(line(1, 0.0)));
    ax.curves
        .push(Curve::new("$λ_s λ_φ = T̄^m / T̄_0^m$", product.to_vec()).with_style(line(3, 0.35)));
    ax.ref_lines.push(RefLine::vertical(
        a,
        format!("{} = {}", labels::A, labels::fixed(a, 4)),
    ));
    ax.x_range = Some([0.0, 1.0]);
    ax.legend = LegendPosition::Best;
    ax
}

/// The stretch at the triple point against the volume, and the volume at
/// which it reaches the paper's 15 %.
fn triple_point_stretch(
    ctx: &mut Ctx,
    scene: &Scene,
) -> Result<(Vec<[f64; 2]>, Option<f64>), FigureError> {
    // stretch at the triple point against the volume: where 15 % is reached
    let vols = logspace(VOLUMES.0, VOLUMES.1, VOLUMES.2);
    let tv = ctx.trace(
        "fig8",
        "triple point",
        scene,
        Parameter::Volume,
        &vols,
        true,
    )?;
    let at_tp: Vec<[f64; 2]> = tv
        .points()
        .map(|q| [q.value, q.report.stretch_s_wet])
        .collect();
    let reach = at_tp
        .windows(2)
        .find(|w| w[0][1] < PAPER_STRETCH && w[1][1] >= PAPER_STRETCH)
        .map(|w| w[0][0] + (PAPER_STRETCH - w[0][1]) * (w[1][0] - w[0][0]) / (w[1][1] - w[0][1]));
    Ok((at_tp, reach))
}
