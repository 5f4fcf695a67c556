//! Rendering a [`Figure`] to PNG or SVG.

use std::path::Path;

use plotters::prelude::{BitMapBackend, IntoDrawingArea, SVGBackend};

use crate::canvas::{Canvas, Surface};
use crate::model::Figure;
use crate::{font, panel, PlotError};

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Portable Network Graphics, 8-bit RGB, anti-aliased.
    Png,
    /// Scalable Vector Graphics, text as `<text>` elements.
    Svg,
}

impl Format {
    /// The format named by a path's extension (`png` or `svg`, any case).
    pub fn from_path(path: &Path) -> Result<Format, PlotError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "png" => Ok(Format::Png),
            "svg" => Ok(Format::Svg),
            _ => Err(PlotError::UnknownExtension(ext)),
        }
    }
}

/// Largest accepted image side, and area, in pixels.
const MAX_SIDE: u32 = 16_384;
const MAX_AREA: u64 = 50_000_000;
/// SVG coordinates are written this many times finer than the nominal size
/// (plotters rounds them to integers); the `viewBox` scales them back.
const SVG_SCALE: u32 = 4;

/// Renders `figure` to `path`; the extension (`.png` or `.svg`) picks the format.
pub fn render(figure: &Figure, path: &Path) -> Result<(), PlotError> {
    let bytes = match Format::from_path(path)? {
        Format::Png => render_png(figure)?,
        Format::Svg => render_svg(figure)?.into_bytes(),
    };
    std::fs::write(path, bytes).map_err(|e| PlotError::io(path, e))
}

fn validate(figure: &Figure) -> Result<(), PlotError> {
    let [w, h] = figure.size_px;
    if figure.panels.is_empty() {
        return Err(PlotError::EmptyData("the figure has no panels".into()));
    }
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE || u64::from(w) * u64::from(h) > MAX_AREA {
        return Err(PlotError::InvalidFigure(format!(
            "size_px {w} x {h}: each side must be 1..={MAX_SIDE}, the area at most {MAX_AREA} pixels"
        )));
    }
    if figure.rows == 0 || figure.cols == 0 || figure.rows * figure.cols < figure.panels.len() {
        return Err(PlotError::InvalidFigure(format!(
            "a {} x {} grid cannot hold {} panels",
            figure.rows,
            figure.cols,
            figure.panels.len()
        )));
    }
    if !(figure.font_px.is_finite() && figure.font_px > 0.0) {
        return Err(PlotError::InvalidFigure(format!(
            "font_px {} must be positive",
            figure.font_px
        )));
    }
    Ok(())
}

impl Figure {
    /// Sets the image height so that panels with
    /// [`equal_aspect`](crate::Axes::equal_aspect) fill their cells exactly,
    /// instead of leaving blank bands (all cells share one height: the
    /// largest any such panel needs). The width is kept; figures without
    /// equal-aspect panels are left alone.
    pub fn fit_height(&mut self) -> Result<(), PlotError> {
        validate(self)?;
        let cw = f64::from(self.size_px[0]) / self.cols as f64;
        let ch = f64::from(self.size_px[1]) / self.rows as f64;
        let mut needed: Option<f64> = None;
        for (i, ax) in self.panels.iter().enumerate() {
            if let Some(h) = panel::fitted_height(ax, cw, ch, self.font_px, &format!("panel {i}"))?
            {
                needed = Some(needed.map_or(h, |n: f64| n.max(h)));
            }
        }
        if let Some(h) = needed {
            let total = (h * self.rows as f64)
                .ceil()
                .clamp(1.0, f64::from(MAX_SIDE));
            self.size_px[1] = total as u32;
        }
        Ok(())
    }
}

/// Draws every panel into its grid cell.
fn draw_figure<DB: plotters::prelude::DrawingBackend>(
    cv: &Canvas<DB>,
    figure: &Figure,
) -> Result<(), PlotError> {
    cv.fill([255; 3])?;
    let [w, h] = figure.size_px.map(f64::from);
    let (cw, ch) = (w / figure.cols as f64, h / figure.rows as f64);
    for (i, ax) in figure.panels.iter().enumerate() {
        let (r, c) = ((i / figure.cols) as f64, (i % figure.cols) as f64);
        let cell = [c * cw, r * ch, (c + 1.0) * cw, (r + 1.0) * ch];
        panel::draw(cv, ax, cell, figure.font_px, &format!("panel {i}"), false)?;
    }
    cv.present()
}

/// Backend pixels per image pixel for a bitmap of `w x h` (anti-aliasing by
/// supersampling, less of it for very large images).
fn supersampling(w: u32, h: u32) -> u32 {
    match u64::from(w) * u64::from(h) {
        0..=4_000_000 => 3,
        4_000_001..=12_000_000 => 2,
        _ => 1,
    }
}

/// Renders `figure` as PNG file contents.
pub fn render_png(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    validate(figure)?;
    font::register_with_plotters()?;
    let [w, h] = figure.size_px;
    let s = supersampling(w, h);
    let (sw, sh) = (w * s, h * s);
    let mut big = vec![255u8; sw as usize * sh as usize * 3];
    {
        let area = BitMapBackend::with_buffer(&mut big, (sw, sh)).into_drawing_area();
        let cv = Canvas::new(area, f64::from(s), Surface::Bitmap);
        draw_figure(&cv, figure)?;
    }
    let small = downsample(&big, sw as usize, sh as usize, s as usize);
    encode_png(&small, w, h)
}

/// Box-filters an RGB image by an integer factor.
fn downsample(rgb: &[u8], w: usize, h: usize, s: usize) -> Vec<u8> {
    if s == 1 {
        return rgb.to_vec();
    }
    let (ow, oh) = (w / s, h / s);
    let mut out = vec![0u8; ow * oh * 3];
    let n = (s * s) as u32;
    for oy in 0..oh {
        for ox in 0..ow {
            let mut acc = [0u32; 3];
            for dy in 0..s {
                let row = (oy * s + dy) * w;
                for dx in 0..s {
                    let i = (row + ox * s + dx) * 3;
                    acc[0] += u32::from(rgb[i]);
                    acc[1] += u32::from(rgb[i + 1]);
                    acc[2] += u32::from(rgb[i + 2]);
                }
            }
            let o = (oy * ow + ox) * 3;
            for k in 0..3 {
                out[o + k] = ((acc[k] + n / 2) / n) as u8;
            }
        }
    }
    out
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let png_err = |e: png::EncodingError| PlotError::Png(e.to_string());
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(rgb).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
    }
    Ok(out)
}

/// Renders `figure` as an SVG document.
pub fn render_svg(figure: &Figure) -> Result<String, PlotError> {
    validate(figure)?;
    font::register_with_plotters()?;
    let [w, h] = figure.size_px;
    let (sw, sh) = (w * SVG_SCALE, h * SVG_SCALE);
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, (sw, sh)).into_drawing_area();
        let cv = Canvas::new(area, f64::from(SVG_SCALE), Surface::Svg);
        draw_figure(&cv, figure)?;
    }
    // Nominal size in the header; round joins for the polylines.
    let header = format!("<svg width=\"{sw}\" height=\"{sh}\"");
    let Some(start) = svg.find(&header) else {
        return Err(PlotError::Backend(
            "unexpected SVG header from plotters".into(),
        ));
    };
    svg.replace_range(
        start..start + header.len(),
        &format!("<svg width=\"{w}\" height=\"{h}\""),
    );
    if let Some(end) = svg[start..].find('>') {
        svg.insert_str(
            start + end + 1,
            "\n<style>polyline { stroke-linejoin: round; }</style>",
        );
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(
            Format::from_path(Path::new("a/b.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(Format::from_path(Path::new("b.svg")).unwrap(), Format::Svg);
        assert!(matches!(
            Format::from_path(Path::new("b.pdf")),
            Err(PlotError::UnknownExtension(e)) if e == "pdf"
        ));
        assert!(matches!(
            Format::from_path(Path::new("noext")),
            Err(PlotError::UnknownExtension(e)) if e.is_empty()
        ));
    }

    #[test]
    fn downsample_averages_blocks() {
        let img = [0u8, 0, 0, 255, 255, 255, 255, 255, 255, 0, 0, 0];
        assert_eq!(downsample(&img, 2, 2, 2), vec![128, 128, 128]);
    }
}
