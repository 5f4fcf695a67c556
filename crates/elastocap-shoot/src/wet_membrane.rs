//! The wet membrane's meridian, (2.23)–(2.24a), from its centre at z_c.
//!
//! The liquid (on side +j) pushes with P(z) = p - omega2 z, p the pressure at
//! the clamp level: T_wm (dpsi/ds + sin(psi)/r) = j P(z). At the triple point
//! psi = theta_wm (theta_wm > 0 rises outward: a sag under a sessile drop).
//! The Newton unknown is the meridian's arc length s_w, so a deep pouch
//! (|theta_wm| > 90 deg) is allowed; its start value comes from event
//! location (the curve reaches the start's triple-point angle).

use crate::meridian::{Meridian, N};
use crate::rk::{Outcome, RkError, Tolerance};

/// Longest wet meridian searched for the event (the clamp radius is 1).
const S_MAX: f64 = 20.0;

fn meridian(j: f64, p: f64, omega2: f64, t_wm: f64, z_c: f64) -> Meridian {
    Meridian {
        z0: z_c,
        f0: j * (p - omega2 * z_c) / t_wm,
        f1: -j * omega2 / t_wm,
    }
}

/// Wet membrane of total tension t_wm from its centre height z_c to arc length s_w.
pub fn shoot(
    j: f64,
    p: f64,
    omega2: f64,
    t_wm: f64,
    z_c: f64,
    s_w: f64,
    tol: &Tolerance,
) -> Result<Outcome<N>, RkError> {
    meridian(j, p, omega2, t_wm, z_c).shoot_to_length(s_w, tol)
}

/// Arc length at which the wet membrane reaches the tangent angle theta_wm
/// (event location; `None` if it never does).
pub fn arc_length_to_angle(
    j: f64,
    p: f64,
    omega2: f64,
    t_wm: f64,
    z_c: f64,
    theta_wm: f64,
    tol: &Tolerance,
) -> Option<f64> {
    meridian(j, p, omega2, t_wm, z_c)
        .shoot_to_angle(theta_wm, S_MAX, tol)
        .ok()
        .map(|o| o.s)
}
