//! Strain energy of an I2 membrane per reference area (fourth and fifth
//! integrals of (5.1)), with the pre-stretched state as reference.
//!
//! W = (mu t0 / 2)(I2 - 3) (3.2) with the factor 1/2 of ERRATA item 4; in
//! stretches relative to the pre-stretched state and per pre-stretched
//! area, W = (T0^m / 2)(lambda_s lambda_phi)^2 up to a constant, with
//! T0^m = T0 - 2 gamma_sv (ERRATA item 6). Then T_s^m = T_phi^m =
//! T0^m lambda_s lambda_phi (2.11).

use num_dual::DualNum;

use super::{length, Density};
use crate::mesh::{Element, Geometry, Part};

/// 2 pi int W R dR over an element with r, z linear in R:
/// lambda_s = L / (R_b - R_a) is constant and lambda_phi = r / R, so the
/// integral is pi T0^m lambda_s^2 int r(R)^2 / R dR, done exactly:
/// with r = alpha + beta R, int r^2/R dR = alpha^2 ln(R_b/R_a)
/// plus 2 alpha beta (R_b - R_a) plus beta^2 (R_b^2 - R_a^2)/2; on the
/// axis element r = r_b R / R_b and the integral is r_b^2 / 2.
#[derive(Debug, Clone, Copy)]
pub struct I2Strain {
    /// T0^m = T0 - 2 gamma_sv
    pub t0m: f64,
}

impl I2Strain {
    /// int_{R_a}^{R_b} r(R)^2 / R dR for r linear in R.
    pub fn hoop_integral<D: DualNum<Primitive = f64> + Copy>(e: &Element, g: &Geometry<D>) -> D {
        let (ra, rb) = (g.xa[0], g.xb[0]);
        if e.on_axis {
            return rb * rb * 0.5;
        }
        let dr_ref = g.rb - g.ra;
        let beta = (rb - ra) / dr_ref;
        let alpha = ra - beta * g.ra;
        alpha * alpha * (g.rb / g.ra).ln()
            + alpha * beta * dr_ref * 2.0
            + beta * beta * (g.rb * g.rb - g.ra * g.ra) * 0.5
    }
}

impl Density for I2Strain {
    const NAME: &'static str = "membrane_strain_i2";
    fn applies(&self, part: Part) -> bool {
        part != Part::Drop
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let lambda_s = length(g) / (g.rb - g.ra);
        lambda_s * lambda_s * I2Strain::hoop_integral(e, g) * (std::f64::consts::PI * self.t0m)
    }
}
