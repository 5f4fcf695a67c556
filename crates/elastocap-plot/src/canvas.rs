//! A thin drawing surface over a plotters `DrawingArea`: lines, polygons and
//! rich text in floating-point "logical" pixels, scaled to the backend.
//!
//! Bitmaps are drawn supersampled (several backend pixels per logical pixel,
//! averaged down afterwards) and SVG files are written at a finer internal
//! resolution than their nominal size, so plotters' integer coordinates cost
//! no visible precision.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle, FontTransform};

use crate::font;
use crate::text::{HAlign, Layout, VAlign};
use crate::PlotError;

/// What the backend is, which decides how text is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Surface {
    /// Pixels: text rasterised from the bundled font.
    Bitmap,
    /// SVG: text as `<text>` elements.
    Svg,
}

/// An RGB colour.
pub(crate) type Rgb = [u8; 3];

/// Drawing in logical pixels on a plotters drawing area.
pub(crate) struct Canvas<DB: DrawingBackend> {
    area: DrawingArea<DB, Shift>,
    scale: f64,
    surface: Surface,
}

fn backend_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

fn color(c: Rgb) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

impl<DB: DrawingBackend> Canvas<DB> {
    /// Wraps `area`, where one logical pixel is `scale` backend pixels.
    pub fn new(area: DrawingArea<DB, Shift>, scale: f64, surface: Surface) -> Self {
        Canvas {
            area,
            scale,
            surface,
        }
    }

    fn px(&self, p: [f64; 2]) -> (i32, i32) {
        (
            (p[0] * self.scale).round() as i32,
            (p[1] * self.scale).round() as i32,
        )
    }

    /// Backend points of a logical polyline, consecutive duplicates dropped.
    fn path(&self, points: &[[f64; 2]]) -> Vec<(i32, i32)> {
        let mut out: Vec<(i32, i32)> = Vec::with_capacity(points.len());
        for p in points {
            if !(p[0].is_finite() && p[1].is_finite()) {
                continue;
            }
            let q = self.px(*p);
            if out.last() != Some(&q) {
                out.push(q);
            }
        }
        out
    }

    fn stroke(&self, width: f64) -> u32 {
        ((width * self.scale).round() as u32).max(1)
    }

    /// Fills the whole surface.
    pub fn fill(&self, c: Rgb) -> Result<(), PlotError> {
        self.area.fill(&color(c)).map_err(backend_err)
    }

    /// Strokes an open polyline.
    ///
    /// SVG gets one `<polyline>`. Bitmaps get one filled quad per segment and
    /// a disc at every joint that turns: plotters strokes a wide path as a
    /// single polygon filled even-odd, which cancels itself wherever the
    /// outline overlaps (sharp turns, small closed outlines).
    pub fn polyline(&self, points: &[[f64; 2]], c: Rgb, width: f64) -> Result<(), PlotError> {
        if width.is_nan() || width <= 0.0 {
            return Ok(());
        }
        match self.surface {
            Surface::Svg => {
                let path = self.path(points);
                if path.len() < 2 {
                    return Ok(());
                }
                let style = ShapeStyle {
                    color: color(c).to_rgba(),
                    filled: false,
                    stroke_width: self.stroke(width),
                };
                self.area
                    .draw(&PathElement::new(path, style))
                    .map_err(backend_err)
            }
            Surface::Bitmap => self.stroke_bitmap(points, c, width),
        }
    }

    fn stroke_bitmap(&self, points: &[[f64; 2]], c: Rgb, width: f64) -> Result<(), PlotError> {
        let pts: Vec<[f64; 2]> = points
            .iter()
            .copied()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .collect();
        let r = width / 2.0;
        let mut prev_dir: Option<[f64; 2]> = None;
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            if len.is_nan() || len <= 1e-9 {
                continue;
            }
            let d = [dx / len, dy / len];
            let n = [-d[1] * r, d[0] * r];
            let quad = [
                [a[0] + n[0], a[1] + n[1]],
                [b[0] + n[0], b[1] + n[1]],
                [b[0] - n[0], b[1] - n[1]],
                [a[0] - n[0], a[1] - n[1]],
            ];
            self.polygon(&quad, c)?;
            if let Some(p) = prev_dir {
                // Round join where the line turns by more than a few degrees.
                if p[0] * d[0] + p[1] * d[1] < 0.995 {
                    self.disc(a, r, c)?;
                }
            }
            prev_dir = Some(d);
        }
        Ok(())
    }

    /// Fills a disc.
    pub fn disc(&self, c: [f64; 2], r: f64, col: Rgb) -> Result<(), PlotError> {
        let n = ((r * self.scale * 2.0).ceil() as usize).clamp(8, 32);
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect();
        self.polygon(&pts, col)
    }

    /// Fills a polygon.
    pub fn polygon(&self, points: &[[f64; 2]], c: Rgb) -> Result<(), PlotError> {
        let path = self.path(points);
        if path.len() < 3 {
            return Ok(());
        }
        self.area
            .draw(&Polygon::new(path, color(c).filled()))
            .map_err(backend_err)
    }

    /// Fills and/or strokes an axis-aligned rectangle.
    pub fn rect(
        &self,
        r: [f64; 4],
        fill: Option<Rgb>,
        stroke: Option<(Rgb, f64)>,
    ) -> Result<(), PlotError> {
        let corners = [[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]];
        if let Some(f) = fill {
            let (a, b) = (self.px([r[0], r[1]]), self.px([r[2], r[3]]));
            self.area
                .draw(&Rectangle::new([a, b], color(f).filled()))
                .map_err(backend_err)?;
        }
        if let Some((c, w)) = stroke {
            let mut closed = corners.to_vec();
            closed.push(corners[0]);
            closed.push(corners[1]);
            self.polyline(&closed, c, w)?;
        }
        Ok(())
    }

    /// Draws laid-out text. The anchor point `at` is placed per `h`/`v`;
    /// `rotated` turns the text a quarter turn counter-clockwise about the
    /// anchor (reading upwards, as y-axis labels do).
    pub fn text(
        &self,
        layout: &Layout,
        at: [f64; 2],
        h: HAlign,
        v: VAlign,
        rotated: bool,
        c: Rgb,
    ) -> Result<(), PlotError> {
        if layout.is_empty() {
            return Ok(());
        }
        let off = layout.origin_offset(h, v);
        // Text frame (u along the text, w down from it) to screen.
        let to_screen = |u: f64, w: f64| -> [f64; 2] {
            if rotated {
                [at[0] + w, at[1] - u]
            } else {
                [at[0] + u, at[1] + w]
            }
        };
        match self.surface {
            Surface::Bitmap => {
                let s = self.scale;
                let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
                for run in &layout.runs {
                    let (u, w) = (off[0] + run.x, off[1] + run.dy);
                    if rotated {
                        // Rasterise in the text frame about a whole-pixel anchor,
                        // then turn the pixel grid (exact for a quarter turn).
                        let ax = (at[0] * s).round() as i32;
                        let ay = (at[1] * s).round() as i32;
                        font::rasterize(&run.text, run.em * s, u * s, w * s, |x, y, cov| {
                            pixels.push((ax + y, ay - x - 1, cov))
                        });
                    } else {
                        let o = to_screen(u, w);
                        font::rasterize(&run.text, run.em * s, o[0] * s, o[1] * s, |x, y, cov| {
                            pixels.push((x, y, cov))
                        });
                    }
                }
                for (x, y, cov) in pixels {
                    let rgba = RGBAColor(c[0], c[1], c[2], f64::from(cov));
                    self.area.draw_pixel((x, y), &rgba).map_err(backend_err)?;
                }
                Ok(())
            }
            Surface::Svg => {
                for run in &layout.runs {
                    // SVG drops leading spaces: start the run after them instead.
                    let trimmed = run.text.trim_start();
                    if trimmed.is_empty() {
                        continue;
                    }
                    let lead = &run.text[..run.text.len() - trimmed.len()];
                    let u = off[0] + run.x + font::advance(lead, run.em);
                    // plotters' SVG text: font-size = size / 1.24, and a top
                    // anchor puts the baseline 0.76 em below the point.
                    let w = off[1] + run.dy - 0.76 * run.em;
                    let p = self.px(to_screen(u, w));
                    let desc = FontDesc::new(
                        FontFamily::Name(font::FONT_FAMILY),
                        run.em * self.scale * 1.24,
                        FontStyle::Normal,
                    );
                    let rgb = color(c);
                    let mut style = TextStyle::from(desc)
                        .color(&rgb)
                        .pos(Pos::new(HPos::Left, VPos::Top));
                    if rotated {
                        style = style.transform(FontTransform::Rotate270);
                    }
                    self.area
                        .draw(&Text::new(trimmed.to_string(), p, style))
                        .map_err(backend_err)?;
                }
                Ok(())
            }
        }
    }

    /// Flushes the backend.
    pub fn present(&self) -> Result<(), PlotError> {
        self.area.present().map_err(backend_err)
    }
}
