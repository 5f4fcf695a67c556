//! H_T (5.1)–(5.3) as a sum of energy terms, one per physical effect.
//!
//! A term is a [`Density`]: an element-wise function of the element's
//! geometry, written once, generically over the number type, so that the
//! same code gives the value (f64) and, through forward-mode second-order
//! dual numbers (num-dual), the exact element gradient and Hessian. The
//! blanket [`EnergyTerm`] impl adds those into an [`Assembly`]. Every term's
//! derivatives are checked against finite differences in tests.

pub mod drop_surface;
pub mod gravity;
pub mod membrane_strain;
pub mod membrane_surface;
pub mod volume;

use nalgebra::SVector;
use num_dual::{Dual2SVec64, DualNum, DualSVec64};

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::mesh::{Element, Geometry, Mesh, Part, LOCAL, NONE};

pub use drop_surface::DropSurface;
pub use gravity::Gravity;
pub use membrane_strain::I2Strain;
pub use membrane_surface::MembraneSurface;
pub use volume::Volume;

/// An element-wise energy density.
pub trait Density {
    /// Name reported in the output's `effects`.
    const NAME: &'static str;
    /// True when an element's value is its own (surface, strain energy);
    /// false when the elements split one closed-curve integral (the
    /// liquid's volume and weight), so that an element's gradient is not
    /// the physical force on its nodes.
    const LOCAL: bool = true;
    /// Whether elements of `part` carry this term.
    fn applies(&self, part: Part) -> bool;
    /// The element's contribution, as a function of its geometry.
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D;
}

/// Anything that adds value, gradient and Hessian entries to an assembly.
pub trait EnergyTerm: Send + Sync {
    fn name(&self) -> &'static str;
    /// See [`Density::LOCAL`].
    fn is_local(&self) -> bool;
    fn add_to(&self, mesh: &Mesh, u: &[f64], pattern: &HessianPattern, asm: &mut Assembly);
    /// This term's part of the value, per element (for reports and tests).
    fn element_values(&self, mesh: &Mesh, u: &[f64]) -> Vec<f64>;
    /// Value and gradient of one element's contribution with respect to its
    /// local unknowns (zero where the term does not apply).
    fn element_gradient(&self, e: &Element, local: &[f64; LOCAL]) -> (f64, [f64; LOCAL]);
}

impl<T: Density + Send + Sync> EnergyTerm for T {
    fn name(&self) -> &'static str {
        T::NAME
    }

    fn is_local(&self) -> bool {
        T::LOCAL
    }

    fn add_to(&self, mesh: &Mesh, u: &[f64], pattern: &HessianPattern, asm: &mut Assembly) {
        for (ei, e) in mesh.elements.iter().enumerate() {
            if !self.applies(e.part) {
                continue;
            }
            let local = e.gather(u);
            match asm.order {
                Order::Value => {
                    asm.value += self.element(e, &e.geometry(&local));
                }
                Order::Full => {
                    let (v, g, h) = num_dual::hessian(
                        |x: SVector<Dual2SVec64<LOCAL>, LOCAL>| {
                            let l: [Dual2SVec64<LOCAL>; LOCAL] = x.into();
                            self.element(e, &e.geometry(&l))
                        },
                        &SVector::from(local),
                    );
                    asm.value += v;
                    let slots = &pattern.element_slots[ei];
                    for s in 0..LOCAL {
                        let k = e.dofs[s];
                        if k == NONE {
                            continue;
                        }
                        asm.grad[k] += g[s];
                        asm.gross[k] += g[s].abs();
                        for t in 0..LOCAL {
                            let idx = slots[s][t];
                            if idx != NONE && e.dofs[t] != NONE && e.dofs[s] <= e.dofs[t] {
                                asm.hess[idx] += h[(s, t)];
                            }
                        }
                    }
                }
            }
        }
    }

    fn element_gradient(&self, e: &Element, local: &[f64; LOCAL]) -> (f64, [f64; LOCAL]) {
        if !self.applies(e.part) {
            return (0.0, [0.0; LOCAL]);
        }
        let (v, g) = num_dual::gradient(
            |x: SVector<DualSVec64<LOCAL>, LOCAL>| {
                let l: [DualSVec64<LOCAL>; LOCAL] = x.into();
                self.element(e, &e.geometry(&l))
            },
            &SVector::from(*local),
        );
        (v, g.into())
    }

    fn element_values(&self, mesh: &Mesh, u: &[f64]) -> Vec<f64> {
        mesh.elements
            .iter()
            .map(|e| {
                if self.applies(e.part) {
                    self.element(e, &e.geometry(&e.gather(u)))
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// Segment length |x_b - x_a|.
pub(crate) fn length<D: DualNum<Primitive = f64> + Copy>(g: &Geometry<D>) -> D {
    let dr = g.xb[0] - g.xa[0];
    let dz = g.xb[1] - g.xa[1];
    (dr * dr + dz * dz).sqrt()
}

/// Lateral area of the conical frustum swept by the segment: pi (r_a + r_b) L (exact).
pub(crate) fn frustum_area<D: DualNum<Primitive = f64> + Copy>(g: &Geometry<D>) -> D {
    (g.xa[0] + g.xb[0]) * length(g) * std::f64::consts::PI
}

/// Orientation of a liquid boundary segment in pi * (closed-curve integral):
/// the drop runs apex -> triple point, the wet membrane centre -> triple
/// point; the liquid's volume is -j pi (int_drop r^2 dz - int_wet r^2 dz).
pub(crate) fn liquid_side(part: Part, j: f64) -> f64 {
    match part {
        Part::Drop => -j,
        Part::Wet => j,
        Part::Dry => 0.0,
    }
}
