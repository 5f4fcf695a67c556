//! Gravitational energy of the liquid (second and third integrals of (5.1)):
//! omega^2 times the integral of z over the liquid, z up from the clamp plane.
//! The membrane's own weight is neglected, as in the paper.

use num_dual::DualNum;

use super::{liquid_side, Density};
use crate::mesh::{Element, Geometry, Part};

/// omega^2 int z dV = omega^2 pi * closed-curve integral of r^2 z dz. On a
/// segment r^2 z is a cubic in the segment parameter, so two-point
/// Gauss–Legendre quadrature is exact.
#[derive(Debug, Clone, Copy)]
pub struct Gravity {
    pub omega2: f64,
    /// j = +1 sessile, -1 pendent
    pub j: f64,
}

impl Density for Gravity {
    const LOCAL: bool = false;
    const NAME: &'static str = "gravity";
    fn applies(&self, part: Part) -> bool {
        part != Part::Dry
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let dz = g.xb[1] - g.xa[1];
        let q = 0.5 / 3f64.sqrt();
        let mut sum = D::from(0.0);
        for t in [0.5 - q, 0.5 + q] {
            let r = g.xa[0] * (1.0 - t) + g.xb[0] * t;
            let z = g.xa[1] * (1.0 - t) + g.xb[1] * t;
            sum += r * r * z * 0.5;
        }
        sum * dz * (liquid_side(e.part, self.j) * std::f64::consts::PI * self.omega2)
    }
}
