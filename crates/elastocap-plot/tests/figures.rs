//! Every kind of figure rendered to PNG and SVG: the PNG must not be blank,
//! the SVG must carry the labels.

mod common;

use std::time::Instant;

use common::{pendent_cap, sessile_cap, sweep, OutDir};
use elastocap_plot::check::{png_pixel_variance, read_png};
use elastocap_plot::{
    render, shape_axes, shape_figure, text, Annotation, Axes, Color, Curve, Dash, Figure, Inset,
    LegendPosition, Marker, MarkerShape, PlotError, RefLine, Style,
};

/// Renders `fig` as `name.png` and `name.svg`; checks the PNG has content
/// and the SVG contains every string of `texts` (markup removed).
fn render_both(out: &OutDir, name: &str, fig: &Figure, texts: &[&str]) -> String {
    let png = out.file(&format!("{name}.png"));
    let svg = out.file(&format!("{name}.svg"));
    render(fig, &png).unwrap();
    render(fig, &svg).unwrap();
    let img = read_png(&png).unwrap();
    assert_eq!([img.width, img.height], fig.size_px);
    let var = png_pixel_variance(&png).unwrap();
    assert!(var > 100.0, "{name}.png looks blank (variance {var})");
    let doc = std::fs::read_to_string(&svg).unwrap();
    assert!(doc.starts_with("<svg") && doc.trim_end().ends_with("</svg>"));
    for t in texts {
        for span in text::spans(t) {
            let s = span.text.trim();
            if !s.is_empty() {
                assert!(doc.contains(s), "{name}.svg lacks {s:?} (from {t:?})");
            }
        }
    }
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
                &format!("V̄_{} = {}", i + 1, vols[i]),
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
                &format!("V̄^*_{} = {}", i + 1, pvols[i]),
            )
        })
        .collect();
    (sessile, pendent)
}

#[test]
fn single_sessile_shape_with_angles() {
    let out = OutDir::new("shape");
    let s = sessile_cap(0.42, -0.07, 46.1, 12.0, "");
    let mut fig = shape_figure(std::slice::from_ref(&s), true, 900);
    fig.panels[0].title = "Sessile drop, T̄_0 = 1.5".into();
    fig.fit_height().unwrap();
    let doc = render_both(
        &out,
        "shape_sessile",
        &fig,
        &[
            "r / r_0",
            "z / r_0",
            "θ_d = 46.1°",
            "θ_wm = 12.0°",
            "drop",
            "wet membrane",
            "dry membrane",
        ],
    );
    assert!(doc.contains("46.1°"));
}

#[test]
fn four_volumes_sessile_and_pendent() {
    let out = OutDir::new("fig5");
    let (sessile, pendent) = fig5_shapes();
    let mut a = shape_axes(&sessile, false);
    a.title = "(a)".into();
    let mut b = shape_axes(&pendent, false);
    b.title = "(b)".into();
    let mut fig = Figure::grid(vec![a, b], 2, 1, [900, 900]);
    fig.fit_height().unwrap();
    assert!(
        fig.size_px[1] < 900,
        "fitted to the shapes: {:?}",
        fig.size_px
    );
    render_both(
        &out,
        "shape_four_volumes",
        &fig,
        &["(a)", "(b)", "V̄_1 = 0.0104", "V̄^*_4 = 0.0911"],
    );

    render_both(
        &out,
        "shape_pendent",
        &shape_figure(&pendent[2..3], true, 900),
        &["θ_d", "θ_wm", "θ_dm"],
    );
}

/// Paper figures 6 and 7: angles and tensions against volume, with the
/// pre-tension as a dashed reference line.
#[test]
fn angle_and_tension_sweeps() {
    let out = OutDir::new("sweeps");
    let angles = |sign: f64| {
        let mut ax = Axes::new("V̄", "θ (deg)");
        ax.curves.push(Curve::new(
            "θ_d",
            sweep(200, 0.002, 0.11, |v| 75.0 - sign * 120.0 * v),
        ));
        ax.curves.push(Curve::new(
            "θ_wm",
            sweep(200, 0.002, 0.11, |v| sign * (8.0 + 260.0 * v)),
        ));
        ax.curves.push(Curve::new(
            "θ_dm",
            sweep(200, 0.002, 0.11, |v| 2.0 + 90.0 * v),
        ));
        ax
    };
    let mut a = angles(1.0);
    a.title = "(a)".into();
    let mut b = angles(-1.0);
    b.title = "(b)".into();
    render_both(
        &out,
        "angles_vs_volume",
        &Figure::grid(vec![a, b], 1, 2, [1200, 480]),
        &["θ_d", "θ_wm", "(deg)", "(a)"],
    );

    let mut t = Axes::new("V̄", "T̄_wm, T̄_dm");
    t.curves.push(Curve::new(
        "T̄_wm",
        sweep(200, 0.002, 0.11, |v| 1.24 + 0.6 * v),
    ));
    t.curves.push(Curve::new(
        "T̄_dm",
        sweep(200, 0.002, 0.11, |v| 1.50 + 0.5 * v),
    ));
    t.ref_lines.push(RefLine::horizontal(1.5, "T̄_0 = 1.5"));
    t.y_range = Some([1.1, 1.7]);
    render_both(
        &out,
        "tensions_vs_volume",
        &Figure {
            size_px: [700, 500],
            ..Figure::single(t)
        },
        &["T̄_wm", "T̄_0 = 1.5"],
    );
}

/// Paper figure 9(b): angles against pre-tension, with an inset against T̄_wm.
#[test]
fn inset_figure() {
    let out = OutDir::new("inset");
    let mut ax = Axes::new("T̄_0", "θ (deg)");
    ax.curves.push(Curve::new(
        "θ_d",
        sweep(200, 0.6, 10.0, |t| 75.0 - 40.0 / (1.0 + t)),
    ));
    ax.curves.push(Curve::new(
        "θ_wm",
        sweep(200, 0.6, 10.0, |t| 50.0 / (1.0 + t * t)),
    ));
    ax.curves.push(Curve::new(
        "θ_dm",
        sweep(200, 0.6, 10.0, |t| 10.0 / (1.0 + t)),
    ));
    ax.ref_lines.push(RefLine::horizontal(75.0, "θ_dY = 75°"));
    ax.legend = LegendPosition::LowerRight;
    let mut inner = Axes::new("T̄_wm", "θ (deg)");
    inner.curves.push(Curve::new(
        "",
        sweep(100, 0.3, 2.0, |t| 75.0 - 40.0 / (1.0 + t)),
    ));
    inner.curves.push(Curve::new(
        "",
        sweep(100, 0.3, 2.0, |t| 50.0 / (1.0 + t * t)),
    ));
    inner
        .curves
        .push(Curve::new("", sweep(100, 0.3, 2.0, |t| 10.0 / (1.0 + t))));
    inner.legend = LegendPosition::None;
    ax.inset = Some(Inset {
        axes: Box::new(inner),
        rect: [0.4, 0.3, 0.97, 0.8],
    });
    render_both(
        &out,
        "inset",
        &Figure {
            size_px: [800, 600],
            ..Figure::single(ax)
        },
        &["T̄_0", "T̄_wm", "θ_dY = 75°"],
    );
}

/// Volume-controlled branch with a fold: unstable part dashed, the fold
/// marked and a vertical line at V_max; experimental points as markers only.
#[test]
fn stability_fold_and_markers() {
    let out = OutDir::new("fold");
    let n = 200;
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let s = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
            [0.1 - 0.08 * s * s, 60.0 + 40.0 * s]
        })
        .collect();
    let stable: Vec<bool> = pts.iter().map(|p| p[1] <= 60.0).collect();
    let mut ax = Axes::new("V̄", "θ_d (deg)");
    ax.curves
        .push(Curve::new("equilibria", pts).with_stability(stable));
    ax.curves.push(
        Curve::new("experiment", sweep(9, 0.03, 0.095, |v| 20.0 + 400.0 * v)).with_style(Style {
            width: 0.0,
            marker: Some(Marker::new(MarkerShape::Square, false).on_every_point()),
            ..Style::default()
        }),
    );
    ax.ref_lines.push(RefLine::vertical(0.1, "V̄_max"));
    ax.annotations
        .push(Annotation::new([0.1, 60.0], "fold").offset(-8.0, 6.0));
    ax.annotations
        .push(Annotation::new([0.02, 20.0], "minimum"));
    render_both(
        &out,
        "stability_fold",
        &Figure {
            size_px: [700, 500],
            ..Figure::single(ax)
        },
        &["fold", "minimum", "V̄_max", "experiment"],
    );
}

/// The paper's figure 10 convention: four values of a parameter drawn
/// solid, dashed, dash-dot, dotted, plus explicit colours and all markers.
#[test]
fn dash_patterns_and_marker_gallery() {
    let out = OutDir::new("gallery");
    let mut ax = Axes::new("T̄_0", "ā");
    for (i, g) in ["0", "0.25", "0.5", "0.75"].iter().enumerate() {
        let k = i as f64;
        ax.curves.push(Curve::new(
            format!("γ_sl/γ = {g}"),
            sweep(200, 0.5, 10.0, |t| 0.3 + 0.05 * k + 0.1 / t),
        ));
    }
    let mut b = Axes::new("x", "y");
    let shapes = [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::TriangleUp,
        MarkerShape::TriangleDown,
        MarkerShape::Diamond,
        MarkerShape::Cross,
        MarkerShape::Plus,
    ];
    for (i, m) in shapes.iter().enumerate() {
        let k = i as f64;
        b.curves.push(
            Curve::new(format!("{m:?}"), sweep(30, 0.0, 1.0, |x| k + 0.3 * x)).with_style(Style {
                dash: Dash::Solid,
                color: if i == 0 {
                    Color::Rgb([200, 30, 30])
                } else {
                    Color::Grey(0.1 * k)
                },
                width: 1.0,
                marker: Some(Marker {
                    filled: i % 2 == 0,
                    ..Marker::new(*m, false)
                }),
            }),
        );
    }
    b.legend = LegendPosition::UpperLeft;
    render_both(
        &out,
        "dash_gallery",
        &Figure::grid(vec![ax, b], 1, 2, [1200, 480]),
        &["γ_sl/γ = 0.25", "Diamond"],
    );
}

#[test]
fn log_axes_with_zero_and_negative_values_do_not_panic() {
    let out = OutDir::new("log");
    let mut ax = Axes::new("V̄", "E");
    ax.log_x = true;
    ax.log_y = true;
    ax.curves.push(Curve::new(
        "energy",
        vec![
            [0.0, 1.0],
            [1e-3, 0.0],
            [1e-2, 1e-2],
            [1e-1, 1.0],
            [1.0, -3.0],
            [10.0, 100.0],
        ],
    ));
    ax.curves.push(Curve::new(
        "gap",
        vec![
            [1e-3, 1e-3],
            [f64::NAN, 1.0],
            [1.0, f64::INFINITY],
            [5.0, 5.0],
            [8.0, 9.0],
        ],
    ));
    ax.ref_lines.push(RefLine::horizontal(0.0, "skipped"));
    ax.ref_lines.push(RefLine::horizontal(1.0, "E = 1"));
    render_both(
        &out,
        "log_axes",
        &Figure::single(ax.clone()),
        &["energy", "E = 1", "10"],
    );

    // A log axis that can show nothing is an error, not a panic.
    let mut empty = Axes::new("x", "y");
    empty.log_y = true;
    empty
        .curves
        .push(Curve::new("", vec![[1.0, 0.0], [2.0, -1.0]]));
    let err = render(&Figure::single(empty), &out.file("nothing.png")).unwrap_err();
    assert!(matches!(err, PlotError::EmptyData(_)), "{err}");

    // And so is a non-positive explicit log range.
    ax.y_range = Some([0.0, 10.0]);
    let err = render(&Figure::single(ax), &out.file("bad_range.svg")).unwrap_err();
    assert!(matches!(err, PlotError::InvalidFigure(_)), "{err}");
}

#[test]
fn errors_are_typed() {
    let out = OutDir::new("errors");
    let ax = Axes {
        curves: vec![Curve::new("a", vec![[0.0, 0.0], [1.0, 1.0]])],
        ..Axes::default()
    };
    let fig = Figure::single(ax.clone());
    for bad in ["figure.pdf", "figure.jpeg", "figure"] {
        let err = render(&fig, &out.file(bad)).unwrap_err();
        assert!(
            matches!(err, PlotError::UnknownExtension(_)),
            "{bad}: {err}"
        );
        assert!(!out.file(bad).exists());
    }
    let err = render(&Figure::default(), &out.file("none.png")).unwrap_err();
    assert!(matches!(err, PlotError::EmptyData(_)));
    let err = render(&Figure::single(Axes::default()), &out.file("empty.png")).unwrap_err();
    assert!(matches!(err, PlotError::EmptyData(_)));
    let err = render(
        &Figure::single(ax.clone()),
        &out.path().join("no/such/dir/f.png"),
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err}");
    let err = render(
        &Figure::grid(vec![ax.clone(); 3], 1, 2, [800, 400]),
        &out.file("g.png"),
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::InvalidFigure(_)));
    let mut wrong = ax.clone();
    wrong.curves[0].stable = Some(vec![true]);
    let err = render(&Figure::single(wrong), &out.file("s.png")).unwrap_err();
    assert!(matches!(err, PlotError::InvalidFigure(_)));
    let tiny = Figure {
        size_px: [40, 30],
        ..Figure::single(ax)
    };
    let err = render(&tiny, &out.file("tiny.png")).unwrap_err();
    assert!(matches!(err, PlotError::InvalidFigure(_)));
}

/// Greek letters, sub/superscripts and combining bars really produce ink in
/// the bitmap, at the label's place.
#[test]
fn greek_and_script_labels_render() {
    let out = OutDir::new("greek");
    let base = |ylabel: &str, xlabel: &str| {
        let mut ax = Axes::new(xlabel, ylabel);
        ax.curves.push(Curve::new("", vec![[0.0, 0.0], [1.0, 1.0]]));
        ax.legend = LegendPosition::None;
        Figure {
            size_px: [500, 400],
            ..Figure::single(ax)
        }
    };
    let plain = base("", "");
    let labelled = base("θ_d, θ_wm, λ_s, γ, ω", "T̄_wm / T̄_0");
    render(&plain, &out.file("label_none.png")).unwrap();
    render(&labelled, &out.file("label_greek.png")).unwrap();
    let a = read_png(&out.file("label_none.png")).unwrap();
    let b = read_png(&out.file("label_greek.png")).unwrap();
    // Ink in the left margin (y label) and the bottom margin (x label).
    let ink = |img: &elastocap_plot::check::RgbImage, x0: u32, x1: u32, y0: u32, y1: u32| {
        let mut n = 0;
        for y in y0..y1 {
            for x in x0..x1 {
                if img.pixel(x, y)[0] < 128 {
                    n += 1;
                }
            }
        }
        n
    };
    // Without labels the outer margins are empty; with them, the left strip
    // holds only the rotated y label and the bottom strip only the x label.
    assert_eq!(ink(&a, 0, 6, 0, 400), 0);
    assert!(
        ink(&b, 0, 26, 50, 350) > 150,
        "rotated Greek y label missing"
    );
    assert!(ink(&b, 100, 400, 368, 400) > 150, "x label with T̄ missing");
    let svg = render_both(
        &out,
        "label_greek",
        &labelled,
        &["θ_d, θ_wm, λ_s, γ, ω", "T̄_wm / T̄_0"],
    );
    assert!(svg.contains("T\u{0304}") && svg.contains("wm") && svg.contains("λ"));
    assert!(svg.contains("DejaVu Sans"));
}

/// Twelve automatically styled curves of 200 points: all distinct, and fast.
#[test]
fn twelve_curves_render_quickly() {
    let out = OutDir::new("speed");
    let mut ax = Axes::new("x", "y");
    for k in 0..12 {
        let kf = k as f64;
        ax.curves.push(Curve::new(
            format!("curve {k}"),
            sweep(200, 0.0, 10.0, |x| (x + kf * 0.4).sin() + kf * 0.5),
        ));
    }
    ax.legend = LegendPosition::UpperLeft;
    let fig = Figure {
        size_px: [1000, 700],
        ..Figure::single(ax)
    };
    render_both(&out, "twelve_curves", &fig, &["curve 11"]);
    for ext in ["png", "svg"] {
        let path = out.file(&format!("twelve_curves_timed.{ext}"));
        let t = Instant::now();
        render(&fig, &path).unwrap();
        let dt = t.elapsed();
        eprintln!("12 curves x 200 points, 1000 x 700 {ext}: {dt:?}");
        // Loose bound (debug builds, a loaded CI machine); typically ~0.1 s.
        assert!(dt.as_secs_f64() < 3.0, "{ext} took {dt:?}");
    }
}

#[test]
fn figures_round_trip_through_json() {
    let (sessile, _) = fig5_shapes();
    let fig = Figure::grid(
        vec![shape_axes(&sessile, true), Axes::new("a", "b")],
        1,
        2,
        [1000, 400],
    );
    let json = serde_json::to_string(&fig).unwrap();
    let back: Figure = serde_json::from_str(&json).unwrap();
    assert_eq!(back.panels.len(), 2);
    // Gaps (NaN, written as null) come back as gaps.
    let gaps = |f: &Figure| {
        f.panels[0]
            .curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|p| p[0].is_nan())
            .count()
    };
    assert!(gaps(&fig) > 0);
    assert_eq!(gaps(&back), gaps(&fig));
    assert_eq!(back.panels[0].curves.len(), fig.panels[0].curves.len());
    let shape_json = serde_json::to_string(&sessile[0]).unwrap();
    let shape: elastocap_plot::Shape = serde_json::from_str(&shape_json).unwrap();
    assert_eq!(shape.label, sessile[0].label);
    assert_eq!(shape.drop.len(), sessile[0].drop.len());
    for (a, b) in shape.dry.iter().zip(&sessile[0].dry) {
        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    }
    // Everything has defaults: a minimal description is enough.
    let min: Figure = serde_json::from_str(
        r#"{"panels": [{"x_label": "V̄", "curves": [{"label": "θ_d", "points": [[0, 1], [1, 2]]}]}]}"#,
    )
    .unwrap();
    assert_eq!(min.size_px, [800, 600]);
    assert_eq!(min.panels[0].curves[0].points.len(), 2);
}
