//! Rendered dash patterns have the right on/off lengths, and hostile data
//! never panics.

mod common;

use common::OutDir;
use elastocap_plot::check::{decode_png, RgbImage};
use elastocap_plot::{
    dash, render, render_png, render_svg, Annotation, Axes, Curve, Dash, Figure, Inset,
    LegendPosition, Marker, PlotError, RefLine, Style,
};

/// A figure with one horizontal line of the given pattern across y = 0.5.
fn line_figure(d: Dash, width: f64) -> Figure {
    let mut ax = Axes::new("", "");
    // 300 points: the pattern must run across the data points.
    let pts = (0..300).map(|i| [i as f64 / 299.0, 0.5]).collect();
    ax.curves
        .push(Curve::new("", pts).with_style(Style::line(d, 0.0, width)));
    ax.x_range = Some([0.0, 1.0]);
    ax.y_range = Some([0.0, 1.0]);
    ax.legend = LegendPosition::None;
    Figure {
        size_px: [600, 300],
        ..Figure::single(ax)
    }
}

/// Lengths of the dark and light runs along the darkest row near the middle.
fn runs(img: &RgbImage) -> (Vec<usize>, Vec<usize>) {
    let dark = |x: u32, y: u32| img.pixel(x, y)[0] < 128;
    let y = (img.height / 4..img.height * 3 / 4)
        .max_by_key(|&y| (0..img.width).filter(|&x| dark(x, y)).count())
        .unwrap();
    let (mut on, mut off) = (Vec::new(), Vec::new());
    let (x0, x1) = (img.width / 5, img.width * 4 / 5);
    let mut cur = dark(x0, y);
    let mut n = 0;
    for x in x0..x1 {
        if dark(x, y) == cur {
            n += 1;
        } else {
            if cur {
                on.push(n)
            } else {
                off.push(n)
            }
            cur = !cur;
            n = 1;
        }
    }
    (on, off)
}

fn close(values: &[usize], want: f64, tol: f64) -> bool {
    values.iter().all(|&v| (v as f64 - want).abs() <= tol)
}

#[test]
fn rendered_dashes_have_the_pattern_lengths() {
    let w = 2.0;
    for d in [Dash::Dashed, Dash::DashDot] {
        let img = decode_png(&render_png(&line_figure(d, w)).unwrap()).unwrap();
        let (on, off) = runs(&img);
        let p = dash::pattern(d, w);
        assert!(on.len() > 10, "{d:?}: {on:?}");
        let inner_on = &on[1..on.len() - 1];
        let inner_off = &off[1..off.len() - 1];
        match d {
            Dash::Dashed => {
                assert!(
                    close(inner_on, p[0], 1.5),
                    "{d:?} on {inner_on:?} vs {}",
                    p[0]
                );
                assert!(
                    close(inner_off, p[1], 1.5),
                    "{d:?} off {inner_off:?} vs {}",
                    p[1]
                );
            }
            _ => {
                // Long dashes and dots alternate.
                let long = inner_on
                    .iter()
                    .filter(|&&v| (v as f64 - p[0]).abs() <= 1.5)
                    .count();
                let short = inner_on
                    .iter()
                    .filter(|&&v| (v as f64 - p[2]).abs() <= 1.5)
                    .count();
                assert!(long + short == inner_on.len(), "{inner_on:?} vs {p:?}");
                assert!(long.abs_diff(short) <= 1, "{inner_on:?}");
                assert!(close(inner_off, p[1], 1.5), "{inner_off:?} vs {p:?}");
            }
        }
    }
    // Solid: one unbroken run (the first and last runs above are cut by
    // the sampled stretch, hence the inner slices).
    let img = decode_png(&render_png(&line_figure(Dash::Solid, w)).unwrap()).unwrap();
    let (on, off) = runs(&img);
    assert_eq!((on.len(), off.len()), (0, 0), "{on:?} {off:?}");
    // Dotted: many short dots.
    let img = decode_png(&render_png(&line_figure(Dash::Dotted, w)).unwrap()).unwrap();
    let (on, _) = runs(&img);
    assert!(on.len() > 40 && on.iter().all(|&v| v <= 4), "{on:?}");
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
                every_px: f64::NAN,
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
    ax.annotations
        .push(Annotation::new([0.5, 0.5], "auto").auto_placed());
    ax.title = "_{unclosed ^ \\".into();
    let fig = Figure::single(ax.clone());
    for ext in ["png", "svg"] {
        render(&fig, &out.file(&format!("hostile.{ext}"))).unwrap();
    }
    // Degenerate ranges are widened, not divided by.
    let mut flat = Axes::new("x", "y");
    flat.curves
        .push(Curve::new("", vec![[2.0, 3.0], [2.0, 3.0]]));
    render_png(&Figure::single(flat.clone())).unwrap();
    flat.log_x = true;
    flat.log_y = true;
    render_svg(&Figure::single(flat)).unwrap();
    // Bad explicit ranges, bad insets and absurd sizes are errors.
    let mut bad = ax.clone();
    bad.x_range = Some([1.0, 1.0]);
    assert!(matches!(
        render_png(&Figure::single(bad)),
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
        render_png(&Figure::single(bad)),
        Err(PlotError::InvalidFigure(_))
    ));
    let mut bad = ax.clone();
    bad.inset = Some(Inset {
        axes: Box::new(Axes::default()),
        rect: [0.5, 0.5, 0.9, 0.9],
    });
    assert!(matches!(
        render_png(&Figure::single(bad)),
        Err(PlotError::EmptyData(_))
    ));
    for size in [[0, 100], [100_000, 10], [10_000, 10_000]] {
        let f = Figure {
            size_px: size,
            ..Figure::single(ax.clone())
        };
        assert!(
            matches!(render_png(&f), Err(PlotError::InvalidFigure(_))),
            "{size:?}"
        );
    }
    let f = Figure {
        font_px: f64::NAN,
        ..Figure::single(ax.clone())
    };
    assert!(matches!(render_svg(&f), Err(PlotError::InvalidFigure(_))));
    let f = Figure {
        font_px: 400.0,
        ..Figure::single(ax)
    };
    assert!(matches!(render_png(&f), Err(PlotError::InvalidFigure(_))));
}
