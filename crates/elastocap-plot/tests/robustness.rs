//! Dash patterns come out as dash arrays of the right lengths in every
//! format, and hostile data never panics.

mod common;

use common::OutDir;
use elastocap_plot::check::decode_png;
use elastocap_plot::{
    render, render_png, render_svg, Annotation, Axes, Curve, Dash, Figure, Inset, LegendPosition,
    Marker, PlotError, RefLine, Style,
};

/// A figure with one horizontal line of the given pattern across y = 0.5.
fn line_figure(d: Dash, width: f64) -> Figure {
    let mut ax = Axes::new("", "");
    let pts = (0..300).map(|i| [i as f64 / 299.0, 0.5]).collect();
    ax.curves
        .push(Curve::new("", pts).with_style(Style::line(d, 0.0, width)));
    ax.x_range = Some([0.0, 1.0]);
    ax.y_range = Some([0.0, 1.0]);
    ax.legend = LegendPosition::None;
    Figure {
        width_cm: 8.0,
        ..Figure::single(ax)
    }
}

/// Lengths (pixels) of the dark runs along the darkest row near the middle.
fn dark_runs(png: &[u8]) -> Vec<usize> {
    let img = decode_png(png).unwrap();
    let dark = |x: u32, y: u32| img.pixel(x, y)[0] < 128;
    let y = (img.height / 4..img.height * 3 / 4)
        .max_by_key(|&y| (0..img.width).filter(|&x| dark(x, y)).count())
        .unwrap();
    let (mut on, mut n) = (Vec::new(), 0);
    for x in img.width / 4..img.width * 3 / 4 {
        if dark(x, y) {
            n += 1;
        } else if n > 0 {
            on.push(n);
            n = 0;
        }
    }
    on
}

#[test]
fn dashes_are_dash_arrays_drawn_at_their_lengths() {
    let dpi = 288.0; // 4 pixels per point
    let w = 1.0;
    for d in [Dash::Dashed, Dash::DashDot, Dash::Dotted] {
        let fig = line_figure(d, w);
        let svg = render_svg(&fig).unwrap();
        let (array, _) = d.array(w);
        let array = array.unwrap();
        let want = array
            .iter()
            .map(|v| elastocap_plot_num(*v))
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            svg.contains(&format!("stroke-dasharray=\"{want}\"")),
            "{d:?}: {want}"
        );
        let on = dark_runs(&render_png(&fig, dpi).unwrap());
        assert!(on.len() > 5, "{d:?}: {on:?}");
        let inner = &on[1..on.len() - 1];
        let px = |pt: f64| pt * dpi / 72.0;
        match d {
            Dash::Dashed => assert!(
                inner
                    .iter()
                    .all(|&v| (v as f64 - px(array[0])).abs() <= 2.0),
                "{inner:?} vs {}",
                px(array[0])
            ),
            Dash::DashDot => {
                let long = inner
                    .iter()
                    .filter(|&&v| (v as f64 - px(array[0])).abs() <= 2.0)
                    .count();
                assert!(
                    long >= inner.len() / 2 - 1 && long < inner.len(),
                    "{inner:?}"
                );
            }
            _ => assert!(
                inner.iter().all(|&v| (v as f64) < px(1.5)),
                "dots: {inner:?}"
            ),
        }
    }
    let solid = dark_runs(&render_png(&line_figure(Dash::Solid, w), dpi).unwrap());
    assert_eq!(solid.len(), 0, "one unbroken run: {solid:?}");
}

/// The SVG writer's number format (two decimals, no trailing zeros).
fn elastocap_plot_num(v: f64) -> String {
    let s = format!("{:.2}", (v * 100.0).round() / 100.0);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[test]
fn hostile_data_never_panics() {
    let out = OutDir::new("hostile");
    let mut ax = Axes::new("x_", "^");
    ax.curves.push(Curve::new(
        "huge",
        vec![
            [0.0, 0.0],
            [1e300, -1e300],
            [f64::MIN_POSITIVE, 1e-310],
            [1.0, 1.0],
        ],
    ));
    ax.curves.push(Curve::new("same", vec![[0.5, 0.5]; 50]));
    ax.curves
        .push(Curve::new("nan", vec![[f64::NAN, f64::NAN]; 3]));
    ax.curves.push(Curve::new("empty", vec![]));
    ax.curves.push(
        Curve::new("odd style", vec![[0.0, 1.0], [1.0, 0.0]]).with_style(Style {
            width: f64::NAN,
            marker: Some(Marker {
                size: f64::INFINITY,
                every_pt: f64::NAN,
                ..Marker::default()
            }),
            ..Style::default()
        }),
    );
    ax.ref_lines.push(RefLine::horizontal(f64::NAN, "nan"));
    ax.ref_lines.push(RefLine::vertical(1e300, "far"));
    ax.annotations
        .push(Annotation::new([f64::NAN, 0.0], "nowhere"));
    ax.annotations
        .push(Annotation::new([0.5, 0.5], "").offset(f64::NAN, f64::INFINITY));
    ax.annotations.push(Annotation::new([0.5, 0.5], "auto"));
    ax.panel_label = Some("_{unclosed ^ \\ $".into());
    let fig = Figure::single(ax.clone());
    for ext in ["png", "svg", "pdf"] {
        render(&fig, &out.file(&format!("hostile.{ext}"))).unwrap();
    }
    // Degenerate ranges are widened, not divided by.
    let mut flat = Axes::new("x", "y");
    flat.curves
        .push(Curve::new("", vec![[2.0, 3.0], [2.0, 3.0]]));
    render_png(&Figure::single(flat.clone()), 100.0).unwrap();
    flat.log_x = true;
    flat.log_y = true;
    render_svg(&Figure::single(flat)).unwrap();
    // Bad explicit ranges, bad insets and absurd sizes are errors.
    let mut bad = ax.clone();
    bad.x_range = Some([1.0, 1.0]);
    assert!(matches!(
        render_svg(&Figure::single(bad)),
        Err(PlotError::InvalidFigure(_))
    ));
    let mut bad = ax.clone();
    bad.y_range = Some([f64::NAN, 1.0]);
    assert!(matches!(
        render_svg(&Figure::single(bad)),
        Err(PlotError::InvalidFigure(_))
    ));
    let mut bad = ax.clone();
    bad.inset = Some(Inset {
        axes: Box::new(Axes::default()),
        rect: [0.5, 0.5, 0.2, 0.9],
    });
    assert!(matches!(
        render_svg(&Figure::single(bad)),
        Err(PlotError::InvalidFigure(_))
    ));
    let mut bad = ax.clone();
    bad.inset = Some(Inset {
        axes: Box::new(Axes::default()),
        rect: [0.5, 0.5, 0.9, 0.9],
    });
    assert!(matches!(
        render_svg(&Figure::single(bad)),
        Err(PlotError::EmptyData(_))
    ));
    for w in [0.0, f64::NAN, 1000.0] {
        let f = Figure {
            width_cm: w,
            ..Figure::single(ax.clone())
        };
        assert!(
            matches!(render_svg(&f), Err(PlotError::InvalidFigure(_))),
            "{w}"
        );
    }
    for pt in [f64::NAN, 400.0, 1.0] {
        let f = Figure {
            font_pt: pt,
            ..Figure::single(ax.clone())
        };
        assert!(
            matches!(render_svg(&f), Err(PlotError::InvalidFigure(_))),
            "{pt}"
        );
    }
    let f = Figure::single(ax);
    for dpi in [0.0, f64::NAN, 1e6] {
        assert!(
            matches!(render_png(&f, dpi), Err(PlotError::InvalidFigure(_))),
            "{dpi}"
        );
    }
}
