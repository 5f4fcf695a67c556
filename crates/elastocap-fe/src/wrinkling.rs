//! A membrane carries no compression: a converged state whose total
//! principal tension (mechanical (2.6) plus the surface tension of its
//! side, (A5)) is negative somewhere would wrinkle, and the axisymmetric,
//! tension-only model has no equilibrium there
//! ([`NoEquilibrium::Wrinkles`], the reason the general-membrane shooting
//! gives for the same state). An I2 membrane's tension is isotropic and
//! positive (T^m = T0^m times an area ratio); a law with T_s != T_phi can
//! go compressive in hoop, e.g. a stiff swollen wet part on a soft dry one.

use elastocap_model::NoEquilibrium;

use crate::mesh::Part;
use crate::solution::Solution;

/// The most compressive total principal tension of `sol`'s membrane,
/// element by element (midpoint stretches), when one is negative.
pub(crate) fn compressed(sol: &Solution) -> Option<NoEquilibrium> {
    let pb = &sol.state.problem;
    let mut worst: Option<(f64, f64, bool, bool)> = None;
    for e in crate::triple_point::membrane_elements(pb, &sol.state.mesh, &sol.state.u) {
        let wet = e.part == Part::Wet;
        let gamma = if wet { pb.gamma_wet } else { pb.gamma_dry };
        for (t, hoop) in [(e.t_phi + gamma, true), (e.t_s + gamma, false)] {
            if t < 0.0 && worst.is_none_or(|w| t < w.0) {
                worst = Some((t, e.r, wet, hoop));
            }
        }
    }
    worst.map(|(tension, radius, wet, hoop)| NoEquilibrium::Wrinkles {
        tension,
        radius,
        wet,
        hoop,
    })
}
