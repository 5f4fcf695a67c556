//! The bundled fonts: STIX General 1.1 upright and italic (SIL Open Font
//! License 1.1, see `fonts/LICENSE-STIX.txt`), a Times-like serif with Greek
//! and mathematical symbols, compiled into the crate.
//!
//! Text is measured here with the shaper usvg itself uses (rustybuzz), so the
//! boxes the layout reserves are the boxes drawn. The PNG and PDF writers
//! get a font database loaded from these bytes only ([`database`]): no
//! system font library or font configuration is read.

use std::sync::{Arc, OnceLock};

use resvg::usvg::fontdb;

use crate::PlotError;

/// The CSS `font-family` written into SVG files: the bundled family first,
/// then look-alikes for viewers of the bare SVG.
pub const FONT_FAMILY: &str = "STIXGeneral, 'STIX Two Text', 'Times New Roman', Times, serif";

/// The family name inside the bundled files.
pub const FAMILY: &str = "STIXGeneral";

/// STIX General Regular 1.1.0 (OpenType, CFF outlines).
pub const STIX_REGULAR: &[u8] = include_bytes!("../fonts/STIXGeneral-Regular.otf");
/// STIX General Italic 1.1.0.
pub const STIX_ITALIC: &[u8] = include_bytes!("../fonts/STIXGeneral-Italic.otf");

/// One parsed face with its metrics.
pub(crate) struct Face {
    pub face: rustybuzz::Face<'static>,
    /// Units per em.
    pub upm: f64,
    /// Capital height, x-height, in ems.
    pub cap_height: f64,
    /// Slant of the face, as dx per unit height (0 upright).
    pub slant: f64,
}

fn parse(bytes: &'static [u8], slant: f64) -> Face {
    // The bytes are constants of this crate, checked by a unit test.
    let face = rustybuzz::Face::from_slice(bytes, 0).expect("bundled STIX font parses");
    let upm = f64::from(face.units_per_em());
    let cap = face.capital_height().map_or(0.66, |c| f64::from(c) / upm);
    Face {
        face,
        upm,
        cap_height: cap,
        slant,
    }
}

/// The upright (`italic = false`) or italic face.
pub(crate) fn face(italic: bool) -> &'static Face {
    static UPRIGHT: OnceLock<Face> = OnceLock::new();
    static ITALIC: OnceLock<Face> = OnceLock::new();
    if italic {
        ITALIC.get_or_init(|| parse(STIX_ITALIC, 0.21))
    } else {
        UPRIGHT.get_or_init(|| parse(STIX_REGULAR, 0.0))
    }
}

/// The font database of the bundled faces (shared, built once).
pub fn database() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_data(STIX_REGULAR.to_vec());
        db.load_font_data(STIX_ITALIC.to_vec());
        db.set_serif_family(FAMILY);
        db.set_sans_serif_family(FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Whether the bundled italic font has a glyph for `c`.
pub fn has_italic_glyph(c: char) -> bool {
    face(true).face.glyph_index(c).is_some()
}

/// Whether the bundled upright font has a glyph for `c`.
pub fn has_glyph(c: char) -> bool {
    face(false).face.glyph_index(c).is_some()
}

/// A shaped glyph: its character's byte offset in the run and its ink box
/// (`[x0, y0, x1, y1]`, y up, pen position included), in ems.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Glyph {
    pub cluster: usize,
    pub ink: Option<[f64; 4]>,
}

/// Shapes `text` in one face: the glyphs and the total advance, in ems.
pub(crate) fn shape(text: &str, italic: bool) -> (Vec<Glyph>, f64) {
    let f = face(italic);
    let mut buf = rustybuzz::UnicodeBuffer::new();
    buf.push_str(text);
    let out = rustybuzz::shape(&f.face, &[], buf);
    let mut x = 0.0;
    let mut glyphs = Vec::with_capacity(out.len());
    for (info, pos) in out.glyph_infos().iter().zip(out.glyph_positions()) {
        let id = rustybuzz::ttf_parser::GlyphId(info.glyph_id as u16);
        let pen = x + f64::from(pos.x_offset) / f.upm;
        let ink = f.face.glyph_bounding_box(id).map(|b| {
            [
                pen + f64::from(b.x_min) / f.upm,
                f64::from(b.y_min) / f.upm,
                pen + f64::from(b.x_max) / f.upm,
                f64::from(b.y_max) / f.upm,
            ]
        });
        let advance = f64::from(pos.x_advance) / f.upm;
        glyphs.push(Glyph {
            cluster: info.cluster as usize,
            ink,
        });
        x += advance;
    }
    (glyphs, x)
}

/// Checks that the bundled fonts parse and carry the glyphs labels use.
pub fn check() -> Result<(), PlotError> {
    for (italic, chars) in [
        (false, "θγλφΔ−°×±≈≤T0123456789()%"),
        (true, "θγλφabdmrsvwzTV"),
    ] {
        let f = face(italic);
        for c in chars.chars() {
            if f.face.glyph_index(c).is_none() {
                return Err(PlotError::Font(format!(
                    "the bundled STIX {} face has no glyph for {c:?}",
                    if italic { "italic" } else { "upright" }
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_faces_parse_and_have_the_glyphs() {
        check().unwrap();
        assert!(face(false).cap_height > 0.5 && face(false).cap_height < 0.8);
        let (g, w) = shape("θ_d", false);
        assert_eq!(g.len(), 3);
        assert!(w > 1.0 && w < 2.0, "{w}");
        let (_, wi) = shape("T", true);
        assert!(wi > 0.3, "{wi}");
        let db = database();
        assert_eq!(db.len(), 2);
        assert!(db
            .faces()
            .all(|f| f.families.iter().any(|(n, _)| n == FAMILY)));
    }
}
