//! A rigid substrate in place of the membrane (`[substrate] rigid = true`):
//! the classical sessile or pendent drop on the plane z = 0.
//!
//! The drop's triple point is (r_T, 0) (`Mesh::drop_node`), so the contact
//! radius a = r_T is the only unknown the plane adds, and Young's law
//! cos theta_d = gamma_sv - gamma_sl emerges from dH/da = 0 as stretch
//! continuity does on a membrane. The plane's energy is that of the wetted
//! disc, (gamma_sl - gamma_sv) pi a^2 ([`SubstrateSurface`]).
//!
//! The liquid's volume and weight are the drop's midpoint-rule integrals
//! (`axis_consistent_liquid.rs`: order 2 exactly, no h^2 ln h at the axis).
//!
//! The mesh keeps the membrane's unknowns (one layout, one nested
//! iteration for both supports) on 4 + 4 plane elements (`Layout::on_rigid`;
//! the drop gets the rest, 392 of the default 400); on a rigid substrate
//! they only place the plane's nodes at z = 0, r = R, with A = a
//! ([`FlatPlane`]). That term is
//! zero at its minimum whatever the drop does and its minimum over those
//! unknowns is zero for every r_T, so it changes neither the equilibrium
//! nor the reduced Hessian of the drop (it only adds positive eigenvalues).
//! It is no physical effect and is not listed in `effects`.

use num_dual::DualNum;

use super::Density;
use crate::mesh::{Element, Geometry, Part};

/// The wetted disc: (gamma_sl - gamma_sv) pi a^2, on the first element of
/// the bare plane (its node a is the triple point).
#[derive(Debug, Clone, Copy)]
pub struct SubstrateSurface {
    /// gamma_sl - gamma_sv = -cos theta_Y (6.1)
    pub gamma_diff: f64,
}

impl Density for SubstrateSurface {
    const NAME: &'static str = "substrate_surface";
    fn applies(&self, part: Part) -> bool {
        part == Part::Bare
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        if e.index != 0 {
            return D::from(0.0);
        }
        g.xa[0] * g.xa[0] * (std::f64::consts::PI * self.gamma_diff)
    }
}

/// Name of [`FlatPlane`] (left out of `effects`).
pub const FLAT_PLANE: &str = "rigid_plane_nodes";

/// The plane's nodes held at z = 0, r = R: (1/2)(z_a^2 + (r_a - R_a)^2) for
/// node a of every element of the wetted disc and the bare plane. Node a of
/// the first bare element is the triple point: there it holds z_T (not a
/// drop unknown on a rigid substrate) at 0 and A at r_T.
#[derive(Debug, Clone, Copy)]
pub struct FlatPlane;

impl Density for FlatPlane {
    const NAME: &'static str = FLAT_PLANE;
    fn applies(&self, part: Part) -> bool {
        matches!(part, Part::Plane | Part::Bare)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, _e: &Element, g: &Geometry<D>) -> D {
        let dr = g.xa[0] - g.ra;
        (g.xa[1] * g.xa[1] + dr * dr) * 0.5
    }
}
