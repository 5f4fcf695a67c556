//! Equilibrium shapes drawn to scale: the drop and the wet and dry membrane,
//! mirrored to a full cross-section `r ∈ [−1, 1]`, with the flat
//! pre-stretched membrane, the clamps, the triple point and (optionally) the
//! three angles at the triple point (paper, figures 2, 3 and 5). A drop on a
//! rigid plane is drawn on the plane, without membranes or clamps; a drop
//! hanging from a needle under the needle's tip and walls.

use serde::{Deserialize, Serialize};

use crate::cycle::auto_style;
use crate::model::{
    Annotation, Axes, Color, Curve, Dash, Figure, LegendPosition, Marker, MarkerShape, Style,
};

/// One computed equilibrium, in units of the clamp radius (clamp at `r = 1, z = 0`, z up).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Shape {
    /// `+1` sessile drop (on the membrane), `−1` pendent drop (under it).
    pub j: f64,
    /// Drop profile `[r, z]` from the apex (`r = 0`) to the triple point.
    #[serde(deserialize_with = "crate::model::points::deserialize")]
    pub drop: Vec<[f64; 2]>,
    /// Wet membrane from the centre (`r = 0`) to the triple point.
    #[serde(deserialize_with = "crate::model::points::deserialize")]
    pub wet: Vec<[f64; 2]>,
    /// Dry membrane from the triple point to the clamp `(1, 0)`.
    #[serde(deserialize_with = "crate::model::points::deserialize")]
    pub dry: Vec<[f64; 2]>,
    /// Drop angle at the triple point, degrees: between the horizontal
    /// pointing into the drop and the drop's surface, through the liquid.
    pub theta_d_deg: f64,
    /// Wet membrane angle, degrees (positive: the membrane sags under a sessile drop).
    pub theta_wm_deg: f64,
    /// Dry membrane angle, degrees.
    pub theta_dm_deg: f64,
    /// Legend text for this shape (e.g. `"$V̄_1$ = 0.0104"`).
    pub label: String,
    /// The drop sits on a rigid plane `z = 0`: no membrane, no clamps
    /// (`wet` and `dry` are ignored, lengths are in the scene's unit).
    pub rigid: bool,
    /// The drop hangs from a needle's rim (with `rigid`): lengths by the
    /// needle's outer radius R, the rim at `(±1, 0)`; the needle's tip and
    /// outer walls are drawn instead of a plane.
    pub needle: bool,
}

/// Line widths, points.
const DROP_WIDTH: f64 = 1.0;
const MEMBRANE_WIDTH: f64 = 2.0;
/// Grey levels of the wet and dry membrane.
const WET_GREY: f64 = 0.35;
const DRY_GREY: f64 = 0.68;

/// `[r, z]` mirrored to `[−r, z]` in front of the original, so a half
/// profile becomes a full cross-section. A profile that starts on the axis
/// is joined there; one that does not (the dry membrane) gets a gap.
fn mirrored(half: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let Some(first) = half.first() else {
        return Vec::new();
    };
    let on_axis = first[0].abs() < 1e-12;
    let mut out: Vec<[f64; 2]> = half.iter().rev().map(|p| [-p[0], p[1]]).collect();
    if on_axis {
        out.pop();
    } else {
        out.push([f64::NAN, f64::NAN]);
    }
    out.extend_from_slice(half);
    out
}

/// A one-panel figure of [`shape_axes`], as tall as the shapes need at
/// equal aspect (with room for the angle labels when `annotate_angles`).
pub fn shape_figure(shapes: &[Shape], annotate_angles: bool) -> Figure {
    Figure::single(shape_axes(shapes, annotate_angles))
}

/// Unit vector from `from` towards the first point of `towards` that is a
/// visible distance away, or `None`.
fn direction(from: [f64; 2], towards: impl Iterator<Item = [f64; 2]>) -> Option<[f64; 2]> {
    for p in towards {
        let d = [p[0] - from[0], p[1] - from[1]];
        let l = d[0].hypot(d[1]);
        if l.is_finite() && l > 1e-9 {
            return Some([d[0] / l, d[1] / l]);
        }
    }
    None
}

/// The style of a wet or dry membrane line of shape `k` (the drop's dash, lighter).
fn membrane(drop: &Style, grey: f64) -> Style {
    Style {
        dash: drop.dash,
        color: Color::Grey(grey),
        width: MEMBRANE_WIDTH,
        marker: None,
    }
}

/// Axes showing `shapes` to scale (equal aspect), full cross-section.
///
/// One shape: the drop (black), the wet membrane (thick dark grey), the dry
/// membrane (thick light grey), the flat pre-stretched membrane (dashed),
/// each keyed in the legend. Several shapes (paper, figure 5): each drop
/// takes its own style of the grey-print cycle, its membranes drawn thick
/// and grey in the same dash; the legend lists the shapes' labels, then keys
/// the wet and dry greys.
///
/// With `annotate_angles`, the right-hand triple point of every shape gets a
/// dotted horizontal and three short rays along the drop, wet and dry
/// curves, each with an arc from the horizontal that spans the angle the
/// label names: θ_d and θ_wm from the horizontal pointing into the drop,
/// θ_dm from the one pointing out (an obtuse drop's arc spans its obtuse angle).
pub fn shape_axes(shapes: &[Shape], annotate_angles: bool) -> Axes {
    let single = shapes.len() == 1;
    let rigid = !shapes.is_empty() && shapes.iter().all(|s| s.rigid);
    let mut curves = Vec::new();
    let mut annotations = Vec::new();
    let mut extent = 0.0f64;

    for (k, s) in shapes.iter().enumerate() {
        for p in &s.drop {
            if p[0].is_finite() {
                extent = extent.max(p[0].abs());
            }
        }
        shape_curves(k, s, single, annotate_angles, &mut curves, &mut annotations);
    }

    let needle = rigid && shapes.iter().all(|s| s.needle);
    if needle {
        return needle_axes(shapes, extent, annotate_angles, curves, annotations);
    }
    if rigid {
        let half = (extent * 1.3).max(1e-6);
        curves.push(Curve {
            label: "rigid substrate".into(),
            points: vec![[-half, 0.0], [half, 0.0]],
            stable: None,
            style: Some(Style::line(Dash::Solid, WET_GREY, MEMBRANE_WIDTH)),
        });
        return substrate_axes(["$r$", "$z$"], half, annotate_angles, curves, annotations);
    }
    membrane_axes(single, annotate_angles, curves, annotations)
}

/// The curves of shape `k` (of one when `single`): the drop, the wet and dry
/// membranes (unless rigid), the triple points and, with `annotate_angles`,
/// the angle marks.
fn shape_curves(
    k: usize,
    s: &Shape,
    single: bool,
    annotate_angles: bool,
    curves: &mut Vec<Curve>,
    annotations: &mut Vec<Annotation>,
) {
    let mut drop_style = auto_style(k);
    drop_style.width = DROP_WIDTH;
    if !single {
        let grey = match drop_style.color {
            Color::Grey(g) => g,
            _ => 0.0,
        };
        drop_style.color = Color::Series { index: k, grey };
    }
    let drop_label = if single && s.label.trim().is_empty() {
        "drop".to_string()
    } else {
        s.label.clone()
    };
    curves.push(Curve {
        label: drop_label,
        points: mirrored(&s.drop),
        stable: None,
        style: Some(drop_style.clone()),
    });
    if !s.rigid {
        let (w, dr) = if single {
            (
                Style::line(Dash::Solid, WET_GREY, MEMBRANE_WIDTH),
                Style::line(Dash::Solid, DRY_GREY, MEMBRANE_WIDTH),
            )
        } else {
            (
                membrane(&drop_style, WET_GREY),
                membrane(&drop_style, DRY_GREY),
            )
        };
        for (label, side, style) in [("wet membrane", &s.wet, w), ("dry membrane", &s.dry, dr)] {
            curves.push(Curve {
                label: if single { label.into() } else { String::new() },
                points: mirrored(side),
                stable: None,
                style: Some(style),
            });
        }
    }

    // Triple points.
    if let Some(&t) = s.drop.last() {
        curves.push(Curve {
            label: String::new(),
            points: vec![[-t[0], t[1]], t],
            stable: None,
            style: Some(Style::markers(
                Marker::new(MarkerShape::Circle, true)
                    .sized(2.6)
                    .on_every_point(),
            )),
        });
        if annotate_angles {
            angle_marks(s, t, curves, annotations);
        }
    }
}

/// Axes of shapes on a membrane: `curves` with the keys of the membrane
/// greys (several shapes), the flat pre-stretched membrane and the clamps.
fn membrane_axes(
    single: bool,
    annotate_angles: bool,
    mut curves: Vec<Curve>,
    annotations: Vec<Annotation>,
) -> Axes {
    // Keys of the membrane greys (several shapes), the flat pre-stretched
    // membrane (last in the legend), and the clamps.
    if !single {
        curves.push(Curve::key(
            "wet membrane",
            Style::line(Dash::Solid, WET_GREY, MEMBRANE_WIDTH),
        ));
        curves.push(Curve::key(
            "dry membrane",
            Style::line(Dash::Solid, DRY_GREY, MEMBRANE_WIDTH),
        ));
    }
    curves.push(Curve {
        label: "pre-stretched membrane".into(),
        points: vec![[-1.0, 0.0], [1.0, 0.0]],
        stable: None,
        style: Some(Style::line(Dash::Dashed, 0.5, 0.6)),
    });
    curves.push(Curve {
        label: "clamp".into(),
        points: vec![[-1.0, 0.0], [1.0, 0.0]],
        stable: None,
        style: Some(Style::markers(
            Marker::new(MarkerShape::Square, true)
                .sized(3.6)
                .on_every_point(),
        )),
    });

    Axes {
        x_label: "$r/r_0$".into(),
        y_label: "$z/r_0$".into(),
        x_range: Some([-1.08, 1.08]),
        y_range: annotate_angles
            .then(|| room_for_labels(&curves, 2.16))
            .flatten(),
        equal_aspect: true,
        curves,
        annotations,
        legend: LegendPosition::Best,
        ..Axes::default()
    }
}

/// Axes of drops hanging from a needle (lengths by its outer radius R):
/// the needle's tip and outer walls above the rim `(±1, 0)`, up to a height
/// of 0.3 of the deepest drop (at least 1 R), beside `curves`.
fn needle_axes(
    shapes: &[Shape],
    extent: f64,
    annotate_angles: bool,
    mut curves: Vec<Curve>,
    annotations: Vec<Annotation>,
) -> Axes {
    let depth = shapes
        .iter()
        .flat_map(|s| s.drop.iter())
        .filter(|p| p[1].is_finite())
        .fold(0.0f64, |d, p| d.max(-p[1]));
    let top = (0.3 * depth).max(1.0);
    curves.push(Curve {
        label: "needle".into(),
        points: vec![[-1.0, top], [-1.0, 0.0], [1.0, 0.0], [1.0, top]],
        stable: None,
        style: Some(Style::line(Dash::Solid, WET_GREY, MEMBRANE_WIDTH)),
    });
    let half = 1.3 * extent.max(1.0);
    substrate_axes(
        ["$r/R$", "$z/R$"],
        half,
        annotate_angles,
        curves,
        annotations,
    )
}

/// Equal-aspect axes over `r in [-half, half]` for drops on a rigid
/// substrate or a needle (`labels`: the r and z axes').
fn substrate_axes(
    labels: [&str; 2],
    half: f64,
    annotate_angles: bool,
    curves: Vec<Curve>,
    annotations: Vec<Annotation>,
) -> Axes {
    Axes {
        x_label: labels[0].into(),
        y_label: labels[1].into(),
        x_range: Some([-half, half]),
        y_range: annotate_angles
            .then(|| room_for_labels(&curves, 2.0 * half))
            .flatten(),
        equal_aspect: true,
        curves,
        annotations,
        legend: LegendPosition::Best,
        ..Axes::default()
    }
}

/// A y range around the curves at least 0.4 of the x span, so the angle
/// labels find room beside the triple point.
fn room_for_labels(curves: &[Curve], x_span: f64) -> Option<[f64; 2]> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in curves {
        for p in &c.points {
            if p[1].is_finite() {
                lo = lo.min(p[1]);
                hi = hi.max(p[1]);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let span = (hi - lo).max(0.4 * x_span);
    let pad = (span - (hi - lo)) / 2.0 + 0.04 * span;
    Some([lo - pad, hi + pad])
}

/// The arc's start (the reference horizontal) and sweep for a ray `d` from
/// the triple point: from `reference` (0 or π), the short way round.
fn arc_sweep(d: [f64; 2], reference: f64) -> f64 {
    let phi = d[1].atan2(d[0]);
    let mut sweep = phi - reference;
    while sweep > std::f64::consts::PI {
        sweep -= std::f64::consts::TAU;
    }
    while sweep < -std::f64::consts::PI {
        sweep += std::f64::consts::TAU;
    }
    sweep
}

/// A number with one decimal, a true minus, no negative zero.
fn deg(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    format!("{r:.1}").replace('-', "\u{2212}")
}

/// Rays, arcs and labels of the three angles at the right triple point `t`.
fn angle_marks(s: &Shape, t: [f64; 2], curves: &mut Vec<Curve>, notes: &mut Vec<Annotation>) {
    let a = t[0].abs();
    // (a needle's rim at r = R = 1 starts a drop several R wide)
    let len = if s.needle {
        0.6
    } else {
        (0.42 * a.min(1.0 - a)).clamp(0.05, 0.3)
    };
    let thin = Style::line(Dash::Solid, 0.0, 0.5);
    let inward = if t[0] >= 0.0 {
        std::f64::consts::PI
    } else {
        0.0
    };
    let outward = std::f64::consts::PI - inward;

    // Directions away from the triple point along each curve, and the
    // horizontal each angle is measured from.
    let mut rays = vec![(
        direction(t, s.drop.iter().rev().copied()),
        "$θ_d$",
        s.theta_d_deg,
        0.55,
        inward,
    )];
    if !s.rigid {
        rays.push((
            direction(t, s.wet.iter().rev().copied()),
            "$θ_{wm}$",
            s.theta_wm_deg,
            0.8,
            inward,
        ));
        rays.push((
            direction(t, s.dry.iter().copied()),
            "$θ_{dm}$",
            s.theta_dm_deg,
            0.7,
            outward,
        ));
    }
    if rays.iter().all(|r| r.0.is_none()) {
        return;
    }

    // The horizontal the angles are measured from.
    let reach = len * 1.2;
    curves.push(Curve {
        label: String::new(),
        points: vec![[t[0] - reach, t[1]], [t[0] + reach, t[1]]],
        stable: None,
        style: Some(Style::line(Dash::Dotted, 0.3, 0.6)),
    });

    for (dir, name, value, arc_frac, reference) in rays {
        let Some(d) = dir else { continue };
        let tip = [t[0] + d[0] * len, t[1] + d[1] * len];
        let sweep = arc_sweep(d, reference);
        let r = len * arc_frac;
        let text = if value.is_finite() {
            format!("{name} = {}°", deg(value))
        } else {
            name.to_string()
        };
        if sweep.abs() < 2f64.to_radians() {
            // a ray along the horizontal: no ray, no arc; the value beside the point
            notes.push(Annotation {
                marker: None,
                ..Annotation::label(tip, text).toward(d[0], 1.0)
            });
            continue;
        }
        curves.push(Curve {
            label: String::new(),
            points: vec![t, tip],
            stable: None,
            style: Some(thin.clone()),
        });
        let arc: Vec<[f64; 2]> = (0..=24)
            .map(|i| {
                let ang = reference + sweep * i as f64 / 24.0;
                [t[0] + r * ang.cos(), t[1] + r * ang.sin()]
            })
            .collect();
        let mid = arc[12];
        curves.push(Curve {
            label: String::new(),
            points: arc,
            stable: None,
            style: Some(thin.clone()),
        });
        let out = [mid[0] - t[0], mid[1] - t[1]];
        notes.push(Annotation {
            marker: None,
            ..Annotation::label(mid, text).toward(out[0], out[1])
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirroring_joins_on_the_axis_and_gaps_elsewhere() {
        let drop = [[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]];
        let m = mirrored(&drop);
        assert_eq!(m.len(), 5);
        assert_eq!(m[0], [-1.0, 0.0]);
        assert_eq!(m[2], [0.0, 1.0]);
        let dry = [[0.4, -0.1], [1.0, 0.0]];
        let m = mirrored(&dry);
        assert_eq!(m.len(), 5);
        assert!(m[2][0].is_nan());
        assert!(mirrored(&[]).is_empty());
    }

    /// The arc of each labelled angle spans that angle (within the
    /// discretization of the rays): an obtuse drop's arc spans the obtuse angle.
    #[test]
    fn arcs_span_the_angles_their_labels_name() {
        for theta in [46.0f64, 125.8] {
            let t = [0.4, 0.0];
            let th = theta.to_radians();
            // the drop surface leaves t making theta with the inward horizontal
            let dir = [-th.cos(), th.sin()];
            let s = Shape {
                j: 1.0,
                drop: vec![[0.0, 0.3], [t[0] + 0.01 * dir[0], t[1] + 0.01 * dir[1]], t],
                wet: vec![[0.0, -0.1], [0.39, -0.00176], t],
                dry: vec![t, [0.41, 0.00087], [1.0, 0.0]],
                theta_d_deg: theta,
                theta_wm_deg: 10.0,
                theta_dm_deg: 5.0,
                ..Shape::default()
            };
            let ax = shape_axes(&[s], true);
            let labels: Vec<&str> = ax.annotations.iter().map(|a| a.text.as_str()).collect();
            assert_eq!(labels[0], format!("$θ_d$ = {theta:.1}°"));
            // the first arc is the drop's: its sweep is theta
            let arcs: Vec<&Curve> = ax.curves.iter().filter(|c| c.points.len() == 25).collect();
            let a = &arcs[0].points;
            let ang = |p: [f64; 2]| (p[1] - t[1]).atan2(p[0] - t[0]);
            let mut swept = (ang(a[24]) - ang(a[0])).abs().to_degrees();
            if swept > 180.0 {
                swept = 360.0 - swept;
            }
            assert!(
                (swept - theta).abs() < 0.5,
                "theta {theta}: arc spans {swept}"
            );
            assert_eq!(labels[1], "$θ_{wm}$ = 10.0°");
            assert_eq!(labels[2], "$θ_{dm}$ = 5.0°");
        }
    }

    /// The curves' legend labels, in order.
    fn legend_labels(ax: &Axes) -> Vec<&str> {
        ax.curves
            .iter()
            .map(|c| c.label.as_str())
            .filter(|l| !l.is_empty())
            .collect()
    }

    #[test]
    fn a_rigid_plane_has_no_membranes_or_clamps() {
        let s = Shape {
            j: 1.0,
            drop: vec![[0.0, 0.5], [0.5, 0.3], [0.8, 0.0]],
            theta_d_deg: 70.0,
            rigid: true,
            ..Shape::default()
        };
        let ax = shape_axes(&[s], true);
        let labels = legend_labels(&ax);
        assert_eq!(labels, ["drop", "rigid substrate"]);
        assert_eq!(ax.annotations.len(), 1);
        assert!(ax.x_range.unwrap()[1] < 1.1);
    }

    /// A needle's drop hangs under the needle's tip and walls (no plane,
    /// no membranes or clamps), its angle marked at the rim.
    #[test]
    fn a_needle_drop_hangs_under_the_needle() {
        let s = Shape {
            j: -1.0,
            drop: vec![[0.0, -5.0], [1.5, -2.0], [1.2, -0.3], [1.0, 0.0]],
            theta_d_deg: 132.2,
            rigid: true,
            needle: true,
            ..Shape::default()
        };
        let ax = shape_axes(&[s], true);
        let labels = legend_labels(&ax);
        assert_eq!(labels, ["drop", "needle"]);
        let n = ax.curves.iter().find(|c| c.label == "needle").unwrap();
        assert_eq!(n.points[1], [-1.0, 0.0]);
        assert_eq!(n.points[2], [1.0, 0.0]);
        // its walls rise 0.3 of the drop's depth (at least R)
        assert_eq!(n.points[0], [-1.0, 1.5]);
        assert_eq!(ax.x_label, "$r/R$");
        assert_eq!(ax.annotations[0].text, "$θ_d$ = 132.2°");
        let x = ax.x_range.unwrap();
        assert!(x[1] >= 1.5 && x[1] < 2.1, "{x:?}");
    }

    #[test]
    fn no_negative_zero_in_angle_labels() {
        assert_eq!(deg(-0.04), "0.0");
        assert_eq!(deg(-1.25), "\u{2212}1.3");
    }
}
