//! The bundled font: DejaVu Sans (Bitstream Vera licence with public-domain
//! DejaVu changes, see `fonts/LICENSE-DejaVu.txt`), compiled into the crate so
//! text renders on a machine with no font library and no fonts installed.
//!
//! The font is registered with plotters (its `ab_glyph` font backend) for
//! plotters' own text, and is used directly for measuring text and for
//! rasterising text into bitmaps: plotters' `ab_glyph` path ignores each
//! glyph's left side bearing and places the baseline half a font size below
//! the anchor, which misplaces combining accents such as the bar of `T̄`.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

use crate::PlotError;

/// Family name the font is registered under with plotters, and the CSS
/// `font-family` written into SVG files (with metric-compatible fall-backs).
pub const FONT_FAMILY: &str = "DejaVu Sans, Bitstream Vera Sans, Verdana, sans-serif";

/// The bundled TrueType file (DejaVu Sans 2.37).
pub const DEJAVU_SANS_TTF: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The parsed bundled font.
pub(crate) fn face() -> &'static FontRef<'static> {
    static FACE: OnceLock<FontRef<'static>> = OnceLock::new();
    FACE.get_or_init(|| {
        // The bytes are a constant of this crate, checked by a unit test.
        FontRef::try_from_slice(DEJAVU_SANS_TTF).expect("bundled DejaVu Sans parses")
    })
}

/// Registers the bundled font with plotters under [`FONT_FAMILY`] and
/// `"sans-serif"`. Idempotent; [`render`](crate::render) calls it.
pub fn register_with_plotters() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        use plotters::style::{register_font, FontStyle};
        [FONT_FAMILY, "sans-serif"]
            .iter()
            .all(|name| register_font(name, FontStyle::Normal, DEJAVU_SANS_TTF).is_ok())
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font(
            "plotters rejected the bundled DejaVu Sans".into(),
        ))
    }
}

/// Whether the bundled font has a glyph for `c`.
pub fn has_glyph(c: char) -> bool {
    face().glyph_id(c).0 != 0
}

/// The `ab_glyph` scale for an em size of `em` pixels.
fn scale(em: f64) -> PxScale {
    let f = face();
    let upm = f.units_per_em().unwrap_or(2048.0);
    PxScale::from((em * f64::from(f.height_unscaled()) / f64::from(upm)) as f32)
}

/// Advance width of `text` at an em size of `em` pixels, kerning included.
pub(crate) fn advance(text: &str, em: f64) -> f64 {
    let font = face().as_scaled(scale(em));
    let mut x = 0.0f32;
    let mut prev = None;
    for c in text.chars().filter(|&c| !is_combining(c)) {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            x += font.kern(p, id);
        }
        x += font.h_advance(id);
        prev = Some(id);
    }
    f64::from(x)
}

/// Combining marks drawn below their base (the rest of U+0300–U+036F go above).
fn is_below_mark(c: char) -> bool {
    matches!(c as u32,
        0x0316..=0x0319 | 0x031C..=0x0333 | 0x0339..=0x033C | 0x0345 | 0x0347..=0x0349
        | 0x034D..=0x034E | 0x0353..=0x0356 | 0x0359..=0x035A)
}

fn is_combining(c: char) -> bool {
    matches!(c as u32, 0x0300..=0x036F)
}

/// Ink bounds of a glyph in pixels relative to its origin, y up:
/// `(x_min, x_max, y_min, y_max)`.
fn ink(id: ab_glyph::GlyphId, em: f64) -> Option<(f32, f32, f32, f32)> {
    let f = face();
    let k = (em / f64::from(f.units_per_em().unwrap_or(2048.0))) as f32;
    f.outline(id).map(|o| {
        // ab_glyph stores the vertical extent as (top, bottom); sort it.
        let b = o.bounds;
        let (lo, hi) = (b.min.y.min(b.max.y), b.min.y.max(b.max.y));
        (b.min.x * k, b.max.x * k, lo * k, hi * k)
    })
}

/// Rasterises `text` with its baseline starting at `(x, y)` (pixels, `y`
/// down) at an em size of `em`, calling `put(px, py, coverage)` for every
/// touched pixel.
///
/// Combining accents (U+0300–U+036F) are centred on the preceding glyph
/// and lifted clear of it (or dropped below it), so `T̄` gets its bar over
/// the capital: the font's own mark positioning would need OpenType
/// shaping, which the rasteriser does not do.
pub(crate) fn rasterize(text: &str, em: f64, x: f64, y: f64, mut put: impl FnMut(i32, i32, f32)) {
    let font = face().as_scaled(scale(em));
    let gap = (0.07 * em) as f32;
    let mut pen = x as f32;
    let mut prev = None;
    // Origin and ink box of the last base glyph (accents stack upwards).
    let mut base: Option<(f32, (f32, f32, f32, f32))> = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        let mut origin = ab_glyph::point(pen, y as f32);
        if is_combining(c) {
            if let (Some((bx, b)), Some(m)) = (base, ink(id, em)) {
                let dx = bx + (b.0 + b.1) / 2.0 - (m.0 + m.1) / 2.0;
                let mh = m.3 - m.2;
                let (lift, grown) = if is_below_mark(c) {
                    (b.2 - gap - m.3, (b.0, b.1, b.2 - gap - mh, b.3))
                } else {
                    (b.3 + gap - m.2, (b.0, b.1, b.2, b.3 + gap + mh))
                };
                origin = ab_glyph::point(dx, y as f32 - lift);
                base = Some((bx, grown));
            }
        } else {
            if let Some(p) = prev {
                pen += font.kern(p, id);
                origin.x = pen;
            }
            base = ink(id, em).map(|b| (pen, b));
            prev = Some(id);
        }
        let glyph = id.with_scale_and_position(font.scale(), origin);
        if let Some(outline) = face().outline_glyph(glyph) {
            let b = outline.px_bounds();
            let (bx, by) = (b.min.x as i32, b.min.y as i32);
            outline.draw(|gx, gy, cov| {
                if cov > 0.0 {
                    put(bx + gx as i32, by + gy as i32, cov.min(1.0));
                }
            });
        }
        if !is_combining(c) {
            pen += font.h_advance(id);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_font_parses_and_has_the_paper_symbols() {
        let _ = face();
        for c in "θλγωμαδΔΩρσϕφ°−×±·\u{0304}\u{0305}T₀₁²³≤≥√π".chars()
        {
            assert!(has_glyph(c), "missing glyph for {c:?} (U+{:04X})", c as u32);
        }
        register_with_plotters().unwrap();
        register_with_plotters().unwrap();
    }

    #[test]
    fn advance_scales_with_size_and_combining_marks_take_no_room() {
        let a = advance("θ_d", 10.0);
        let b = advance("θ_d", 20.0);
        assert!((b / a - 2.0).abs() < 0.02, "{a} {b}");
        let t = advance("T", 16.0);
        let t_bar = advance("T\u{0304}", 16.0);
        assert!((t - t_bar).abs() < 0.5, "{t} {t_bar}");
    }

    #[test]
    fn rasterize_puts_ink_where_the_text_is() {
        let mut n = 0;
        let (mut min_x, mut max_x, mut min_y, mut max_y) = (i32::MAX, i32::MIN, i32::MAX, i32::MIN);
        rasterize("T̄λ", 20.0, 10.0, 30.0, |x, y, _| {
            n += 1;
            min_x = min_x.min(x);
            max_x = max_x.max(x);
            min_y = min_y.min(y);
            max_y = max_y.max(y);
        });
        assert!(n > 50);
        assert!(min_x >= 9 && max_x <= 10 + advance("T̄λ", 20.0) as i32 + 2);
        // The bar sits clear above the cap height (0.73 em above the baseline).
        assert!(min_y < 30 - 16, "{min_y}");
        assert!(max_y <= 31);
    }
}
