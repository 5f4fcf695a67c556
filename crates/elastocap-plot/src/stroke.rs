//! Stroking a screen-space polyline with a dash pattern: clip to the plot
//! box, split into dashes ([`crate::dash`]), draw. Dotted lines are drawn as
//! round dots.

use plotters::prelude::DrawingBackend;

use crate::canvas::{Canvas, Rgb};
use crate::clip::clip_polyline;
use crate::dash::{pattern, split_dashes};
use crate::model::Dash;
use crate::PlotError;

/// Strokes `line` (logical pixels) clipped to `clip` with pattern `dash`.
pub(crate) fn dashed<DB: DrawingBackend>(
    cv: &Canvas<DB>,
    line: &[[f64; 2]],
    dash: Dash,
    color: Rgb,
    width: f64,
    clip: [f64; 4],
) -> Result<(), PlotError> {
    if !(width > 0.0 && width.is_finite()) {
        return Ok(());
    }
    let pat = pattern(dash, width);
    for piece in clip_polyline(line, clip) {
        if pat.is_empty() {
            cv.polyline(&piece.points, color, width)?;
            continue;
        }
        for d in split_dashes(&piece.points, &pat, piece.start) {
            if dash == Dash::Dotted {
                let (a, b) = (d[0], d[d.len() - 1]);
                cv.disc(
                    [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0],
                    width * 0.62,
                    color,
                )?;
            } else {
                cv.polyline(&d, color, width)?;
            }
        }
    }
    Ok(())
}
