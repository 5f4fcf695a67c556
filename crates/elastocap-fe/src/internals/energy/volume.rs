//! The liquid's volume between the drop surface and the wet membrane, the
//! constraint of (5.2) held by the multiplier p.

use num_dual::DualNum;

use super::{liquid_side, Density};
use crate::mesh::{Element, Geometry, Part};

/// V = pi * closed-curve integral of r^2 dz; exact for polylines:
/// int r^2 dz over a segment = (z_b - z_a)(r_a^2 + r_a r_b + r_b^2)/3.
#[derive(Debug, Clone, Copy)]
pub struct Volume {
    /// j = +1 sessile, -1 pendent
    pub j: f64,
}

impl Density for Volume {
    const LOCAL: bool = false;
    const NAME: &'static str = "volume_constraint";
    fn applies(&self, part: Part) -> bool {
        part != Part::Dry
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let (ra, rb) = (g.xa[0], g.xb[0]);
        let dz = g.xb[1] - g.xa[1];
        dz * (ra * ra + ra * rb + rb * rb)
            * (liquid_side(e.part, self.j) * std::f64::consts::PI / 3.0)
    }
}
