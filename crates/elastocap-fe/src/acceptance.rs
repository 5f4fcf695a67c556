//! The acceptance test of every converged state, independent of the
//! Newton residual: the volume is the requested one, every number is
//! finite, the state lies inside the clamp, and what holds for the scene
//! holds within what the mesh's own error estimate allows: the force
//! balance (2.27) (Young's law on a rigid plane); for one uniform I2
//! tension the pre-tension relation (3.15); for a law with T_s != T_phi
//! the meridional equilibrium (2.3a) and the natural boundary condition
//! (5.9). A state that fails is never reported as converged.

use elastocap_model::{Check, CheckFailure, MembraneLaw};

use elastocap_model::Report;

use crate::mesh_quality::valid_with;
use crate::solution::Solution;

/// Largest relative volume error of an accepted state.
pub const VOLUME_TOLERANCE: f64 = 1e-8;
/// Allowed (2.27) and (3.15) residuals, relative, as a multiple of the
/// estimated discretization error of the angles (rad) and tensions
/// (relative), with a floor.
pub const RESIDUAL_FACTOR: f64 = 50.0;
pub const RESIDUAL_FLOOR: f64 = 1e-9;
/// Without an error estimate: a coarse sanity bound on those residuals.
pub const RESIDUAL_UNESTIMATED: f64 = 5e-2;

/// The failed checks of a converged state with its report `rep` (empty: accepted).
pub fn check(sol: &Solution, rep: &Report) -> Vec<CheckFailure> {
    let mut failed = Vec::new();
    let pb = &sol.problem;
    let v: f64 = pb
        .volume_term()
        .element_values(&sol.mesh, &sol.u)
        .iter()
        .sum();
    let dv = (v - pb.target_volume).abs() / pb.target_volume;
    if !(dv <= VOLUME_TOLERANCE) {
        failed.push(CheckFailure {
            check: Check::Volume,
            value: dv,
            allowed: VOLUME_TOLERANCE,
        });
    }
    if !valid_with(&sol.mesh, &sol.u, -1.0) {
        failed.push(CheckFailure {
            check: Check::Geometry,
            value: 1.0,
            allowed: 0.0,
        });
    }
    let finite = crate::estimate::present_quantities(pb)
        .iter()
        .all(|q| rep.quantity(q).is_some_and(f64::is_finite));
    if !finite {
        failed.push(CheckFailure {
            check: Check::Finite,
            value: f64::NAN,
            allowed: 0.0,
        });
        return failed;
    }
    // (max ignores the NaN tensions of a rigid plane)
    let scale = rep.t_wm.max(rep.t_dm).max(1.0);
    let allowed = match &sol.errors {
        Some(e) => {
            let angles = e.angle_error_rad();
            let tensions = (e.of("t_wm") / rep.t_wm).max(e.of("t_dm") / rep.t_dm);
            let tensions = if tensions.is_nan() { 0.0 } else { tensions };
            (RESIDUAL_FACTOR * (angles + tensions)).max(RESIDUAL_FLOOR)
        }
        None => RESIDUAL_UNESTIMATED,
    };
    let fb = rep.force_balance_residual / scale;
    if !(fb <= allowed) {
        failed.push(CheckFailure {
            check: Check::ForceBalance,
            value: fb,
            allowed,
        });
    }
    // (3.15) assumes one uniform mechanical tension (5.13): not on a member
    // of the force-only family, whose frozen A makes the tension jump
    let uniform = sol.frozen_contact_reference.is_none();
    if uniform && rep.pretension_residual.is_finite() && !(rep.pretension_residual <= allowed) {
        failed.push(CheckFailure {
            check: Check::Pretension,
            value: rep.pretension_residual,
            allowed,
        });
    }
    // what replaces the uniform-tension relations: (2.3a) where T_s != T_phi,
    // (5.9) wherever it is not plain stretch continuity
    if let Some(m) = pb.membrane.as_ref() {
        if !m.law.equibiaxial() && !(rep.meridional_residual <= allowed) {
            failed.push(CheckFailure {
                check: Check::Meridional,
                value: rep.meridional_residual,
                allowed,
            });
        }
        let free = sol.frozen_contact_reference.is_none();
        if free && !m.uniform && !(rep.contact_residual <= allowed) {
            failed.push(CheckFailure {
                check: Check::ContactCondition,
                value: rep.contact_residual,
                allowed,
            });
        }
    }
    failed
}
