//! Orthogonal distance from a measured profile point to the computed
//! curves (the drop's meridian and the membrane, each a polyline through
//! the FE nodes), with its derivative with respect to the nodes — the
//! residual of a profile fit, as pendant-drop tensiometry fits its
//! Young–Laplace curve.
//!
//! The signed distance to a segment (a, b) whose foot point lies inside it
//! is s = (b - a) x (q - a) / |b - a| (positive on the left of a -> b);
//! when the foot point falls beyond an end, the distance to that node,
//! signed by the side of the segment. Moving nodes along the curve changes
//! s at second order only, so re-guided drop nodes do not disturb a fit.

use elastocap_fe::curve_sensitivity::CurveDerivatives;

use crate::measured::{ProfilePart, ProfilePoint};

/// The computed curves as two polylines: the drop (apex -> triple point)
/// and the membrane (centre -> triple point -> clamp).
#[derive(Debug, Clone, PartialEq)]
pub struct Polylines {
    /// (r, z) from the apex to the triple point
    pub drop: Vec<[f64; 2]>,
    /// (r, z) from the centre through the triple point to the clamp
    pub membrane: Vec<[f64; 2]>,
}

impl Polylines {
    /// From the solver's three curves (wet and dry share the triple point).
    pub fn new(drop: &[[f64; 2]], wet: &[[f64; 2]], dry: &[[f64; 2]]) -> Polylines {
        let mut membrane = wet.to_vec();
        membrane.extend_from_slice(&dry[1..]);
        Polylines {
            drop: drop.to_vec(),
            membrane,
        }
    }
    /// The node derivatives in the same layout.
    pub fn derivatives(d: &CurveDerivatives) -> Polylines {
        Polylines::new(&d.drop, &d.wet, &d.dry)
    }
    fn curve(&self, part: ProfilePart) -> &[[f64; 2]] {
        match part {
            ProfilePart::Drop => &self.drop,
            ProfilePart::Membrane => &self.membrane,
        }
    }
}

/// The closest point of a polyline to a measured point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// the curve the point is closest to
    pub part: ProfilePart,
    /// the segment (nodes `segment`, `segment + 1`)
    pub segment: usize,
    /// the distance to it (by r0), positive on the left of the segment's
    /// direction (the sign convention of [`segment_distance`])
    pub signed_distance: f64,
    /// d s / d a and d s / d b (a, b the segment's nodes)
    pub grad_a: [f64; 2],
    /// d s / d b (b: the segment's second node)
    pub grad_b: [f64; 2],
}

impl Closest {
    /// d s / d parameter from the node derivatives.
    pub fn derivative(&self, d: &Polylines) -> f64 {
        let c = d.curve(self.part);
        let (da, db) = (c[self.segment], c[self.segment + 1]);
        self.grad_a[0] * da[0]
            + self.grad_a[1] * da[1]
            + self.grad_b[0] * db[0]
            + self.grad_b[1] * db[1]
    }
}

fn cross(u: [f64; 2], w: [f64; 2]) -> f64 {
    u[0] * w[1] - u[1] * w[0]
}

/// The signed distance from `q` to the segment (a, b) and its gradients.
pub fn segment_distance(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, [f64; 2], [f64; 2]) {
    let e = [b[0] - a[0], b[1] - a[1]];
    let w = [q[0] - a[0], q[1] - a[1]];
    let l2 = e[0] * e[0] + e[1] * e[1];
    let l = l2.sqrt();
    if l == 0.0 {
        let d = w[0].hypot(w[1]);
        let g = if d > 0.0 {
            [-w[0] / d, -w[1] / d]
        } else {
            [0.0; 2]
        };
        return (d, g, [0.0; 2]);
    }
    let t = (e[0] * w[0] + e[1] * w[1]) / l2;
    let c = cross(e, w);
    let side = if c >= 0.0 { 1.0 } else { -1.0 };
    if t <= 0.0 || t >= 1.0 {
        // the nearer end node: s = side |q - v|
        let (v, at_b) = if t <= 0.0 { (a, false) } else { (b, true) };
        let (dx, dy) = (q[0] - v[0], q[1] - v[1]);
        let d = dx.hypot(dy);
        let g = if d > 0.0 {
            [-side * dx / d, -side * dy / d]
        } else {
            [0.0; 2]
        };
        return if at_b {
            (side * d, [0.0; 2], g)
        } else {
            (side * d, g, [0.0; 2])
        };
    }
    // s = c / l with c = e x w, e = b - a, w = q - a
    let s = c / l;
    let dc_da = [e[1] - w[1], w[0] - e[0]];
    let dc_db = [w[1], -w[0]];
    let dl_db = [e[0] / l, e[1] / l];
    let ga = [
        dc_da[0] / l + c / l2 * dl_db[0],
        dc_da[1] / l + c / l2 * dl_db[1],
    ];
    let gb = [
        dc_db[0] / l - c / l2 * dl_db[0],
        dc_db[1] / l - c / l2 * dl_db[1],
    ];
    (s, ga, gb)
}

/// The closest point to `q` on the curve(s) its part allows.
pub fn closest(q: &ProfilePoint, lines: &Polylines) -> Closest {
    let parts: &[ProfilePart] = match q.part {
        Some(ProfilePart::Drop) => &[ProfilePart::Drop],
        Some(ProfilePart::Membrane) => &[ProfilePart::Membrane],
        None => &[ProfilePart::Drop, ProfilePart::Membrane],
    };
    let p = [q.r, q.z];
    let mut best: Option<Closest> = None;
    for &part in parts {
        let c = lines.curve(part);
        for i in 0..c.len().saturating_sub(1) {
            let (s, ga, gb) = segment_distance(p, c[i], c[i + 1]);
            if best.is_none_or(|b| s.abs() < b.signed_distance.abs()) {
                best = Some(Closest {
                    part,
                    segment: i,
                    signed_distance: s,
                    grad_a: ga,
                    grad_b: gb,
                });
            }
        }
    }
    best.expect("a curve has at least one segment")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_gradients_match_central_differences() {
        let q = [0.3, 0.45];
        for (a, b) in [
            ([0.1, 0.2], [0.6, 0.3]),   // foot inside
            ([0.4, 0.1], [0.9, 0.2]),   // beyond a
            ([-0.5, 0.1], [0.1, 0.25]), // beyond b
            ([0.6, 0.3], [0.1, 0.2]),   // reversed: other side
        ] {
            let (_, ga, gb) = segment_distance(q, a, b);
            let h = 1e-6;
            for k in 0..2 {
                let mut ap = a;
                let mut am = a;
                ap[k] += h;
                am[k] -= h;
                let fd = (segment_distance(q, ap, b).0 - segment_distance(q, am, b).0) / (2.0 * h);
                assert!((fd - ga[k]).abs() < 1e-8, "d/da{k}: {fd} vs {}", ga[k]);
                let mut bp = b;
                let mut bm = b;
                bp[k] += h;
                bm[k] -= h;
                let fd = (segment_distance(q, a, bp).0 - segment_distance(q, a, bm).0) / (2.0 * h);
                assert!((fd - gb[k]).abs() < 1e-8, "d/db{k}: {fd} vs {}", gb[k]);
            }
        }
    }

    #[test]
    fn distance_to_a_polyline_is_orthogonal() {
        let lines = Polylines {
            drop: vec![[0.0, 1.0], [1.0, 1.0]],
            membrane: vec![[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]],
        };
        let c = closest(
            &ProfilePoint {
                part: None,
                r: 0.7,
                z: 0.1,
            },
            &lines,
        );
        assert_eq!(c.part, ProfilePart::Membrane);
        assert!((c.signed_distance.abs() - 0.1).abs() < 1e-15);
        let c = closest(
            &ProfilePoint {
                part: Some(ProfilePart::Drop),
                r: 0.7,
                z: 0.1,
            },
            &lines,
        );
        assert!((c.signed_distance.abs() - 0.9).abs() < 1e-15);
    }
}
