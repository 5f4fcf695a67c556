//! What a reader would see, measured on the drawing: text boxes that
//! overlap a curve, a reference line, the frame or another text; curves
//! hidden under others; lettering and lines too small for print. Plus PNG
//! reading (the `image` crate) for tests.

use std::path::Path;

use crate::draw::{Drawing, Role, TextKind};
use crate::room::overlaps;
use crate::{layout, Figure, PlotError};

/// Whether the segment `a`–`b` meets the box `r` (Liang–Barsky).
pub fn segment_hits(a: [f64; 2], b: [f64; 2], r: [f64; 4]) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let d = [b[0] - a[0], b[1] - a[1]];
    for (p, q) in [
        (-d[0], a[0] - r[0]),
        (d[0], r[2] - a[0]),
        (-d[1], a[1] - r[1]),
        (d[1], r[3] - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// One thing a reader would object to.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// What is wrong, in words.
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

fn kind(k: TextKind) -> &'static str {
    match k {
        TextKind::Tick => "tick label",
        TextKind::AxisLabel => "axis label",
        TextKind::PanelLabel => "panel label",
        TextKind::Legend => "legend",
        TextKind::Label => "label",
        TextKind::Inset => "inset",
    }
}

/// The panel drawn inside inset box `g`, if it is one.
fn inset_panel(d: &Drawing, g: usize) -> Option<usize> {
    d.inset_of.iter().find(|(b, _)| *b == g).map(|x| x.1)
}

/// Text boxes (labels, legends, insets, tick and axis labels) that overlap
/// a data curve, a marker, a reference line, the frame or a tick, another
/// text box, or a leader line not their own.
pub fn collisions(d: &Drawing) -> Vec<Problem> {
    let mut out = Vec::new();
    for (g, b) in d.boxes.iter().enumerate() {
        let own_panel = inset_panel(d, g);
        for s in d.shapes() {
            let (panel, what) = match s.role {
                Role::Data { panel, curve } => (Some(panel), format!("curve {curve}")),
                Role::Marker { panel, curve } => (
                    Some(panel),
                    if curve == usize::MAX {
                        "an annotation's dot".to_string()
                    } else {
                        format!("a marker of curve {curve}")
                    },
                ),
                Role::Reference { panel } => (Some(panel), "a reference line".into()),
                Role::Frame { panel } => (Some(panel), "the frame".into()),
                Role::Tick { panel } => (Some(panel), "a tick".into()),
                Role::Leader { group } if group != g => (
                    None,
                    format!("the leader line of {:?}", d.boxes[group].what),
                ),
                _ => continue,
            };
            // an inset's box holds its own drawing
            if own_panel.is_some() && panel == own_panel {
                continue;
            }
            if let (Some(p), Some(own)) = (panel, own_panel) {
                let _ = (p, own);
            }
            let half = s.stroke.as_ref().map_or(0.0, |st| st.width / 2.0);
            let r = crate::room::grow(b.rect, half);
            let hit = match &s.geom {
                crate::draw::Geom::Circle { c, r: rad } => {
                    crate::room::distance(*c, b.rect) < rad + half
                }
                g => {
                    g.segments().iter().any(|[p, q]| segment_hits(*p, *q, r))
                        || matches!(g, crate::draw::Geom::Polygon(_)) && s.fill.is_some() && {
                            let bb = g.bbox();
                            overlaps(bb, b.rect) && contains(g, b.rect)
                        }
                }
            };
            if hit {
                out.push(Problem {
                    message: format!("{} {:?} overlaps {what}", kind(b.kind), b.what),
                });
            }
        }
        for (h, c) in d.boxes.iter().enumerate().skip(g + 1) {
            if !overlaps(b.rect, c.rect) {
                continue;
            }
            // an inset and the texts of its own panel
            let inside = |inset: usize, other: &crate::draw::TextBox| {
                inset_panel(d, inset).is_some_and(|p| other.panel == Some(p))
            };
            if inside(g, c) || inside(h, b) {
                continue;
            }
            out.push(Problem {
                message: format!(
                    "{} {:?} overlaps {} {:?}",
                    kind(b.kind),
                    b.what,
                    kind(c.kind),
                    c.what
                ),
            });
        }
    }
    out
}

/// Whether a filled polygon covers the box's centre (a marker under a text).
fn contains(g: &crate::draw::Geom, r: [f64; 4]) -> bool {
    let p = [(r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0];
    let crate::draw::Geom::Polygon(v) = g else {
        return false;
    };
    let mut inside = false;
    let n = v.len();
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        {
            inside = !inside;
        }
    }
    inside
}

/// Lettering under `min_text` points (scripts: under `min_script`), and
/// lines under `min_line` points (accents and fills aside).
pub fn sizes(d: &Drawing, min_text: f64, min_script: f64, min_line: f64) -> Vec<Problem> {
    let mut out = Vec::new();
    for (size, script, text) in d.text_sizes() {
        let min = if script { min_script } else { min_text };
        if size < min - 1e-9 {
            out.push(Problem {
                message: format!(
                    "{} {text:?} is {size:.2} pt (at least {min} pt)",
                    if script { "script" } else { "text" }
                ),
            });
        }
    }
    for s in d.shapes() {
        if matches!(s.role, Role::Accent | Role::Fill) {
            continue;
        }
        if let Some(st) = &s.stroke {
            if st.width < min_line - 1e-9 {
                out.push(Problem {
                    message: format!(
                        "a line ({:?}) is {:.2} pt wide (at least {min_line} pt)",
                        s.role, st.width
                    ),
                });
            }
        }
    }
    out
}

/// Curves drawn (lines without markers) along another curve of the same
/// panel over most of their length: a reader sees one curve.
pub fn hidden_curves(d: &Drawing) -> Vec<Problem> {
    use std::collections::BTreeMap;
    type Segments = (Vec<[[f64; 2]; 2]>, f64);
    let mut lines: BTreeMap<(usize, usize), Segments> = BTreeMap::new();
    let mut marked: std::collections::BTreeSet<(usize, usize)> = Default::default();
    for s in d.shapes() {
        match s.role {
            Role::Data { panel, curve } => {
                let e = lines.entry((panel, curve)).or_insert((Vec::new(), 0.0));
                e.0.extend(s.geom.segments());
                e.1 = e.1.max(s.stroke.as_ref().map_or(0.0, |st| st.width));
            }
            Role::Marker { panel, curve } => {
                marked.insert((panel, curve));
            }
            _ => {}
        }
    }
    let keys: Vec<(usize, usize)> = lines.keys().copied().collect();
    let mut out = Vec::new();
    for &a in &keys {
        if marked.contains(&a) {
            continue;
        }
        for &b in &keys {
            if a == b || a.0 != b.0 || marked.contains(&b) {
                continue;
            }
            let (sa, wa) = &lines[&a];
            let (sb, wb) = &lines[&b];
            let tol = (wa.max(*wb)) / 2.0;
            let (mut total, mut under) = (0usize, 0usize);
            for [p, q] in sa {
                for t in [0.0, 0.5] {
                    let m = [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t];
                    total += 1;
                    let dmin = sb
                        .iter()
                        .map(|[u, v]| point_segment(m, *u, *v))
                        .fold(f64::INFINITY, f64::min);
                    if dmin <= tol {
                        under += 1;
                    }
                }
            }
            // a curve drawn before the other is hidden by it, unless it is
            // wider (a thick line shows around a thin one)
            if total > 4 && under as f64 >= 0.9 * total as f64 && a.1 < b.1 && *wb >= 0.75 * wa {
                out.push(Problem {
                    message: format!(
                        "panel {}: curve {} lies under curve {} over {:.0} % of its length with no markers to tell them apart",
                        a.0,
                        a.1,
                        b.1,
                        100.0 * under as f64 / total as f64
                    ),
                });
            }
        }
    }
    out
}

fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

/// Every problem of a figure at its printed size: collisions, hidden curves,
/// text under 7 pt (scripts under 5.25 pt, three quarters of it), lines under 0.5 pt.
pub fn print_problems(fig: &Figure) -> Result<Vec<Problem>, PlotError> {
    let d = layout(fig)?;
    let mut out = collisions(&d);
    out.extend(hidden_curves(&d));
    out.extend(sizes(&d, 7.0, 5.25, 0.5));
    Ok(out)
}

/// A decoded 8-bit RGB image.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major RGB bytes.
    pub data: Vec<u8>,
}

impl RgbImage {
    /// The RGB value at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }

    /// Variance of the pixels' grey level (0..255 scale): 0 for a blank image.
    pub fn variance(&self) -> f64 {
        let n = (self.width as usize * self.height as usize).max(1) as f64;
        let grey = |c: &[u8]| (f64::from(c[0]) + f64::from(c[1]) + f64::from(c[2])) / 3.0;
        let mean = self.data.chunks_exact(3).map(grey).sum::<f64>() / n;
        self.data
            .chunks_exact(3)
            .map(|c| (grey(c) - mean).powi(2))
            .sum::<f64>()
            / n
    }

    /// Fraction of pixels darker than `threshold` (0..255).
    pub fn dark_fraction(&self, threshold: u8) -> f64 {
        let n = (self.width as usize * self.height as usize).max(1) as f64;
        let dark = self
            .data
            .chunks_exact(3)
            .filter(|c| c.iter().all(|v| *v < threshold))
            .count();
        dark as f64 / n
    }

    /// The bounding box `[x0, y0, x1, y1]` of pixels darker than `threshold` in a region.
    pub fn ink_box(&self, region: [u32; 4], threshold: u8) -> Option<[u32; 4]> {
        let mut b: Option<[u32; 4]> = None;
        for y in region[1]..region[3].min(self.height) {
            for x in region[0]..region[2].min(self.width) {
                let p = self.pixel(x, y);
                if p.iter().any(|v| *v < threshold) {
                    b = Some(match b {
                        None => [x, y, x + 1, y + 1],
                        Some(q) => [q[0].min(x), q[1].min(y), q[2].max(x + 1), q[3].max(y + 1)],
                    });
                }
            }
        }
        b
    }
}

/// Decodes PNG bytes into 8-bit RGB.
pub fn decode_png(bytes: &[u8]) -> Result<RgbImage, PlotError> {
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| PlotError::Png(e.to_string()))?
        .to_rgb8();
    Ok(RgbImage {
        width: img.width(),
        height: img.height(),
        data: img.into_raw(),
    })
}

/// Reads and decodes a PNG file.
pub fn read_png(path: &Path) -> Result<RgbImage, PlotError> {
    let bytes = std::fs::read(path).map_err(|e| PlotError::io(path, e))?;
    decode_png(&bytes)
}

/// Variance of the grey level of a PNG file's pixels: 0 for a blank image,
/// a few hundred or more for a figure with text and curves.
pub fn png_pixel_variance(path: &Path) -> Result<f64, PlotError> {
    Ok(read_png(path)?.variance())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_meet_boxes() {
        let r = [0.0, 0.0, 10.0, 10.0];
        assert!(segment_hits([-5.0, 5.0], [15.0, 5.0], r));
        assert!(segment_hits([2.0, 2.0], [3.0, 3.0], r));
        assert!(!segment_hits([-5.0, -5.0], [-1.0, 20.0], r));
        assert!(!segment_hits([11.0, 0.0], [20.0, 10.0], r));
    }
}
