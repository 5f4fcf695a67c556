//! Every kind of figure rendered as SVG, PDF and PNG at print size: no text
//! box overlaps a curve, a reference line, the frame or another text, no
//! curve hides another, lettering >= 7 pt and lines >= 0.5 pt; the SVG has
//! its physical size, real text, italic variables and dash arrays; the PNG
//! its DPI; the PDF embedded fonts.

mod common;

use common::{pendent_cap, sessile_cap, sweep, OutDir};
use elastocap_plot::check::{print_problems, read_png};
use elastocap_plot::{
    render_as, shape_axes, shape_figure, text, Annotation, Axes, Band, Color, Curve, Dash, Figure,
    Format, Inset, LegendPosition, Marker, MarkerShape, RefLine, Style, TickMark,
};

/// Writes `fig` as `name.svg`, `.pdf` and `.png` (150 dpi); checks the
/// print problems, the SVG's text, size and markup, the PNG's size.
fn render_all(out: &OutDir, name: &str, fig: &Figure, texts: &[&str]) -> String {
    let problems = print_problems(fig).unwrap();
    assert!(
        problems.is_empty(),
        "{name}: {}",
        problems
            .iter()
            .map(|p| p.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );
    let svg = out.file(&format!("{name}.svg"));
    render_as(fig, &svg, Format::Svg, 600.0).unwrap();
    let doc = std::fs::read_to_string(&svg).unwrap();
    assert!(
        doc.contains(&format!("width=\"{}cm\"", fig.width_cm)),
        "{name}: physical width"
    );
    assert!(doc.contains("viewBox=\"0 0 "));
    for t in texts {
        for span in text::spans(t) {
            let s: String = span
                .text
                .chars()
                .filter(|c| !matches!(*c as u32, 0x0300..=0x036F))
                .collect();
            let s = s.trim();
            if !s.is_empty() {
                assert!(doc.contains(s), "{name}.svg lacks {s:?} (from {t:?})");
            }
        }
    }
    let png = out.file(&format!("{name}.png"));
    render_as(fig, &png, Format::Png, 150.0).unwrap();
    let img = read_png(&png).unwrap();
    let want_w = (fig.width_cm / 2.54 * 150.0).round() as u32;
    assert_eq!(img.width, want_w, "{name}.png width at 150 dpi");
    assert!(img.variance() > 100.0, "{name}.png looks blank");
    let pdf = out.file(&format!("{name}.pdf"));
    render_as(fig, &pdf, Format::Pdf, 600.0).unwrap();
    let bytes = std::fs::read(&pdf).unwrap();
    assert!(bytes.starts_with(b"%PDF"));
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("/FontFile"), "{name}.pdf embeds its fonts");
    doc
}

fn fig5_shapes() -> (Vec<elastocap_plot::Shape>, Vec<elastocap_plot::Shape>) {
    let vols = ["0.0104", "0.0349", "0.0676", "0.1063"];
    let sessile = (0..4)
        .map(|i| {
            let k = i as f64;
            sessile_cap(
                0.30 + 0.07 * k,
                -0.02 - 0.03 * k,
                60.0 - 4.0 * k,
                8.0 + 5.0 * k,
                &format!("$V̄_{}$ = {}", i + 1, vols[i]),
            )
        })
        .collect();
    let pvols = ["0.0018", "0.0231", "0.0548", "0.0911"];
    let pendent = (0..4)
        .map(|i| {
            let k = i as f64;
            pendent_cap(
                0.22 + 0.08 * k,
                -0.015 - 0.02 * k,
                40.0 + 8.0 * k,
                14.0 - 3.0 * k,
                &format!("$V̄^*_{}$ = {}", i + 1, pvols[i]),
            )
        })
        .collect();
    (sessile, pendent)
}

#[test]
fn single_shapes_with_angles_acute_and_obtuse() {
    let out = OutDir::new("shape");
    let s = sessile_cap(0.42, -0.07, 46.1, 12.0, "");
    let doc = render_all(
        &out,
        "shape_sessile",
        &shape_figure(std::slice::from_ref(&s), true),
        &[
            "$r/r_0$",
            "$θ_d$ = 46.1°",
            "$θ_{wm}$ = 12.0°",
            "wet membrane",
            "dry membrane",
            "clamp",
        ],
    );
    assert!(
        doc.contains("font-style=\"italic\">θ</tspan>"),
        "θ is an italic variable"
    );
    let obtuse = sessile_cap(0.3, -0.03, 125.8, 9.0, "");
    render_all(
        &out,
        "shape_obtuse",
        &shape_figure(&[obtuse], true),
        &["125.8°"],
    );
    let mut rigid = sessile_cap(0.5, 0.0, 70.0, 5.0, "");
    rigid.rigid = true;
    let doc = render_all(
        &out,
        "shape_rigid",
        &shape_figure(&[rigid], true),
        &["rigid substrate"],
    );
    assert!(!doc.contains("membrane") && !doc.contains("nan"));
}

#[test]
fn four_volumes_sessile_and_pendent_at_column_width() {
    let out = OutDir::new("fig5");
    let (sessile, pendent) = fig5_shapes();
    let fig = Figure::grid(
        vec![shape_axes(&sessile, false), shape_axes(&pendent, false)],
        2,
        1,
    );
    render_all(
        &out,
        "shape_four_volumes",
        &fig,
        &[
            "(a)",
            "(b)",
            "$V̄_1$ = 0.0104",
            "$V̄^*_4$ = 0.0911",
            "wet membrane",
            "dry membrane",
        ],
    );
    let narrow = Figure {
        width_cm: 8.5,
        ..fig
    };
    render_all(&out, "shape_four_volumes_column", &narrow, &["(a)"]);
    render_all(
        &out,
        "shape_pendent",
        &shape_figure(&pendent[2..3], true),
        &["$θ_d$"],
    );
}

fn angles(sign: f64) -> Axes {
    let mut ax = Axes::new("$V̄$", "$θ_d$, $θ_{wm}$, $θ_{dm}$ (deg)");
    ax.curves.push(Curve::new(
        "$θ_d$",
        sweep(200, 0.002, 0.11, |v| 75.0 - sign * 120.0 * v),
    ));
    ax.curves.push(Curve::new(
        "$θ_{wm}$",
        sweep(200, 0.002, 0.11, |v| sign * (8.0 + 260.0 * v)),
    ));
    ax.curves.push(Curve::new(
        "$θ_{dm}$",
        sweep(200, 0.002, 0.11, |v| 2.0 + 90.0 * v),
    ));
    ax
}

/// Paper figures 6 and 7: angles and tensions against volume; a fold, the
/// pre-tension and guide bands.
#[test]
fn angle_and_tension_sweeps() {
    let out = OutDir::new("sweeps");
    let mut b = angles(-1.0);
    b.ref_lines
        .push(RefLine::vertical(0.1, "$V̄_{\\mathrm{max}}$ = 0.1"));
    render_all(
        &out,
        "angles_vs_volume",
        &Figure::grid(vec![angles(1.0), b], 1, 2),
        &["$θ_d$", "(deg)", "(a)", "max"],
    );

    let mut t = Axes::new("$V̄$", "$T̄_{wm}$, $T̄_{dm}$");
    t.curves.push(Curve::new(
        "$T̄_{wm}$",
        sweep(200, 0.002, 0.11, |v| 1.24 + 0.6 * v),
    ));
    t.curves.push(Curve::new(
        "$T̄_{dm}$",
        sweep(200, 0.002, 0.11, |v| 1.50 + 0.5 * v),
    ));
    t.ref_lines.push(RefLine::horizontal(1.5, "$T̄_0$ = 1.5"));
    for (k, f) in [0.8f64, 0.85, 1.01, 1.05].into_iter().enumerate() {
        t.ref_lines.push(
            RefLine::horizontal(1.5 * f, format!("({}) {:.4}", k + 1, 1.5 * f))
                .with_style(Style::line(Dash::Dotted, 0.4, 0.6)),
        );
    }
    t.bands.push(Band::horizontal(1.2, 1.275));
    t.bands.push(Band::horizontal(1.515, 1.575));
    let doc = render_all(
        &out,
        "tensions_vs_volume",
        &Figure::single(t),
        &["$T̄_0$ = 1.5", "(3) 1.5150"],
    );
    assert!(doc.contains("stroke-dasharray"), "dashes are dash arrays");
}

/// A crowded panel: the legend has no free corner and goes above the axes;
/// colour adds to dashes.
#[test]
fn crowded_panel_legend_goes_outside_and_colour_is_optional() {
    let out = OutDir::new("crowded");
    let mut ax = Axes::new("$T̄_0$", "$θ$ (deg)");
    ax.log_x = true;
    for k in 0..4 {
        let g = k as f64;
        let style = Style::line(
            [Dash::Solid, Dash::Dashed, Dash::DashDot, Dash::Dotted][k],
            0.0,
            1.0,
        )
        .with_color(Color::Series {
            index: k,
            grey: 0.0,
        });
        ax.curves.push(
            Curve::new(
                format!("$γ̄_{{sl}}$ = {}", 0.25 * g),
                sweep(120, 1.0, 20.0, move |t| {
                    40.0 + 20.0 * g + 30.0 * (t.ln() / 3.0)
                }),
            )
            .with_style(style.clone()),
        );
        ax.curves.push(
            Curve::new("", sweep(120, 1.0, 20.0, move |t| 70.0 / t + 5.0 * g + 3.0))
                .with_style(style.clone()),
        );
        ax.curves.push(
            Curve::new(
                "",
                sweep(120, 1.0, 20.0, move |t| 150.0 - 40.0 / t - 3.0 * g),
            )
            .with_style(style),
        );
    }
    ax.y_range = Some([0.0, 170.0]);
    let mut fig = Figure::grid(vec![ax.clone(), ax], 1, 2);
    let grey = render_all(&out, "crowded_grey", &fig, &["$γ̄_{sl}$ = 0.75"]);
    assert!(!grey.contains("#0072b2"));
    fig.color = true;
    let colour = render_all(&out, "crowded_colour", &fig, &["$γ̄_{sl}$ = 0.75"]);
    assert!(
        colour.contains("#0072b2") && colour.contains("#d55e00"),
        "Okabe-Ito colours"
    );
    let d = elastocap_plot::layout(&fig).unwrap();
    let legend = d
        .boxes
        .iter()
        .find(|b| b.kind == elastocap_plot::draw::TextKind::Legend)
        .unwrap();
    let frame_top = d
        .shapes()
        .filter(|s| matches!(s.role, elastocap_plot::draw::Role::Frame { panel: 0 }))
        .map(|s| match &s.geom {
            elastocap_plot::draw::Geom::Polygon(p) => p[0][1],
            _ => f64::NAN,
        })
        .next()
        .unwrap();
    assert!(
        legend.rect[3] < frame_top,
        "legend above the axes: {:?} vs {frame_top}",
        legend.rect
    );
}

/// Paper figure 9(b): angles against pre-tension with an inset; labelled
/// points with leader lines; a categorical axis.
#[test]
fn inset_annotations_and_categories() {
    let out = OutDir::new("inset");
    let mut ax = Axes::new("$T̄_0$", "$θ$ (deg)");
    ax.curves.push(Curve::new(
        "$θ_d$",
        sweep(200, 1.1, 20.0, |t| 75.0 - 40.0 / (1.0 + t)),
    ));
    ax.curves.push(Curve::new(
        "$θ_{wm}$",
        sweep(200, 1.1, 20.0, |t| 50.0 / (1.0 + t * t)),
    ));
    ax.curves.push(Curve::new(
        "$θ_{dm}$",
        sweep(200, 1.1, 20.0, |t| 10.0 / (1.0 + t)),
    ));
    ax.ref_lines
        .push(RefLine::horizontal(75.0, "$θ_{dY}$ = 75°"));
    ax.log_x = true;
    ax.y_range = Some([0.0, 100.0]);
    let mut inner = Axes::new("$T̄_{wm}$", "$θ$ (deg)");
    inner.curves.push(Curve::new(
        "",
        sweep(100, 0.3, 2.0, |t| 75.0 - 40.0 / (1.0 + t)),
    ));
    inner.curves.push(Curve::new(
        "",
        sweep(100, 0.3, 2.0, |t| 50.0 / (1.0 + t * t)),
    ));
    inner.legend = LegendPosition::None;
    ax.inset = Some(Inset {
        axes: Box::new(inner),
        rect: [0.45, 0.25, 0.97, 0.62],
    });
    ax.annotations
        .push(Annotation::new([3.0, 75.0 - 10.0], "minimum (2)").toward(0.0, 20.0));
    let mut cat = Axes::new("measurement", "angle (deg)");
    cat.curves.push(
        Curve::new("measured ± sd", vec![[1.0, 40.0], [2.0, 12.0], [3.0, 8.0]]).with_style(
            Style::markers(Marker::new(MarkerShape::Circle, true).on_every_point()),
        ),
    );
    cat.curves.push(
        Curve::new("fitted", vec![[1.2, 41.0], [2.2, 11.0], [3.2, 8.5]]).with_style(
            Style::markers(Marker::new(MarkerShape::Square, false).on_every_point()),
        ),
    );
    cat.x_ticks = Some(
        ["$θ_d$ (1)", "$θ_{wm}$ (1)", "$θ_{dm}$ (1)"]
            .iter()
            .enumerate()
            .map(|(i, l)| TickMark {
                at: i as f64 + 1.0,
                label: l.to_string(),
            })
            .collect(),
    );
    cat.x_range = Some([0.4, 3.6]);
    render_all(
        &out,
        "inset",
        &Figure::grid(vec![ax, cat], 1, 2),
        &["$θ_{dY}$ = 75°", "minimum (2)", "fitted"],
    );
}

/// Two curves that coincide: without markers the check says one is hidden.
#[test]
fn a_hidden_curve_is_found() {
    let mut ax = Axes::new("$x$", "$y$");
    ax.curves
        .push(Curve::new("a", sweep(50, 0.0, 1.0, |x| x * x)));
    ax.curves
        .push(Curve::new("b", sweep(50, 0.0, 1.0, |x| x * x)));
    let p = print_problems(&Figure::single(ax.clone())).unwrap();
    assert!(p.iter().any(|p| p.message.contains("lies under")), "{p:?}");
    ax.curves[0].style = Some(Style::default().with_marker(Marker::default()));
    let p = print_problems(&Figure::single(ax)).unwrap();
    assert!(p.iter().all(|p| !p.message.contains("lies under")), "{p:?}");
}

/// The text boxes the layout reserves hold the ink resvg draws.
#[test]
fn measured_text_boxes_hold_the_drawn_ink() {
    let mut ax = Axes::new("$T̄_{wm}^{m}$, $θ_{d,\\mathrm{ref}}$ (deg)", "");
    ax.curves.push(Curve::new("", vec![[0.0, 0.0], [1.0, 1.0]]));
    ax.legend = LegendPosition::None;
    let fig = Figure {
        width_cm: 8.0,
        ..Figure::single(ax)
    };
    let d = elastocap_plot::layout(&fig).unwrap();
    let b = d
        .boxes
        .iter()
        .find(|b| b.kind == elastocap_plot::draw::TextKind::AxisLabel)
        .unwrap()
        .rect;
    let dpi = 600.0;
    let img =
        elastocap_plot::check::decode_png(&elastocap_plot::render_png(&fig, dpi).unwrap()).unwrap();
    let s = dpi / 72.0;
    let px = |v: f64| (v * s).max(0.0) as u32;
    let region = [
        px(b[0] - 1.5),
        px(b[1] - 1.5),
        px(b[2] + 1.5),
        px(b[3] + 1.5),
    ];
    let ink = img.ink_box(region, 160).unwrap();
    let ink_pt = ink.map(|v| f64::from(v) / s);
    for k in 0..2 {
        assert!(ink_pt[k] >= b[k] - 0.4, "ink {ink_pt:?} box {b:?}");
        assert!(ink_pt[k + 2] <= b[k + 2] + 0.4, "ink {ink_pt:?} box {b:?}");
    }
    // and the box is tight: within a point of the ink
    assert!(
        (ink_pt[0] - b[0]).abs() < 1.0 && (ink_pt[2] - b[2]).abs() < 1.0,
        "{ink_pt:?} {b:?}"
    );
}
