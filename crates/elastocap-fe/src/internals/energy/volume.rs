//! The liquid's volume between the drop surface and the wet membrane, the
//! constraint of (5.2) held by the multiplier p.

use num_dual::DualNum;

use super::{liquid_side, times_dz, Density, GeoJet};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

/// V = pi * closed-curve integral of r^2 dz; exact for polylines:
/// int r^2 dz over a segment = (z_b - z_a)(r_a^2 + r_a r_b + r_b^2)/3.
/// Closed form: k dz Q with Q = r_a^2 + r_a r_b + r_b^2, r_b = r_a + dr:
/// grad Q = (3 (r_a + r_b), 0, r_a + 2 r_b, 0), Hess Q = [6, 3; 3, 2] in (r_a, dr).
#[derive(Debug, Clone, Copy)]
pub struct Volume {
    /// j = +1 sessile, -1 pendent
    pub j: f64,
}

impl Density for Volume {
    const LOCAL: bool = false;
    const NAME: &'static str = "volume_constraint";
    fn applies(&self, part: Part) -> bool {
        matches!(part, Part::Drop | Part::Wet)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let (ra, rb) = (g.xa[0], g.xb[0]);
        let dz = g.xb[1] - g.xa[1];
        dz * (ra * ra + ra * rb + rb * rb)
            * (liquid_side(e.part, self.j) * std::f64::consts::PI / 3.0)
    }
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        let (ra, rb) = (g.xa[0], g.xb[0]);
        let mut q = GeoJet::zero(order, 4);
        q.value = ra * ra + ra * rb + rb * rb;
        q.grad[0] = 3.0 * (ra + rb);
        q.grad[2] = ra + 2.0 * rb;
        q.hess[0][0] = 6.0;
        q.hess[2][2] = 2.0;
        q.hess[0][2] = 3.0;
        q.hess[2][0] = 3.0;
        let k = liquid_side(e.part, self.j) * std::f64::consts::PI / 3.0;
        Some(times_dz(k, g.xb[1] - g.xa[1], &q))
    }
}
