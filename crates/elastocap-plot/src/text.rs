//! Rich text for labels: sub- and superscripts in a LaTeX-like shorthand.
//!
//! * `_x` / `^x`: a subscript / superscript of the run of letters and digits
//!   that follows, with an optional leading sign: `θ_d = 46.1°`,
//!   `T̄_wm`, `θ_dY`, `γ_sl/γ`, `10^-3`; a non-alphanumeric character on
//!   its own: `V̄^*`.
//! * `_{...}` / `^{...}`: an explicit group, `T̄_{wm}^{m}`, `10^{−3}`.
//! * `\_`, `\^`, `\{`, `\}`, `\\`: the literal character.
//!
//! Greek letters and combining accents (`T\u{0304}` is T̄) are plain Unicode;
//! the bundled font has them. Inside scripts an ASCII `-` becomes a true minus.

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

/// A piece of text with one placement.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Span {
    /// The characters (markup removed).
    pub text: String,
    /// Where they sit.
    pub level: Level,
}

/// Splits marked-up text into spans (see the module docs for the markup).
pub fn spans(s: &str) -> Vec<Span> {
    let mut out: Vec<Span> = Vec::new();
    let mut normal = String::new();
    let mut chars = s.chars().peekable();
    let push = |out: &mut Vec<Span>, text: String, level: Level| {
        if !text.is_empty() {
            out.push(Span { text, level });
        }
    };
    while let Some(c) = chars.next() {
        match c {
            '\\' => normal.push(chars.next().unwrap_or('\\')),
            '_' | '^' => {
                let level = if c == '_' { Level::Sub } else { Level::Sup };
                let mut script = String::new();
                if chars.peek() == Some(&'{') {
                    chars.next();
                    while let Some(d) = chars.next() {
                        match d {
                            '}' => break,
                            '\\' => script.push(chars.next().unwrap_or('\\')),
                            d => script.push(d),
                        }
                    }
                } else {
                    if let Some(&d) = chars.peek() {
                        if matches!(d, '-' | '+' | '\u{2212}') {
                            script.push(d);
                            chars.next();
                        }
                    }
                    while let Some(&d) = chars.peek() {
                        if d.is_alphanumeric() || is_combining(d) {
                            script.push(d);
                            chars.next();
                        } else {
                            break;
                        }
                    }
                    if script.is_empty() {
                        match chars.next() {
                            Some(d) => script.push(d),
                            None => {
                                normal.push(c);
                                continue;
                            }
                        }
                    }
                }
                push(&mut out, std::mem::take(&mut normal), Level::Normal);
                push(&mut out, script.replace('-', "\u{2212}"), level);
            }
            c => normal.push(c),
        }
    }
    push(&mut out, normal, Level::Normal);
    out
}

/// The text without markup (scripts inline), e.g. for searching an SVG.
pub fn plain(s: &str) -> String {
    spans(s).into_iter().map(|s| s.text).collect()
}

fn is_combining(c: char) -> bool {
    matches!(c as u32, 0x0300..=0x036F | 0x20D0..=0x20FF)
}

/// Size of scripts relative to the base size.
const SCRIPT_SIZE: f64 = 0.7;
/// Baseline shift of subscripts (down) and superscripts (up), in base ems.
const SUB_SHIFT: f64 = 0.2;
const SUP_SHIFT: f64 = 0.4;
/// Font metrics of DejaVu Sans, in ems.
const ASCENT: f64 = 0.76;
const CAP_HEIGHT: f64 = 0.73;
const DESCENT: f64 = 0.24;

/// A run of text placed relative to the start of the baseline.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Run {
    pub text: String,
    /// Horizontal offset from the text's origin, pixels.
    pub x: f64,
    /// Baseline shift, pixels, positive down.
    pub dy: f64,
    /// Em size, pixels.
    pub em: f64,
}

/// Laid-out rich text.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    pub runs: Vec<Run>,
    pub width: f64,
    /// Height above the baseline, pixels.
    pub ascent: f64,
    /// Depth below the baseline, pixels.
    pub descent: f64,
    /// Base em size.
    pub em: f64,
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
    /// Top of the tallest glyph.
    Top,
    /// Middle of the capital letters.
    Middle,
    /// Bottom of the descenders.
    Bottom,
}

impl Layout {
    /// Lays out `s` at a base em size of `em` pixels.
    pub fn new(s: &str, em: f64) -> Layout {
        let mut x = 0.0;
        let mut runs = Vec::new();
        let mut ascent = ASCENT * em;
        let mut descent = DESCENT * em;
        for span in spans(s) {
            let (size, dy) = match span.level {
                Level::Normal => (em, 0.0),
                Level::Sub => (em * SCRIPT_SIZE, SUB_SHIFT * em),
                Level::Sup => (em * SCRIPT_SIZE, -SUP_SHIFT * em),
            };
            ascent = ascent.max(ASCENT * size - dy);
            descent = descent.max(DESCENT * size + dy);
            let w = font::advance(&span.text, size);
            runs.push(Run {
                text: span.text,
                x,
                dy,
                em: size,
            });
            x += w;
        }
        Layout {
            runs,
            width: x,
            ascent,
            descent,
            em,
        }
    }

    /// Height of the text box (ascent plus descent).
    pub fn height(&self) -> f64 {
        self.ascent + self.descent
    }

    /// Where the baseline starts, relative to the anchor point, in the
    /// text's own frame (x along the text, y down).
    pub fn origin_offset(&self, h: HAlign, v: VAlign) -> [f64; 2] {
        let dx = match h {
            HAlign::Left => 0.0,
            HAlign::Center => -self.width / 2.0,
            HAlign::Right => -self.width,
        };
        let dy = match v {
            VAlign::Top => self.ascent,
            VAlign::Middle => CAP_HEIGHT * self.em / 2.0,
            VAlign::Bottom => -self.descent,
        };
        [dx, dy]
    }

    /// The screen box `[x0, y0, x1, y1]` of the (unrotated) text anchored at `at`.
    pub fn bbox(&self, at: [f64; 2], h: HAlign, v: VAlign) -> [f64; 4] {
        let [dx, dy] = self.origin_offset(h, v);
        let (x0, base) = (at[0] + dx, at[1] + dy);
        [x0, base - self.ascent, x0 + self.width, base + self.descent]
    }

    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.runs.iter().all(|r| r.text.trim().is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sp(text: &str, level: Level) -> Span {
        Span {
            text: text.into(),
            level,
        }
    }

    #[test]
    fn underscore_takes_the_following_word() {
        assert_eq!(
            spans("θ_d = 46.1°"),
            vec![
                sp("θ", Level::Normal),
                sp("d", Level::Sub),
                sp(" = 46.1°", Level::Normal)
            ]
        );
        assert_eq!(
            spans("T\u{0304}_wm"),
            vec![sp("T\u{0304}", Level::Normal), sp("wm", Level::Sub)]
        );
        assert_eq!(
            spans("γ_sl/γ"),
            vec![
                sp("γ", Level::Normal),
                sp("sl", Level::Sub),
                sp("/γ", Level::Normal)
            ]
        );
    }

    #[test]
    fn groups_signs_and_single_characters() {
        assert_eq!(
            spans("T_{wm}^{m}"),
            vec![
                sp("T", Level::Normal),
                sp("wm", Level::Sub),
                sp("m", Level::Sup)
            ]
        );
        assert_eq!(
            spans("10^-3"),
            vec![sp("10", Level::Normal), sp("\u{2212}3", Level::Sup)]
        );
        assert_eq!(
            spans("V^*_1"),
            vec![
                sp("V", Level::Normal),
                sp("*", Level::Sup),
                sp("1", Level::Sub)
            ]
        );
    }

    #[test]
    fn escapes_and_odd_input() {
        assert_eq!(spans(r"file\_name"), vec![sp("file_name", Level::Normal)]);
        assert_eq!(spans("x_"), vec![sp("x_", Level::Normal)]);
        assert_eq!(
            spans("x_{unclosed"),
            vec![sp("x", Level::Normal), sp("unclosed", Level::Sub)]
        );
        assert_eq!(spans("\\"), vec![sp("\\", Level::Normal)]);
        assert!(spans("").is_empty());
        assert_eq!(plain("θ_{dm} (deg)"), "θdm (deg)");
    }

    #[test]
    fn layout_places_scripts_after_the_base() {
        let l = Layout::new("θ_d", 20.0);
        assert_eq!(l.runs.len(), 2);
        assert!(l.runs[1].x > 5.0 && l.runs[1].dy > 0.0 && l.runs[1].em < 20.0);
        assert!(l.width > l.runs[1].x);
        let up = Layout::new("10^{3}", 20.0);
        assert!(up.ascent > l.ascent);
        assert!(Layout::new("  ", 10.0).is_empty());
    }
}
