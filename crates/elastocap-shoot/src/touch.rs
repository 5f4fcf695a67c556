//! Where a drop's meridian would touch itself or the needle it hangs from:
//! the end of a needle drop's far branch (past its largest volume the neck
//! narrows until the surface pinches, or a lobe swells into another or
//! into the needle). The meridian is the polyline of the integrator's
//! accepted steps (apex to rim); a crossing of two of its non-neighbouring
//! segments, or a point inside the needle, is a touch.

/// What the meridian would touch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touch {
    /// the liquid surface itself (a pinching neck, or two lobes)
    Itself,
    /// the needle: its tip face or its outer wall
    Needle,
}

impl std::fmt::Display for Touch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Touch::Itself => "the drop's surface would touch itself",
            Touch::Needle => "the drop's surface would touch the needle",
        })
    }
}

/// Most points of the polyline examined (it is thinned to this many).
const MAX_POINTS: usize = 600;

/// Whether segments p1p2 and p3p4 cross (proper crossing or touching).
fn crosses(p1: [f64; 2], p2: [f64; 2], p3: [f64; 2], p4: [f64; 2]) -> bool {
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let d1 = orient(p3, p4, p1);
    let d2 = orient(p3, p4, p2);
    let d3 = orient(p1, p2, p3);
    let d4 = orient(p1, p2, p4);
    (d1 * d2 <= 0.0) && (d3 * d4 <= 0.0) && !(d1 == 0.0 && d2 == 0.0)
}

/// The first touch of the meridian `points` (apex first, the rim last, z
/// in any frame; `rim_z` the rim's height), `None` when it touches nothing.
/// `needle`: the drop hangs from a needle occupying r < 1 above the rim.
pub fn touch(points: &[[f64; 2]], rim_z: f64, needle: bool) -> Option<Touch> {
    let n = points.len();
    let stride = n.div_ceil(MAX_POINTS).max(1);
    let mut p: Vec<[f64; 2]> = points.iter().step_by(stride).copied().collect();
    if let Some(last) = points.last() {
        if p.last() != Some(last) {
            p.push(*last);
        }
    }
    if needle {
        // inside the needle: r < 1 above the rim plane (the rim itself excepted)
        let tol = 1e-9;
        let inside = p[..p.len().saturating_sub(1)]
            .iter()
            .any(|q| q[0] < 1.0 - tol && q[1] > rim_z + tol);
        if inside {
            return Some(Touch::Needle);
        }
    }
    // a meridian monotone in z is a graph r(z): it cannot cross itself
    let rising = p.windows(2).all(|w| w[1][1] > w[0][1]);
    let falling = p.windows(2).all(|w| w[1][1] < w[0][1]);
    if rising || falling {
        return None;
    }
    let m = p.len();
    for i in 0..m.saturating_sub(1) {
        // bounding box of segment i, for a cheap rejection
        let (a, b) = (p[i], p[i + 1]);
        let (x0, x1) = (a[0].min(b[0]), a[0].max(b[0]));
        let (y0, y1) = (a[1].min(b[1]), a[1].max(b[1]));
        for k in i + 2..m - 1 {
            let (c, d) = (p[k], p[k + 1]);
            if c[0].max(d[0]) < x0 || c[0].min(d[0]) > x1 {
                continue;
            }
            if c[1].max(d[1]) < y0 || c[1].min(d[1]) > y1 {
                continue;
            }
            if crosses(a, b, c, d) {
                return Some(Touch::Itself);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_and_the_needle() {
        // a circle arc from the apex to the rim: no touch
        let arc: Vec<[f64; 2]> = (0..=100)
            .map(|k| {
                let (t, r) = (2.0 * k as f64 / 100.0, 1.0 / 2f64.sin());
                [r * t.sin(), -r * t.cos()]
            })
            .collect();
        assert_eq!(touch(&arc, arc[100][1], true), None);
        // a drifting circle (a prolate trochoid): it crosses itself where
        // t = 3 pi / 2 -+ 3.43 (1.28 and 8.14), so t runs to 9
        let lp: Vec<[f64; 2]> = (0..=200)
            .map(|k| {
                let t = 9.0 * k as f64 / 200.0;
                [1.0 + 0.5 * t.cos() + 0.05 * t, 0.5 * t.sin()]
            })
            .collect();
        assert_eq!(touch(&lp, 0.0, false), Some(Touch::Itself));
        // a point above the rim inside r < 1
        let up = vec![[0.0, -1.0], [0.5, 0.2], [1.0, 0.0]];
        assert_eq!(touch(&up, 0.0, true), Some(Touch::Needle));
        assert_eq!(touch(&up, 0.0, false), None);
    }
}
