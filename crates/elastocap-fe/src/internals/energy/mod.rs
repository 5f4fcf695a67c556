//! H_T (5.1)–(5.3) as a sum of energy terms, one per physical effect.
//!
//! A term is a [`Density`]: an element-wise function of the element's
//! geometry, written once, generically over the number type, so that the
//! same code gives the value (f64) and, through forward-mode second-order
//! dual numbers (num-dual), the exact element gradient and Hessian. A term
//! may also give its value, gradient and Hessian in the geometric variables
//! in closed form ([`Density::geometric`]); these are pulled back to the
//! local unknowns exactly ([`jet`]) and are then used everywhere except on
//! the apex element (its apex is a nonlinear function of nodes 1 and 2).
//! [`AutoDiff`] forces the num-dual path, the reference. Values alone
//! (`Order::Value`) always come from [`Density::element`] in f64. The
//! blanket [`EnergyTerm`] impl adds a term into an [`Assembly`];
//! [`add_terms`] adds several with one Hessian pull-back per element. Every
//! term's derivatives are checked against finite differences and the closed
//! forms against num-dual and a quadrature reference in tests.

pub mod autodiff;
pub mod axis_consistent_liquid;
pub mod drop_surface;
pub mod fused;
pub mod gravity;
pub mod hoop;
pub mod hyperelastic;
pub mod jet;
pub mod membrane_strain;
pub mod membrane_surface;
pub mod rigid_plane;
pub mod volume;

use nalgebra::SVector;
use num_dual::{Dual2SVec64, DualNum, DualSVec64};

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::mesh::{Element, Geometry, Mesh, Part, LOCAL, NONE};

pub use autodiff::AutoDiff;
pub use axis_consistent_liquid::{MidpointGravity, MidpointVolume};
pub use drop_surface::DropSurface;
pub use fused::{add_lagrangian, add_terms};
pub use gravity::Gravity;
pub use hyperelastic::HyperelasticStrain;
pub use jet::{GeoJet, LocalJet, GEO};
pub use membrane_strain::I2Strain;
pub use membrane_surface::MembraneSurface;
pub use rigid_plane::{FlatPlane, SubstrateSurface};
pub use volume::Volume;

/// An element-wise energy density.
pub trait Density {
    /// Name reported in the output's `effects`.
    const NAME: &'static str;
    /// The name of this instance (default [`Density::NAME`]; a term whose
    /// name depends on its parameters, such as its material, overrides it).
    fn label(&self) -> &'static str {
        Self::NAME
    }
    /// True when an element's value is its own (surface, strain energy);
    /// false when the elements split one closed-curve integral (the
    /// liquid's volume and weight), so that an element's gradient is not
    /// the physical force on its nodes.
    const LOCAL: bool = true;
    /// Whether elements of `part` carry this term.
    fn applies(&self, part: Part) -> bool;
    /// The element's contribution, as a function of its geometry.
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D;
    /// The same contribution with its derivatives up to `order` in the
    /// geometric variables (r_a, z_a, dr, dz, R_a, dR) of [`jet`], in closed
    /// form; None (the default): use num-dual on [`Density::element`].
    fn geometric(&self, _e: &Element, _g: &Geometry<f64>, _order: Order) -> Option<GeoJet> {
        None
    }
}

/// Anything that adds value, gradient and Hessian entries to an assembly.
pub trait EnergyTerm: Send + Sync {
    /// The term's name (`Density::NAME` or its instance's label; the
    /// output's `effects` lists the physical terms by it).
    fn name(&self) -> &'static str;
    /// See [`Density::LOCAL`].
    fn is_local(&self) -> bool;
    /// Add the term's value, and its gradient and Hessian entries as
    /// `asm.order` asks, at the unknowns `u` on `mesh` into `asm` (Hessian
    /// values in `pattern`'s slots).
    fn add_to(&self, mesh: &Mesh, u: &[f64], pattern: &HessianPattern, asm: &mut Assembly);
    /// This term's part of the value, per element (for reports and tests).
    fn element_values(&self, mesh: &Mesh, u: &[f64]) -> Vec<f64>;
    /// Value and gradient of one element's contribution with respect to its
    /// local unknowns (zero where the term does not apply).
    fn element_gradient(&self, e: &Element, local: &[f64; LOCAL]) -> (f64, [f64; LOCAL]);
    /// Value and derivatives up to `order` of one element's contribution
    /// with respect to its local unknowns (zero where the term does not apply).
    fn element_jet(&self, e: &Element, local: &[f64; LOCAL], order: Order) -> LocalJet;
    /// Whether elements of `part` may carry this term (default: all).
    fn applies_to(&self, _part: Part) -> bool {
        true
    }
    /// The closed form in geometric variables of element `e` at geometry
    /// `g` (None, the default: the term has none, or `e` is the apex element).
    fn element_geometric(&self, _e: &Element, _g: &Geometry<f64>, _order: Order) -> Option<GeoJet> {
        None
    }
}

impl<T: Density + Send + Sync> EnergyTerm for T {
    fn name(&self) -> &'static str {
        self.label()
    }

    fn is_local(&self) -> bool {
        T::LOCAL
    }

    fn add_to(&self, mesh: &Mesh, u: &[f64], pattern: &HessianPattern, asm: &mut Assembly) {
        let order = asm.order;
        for (ei, e) in mesh.elements.iter().enumerate() {
            if !self.applies(e.part) {
                continue;
            }
            let d = local_jet(self, e, &e.gather(u), order);
            asm.value += d.value;
            if order == Order::Value {
                continue;
            }
            let dofs = e.dofs();
            for s in 0..LOCAL {
                let k = dofs[s];
                if k != NONE {
                    asm.grad[k] += d.grad[s];
                    asm.gross[k] += d.grad[s].abs();
                }
            }
            if order == Order::Full {
                fused::scatter_hessian(dofs, &pattern.element_slots[ei], &d.hess, asm);
            }
        }
    }

    fn element_gradient(&self, e: &Element, local: &[f64; LOCAL]) -> (f64, [f64; LOCAL]) {
        let d = self.element_jet(e, local, Order::Gradient);
        (d.value, d.grad)
    }

    fn element_jet(&self, e: &Element, local: &[f64; LOCAL], order: Order) -> LocalJet {
        if !self.applies(e.part) {
            return LocalJet::zero();
        }
        local_jet(self, e, local, order)
    }

    fn applies_to(&self, part: Part) -> bool {
        self.applies(part)
    }

    fn element_geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        if e.apex || !self.applies(e.part) {
            return None;
        }
        self.geometric(e, g, order)
    }

    fn element_values(&self, mesh: &Mesh, u: &[f64]) -> Vec<f64> {
        mesh.elements
            .iter()
            .map(|e| self.element_jet(e, &e.gather(u), Order::Value).value)
            .collect()
    }
}

/// One element's local jet: the value from [`Density::element`] in f64;
/// derivatives from the closed form pulled back where the term has one (all
/// elements but the apex element), from num-dual otherwise.
fn local_jet<T: Density>(t: &T, e: &Element, local: &[f64; LOCAL], order: Order) -> LocalJet {
    let mut out = LocalJet::zero();
    if !e.apex {
        let g = jet::affine_geometry(e, local);
        if order == Order::Value {
            out.value = t.element(e, &g);
            return out;
        }
        if let Some(q) = t.geometric(e, &g, order) {
            return jet::pull_back(e, &q);
        }
    }
    match order {
        Order::Value => out.value = t.element(e, &e.geometry(local)),
        Order::Gradient => {
            let (v, g) = num_dual::gradient(
                |x: SVector<DualSVec64<LOCAL>, LOCAL>| {
                    let l: [DualSVec64<LOCAL>; LOCAL] = x.into();
                    t.element(e, &e.geometry(&l))
                },
                &SVector::from(*local),
            );
            out.value = v;
            out.grad = g.into();
        }
        Order::Full => {
            let (v, g, h) = num_dual::hessian(
                |x: SVector<Dual2SVec64<LOCAL>, LOCAL>| {
                    let l: [Dual2SVec64<LOCAL>; LOCAL] = x.into();
                    t.element(e, &e.geometry(&l))
                },
                &SVector::from(*local),
            );
            out.value = v;
            out.grad = g.into();
            for s in 0..LOCAL {
                for u in 0..LOCAL {
                    out.hess[s][u] = h[(s, u)];
                }
            }
        }
    }
    out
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

/// [`frustum_area`] with derivatives in (r_a, z_a, dr, dz): with
/// s = 2 r_a + dr and L = |(dr, dz)|, grad (s L) = L grad s + s grad L,
/// grad s = (2, 0, 1, 0), grad L = (0, 0, t), t the unit tangent, and
/// Hess (s L) = grad s grad L^T + grad L grad s^T + s Hess L with
/// Hess L = n n^T / L in (dr, dz), n the unit normal.
pub(crate) fn frustum_area_jet(g: &Geometry<f64>, order: Order) -> GeoJet {
    let pi = std::f64::consts::PI;
    let mut q = GeoJet::zero(order, 4);
    let (dr, dz) = (g.xb[0] - g.xa[0], g.xb[1] - g.xa[1]);
    let l = (dr * dr + dz * dz).sqrt();
    let s = g.xa[0] + g.xb[0];
    q.value = s * l * pi;
    if order == Order::Value {
        return q;
    }
    let (tr, tz) = (dr / l, dz / l);
    let dl = [0.0, 0.0, tr, tz];
    let ds = [2.0, 0.0, 1.0, 0.0];
    for i in 0..4 {
        q.grad[i] = pi * (l * ds[i] + s * dl[i]);
    }
    if order == Order::Full {
        let c = s / l;
        let nn = [[tz * tz, -tr * tz], [-tr * tz, tr * tr]];
        for i in 0..4 {
            for j in 0..4 {
                let hl = if i >= 2 && j >= 2 {
                    c * nn[i - 2][j - 2]
                } else {
                    0.0
                };
                q.hess[i][j] = pi * (ds[i] * dl[j] + dl[i] * ds[j] + hl);
            }
        }
    }
    q
}

/// k dz F for F(r_a, z_a, dr, dz) given as a jet (volume and gravity):
/// grad = k (dz grad F + F e_dz), Hess = k (dz Hess F + grad F e_dz^T +
/// e_dz grad F^T).
pub(crate) fn times_dz(k: f64, dz: f64, f: &GeoJet) -> GeoJet {
    const DZ: usize = 3;
    let mut q = GeoJet::zero(f.order, 4);
    q.value = dz * f.value * k;
    if f.order == Order::Value {
        return q;
    }
    for i in 0..4 {
        q.grad[i] = k * dz * f.grad[i];
    }
    q.grad[DZ] += k * f.value;
    if f.order == Order::Full {
        for i in 0..4 {
            for j in 0..4 {
                q.hess[i][j] = k * dz * f.hess[i][j];
            }
        }
        for i in 0..4 {
            q.hess[i][DZ] += k * f.grad[i];
            q.hess[DZ][i] += k * f.grad[i];
        }
    }
    q
}

/// Orientation of a liquid boundary segment in pi * (closed-curve integral):
/// the drop runs apex -> triple point, the wet membrane centre -> triple
/// point; the liquid's volume is -j pi (int_drop r^2 dz - int_wet r^2 dz).
pub(crate) fn liquid_side(part: Part, j: f64) -> f64 {
    match part {
        Part::Drop => -j,
        Part::Wet => j,
        Part::Dry | Part::Plane | Part::Bare => 0.0,
    }
}
