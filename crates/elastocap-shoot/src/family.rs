//! The force-only family of §4: equilibria of the force balances alone, one
//! for every drop angle theta_d, at the scene's (V, T0). The wet and dry
//! mechanical tensions T_wm^m, T_dm^m may differ (Appendix B with (3.7),
//! (3.10), (3.15)), so the meridional stretch jumps at the triple point;
//! the energy condition (5.12) picks the member without a jump, which is the
//! uniform-tension solution of [`crate::shoot`] and the energy minimum along
//! the family.
//!
//! Members are reached by continuation in theta_d from the uniform solution.

use elastocap_model::Scene;

use crate::continuation;
use crate::energy::{free_energy, reference_radius_sq};
use crate::shape::{Closure, M};
use crate::solve::{newton_params, problem, solve_uniform, time_limit};
use crate::triple_point::balance_residual;
use crate::{ShootError, ShootSettings};

/// One member of the force-only family (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyMember {
    /// prescribed drop angle
    pub theta_d: f64,
    pub theta_wm: f64,
    pub theta_dm: f64,
    /// mechanical tensions of the wet and dry parts
    pub t_wm_m: f64,
    pub t_dm_m: f64,
    /// total tensions
    pub t_wm: f64,
    pub t_dm: f64,
    /// a
    pub contact_radius: f64,
    /// A, reference (pre-stretched) radius of the contact circle, (3.7)
    pub contact_reference: f64,
    /// meridional stretches either side of the triple point (pre-stretched reference)
    pub stretch_s_wet: f64,
    pub stretch_s_dry: f64,
    /// |lambda_s,wet - lambda_s,dry| / lambda_s,dry (0 only at the equilibrium (5.12))
    pub stretch_jump: f64,
    /// H_T of (5.1) on this shape
    pub energy: f64,
    /// pressure at the clamp level
    pub pressure: f64,
    /// (2.27) residual
    pub force_balance_residual: f64,
    /// shooting residual (max-norm)
    pub residual: f64,
}

/// The family member with drop angle `theta_d` (radians) at the scene's (V, T0).
pub fn shoot_family_member(
    scene: &Scene,
    theta_d: f64,
    settings: &ShootSettings,
) -> Result<FamilyMember, ShootError> {
    if !(theta_d > 0.0 && theta_d < std::f64::consts::PI) {
        return Err(ShootError::InvalidSettings {
            field: "theta_d",
            value: theta_d,
            allowed: "a drop angle strictly between 0 and pi (radians)",
        });
    }
    let sol = solve_uniform(scene, settings)?;
    let w2 = scene.omega2.unwrap_or(0.0);
    let v = scene.volume;
    let uniform = problem(scene, settings, w2, v, Closure::Uniform);
    let th0 = uniform
        .shape(&sol.x)
        .map_err(|reason| ShootError::NoEquilibrium { reason })?
        .theta_d;
    let at = |t: f64| {
        problem(
            scene,
            settings,
            w2,
            v,
            Closure::Family {
                theta_d: th0 + t * (theta_d - th0),
            },
        )
    };
    let prm = newton_params(scene, settings);
    let clock = std::time::Instant::now();
    let limit = time_limit(scene);
    let deadline = || clock.elapsed().as_secs_f64() > limit;
    let f = continuation::follow(
        at,
        sol.x,
        &prm,
        0.5,
        settings.max_continuation_steps,
        &deadline,
    )
    .map_err(|s| {
        if s.reason == "time limit" {
            ShootError::TimeLimit { seconds: limit }
        } else if s.t == 0.0 {
            ShootError::NoConvergence {
                residual: s.residual,
                iterations: s.iterations,
            }
        } else {
            ShootError::NoEquilibrium {
                reason: format!(
                    "the force-only family from theta_d = {:.4} deg stopped at {:.4} deg ({})",
                    th0.to_degrees(),
                    (th0 + s.t * (theta_d - th0)).to_degrees(),
                    s.reason
                ),
            }
        }
    })?;
    member(scene, settings, theta_d, &f.x)
}

fn member(
    scene: &Scene,
    st: &ShootSettings,
    theta_d: f64,
    x: &[f64; M],
) -> Result<FamilyMember, ShootError> {
    let pb = problem(
        scene,
        st,
        scene.omega2.unwrap_or(0.0),
        scene.volume,
        Closure::Family { theta_d },
    );
    let s = pb
        .shape(x)
        .map_err(|reason| ShootError::NoEquilibrium { reason })?;
    let residual = pb
        .residual_of(&s)
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let t0m = scene.mechanical_pretension();
    let a_ref = reference_radius_sq(&s, t0m).sqrt();
    let lam_phi = s.a / a_ref;
    let (sw, sd) = (s.t_wm_m / t0m / lam_phi, s.t_dm_m / t0m / lam_phi);
    let m = FamilyMember {
        theta_d: s.theta_d,
        theta_wm: s.theta_wm,
        theta_dm: s.theta_dm,
        t_wm_m: s.t_wm_m,
        t_dm_m: s.t_dm_m,
        t_wm: s.t_wm,
        t_dm: s.t_dm,
        contact_radius: s.a,
        contact_reference: a_ref,
        stretch_s_wet: sw,
        stretch_s_dry: sd,
        stretch_jump: (sw - sd).abs() / sd,
        energy: free_energy(&s, pb.omega2, scene.gamma_sv(), scene.gamma_sl(), t0m),
        pressure: s.p,
        force_balance_residual: balance_residual(
            pb.j, s.theta_d, s.theta_wm, s.theta_dm, s.t_wm, s.t_dm,
        ),
        residual,
    };
    let nums = [
        m.contact_reference,
        m.stretch_jump,
        m.energy,
        m.force_balance_residual,
    ];
    if nums.iter().any(|v| !v.is_finite()) {
        return Err(ShootError::NoEquilibrium {
            reason: "the family member has a non-finite derived quantity".into(),
        });
    }
    Ok(m)
}
