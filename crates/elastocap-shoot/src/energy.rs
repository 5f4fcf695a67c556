//! The free energy H_T of (5.1)–(5.2) on a shot shape (at V = V0 the volume
//! term vanishes). Nondimensional, tensions by gamma, lengths by r0: the drop
//! area, plus omega2 times the integral of z dV (z from the clamp plane),
//! plus (gamma_sl + gamma_sv) times the wet area and 2 gamma_sv times the dry
//! area, plus the strain energy 2 pi * integral over R in [0, 1] of
//! (T0^m / 2)(lambda_s lambda_phi)^2 R dR, stretches relative to the pre-stretched state (ERRATA items 4, 6). With a
//! piecewise uniform mechanical tension, lambda_s lambda_phi = k = T^m / T0^m
//! on each part, so the strain energy is pi T0^m (k_w^2 A^2 + k_d^2 (1 - A^2)) / 2,
//! with A^2 = 2 Omega_wm / k_w from (3.7).

use crate::shape::Shape;
use std::f64::consts::PI;

/// A^2 of (3.7) with lambda_0 absorbed: 2 (T0^m / T_wm^m) Omega_wm.
pub fn reference_radius_sq(s: &Shape, t0m: f64) -> f64 {
    2.0 * s.omega_wm * t0m / s.t_wm_m
}

/// H_T at the shape.
pub fn free_energy(s: &Shape, omega2: f64, gamma_sv: f64, gamma_sl: f64, t0m: f64) -> f64 {
    let tau = 2.0 * PI;
    let (kw, kd) = (s.t_wm_m / t0m, s.t_dm_m / t0m);
    let a2 = reference_radius_sq(s, t0m);
    let strain = 0.5 * PI * t0m * (kw * kw * a2 + kd * kd * (1.0 - a2));
    tau * s.omega_d
        + omega2 * s.z_moment
        + (gamma_sl + gamma_sv) * tau * s.omega_wm
        + 2.0 * gamma_sv * tau * s.omega_dm
        + strain
}
