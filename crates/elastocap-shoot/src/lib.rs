//! elastocap-shoot: the drop–membrane equilibrium by shooting the ODEs of
//! Appendix C — the independent cross-check of the finite-element minimizer.
//!
//! The drop (2.19) and the wet membrane (2.23) are integrated in arc length
//! (so theta_d > 90 deg is fine) with an adaptive Dormand–Prince 5(4)
//! integrator (`rk.rs`); the dry membrane is the closed-form catenoid (B3);
//! the triple point closes with (2.27) and the corrected (C1a,b) (ERRATA 1);
//! Newton on six unknowns imposes the triple point, the clamp, the volume
//! (B4) and the pre-tension (3.15). Continuation starts from the zero-gravity
//! closed form at a small volume, switches gravity on and grows the volume
//! (pseudo-arclength, so folds are detected and located), so the branch
//! followed is the one that starts at small volume. Beyond its fold `shoot`
//! returns `NoEquilibrium` with V_max and the physical reason (a pendent
//! drop detaches, a sessile one sinks into the membrane, near the closing
//! edge of Neumann's triangle the drop engulfs the membrane);
//! [`pendent_max_volume`] returns that fold. [`rigid_sessile_drop`] is the
//! rigid-plane limit (Bashforth–Adams). See docs/shooting.md.

// `!(x > 0.0)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod arclength;
mod continuation;
mod drop;
mod dry_membrane;
mod energy;
mod family;
mod meridian;
mod newton;
mod report;
mod rigid;
mod rk;
mod shape;
mod solve;
mod triple_point;
mod wet_membrane;

pub use family::{shoot_family_member, FamilyMember};
pub use rigid::{rigid_sessile_drop, RigidDrop};
pub use solve::{pendent_max_volume, shoot, MaxVolume};

use thiserror::Error;

/// Numerical settings of a shooting solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootSettings {
    /// relative tolerance of the Runge–Kutta integrator (default 1e-12)
    pub rtol: f64,
    /// absolute tolerance of the integrator (default 1e-12)
    pub atol: f64,
    /// Newton iterations allowed per solve, i.e. per continuation step (default 40)
    pub max_newton: usize,
    /// Newton stops when the max-norm of the shooting residual is below this (default 1e-12)
    pub newton_tol: f64,
    /// relative forward-difference step of the Jacobian (default 1e-7)
    pub fd_step: f64,
    /// volume at which continuation starts from the zero-gravity closed form (default 2e-3)
    pub start_volume: f64,
    /// continuation steps allowed per stage (default 400)
    pub max_continuation_steps: usize,
}

impl Default for ShootSettings {
    fn default() -> Self {
        ShootSettings {
            rtol: 1e-12,
            atol: 1e-12,
            max_newton: 40,
            newton_tol: 1e-12,
            fd_step: 1e-7,
            start_volume: 2e-3,
            max_continuation_steps: 400,
        }
    }
}

/// Why no shooting solution was returned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShootError {
    #[error(
        "membrane.material = {material}: the shooting solver handles I2 membranes only \
         (uniform equibiaxial tension, (2.11)); use material = \"i2\" or the FE solver"
    )]
    UnsupportedMaterial { material: String },
    #[error("setting {field} = {value} is invalid; allowed: {allowed}")]
    InvalidSettings {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("scene {field} = {value} is invalid; allowed: {allowed}")]
    InvalidScene {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error(
        "shooting did not converge: residual {residual:.3e} after {iterations} Newton \
         iterations; raise max_newton, loosen newton_tol or rtol, or approach the scene in \
         smaller steps (smaller volume or omega2)"
    )]
    NoConvergence { residual: f64, iterations: usize },
    #[error(
        "no equilibrium found on the branch that starts at small volume: {reason}; try a \
         smaller volume, a higher pretension or a weaker gravity (omega2)"
    )]
    NoEquilibrium { reason: String },
    #[error(
        "the shooting solve exceeded solver.time_limit_s = {seconds} s; raise the limit or \
         loosen rtol"
    )]
    TimeLimit { seconds: f64 },
}
