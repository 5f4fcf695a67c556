//! The ranges of a scene's fields, and the one-line "allowed" texts that
//! its errors quote.

use crate::error::SceneError;
pub use crate::field::MAX_MAGNITUDE;

/// Smallest total element count a scene may ask for.
pub const MIN_ELEMENTS: usize = 24;
/// Element count used when a scene has no `[mesh]` table.
pub const DEFAULT_ELEMENTS: usize = 400;
/// Smallest drop volume V/r0^3 (contact radius ~ 1e-4 r0).
pub const MIN_VOLUME: f64 = 1e-12;
/// Largest drop volume V/r0^3 a scene may give (larger drops reach the
/// clamp long before: the solvers say so as a physical outcome).
pub const MAX_VOLUME: f64 = MAX_MAGNITUDE;
/// Largest scene file read, in bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Smallest `[mesh] tolerance` (radians).
pub const MIN_TOLERANCE: f64 = 1e-12;
/// Largest `[mesh] tolerance` (radians).
pub const MAX_TOLERANCE: f64 = 0.1;
/// Largest total element count a scene may ask for.
pub const MAX_ELEMENTS: usize = 1_000_000;
/// Largest `solver.time_limit_s` (about 11.6 days).
pub const MAX_TIME_LIMIT_S: f64 = 1e6;

pub(super) const ALLOWED_TOP: &str =
    "kind, [drop], [membrane] or [substrate], [contact], [surface], \
                           [gravity], [mesh], [solver], [units]";
pub(super) const ALLOWED_KIND: &str = "\"sessile\" or \"pendent\"";
pub(super) const ALLOWED_VOLUME: &str =
    "a drop volume 1e-12 <= V/r0^3 <= 1e6 (below 1e-12 the contact radius is under 1e-4 r0)";
pub(super) const ALLOWED_PRETENSION: &str = "a pre-tension 0 < T0 <= 1e6 (and T0 > 2 gamma_sv)";
pub(super) const ALLOWED_ALPHA0: &str =
    "a scaled shear modulus 0 < alpha0 = mu t0 / gamma <= 1e6 (for \"i2\" \
     only to report the pre-stretch)";
pub(super) const ALLOWED_C1: &str = "a Mooney-Rivlin constant 0 <= c1 <= 1 (3.1)";
pub(super) const ALLOWED_WET_RATIO: &str =
    "a wet-to-dry shear modulus ratio 0 < wet_alpha0_ratio <= 1e6 (default 1: not swollen)";
pub(super) const ALLOWED_MEMBRANE_KEYS: &str = "pretension, material, c1, alpha0, wet_alpha0_ratio";
pub(super) const ALLOWED_RIGID: &str =
    "rigid = true (a rigid plane; a deformable support is a [membrane] table instead)";
pub(super) const ALLOWED_NEEDLE: &str =
    "needle = true (a drop hanging from a needle's rim; lengths by its outer radius)";
pub(super) const ALLOWED_TOLERANCE: &str =
    "an angle tolerance 1e-12 <= tolerance <= 0.1 (radians) for the estimated discretization error";
pub(super) const ALLOWED_GAMMA_SV: &str = "a membrane-air surface energy 0 <= gamma_sv <= 1e6";
pub(super) const ALLOWED_GAMMA_SL: &str =
    "a membrane-liquid surface energy gamma_sl >= 0 with |gamma_sv - gamma_sl| < 1";
pub(super) const ALLOWED_YOUNG: &str = "a Young angle strictly between 0 and 180 degrees";
pub(super) const ALLOWED_OMEGA2: &str =
    "0 <= omega2 = (r0/l_c)^2 <= 1e6 (leave [gravity] out for none)";
/// What `mesh.elements` (and `--elements`) may be.
pub const ALLOWED_ELEMENTS: &str = "a whole number of elements from 24 to 1000000";
pub(super) const ALLOWED_ITERATIONS: &str = "a whole number of Newton iterations >= 1";
pub(super) const ALLOWED_TIME_LIMIT: &str = "a wall-clock limit 0 < time_limit_s <= 1e6 seconds";

/// A scene with neither `[membrane]` nor `[substrate]`.
pub(super) const MISSING_SUPPORT: SceneError = SceneError::Missing {
    field: "membrane",
    hint: "allowed: a table [membrane] with pretension = T0 (> 0), or [substrate] with \
           rigid = true for a rigid plane",
};
