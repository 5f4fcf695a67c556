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
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            x += font.kern(p, id);
        }
        x += font.h_advance(id);
        prev = Some(id);
    }
    f64::from(x)
}

/// Rasterises `text` with its baseline starting at `(x, y)` (pixels, `y`
/// down) at an em size of `em`, calling `put(px, py, coverage)` for every
/// touched pixel.
pub(crate) fn rasterize(text: &str, em: f64, x: f64, y: f64, mut put: impl FnMut(i32, i32, f32)) {
    let font = face().as_scaled(scale(em));
    let mut pen = x as f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            pen += font.kern(p, id);
        }
        let glyph = id.with_scale_and_position(font.scale(), ab_glyph::point(pen, y as f32));
        if let Some(outline) = face().outline_glyph(glyph) {
            let b = outline.px_bounds();
            let (bx, by) = (b.min.x as i32, b.min.y as i32);
            outline.draw(|gx, gy, cov| {
                if cov > 0.0 {
                    put(bx + gx as i32, by + gy as i32, cov.min(1.0));
                }
            });
        }
        pen += font.h_advance(id);
        prev = Some(id);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_font_parses_and_has_the_paper_symbols() {
        let _ = face();
        for c in "θλγωμαδΔΩρσϕφ°−×±·\u{0304}\u{0305}T₀₁²³≤≥√π".chars() {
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
        // The bar sits above the cap height (about 0.73 em above the baseline).
        assert!(min_y < 30 - 15, "{min_y}");
        assert!(max_y <= 31);
    }
}
