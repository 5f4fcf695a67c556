//! Derivatives of a solution's node positions (r, z) with respect to a
//! scene parameter, from the primal tangent du of a [`Sensitivity`]: what a
//! fit to a measured profile needs besides the reported quantities.
//!
//! The node maps are affine in the unknowns on the drop's guide and the
//! membrane (the apex, the vertex of a parabola through nodes 1 and 2, is
//! smooth), so central differences along du are exact to rounding for all
//! nodes but the apex, and O(h^2) there.

use crate::mesh::Curves;
use crate::sensitivity::Sensitivity;
use crate::solution::Solution;

/// d(r, z)/d parameter per node of the three curves (same order as the
/// profile: drop apex -> triple point, wet centre -> triple point, dry
/// triple point -> clamp).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveDerivatives {
    /// d(r, z)/d parameter at the drop's nodes, apex first
    pub drop: Vec<[f64; 2]>,
    /// d(r, z)/d parameter at the wet membrane's nodes, centre first
    pub wet: Vec<[f64; 2]>,
    /// d(r, z)/d parameter at the dry membrane's nodes, triple point first
    pub dry: Vec<[f64; 2]>,
}

/// The node-position derivatives of `sol` along `sens.du`.
pub fn curve_derivatives(sol: &Solution, sens: &Sensitivity) -> CurveDerivatives {
    let size = sens.du.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    // nodes move by about 1e-6 r0 along the tangent
    let h = if size > 0.0 { 1e-6 / size } else { 1.0 };
    let at = |sign: f64| -> Curves {
        let u: Vec<f64> = sol
            .state
            .u
            .iter()
            .zip(&sens.du)
            .map(|(x, d)| x + sign * h * d)
            .collect();
        sol.state.mesh.curves(&u)
    };
    let (p, m) = (at(1.0), at(-1.0));
    let diff = |a: &[[f64; 2]], b: &[[f64; 2]]| -> Vec<[f64; 2]> {
        a.iter()
            .zip(b)
            .map(|(x, y)| [(x[0] - y[0]) / (2.0 * h), (x[1] - y[1]) / (2.0 * h)])
            .collect()
    };
    CurveDerivatives {
        drop: diff(&p.drop, &m.drop),
        wet: diff(&p.wet, &m.wet),
        dry: diff(&p.dry, &m.dry),
    }
}
