//! elastocap-shoot: the drop–membrane equilibrium by shooting the ODEs of
//! Appendix C — the independent cross-check of the finite-element minimizer.
//!
//! The drop (2.19) and the wet membrane (2.23) are integrated in arc length
//! (so theta_d > 90 deg is fine) with an adaptive Dormand–Prince 5(4)
//! integrator (`rk.rs`); the dry membrane is the closed-form catenoid (B3);
//! the triple point closes with (2.27) and the corrected (C1a,b) (ERRATA 1);
//! Newton on six unknowns imposes the triple point, the clamp, the volume
//! (B4) and the pre-tension (3.15). Continuation, by the workspace's one
//! path follower (`elastocap_path`), starts from the zero-gravity closed
//! form at a small volume, switches gravity on and grows the volume, so the
//! branch followed is the one that starts at small volume. Beyond its fold
//! `shoot` returns `NoEquilibrium` with the model's typed reason (a fold with
//! V_max, the clamp reached, Neumann's triangle open; `classify.rs`);
//! [`pendent_max_volume`] returns that fold. [`rigid_plane`] and
//! [`rigid_sessile_drop`] are the rigid-plane limit (Bashforth–Adams).
//! Every report carries an a-posteriori error estimate of each quantity
//! (`estimate.rs`; `None` only if its re-solve fails).
//! [`general::zero_gravity`] solves the zero-gravity drop on any
//! hyperelastic membrane law (T_s != T_phi) by shooting (2.3) in the
//! pre-stretched radius, and [`general::with_gravity`] the drop with
//! gravity on such a membrane.
//! See docs/shooting.md.

#![warn(missing_docs)]
// `!(x > 0.0)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod branch;
mod classify;
mod drop;
mod dry_membrane;
mod energy;
mod error;
mod estimate;
mod family;
pub mod general;
mod hysteresis_path;
mod max_volume;
mod membrane;
mod meridian;
mod needle;
mod newton;
mod outline;
mod pinned_plane;
mod pinning;
mod report;
mod rigid;
mod rk;
mod settings;
mod shape;
mod shoot;
mod solve;
mod stage;
mod touch;
mod triple_point;
mod wet_membrane;
mod work;

pub use error::{ShootError, Stall};
pub use family::{shoot_family_member, FamilyMember};
pub use hysteresis_path::{hysteresis_path, HysteresisPath};
pub use max_volume::{pendent_max_volume, MaxVolume};
pub use needle::{
    needle_branch, needle_drop, needle_max_volume, BranchEnd, BranchPoint, NeedleBranch,
    NeedleMaxVolume,
};
pub use newton::Cause;
pub use outline::{membrane_outline, ShootOutline};
pub use pinned_plane::{pinned_cap_angle, pinned_plane, pinned_state};
pub use pinning::{pinned_at, pinned_membrane, pinning_force, sliding_at};
pub use rigid::{rigid_plane, rigid_plane_at, rigid_sessile_drop, RigidDrop};
pub use rk::{Crossing, RkError};
pub use settings::ShootSettings;
pub use shape::Shot;
pub use shoot::shoot;
pub use touch::Touch;
