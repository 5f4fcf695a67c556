//! Corners along a chain (where the drop meets the needle, the substrate,
//! its mirror image or the membrane) and the extrapolation of a branch up
//! to a line: a corner's sub-pixel position comes from the smooth parts on
//! either side of it, never from the blurred corner itself.
use std::ops::Sub;

use crate::edges::Edge;
use crate::geometry::{fit_poly, Line, Point};

/// Index of the first edge with arclength >= `s` (or the length).
pub(crate) fn index_at(edges: &[Edge], s: f64) -> usize {
    edges.partition_point(|e| e.s < s)
}

/// The signed turning angle at `k` (rad) between the chord from arclength
/// `s_k - len` to `s_k` and the chord from `s_k` to `s_k + len`; positive
/// where the outline turns like a convex object's. None near the chain's ends.
pub(crate) fn turning(edges: &[Edge], k: usize, len: f64) -> Option<f64> {
    let s = edges[k].s;
    if s - len < edges[0].s || s + len > edges[edges.len() - 1].s {
        return None;
    }
    let a = edges[index_at(edges, s - len).min(k)].p;
    let b = edges[index_at(edges, s + len).min(edges.len() - 1)].p;
    let p = edges[k].p;
    let (u, v) = (p.sub(a), b.sub(p));
    // with the outward normal n = (t.y, -t.x), a convex turn has u x v > 0
    Some(u.cross(v).atan2(u.dot(v)))
}

/// Indices of corners: local maxima of the corner strength above
/// `min_angle` (rad), at least `2 len` apart, in chain order. The strength
/// `2 turning(len) - turning(2 len)` is the kink: a smooth arc turns in
/// proportion to the chord (strength 0, however curved), a corner by its
/// angle at either scale.
pub(crate) fn corners(edges: &[Edge], len: f64, min_angle: f64) -> Vec<usize> {
    let turn: Vec<f64> = (0..edges.len())
        .map(
            |k| match (turning(edges, k, len), turning(edges, k, 2.0 * len)) {
                (Some(a), Some(b)) => 2.0 * a - b,
                _ => 0.0,
            },
        )
        .collect();
    let mut cand: Vec<usize> = (0..edges.len())
        .filter(|&k| turn[k].abs() > min_angle)
        .collect();
    cand.sort_by(|&a, &b| turn[b].abs().total_cmp(&turn[a].abs()));
    let mut kept: Vec<usize> = Vec::new();
    for k in cand {
        if kept
            .iter()
            .all(|&j| (edges[j].s - edges[k].s).abs() > 2.0 * len)
        {
            kept.push(k);
        }
    }
    kept.sort();
    kept
}

/// Extrapolate the branch `edges` (in order, ending or starting at the
/// corner) by quadratics in arclength to where it meets `line`; `from_end`
/// says the corner lies past the last point (else before the first).
pub(crate) fn extrapolate_to_line(edges: &[Edge], line: &Line, from_end: bool) -> Option<Point> {
    if edges.len() < 4 {
        return None;
    }
    let s: Vec<f64> = edges.iter().map(|e| e.s).collect();
    let xs: Vec<f64> = edges.iter().map(|e| e.p.x).collect();
    let ys: Vec<f64> = edges.iter().map(|e| e.p.y).collect();
    let deg = if s[s.len() - 1] - s[0] > 6.0 { 2 } else { 1 };
    let px = fit_poly(&s, &xs, deg)?;
    let py = fit_poly(&s, &ys, deg)?;
    let at = |t: f64| Point::new(px.eval(t), py.eval(t));
    let mut t = if from_end { s[s.len() - 1] } else { s[0] };
    for _ in 0..30 {
        let f = line.offset(at(t));
        let d = Point::new(px.slope(t), py.slope(t)).dot(line.dir.perp());
        if d.abs() < 1e-9 {
            return None;
        }
        let dt = (-f / d).clamp(-3.0, 3.0);
        t += dt;
        if dt.abs() < 1e-10 {
            break;
        }
    }
    let span = s[s.len() - 1] - s[0];
    let reach = if from_end {
        t - s[s.len() - 1]
    } else {
        s[0] - t
    };
    (reach > -0.5 * span && reach < 3.0 * span.max(4.0) && line.offset(at(t)).abs() < 1e-6)
        .then(|| at(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;

    fn chain(pts: &[Point]) -> Vec<Edge> {
        let mut s = 0.0;
        pts.iter()
            .enumerate()
            .map(|(k, &p)| {
                if k > 0 {
                    s += p.sub(pts[k - 1]).norm();
                }
                Edge {
                    p,
                    n: Point::new(0.0, 0.0),
                    curvature: 0.0,
                    blur: 1.0,
                    error: 0.01,
                    s,
                    crowded: false,
                }
            })
            .collect()
    }

    #[test]
    fn a_tight_arc_is_no_corner_a_kink_is() {
        // an arc of radius 25 px (turning 14 deg over 6 px chords): no corner
        let arc: Vec<Point> = (0..200)
            .map(|k| {
                let a = k as f64 * 0.02;
                Point::new(25.0 * a.cos(), 25.0 * a.sin())
            })
            .collect();
        assert!(corners(&chain(&arc), 6.0, 8f64.to_radians()).is_empty());
        // two straight arms meeting at 30 deg: one corner at the kink
        let mut kink: Vec<Point> = (0..60).map(|k| Point::new(k as f64 * 0.5, 0.0)).collect();
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        kink.extend((1..60).map(|k| Point::new(29.5 + k as f64 * 0.5 * c, k as f64 * 0.5 * s)));
        let e = chain(&kink);
        let found = corners(&e, 6.0, 8f64.to_radians());
        assert_eq!(found.len(), 1, "{found:?}");
        assert!((e[found[0]].p.x - 29.5).abs() < 1.0);
        // a line met by a branch: the extrapolation lands on the kink
        let line = Line {
            point: Point::new(29.5, 0.0),
            dir: Point::new(0.0, 1.0).perp(),
        };
        let p = extrapolate_to_line(&e[70..100], &line, false).unwrap();
        assert!((p.x - 29.5).abs() < 1e-6 && p.y.abs() < 1e-6, "{p:?}");
    }
}
