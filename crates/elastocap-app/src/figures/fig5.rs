//! Fig 5: equilibrium shapes at T0 = 1.5 for the paper's four sessile
//! volumes V1..V4 (a) and four pendent volumes V1*..V4* (b), to scale. The
//! pendent membrane bulges upwards, less as the volume grows.

use elastocap_model::{Curve as Part, Parameter, Profile, Quantity};
use elastocap_plot::{shape_axes, Figure};
use serde_json::json;

use super::context::{missing, Ctx, Made};
use super::error::FigureError;
use super::labels::num;
use super::shape::shape;
use super::values::{of_report, with};

/// The paper's volumes (caption of Fig 5).
pub const SESSILE: [f64; 4] = [0.0104, 0.0349, 0.0676, 0.1063];
pub const PENDENT: [f64; 4] = [0.0018, 0.0231, 0.0548, 0.0911];

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let mut panels = Vec::new();
    let mut out = serde_json::Map::new();
    let mut summary = Vec::new();
    let sets = [
        (ctx.scenes.sessile.clone(), SESSILE, "$V̄"),
        (ctx.scenes.pendent.clone(), PENDENT, "$V̄^*"),
    ];
    let t0 = ctx.scenes.sessile.pretension();
    for (scene, volumes, symbol) in sets {
        let kind = scene.kind().name();
        let t = ctx.trace("fig5", kind, &scene, Parameter::Volume, &volumes, false)?;
        let mut shapes = Vec::new();
        let mut rows = Vec::new();
        for (i, &v) in volumes.iter().enumerate() {
            let p = t
                .points()
                .find(|p| p.value == v)
                .ok_or_else(|| missing("fig5", &t, v))?;
            if i == 0 || i == 3 {
                ctx.cross_check(format!("fig5 {kind} V = {}", num(v)), p);
            }
            let prof = elastocap_fe::profile::profile(&p.solution);
            let r = &p.report;
            shapes.push(shape(
                &p.solution,
                r,
                format!("{symbol}_{}$ = {}", i + 1, num(v)),
            ));
            let row = json!({
                "volume": v,
                "membrane_centre_height": centre_height(&prof),
                "triple_point_height": triple_point_height(&prof),
                "bulge_above_contact_line": centre_height(&prof) - triple_point_height(&prof),
                "bulge_aspect": (centre_height(&prof) - triple_point_height(&prof)) / r.contact_radius,
            });
            let q = [
                Quantity::ThetaD,
                Quantity::ThetaWm,
                Quantity::ThetaDm,
                Quantity::ContactRadius,
                Quantity::ApexHeight,
            ];
            rows.push(with(row, of_report(r, &q)));
        }
        if scene.kind() == elastocap_model::Kind::Pendent {
            let b: Vec<f64> = rows
                .iter()
                .map(|r| r["bulge_above_contact_line"].as_f64().unwrap_or(f64::NAN))
                .collect();
            let c: Vec<f64> = rows
                .iter()
                .map(|r| r["membrane_centre_height"].as_f64().unwrap_or(f64::NAN))
                .collect();
            let aspect: Vec<f64> = rows
                .iter()
                .map(|r| r["bulge_aspect"].as_f64().unwrap_or(f64::NAN))
                .collect();
            let angle: Vec<f64> = rows
                .iter()
                .map(|r| {
                    r[Quantity::ThetaWm.name()]
                        .as_f64()
                        .unwrap_or(f64::NAN)
                        .abs()
                })
                .collect();
            let falls = |x: &[f64]| x.windows(2).all(|w| w[1] < w[0]);
            summary.push(format!(
                "fig5b: the pendent bulge's slope |theta_wm| {} ({}) and its height / contact radius {} ({}); its height above the contact line {} ({}); the centre above the clamp: {}",
                if falls(&angle) { "falls" } else { "does NOT fall" },
                list(&angle),
                if falls(&aspect) { "falls" } else { "does NOT fall" },
                list(&aspect),
                if falls(&b) { "falls" } else { "does not fall" },
                list(&b),
                list(&c),
            ));
            out.insert(
                "pendent_bulge_falls".into(),
                json!({"abs_theta_wm": falls(&angle), "height_over_contact_radius": falls(&aspect),
                       "height_above_contact_line": falls(&b), "centre_height_above_clamp": falls(&c)}),
            );
        }
        out.insert(kind.to_string(), json!(rows));
        panels.push(shape_axes(&shapes, false));
    }
    let fig = Figure::grid(panels, 2, 1);
    let caption = format!(
        "Equilibrium shapes, to scale, of (a) sessile drops of the paper's volumes $V̄_1$ … $V̄_4$ and (b) pendent drops $V̄^*_1$ … $V̄^*_4$ on a membrane of pre-tension $T̄_0$ = {}: the drop (black, one dash per volume), the wet membrane (thick dark grey) and the dry membrane (thick light grey) in the drop's dash; dots mark the triple points, squares the clamps.",
        num(t0)
    );
    Ok(Made {
        name: "fig5",
        figures: vec![("fig5", fig, caption)],
        values: serde_json::Value::Object(out),
        summary,
    })
}

/// Height of the wet membrane's centre (r = 0) above the clamp plane.
fn centre_height(p: &Profile) -> f64 {
    p.points(Part::Wet).first().map_or(f64::NAN, |x| x[1])
}

/// Height of the triple point above the clamp plane.
fn triple_point_height(p: &Profile) -> f64 {
    p.points(Part::Wet).last().map_or(f64::NAN, |x| x[1])
}

fn list(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:.4}"))
        .collect::<Vec<_>>()
        .join(", ")
}
