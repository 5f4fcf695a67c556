//! The drop's meridian, (2.19)–(2.20) in arc length from the apex.
//!
//! z up, apex at height z_apex, liquid pressure (minus outside)
//! P(z) = 2 beta - omega2 (z - z_apex). The tangent angle psi is measured
//! from the outward radial direction; the interface bounds the liquid on
//! the side -j (below it for a sessile drop), so
//! dpsi/ds + sin(psi)/r = -j P(z). At the triple point psi = -j theta_d.

use crate::meridian::{Meridian, N};
use crate::rk::{Outcome, RkError, Tolerance};

/// Drop from its apex to arc length s_d.
pub fn shoot(
    j: f64,
    beta: f64,
    z_apex: f64,
    omega2: f64,
    s_d: f64,
    tol: &Tolerance,
) -> Result<Outcome<N>, RkError> {
    Meridian {
        z0: z_apex,
        f0: -2.0 * j * beta,
        f1: j * omega2,
    }
    .shoot_to_length(s_d, tol)
}
