//! Marker symbols: their outlines and where they go on a curve.

use crate::draw::{Drawing, Geom, Rgb, Role, Stroke};
use crate::model::{Marker, MarkerShape};

/// Outline width of markers, points.
pub(crate) const MARKER_STROKE: f64 = 0.6;

/// Indices of the points of a page polyline that get a marker: the first
/// drawable point, then each point at least `every` points from the last marked one.
pub(crate) fn marked_points(points: &[[f64; 2]], every: f64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut last: Option<[f64; 2]> = None;
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        let far = match last {
            None => true,
            Some(q) => (p[0] - q[0]).hypot(p[1] - q[1]) >= every,
        };
        if far {
            out.push(i);
            last = Some(*p);
        }
    }
    out
}

/// Draws one marker centred on `c`. Open markers are white inside; crosses
/// and pluses are strokes.
pub(crate) fn draw(d: &mut Drawing, m: &Marker, c: [f64; 2], color: Rgb, role: Role) {
    let r = m.size.max(1.0) / 2.0;
    let stroke = Stroke {
        color,
        width: MARKER_STROKE,
        dash: None,
        round: false,
    };
    let fill = Some(if m.filled { color } else { [255; 3] });
    let poly = |pts: &[(f64, f64)]| -> Vec<[f64; 2]> {
        pts.iter()
            .map(|(x, y)| [c[0] + x * r, c[1] + y * r])
            .collect()
    };
    match m.shape {
        MarkerShape::Circle => d.shape(Geom::Circle { c, r }, Some(stroke), fill, role),
        MarkerShape::Square => d.shape(
            Geom::Polygon(poly(&[
                (-0.88, -0.88),
                (0.88, -0.88),
                (0.88, 0.88),
                (-0.88, 0.88),
            ])),
            Some(stroke),
            fill,
            role,
        ),
        MarkerShape::Diamond => d.shape(
            Geom::Polygon(poly(&[(0.0, -1.2), (0.95, 0.0), (0.0, 1.2), (-0.95, 0.0)])),
            Some(stroke),
            fill,
            role,
        ),
        MarkerShape::TriangleUp => d.shape(
            Geom::Polygon(poly(&[(0.0, -1.15), (1.0, 0.58), (-1.0, 0.58)])),
            Some(stroke),
            fill,
            role,
        ),
        MarkerShape::TriangleDown => d.shape(
            Geom::Polygon(poly(&[(0.0, 1.15), (1.0, -0.58), (-1.0, -0.58)])),
            Some(stroke),
            fill,
            role,
        ),
        MarkerShape::Cross | MarkerShape::Plus => {
            let s = Stroke {
                width: MARKER_STROKE.max(0.7),
                ..stroke
            };
            let k = if m.shape == MarkerShape::Cross {
                0.8
            } else {
                1.0
            };
            let arms: [[(f64, f64); 2]; 2] = if m.shape == MarkerShape::Cross {
                [[(-k, -k), (k, k)], [(-k, k), (k, -k)]]
            } else {
                [[(-k, 0.0), (k, 0.0)], [(0.0, -k), (0.0, k)]]
            };
            for arm in arms {
                d.line(poly(&arm), s.clone(), role);
            }
        }
    }
}

/// Half the extent of a marker (for the room it takes).
pub(crate) fn radius(m: &Marker) -> f64 {
    m.size.max(1.0) / 2.0 * 1.2 + MARKER_STROKE / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_are_spaced_and_skip_gaps() {
        let pts = [
            [0.0, 0.0],
            [1.0, 0.0],
            [f64::NAN, 0.0],
            [20.0, 0.0],
            [21.0, 0.0],
        ];
        assert_eq!(marked_points(&pts, 10.0), vec![0, 3]);
        assert_eq!(marked_points(&pts, 0.0), vec![0, 1, 3, 4]);
    }
}
