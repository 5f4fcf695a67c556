//! A pinned contact line (`[contact] pinned = true`): the constraint
//! A = A_pin on a membrane, a = a_pin on a rigid plane, and its KKT
//! multiplier, the pinning force (docs/theory.md §12, docs/pinned.md).
//!
//! Newton solves the bordered KKT system of min H_T subject to V = V0 and
//! u_k = x_pin, k = [`crate::mesh::Layout::pinned_unknown`], with the pin's
//! multiplier mu as one more unknown beside p. The pin's row is
//! [e_k^T 0 0] with right-hand side x_pin - u_k = 0 (every start is
//! relabelled to x_pin), so du_k = 0 and eliminating it replaces row and
//! column k of W by the identity's (`newton.rs`, as for the frozen A of
//! `family`); mu is then row k of the Lagrangian's stationarity,
//!
//!   mu = dL/du_k = d(E - p (V - V0))/du_k,
//!
//! which is dH_T*/dx_pin, the derivative of the constrained minimum energy
//! in the pinned coordinate (the envelope theorem; tested against a
//! central difference of H_T*). At a state one Newton correction (du, dp)
//! short of the discrete solution, mu + (W du)_k is the next Newton
//! value: the algebraic floor of the force (`algebraic.rs`) re-evaluates
//! mu at u + du, which is that.
//!
//! The pinning force per unit current length, positive when the line
//! would advance: f = -mu / (2 pi a). On a membrane mu is the end-point
//! term (5.8e) of the first variation in A, 2 pi a (Q_wet - Q_dry); on a
//! rigid plane dH_T/da = 2 pi a (gamma_sl - gamma_sv + cos theta_d), so
//! f = cos theta_Y - cos theta_d, which the acceptance checks hold against
//! the angle of the consistent reaction (`triple_point.rs`).

use elastocap_model::{ContactReport, ContactState, Report};

use crate::assembly::{HessianPattern, Order};
use crate::mesh::Part;
use crate::solution::Solution;

/// The pin's multiplier mu = dL/du_k at `sol` (`None` when no line is held).
pub fn multiplier(sol: &Solution) -> Option<f64> {
    sol.state.frozen_contact_reference?;
    let pat = HessianPattern::new(&sol.state.mesh);
    let pb = &sol.state.problem;
    let e = pb.energy(&sol.state.mesh, &sol.state.u, &pat, Order::Gradient);
    let v = pb.liquid_volume(&sol.state.mesh, &sol.state.u, &pat, Order::Gradient);
    let k = sol.state.mesh.layout.pinned_unknown();
    Some(e.grad[k] - sol.state.p * v.grad[k])
}

/// f = -mu / (2 pi a), a the line's current radius.
pub fn pinning_force(mu: f64, contact_radius: f64) -> f64 {
    -mu / (2.0 * std::f64::consts::PI * contact_radius)
}

/// The liquid-air area of the drop: its frusta, pi (r_a + r_b) L each.
pub fn drop_area(sol: &Solution) -> f64 {
    sol.state
        .mesh
        .elements
        .iter()
        .filter(|e| e.part == Part::Drop)
        .map(|e| {
            let g = e.geometry(&e.gather(&sol.state.u));
            std::f64::consts::PI * (g.xa[0] + g.xb[0]) * g.length()
        })
        .sum()
}

/// The contact fields of a pinned scene's state (`rep` its report so far):
/// `None` for a free line or a member of `family` (a free scene).
pub fn contact_report(sol: &Solution, rep: &Report) -> Option<ContactReport> {
    sol.state.problem.pin?;
    let mu = multiplier(sol)?;
    let jump = (rep.stretch_s_wet - rep.stretch_s_dry) / rep.stretch_s_dry;
    Some(ContactReport {
        pinning_force: pinning_force(mu, rep.contact_radius),
        stretch_jump_signed: jump,
        drop_area: drop_area(sol),
        ..ContactReport::empty(sol.outcome().sliding().unwrap_or(ContactState::Pinned))
    })
}

/// On a rigid plane the held line's angle is free: in place of Young's
/// law the force balance residual is |cos theta_d - (cos theta_Y - f)|,
/// the multiplier against the angle of the consistent reaction.
pub fn plane_balance_residual(rep: &Report, cos_young: f64, force: f64) -> f64 {
    (rep.theta_d_deg.to_radians().cos() - (cos_young - force)).abs()
}
