//! Fig 3 (§4): force balance alone leaves a one-parameter family of
//! equilibria at fixed V and T0. Each member is an FE solve with the contact
//! line's reference radius A frozen: force-balanced, at the volume and the
//! pre-tension, but with a jump in the meridional stretch at the triple
//! point. The energy H_T is lowest where the jump vanishes — (5.12), the
//! free minimizer. The caption's setting (V = 2) has no equilibrium in this
//! scaling; that solve is recorded, and V = 0.9 is drawn.

use elastocap_fe::{Request, Solution};
use elastocap_model::{NoEquilibrium, Parameter, Quantity, Report, Scene};
use elastocap_plot::{
    shape_figure, Annotation, Axes, Curve, Figure, LegendPosition, RefLine, Shape,
};
use elastocap_shoot::{shoot_family_member, ShootSettings};
use serde_json::json;

use super::context::{missing, Ctx, Made, Sample};
use super::curve::linspace;
use super::error::FigureError;
use super::labels::{self, line, num};
use super::shape::shape;
use super::values::{of_report, with};

/// The frozen reference radii of the family (the equilibrium's A is near 0.78).
pub const FAMILY_A: (f64, f64) = (0.64, 0.94);
/// The two members drawn beside the equilibrium.
pub const SHOWN_A: [f64; 2] = [0.70, 0.86];

const FIGURE: &str = "fig3";

/// A family member.
struct Member {
    a: f64,
    solution: Solution,
    report: Report,
}

impl Member {
    fn jump_percent(&self) -> f64 {
        100.0 * (self.report.stretch_s_wet - self.report.stretch_s_dry) / self.report.stretch_s_dry
    }
}

pub fn make(ctx: &mut Ctx) -> Result<Made, FigureError> {
    let stated = stated(ctx)?;
    let scene = ctx.scenes.family.clone();
    let v = scene.volume();
    let eq = ctx.trace(
        FIGURE,
        "equilibrium",
        &scene,
        Parameter::Volume,
        &[v],
        false,
    )?;
    let star = eq.points().next().ok_or_else(|| missing(FIGURE, &eq, v))?;
    ctx.cross_check(format!("fig3 equilibrium V = {}", num(v)), star);
    let h_star = star.report.energy;
    let star_sol = star.solution.clone();
    let star_rep = star.report.clone();
    let (members, shown) = family(ctx, &scene, &star_sol, star_rep.contact_reference)?;
    let fa = three_shapes(&shown, &star_sol, &star_rep);
    let fb = along_the_family(&members, &shown, &star_rep, h_star);
    let (values, summary) = key_values(
        &scene,
        &star_rep,
        &members,
        &shown,
        stated,
        ctx.opts.cross_check,
    );
    let (ca, cb) = captions(&scene, &values, members.len());
    Ok(Made {
        name: "fig3",
        figures: vec![("fig3a", fa, ca), ("fig3b", fb, cb)],
        values,
        summary,
    })
}

/// The family walked outwards from the equilibrium (warm starts) over
/// [`FAMILY_A`], sorted by A, and the two members [`SHOWN_A`].
fn family(
    ctx: &mut Ctx,
    scene: &Scene,
    star_sol: &Solution,
    a_star: f64,
) -> Result<(Vec<Member>, Vec<Member>), FigureError> {
    // the family, walked outwards from the equilibrium (warm starts)
    let grid = linspace(FAMILY_A.0, FAMILY_A.1, ctx.opts.points);
    let below: Vec<f64> = grid.iter().rev().copied().filter(|&a| a < a_star).collect();
    let above: Vec<f64> = grid.iter().copied().filter(|&a| a >= a_star).collect();
    let mut members = Vec::new();
    for side in [below, above] {
        members.extend(walk(ctx, scene, star_sol, &side)?);
    }
    members.sort_by(|x, y| x.a.total_cmp(&y.a));
    let shown: Vec<Member> = SHOWN_A
        .iter()
        .map(|&a| {
            walk(ctx, scene, star_sol, &[a])?
                .pop()
                .ok_or_else(|| FigureError::Missing {
                    figure: FIGURE,
                    at: format!("frozen A = {a}"),
                    why: "the frozen-A solve did not converge".into(),
                })
        })
        .collect::<Result<_, _>>()?;
    Ok((members, shown))
}

/// (a) three force-balanced shapes: A = 0.70, the equilibrium, A = 0.86.
fn three_shapes(shown: &[Member], star_sol: &Solution, star_rep: &Report) -> Figure {
    // (a) three force-balanced shapes: A = 0.70, the equilibrium, A = 0.86
    let mut three: Vec<(&Solution, &Report, String)> = Vec::new();
    three.push((
        &shown[0].solution,
        &shown[0].report,
        member_label(1, &shown[0]),
    ));
    three.push((
        star_sol,
        star_rep,
        format!(
            "(2) $θ_d$ = {}°, no jump: the minimum",
            labels::fixed(star_rep.theta_d_deg, 1)
        ),
    ));
    three.push((
        &shown[1].solution,
        &shown[1].report,
        member_label(3, &shown[1]),
    ));
    let shapes: Vec<Shape> = three
        .into_iter()
        .map(|(sol, rep, label)| shape(sol, rep, label))
        .collect();
    shape_figure(&shapes, false)
}

/// (b) the energy above the equilibrium's and (c) the stretch jump along
/// the family, against the drop angle.
fn along_the_family(
    members: &[Member],
    shown: &[Member],
    star_rep: &Report,
    h_star: f64,
) -> Figure {
    // (b) energy and (c) stretch jump along the family
    let mut e = Axes::new(labels::THETA_D.to_string() + " (deg)", "$H_T − H_T^*$");
    e.curves.push(
        Curve::new(
            "",
            members
                .iter()
                .map(|m| [m.report.theta_d_deg, m.report.energy - h_star])
                .collect(),
        )
        .with_style(line(0, 0.0)),
    );
    e.annotations.push(
        Annotation::new(
            [star_rep.theta_d_deg, 0.0],
            format!(
                "minimum (2): $θ_d$ = {}°",
                labels::fixed(star_rep.theta_d_deg, 2)
            ),
        )
        .toward(0.0, 30.0),
    );
    for (k, m) in [(1, &shown[0]), (3, &shown[1])] {
        e.annotations.push(
            Annotation::new(
                [m.report.theta_d_deg, m.report.energy - h_star],
                format!("({k})"),
            )
            .toward(6.0, 6.0),
        );
    }
    e.legend = LegendPosition::None;
    let mut j = Axes::new(
        labels::THETA_D.to_string() + " (deg)",
        "$(λ_s^{\\mathrm{wet}} − λ_s^{\\mathrm{dry}}) / λ_s^{\\mathrm{dry}}$ (%)",
    );
    j.curves.push(
        Curve::new(
            "",
            members
                .iter()
                .map(|m| [m.report.theta_d_deg, m.jump_percent()])
                .collect(),
        )
        .with_style(line(0, 0.0)),
    );
    j.ref_lines.push(RefLine::horizontal(0.0, ""));
    j.annotations
        .push(Annotation::new([star_rep.theta_d_deg, 0.0], "(2)").toward(6.0, 8.0));
    for (k, m) in [(1, &shown[0]), (3, &shown[1])] {
        j.annotations.push(
            Annotation::new([m.report.theta_d_deg, m.jump_percent()], format!("({k})"))
                .toward(6.0, 6.0),
        );
    }
    j.legend = LegendPosition::None;
    Figure::grid(vec![e, j], 1, 2)
}

/// The captions of Fig 3a and 3b.
fn captions(scene: &Scene, values: &serde_json::Value, members: usize) -> (String, String) {
    let v = scene.volume();
    let setting = format!(
        "$V̄$ = {}, $T̄_0$ = {}, $γ̄_{{sv}}$ = $γ̄_{{sl}}$ = {}",
        num(v),
        num(scene.pretension()),
        num(scene.gamma_sv())
    );
    let stated_note = match values["stated_setting"]["fe_v_max"].as_f64() {
        Some(vm) => format!(
            " The caption's $V̄$ = {} has no equilibrium at this pre-tension (the branch folds at $V̄_{{\\mathrm{{max}}}}$ = {vm:.4}); $V̄$ = {} is drawn.",
            num(values["stated_setting"]["volume"].as_f64().unwrap_or(f64::NAN)),
            num(v)
        ),
        None => String::new(),
    };
    let ca = format!(
        "Force-balanced equilibria of a sessile drop at {setting}, the contact line's reference radius $A$ held at {} (1), free (2, the equilibrium: no stretch jump at the triple point) and {} (3); the legend gives each drop angle and stretch jump.{stated_note}",
        SHOWN_A[0], SHOWN_A[1]
    );
    let cb = format!(
        "The force-only family at {setting} ({} members, $A$ from {} to {}): (a) the energy $H_T$ above the equilibrium's $H_T^*$ and (b) the jump of the meridional stretch at the triple point, against the drop angle. The energy is lowest where the jump vanishes, (5.12).",
        members,
        FAMILY_A.0,
        FAMILY_A.1
    );
    (ca, cb)
}

fn member_label(k: usize, m: &Member) -> String {
    format!(
        "({k}) $θ_d$ = {}°, stretch jump {}{} %",
        labels::fixed(m.report.theta_d_deg, 1),
        if labels::fixed(m.jump_percent(), 1).starts_with('\u{2212}') {
            ""
        } else {
            "+"
        },
        labels::fixed(m.jump_percent(), 1)
    )
}

/// Frozen-A solves at `values` in order, each warm-started from the last.
fn walk(
    ctx: &mut Ctx,
    scene: &Scene,
    start: &Solution,
    values: &[f64],
) -> Result<Vec<Member>, FigureError> {
    let mut out: Vec<Member> = Vec::new();
    let mut prev = start.clone();
    for &a in values {
        let req = Request::new(scene)
            .with_frozen_contact_reference(a)
            .with_start(prev.state());
        let sol = ctx
            .solver
            .solve_request(&req)
            .map_err(|source| FigureError::Solve {
                figure: FIGURE,
                source,
            })?;
        if !sol.equilibrium() {
            continue;
        }
        let report = elastocap_fe::report::report(&sol);
        ctx.samples.push(Sample {
            figure: FIGURE,
            curve: "force-only family".into(),
            scene: scene.clone(),
            frozen_contact_reference: Some(a),
            report: report.clone(),
        });
        prev = sol.clone();
        out.push(Member {
            a,
            solution: sol,
            report,
        });
    }
    Ok(out)
}

/// The caption's setting: the FE and the shooting fold volumes.
fn stated(ctx: &mut Ctx) -> Result<serde_json::Value, FigureError> {
    let scene = ctx.scenes.family_stated.clone();
    let sol = ctx
        .solver
        .solve(&scene)
        .map_err(|source| FigureError::Solve {
            figure: FIGURE,
            source,
        })?;
    let limit = |r: Option<&NoEquilibrium>| match r {
        Some(NoEquilibrium::Fold { limit, .. }) => Some(*limit),
        _ => None,
    };
    let fe_v_max = limit(sol.outcome().reason());
    let sh = ctx
        .opts
        .cross_check
        .then(|| elastocap_shoot::shoot(&scene, &ShootSettings::default()));
    let (sh_status, sh_v_max) = match &sh {
        None => (None, None),
        Some(Ok(_)) => (Some("converged".to_string()), None),
        Some(Err(e)) => (Some(e.to_string()), limit(e.reason())),
    };
    Ok(json!({
        "volume": scene.volume(),
        "pretension": scene.pretension(),
        "gamma_sv": scene.gamma_sv(),
        "gamma_sl": scene.gamma_sl(),
        "fe_status": sol.status().as_str(),
        "fe_reason": sol.outcome().reason().map(|r| r.to_string()),
        "fe_v_max": fe_v_max,
        "shooting": sh_status,
        "shooting_v_max": sh_v_max,
    }))
}

/// The minimum of a parabola through the lowest member and its neighbours.
fn parabola_min(x: [f64; 3], y: [f64; 3]) -> f64 {
    let d1 = (y[1] - y[0]) / (x[1] - x[0]);
    let d2 = (y[2] - y[1]) / (x[2] - x[1]);
    let c = (d2 - d1) / (x[2] - x[0]);
    0.5 * (x[0] + x[1]) - d1 / (2.0 * c)
}

fn key_values(
    scene: &Scene,
    star: &Report,
    members: &[Member],
    shown: &[Member],
    stated: serde_json::Value,
    shoot: bool,
) -> (serde_json::Value, Vec<String>) {
    let imin = (0..members.len()).min_by(|&i, &k| {
        members[i]
            .report
            .energy
            .total_cmp(&members[k].report.energy)
    });
    let fit = imin.filter(|&i| i > 0 && i + 1 < members.len()).map(|i| {
        let x = [
            members[i - 1].report.theta_d_deg,
            members[i].report.theta_d_deg,
            members[i + 1].report.theta_d_deg,
        ];
        let y = [
            members[i - 1].report.energy,
            members[i].report.energy,
            members[i + 1].report.energy,
        ];
        let xa = [members[i - 1].a, members[i].a, members[i + 1].a];
        (parabola_min(x, y), parabola_min(xa, y))
    });
    let worst_balance = members
        .iter()
        .map(|m| m.report.force_balance_residual)
        .fold(0.0, f64::max);
    let st = ShootSettings::default();
    let shown_rows: Vec<_> = shown
        .iter()
        .map(|m| {
            let sh = shoot
                .then(|| shoot_family_member(scene, m.report.theta_d_deg.to_radians(), &st).ok())
                .flatten();
            let row = json!({
                (Quantity::ContactReference.name()): m.a,
                "stretch_jump_percent": m.jump_percent(),
                "energy_above_minimum": m.report.energy - star.energy,
                "shooting_contact_reference": sh.map(|s| s.contact_reference),
                "shooting_energy_difference": sh.map(|s| s.energy - m.report.energy),
                "fe_energy_error_estimate": m.report.error_of(Quantity::Energy),
            });
            let q = [Quantity::ThetaD, Quantity::ForceBalanceResidual];
            with(row, of_report(&m.report, &q))
        })
        .collect();
    let values = json!({
        "stated_setting": stated,
        "drawn_setting": {"volume": scene.volume(), "pretension": scene.pretension(),
                          "gamma_sv": scene.gamma_sv(), "gamma_sl": scene.gamma_sl()},
        "equilibrium": of_report(star, &[
            Quantity::ThetaD,
            Quantity::ContactReference,
            Quantity::ContactRadius,
            Quantity::Energy,
            Quantity::StretchJump,
        ]),
        "family": {
            "contact_reference_range": [FAMILY_A.0, FAMILY_A.1],
            "members": members.len(),
            "theta_d_deg_range": [members.last().map(|m| m.report.theta_d_deg), members.first().map(|m| m.report.theta_d_deg)],
            "max_force_balance_residual": worst_balance,
            "energy_minimum_theta_d_deg": fit.map(|f| f.0),
            "energy_minimum_contact_reference": fit.map(|f| f.1),
        },
        "shown_members": shown_rows,
    });
    let s = &values["stated_setting"];
    let summary = vec![
        format!(
            "fig3: the stated V = {} has no equilibrium: FE fold at V_max = {}, shooting V_max = {}; drawn at V = {}",
            num(s["volume"].as_f64().unwrap_or(f64::NAN)),
            s["fe_v_max"].as_f64().map_or("-".into(), |x| format!("{x:.6}")),
            s["shooting_v_max"].as_f64().map_or("-".into(), |x| format!("{x:.6}")),
            num(scene.volume())
        ),
        format!(
            "fig3: {} force-balanced members (theta_d {:.1}..{:.1} deg, (2.27) residual <= {:.1e}); energy minimum at theta_d = {} deg, the free equilibrium at {:.4} deg",
            members.len(),
            members.last().map_or(f64::NAN, |m| m.report.theta_d_deg),
            members.first().map_or(f64::NAN, |m| m.report.theta_d_deg),
            worst_balance,
            fit.map_or("-".into(), |f| format!("{:.4}", f.0)),
            star.theta_d_deg
        ),
    ];
    (values, summary)
}
