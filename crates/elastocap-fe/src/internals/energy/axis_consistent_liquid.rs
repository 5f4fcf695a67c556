//! The liquid's volume and weight on a rigid substrate, by the midpoint
//! rule in r^2: per drop segment pi r_m^2 dz and omega^2 pi r_m^2 z_m dz,
//! r_m, z_m the segment's midpoint.
//!
//! Why not the polyline's exact integrals ([`super::Volume`],
//! [`super::Gravity`]): lifting the drop above a cut through segment k
//! (the vertical force balance of the cap, (2.27) with the plane's load)
//! gives, with the exact frustum volume pi (r_m^2 + dr^2/12) dz,
//! 2 r_m sin(phi_k) = p (r_m^2 + dr^2/12): a slope error p dr^2 / (24 r_m)
//! that grows like h^2 / r towards the axis, and integrates to an apex
//! height error ~ h^2 ln(1/h) (the zero-gravity cap converged at order
//! 1.83-1.87 rising; its error times N^2 grew by (p/24) S^2 ln 2 per
//! doubling, as this predicts). The midpoint rule's cut balance is
//! 2 r_m sin(phi_k) = p r_m^2, that of the smooth drop at the cut: the
//! error is a smooth h^2 (order 2.000) and Richardson extrapolation works.
//! The area pi (r_a + r_b) L = 2 pi r_m L is already a midpoint rule.
//!
//! Used on a rigid substrate only, where the drop is the whole liquid
//! boundary that moves (the plane z = 0 adds nothing to either integral),
//! so the membrane scenes keep their exact polyline integrals.

use num_dual::DualNum;

use super::{liquid_side, times_dz, Density, GeoJet};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

/// Name of the midpoint volume (the constraint, reported as such).
pub const MIDPOINT_VOLUME: &str = "volume_constraint";

/// V = pi sum r_m^2 dz over the drop (the constraint (5.2)).
/// Closed form: k dz Q, Q = r_m^2, r_m = r_a + dr/2: grad Q = (2 r_m, 0,
/// r_m, 0), Hess Q = [2, 1; 1, 1/2] in (r_a, dr).
#[derive(Debug, Clone, Copy)]
pub struct MidpointVolume {
    /// j = +1 sessile, -1 pendent
    pub j: f64,
}

impl Density for MidpointVolume {
    const LOCAL: bool = false;
    const NAME: &'static str = MIDPOINT_VOLUME;
    fn applies(&self, part: Part) -> bool {
        part == Part::Drop
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let rm = (g.xa[0] + g.xb[0]) * 0.5;
        let dz = g.xb[1] - g.xa[1];
        dz * rm * rm * (liquid_side(e.part, self.j) * std::f64::consts::PI)
    }
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        let rm = 0.5 * (g.xa[0] + g.xb[0]);
        let mut q = GeoJet::zero(order, 4);
        q.value = rm * rm;
        if order != Order::Value {
            q.grad[0] = 2.0 * rm;
            q.grad[2] = rm;
        }
        if order == Order::Full {
            q.hess[0][0] = 2.0;
            q.hess[0][2] = 1.0;
            q.hess[2][0] = 1.0;
            q.hess[2][2] = 0.5;
        }
        let k = liquid_side(e.part, self.j) * std::f64::consts::PI;
        Some(times_dz(k, g.xb[1] - g.xa[1], &q))
    }
}

/// omega^2 int z dV = omega^2 pi sum r_m^2 z_m dz over the drop (the
/// second and third integrals of (5.1)). Closed form: k dz F, F = r_m^2 z_m
/// with r_m = r_a + dr/2, z_m = z_a + dz/2; in (r_a, z_a, dr, dz):
/// grad F = (2 r_m z_m, r_m^2, r_m z_m, r_m^2 / 2), Hess F =
/// [[2 z_m, 2 r_m, z_m, r_m], [2 r_m, 0, r_m, 0], [z_m, r_m, z_m/2, r_m/2],
/// [r_m, 0, r_m/2, 0]].
#[derive(Debug, Clone, Copy)]
pub struct MidpointGravity {
    /// the gravity number omega^2 = rho g r0^2 / gamma (2.21)
    pub omega2: f64,
    /// j = +1 sessile, -1 pendent
    pub j: f64,
}

impl Density for MidpointGravity {
    const LOCAL: bool = false;
    const NAME: &'static str = "gravity";
    fn applies(&self, part: Part) -> bool {
        part == Part::Drop
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let rm = (g.xa[0] + g.xb[0]) * 0.5;
        let zm = (g.xa[1] + g.xb[1]) * 0.5;
        let dz = g.xb[1] - g.xa[1];
        dz * rm * rm * zm * (liquid_side(e.part, self.j) * std::f64::consts::PI * self.omega2)
    }
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        let rm = 0.5 * (g.xa[0] + g.xb[0]);
        let zm = 0.5 * (g.xa[1] + g.xb[1]);
        let mut f = GeoJet::zero(order, 4);
        f.value = rm * rm * zm;
        if order != Order::Value {
            f.grad[..4].copy_from_slice(&[2.0 * rm * zm, rm * rm, rm * zm, 0.5 * rm * rm]);
        }
        if order == Order::Full {
            let h = [
                [2.0 * zm, 2.0 * rm, zm, rm],
                [2.0 * rm, 0.0, rm, 0.0],
                [zm, rm, 0.5 * zm, 0.5 * rm],
                [rm, 0.0, 0.5 * rm, 0.0],
            ];
            for (row, hr) in f.hess.iter_mut().zip(h) {
                row[..4].copy_from_slice(&hr);
            }
        }
        let k = liquid_side(e.part, self.j) * std::f64::consts::PI * self.omega2;
        Some(times_dz(k, g.xb[1] - g.xa[1], &f))
    }
}

/// The local load of the liquid (pressure p, hydrostatic head omega^2 z) on
/// node b of drop segment (x_a, x_b), consistent with the midpoint rule:
/// the derivative of sigma pi (omega^2 r_m^2 z_m - p r_m^2) dz with respect
/// to x_b, less the node-shared parts sigma pi (omega^2 z_b - p) r_b^2 in z
/// that cancel between neighbouring segments (the closed-curve formula's
/// non-local pressure on the disc under the node). sigma is the liquid side.
pub fn node_b_load(xa: [f64; 2], xb: [f64; 2], p: f64, omega2: f64, sigma: f64) -> [f64; 2] {
    let rm = 0.5 * (xa[0] + xb[0]);
    let zm = 0.5 * (xa[1] + xb[1]);
    let dz = xb[1] - xa[1];
    let head = omega2 * xb[1] - p;
    let k = sigma * std::f64::consts::PI;
    [
        k * (omega2 * zm - p) * rm * dz,
        k * head * (rm * rm - xb[0] * xb[0]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`node_b_load`] is d/dx_b of the two terms' (gravity - p volume)
    /// element value, less the node-shared sigma pi (omega^2 z_b - p) r_b^2
    /// in z: against central differences of [`Density::element`].
    #[test]
    fn node_b_load_is_the_terms_derivative() {
        let (p, omega2) = (7.3, 10.0);
        for (j, xa, xb) in [
            (1.0, [0.31, 0.052], [0.34, 0.0]),
            (-1.0, [0.12, -0.21], [0.15, -0.19]),
        ] {
            let (v, g) = (MidpointVolume { j }, MidpointGravity { omega2, j });
            let e = Element::cartesian(Part::Drop, 3, (0.0, 0.0), false);
            let value = |b: [f64; 2]| {
                let l = [xa[0], xa[1], b[0], b[1], 0.0, 0.0];
                let geo = e.geometry(&l);
                g.element(&e, &geo) - p * v.element(&e, &geo)
            };
            let h = 1e-6;
            let mut fd = [0.0; 2];
            for (c, d) in fd.iter_mut().enumerate() {
                let (mut hi, mut lo) = (xb, xb);
                hi[c] += h;
                lo[c] -= h;
                *d = (value(hi) - value(lo)) / (2.0 * h);
            }
            let sigma = liquid_side(Part::Drop, j);
            fd[1] -= sigma * std::f64::consts::PI * (omega2 * xb[1] - p) * xb[0] * xb[0];
            let load = node_b_load(xa, xb, p, omega2, sigma);
            for c in 0..2 {
                assert!(
                    (load[c] - fd[c]).abs() <= 1e-8 * (1.0 + fd[c].abs()),
                    "{load:?} vs {fd:?}"
                );
            }
        }
    }
}
