//! A [`Figure`] laid out at its printed size and written as SVG (physical
//! size, real text), PDF (vector, fonts embedded) or PNG (at a given DPI).
//! All three come from one drawing: the SVG is written from it, and usvg's
//! tree of that SVG is rasterised by resvg or converted by svg2pdf.

use std::path::Path;

use resvg::tiny_skia;
use resvg::usvg;

use crate::draw::Drawing;
use crate::legend::{self, Entry, Geometry};
use crate::model::{Figure, LegendPosition};
use crate::panel::{self, Setup, Sizes};
use crate::room::Room;
use crate::text::Layout;
use crate::{font, svg, PlotError};

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Portable Network Graphics at a DPI, anti-aliased, with its physical size.
    Png,
    /// Scalable Vector Graphics, physical size, text as `<text>` elements.
    Svg,
    /// PDF, vector, with the fonts embedded (subset).
    Pdf,
}

impl Format {
    /// Every format, in the order `all` lists them.
    pub const ALL: [Format; 3] = [Format::Png, Format::Svg, Format::Pdf];

    /// The format named `png`, `svg` or `pdf` (any case).
    pub fn from_name(name: &str) -> Result<Format, PlotError> {
        match name.trim().to_ascii_lowercase().as_str() {
            "png" => Ok(Format::Png),
            "svg" => Ok(Format::Svg),
            "pdf" => Ok(Format::Pdf),
            other => Err(PlotError::UnknownExtension(other.to_string())),
        }
    }

    /// The format named by a path's extension.
    pub fn from_path(path: &Path) -> Result<Format, PlotError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        Format::from_name(&ext)
    }

    /// A comma-separated list of formats (`png,svg`, `all`), each once, in order.
    pub fn list(text: &str) -> Result<Vec<Format>, PlotError> {
        let mut out = Vec::new();
        for part in text.split(',') {
            let part = part.trim();
            let add: Vec<Format> = match part.to_ascii_lowercase().as_str() {
                "all" => Format::ALL.to_vec(),
                // the old name for png and svg
                "both" => vec![Format::Png, Format::Svg],
                _ => vec![Format::from_name(part)?],
            };
            for f in add {
                if !out.contains(&f) {
                    out.push(f);
                }
            }
        }
        if out.is_empty() {
            return Err(PlotError::UnknownExtension(String::new()));
        }
        Ok(out)
    }

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
            Format::Pdf => "pdf",
        }
    }
}

/// The default PNG resolution (dots per inch at the printed size).
pub const DEFAULT_DPI: f64 = 600.0;
/// Accepted ranges of the figure's width (cm), font size (pt) and PNG DPI.
pub const WIDTH_CM_RANGE: (f64, f64) = (3.0, 60.0);
/// Font sizes, points.
pub const FONT_PT_RANGE: (f64, f64) = (5.0, 24.0);
/// PNG resolutions, dots per inch.
pub const DPI_RANGE: (f64, f64) = (50.0, 2400.0);
/// Largest PNG, pixels.
const MAX_AREA: f64 = 120e6;

const PT_PER_CM: f64 = 72.0 / 2.54;

fn validate(fig: &Figure) -> Result<(), PlotError> {
    if fig.panels.is_empty() {
        return Err(PlotError::EmptyData("the figure has no panels".into()));
    }
    let (a, b) = WIDTH_CM_RANGE;
    if !(fig.width_cm.is_finite() && (a..=b).contains(&fig.width_cm)) {
        return Err(PlotError::InvalidFigure(format!(
            "width_cm {} must be from {a} to {b} cm",
            fig.width_cm
        )));
    }
    if let Some(h) = fig.height_cm {
        if !(h.is_finite() && (a..=b * 2.0).contains(&h)) {
            return Err(PlotError::InvalidFigure(format!(
                "height_cm {h} must be from {a} to {} cm",
                b * 2.0
            )));
        }
    }
    let (a, b) = FONT_PT_RANGE;
    if !(fig.font_pt.is_finite() && (a..=b).contains(&fig.font_pt)) {
        return Err(PlotError::InvalidFigure(format!(
            "font_pt {} must be from {a} to {b} pt",
            fig.font_pt
        )));
    }
    for (i, ax) in fig.panels.iter().enumerate() {
        if let Some(r) = &ax.image {
            let [x0, y0, x1, y1] = r.extent;
            if r.width == 0
                || r.height == 0
                || r.grey.len() != r.width * r.height
                || r.width.max(r.height) > MAX_RASTER_SIDE
                || !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite())
                || !(x0 < x1 && y0 < y1)
            {
                return Err(PlotError::InvalidFigure(format!(
                    "panel {i}: the image must have width * height grey levels ({} x {} given, {} levels), \
                     sides of at most {MAX_RASTER_SIDE} px and a finite extent with x0 < x1, y0 < y1",
                    r.width,
                    r.height,
                    r.grey.len()
                )));
            }
        }
    }
    if fig.rows == 0 || fig.cols == 0 || fig.rows * fig.cols < fig.panels.len() {
        return Err(PlotError::InvalidFigure(format!(
            "a {} x {} grid cannot hold {} panels",
            fig.rows,
            fig.cols,
            fig.panels.len()
        )));
    }
    Ok(())
}

/// The panel label of panel `i`: its own, or "(a)", "(b)", … when the
/// figure labels panels and has several.
fn panel_label(fig: &Figure, i: usize) -> Option<String> {
    match &fig.panels[i].panel_label {
        Some(l) if l.trim().is_empty() => None,
        Some(l) => Some(l.clone()),
        None if fig.panel_labels && fig.panels.len() > 1 => {
            let letter = (b'a' + (i % 26) as u8) as char;
            Some(format!("({letter})"))
        }
        None => None,
    }
}

/// The least width, in ems of the lettering, a panel needs to be read at
/// print size: more with an inset or many labelled reference lines.
fn min_cell_ems(ax: &crate::Axes) -> f64 {
    let labelled = ax
        .ref_lines
        .iter()
        .filter(|r| !r.label.trim().is_empty())
        .count();
    if ax.inset.is_some() || labelled >= 4 {
        22.0
    } else {
        15.0
    }
}

/// `fig` with its grid re-flowed to fewer columns (more rows, same order)
/// when its panels would be too narrow at the printed width (a row of
/// panels at a column's width stacks).
fn reflowed(fig: &Figure) -> Figure {
    let width = fig.width_cm * PT_PER_CM;
    let need = fig.panels.iter().map(min_cell_ems).fold(0.0, f64::max) * fig.font_pt;
    let fit = ((width / need).floor() as usize).max(1);
    if fit >= fig.cols {
        return fig.clone();
    }
    let cols = fit;
    let rows = fig.panels.len().div_ceil(cols).max(1);
    Figure {
        rows,
        cols,
        ..fig.clone()
    }
}

/// Lays `fig` out at its printed size: the drawing every writer and check uses.
pub fn layout(fig: &Figure) -> Result<Drawing, PlotError> {
    validate(fig)?;
    let fig = &reflowed(fig);
    let width = fig.width_cm * PT_PER_CM;
    let sizes = Sizes {
        font: fig.font_pt,
        small: 0.9 * fig.font_pt,
        color: fig.color,
    };
    // the shared key, above the panels
    let key: Vec<Entry> = fig
        .legend
        .iter()
        .filter(|c| !c.label.trim().is_empty())
        .map(|c| Entry {
            label: Layout::new(&c.label, sizes.small),
            style: c.style.clone(),
        })
        .collect();
    let key_geom = (!key.is_empty()).then(|| Geometry::fitting(&key, sizes.small, width - 2.0, 6));
    let top = key_geom.as_ref().map_or(0.0, |g| g.size[1] + 3.0);
    let cw = width / fig.cols as f64;
    let labels: Vec<Option<String>> = (0..fig.panels.len()).map(|i| panel_label(fig, i)).collect();
    let setup = |i: usize, outside: bool| Setup {
        sizes,
        panel_label: labels[i].as_deref(),
        legend_outside: outside,
        what: format!("panel {i}"),
    };
    let mut outside: Vec<bool> = fig
        .panels
        .iter()
        .map(|a| a.legend == LegendPosition::Outside)
        .collect();
    let mut heights = vec![0.0; fig.rows];
    // row heights, then a trial drawing: a legend without room inside goes out
    for _round in 0..2 {
        heights = match fig.height_cm {
            Some(h) => vec![((h * PT_PER_CM - top) / fig.rows as f64).max(1.0); fig.rows],
            None => {
                let mut hs = vec![0.0f64; fig.rows];
                for (i, ax) in fig.panels.iter().enumerate() {
                    let h = panel::needed_height(ax, cw, &setup(i, outside[i]))?;
                    hs[i / fig.cols] = hs[i / fig.cols].max(h);
                }
                hs
            }
        };
        let mut changed = false;
        let total: f64 = top + heights.iter().sum::<f64>();
        let mut trial = Drawing {
            width,
            height: total,
            ..Drawing::default()
        };
        let mut room = Room::new(width, total);
        let mut next = fig.panels.len();
        for (i, ax) in fig.panels.iter().enumerate() {
            if outside[i] {
                continue;
            }
            let cell = cell_of(fig, i, cw, top, &heights);
            if !panel::draw(
                &mut trial,
                &mut room,
                ax,
                cell,
                &setup(i, false),
                i,
                &mut next,
            )? {
                outside[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let height: f64 = top + heights.iter().sum::<f64>();
    let mut d = Drawing {
        width,
        height,
        width_cm: fig.width_cm,
        ..Drawing::default()
    };
    let mut room = Room::new(width, height);
    if let (Some(g), false) = (&key_geom, key.is_empty()) {
        let at = [((width - g.size[0]) / 2.0).max(0.5), 0.5];
        legend::draw(&mut d, g, &key, at, sizes.color, None);
    }
    let mut next = fig.panels.len();
    for (i, ax) in fig.panels.iter().enumerate() {
        let cell = cell_of(fig, i, cw, top, &heights);
        panel::draw(
            &mut d,
            &mut room,
            ax,
            cell,
            &setup(i, outside[i]),
            i,
            &mut next,
        )?;
    }
    Ok(d)
}

fn cell_of(fig: &Figure, i: usize, cw: f64, top: f64, heights: &[f64]) -> [f64; 4] {
    let (r, c) = (i / fig.cols, i % fig.cols);
    let y0 = top + heights[..r].iter().sum::<f64>();
    [c as f64 * cw, y0, (c + 1) as f64 * cw, y0 + heights[r]]
}

/// The longest side of a panel's [`crate::Raster`], px.
pub const MAX_RASTER_SIDE: usize = 8192;

/// Renders `fig` as an SVG document (a panel's picture embedded as PNG).
pub fn render_svg(fig: &Figure) -> Result<String, PlotError> {
    Ok(svg::write(&layout(fig)?, true))
}

/// usvg's tree of an SVG written here, with the bundled fonts.
fn tree(svg: &str) -> Result<usvg::Tree, PlotError> {
    let opts = usvg::Options {
        dpi: 72.0,
        font_family: font::FAMILY.to_string(),
        fontdb: font::database(),
        ..usvg::Options::default()
    };
    usvg::Tree::from_str(svg, &opts).map_err(|e| PlotError::Backend(e.to_string()))
}

/// Renders `fig` as PDF file contents (vector, fonts embedded).
pub fn render_pdf(fig: &Figure) -> Result<Vec<u8>, PlotError> {
    if fig.panels.iter().any(|a| a.image.is_some()) {
        return Err(PlotError::InvalidFigure(
            "a figure with a picture (a photograph) cannot be written as PDF here (the PDF \
             converter is built without raster images): write it as png or svg"
                .into(),
        ));
    }
    let t = tree(&render_svg(fig)?)?;
    svg2pdf::to_pdf(
        &t,
        svg2pdf::ConversionOptions::default(),
        svg2pdf::PageOptions::default(),
    )
    .map_err(|e| PlotError::Backend(format!("PDF conversion: {e}")))
}

/// Renders `fig` as PNG file contents at `dpi` dots per inch of its printed size.
pub fn render_png(fig: &Figure, dpi: f64) -> Result<Vec<u8>, PlotError> {
    let (a, b) = DPI_RANGE;
    if !(dpi.is_finite() && (a..=b).contains(&dpi)) {
        return Err(PlotError::InvalidFigure(format!(
            "dpi {dpi} must be from {a} to {b}"
        )));
    }
    let d = layout(fig)?;
    // pictures are composited here, under the rest (resvg is built without
    // raster images): the SVG for the raster has no background and no pictures
    let t = tree(&svg::write(&d, false))?;
    let scale = dpi / 72.0;
    let (w, h) = ((d.width * scale).round(), (d.height * scale).round());
    if w * h > MAX_AREA {
        return Err(PlotError::InvalidFigure(format!(
            "a {w} x {h} pixel image is too large: lower the dpi"
        )));
    }
    let (w, h) = (w.max(1.0) as u32, h.max(1.0) as u32);
    let mut pixmap = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| PlotError::Backend(format!("cannot allocate {w} x {h} pixels")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let sx = w as f32 / t.size().width();
    let sy = h as f32 / t.size().height();
    for pic in d.pictures() {
        composite(&mut pixmap, pic, sx, sy)?;
    }
    resvg::render(
        &t,
        tiny_skia::Transform::from_scale(sx, sy),
        &mut pixmap.as_mut(),
    );
    // opaque on white: premultiplied RGBA is plain RGB
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    encode_png(&rgb, w, h, dpi)
}

/// Draws a picture into `pixmap` (page points scaled by `sx`, `sy`),
/// clipped to its plot box, pixels interpolated bilinearly.
fn composite(
    pixmap: &mut tiny_skia::Pixmap,
    pic: &crate::draw::Picture,
    sx: f32,
    sy: f32,
) -> Result<(), PlotError> {
    let r = &pic.raster;
    let (w, h) = (r.width as u32, r.height as u32);
    let mut src = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| PlotError::Backend(format!("cannot allocate {w} x {h} pixels")))?;
    for (px, &g) in src.data_mut().chunks_exact_mut(4).zip(&r.grey) {
        px.copy_from_slice(&[g, g, g, 255]);
    }
    let [x0, y0, x1, y1] = pic.rect;
    let clip = pic.clip;
    let transform = tiny_skia::Transform::from_row(
        ((x1 - x0) / r.width as f64) as f32 * sx,
        0.0,
        0.0,
        ((y1 - y0) / r.height as f64) as f32 * sy,
        x0 as f32 * sx,
        y0 as f32 * sy,
    );
    let mut mask = tiny_skia::Mask::new(pixmap.width(), pixmap.height())
        .ok_or_else(|| PlotError::Backend("cannot allocate the clip mask".into()))?;
    if let Some(rect) = tiny_skia::Rect::from_ltrb(
        clip[0] as f32 * sx,
        clip[1] as f32 * sy,
        clip[2] as f32 * sx,
        clip[3] as f32 * sy,
    ) {
        let path = tiny_skia::PathBuilder::from_rect(rect);
        mask.fill_path(
            &path,
            tiny_skia::FillRule::Winding,
            true,
            tiny_skia::Transform::identity(),
        );
    }
    let paint = tiny_skia::PixmapPaint {
        quality: tiny_skia::FilterQuality::Bilinear,
        ..tiny_skia::PixmapPaint::default()
    };
    pixmap.draw_pixmap(0, 0, src.as_ref(), &paint, transform, Some(&mask));
    Ok(())
}

fn encode_png(rgb: &[u8], w: u32, h: u32, dpi: f64) -> Result<Vec<u8>, PlotError> {
    let png_err = |e: png::EncodingError| PlotError::Png(e.to_string());
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let ppm = (dpi / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions {
            xppu: ppm,
            yppu: ppm,
            unit: png::Unit::Meter,
        }));
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(rgb).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
    }
    Ok(out)
}

/// Renders `fig` to `path` in `format` (PNG at `dpi`).
pub fn render_as(fig: &Figure, path: &Path, format: Format, dpi: f64) -> Result<(), PlotError> {
    let bytes = match format {
        Format::Png => render_png(fig, dpi)?,
        Format::Svg => render_svg(fig)?.into_bytes(),
        Format::Pdf => render_pdf(fig)?,
    };
    std::fs::write(path, bytes).map_err(|e| PlotError::io(path, e))
}

/// Renders `fig` to `path`; the extension (`.png`, `.svg`, `.pdf`) picks the
/// format, PNGs at [`DEFAULT_DPI`].
pub fn render(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    render_as(fig, path, Format::from_path(path)?, DEFAULT_DPI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_from_names_lists_and_extensions() {
        assert_eq!(
            Format::from_path(Path::new("a/b.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(Format::from_path(Path::new("b.pdf")).unwrap(), Format::Pdf);
        assert!(matches!(
            Format::from_path(Path::new("b.jpg")),
            Err(PlotError::UnknownExtension(e)) if e == "jpg"
        ));
        assert!(Format::from_path(Path::new("noext")).is_err());
        assert_eq!(
            Format::list("svg, pdf").unwrap(),
            [Format::Svg, Format::Pdf]
        );
        assert_eq!(Format::list("all").unwrap(), Format::ALL);
        assert_eq!(Format::list("png,png").unwrap(), [Format::Png]);
        assert!(Format::list("png,eps").is_err());
    }
}
