//! The acceptance test of every converged state, independent of the
//! Newton residual: the volume is the requested one, every number is
//! finite, the state lies inside the clamp, and what holds for the scene
//! holds within what the mesh's own error estimate allows: the force
//! balance (2.27) (Young's law on a rigid plane); for one uniform I2
//! tension the pre-tension relation (3.15); for a law with T_s != T_phi
//! the meridional equilibrium (2.3a) and the natural boundary condition
//! (5.9). A state that fails is never reported as converged.

use elastocap_model::{Check, CheckFailure, MembraneLaw};

use elastocap_model::{Quantity, Report};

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
    let pb = &sol.state.problem;
    let v: f64 = pb
        .volume_term()
        .element_values(&sol.state.mesh, &sol.state.u)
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
    if !valid_with(&sol.state.mesh, &sol.state.u, -1.0) {
        failed.push(CheckFailure {
            check: Check::Geometry,
            value: 1.0,
            allowed: 0.0,
        });
    }
    let finite = crate::estimate::present_quantities(pb)
        .iter()
        .all(|q| q.of(rep).is_finite());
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
    let allowed = match &sol.estimate.errors {
        Some(e) => {
            let angles = e.angle_error_rad();
            let tensions =
                (e.of(Quantity::TWm.name()) / rep.t_wm).max(e.of(Quantity::TDm.name()) / rep.t_dm);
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
    let uniform = sol.state.frozen_contact_reference.is_none();
    if uniform && rep.pretension_residual.is_finite() && !(rep.pretension_residual <= allowed) {
        failed.push(CheckFailure {
            check: Check::Pretension,
            value: rep.pretension_residual,
            allowed,
        });
    }
    // what replaces the uniform-tension relations: (2.3a) where T_s != T_phi,
    // (5.9) wherever it is not plain stretch continuity. Both are residuals
    // of the continuum equations on the discrete state, so a discretization
    // error of their own: besides the angles' allowance, one that falls
    // like its own Richardson estimate is accepted (`converging`)
    if let Some(m) = pb.membrane.as_ref() {
        let meridional = converging(sol, rep.meridional_residual, |r| r.meridional_residual);
        let allowed_m = allowed.max(meridional);
        if !m.law.equibiaxial() && !(rep.meridional_residual <= allowed_m) {
            failed.push(CheckFailure {
                check: Check::Meridional,
                value: rep.meridional_residual,
                allowed: allowed_m,
            });
        }
        let free = sol.state.frozen_contact_reference.is_none();
        let contact = converging(sol, rep.contact_residual, |r| r.contact_residual);
        let allowed_c = allowed.max(contact);
        if free && !m.uniform && !(rep.contact_residual <= allowed_c) {
            failed.push(CheckFailure {
                check: Check::ContactCondition,
                value: rep.contact_residual,
                allowed: allowed_c,
            });
        }
    }
    failed
}

/// The allowance of a residual `r_h` that vanishes with the mesh: its own
/// order-2 Richardson estimate |r_2h - r_h| / 3 from the next coarser
/// level, times 3 (the factor `verify` gives estimates). A residual passes
/// when it falls by at least a factor 2 per halving of h (a residual that
/// does not fall is no discretization error); 0 without a coarser level.
/// Measured: neo-Hookean swollen 0.01 (wet shear modulus 1/100 of the dry),
/// (5.9) residual 1.9e-3 at 400 and 1.2e-4 at 1600 elements (order 2.0)
/// while 50 times the angle estimates allow 5.2e-4 and 3.3e-5: the soft
/// wet side's stretches carry the surface tensions' O(h^2) at a mechanical
/// tension 50 times smaller than theirs.
/// With the next coarser level at an element ratio rho other than 2 (the
/// three-quarter level of the estimate, `solver::level_layouts`) the
/// estimate is |r_c - r_h| / (rho^2 - 1).
fn converging(sol: &Solution, r_h: f64, of: impl Fn(&Report) -> f64) -> f64 {
    match sol.estimate.coarser.first() {
        Some(level) => {
            let r_c = of(&level.report);
            let rho = sol.elements() as f64 / level.elements as f64;
            if r_c.is_finite() && r_h.is_finite() && rho > 1.0 {
                3.0 * (r_c - r_h).abs() / (rho * rho - 1.0)
            } else {
                0.0
            }
        }
        None => 0.0,
    }
}
