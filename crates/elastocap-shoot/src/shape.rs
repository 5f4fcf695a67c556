//! One shot (Appendix C): from the shooting unknowns build the drop, the wet
//! membrane, the triple point and the dry catenoid, and measure how far the
//! shape is from an equilibrium of the scene.
//!
//! Unknowns x = [beta, s_d, z_apex, z_c, T_wm^m, s_w]: apex curvature, drop
//! arc length to the triple point, apex height, wet-membrane centre height,
//! the wet mechanical tension and the wet membrane's arc length. The drop
//! ends at s_d, defining a = r_d(s_d); the wet membrane ends at s_w.
//!
//! Residuals (uniform tension, (5.13): T_dm^m = T_wm^m = T^m):
//! 1. z_wm(s_w) - z_d(s_d)            (2.24b: same triple point)
//! 2. theta_wm - (-j theta_d + j arccos c_wm)   (2.27 with ERRATA 1)
//! 3. z_dm(1) with theta_dm = -j theta_d + j arccos c_dm   (B3 reaches the clamp)
//! 4. (V(B4) - V) / V
//! 5. (T0(3.15) - T0) / T0
//! 6. r_wm(s_w) - a                    (the wet membrane reaches the contact circle)
//!
//! For the force-only family (§4) residual 2 is replaced by theta_d - theta_d*
//! and T_dm, theta_dm follow from the balance (B1)–(B2) with T_wm.

use std::fmt;

use crate::dry_membrane::Catenoid;
use crate::meridian::{AREA, MOM, PSI, R, VOL, Z};
use crate::rk::{Crossing, RkError, Tolerance};
use crate::{drop, triple_point, wet_membrane};

pub const M: usize = 6;
pub const BETA: usize = 0;
pub const S_D: usize = 1;
pub const Z_APEX: usize = 2;
pub const Z_C: usize = 3;
pub const T_M: usize = 4;
pub const S_W: usize = 5;

/// How the triple point closes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Closure {
    /// (5.13): one mechanical tension; angles from (C1a,b) corrected.
    Uniform,
    /// §4: theta_d prescribed, T_dm^m from the force balance (stretch may jump).
    Family { theta_d: f64 },
    /// a pinned line: A (3.7) prescribed, T_dm^m from the force balance.
    Pinned { a_ref: f64 },
    /// a line sliding with the pinning force f held (`pinning.rs`):
    /// (T_wm^m)^2 - (T_dm^m)^2 = 2 T0^m lambda_phi f, angles from (C1a,b).
    Sliding { force: f64 },
}

/// The physical parameters of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Problem {
    pub j: f64,
    pub omega2: f64,
    pub volume: f64,
    pub pretension: f64,
    pub gamma_sv: f64,
    pub gamma_sl: f64,
    pub closure: Closure,
    pub tol: Tolerance,
}

/// Everything a shot measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub beta: f64,
    pub z_apex: f64,
    pub z_c: f64,
    /// pressure at the clamp level z = 0
    pub p: f64,
    pub a: f64,
    pub z_t: f64,
    pub theta_d: f64,
    /// from the integrated wet membrane
    pub theta_wm: f64,
    /// that the closure asks for (uniform case; equals theta_wm at a solution)
    pub theta_wm_closure: f64,
    pub theta_dm: f64,
    pub t_wm_m: f64,
    pub t_dm_m: f64,
    pub t_wm: f64,
    pub t_dm: f64,
    /// integrals of r ds (area / 2 pi): drop, wet, dry
    pub omega_d: f64,
    pub omega_wm: f64,
    pub omega_dm: f64,
    /// (B4)
    pub volume: f64,
    /// integral of z over the liquid volume
    pub z_moment: f64,
    /// (3.15)
    pub t0: f64,
    pub z_clamp: f64,
    /// wet membrane end (equals (a, z_t) at a solution)
    pub r_wm: f64,
    pub z_wm: f64,
}

/// Why a shot is not a usable shape (typed: continuation classifies by it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shot {
    /// a number of the shot is not finite
    NonFinite,
    /// an arc length (drop or wet membrane) <= 0
    Length,
    /// a mechanical or total tension <= 0
    Tension,
    /// the drop meridian failed (crossed the axis or the clamp radius, ...)
    Drop(RkError),
    /// the wet membrane's meridian failed
    Wet(RkError),
    /// the drop ends outside 0 < a < 1
    ContactOutside {
        /// the contact radius reached
        a: f64,
    },
    /// the drop angle left (-pi/2, pi)
    DropAngle {
        /// the drop angle reached (rad)
        theta_d: f64,
    },
    /// 1, T_wm, T_dm cannot form Neumann's triangle (2.27)
    TriangleOpen {
        /// the wet membrane's total tension
        t_wm: f64,
        /// the dry membrane's total tension
        t_dm: f64,
    },
    /// |theta_dm| >= 175 deg: the dry membrane would fold flat onto itself
    DryFold,
    /// the drop's meridian would touch itself or the needle (`touch.rs`)
    Touches(crate::touch::Touch),
}

impl Shot {
    /// The drop (or the wet membrane) reached the clamp radius: a -> 1.
    pub fn reaches_clamp(&self) -> bool {
        let crossed = |e: &RkError| {
            matches!(
                e,
                RkError::Aborted {
                    reason: Crossing::ClampRadius,
                    ..
                }
            )
        };
        match self {
            Shot::ContactOutside { a } => *a >= 1.0,
            Shot::Drop(e) | Shot::Wet(e) => crossed(e),
            _ => false,
        }
    }
}

impl fmt::Display for Shot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Shot::NonFinite => f.write_str("non-finite unknowns"),
            Shot::Length => f.write_str("an arc length <= 0"),
            Shot::Tension => f.write_str("a membrane tension <= 0"),
            Shot::Drop(e) => write!(f, "drop: {e}"),
            Shot::Wet(e) => write!(f, "wet membrane: {e}"),
            Shot::ContactOutside { a } => write!(f, "contact radius a = {a} outside (0, 1)"),
            Shot::DropAngle { theta_d } => write!(f, "drop angle {theta_d} outside (-pi/2, pi)"),
            Shot::TriangleOpen { t_wm, t_dm } => write!(
                f,
                "the tensions 1, T_wm = {t_wm}, T_dm = {t_dm} do not close Neumann's triangle"
            ),
            Shot::DryFold => {
                f.write_str("the dry membrane would fold flat onto itself (|theta_dm| >= 175 deg)")
            }
            Shot::Touches(t) => write!(f, "{t}"),
        }
    }
}

impl Problem {
    /// The scene's problem at gravity `omega2` and volume `volume`.
    pub fn new(
        scene: &elastocap_model::Scene,
        tol: Tolerance,
        omega2: f64,
        volume: f64,
        closure: Closure,
    ) -> Problem {
        Problem {
            j: scene.j(),
            omega2,
            volume,
            pretension: scene.pretension(),
            gamma_sv: scene.gamma_sv(),
            gamma_sl: scene.gamma_sl(),
            closure,
            tol,
        }
    }

    /// Build the shape for unknowns x (Err: the shot is not a usable shape).
    pub fn shape(&self, x: &[f64; M]) -> Result<Shape, Shot> {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Shot::NonFinite);
        }
        let (j, w2) = (self.j, self.omega2);
        let (beta, s_d, z_apex, z_c, t_wm_m) = (x[BETA], x[S_D], x[Z_APEX], x[Z_C], x[T_M]);
        if !(s_d > 0.0) {
            return Err(Shot::Length);
        }
        let t_wm = t_wm_m + self.gamma_sl + self.gamma_sv;
        if !(t_wm_m > 0.0 && t_wm > 0.0) {
            return Err(Shot::Tension);
        }
        let d = drop::shoot(j, beta, z_apex, w2, s_d, &self.tol).map_err(Shot::Drop)?;
        let (a, z_t, psi_d) = (d.y[R], d.y[Z], d.y[PSI]);
        if !(a > 0.0 && a < 1.0) {
            return Err(Shot::ContactOutside { a });
        }
        // drop angle with the horizontal; psi_d = -j theta_d
        let theta_d = -j * psi_d;
        if !(theta_d > -std::f64::consts::FRAC_PI_2 && theta_d < std::f64::consts::PI) {
            return Err(Shot::DropAngle { theta_d });
        }
        let p = 2.0 * beta + w2 * z_apex;
        let s_w = x[S_W];
        if !(s_w > 0.0) {
            return Err(Shot::Length);
        }
        let wm = wet_membrane::shoot(j, p, w2, t_wm, z_c, s_w, &self.tol).map_err(Shot::Wet)?;
        let theta_wm = wm.y[PSI];
        let (theta_wm_closure, theta_dm, t_dm_m, t_dm) = match self.closure {
            Closure::Uniform => {
                let t_dm = t_wm_m + 2.0 * self.gamma_sv;
                let (wm_c, dm_c) = triple_point::closure(j, theta_d, t_wm, t_dm)
                    .ok_or(Shot::TriangleOpen { t_wm, t_dm })?;
                (wm_c, dm_c, t_wm_m, t_dm)
            }
            Closure::Family { .. } | Closure::Pinned { .. } => {
                let (t_dm, dm) = triple_point::dry_from_balance(j, theta_d, theta_wm, t_wm);
                (theta_wm, dm, t_dm - 2.0 * self.gamma_sv, t_dm)
            }
            Closure::Sliding { force } => {
                let t0m = self.pretension - 2.0 * self.gamma_sv;
                let a_ref = (2.0 * wm.y[AREA] * t0m / t_wm_m).sqrt();
                let sq = t_wm_m * t_wm_m - 2.0 * t0m * (a / a_ref) * force;
                if !(sq > 0.0) {
                    return Err(Shot::Tension);
                }
                let t_dm_m = sq.sqrt();
                let t_dm = t_dm_m + 2.0 * self.gamma_sv;
                let (wm_c, dm_c) = triple_point::closure(j, theta_d, t_wm, t_dm)
                    .ok_or(Shot::TriangleOpen { t_wm, t_dm })?;
                (wm_c, dm_c, t_dm_m, t_dm)
            }
        };
        if !(t_dm_m > 0.0) {
            return Err(Shot::Tension);
        }
        let cat = Catenoid::new(a, z_t, theta_dm).ok_or(Shot::DryFold)?;
        let omega_dm = cat.area();
        // (B4) by discs along the closed meridian drop + wet membrane
        let volume = j * (wm.y[VOL] - d.y[VOL]);
        let z_moment = j * (wm.y[MOM] - d.y[MOM]);
        // (3.15) with Omega-bar (ERRATA 3)
        let t0 = 1.0 / (2.0 * wm.y[AREA] / t_wm_m + 2.0 * omega_dm / t_dm_m) + 2.0 * self.gamma_sv;
        Ok(Shape {
            beta,
            z_apex,
            z_c,
            p,
            a,
            z_t,
            theta_d,
            theta_wm,
            theta_wm_closure,
            theta_dm,
            t_wm_m,
            t_dm_m,
            t_wm,
            t_dm,
            omega_d: d.y[AREA],
            omega_wm: wm.y[AREA],
            omega_dm,
            volume,
            z_moment,
            t0,
            z_clamp: cat.z_clamp(),
            r_wm: wm.y[R],
            z_wm: wm.y[Z],
        })
    }

    /// The residuals of the shape (see the module header).
    pub fn residual_of(&self, s: &Shape) -> [f64; M] {
        let second = match self.closure {
            Closure::Uniform | Closure::Sliding { .. } => s.theta_wm - s.theta_wm_closure,
            Closure::Family { theta_d } => s.theta_d - theta_d,
            Closure::Pinned { a_ref } => {
                let t0m = self.pretension - 2.0 * self.gamma_sv;
                (2.0 * s.omega_wm * t0m / s.t_wm_m).sqrt() - a_ref
            }
        };
        [
            s.z_wm - s.z_t,
            second,
            s.z_clamp,
            (s.volume - self.volume) / self.volume,
            (s.t0 - self.pretension) / self.pretension,
            s.r_wm - s.a,
        ]
    }

    /// Complete [beta, s_d, z_apex, z_c, T^m] with the wet arc length s_w at
    /// which the wet membrane reaches the angle theta_wm (event location),
    /// or, failing that, the arc length of a spherical cap with that angle.
    pub fn with_wet_arc_length(&self, x: [f64; M - 1], theta_wm: f64) -> Result<[f64; M], Shot> {
        let (j, w2) = (self.j, self.omega2);
        let d = drop::shoot(j, x[BETA], x[Z_APEX], w2, x[S_D], &self.tol).map_err(Shot::Drop)?;
        let a = d.y[R];
        let t_wm = x[T_M] + self.gamma_sl + self.gamma_sv;
        let p = 2.0 * x[BETA] + w2 * x[Z_APEX];
        let cap = if theta_wm.abs() > 1e-8 {
            a * theta_wm.abs() / theta_wm.abs().sin()
        } else {
            a
        };
        let s_w = wet_membrane::arc_length_to_angle(j, p, w2, t_wm, x[Z_C], theta_wm, &self.tol)
            .filter(|s| s.is_finite() && *s > 0.0)
            .unwrap_or(cap);
        Ok([x[0], x[1], x[2], x[3], x[4], s_w])
    }

    /// Residuals of one shot.
    pub fn residual(&self, x: &[f64; M]) -> Result<[f64; M], Shot> {
        self.shape(x).map(|s| self.residual_of(&s))
    }
}
