//! Strain energy of a general hyperelastic membrane (fourth and fifth
//! integrals of (5.1)) for any [`Law`], with the pre-stretched state as
//! reference: 2 pi int W(lambda_s, r(R)/R) R dR over each element.
//!
//! Per element r and z are linear in R, so lambda_s = L / dR is constant
//! and lambda_phi = r(R)/R varies; the integral is done by Gauss–Legendre
//! quadrature in R with [`GAUSS_POINTS`] points. The integrand is smooth on
//! every element (on the axis element r/R is constant), its quadrature
//! error O(h^6) per unit length, far below the scheme's O(h^2)
//! (docs/theory.md §9). Derivatives by num-dual in the element's geometric
//! variables, pulled back like the closed forms (`jet.rs`).

use nalgebra::SVector;
use num_dual::{Dual2SVec64, DualNum, DualSVec64};

use elastocap_model::{Law, MembraneLaw};

use super::{Density, GeoJet, GEO};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

/// Gauss–Legendre points per element.
pub const GAUSS_POINTS: usize = 3;

/// Nodes and weights of the 3-point Gauss–Legendre rule on [0, 1].
fn gauss3() -> [(f64, f64); GAUSS_POINTS] {
    let q = 0.5 * 0.6f64.sqrt();
    [
        (0.5 - q, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 + q, 5.0 / 18.0),
    ]
}

/// The strain energy of any membrane law, by quadrature; `wet` and `dry`
/// are the laws of the two parts (equal unless the wet part is swollen).
#[derive(Debug, Clone, Copy)]
pub struct HyperelasticStrain {
    /// the wet part's law
    pub wet: Law,
    /// the dry part's law
    pub dry: Law,
    /// the name in `effects` (the material's)
    pub name: &'static str,
}

impl HyperelasticStrain {
    fn law(&self, part: Part) -> &Law {
        if part == Part::Wet {
            &self.wet
        } else {
            &self.dry
        }
    }

    /// 2 pi int_{R_a}^{R_a + dR} W(lambda_s, r/R) R dR with r = r_a + t dr,
    /// R = R_a + t dR, lambda_s = |(dr, dz)| / dR.
    pub fn integral<D: DualNum<Primitive = f64> + Copy>(
        law: &Law,
        r_a: D,
        dr: D,
        dz: D,
        big_ra: D,
        d_ref: D,
    ) -> D {
        let lambda_s = (dr * dr + dz * dz).sqrt() / d_ref;
        let mut sum = D::from(0.0);
        for (t, w) in gauss3() {
            let big_r = big_ra + d_ref * t;
            let lambda_phi = (r_a + dr * t) / big_r;
            sum += law.energy(lambda_s, lambda_phi) * big_r * w;
        }
        sum * d_ref * (2.0 * std::f64::consts::PI)
    }

    /// [`HyperelasticStrain::integral`] of the geometric variables q =
    /// (r_a, z_a, dr, dz, R_a, dR) of `jet.rs`.
    fn of_geo<D: DualNum<Primitive = f64> + Copy>(law: &Law, q: &[D; GEO]) -> D {
        HyperelasticStrain::integral(law, q[0], q[2], q[3], q[4], q[5])
    }
}

impl Density for HyperelasticStrain {
    const NAME: &'static str = "membrane_strain";
    fn label(&self) -> &'static str {
        self.name
    }
    fn applies(&self, part: Part) -> bool {
        matches!(part, Part::Wet | Part::Dry)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        let (dr, dz) = (g.xb[0] - g.xa[0], g.xb[1] - g.xa[1]);
        HyperelasticStrain::integral(self.law(e.part), g.xa[0], dr, dz, g.ra, g.rb - g.ra)
    }

    /// num-dual in the six geometric variables (exact derivatives of the
    /// quadrature), pulled back by `jet::pull_back`.
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        let law = self.law(e.part);
        let q = [
            g.xa[0],
            g.xa[1],
            g.xb[0] - g.xa[0],
            g.xb[1] - g.xa[1],
            g.ra,
            g.rb - g.ra,
        ];
        let mut out = GeoJet::zero(order, GEO);
        match order {
            Order::Value => out.value = HyperelasticStrain::of_geo(law, &q),
            Order::Gradient => {
                let (v, d) = num_dual::gradient(
                    |x: SVector<DualSVec64<GEO>, GEO>| {
                        let x: [DualSVec64<GEO>; GEO] = x.into();
                        HyperelasticStrain::of_geo(law, &x)
                    },
                    &SVector::from(q),
                );
                out.value = v;
                out.grad = d.into();
            }
            Order::Full => {
                let (v, d, h) = num_dual::hessian(
                    |x: SVector<Dual2SVec64<GEO>, GEO>| {
                        let x: [Dual2SVec64<GEO>; GEO] = x.into();
                        HyperelasticStrain::of_geo(law, &x)
                    },
                    &SVector::from(q),
                );
                out.value = v;
                out.grad = d.into();
                for i in 0..GEO {
                    for k in 0..GEO {
                        out.hess[i][k] = h[(i, k)];
                    }
                }
            }
        }
        Some(out)
    }
}
