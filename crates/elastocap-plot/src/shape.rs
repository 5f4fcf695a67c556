//! Equilibrium shapes drawn to scale: the drop and the wet and dry membrane,
//! mirrored to a full cross-section `r ∈ [−1, 1]`, with the flat
//! pre-stretched membrane, the clamps, the triple point and (optionally) the
//! three angles at the triple point (paper, figures 2, 3 and 5).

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
    /// Drop angle with the horizontal at the triple point, degrees.
    pub theta_d_deg: f64,
    /// Wet membrane angle, degrees (positive: the membrane sags under a sessile drop).
    pub theta_wm_deg: f64,
    /// Dry membrane angle, degrees.
    pub theta_dm_deg: f64,
    /// Legend text for this shape (e.g. `"V̄_1 = 0.0104"`).
    pub label: String,
}

/// Grey level of the membrane lines (wet, dry) for a drop line of grey `g`.
fn lighter(c: Color, amount: f64) -> Color {
    let g = f64::from(c.rgb()[0]) / 255.0;
    Color::Grey(g + (1.0 - g) * amount)
}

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

/// A one-panel figure of [`shape_axes`], `width_px` wide and as tall as the
/// shapes need at equal aspect (so the plot box is not mostly empty), with
/// room for the angle labels and, above the shapes, for the legend.
/// After adding a title, call [`Figure::fit_height`] again.
pub fn shape_figure(shapes: &[Shape], annotate_angles: bool, width_px: u32) -> Figure {
    let mut axes = shape_axes(shapes, annotate_angles);
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for s in shapes {
        for p in s.drop.iter().chain(&s.wet).chain(&s.dry) {
            if p[1].is_finite() {
                lo = lo.min(p[1]);
                hi = hi.max(p[1]);
            }
        }
    }
    let font = Figure::default().font_px;
    // Plot box width: the figure less the panel's side margins (tick and axis labels).
    let box_w = (f64::from(width_px) - 6.2 * font).max(50.0);
    let px_per_unit = box_w / 2.16;
    // Legend: rows of 1.3 (small) ems, padding, and its margin from the frame.
    let rows = axes
        .curves
        .iter()
        .filter(|c| !c.label.trim().is_empty())
        .count() as f64;
    let small = 0.85 * font;
    let legend_px = if rows > 0.0 {
        1.3 * small * rows + 1.3 * small
    } else {
        0.0
    };
    // Below and above the shapes: room for a line of angle labels.
    let room = if annotate_angles {
        2.2 * small
    } else {
        0.6 * small
    } / px_per_unit;
    let y0 = lo - room;
    let y1 = hi + room + legend_px / px_per_unit;
    axes.y_range = Some([y0, y1]);
    let mut fig = Figure {
        size_px: [width_px, (width_px / 2).max(1)],
        ..Figure::single(axes)
    };
    // Errors (no data, absurd sizes) surface when the figure is rendered.
    let _ = fig.fit_height();
    fig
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

/// Axes showing `shapes` to scale (equal aspect), full cross-section.
///
/// One shape: the drop (thin black), the wet membrane (thick dark grey), the
/// dry membrane (thick light grey), the flat pre-stretched membrane
/// (dashed), each in the legend. Several shapes (paper, figure 5): each
/// shape takes its own style from the grey-print cycle (dash pattern, then
/// markers), its membranes drawn thicker and lighter in the same pattern;
/// the legend lists the shapes' labels.
///
/// With `annotate_angles`, the right-hand triple point of every shape gets a
/// dotted horizontal and three short rays along the drop, wet and dry
/// curves (the direction of their segment at the triple point), each with an
/// arc from the horizontal and its label, e.g. `θ_d = 46.1°`. Rays follow the
/// coordinates; the labels show the given angles.
pub fn shape_axes(shapes: &[Shape], annotate_angles: bool) -> Axes {
    let single = shapes.len() == 1;
    let mut curves = Vec::new();
    let mut annotations = Vec::new();

    for (k, s) in shapes.iter().enumerate() {
        let drop_style = auto_style(k);
        let membrane = |amount: f64| Style {
            dash: drop_style.dash,
            color: lighter(drop_style.color, amount),
            width: 2.6,
            marker: None,
        };
        let (drop_label, wet_label, dry_label) = if single {
            let d = if s.label.trim().is_empty() {
                "drop".to_string()
            } else {
                s.label.clone()
            };
            (d, "wet membrane".to_string(), "dry membrane".to_string())
        } else {
            (s.label.clone(), String::new(), String::new())
        };
        curves.push(Curve {
            label: drop_label,
            points: mirrored(&s.drop),
            stable: None,
            style: Some(Style {
                width: 1.5,
                ..drop_style
            }),
        });
        curves.push(Curve {
            label: wet_label,
            points: mirrored(&s.wet),
            stable: None,
            style: Some(membrane(0.35)),
        });
        curves.push(Curve {
            label: dry_label,
            points: mirrored(&s.dry),
            stable: None,
            style: Some(membrane(0.68)),
        });

        // Triple points.
        if let Some(&t) = s.drop.last() {
            curves.push(Curve {
                label: String::new(),
                points: vec![[-t[0], t[1]], t],
                stable: None,
                style: Some(Style {
                    width: 0.0,
                    marker: Some(Marker {
                        size: 5.5,
                        ..Marker::new(MarkerShape::Circle, true).on_every_point()
                    }),
                    ..Style::default()
                }),
            });
            if annotate_angles {
                angle_marks(s, t, &mut curves, &mut annotations);
            }
        }
    }

    // The flat, pre-stretched membrane (last in the legend), and the clamps.
    curves.push(Curve {
        label: "pre-stretched membrane".into(),
        points: vec![[-1.0, 0.0], [1.0, 0.0]],
        stable: None,
        style: Some(Style::line(Dash::Dashed, 0.5, 1.0)),
    });
    curves.push(Curve {
        label: String::new(),
        points: vec![[-1.0, 0.0], [1.0, 0.0]],
        stable: None,
        style: Some(Style {
            width: 0.0,
            marker: Some(Marker {
                size: 7.0,
                ..Marker::new(MarkerShape::Square, true).on_every_point()
            }),
            ..Style::default()
        }),
    });

    Axes {
        x_label: "r / r_0".into(),
        y_label: "z / r_0".into(),
        x_range: Some([-1.08, 1.08]),
        equal_aspect: true,
        curves,
        annotations,
        legend: LegendPosition::Best,
        ..Axes::default()
    }
}

/// Rays, arcs and labels of the three angles at the right triple point `t`.
fn angle_marks(s: &Shape, t: [f64; 2], curves: &mut Vec<Curve>, notes: &mut Vec<Annotation>) {
    let a = t[0].abs();
    let len = (0.42 * a.min(1.0 - a)).clamp(0.05, 0.3);
    let thin = Style::line(Dash::Solid, 0.0, 1.0);

    // Directions away from the triple point along each curve.
    let rays = [
        (
            direction(t, s.drop.iter().rev().copied()),
            "θ_d",
            s.theta_d_deg,
            0.55,
        ),
        (
            direction(t, s.wet.iter().rev().copied()),
            "θ_wm",
            s.theta_wm_deg,
            0.75,
        ),
        (
            direction(t, s.dry.iter().copied()),
            "θ_dm",
            s.theta_dm_deg,
            0.65,
        ),
    ];
    let present: Vec<_> = rays.iter().filter(|r| r.0.is_some()).collect();
    if present.is_empty() {
        return;
    }

    // The horizontal the angles are measured from.
    let reach = len * 1.25;
    curves.push(Curve {
        label: String::new(),
        points: vec![[t[0] - reach, t[1]], [t[0] + reach, t[1]]],
        stable: None,
        style: Some(Style::line(Dash::Dotted, 0.25, 1.0)),
    });

    for &&(dir, name, value, arc_frac) in &present {
        let Some(d) = dir else { continue };
        let tip = [t[0] + d[0] * len, t[1] + d[1] * len];
        curves.push(Curve {
            label: String::new(),
            points: vec![t, tip],
            stable: None,
            style: Some(thin.clone()),
        });
        // Arc from the horizontal on the ray's side to the ray.
        let reference = if d[0] >= 0.0 {
            0.0
        } else {
            std::f64::consts::PI
        };
        let phi = d[1].atan2(d[0]);
        let mut sweep = phi - reference;
        while sweep > std::f64::consts::PI {
            sweep -= std::f64::consts::TAU;
        }
        while sweep < -std::f64::consts::PI {
            sweep += std::f64::consts::TAU;
        }
        let r = len * arc_frac;
        let arc: Vec<[f64; 2]> = (0..=24)
            .map(|i| {
                let ang = reference + sweep * i as f64 / 24.0;
                [t[0] + r * ang.cos(), t[1] + r * ang.sin()]
            })
            .collect();
        curves.push(Curve {
            label: String::new(),
            points: arc,
            stable: None,
            style: Some(thin.clone()),
        });
        let text = if value.is_finite() {
            format!("{name} = {value:.1}°").replace('-', "\u{2212}")
        } else {
            name.to_string()
        };
        notes.push(Annotation {
            at: tip,
            text,
            offset_px: [5.0 * d[0], 5.0 * d[1]],
            marker: None,
            color: Color::Grey(0.0),
            auto_place: true,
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

    #[test]
    fn rays_follow_the_curves_at_the_triple_point() {
        let t = [0.4, -0.05];
        // Drop going up-inward from t, wet going down-inward, dry going up-outward.
        let s = Shape {
            j: 1.0,
            drop: vec![[0.0, 0.3], [0.39, -0.04], t],
            wet: vec![[0.0, -0.12], [0.39, -0.052], t],
            dry: vec![t, [0.41, -0.049], [1.0, 0.0]],
            theta_d_deg: 45.0,
            theta_wm_deg: 11.3,
            theta_dm_deg: 5.7,
            label: String::new(),
        };
        let ax = shape_axes(&[s], true);
        let labels: Vec<&str> = ax.annotations.iter().map(|a| a.text.as_str()).collect();
        assert_eq!(labels, ["θ_d = 45.0°", "θ_wm = 11.3°", "θ_dm = 5.7°"]);
        let d = &ax.annotations[0];
        assert!(d.at[0] < t[0] && d.at[1] > t[1], "drop ray up-inward");
        let w = &ax.annotations[1];
        assert!(w.at[0] < t[0] && w.at[1] < t[1], "wet ray down-inward");
        let dm = &ax.annotations[2];
        assert!(dm.at[0] > t[0] && dm.at[1] > t[1], "dry ray up-outward");
        assert!(ax.equal_aspect);
    }
}
