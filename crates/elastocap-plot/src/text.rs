//! Rich text for labels: mathematics in `$…$` set as LaTeX sets it, sub- and
//! superscripts, accents.
//!
//! * `$…$`: mathematics. Latin and lower-case Greek letters are italic
//!   (variables), digits, signs, punctuation and capital Greek upright;
//!   `\mathrm{…}` inside keeps a word upright (`$V_{\mathrm{max}}$`).
//!   Outside `$…$` text is upright.
//! * `_x` / `^x`: a subscript / superscript of the run of letters and digits
//!   that follows, with an optional leading sign (`$θ_d$`, `$T̄_wm$`,
//!   `10^-3`); a non-alphanumeric character on its own: `$V̄^*$`.
//! * `_{…}` / `^{…}`: an explicit group, compound ones included:
//!   `$θ_{d,\mathrm{ref}}$`, `$T̄_{wm}^{m}$` (a sub- and a superscript of one
//!   base are stacked), `10^{−3}`.
//! * `\_`, `\^`, `\{`, `\}`, `\$`, `\\`: the literal character.
//!
//! Greek letters and combining accents (`T\u{0304}` is T̄, `λ\u{0302}` is λ̂)
//! are plain Unicode. Accents are drawn as strokes placed over the base
//! glyph's ink (the bundled font has no mark positioning for capitals).
//! Inside scripts an ASCII `-` becomes a true minus.

use crate::font;

/// Vertical placement of a [`Span`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// On the baseline, full size.
    Normal,
    /// Lowered and smaller.
    Sub,
    /// Raised and smaller.
    Sup,
}

/// A piece of text with one placement and one face.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Span {
    /// The characters (markup removed, combining accents kept).
    pub text: String,
    /// Where they sit.
    pub level: Level,
    /// Set in the italic face.
    pub italic: bool,
}

/// Whether a letter is set italic inside mathematics (accented Latin
/// letters such as ā too, where the italic face has them).
fn math_italic(c: char) -> bool {
    c.is_ascii_alphabetic()
        || matches!(c, 'α'..='ω' | 'ϑ' | 'ϕ' | 'ϵ' | 'ϱ')
        || (matches!(c as u32, 0xC0..=0x24F) && c.is_alphabetic() && font::has_italic_glyph(c))
}

fn is_combining(c: char) -> bool {
    matches!(c as u32, 0x0300..=0x036F | 0x20D0..=0x20FF)
}

/// Parser state: a character stream and the mode.
struct Parser<'a> {
    chars: std::iter::Peekable<std::str::Chars<'a>>,
    out: Vec<(char, Level, bool)>,
}

impl Parser<'_> {
    /// Pushes a character with its face: italic if mathematical and a variable
    /// letter; a combining mark takes its base's face.
    fn push(&mut self, c: char, level: Level, math: bool, upright: bool) {
        let italic = if is_combining(c) {
            self.out.last().is_some_and(|l| l.2)
        } else {
            math && !upright && math_italic(c)
        };
        self.out.push((c, level, italic));
    }

    /// Reads a `{…}` group's contents (the `{` already taken), nesting kept.
    fn group(&mut self) -> String {
        let mut depth = 0usize;
        let mut s = String::new();
        while let Some(d) = self.chars.next() {
            match d {
                '\\' => {
                    s.push('\\');
                    if let Some(e) = self.chars.next() {
                        s.push(e);
                    }
                }
                '{' => {
                    depth += 1;
                    s.push('{');
                }
                '}' if depth == 0 => break,
                '}' => {
                    depth -= 1;
                    s.push('}');
                }
                d => s.push(d),
            }
        }
        s
    }

    /// Parses until the end (or the end of a group), at `level`.
    fn run(&mut self, level: Level, mut math: bool, upright: bool) {
        while let Some(c) = self.chars.next() {
            match c {
                '$' => math = !math,
                '\\' => match self.chars.peek().copied() {
                    Some('m') | Some('r') => {
                        // \mathrm{...} or \rm{...}
                        let mut name = String::new();
                        while let Some(&d) = self.chars.peek() {
                            if d.is_ascii_alphabetic() {
                                name.push(d);
                                self.chars.next();
                            } else {
                                break;
                            }
                        }
                        if (name == "mathrm" || name == "rm") && self.chars.peek() == Some(&'{') {
                            self.chars.next();
                            let inner = self.group();
                            let mut p = Parser {
                                chars: inner.chars().peekable(),
                                out: std::mem::take(&mut self.out),
                            };
                            p.run(level, math, true);
                            self.out = p.out;
                        } else {
                            self.push('\\', level, math, upright);
                            for d in name.chars() {
                                self.push(d, level, math, upright);
                            }
                        }
                    }
                    Some(d) => {
                        self.chars.next();
                        self.push(d, level, math, upright);
                    }
                    None => self.push('\\', level, math, upright),
                },
                '_' | '^' if level == Level::Normal => {
                    let script = if c == '_' { Level::Sub } else { Level::Sup };
                    let text = if self.chars.peek() == Some(&'{') {
                        self.chars.next();
                        self.group()
                    } else {
                        let mut t = String::new();
                        if let Some(&d) = self.chars.peek() {
                            if matches!(d, '-' | '+' | '\u{2212}') {
                                t.push(d);
                                self.chars.next();
                            }
                        }
                        while let Some(&d) = self.chars.peek() {
                            if d.is_alphanumeric() || is_combining(d) {
                                t.push(d);
                                self.chars.next();
                            } else {
                                break;
                            }
                        }
                        if t.is_empty() {
                            match self.chars.next() {
                                Some('\\') => {
                                    if let Some(e) = self.chars.next() {
                                        t.push('\\');
                                        t.push(e);
                                    }
                                }
                                Some(d) => t.push(d),
                                None => {
                                    self.push(c, level, math, upright);
                                    continue;
                                }
                            }
                        }
                        t
                    };
                    let text = text.replace('-', "\u{2212}");
                    let mut p = Parser {
                        chars: text.chars().peekable(),
                        out: std::mem::take(&mut self.out),
                    };
                    p.run(script, math, upright);
                    self.out = p.out;
                }
                c => self.push(c, level, math, upright),
            }
        }
    }
}

/// Splits marked-up text into spans (see the module docs for the markup).
pub fn spans(s: &str) -> Vec<Span> {
    let mut p = Parser {
        chars: s.chars().peekable(),
        out: Vec::new(),
    };
    p.run(Level::Normal, false, false);
    let mut out: Vec<Span> = Vec::new();
    for (c, level, italic) in p.out {
        match out.last_mut() {
            Some(sp) if sp.level == level && (sp.italic == italic || is_combining(c)) => {
                sp.text.push(c)
            }
            _ => out.push(Span {
                text: c.to_string(),
                level,
                italic,
            }),
        }
    }
    out
}

/// The text without markup (scripts inline), e.g. for searching an SVG.
pub fn plain(s: &str) -> String {
    spans(s)
        .into_iter()
        .map(|s| {
            s.text
                .chars()
                .filter(|&c| !is_combining(c))
                .collect::<String>()
        })
        .collect()
}

/// Size of scripts relative to the base size.
pub const SCRIPT_SIZE: f64 = 0.75;
/// Baseline shifts in base ems: subscript down, superscript up; a stacked
/// pair goes a little further apart.
const SUB_SHIFT: f64 = 0.2;
const SUP_SHIFT: f64 = 0.38;
const STACK_SUB_SHIFT: f64 = 0.26;
/// Stroke width of an accent, in ems of its base.
pub(crate) const ACCENT_STROKE: f64 = 0.05;

/// A run of text placed relative to the start of the baseline.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Run {
    pub text: String,
    /// Horizontal offset from the text's origin, points.
    pub x: f64,
    /// Baseline shift, points, positive down.
    pub dy: f64,
    /// Font size, points.
    pub size: f64,
    pub italic: bool,
}

/// An accent over a glyph, as a stroked polyline relative to the origin
/// (points, y down).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Accent {
    pub points: Vec<[f64; 2]>,
    pub width: f64,
}

/// Laid-out rich text.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    pub runs: Vec<Run>,
    pub accents: Vec<Accent>,
    /// Advance width, points.
    pub width: f64,
    /// Ink above the baseline, points (at least the capital height).
    pub ascent: f64,
    /// Ink below the baseline, points (at least 0).
    pub descent: f64,
    /// Ink left of the origin and right of the advance (italic overhangs), points.
    pub overhang: [f64; 2],
    /// Base size, points.
    pub size: f64,
    /// The text without markup, accents kept as combining marks (`T̄wm`):
    /// the SVG's `aria-label`, so accented symbols can be read and searched.
    pub plain: String,
}

/// Horizontal anchor of a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HAlign {
    Left,
    Center,
    Right,
}

/// Vertical anchor of a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VAlign {
    /// Top of the ink.
    Top,
    /// Middle of the capital letters.
    Middle,
    /// Bottom of the ink.
    Bottom,
}

/// Accent strokes over a glyph with ink box `ink` (points, y up, relative
/// to the run's origin) in a face of slant `slant`, for mark `c`.
fn accent(c: char, ink: [f64; 4], size: f64, slant: f64, base_dy: f64) -> Option<Accent> {
    let [x0, bottom, x1, top] = ink;
    let w = x1 - x0;
    let gap = 0.1 * size;
    let y = top + gap;
    // the ink box's centre is at mid-height: an italic top leans further right
    let lean = slant * (y - (top + bottom) / 2.0);
    let stroke = ACCENT_STROKE * size;
    let pts: Vec<[f64; 2]> = match c {
        // macron, overline
        '\u{0304}' | '\u{0305}' => {
            let half = (0.36 * w).clamp(0.2 * size, 0.33 * size);
            let cx = (x0 + x1) / 2.0 + lean;
            vec![[cx - half, y], [cx + half, y]]
        }
        // circumflex (hat)
        '\u{0302}' => {
            let half = (0.3 * w).clamp(0.16 * size, 0.26 * size);
            let cx = (x0 + x1) / 2.0 + lean;
            vec![[cx - half, y], [cx, y + 0.15 * size], [cx + half, y]]
        }
        // tilde
        '\u{0303}' => {
            let half = (0.32 * w).clamp(0.18 * size, 0.28 * size);
            let cx = (x0 + x1) / 2.0 + lean;
            (0..=8)
                .map(|k| {
                    let t = k as f64 / 8.0;
                    let phase = (t * std::f64::consts::TAU).sin();
                    [
                        cx - half + 2.0 * half * t,
                        y + 0.05 * size + 0.045 * size * phase,
                    ]
                })
                .collect()
        }
        // dot
        '\u{0307}' => {
            let cx = (x0 + x1) / 2.0 + lean;
            vec![
                [cx - 0.03 * size, y + 0.04 * size],
                [cx + 0.03 * size, y + 0.04 * size],
            ]
        }
        _ => return None,
    };
    Some(Accent {
        points: pts.into_iter().map(|[x, y]| [x, base_dy - y]).collect(),
        width: if c == '\u{0307}' { 0.09 * size } else { stroke },
    })
}

/// Ink extents of a layout so far, points, y up.
struct Ink {
    top: f64,
    bottom: f64,
    left: f64,
    right: f64,
}

impl Ink {
    /// No ink yet.
    const EMPTY: Ink = Ink {
        top: f64::NEG_INFINITY,
        bottom: f64::INFINITY,
        left: f64::INFINITY,
        right: f64::NEG_INFINITY,
    };

    /// How far the ink reaches left of 0 and right of `width` (0 if not).
    fn overhang(&self, width: f64) -> [f64; 2] {
        [
            if self.left.is_finite() {
                (-self.left).max(0.0)
            } else {
                0.0
            },
            if self.right.is_finite() {
                (self.right - width).max(0.0)
            } else {
                0.0
            },
        ]
    }
}

/// The base text without combining marks, and the marks with the byte
/// index of the base character each sits on (accents are placed on their base).
fn without_marks(text: &str) -> (String, Vec<(usize, char)>) {
    let mut base = String::new();
    let mut marks: Vec<(usize, char)> = Vec::new();
    for c in text.chars() {
        if is_combining(c) {
            if !base.is_empty() {
                let at = base.char_indices().last().map_or(0, |(i, _)| i);
                marks.push((at, c));
            }
        } else {
            base.push(c);
        }
    }
    (base, marks)
}

impl Layout {
    /// Lays out `s` at a base size of `size` points.
    pub fn new(s: &str, size: f64) -> Layout {
        let mut runs = Vec::new();
        let mut accents = Vec::new();
        let mut x = 0.0f64;
        let mut ink = Ink::EMPTY;
        // a script pair on one base: where the first started and its end
        let mut script_start: Option<(Level, f64, f64)> = None;
        let list = spans(s);
        let stacked = |i: usize| {
            let a = list.get(i).map(|s| s.level);
            let b = list.get(i + 1).map(|s| s.level);
            matches!(
                (a, b),
                (Some(Level::Sub), Some(Level::Sup)) | (Some(Level::Sup), Some(Level::Sub))
            )
        };
        for (i, span) in list.iter().enumerate() {
            let in_pair = stacked(i) || (i > 0 && stacked(i - 1));
            let (sz, dy) = match span.level {
                Level::Normal => (size, 0.0),
                Level::Sub if in_pair => (size * SCRIPT_SIZE, STACK_SUB_SHIFT * size),
                Level::Sub => (size * SCRIPT_SIZE, SUB_SHIFT * size),
                Level::Sup => (size * SCRIPT_SIZE, -SUP_SHIFT * size),
            };
            // the second script of a stacked pair starts where the first did
            let start = match (span.level, script_start) {
                (Level::Normal, _) => {
                    script_start = None;
                    x
                }
                (l, Some((first, x0, end))) if l != first && in_pair => {
                    script_start = None;
                    x = end;
                    x0
                }
                _ => {
                    script_start = None;
                    x
                }
            };
            let (base, marks) = without_marks(&span.text);
            let (glyphs, adv) = font::shape(&base, span.italic);
            let slant = font::face(span.italic).slant;
            for g in &glyphs {
                if let Some(gi) = g.ink {
                    let b = gi.map(|v| v * sz);
                    ink.left = ink.left.min(start + b[0]);
                    ink.right = ink.right.max(start + b[2]);
                    ink.top = ink.top.max(b[3] - dy);
                    ink.bottom = ink.bottom.min(b[1] - dy);
                }
            }
            for (at, c) in marks {
                let base_ink = glyphs
                    .iter()
                    .find(|g| g.cluster == at)
                    .and_then(|g| g.ink)
                    .map(|b| b.map(|v| v * sz));
                if let Some(b) = base_ink {
                    let shifted = [start + b[0], b[1], start + b[2], b[3]];
                    if let Some(a) = accent(c, shifted, sz, slant, dy) {
                        for p in &a.points {
                            ink.top = ink.top.max(-p[1] + a.width / 2.0);
                            ink.left = ink.left.min(p[0] - a.width / 2.0);
                            ink.right = ink.right.max(p[0] + a.width / 2.0);
                        }
                        accents.push(a);
                    }
                }
            }
            runs.push(Run {
                text: base,
                x: start,
                dy,
                size: sz,
                italic: span.italic,
            });
            let end = start + adv * sz;
            if span.level != Level::Normal && stacked(i) {
                script_start = Some((span.level, start, end));
                x = end;
            } else {
                x = x.max(end);
            }
        }
        let cap = font::face(false).cap_height * size;
        let width = x;
        Layout {
            runs,
            accents,
            width,
            ascent: if ink.top.is_finite() {
                ink.top.max(cap)
            } else {
                cap
            },
            descent: if ink.bottom.is_finite() {
                (-ink.bottom).max(0.0)
            } else {
                0.0
            },
            overhang: ink.overhang(width),
            size,
            plain: list.iter().map(|s| s.text.as_str()).collect(),
        }
    }

    /// Height of the ink box (ascent plus descent).
    pub fn height(&self) -> f64 {
        self.ascent + self.descent
    }

    /// Width of the ink box, overhangs included.
    pub fn ink_width(&self) -> f64 {
        self.width + self.overhang[0] + self.overhang[1]
    }

    /// Where the baseline starts relative to the anchor point (x right, y down).
    pub fn origin_offset(&self, h: HAlign, v: VAlign) -> [f64; 2] {
        let dx = match h {
            HAlign::Left => self.overhang[0],
            HAlign::Center => -self.width / 2.0,
            HAlign::Right => -self.width - self.overhang[1],
        };
        let dy = match v {
            VAlign::Top => self.ascent,
            VAlign::Middle => font::face(false).cap_height * self.size / 2.0,
            VAlign::Bottom => -self.descent,
        };
        [dx, dy]
    }

    /// The ink box `[x0, y0, x1, y1]` (y down) of the text whose baseline starts at `origin`.
    pub fn ink_box(&self, origin: [f64; 2]) -> [f64; 4] {
        [
            origin[0] - self.overhang[0],
            origin[1] - self.ascent,
            origin[0] + self.width + self.overhang[1],
            origin[1] + self.descent,
        ]
    }

    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.runs.iter().all(|r| r.text.trim().is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sp(text: &str, level: Level, italic: bool) -> Span {
        Span {
            text: text.into(),
            level,
            italic,
        }
    }

    #[test]
    fn mathematics_is_italic_and_words_upright() {
        assert_eq!(
            spans("$θ_d$ = 46.1°"),
            vec![
                sp("θ", Level::Normal, true),
                sp("d", Level::Sub, true),
                sp(" = 46.1°", Level::Normal, false)
            ]
        );
        assert_eq!(
            spans("$T\u{0304}_{wm}$ (grey)"),
            vec![
                sp("T\u{0304}", Level::Normal, true),
                sp("wm", Level::Sub, true),
                sp(" (grey)", Level::Normal, false)
            ]
        );
        // digits, signs and capital Greek stay upright inside mathematics
        assert_eq!(
            spans("$Δx = 2$"),
            vec![
                sp("Δ", Level::Normal, false),
                sp("x", Level::Normal, true),
                sp(" = 2", Level::Normal, false)
            ]
        );
    }

    #[test]
    fn compound_and_upright_subscripts() {
        assert_eq!(
            spans(r"$θ_{d,\mathrm{ref}}$"),
            vec![
                sp("θ", Level::Normal, true),
                sp("d", Level::Sub, true),
                sp(",ref", Level::Sub, false),
            ]
        );
        assert_eq!(
            spans(r"$V̄_{\mathrm{max}}$"),
            vec![sp("V̄", Level::Normal, true), sp("max", Level::Sub, false)]
        );
        assert_eq!(
            spans("10^-3"),
            vec![
                sp("10", Level::Normal, false),
                sp("\u{2212}3", Level::Sup, false)
            ]
        );
        assert_eq!(
            spans("$V^*_1$"),
            vec![
                sp("V", Level::Normal, true),
                sp("*", Level::Sup, false),
                sp("1", Level::Sub, false)
            ]
        );
    }

    #[test]
    fn escapes_and_odd_input() {
        assert_eq!(
            spans(r"file\_name \$5"),
            vec![sp("file_name $5", Level::Normal, false)]
        );
        assert_eq!(spans("x_"), vec![sp("x_", Level::Normal, false)]);
        assert_eq!(
            spans("x_{unclosed"),
            vec![
                sp("x", Level::Normal, false),
                sp("unclosed", Level::Sub, false)
            ]
        );
        assert_eq!(spans("\\"), vec![sp("\\", Level::Normal, false)]);
        assert!(spans("").is_empty());
        assert_eq!(plain("$θ_{dm}$ (deg)"), "θdm (deg)");
        assert_eq!(plain("$T̄_0$"), "T0");
    }

    #[test]
    fn layout_places_and_stacks_scripts() {
        let l = Layout::new("$θ_d$", 10.0);
        assert_eq!(l.runs.len(), 2);
        assert!(l.runs[1].x > 3.0 && l.runs[1].dy > 0.0 && l.runs[1].size < 10.0);
        assert!(l.width > l.runs[1].x);
        assert!(l.descent > 0.0, "the subscript hangs below the baseline");
        // a sub- and superscript of one base start at the same x
        let t = Layout::new("$T_{wm}^{m}$", 10.0);
        assert_eq!(t.runs.len(), 3);
        assert_eq!(t.runs[1].x, t.runs[2].x);
        assert!(t.runs[2].dy < 0.0 && t.runs[1].dy > 0.0);
        let up = Layout::new("10^{3}", 10.0);
        assert!(up.ascent > Layout::new("10", 10.0).ascent);
        assert!(Layout::new("  ", 10.0).is_empty());
    }

    #[test]
    fn accents_sit_above_the_base_glyph() {
        let bar = Layout::new("$T̄$", 10.0);
        let plain = Layout::new("$T$", 10.0);
        assert_eq!(bar.accents.len(), 1);
        assert_eq!(bar.runs[0].text, "T");
        assert!(
            bar.ascent > plain.ascent + 0.5,
            "{} {}",
            bar.ascent,
            plain.ascent
        );
        let a = &bar.accents[0];
        // above the capital (y down: negative), within the glyph's width
        let right = bar.width + bar.overhang[1] + 1e-9;
        assert!(
            a.points
                .iter()
                .all(|p| p[1] < -6.0 && p[0] > 0.0 && p[0] <= right),
            "{a:?} {right}"
        );
    }
}
