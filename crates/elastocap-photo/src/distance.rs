//! Orthogonal distance of an edge point to the meridian.
//!
//! A point (X, Z) in the drop's meridian half-plane (X >= 0, units of b0)
//! has its foot on the profile where (q - C(s)) . T(s) = 0; Newton on s
//! from the nearest node, the profile between nodes a cubic Hermite in
//! arclength. The signed distance d = (q - C) . N with the outward normal
//! N = (sin phi, -cos phi), positive outside the drop. Because the foot
//! is stationary, d's derivative with respect to a shape parameter is
//! -N . dC/dparameter at the fixed foot (the envelope theorem).

use crate::profile::{interpolate, Node, Profile};

/// The foot of one point on the profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// Signed distance, units of b0 (positive outside).
    pub d: f64,
    /// The profile at the foot.
    pub node: Node,
    /// Outward normal (x, z components).
    pub n: (f64, f64),
    /// The foot is the profile's last node (the point lies beyond its end).
    pub at_end: bool,
}

impl Profile {
    /// The profile at arclength `s` (clamped to its extent).
    pub fn at_arclength(&self, s: f64) -> Node {
        let last = self.nodes.len() - 1;
        if last == 0 || s <= 0.0 {
            return self.nodes[0];
        }
        let h = self.nodes[1].s;
        let k = ((s / h).floor() as usize).min(last - 1);
        let (a, b) = (&self.nodes[k], &self.nodes[k + 1]);
        let t = ((s - a.s) / (b.s - a.s)).clamp(0.0, 1.0);
        let sign = match self.side {
            crate::profile::Side::Pendant => -1.0,
            crate::profile::Side::Sessile => 1.0,
        };
        interpolate(a, b, t, sign, self.beta)
    }

    fn curvature(&self, n: &Node) -> f64 {
        let sign = match self.side {
            crate::profile::Side::Pendant => -1.0,
            crate::profile::Side::Sessile => 1.0,
        };
        let q = if n.x < 1e-300 { 1.0 } else { n.phi.sin() / n.x };
        2.0 + sign * self.beta * n.z - q
    }

    /// The nearest node to (x, z): every 8th node, then its neighbours.
    fn nearest_node(&self, x: f64, z: f64) -> usize {
        let d2 = |n: &Node| (n.x - x).powi(2) + (n.z - z).powi(2);
        let mut best = (f64::INFINITY, 0usize);
        for (k, n) in self.nodes.iter().enumerate().step_by(8) {
            let d = d2(n);
            if d < best.0 {
                best = (d, k);
            }
        }
        let lo = best.1.saturating_sub(8);
        let hi = (best.1 + 8).min(self.nodes.len() - 1);
        for k in lo..=hi {
            let d = d2(&self.nodes[k]);
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }

    /// The foot of (x, z) (x >= 0) on the profile.
    pub fn foot(&self, x: f64, z: f64) -> Foot {
        let k = self.nearest_node(x, z);
        let s_end = self.end().s;
        let mut s = self.nodes[k].s;
        let mut node = self.nodes[k];
        for _ in 0..8 {
            let (sn, cs) = node.phi.sin_cos();
            let (ex, ez) = (x - node.x, z - node.z);
            let g = ex * cs + ez * sn;
            let kappa = self.curvature(&node);
            // d/ds of (q - C) . T = -1 + kappa (q - C) . (-sin, cos)
            let gp = 1.0 - kappa * (-ex * sn + ez * cs);
            let ds = if gp > 0.1 { g / gp } else { g };
            let s_new = (s + ds).clamp(0.0, s_end);
            let moved = (s_new - s).abs();
            s = s_new;
            node = self.at_arclength(s);
            if moved < 1e-14 {
                break;
            }
        }
        let (sn, cs) = node.phi.sin_cos();
        let n = (sn, -cs);
        let d = (x - node.x) * n.0 + (z - node.z) * n.1;
        Foot {
            d,
            node,
            n,
            at_end: s >= s_end,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::profile::{Profile, Side, Stop};

    #[test]
    fn distance_to_the_unit_sphere_is_exact() {
        let p = Profile::integrate(
            Side::Sessile,
            0.0,
            Stop {
                z_max: 1.9,
                s_max: 10.0,
            },
        );
        for &(x, z) in &[(0.3, 0.1), (1.2, 1.0), (0.0, -0.5), (0.7, 0.9), (0.05, 0.8)] {
            let f = p.foot(x, z);
            let exact = (x * x + (z - 1.0f64).powi(2)).sqrt() - 1.0;
            assert!((f.d - exact).abs() < 1e-10, "{x} {z}: {} vs {exact}", f.d);
            assert!(!f.at_end);
        }
    }

    #[test]
    fn the_shape_derivative_matches_finite_differences() {
        let stop = Stop {
            z_max: 2.6,
            s_max: 10.0,
        };
        let beta = 0.3;
        let p = Profile::integrate(Side::Pendant, beta, stop);
        let h = 1e-6;
        let pp = Profile::integrate(Side::Pendant, beta + h, stop);
        let pm = Profile::integrate(Side::Pendant, beta - h, stop);
        for &(x, z) in &[(0.5, 0.1), (1.3, 1.2), (0.9, 2.3)] {
            let f = p.foot(x, z);
            let analytic = -(f.n.0 * f.node.dx + f.n.1 * f.node.dz);
            let fd = (pp.foot(x, z).d - pm.foot(x, z).d) / (2.0 * h);
            assert!((analytic - fd).abs() < 1e-6, "{x} {z}: {analytic} vs {fd}");
        }
    }
}
