//! Strain energy of an I2 membrane per reference area (fourth and fifth
//! integrals of (5.1)), with the pre-stretched state as reference.
//!
//! W = (mu t0 / 2)(I2 - 3) (3.2) with the factor 1/2 of ERRATA item 4; in
//! stretches relative to the pre-stretched state and per pre-stretched
//! area, W = (T0^m / 2)(lambda_s lambda_phi)^2 up to a constant, with
//! T0^m = T0 - 2 gamma_sv (ERRATA item 6). Then T_s^m = T_phi^m =
//! T0^m lambda_s lambda_phi (2.11).

use num_dual::{Dual2_64, DualNum};

use super::hoop::{hoop_integral, hoop_weights_jet};
use super::{length, Density, GeoJet};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

/// 2 pi int W R dR over an element with r, z linear in R:
/// lambda_s = L / (R_b - R_a) is constant and lambda_phi = r / R, so the
/// integral is pi T0^m lambda_s^2 int r(R)^2 / R dR, done exactly
/// (`hoop.rs`, a form without cancellation); on the axis element
/// r = r_b R / R_b and the integral is r_b^2 / 2.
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
        hoop_integral(ra, rb, (g.rb - g.ra) / g.ra)
    }
}

impl Density for I2Strain {
    const NAME: &'static str = "membrane_strain_i2";
    fn applies(&self, part: Part) -> bool {
        matches!(part, Part::Wet | Part::Dry)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let lambda_s = length(g) / (g.rb - g.ra);
        lambda_s * lambda_s * I2Strain::hoop_integral(e, g) * (std::f64::consts::PI * self.t0m)
    }

    /// pi T0^m P T I in (r_a, z_a, dr, dz, R_a, dR): the hoop integral
    /// I(r_a, r_b = r_a + dr, rho), rho = dR/R_a, with its rho-derivatives
    /// from `hoop_weights_jet`, times T = 1/dR^2, times P = dr^2 + dz^2 = L^2
    /// (product rule).
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        const DR: usize = 2;
        const DZ: usize = 3;
        const RA: usize = 4;
        const DREF: usize = 5;
        let (ra, rb, big_ra) = (g.xa[0], g.xb[0], g.ra);
        let (dr, dz, d_ref) = (rb - ra, g.xb[1] - g.xa[1], g.rb - g.ra);
        // I; r-derivatives in (r_a, dr) are (d/dr_a + d/dr_b, d/dr_b)
        let mut i = GeoJet::zero(order, 6);
        if e.on_axis {
            // r_b^2 / 2
            i.value = rb * rb * 0.5;
            i.grad[0] = rb;
            i.grad[DR] = rb;
            for x in [0, DR] {
                for y in [0, DR] {
                    i.hess[x][y] = 1.0;
                }
            }
        } else {
            let rho = d_ref / big_ra;
            let w = hoop_weights_jet(rho);
            // the quadratic form [r_a r_b] W [r_a r_b]^T with W = [aa ab; ab bb]
            let form = |f: fn(&Dual2_64) -> f64| {
                let (aa, ab, bb) = (f(&w[0]), f(&w[1]), f(&w[2]));
                // value, d/dr_a, d/dr_b (old variables)
                let da = 2.0 * (ra * aa + rb * ab);
                let db = 2.0 * (ra * ab + rb * bb);
                (
                    ra * ra * aa + 2.0 * ra * rb * ab + rb * rb * bb,
                    da + db,
                    db,
                )
            };
            let (value, i_ra, i_dr) = form(|d| d.re);
            let (i_rho, i_ra_rho, i_dr_rho) = form(|d| d.v1);
            i.value = value;
            // rho_x, rho_xy for x in (R_a, dR)
            let rho_x = [-rho / big_ra, 1.0 / big_ra];
            let rho_xy = [
                [2.0 * rho / (big_ra * big_ra), -1.0 / (big_ra * big_ra)],
                [-1.0 / (big_ra * big_ra), 0.0],
            ];
            i.grad[0] = i_ra;
            i.grad[DR] = i_dr;
            i.grad[RA] = i_rho * rho_x[0];
            i.grad[DREF] = i_rho * rho_x[1];
            if order == Order::Full {
                let (aa, ab, bb) = (w[0].re, w[1].re, w[2].re);
                i.hess[0][0] = 2.0 * ((aa + ab) + (ab + bb));
                i.hess[0][DR] = 2.0 * (ab + bb);
                i.hess[DR][0] = i.hess[0][DR];
                i.hess[DR][DR] = 2.0 * bb;
                let i_rho_rho = form(|d| d.v2).0;
                for (x, &vx) in [RA, DREF].iter().enumerate() {
                    for (r, i_r_rho) in [(0, i_ra_rho), (DR, i_dr_rho)] {
                        i.hess[r][vx] = i_r_rho * rho_x[x];
                        i.hess[vx][r] = i.hess[r][vx];
                    }
                    for (y, &vy) in [RA, DREF].iter().enumerate() {
                        i.hess[vx][vy] = i_rho_rho * rho_x[x] * rho_x[y] + i_rho * rho_xy[x][y];
                    }
                }
            }
        }
        // times T = 1/dR^2, then P = dr^2 + dz^2
        let t = 1.0 / (d_ref * d_ref);
        let t1 = -2.0 * t / d_ref;
        i.mul_sparse([DREF], t, [t1], [[-3.0 * t1 / d_ref]]);
        let p = dr * dr + dz * dz;
        i.mul_sparse([DR, DZ], p, [2.0 * dr, 2.0 * dz], [[2.0, 0.0], [0.0, 2.0]]);
        i.scale(std::f64::consts::PI * self.t0m);
        Some(i)
    }
}
