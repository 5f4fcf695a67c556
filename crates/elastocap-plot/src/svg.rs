//! The SVG writer: a [`Drawing`] as an SVG document with a physical size
//! (`width` in cm and a `viewBox` in points), text as `<text>`/`<tspan>`
//! (italic variables as `font-style="italic"`), dashes as
//! `stroke-dasharray`.

use std::fmt::Write;

use crate::draw::{Drawing, Geom, Item, Picture, Rgb, Shape, Stroke, Text};
use crate::font::FONT_FAMILY;

/// A coordinate or length: two decimals (1/7200 inch), no trailing zeros, no `-0`.
pub(crate) fn num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    let r = if r == 0.0 { 0.0 } else { r };
    let s = format!("{r:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            c => o.push(c),
        }
    }
    o
}

fn points(p: &[[f64; 2]]) -> String {
    let mut d = String::new();
    for (i, q) in p.iter().enumerate() {
        let _ = write!(
            d,
            "{}{} {}",
            if i == 0 { "M" } else { "L" },
            num(q[0]),
            num(q[1])
        );
    }
    d
}

fn stroke_attrs(s: &Option<Stroke>) -> String {
    let Some(s) = s else {
        return " stroke=\"none\"".into();
    };
    let mut a = format!(
        " stroke=\"{}\" stroke-width=\"{}\"",
        hex(s.color),
        num(s.width)
    );
    if s.round {
        a.push_str(" stroke-linecap=\"round\" stroke-linejoin=\"round\"");
    } else {
        a.push_str(" stroke-linejoin=\"round\"");
    }
    if let Some(d) = &s.dash {
        let list: Vec<String> = d.iter().map(|v| num(*v)).collect();
        let _ = write!(a, " stroke-dasharray=\"{}\"", list.join(" "));
    }
    a
}

fn shape(out: &mut String, s: &Shape) {
    let fill = match s.fill {
        Some(c) => format!(" fill=\"{}\"", hex(c)),
        None => " fill=\"none\"".into(),
    };
    let st = stroke_attrs(&s.stroke);
    match &s.geom {
        Geom::Line(p) => {
            let _ = writeln!(out, "<path d=\"{}\"{fill}{st}/>", points(p));
        }
        Geom::Polygon(p) => {
            let _ = writeln!(out, "<path d=\"{}Z\"{fill}{st}/>", points(p));
        }
        Geom::Circle { c, r } => {
            let _ = writeln!(
                out,
                "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{fill}{st}/>",
                num(c[0]),
                num(c[1]),
                num(*r)
            );
        }
    }
}

fn text(out: &mut String, t: &Text) {
    let [ox, oy] = t.origin;
    let rot = if t.rotated {
        format!(" transform=\"rotate(-90 {} {})\"", num(ox), num(oy))
    } else {
        String::new()
    };
    // accents are strokes: the label names the text with them
    let label = if t.layout.accents.is_empty() {
        String::new()
    } else {
        format!(" aria-label=\"{}\"", escape(&t.layout.plain))
    };
    let _ = write!(
        out,
        "<text xml:space=\"preserve\" font-size=\"{}\" fill=\"{}\"{rot}{label}>",
        num(t.layout.size),
        hex(t.color)
    );
    for r in &t.layout.runs {
        if r.text.is_empty() {
            continue;
        }
        let style = if r.italic {
            " font-style=\"italic\""
        } else {
            ""
        };
        let _ = write!(
            out,
            "<tspan x=\"{}\" y=\"{}\" font-size=\"{}\"{style}>{}</tspan>",
            num(ox + r.x),
            num(oy + r.dy),
            num(r.size),
            escape(&r.text)
        );
    }
    out.push_str("</text>\n");
    for a in &t.layout.accents {
        let pts: Vec<[f64; 2]> = a.points.iter().map(|p| [ox + p[0], oy + p[1]]).collect();
        let d = points(&pts);
        let _ = writeln!(
            out,
            "<path d=\"{d}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"{rot}/>",
            hex(t.color),
            num(a.width)
        );
    }
}

/// Standard base64 (RFC 4648, padded).
pub(crate) fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut o = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                o.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                o.push('=');
            }
        }
    }
    o
}

/// A picture's grey levels as PNG file contents.
pub(crate) fn grey_png(r: &crate::model::Raster) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, r.width as u32, r.height as u32);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    // a valid raster (checked by the layout) always encodes into memory
    if let Ok(mut w) = enc.write_header() {
        let _ = w.write_image_data(&r.grey);
        let _ = w.finish();
    }
    out
}

fn picture(out: &mut String, p: &Picture, id: usize) {
    let [x0, y0, x1, y1] = p.rect;
    let [c0, c1, c2, c3] = p.clip;
    let _ = writeln!(
        out,
        "<clipPath id=\"picture{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        num(c0),
        num(c1),
        num(c2 - c0),
        num(c3 - c1)
    );
    let _ = writeln!(
        out,
        "<image clip-path=\"url(#picture{id})\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" href=\"data:image/png;base64,{}\"/>",
        num(x0),
        num(y0),
        num(x1 - x0),
        num(y1 - y0),
        base64(&grey_png(&p.raster))
    );
}

/// The drawing as an SVG document; without `pictures` (the PNG path, which
/// composites them itself) no background and no pictures.
pub(crate) fn write(d: &Drawing, pictures: bool) -> String {
    let mut out = String::new();
    let height_cm = d.width_cm * d.height / d.width;
    let _ = writeln!(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{}cm\" height=\"{}cm\" viewBox=\"0 0 {} {}\" font-family=\"{}\">",
        num(d.width_cm),
        num(height_cm),
        num(d.width),
        num(d.height),
        FONT_FAMILY
    );
    if pictures {
        let _ = writeln!(
            out,
            "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>",
            num(d.width),
            num(d.height)
        );
    }
    let mut n = 0;
    for item in &d.items {
        match item {
            Item::Shape(s) => shape(&mut out, s),
            Item::Text(t) => text(&mut out, t),
            Item::Picture(p) => {
                if pictures {
                    picture(&mut out, p, n);
                    n += 1;
                }
            }
        }
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_never_negative_zero() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(2.345_678), "2.35");
        assert_eq!(num(-3.5), "-3.5");
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(&[0xfb, 0xff]), "+/8=");
    }
}
