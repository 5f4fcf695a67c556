//! One shot of the general membrane under gravity: the drop is no longer a
//! cap but the Young–Laplace meridian (2.19) with P(z) = 2 beta - omega2
//! (z - z_apex) (`drop.rs`, the I2 shooting's), and the wet membrane
//! carries that pressure at its own height, q = j P(z) (2.3b).
//!
//! Unknowns x = [beta, s_d, z_ap, lambda_c, A, theta_dm, lambda_s,dry]:
//! apex curvature, the drop's arc length to the triple point, the apex
//! height above the wet centre, then as in `shot.rs`. Everything is shot
//! in the frame of the wet centre (z = 0 there) and translated so that the
//! clamp is at z = 0 (only height differences enter P).
//!
//! Residuals: the six of `shot.rs` (triple point radius, (2.27a,b), (5.9),
//! the clamp r(1) = 1, the volume (B4)) and
//! 7. z_wm(A) - z_d(s_d)              (2.24b: the same triple point)

use std::f64::consts::PI;

use elastocap_model::MembraneLaw;

use super::ode::{AREA, LS, MOM, PSI, STRAIN, VOL, Z};
use super::shot::{max_norm, Membrane, Shape, System, M};
use crate::meridian;
use crate::shape::Shot;

/// Unknowns of the gravity shot.
pub const MG: usize = 7;
pub const BETA: usize = 0;
pub const S_D: usize = 1;
pub const Z_AP: usize = 2;
pub const LAMBDA_C: usize = 3;
pub const A_REF: usize = 4;
pub const THETA_DM: usize = 5;
pub const LS_DRY: usize = 6;

impl<LW: MembraneLaw, LD: MembraneLaw> System<'_, LW, LD> {
    /// The shape of unknowns x (any omega2 >= 0).
    pub fn gravity_shape(&self, x: &[f64; MG]) -> Result<Shape, Shot> {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Shot::NonFinite);
        }
        let (j, w2) = (self.j, self.omega2);
        let (beta, s_d, z_ap, lc, aa, theta_dm, ls_d) = (
            x[BETA],
            x[S_D],
            x[Z_AP],
            x[LAMBDA_C],
            x[A_REF],
            x[THETA_DM],
            x[LS_DRY],
        );
        if !(s_d > 0.0 && aa > 0.0 && aa < 1.0 && lc > 0.0 && ls_d > 0.0) {
            return Err(Shot::Length);
        }
        let d = crate::drop::shoot(j, beta, z_ap, w2, s_d, &self.tol).map_err(Shot::Drop)?;
        let (a, psi_d) = (d.y[meridian::R], d.y[meridian::PSI]);
        if !(a > 0.0 && a < 1.0) {
            return Err(Shot::ContactOutside { a });
        }
        // psi_d = -j theta_d (`drop.rs`)
        let theta_d = -j * psi_d;
        if !(theta_d > 0.0 && theta_d < PI) {
            return Err(Shot::DropAngle { theta_d });
        }
        // the pressure at the wet centre (z = 0 of this frame)
        let p_centre = 2.0 * beta + w2 * z_ap;
        let Membrane {
            centre,
            we,
            de,
            lp,
            lw,
            ld,
            inv_w,
            inv_d,
        } = self.membrane(p_centre, lc, aa, theta_dm, ls_d)?;
        // (B4) by discs along the closed meridian drop + wet membrane
        let volume = j * (we[VOL] - d.y[meridian::VOL]);
        // the first moment of the liquid about the clamp plane
        let z_c = -de[Z];
        let moment = j * (we[MOM] - d.y[meridian::MOM]) + z_c * volume;
        let tau = 2.0 * PI;
        let energy = tau * d.y[meridian::AREA]
            + w2 * moment
            + (self.gamma_sl + self.gamma_sv) * tau * we[AREA]
            + 2.0 * self.gamma_sv * tau * de[AREA]
            + tau * (we[STRAIN] + de[STRAIN]);
        let mut s = Shape {
            aa,
            beta,
            theta_d,
            a,
            // P at the clamp level, P(z) = p - omega2 z
            pressure: p_centre + w2 * z_c,
            p_centre,
            z_apex: z_ap + z_c,
            z_c,
            z_t: d.y[meridian::Z] + z_c,
            centre,
            wet_end: we,
            dry_end: de,
            theta_wm: we[PSI],
            theta_dm,
            lambda_phi: lp,
            ls_wet: we[LS],
            ls_dry: ls_d,
            wet: lw,
            dry: ld,
            invariant_wet: inv_w,
            invariant_dry: inv_d,
            volume,
            energy,
            residual: 0.0,
        };
        s.residual = max_norm(&self.gravity_residual_of(&s));
        Ok(s)
    }

    /// The seven residuals of the module header.
    pub fn gravity_residual_of(&self, s: &Shape) -> [f64; MG] {
        let r6: [f64; M] = self.residual_of(s);
        let mut r = [0.0; MG];
        r[..M].copy_from_slice(&r6);
        r[M] = (s.wet_end[Z] + s.z_c) - s.z_t;
        r
    }

    pub fn gravity_residual(&self, x: &[f64; MG]) -> Result<[f64; MG], Shot> {
        self.gravity_shape(x).map(|s| self.gravity_residual_of(&s))
    }
}

/// The gravity unknowns of a zero-gravity state: s_d = theta_d / beta and
/// the cap's apex height above the wet centre.
pub fn from_cap(s: &Shape) -> [f64; MG] {
    [
        s.beta,
        s.theta_d / s.beta,
        s.z_apex - s.z_c,
        s.centre.lambda_c,
        s.aa,
        s.theta_dm,
        s.ls_dry,
    ]
}
