//! The axisymmetric membrane equations (2.3) as a first-order system in
//! the pre-stretched radius R, for any law W(lambda_s, lambda_phi).
//!
//! State y = (r, z, psi, lambda_s) and three quadratures; lambda_phi = r/R,
//! ' = d/dR, T = T^m + gamma (total, (2.6)):
//!
//! * r' = lambda_s cos psi, z' = lambda_s sin psi (ds/dR = lambda_s, (2.9a));
//! * (2.3b) T_s dpsi/ds + T_phi sin(psi)/r = q (q = j p wet, 0 dry):
//!   psi' = lambda_s (q - T_phi sin(psi) / r) / T_s;
//! * (2.3a) d(r T_s)/ds = T_phi cos psi, i.e. T_s^m' = r' (T_phi^m - T_s^m) / r
//!   (the surface tensions are uniform); with T_s^m = W_1 / lambda_phi and
//!   lambda_phi' = (r' - lambda_phi) / R this gives
//!   lambda_s' = [lambda_phi T_s^m' - (W_12 - T_s^m) lambda_phi'] / W_11.
//!
//! For I2 (W = (T0^m/2)(lambda_s lambda_phi)^2) the last line is
//! (lambda_s lambda_phi)' = 0: T_s = T_phi uniform, (2.12).
//!
//! The wet load is the drop's hydrostatic pressure at the membrane's own
//! height, q(z) = j (p_c - omega2 z) (z, p_c from the wet centre; dry: 0).
//!
//! Quadratures: the integral of r ds (area / 2 pi), of pi r^2 dz (volume by
//! discs, (B4)), of R W dR (strain energy / 2 pi), of pi r^2 z dz (first
//! moment, gravity energy) and of q r dr (the vertical load / 2 pi: the
//! first integral r T_s sin psi of (2.3b)); the last two only under a
//! hydrostatic load (`integrate`).

use std::f64::consts::PI;

use elastocap_model::MembraneLaw;

use super::law::{w22, Derivs};
use crate::rk::{self, Crossing, Outcome, RkError, Tolerance, Watch};

pub const R: usize = 0;
pub const Z: usize = 1;
pub const PSI: usize = 2;
pub const LS: usize = 3;
pub const AREA: usize = 4;
pub const VOL: usize = 5;
pub const STRAIN: usize = 6;
pub const MOM: usize = 7;
pub const LOAD: usize = 8;
pub const N: usize = 9;

/// One part of the membrane: its law, its surface tension (gamma_sl +
/// gamma_sv wet, 2 gamma_sv dry) and its normal load q(z) = load +
/// slope z (wet: load = j p_c, slope = -j omega2; dry: 0, 0).
#[derive(Debug, Clone, Copy)]
pub struct Part<'a, L> {
    pub law: &'a L,
    pub gamma: f64,
    pub load: f64,
    pub slope: f64,
}

/// Tensions and curvatures at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Local {
    pub lambda_phi: f64,
    pub t_s_m: f64,
    pub t_phi_m: f64,
    pub t_s: f64,
    pub t_phi: f64,
    /// dpsi/ds
    pub kappa_s: f64,
    /// sin(psi) / r
    pub kappa_phi: f64,
    pub d: Derivs,
}

impl<L: MembraneLaw> Part<'_, L> {
    /// Tensions and curvatures at R (> 0) in state y.
    /// q at height z.
    pub fn load_at(&self, z: f64) -> f64 {
        self.load + self.slope * z
    }

    pub fn local(&self, rr: f64, y: &[f64; N]) -> Local {
        let (r, psi, ls) = (y[R], y[PSI], y[LS]);
        let lp = r / rr;
        let d = Derivs::of(self.law, ls, lp);
        let (t_s_m, t_phi_m) = (d.t_s(lp), d.t_phi(ls));
        let (t_s, t_phi) = (t_s_m + self.gamma, t_phi_m + self.gamma);
        let kappa_phi = psi.sin() / r;
        Local {
            lambda_phi: lp,
            t_s_m,
            t_phi_m,
            t_s,
            t_phi,
            kappa_s: (self.load_at(y[Z]) - t_phi * kappa_phi) / t_s,
            kappa_phi,
            d,
        }
    }

    /// dy/dR (NaN where the law or the shape is out of range: a stretch or
    /// the meridional tension <= 0, or W_11 <= 0).
    pub fn rhs(&self, rr: f64, y: &[f64; N]) -> [f64; N] {
        let (r, psi, ls) = (y[R], y[PSI], y[LS]);
        if !(r > 0.0 && ls > 0.0) {
            return [f64::NAN; N];
        }
        let c = self.local(rr, y);
        if !(c.t_s > 0.0 && c.d.w11 > 0.0) {
            return [f64::NAN; N];
        }
        let (sn, cs) = psi.sin_cos();
        let dr = ls * cs;
        let dz = ls * sn;
        let dtsm = dr * (c.t_phi_m - c.t_s_m) / r;
        let dlp = (dr - c.lambda_phi) / rr;
        let dls = (c.lambda_phi * dtsm - (c.d.w12 - c.t_s_m) * dlp) / c.d.w11;
        [
            dr,
            dz,
            ls * c.kappa_s,
            dls,
            r * ls,
            PI * r * r * dz,
            rr * c.d.w,
            PI * r * r * y[Z] * dz,
            self.load_at(y[Z]) * r * dr,
        ]
    }
}

/// The regular series at the centre R = 0, equibiaxial stretch lambda_c:
/// r = lc R + b2 R^3, lambda_s = lc + a2 R^2, psi = c1 R + c3 R^3,
/// z = z_c + lc c1 R^2 / 2 + O(R^4); derived by expanding (2.3a,b)
/// (docs/shooting.md, "General membranes").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Centre {
    pub lambda_c: f64,
    pub z_c: f64,
    pub c1: f64,
    pub c3: f64,
    pub a2: f64,
    pub b2: f64,
    /// total tension at the centre
    pub t_c: f64,
    pub w_c: f64,
    /// the load at the centre
    pub q_c: f64,
}

/// Why the centre series cannot be formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CentreError {
    /// T_s != T_phi at equal stretches: the law is not isotropic
    Anisotropic,
    /// a tension <= 0 or a degenerate law at the centre
    Degenerate,
}

impl Centre {
    pub fn new<L: MembraneLaw>(
        part: &Part<'_, L>,
        lc: f64,
        z_c: f64,
    ) -> Result<Centre, CentreError> {
        if !(lc > 0.0) {
            return Err(CentreError::Degenerate);
        }
        let d = Derivs::of(part.law, lc, lc);
        let (w1, w2) = (d.w1, d.w2);
        if (w1 - w2).abs() > 1e-10 * w1.abs().max(w2.abs()).max(1e-300) {
            return Err(CentreError::Anisotropic);
        }
        // partial derivatives of T_s^m, T_phi^m in (lambda_s, lambda_phi)
        let l = lc;
        let a_s = d.w11 / l;
        let b_s = d.w12 / l - w1 / (l * l);
        let a_p = d.w12 / l - w2 / (l * l);
        let b_p = w22(part.law, l, l) / l;
        let t_c = w1 / l + part.gamma;
        let den = 3.0 * (3.0 * a_s - a_p) + 3.0 * b_s - b_p;
        if !(t_c > 0.0) || !(den.abs() > 0.0) || !den.is_finite() {
            return Err(CentreError::Degenerate);
        }
        let q_c = part.load_at(z_c);
        let c1 = l * q_c / (2.0 * t_c);
        let q = 0.5 * l * c1 * c1;
        // (2.3a) at O(R): a2 (3 A_s - A_p) + b2 (3 B_s - B_p) = 0, a2 = 3 b2 + q
        let b2 = -q * (3.0 * a_s - a_p) / den;
        let a2 = 3.0 * b2 + q;
        // (2.3b) at O(R^2); the load's own O(R^2) term is slope l c1 R^2 / 2
        let dt = (a_s + a_p) * a2 + (b_s + b_p) * b2;
        let q2 = 0.5 * part.slope * l * c1;
        let c3 = 0.25 * (c1 * (a2 + b2) / l + c1.powi(3) / 6.0 - c1 * dt / t_c + l * q2 / t_c);
        Ok(Centre {
            lambda_c: l,
            z_c,
            c1,
            c3,
            a2,
            b2,
            t_c,
            w_c: d.w,
            q_c,
        })
    }

    /// Start radius: the neglected O((c1 R)^4) terms are below roundoff.
    pub fn r_start(&self, end: f64) -> f64 {
        let scale = 1.0_f64
            .max(self.c1.abs())
            .max(self.a2.abs().sqrt())
            .max(self.b2.abs().sqrt());
        (1e-4 / scale).min(0.1 * end)
    }

    /// The state at R.
    pub fn state(&self, rr: f64) -> [f64; N] {
        let (l, c1, c3) = (self.lambda_c, self.c1, self.c3);
        let r2 = rr * rr;
        let z4 = l * (c3 - c1.powi(3) / 6.0) + self.a2 * c1;
        let vol = 0.25 * PI * l * l * l * c1 * r2 * r2;
        [
            l * rr + self.b2 * rr * r2,
            self.z_c + 0.5 * l * c1 * r2 + 0.25 * z4 * r2 * r2,
            c1 * rr + c3 * rr * r2,
            l + self.a2 * r2,
            0.5 * l * l * r2,
            vol,
            0.5 * self.w_c * r2,
            self.z_c * vol,
            0.5 * self.q_c * l * l * r2,
        ]
    }
}

/// The wet meridian stays inside 0 < r < 1 and does not curl up; the dry
/// one (`clamp = false`) may pass r = 1 in a trial state.
fn guard(y: &[f64; N], clamp: bool) -> Option<Crossing> {
    if y[R] <= 0.0 {
        Some(Crossing::Axis)
    } else if clamp && y[R] >= 1.0 {
        Some(Crossing::ClampRadius)
    } else if y[PSI].abs() > 2.0 * PI {
        Some(Crossing::Curl)
    } else {
        None
    }
}

/// The components integrated without a hydrostatic load: the gravity
/// quadratures MOM and LOAD are then not needed (no gravity energy; LOAD is
/// q r^2 / 2 in closed form), and leaving them out keeps the zero-gravity
/// shots' step sequence (the error norm averages over the components).
const PLAIN: usize = 7;

/// Integrate `part` from (R0, y0) to R1.
pub fn integrate<L: MembraneLaw>(
    part: &Part<'_, L>,
    r0: f64,
    y0: [f64; N],
    r1: f64,
    tol: &Tolerance,
    clamp: bool,
) -> Result<Outcome<N>, RkError> {
    if part.slope != 0.0 {
        let f = |rr: f64, y: &[f64; N]| part.rhs(rr, y);
        let g = |y: &[f64; N]| guard(y, clamp);
        let watch = Watch {
            guard: Some(&g),
            ..Watch::default()
        };
        return rk::integrate(&f, r0, y0, r1, tol, &watch);
    }
    let widen = |y: &[f64; PLAIN]| {
        let mut w = [0.0; N];
        w[..PLAIN].copy_from_slice(y);
        w
    };
    let f = |rr: f64, y: &[f64; PLAIN]| {
        let d = part.rhs(rr, &widen(y));
        let mut out = [0.0; PLAIN];
        out.copy_from_slice(&d[..PLAIN]);
        out
    };
    let g = |y: &[f64; PLAIN]| guard(&widen(y), clamp);
    let watch = Watch {
        guard: Some(&g),
        ..Watch::default()
    };
    let mut start = [0.0; PLAIN];
    start.copy_from_slice(&y0[..PLAIN]);
    let out = rk::integrate(&f, r0, start, r1, tol, &watch)?;
    let mut y = widen(&out.y);
    y[MOM] = y0[MOM];
    y[LOAD] = y0[LOAD] + 0.5 * part.load * (y[R] * y[R] - y0[R] * y0[R]);
    Ok(Outcome {
        s: out.s,
        y,
        steps: out.steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use elastocap_model::material::I2Law;

    const TOL: Tolerance = Tolerance {
        rtol: 1e-12,
        atol: 1e-12,
    };

    /// I2, no surface tension: the wet membrane is a spherical cap of
    /// radius 2 T / q with lambda_s lambda_phi = lc^2 throughout.
    #[test]
    fn i2_membrane_is_a_spherical_cap() {
        let law = I2Law { t0m: 0.8 };
        let part = Part {
            law: &law,
            gamma: 0.3,
            load: 2.5,
            slope: 0.0,
        };
        let lc = 1.2;
        let c = Centre::new(&part, lc, 0.0).unwrap();
        let t = 0.8 * lc * lc + 0.3;
        let rho = 2.0 * t / 2.5;
        let r0 = c.r_start(0.6);
        let out = integrate(&part, r0, c.state(r0), 0.6, &TOL, true).unwrap();
        let y = out.y;
        let k = y[LS] * y[R] / 0.6;
        // global error ~ 20 rtol over ~100 steps
        assert!((k - lc * lc).abs() < 1e-10, "{k}");
        // on the sphere: r = rho sin psi, z = rho (1 - cos psi)
        assert!((y[R] - rho * y[PSI].sin()).abs() < 1e-10);
        assert!((y[Z] - rho * (1.0 - y[PSI].cos())).abs() < 1e-10);
        // the integral of r ds is rho^2 (1 - cos psi)
        assert!((y[AREA] - rho * rho * (1.0 - y[PSI].cos())).abs() < 1e-10);
    }

    /// An isotropic law with T_s != T_phi off the equibiaxial line.
    struct Test;
    impl MembraneLaw for Test {
        fn energy<D: num_dual::DualNum<Primitive = f64> + Copy>(&self, ls: D, lp: D) -> D {
            (ls * ls + lp * lp) * 0.4 + (ls * lp).powi(3) * 0.3 + (ls * lp).recip() * 0.1
        }
        fn equibiaxial(&self) -> bool {
            false
        }
    }

    /// The centre series is right to O(R^4), with and without a
    /// hydrostatic load (slope): the end state does not depend on where the
    /// integration starts. (Start errors off the regular solution decay
    /// like R0 / R, the axis' singular mode, so the start is forgiving;
    /// (100/30)^4 = 123, where a wrong R^3 term would give 37.)
    #[test]
    fn end_state_is_independent_of_the_start_radius() {
        for slope in [0.0, -8.0] {
            let part = Part {
                law: &Test,
                gamma: 0.2,
                load: 3.0,
                slope,
            };
            let c = Centre::new(&part, 1.1, 0.0).unwrap();
            assert!(
                c.b2 != -0.25 * (0.5 * 1.1 * c.c1 * c.c1),
                "not the I2 series"
            );
            let tight = Tolerance {
                rtol: 1e-14,
                atol: 1e-14,
            };
            let end = |c: &Centre, r0: f64| {
                integrate(&part, r0, c.state(r0), 0.5, &tight, true)
                    .unwrap()
                    .y
            };
            let r0 = c.r_start(0.5);
            let base = end(&c, r0);
            let gap = |y: [f64; N]| (0..N).map(|i| (y[i] - base[i]).abs()).fold(0.0, f64::max);
            // (the O(R0^4) remainder at 10 R0 is 3e-13 without the load, 1.3e-12 with it)
            for (f, allowed) in [(10.0, 2e-12), (1.0 / 30.0, 1e-13)] {
                let g = gap(end(&c, f * r0));
                assert!(g < allowed, "slope {slope}, R0 x {f}: {g}");
            }
            // what is left from a late start is the neglected O(R0^4) term
            let ratio = gap(end(&c, 100.0 * r0)) / gap(end(&c, 30.0 * r0));
            assert!(ratio > 80.0 && ratio < 200.0, "slope {slope}: {ratio}");
            // the end state is not equibiaxial: the law does differ from I2 there
            let l = part.local(0.5, &base);
            assert!((l.t_s_m - l.t_phi_m).abs() > 1e-3);
            // the first integral of (2.3b): r T_s sin psi = integral of q r dr
            let first = base[R] * l.t_s * base[PSI].sin();
            assert!((first - base[LOAD]).abs() < 1e-12, "{first} {}", base[LOAD]);
        }
    }
}
