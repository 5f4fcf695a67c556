//! Clipping screen-space polylines to the plot box.
//!
//! Curves are clipped before they are dashed, so a point far outside a fixed
//! range (or a tiny value on a log axis) never produces millions of dashes.

/// A visible piece of a clipped polyline.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// Arc length along the original polyline where the piece starts (keeps a
    /// dash pattern in phase across the parts that were cut away).
    pub start: f64,
    /// The piece's points, all inside the box.
    pub points: Vec<[f64; 2]>,
}

/// Clips `line` to the box `[x0, y0, x1, y1]` (`x0 <= x1`, `y0 <= y1`) and
/// returns the visible pieces. Non-finite points break the line.
pub fn clip_polyline(line: &[[f64; 2]], rect: [f64; 4]) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::new();
    let mut current: Option<Piece> = None;
    let mut arc = 0.0;
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let finite = a.iter().chain(b.iter()).all(|v| v.is_finite());
        if !finite {
            out.extend(current.take());
            continue;
        }
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        match clip_segment(a, b, rect) {
            Some(((t0, enter), (t1, exit))) => {
                let p0 = snap(lerp(a, b, t0), enter, rect);
                let p1 = snap(lerp(a, b, t1), exit, rect);
                match current.as_mut() {
                    // Continues the previous visible segment.
                    Some(piece) if t0 == 0.0 => piece.points.push(p1),
                    _ => {
                        out.extend(current.take());
                        current = Some(Piece {
                            start: arc + t0 * len,
                            points: vec![p0, p1],
                        });
                    }
                }
                if t1 < 1.0 {
                    out.extend(current.take());
                }
            }
            None => out.extend(current.take()),
        }
        arc += len;
    }
    out.extend(current.take());
    out
}

/// Whether a point lies in the box (edges included).
pub fn inside(p: [f64; 2], rect: [f64; 4]) -> bool {
    p[0] >= rect[0] && p[0] <= rect[2] && p[1] >= rect[1] && p[1] <= rect[3]
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    if t == 0.0 {
        a
    } else if t == 1.0 {
        b
    } else {
        [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
    }
}

/// Puts a clipped end point exactly on the box edge it was clipped at (edge
/// `0..4`: left, right, bottom, top) and inside the box, whatever rounding
/// did to far-away end points.
fn snap(mut p: [f64; 2], edge: Option<usize>, rect: [f64; 4]) -> [f64; 2] {
    if let Some(e) = edge {
        let (axis, value) = [(0, rect[0]), (0, rect[2]), (1, rect[1]), (1, rect[3])][e];
        p[axis] = value;
        p[0] = p[0].clamp(rect[0], rect[2]);
        p[1] = p[1].clamp(rect[1], rect[3]);
    }
    p
}

/// An end of a clipped segment: its parameter and the box edge that cut it.
type End = (f64, Option<usize>);

/// Liang–Barsky: the parameter interval of segment `a -> b` inside the box.
fn clip_segment(a: [f64; 2], b: [f64; 2], rect: [f64; 4]) -> Option<(End, End)> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let mut t0: End = (0.0, None);
    let mut t1: End = (1.0, None);
    let checks = [
        (-d[0], a[0] - rect[0]),
        (d[0], rect[2] - a[0]),
        (-d[1], a[1] - rect[1]),
        (d[1], rect[3] - a[1]),
    ];
    for (edge, (p, q)) in checks.into_iter().enumerate() {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 && r > t0.0 {
                t0 = (r, Some(edge));
            } else if p > 0.0 && r < t1.0 {
                t1 = (r, Some(edge));
            }
        }
    }
    (t0.0 <= t1.0).then_some((t0, t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOX: [f64; 4] = [0.0, 0.0, 10.0, 10.0];

    #[test]
    fn inside_line_is_unchanged() {
        let line = [[1.0, 1.0], [5.0, 5.0], [9.0, 1.0]];
        let pieces = clip_polyline(&line, BOX);
        assert_eq!(pieces.len(), 1);
        assert_eq!(pieces[0].points, line.to_vec());
        assert_eq!(pieces[0].start, 0.0);
    }

    #[test]
    fn leaving_and_re_entering_gives_two_pieces_with_arc_length() {
        let line = [[5.0, 5.0], [15.0, 5.0], [15.0, 7.0], [5.0, 7.0]];
        let pieces = clip_polyline(&line, BOX);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0].points, vec![[5.0, 5.0], [10.0, 5.0]]);
        assert_eq!(pieces[1].points, vec![[10.0, 7.0], [5.0, 7.0]]);
        assert!((pieces[1].start - 17.0).abs() < 1e-12);
    }

    #[test]
    fn far_away_and_non_finite_points_are_harmless() {
        let line = [
            [-1e300, 5.0],
            [1e300, 5.0],
            [f64::NAN, 1.0],
            [2.0, 2.0],
            [3.0, f64::INFINITY],
        ];
        let pieces = clip_polyline(&line, BOX);
        assert_eq!(pieces.len(), 1);
        assert_eq!(pieces[0].points, vec![[0.0, 5.0], [10.0, 5.0]]);
        assert!(clip_polyline(&[[20.0, 20.0], [30.0, 30.0]], BOX).is_empty());
        assert!(clip_polyline(&[], BOX).is_empty());
    }
}
