//! Marker symbols: their outlines, where they go on a curve, and drawing them.

use plotters::prelude::DrawingBackend;

use crate::canvas::{Canvas, Rgb};
use crate::model::{Marker, MarkerShape};
use crate::PlotError;

/// Closed outline of a filled-type marker centred on `c` (screen pixels, y down).
fn outline(shape: MarkerShape, c: [f64; 2], size: f64) -> Vec<[f64; 2]> {
    let r = size / 2.0;
    let poly = |pts: &[(f64, f64)]| pts.iter().map(|(x, y)| [c[0] + x, c[1] + y]).collect();
    match shape {
        MarkerShape::Circle | MarkerShape::Cross | MarkerShape::Plus => (0..24)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 24.0;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect(),
        MarkerShape::Square => {
            let s = r * 0.88;
            poly(&[(-s, -s), (s, -s), (s, s), (-s, s)])
        }
        MarkerShape::Diamond => {
            let s = r * 1.2;
            poly(&[(0.0, -s), (s * 0.8, 0.0), (0.0, s), (-s * 0.8, 0.0)])
        }
        MarkerShape::TriangleUp => {
            let s = r * 1.15;
            poly(&[(0.0, -s), (s * 0.87, s * 0.5), (-s * 0.87, s * 0.5)])
        }
        MarkerShape::TriangleDown => {
            let s = r * 1.15;
            poly(&[(0.0, s), (s * 0.87, -s * 0.5), (-s * 0.87, -s * 0.5)])
        }
    }
}

/// Indices of the points of a screen polyline that get a marker: the first
/// drawable point, then each point at least `every_px` from the last marked one.
pub(crate) fn marked_points(points: &[[f64; 2]], every_px: f64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut last: Option<[f64; 2]> = None;
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        let far = match last {
            None => true,
            Some(q) => (p[0] - q[0]).hypot(p[1] - q[1]) >= every_px,
        };
        if far {
            out.push(i);
            last = Some(*p);
        }
    }
    out
}

/// Draws one marker at `c` (logical pixels). Open markers are white inside,
/// so they hide the line under them.
pub(crate) fn draw<DB: DrawingBackend>(
    canvas: &Canvas<DB>,
    m: &Marker,
    c: [f64; 2],
    color: Rgb,
) -> Result<(), PlotError> {
    let size = if m.size.is_finite() && m.size > 0.0 {
        m.size
    } else {
        return Ok(());
    };
    let edge = (size / 6.0).clamp(0.8, 2.0);
    let r = size / 2.0;
    match m.shape {
        MarkerShape::Cross | MarkerShape::Plus => {
            let d = if m.shape == MarkerShape::Cross {
                r * 0.85
            } else {
                r * 1.1
            };
            let (a, b) = if m.shape == MarkerShape::Cross {
                ([[-d, -d], [d, d]], [[-d, d], [d, -d]])
            } else {
                ([[-d, 0.0], [d, 0.0]], [[0.0, -d], [0.0, d]])
            };
            for seg in [a, b] {
                let pts = [
                    [c[0] + seg[0][0], c[1] + seg[0][1]],
                    [c[0] + seg[1][0], c[1] + seg[1][1]],
                ];
                canvas.polyline(&pts, color, edge * 1.2)?;
            }
            Ok(())
        }
        shape => {
            let mut pts = outline(shape, c, size);
            canvas.polygon(&pts, if m.filled { color } else { [255; 3] })?;
            pts.push(pts[0]);
            pts.push(pts[1]);
            canvas.polyline(&pts, color, edge)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_are_spaced_on_screen() {
        let line: Vec<[f64; 2]> = (0..=100).map(|i| [i as f64, 0.0]).collect();
        assert_eq!(marked_points(&line, 25.0), vec![0, 25, 50, 75, 100]);
        assert_eq!(marked_points(&line[..3], 0.0), vec![0, 1, 2]);
        let gap = [[0.0, 0.0], [f64::NAN, 0.0], [100.0, 0.0]];
        assert_eq!(marked_points(&gap, 10.0), vec![0, 2]);
    }

    #[test]
    fn outlines_are_centred() {
        for shape in [
            MarkerShape::Circle,
            MarkerShape::Square,
            MarkerShape::Diamond,
            MarkerShape::TriangleUp,
            MarkerShape::TriangleDown,
        ] {
            let o = outline(shape, [10.0, 20.0], 8.0);
            assert!(o.len() >= 3);
            for p in &o {
                assert!((p[0] - 10.0).abs() <= 6.0 && (p[1] - 20.0).abs() <= 6.0);
            }
        }
    }
}
