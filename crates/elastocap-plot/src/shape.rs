//! Equilibrium shapes drawn to scale: the drop and the wet and dry membrane,
//! mirrored to a full cross-section `r ∈ [−1, 1]`, with the flat
//! pre-stretched membrane, the clamps, the triple point and (optionally) the
//! three angles at the triple point (paper, figures 2, 3 and 5).

use serde::{Deserialize, Serialize};

use crate::cycle::auto_style;
use crate::model::{
    Annotation, Axes, Color, Curve, Dash, LegendPosition, Marker, MarkerShape, Style,
};

/// One computed equilibrium, in units of the clamp radius (clamp at `r = 1, z = 0`, z up).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Shape {
    /// `+1` sessile drop (on the membrane), `−1` pendent drop (under it).
    pub j: f64,
    /// Drop profile `[r, z]` from the apex (`r = 0`) to the triple point.
    pub drop: Vec<[f64; 2]>,
    /// Wet membrane from the centre (`r = 0`) to the triple point.
    pub wet: Vec<[f64; 2]>,
    /// Dry membrane from the triple point to the clamp `(1, 0)`.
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

    // The flat, pre-stretched membrane and the clamps.
    curves.push(Curve {
        label: "pre-stretched membrane".into(),
        points: vec![[-1.0, 0.0], [1.0, 0.0]],
        stable: None,
        style: Some(Style::line(Dash::Dashed, 0.5, 1.0)),
    });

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
        curves.push(Curve {
            label: drop_label,
            points: mirrored(&s.drop),
            stable: None,
            style: Some(Style {
                width: 1.5,
                ..drop_style
            }),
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

    // Clamps.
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
        let reference = if d[0] >= 0.0 { 0.0 } else { std::f64::consts::PI };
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
            format!("{name} = {value:.1}°")
        } else {
            name.to_string()
        };
        let sx = if d[0] >= 0.0 { 5.0 } else { -5.0 };
        let sy = if d[1] >= 0.0 { 3.0 } else { -3.0 };
        notes.push(Annotation {
            at: tip,
            text,
            offset_px: [sx, sy],
            marker: None,
            color: Color::Grey(0.0),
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
