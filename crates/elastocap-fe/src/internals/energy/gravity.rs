//! Gravitational energy of the liquid (second and third integrals of (5.1)):
//! omega^2 times the integral of z over the liquid, z up from the clamp plane.
//! The membrane's own weight is neglected, as in the paper.

use num_dual::DualNum;

use super::{liquid_side, times_dz, Density, GeoJet};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

/// Two-point Gauss–Legendre nodes on [0, 1] (weights 1/2).
fn gauss_nodes() -> [f64; 2] {
    let q = 0.5 / 3f64.sqrt();
    [0.5 - q, 0.5 + q]
}

/// omega^2 int z dV = omega^2 pi * closed-curve integral of r^2 z dz. On a
/// segment r^2 z is a cubic in the segment parameter, so two-point
/// Gauss–Legendre quadrature is exact. Closed form: k dz F with
/// F = sum_g r_g^2 z_g / 2, r_g = r_a + t_g dr, z_g = z_a + t_g dz, so for
/// x, y in {(r_a, z_a), (dr, dz)} with c = (1, t_g): dF/dr_x = sum c_x r_g z_g,
/// dF/dz_x = sum c_x r_g^2 / 2, d2F/dr_x dr_y = sum c_x c_y z_g,
/// d2F/dr_x dz_y = sum c_x c_y r_g.
#[derive(Debug, Clone, Copy)]
pub struct Gravity {
    /// the gravity number omega^2 = rho g r0^2 / gamma (2.21)
    pub omega2: f64,
    /// j = +1 sessile, -1 pendent
    pub j: f64,
}

impl Density for Gravity {
    const LOCAL: bool = false;
    const NAME: &'static str = "gravity";
    fn applies(&self, part: Part) -> bool {
        matches!(part, Part::Drop | Part::Wet)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let dz = g.xb[1] - g.xa[1];
        let mut sum = D::from(0.0);
        for t in gauss_nodes() {
            let r = g.xa[0] * (1.0 - t) + g.xb[0] * t;
            let z = g.xa[1] * (1.0 - t) + g.xb[1] * t;
            sum += r * r * z * 0.5;
        }
        sum * dz * (liquid_side(e.part, self.j) * std::f64::consts::PI * self.omega2)
    }
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        let mut f = GeoJet::zero(order, 4);
        for t in gauss_nodes() {
            let r = g.xa[0] * (1.0 - t) + g.xb[0] * t;
            let z = g.xa[1] * (1.0 - t) + g.xb[1] * t;
            f.value += r * r * z * 0.5;
            if order == Order::Value {
                continue;
            }
            let c = [1.0, t];
            for x in 0..2 {
                f.grad[2 * x] += c[x] * r * z;
                f.grad[2 * x + 1] += c[x] * r * r * 0.5;
                if order == Order::Full {
                    for y in 0..2 {
                        let cc = c[x] * c[y];
                        f.hess[2 * x][2 * y] += cc * z;
                        f.hess[2 * x][2 * y + 1] += cc * r;
                        f.hess[2 * x + 1][2 * y] += cc * r;
                    }
                }
            }
        }
        let k = liquid_side(e.part, self.j) * std::f64::consts::PI * self.omega2;
        Some(times_dz(k, g.xb[1] - g.xa[1], &f))
    }
}
