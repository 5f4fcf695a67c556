//! An axisymmetric meridian leaving the axis, in arc length s:
//! dr/ds = cos psi, dz/ds = sin psi, dpsi/ds = f(z) - sin(psi)/r, with the
//! hydrostatic load f(z) = f0 + f1 (z - z0) (the right-hand sides of (2.19)
//! and (2.23) divided by the tension). The axis r = 0 is singular: the curve
//! is started at a short s0 from a series, where sin(psi)/r -> dpsi/ds and so
//! dpsi/ds = f0/2 at s = 0. Quadratures ride along for areas and volumes.

use crate::rk::{self, Crossing, Outcome, RkError, Tolerance, Watch};

/// Components of the state.
pub const R: usize = 0;
pub const Z: usize = 1;
pub const PSI: usize = 2;
/// integral of r ds (area / 2 pi, (3.13))
pub const AREA: usize = 3;
/// integral of pi r^2 dz (volume by discs, (B4))
pub const VOL: usize = 4;
/// integral of pi r^2 z dz (first moment, gravity energy)
pub const MOM: usize = 5;
pub const N: usize = 6;

/// Load on the meridian: f(z) = f0 + f1 (z - z0), starting on the axis at z0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meridian {
    pub z0: f64,
    pub f0: f64,
    pub f1: f64,
}

impl Meridian {
    pub fn rhs(&self, y: &[f64; N]) -> [f64; N] {
        let (r, z, psi) = (y[R], y[Z], y[PSI]);
        let (sn, cs) = psi.sin_cos();
        let load = self.f0 + self.f1 * (z - self.z0);
        let dz = sn;
        [
            cs,
            dz,
            load - sn / r,
            r,
            std::f64::consts::PI * r * r * dz,
            std::f64::consts::PI * r * r * z * dz,
        ]
    }

    /// Series from the axis: psi = c1 s + c3 s^3 with c1 = f0/2, c3 = f1 c1/8.
    pub fn series(&self, s: f64) -> [f64; N] {
        let c1 = 0.5 * self.f0;
        let c3 = self.f1 * c1 / 8.0;
        let psi = c1 * s + c3 * s.powi(3);
        let r = s - c1 * c1 * s.powi(3) / 6.0;
        let z = self.z0 + 0.5 * c1 * s * s + (c3 - c1.powi(3) / 6.0) * s.powi(4) / 4.0;
        let q = std::f64::consts::PI * c1 * s.powi(4) / 4.0;
        [r, z, psi, 0.5 * s * s, q, self.z0 * q]
    }

    /// Start length: small enough that the neglected O(s^5) terms are below roundoff.
    pub fn s_start(&self) -> f64 {
        let scale = 1.0_f64.max(self.f0.abs()).max(self.f1.abs().sqrt());
        1e-4 / scale
    }

    /// Integrate to arc length `s_end` (the drop, whose end is a shooting unknown).
    pub fn shoot_to_length(&self, s_end: f64, tol: &Tolerance) -> Result<Outcome<N>, RkError> {
        let s0 = self.s_start().min(0.5 * s_end);
        let f = |_s: f64, y: &[f64; N]| self.rhs(y);
        let watch = Watch {
            guard: Some(&guard),
            ..Watch::default()
        };
        rk::integrate(&f, s0, self.series(s0), s_end, tol, &watch)
    }

    /// Integrate until the tangent angle reaches `psi_end` (event location):
    /// the wet membrane's end at a known triple-point angle, used for the
    /// start value of its arc length; works past 90 deg.
    pub fn shoot_to_angle(
        &self,
        psi_end: f64,
        s_max: f64,
        tol: &Tolerance,
    ) -> Result<Outcome<N>, RkError> {
        let s0 = self.s_start().min(1e-3);
        let f = |_s: f64, y: &[f64; N]| self.rhs(y);
        let event = |_s: f64, y: &[f64; N]| y[PSI] - psi_end;
        let watch = Watch {
            event: Some(&event),
            guard: Some(&guard),
            ..Watch::default()
        };
        rk::integrate(&f, s0, self.series(s0), s_max, tol, &watch)
    }
}

/// Shots must stay between the axis and the clamp radius, and not curl up:
/// no drop or membrane meridian turns by more than pi (a trial state of
/// Newton can, for tens of thousands of steps).
fn guard(y: &[f64; N]) -> Option<Crossing> {
    if y[R] <= 0.0 {
        Some(Crossing::Axis)
    } else if y[R] >= 1.0 {
        Some(Crossing::ClampRadius)
    } else if y[PSI].abs() > 2.0 * std::f64::consts::PI {
        Some(Crossing::Curl)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: Tolerance = Tolerance {
        rtol: 1e-12,
        atol: 1e-12,
    };

    #[test]
    fn uniform_load_gives_a_sphere() {
        // f = 2/R0: sphere of radius R0 through the axis point
        let r0 = 0.8;
        let m = Meridian {
            z0: 0.1,
            f0: 2.0 / r0,
            f1: 0.0,
        };
        let th: f64 = 2.3; // beyond 90 deg
        let out = m.shoot_to_length(th * r0, &TOL).unwrap();
        assert!((out.y[PSI] - th).abs() < 1e-11);
        assert!((out.y[R] - r0 * th.sin()).abs() < 1e-11);
        assert!((out.y[Z] - 0.1 - r0 * (1.0 - th.cos())).abs() < 1e-11);
        // cap area 2 pi R0^2 (1 - cos th) => integral r ds = R0^2 (1 - cos th)
        assert!((out.y[AREA] - r0 * r0 * (1.0 - th.cos())).abs() < 1e-11);
        // volume by discs of the cap between z0 and the end, sum of pi r^2 dz
        let h = r0 * (1.0 - th.cos());
        let cap = std::f64::consts::PI * h * h * (3.0 * r0 - h) / 3.0;
        assert!((out.y[VOL] - cap).abs() < 1e-11, "{} {}", out.y[VOL], cap);
        // event on the tangent angle, past 90 deg
        let to = m.shoot_to_angle(th, 5.0, &TOL).unwrap();
        assert!((to.s - th * r0).abs() < 1e-12, "{}", to.s);
        assert!((to.y[R] - r0 * th.sin()).abs() < 1e-12);
    }
}
