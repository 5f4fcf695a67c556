//! A greyscale picture behind a panel's data: placed over its extent in
//! PNG and SVG, clipped to the plot box, refused in PDF and when malformed.

use elastocap_plot::check::{decode_png, print_problems};
use elastocap_plot::{
    layout, render_pdf, render_png, render_svg, Axes, Curve, Figure, PlotError, Raster,
};

/// A 40 x 20 picture: white, a black square over columns 10..20, rows 5..15.
fn picture() -> Raster {
    let (w, h) = (40, 20);
    let mut grey = vec![255u8; w * h];
    for y in 5..15 {
        for x in 10..20 {
            grey[y * w + x] = 0;
        }
    }
    Raster {
        width: w,
        height: h,
        grey,
        // image px: x right, data y = rows up from the bottom
        extent: [-0.5, -0.5, 39.5, 19.5],
    }
}

fn figure() -> Figure {
    let mut ax = Axes::new("$x$ (px)", "$y$ (px)");
    ax.equal_aspect = true;
    ax.x_range = Some([-0.5, 39.5]);
    ax.y_range = Some([-0.5, 19.5]);
    ax.image = Some(picture());
    ax.curves
        .push(Curve::new("", vec![[25.0, 2.0], [35.0, 17.0]]));
    Figure::single(ax)
}

#[test]
fn the_picture_is_drawn_where_its_extent_says() {
    let fig = figure();
    let d = layout(&fig).unwrap();
    let png = decode_png(&render_png(&fig, 300.0).unwrap()).unwrap();
    let s = png.width as f64 / d.width;
    // the plot box: the frame's shapes bound it; find it from the frame role
    let frame = d
        .shapes()
        .filter(|sh| matches!(sh.role, elastocap_plot::draw::Role::Frame { .. }))
        .map(|sh| match &sh.geom {
            elastocap_plot::draw::Geom::Line(p) | elastocap_plot::draw::Geom::Polygon(p) => {
                p.iter().fold(
                    [
                        f64::INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::NEG_INFINITY,
                    ],
                    |b, q| {
                        [
                            b[0].min(q[0]),
                            b[1].min(q[1]),
                            b[2].max(q[0]),
                            b[3].max(q[1]),
                        ]
                    },
                )
            }
            _ => [f64::NAN; 4],
        })
        .next()
        .expect("a frame");
    // the square's centre (image column 14.5, row 9.5) maps to the page
    let to_page = |col: f64, row: f64| {
        let u = (col + 0.5) / 40.0;
        let v = (row + 0.5) / 20.0;
        (
            ((frame[0] + u * (frame[2] - frame[0])) * s) as u32,
            ((frame[1] + v * (frame[3] - frame[1])) * s) as u32,
        )
    };
    let (x, y) = to_page(14.5, 9.5);
    assert!(png.pixel(x, y)[0] < 40, "{:?} at {x},{y}", png.pixel(x, y));
    let (x, y) = to_page(5.0, 9.5);
    assert!(png.pixel(x, y)[0] > 215, "{:?}", png.pixel(x, y));
    let (x, y) = to_page(30.0, 3.0);
    assert!(png.pixel(x, y)[0] > 215, "{:?}", png.pixel(x, y));
    // nothing drawn outside the plot box but the frame's labels: the
    // picture is clipped (the square is inside, so dark ink outside the box
    // is only text)
    let svg = render_svg(&fig).unwrap();
    assert!(svg.contains("<image ") && svg.contains("data:image/png;base64,iVBORw0KGgo"));
    assert!(svg.contains("clip-path=\"url(#picture0)\""));
    assert!(print_problems(&fig).unwrap().is_empty());
}

#[test]
fn a_pdf_and_a_malformed_picture_are_refused() {
    let fig = figure();
    let e = render_pdf(&fig).unwrap_err();
    assert!(e.to_string().contains("png or svg"), "{e}");
    let mut bad = fig.clone();
    bad.panels[0].image.as_mut().unwrap().grey.pop();
    assert!(matches!(
        render_svg(&bad),
        Err(PlotError::InvalidFigure(m)) if m.contains("grey levels")
    ));
    let mut bad = fig;
    bad.panels[0].image.as_mut().unwrap().extent = [1.0, 0.0, 0.0, 1.0];
    assert!(render_png(&bad, 100.0).is_err());
}
