//! The legend box: a line sample (with its dash pattern and marker) and the
//! label of every labelled curve, placed in a corner of the plot box.

use plotters::prelude::DrawingBackend;

use crate::canvas::Canvas;
use crate::model::{LegendPosition, Style};
use crate::stroke;
use crate::text::{HAlign, Layout, VAlign};
use crate::PlotError;

/// One legend line.
pub(crate) struct Entry {
    pub label: Layout,
    pub style: Style,
}

/// Legend geometry for `labels` at text size `em`.
pub(crate) struct Geometry {
    pad: f64,
    sample: f64,
    row: f64,
    /// Box width and height.
    pub size: [f64; 2],
    /// Gap between the box and the plot frame.
    pub margin: f64,
}

impl Geometry {
    pub fn new<'a>(labels: impl Iterator<Item = &'a Layout>, em: f64) -> Geometry {
        let pad = 0.45 * em;
        let sample = 2.6 * em;
        let row = 1.3 * em;
        let (mut n, mut text_w) = (0usize, 0.0f64);
        for l in labels {
            n += 1;
            text_w = text_w.max(l.width);
        }
        Geometry {
            pad,
            sample,
            row,
            size: [
                pad + sample + 0.5 * em + text_w + pad,
                pad * 0.8 * 2.0 + row * n as f64,
            ],
            margin: 0.55 * em,
        }
    }

    /// The box at a corner of `frame`.
    pub fn corner(&self, frame: [f64; 4], p: LegendPosition) -> [f64; 4] {
        let [w, h] = self.size;
        let (left, top) = match p {
            LegendPosition::UpperLeft => (true, true),
            LegendPosition::LowerLeft => (true, false),
            LegendPosition::LowerRight => (false, false),
            _ => (false, true),
        };
        let x0 = if left {
            frame[0] + self.margin
        } else {
            frame[2] - self.margin - w
        };
        let y0 = if top {
            frame[1] + self.margin
        } else {
            frame[3] - self.margin - h
        };
        [x0, y0, x0 + w, y0 + h]
    }

    /// The box for `position`; for [`LegendPosition::Best`], the corner
    /// covering the fewest `obstacles`, and how many it covers.
    pub fn place(
        &self,
        frame: [f64; 4],
        position: LegendPosition,
        obstacles: &[Vec<[f64; 2]>],
    ) -> ([f64; 4], usize) {
        match position {
            LegendPosition::Best => [
                LegendPosition::UpperRight,
                LegendPosition::UpperLeft,
                LegendPosition::LowerRight,
                LegendPosition::LowerLeft,
            ]
            .into_iter()
            .map(|p| {
                let r = self.corner(frame, p);
                (r, coverage(r, obstacles))
            })
            .enumerate()
            .min_by_key(|(i, (_, c))| (*c, *i))
            .map(|(_, rc)| rc)
            .unwrap_or((self.corner(frame, LegendPosition::UpperRight), 0)),
            p => {
                let r = self.corner(frame, p);
                (r, coverage(r, obstacles))
            }
        }
    }
}

/// Draws the legend inside `frame` (screen rectangle `[x0, y0, x1, y1]`, y
/// down). `obstacles` are the drawn curves in screen coordinates, used by
/// [`LegendPosition::Best`] to find the emptiest corner.
pub(crate) fn draw<DB: DrawingBackend>(
    cv: &Canvas<DB>,
    frame: [f64; 4],
    position: LegendPosition,
    entries: &[Entry],
    em: f64,
    obstacles: &[Vec<[f64; 2]>],
) -> Result<(), PlotError> {
    if entries.is_empty() || position == LegendPosition::None {
        return Ok(());
    }
    let g = Geometry::new(entries.iter().map(|e| &e.label), em);
    let (pad, sample, row) = (g.pad, g.sample, g.row);
    let (rect, _) = g.place(frame, position, obstacles);

    cv.rect(rect, Some([255; 3]), Some(([90; 3], 0.8)))?;
    for (i, e) in entries.iter().enumerate() {
        let yc = rect[1] + pad * 0.8 + row * (i as f64 + 0.5);
        let x0 = rect[0] + pad;
        let color = e.style.color.rgb();
        let line = [[x0, yc], [x0 + sample, yc]];
        stroke::dashed(cv, &line, e.style.dash, color, e.style.width, rect)?;
        if let Some(m) = &e.style.marker {
            crate::marker::draw(cv, m, [x0 + sample / 2.0, yc], color)?;
        }
        cv.text(
            &e.label,
            [x0 + sample + 0.5 * em, yc],
            HAlign::Left,
            VAlign::Middle,
            false,
            [0; 3],
        )?;
    }
    Ok(())
}

/// How much of the drawn curves a candidate legend rectangle would cover
/// (number of 3-pixel samples along the curves that fall inside it).
pub(crate) fn coverage(rect: [f64; 4], curves: &[Vec<[f64; 2]>]) -> usize {
    let mut n = 0;
    for line in curves {
        for w in line.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            if !len.is_finite() {
                continue;
            }
            let steps = ((len / 3.0).ceil() as usize).clamp(1, 10_000);
            for k in 0..steps {
                let t = k as f64 / steps as f64;
                let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
                if crate::clip::inside(p, rect) {
                    n += 1;
                }
            }
        }
        if let Some(p) = line.last() {
            if crate::clip::inside(*p, rect) {
                n += 1;
            }
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_counts_curve_samples_inside() {
        let curve = vec![vec![[0.0, 0.0], [30.0, 0.0]]];
        assert!(coverage([-1.0, -1.0, 10.0, 1.0], &curve) >= 3);
        assert_eq!(coverage([50.0, 50.0, 60.0, 60.0], &curve), 0);
    }
}
