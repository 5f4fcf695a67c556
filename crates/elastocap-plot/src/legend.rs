//! The legend: a line sample (with its dash pattern and marker) and the
//! label of every entry, in one or more columns, in a white box.

use crate::draw::{Drawing, Geom, Role, Stroke, TextKind};
use crate::marker;
use crate::model::Style;
use crate::text::{HAlign, Layout, VAlign};

/// One legend line: its label and the style of its sample (`None`: text only).
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub label: Layout,
    pub style: Option<Style>,
}

/// Legend geometry for a font size `size`.
#[derive(Debug, Clone)]
pub(crate) struct Geometry {
    pad: f64,
    sample: f64,
    gap: f64,
    row: f64,
    col_gap: f64,
    /// Entries per column, and the columns' text widths.
    rows: usize,
    col_widths: Vec<f64>,
    /// Box width and height.
    pub size: [f64; 2],
}

impl Geometry {
    /// The box for `entries` in `columns` columns (filled column by column).
    pub fn new(entries: &[Entry], size: f64, columns: usize) -> Geometry {
        let pad = 0.3 * size;
        let sample = 2.2 * size;
        let gap = 0.4 * size;
        let col_gap = 1.0 * size;
        let row = entries
            .iter()
            .map(|e| e.label.height())
            .fold(1.2 * size, |a, h| a.max(h + 0.25 * size));
        let columns = columns.clamp(1, entries.len().max(1));
        let rows = entries.len().div_ceil(columns);
        let any_sample = entries.iter().any(|e| e.style.is_some());
        let col_widths: Vec<f64> = (0..columns)
            .map(|c| {
                entries
                    .iter()
                    .skip(c * rows)
                    .take(rows)
                    .map(|e| {
                        e.label.ink_width()
                            + if e.style.is_some() || any_sample {
                                sample + gap
                            } else {
                                0.0
                            }
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let w = 2.0 * pad
            + col_widths.iter().sum::<f64>()
            + col_gap * (columns.saturating_sub(1)) as f64;
        let h = 2.0 * pad + row * rows as f64 - 0.1 * size;
        Geometry {
            pad,
            sample,
            gap,
            row,
            col_gap,
            rows,
            col_widths,
            size: [w, h],
        }
    }

    /// The fewest columns (at most `max_columns`) that keep the box within `width`.
    pub fn fitting(entries: &[Entry], size: f64, width: f64, max_columns: usize) -> Geometry {
        let mut best = Geometry::new(entries, size, 1);
        for c in 2..=max_columns.min(entries.len()).max(1) {
            if best.size[0] <= width {
                break;
            }
            best = Geometry::new(entries, size, c);
        }
        // as many columns as fit, to keep an outside legend low
        for c in (best.col_widths.len() + 1)..=max_columns.min(entries.len()) {
            let g = Geometry::new(entries, size, c);
            if g.size[0] <= width {
                best = g;
            } else {
                break;
            }
        }
        best
    }
}

/// Draws the legend with its top left corner at `at`; returns its text box.
pub(crate) fn draw(
    d: &mut Drawing,
    g: &Geometry,
    entries: &[Entry],
    at: [f64; 2],
    color: bool,
    panel: Option<usize>,
) -> usize {
    let rect = [at[0], at[1], at[0] + g.size[0], at[1] + g.size[1]];
    let what: Vec<String> = entries
        .iter()
        .map(|e| {
            e.label
                .runs
                .iter()
                .map(|r| r.text.as_str())
                .collect::<String>()
        })
        .collect();
    let group = d.open_box(rect, TextKind::Legend, &what.join(" | "), panel);
    d.shape(
        Geom::Polygon(vec![
            [rect[0], rect[1]],
            [rect[2], rect[1]],
            [rect[2], rect[3]],
            [rect[0], rect[3]],
        ]),
        Some(Stroke {
            color: [150; 3],
            width: 0.5,
            dash: None,
            round: false,
        }),
        Some([255; 3]),
        Role::Inside { group },
    );
    let any_sample = entries.iter().any(|e| e.style.is_some());
    let mut x0 = rect[0] + g.pad;
    for (c, w) in g.col_widths.iter().enumerate() {
        for (k, e) in entries.iter().skip(c * g.rows).take(g.rows).enumerate() {
            let yc = rect[1] + g.pad + g.row * (k as f64 + 0.5) - 0.05 * e.label.size;
            let mut tx = x0;
            if let Some(style) = &e.style {
                let rgb = style.color.rgb(color);
                if style.width > 0.0 {
                    let (dash, round) = style.dash.array(style.width);
                    d.line(
                        vec![[x0, yc], [x0 + g.sample, yc]],
                        Stroke {
                            color: rgb,
                            width: style.width,
                            dash,
                            round,
                        },
                        Role::Inside { group },
                    );
                }
                if let Some(m) = &style.marker {
                    // one marker on the sample (two on a long dashed one)
                    marker::draw(d, m, [x0 + g.sample / 2.0, yc], rgb, Role::Inside { group });
                }
            }
            if e.style.is_some() || any_sample {
                tx += g.sample + g.gap;
            }
            let [dx, dy] = e.label.origin_offset(HAlign::Left, VAlign::Middle);
            d.text_in(e.label.clone(), [tx + dx, yc + dy], [0; 3], group);
        }
        x0 += w + g.col_gap;
    }
    group
}
