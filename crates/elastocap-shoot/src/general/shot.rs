//! One shot of the zero-gravity general membrane: from the unknowns
//! x = [beta, theta_d, lambda_c, A, theta_dm, lambda_s,dry] build the
//! spherical-cap drop, the wet membrane R in [0, A] from its centre, the dry
//! membrane R in [A, 1] and measure the conditions.
//!
//! The drop is a cap (uniform pressure p = 2 beta): a = sin(theta_d)/beta.
//! Heights are fixed afterwards: the whole shape is translated so that the
//! clamp is at z = 0, and the apex placed so that the cap's edge is the
//! wet membrane's end (nothing depends on z without gravity).
//!
//! Residuals:
//! 1. r_wm(A) - a                     the membrane passes the triple point
//! 2. (2.27a) T_dm cos theta_dm - cos theta_d - T_wm cos theta_wm
//! 3. (2.27b) T_dm sin theta_dm + j sin theta_d - T_wm sin theta_wm
//! 4. (5.9)   [W/lambda_phi - T_s^m lambda_s]_wet - [...]_dry at R = A
//! 5. r_dm(1) - 1                     the clamp
//! 6. (V(B4) - V) / V
//!
//! T_wm, T_dm are the total meridional tensions each side of R = A; r, z
//! and lambda_phi = a/A are continuous there by construction.

use elastocap_model::MembraneLaw;

use super::ode::{self, Centre, Part, AREA, LS, N, PSI, R, STRAIN, VOL, Z};
use crate::rk::Tolerance;
use crate::shape::Shot;
use std::f64::consts::PI;

pub const M: usize = 6;
pub const BETA: usize = 0;
pub const THETA_D: usize = 1;
pub const LAMBDA_C: usize = 2;
pub const A_REF: usize = 3;
pub const THETA_DM: usize = 4;
pub const LS_DRY: usize = 5;

/// The physical problem with its two laws (`shape` is the zero-gravity
/// shot and needs omega2 = 0; `gravity.rs` shoots omega2 >= 0).
#[derive(Debug, Clone, Copy)]
pub struct System<'a, LW, LD> {
    pub j: f64,
    pub omega2: f64,
    pub volume: f64,
    pub gamma_sv: f64,
    pub gamma_sl: f64,
    pub wet: &'a LW,
    pub dry: &'a LD,
    pub tol: Tolerance,
}

/// Everything one shot measures (heights from the clamp plane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// A, the contact line's pre-stretched radius
    pub aa: f64,
    pub beta: f64,
    pub theta_d: f64,
    pub a: f64,
    /// at the clamp level z = 0
    pub pressure: f64,
    /// at the wet centre (the wet part's load is j (p_c - omega2 (z - z_c)))
    pub p_centre: f64,
    pub z_apex: f64,
    pub z_c: f64,
    pub z_t: f64,
    pub centre: Centre,
    /// wet end (R = A) and dry end (R = 1), heights not yet translated
    pub wet_end: [f64; N],
    pub dry_end: [f64; N],
    pub theta_wm: f64,
    pub theta_dm: f64,
    pub lambda_phi: f64,
    pub ls_wet: f64,
    pub ls_dry: f64,
    pub wet: ode::Local,
    pub dry: ode::Local,
    /// (5.9) each side
    pub invariant_wet: f64,
    pub invariant_dry: f64,
    pub volume: f64,
    /// H_T (5.1) at V = V0
    pub energy: f64,
    /// the residuals (`residual_of`)
    pub residual: f64,
}

impl<LW: MembraneLaw, LD: MembraneLaw> System<'_, LW, LD> {
    /// The wet part in the frame of its centre (z_c = 0), pressure p_c there.
    pub fn wet_part(&self, p_centre: f64) -> Part<'_, LW> {
        Part {
            law: self.wet,
            gamma: self.gamma_sl + self.gamma_sv,
            load: self.j * p_centre,
            slope: -self.j * self.omega2,
        }
    }

    pub fn dry_part(&self) -> Part<'_, LD> {
        Part {
            law: self.dry,
            gamma: 2.0 * self.gamma_sv,
            load: 0.0,
            slope: 0.0,
        }
    }

    pub fn shape(&self, x: &[f64; M]) -> Result<Shape, Shot> {
        debug_assert!(self.omega2 == 0.0, "the cap shot is the zero-gravity one");
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Shot::NonFinite);
        }
        let j = self.j;
        let (beta, theta_d, lc, aa, theta_dm, ls_d) = (
            x[BETA],
            x[THETA_D],
            x[LAMBDA_C],
            x[A_REF],
            x[THETA_DM],
            x[LS_DRY],
        );
        if !(theta_d > 0.0 && theta_d < PI) {
            return Err(Shot::DropAngle { theta_d });
        }
        if !(beta > 0.0) {
            return Err(Shot::Length);
        }
        let a = theta_d.sin() / beta;
        if !(a > 0.0 && a < 1.0) {
            return Err(Shot::ContactOutside { a });
        }
        if !(aa > 0.0 && aa < 1.0 && lc > 0.0 && ls_d > 0.0) {
            return Err(Shot::Length);
        }
        let pressure = 2.0 * beta;
        let Membrane {
            centre,
            we,
            de,
            lp,
            lw,
            ld,
            inv_w,
            inv_d,
        } = self.membrane(pressure, lc, aa, theta_dm, ls_d)?;
        // the cap: height h = (1 - cos theta_d)/beta = 2 sin^2(theta_d/2)/beta
        let h = 2.0 * (0.5 * theta_d).sin().powi(2) / beta;
        let rho = 1.0 / beta;
        let cap = PI * h * h * (3.0 * rho - h) / 3.0;
        // (B4): V = j (Q_wm - Q_d), Q_d = -j cap
        let volume = j * we[VOL] + cap;
        let z_c = -de[Z];
        let z_t = we[Z] + z_c;
        let z_apex = z_t + j * h;
        let tau = 2.0 * PI;
        let energy = tau * rho * h
            + (self.gamma_sl + self.gamma_sv) * tau * we[AREA]
            + 2.0 * self.gamma_sv * tau * de[AREA]
            + tau * (we[STRAIN] + de[STRAIN]);
        let mut s = Shape {
            aa,
            beta,
            theta_d,
            a,
            pressure,
            p_centre: pressure,
            z_apex,
            z_c,
            z_t,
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
        s.residual = max_norm(&self.residual_of(&s));
        Ok(s)
    }

    /// The membrane's shot, common to the cap and the gravity shots: the wet
    /// part from its centre (stretch `lc`, pressure `p_centre` there) to
    /// R = A, the dry part from the triple point (angle `theta_dm`, stretch
    /// `ls_d`) to the clamp, and the (5.9) invariant of each side.
    pub fn membrane(
        &self,
        p_centre: f64,
        lc: f64,
        aa: f64,
        theta_dm: f64,
        ls_d: f64,
    ) -> Result<Membrane, Shot> {
        let wet = self.wet_part(p_centre);
        let centre = Centre::new(&wet, lc, 0.0).map_err(|_| Shot::Tension)?;
        let r0 = centre.r_start(aa);
        let we = ode::integrate(&wet, r0, centre.state(r0), aa, &self.tol, true)
            .map_err(Shot::Wet)?
            .y;
        let lp = we[R] / aa;
        let dry = self.dry_part();
        let y0 = dry_start(&we, theta_dm, ls_d);
        let de = ode::integrate(&dry, aa, y0, 1.0, &self.tol, false)
            .map_err(Shot::Wet)?
            .y;
        let lw = wet.local(aa, &we);
        let ld = dry.local(aa, &y0);
        if !(lw.t_s > 0.0 && ld.t_s > 0.0) {
            return Err(Shot::Tension);
        }
        let q = |d: &super::law::Derivs, ls: f64| d.w / lp - d.t_s(lp) * ls;
        let (inv_w, inv_d) = (q(&lw.d, we[LS]), q(&ld.d, ls_d));
        Ok(Membrane {
            centre,
            we,
            de,
            lp,
            lw,
            ld,
            inv_w,
            inv_d,
        })
    }

    /// Residuals 1-6 of the module header (common to the gravity shot).
    pub fn residual_of(&self, s: &Shape) -> [f64; M] {
        let (tw, td) = (s.wet.t_s, s.dry.t_s);
        let (wm, dm, d) = (s.theta_wm, s.theta_dm, s.theta_d);
        [
            s.wet_end[R] - s.a,
            td * dm.cos() - d.cos() - tw * wm.cos(),
            td * dm.sin() + self.j * d.sin() - tw * wm.sin(),
            s.invariant_wet - s.invariant_dry,
            s.dry_end[R] - 1.0,
            (s.volume - self.volume) / self.volume,
        ]
    }

    pub fn residual(&self, x: &[f64; M]) -> Result<[f64; M], Shot> {
        self.shape(x).map(|s| self.residual_of(&s))
    }
}

/// The dry part's start at R = A: the wet end's r, z, the dry angle and
/// stretch, the quadratures at zero.
/// The membrane's shot ([`System::membrane`]).
pub struct Membrane {
    pub centre: Centre,
    /// the wet part's state at R = A, the dry part's at the clamp
    pub we: [f64; N],
    pub de: [f64; N],
    /// lambda_phi at the triple point
    pub lp: f64,
    /// the wet and dry sides' local state at the triple point
    pub lw: ode::Local,
    pub ld: ode::Local,
    /// the (5.9) invariant W/lambda_phi - T_s lambda_s of each side
    pub inv_w: f64,
    pub inv_d: f64,
}

pub fn dry_start(wet_end: &[f64; N], theta_dm: f64, ls_dry: f64) -> [f64; N] {
    let mut y = [0.0; N];
    y[R] = wet_end[R];
    y[Z] = wet_end[Z];
    y[PSI] = theta_dm;
    y[LS] = ls_dry;
    y
}

pub fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}
