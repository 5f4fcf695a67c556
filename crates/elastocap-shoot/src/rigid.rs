//! The rigid-plane limit: a drop on (sessile) or under (pendent) a rigid
//! flat plane with the Young contact angle — the Bashforth–Adams problem.
//! The drop's meridian (2.19) is shot from the apex in arc length; Newton on
//! (beta, s_d) imposes the contact angle psi(s_d) = -j theta_Y and the
//! volume V = -j Q_d (discs between the drop and the plane). Gravity is
//! switched on in steps from the spherical cap.

use crate::drop;
use crate::meridian::{Meridian, PSI, R, VOL, Z};
use crate::newton::{self, NewtonParams};
use crate::rk::{self, Tolerance, Watch};
use crate::{ShootError, ShootSettings};

/// Points of [`RigidDrop::profile`].
const PROFILE_POINTS: usize = 200;

/// A drop on a rigid plane (lengths by r0, z from the plane, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidDrop {
    /// beta, the curvature at the apex
    pub apex_curvature: f64,
    /// a
    pub contact_radius: f64,
    /// |z_apex|: the apex height above (sessile) or depth below (pendent) the plane
    pub height: f64,
    /// the drop's arc length from the apex to the contact line
    pub arc_length: f64,
    /// (r, z) from the apex to the contact line, equally spaced in arc
    /// length, z measured from the plane (positive above it)
    pub profile: Vec<[f64; 2]>,
    /// tangent angle psi at the profile points (for Hermite interpolation)
    pub tangent: Vec<f64>,
    /// the contact angle reached (equals the Young angle)
    pub contact_angle: f64,
    pub newton_iterations: usize,
}

impl RigidDrop {
    /// The point (r, z) at arc-length fraction `f` in [0, 1] from the apex
    /// (cubic Hermite interpolation with the exact tangents).
    pub fn point_at_arc_fraction(&self, f: f64) -> [f64; 2] {
        let n = self.profile.len();
        if n < 2 || !f.is_finite() {
            return self.profile.first().copied().unwrap_or([0.0, 0.0]);
        }
        let x = f.clamp(0.0, 1.0) * (n - 1) as f64;
        let k = (x.floor() as usize).min(n - 2);
        let t = x - k as f64;
        let h = self.arc_length / (n - 1) as f64;
        let (p0, p1) = (self.profile[k], self.profile[k + 1]);
        let (d0, d1) = (self.tangent[k], self.tangent[k + 1]);
        let (h00, h10, h01, h11) = (
            2.0 * t * t * t - 3.0 * t * t + 1.0,
            t * t * t - 2.0 * t * t + t,
            -2.0 * t * t * t + 3.0 * t * t,
            t * t * t - t * t,
        );
        [
            h00 * p0[0] + h10 * h * d0.cos() + h01 * p1[0] + h11 * h * d1.cos(),
            h00 * p0[1] + h10 * h * d0.sin() + h01 * p1[1] + h11 * h * d1.sin(),
        ]
    }

    /// z (from the plane) at arc-length fraction `f` from the apex.
    pub fn z_at_arc_fraction(&self, f: f64) -> f64 {
        self.point_at_arc_fraction(f)[1]
    }

    /// r at arc-length fraction `f` from the apex.
    pub fn r_at_arc_fraction(&self, f: f64) -> f64 {
        self.point_at_arc_fraction(f)[0]
    }
}

/// The drop of volume `volume` on a rigid plane with contact angle
/// `young_angle` (radians, in (0, pi)), gravity `omega2` (None: none) and
/// j = +1 (sessile, on the plane) or -1 (pendent, under it).
pub fn rigid_sessile_drop(
    volume: f64,
    young_angle: f64,
    omega2: Option<f64>,
    j: f64,
    settings: &ShootSettings,
) -> Result<RigidDrop, ShootError> {
    let bad = |field, value, allowed| {
        Err(ShootError::InvalidScene {
            field,
            value,
            allowed,
        })
    };
    if !(volume > 0.0 && volume.is_finite()) {
        return bad("volume", volume, "a drop volume V > 0");
    }
    if !(young_angle > 0.0 && young_angle < std::f64::consts::PI) {
        return bad(
            "young_angle",
            young_angle,
            "a contact angle strictly between 0 and pi (radians)",
        );
    }
    let w2 = omega2.unwrap_or(0.0);
    if !(w2 >= 0.0 && w2.is_finite()) {
        return bad("omega2", w2, "omega2 >= 0");
    }
    if !(j == 1.0 || j == -1.0) {
        return bad("j", j, "+1 (sessile) or -1 (pendent)");
    }
    let tol = Tolerance {
        rtol: settings.rtol,
        atol: settings.atol,
    };
    let prm = NewtonParams {
        tol: settings.newton_tol,
        max_iter: settings.max_newton,
        fd_step: settings.fd_step,
        floor: 0.1,
    };
    let th = young_angle;
    // residuals at unknowns (beta, s_d), apex at z = 0
    let residual = |w: f64, x: &[f64; 2]| -> Result<[f64; 2], String> {
        if !(x[1] > 0.0) {
            return Err("drop arc length <= 0".into());
        }
        let d = drop::shoot(j, x[0], 0.0, w, x[1], &tol).map_err(|e| format!("drop: {e}"))?;
        Ok([d.y[PSI] + j * th, (-j * d.y[VOL] - volume) / volume])
    };
    // spherical cap start: V = pi a^3 f(theta)
    let f = elastocap_model::zero_gravity::cap_volume_factor(th);
    let a0 = (volume / (std::f64::consts::PI * f)).cbrt();
    let beta0 = th.sin() / a0;
    let mut x = [beta0, th / beta0];
    let mut iterations = 0;
    let no_conv = |e: newton::NewtonFailure, it: usize| ShootError::NoConvergence {
        residual: e.residual,
        iterations: it + e.iterations,
    };
    let s = newton::solve(|y| residual(0.0, y), x, &prm).map_err(|e| no_conv(e, 0))?;
    x = s.x;
    iterations += s.iterations;
    // switch gravity on
    if w2 > 0.0 {
        let (mut t, mut dt) = (0.0_f64, 0.1_f64);
        let mut prev: Option<(f64, [f64; 2])> = None;
        while t < 1.0 {
            let t1 = (t + dt).min(1.0);
            let mut guess = x;
            if let Some((tp, xp)) = prev {
                let q = (t1 - t) / (t - tp);
                guess = [x[0] + q * (x[0] - xp[0]), x[1] + q * (x[1] - xp[1])];
            }
            let inner = NewtonParams {
                max_iter: prm.max_iter.min(12),
                ..prm
            };
            match newton::solve(|y| residual(t1 * w2, y), guess, &inner) {
                Ok(s) => {
                    iterations += s.iterations;
                    prev = Some((t, x));
                    t = t1;
                    x = s.x;
                    if s.iterations <= 4 {
                        dt *= 1.6;
                    }
                }
                Err(e) => {
                    iterations += e.iterations;
                    dt *= 0.5;
                    if dt < 1e-4 {
                        return Err(ShootError::NoEquilibrium {
                            reason: format!(
                                "the drop on a rigid plane has no equilibrium at omega2 = {:.6} \
                                 and V = {volume} ({}){}",
                                t1 * w2,
                                e.reason,
                                if j < 0.0 {
                                    ": the pendent drop would detach (its volume is above the \
                                     largest pendent drop)"
                                } else {
                                    ""
                                }
                            ),
                        });
                    }
                }
            }
        }
    }
    profile(j, w2, x, th, &tol, iterations)
}

fn profile(
    j: f64,
    w2: f64,
    x: [f64; 2],
    th: f64,
    tol: &Tolerance,
    iterations: usize,
) -> Result<RigidDrop, ShootError> {
    let (beta, s_d) = (x[0], x[1]);
    let bad = |reason: String| ShootError::NoEquilibrium { reason };
    let end = drop::shoot(j, beta, 0.0, w2, s_d, tol).map_err(|e| bad(format!("drop: {e}")))?;
    let z_t = end.y[Z];
    // the profile: from the start of the series, step by step
    let m = Meridian {
        z0: 0.0,
        f0: -2.0 * j * beta,
        f1: j * w2,
    };
    let rhs = |_s: f64, y: &[f64; crate::meridian::N]| m.rhs(y);
    let h = s_d / (PROFILE_POINTS - 1) as f64;
    let s0 = m.s_start().min(0.25 * h);
    let mut y = m.series(s0);
    let mut s = s0;
    let mut pts = vec![[0.0, -z_t]];
    let mut tan = vec![0.0];
    for k in 1..PROFILE_POINTS {
        let sk = if k == PROFILE_POINTS - 1 {
            s_d
        } else {
            k as f64 * h
        };
        let o = rk::integrate(&rhs, s, y, sk, tol, &Watch::default())
            .map_err(|e| bad(format!("drop profile: {e}")))?;
        s = o.s;
        y = o.y;
        pts.push([y[R], y[Z] - z_t]);
        tan.push(y[PSI]);
    }
    let r = RigidDrop {
        apex_curvature: beta,
        contact_radius: end.y[R],
        height: z_t.abs(),
        arc_length: s_d,
        profile: pts,
        tangent: tan,
        contact_angle: -j * end.y[PSI],
        newton_iterations: iterations,
    };
    let finite = [
        r.apex_curvature,
        r.contact_radius,
        r.height,
        r.contact_angle,
    ]
    .iter()
    .all(|v| v.is_finite())
        && r.profile
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite());
    if !finite || (r.contact_angle - th).abs() > 1e-6 {
        return Err(bad("the rigid-plane drop is not a usable shape".into()));
    }
    Ok(r)
}
