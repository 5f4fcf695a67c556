//! The force-only family of §4: equilibria of the force balances alone, one
//! for every drop angle theta_d, at the scene's (V, T0). The wet and dry
//! mechanical tensions T_wm^m, T_dm^m may differ (Appendix B with (3.7),
//! (3.10), (3.15)), so the meridional stretch jumps at the triple point;
//! the energy condition (5.12) picks the member without a jump, which is the
//! uniform-tension solution of [`crate::shoot`] and the energy minimum along
//! the family.
//!
//! Members are reached by natural continuation in theta_d from the uniform
//! solution (the workspace's path follower, `elastocap_path::natural`).

use elastocap_model::{Check, CheckFailure, Scene};
use elastocap_path::{follow_natural, Options};

use crate::classify;
use crate::energy::{free_energy, reference_radius_sq};
use crate::membrane::Membrane;
use crate::report::unshootable;
use crate::shape::{Closure, Problem, M};
use crate::solve::{corrector, equilibrium, supported, tolerance};
use crate::stage::{Shooting, Stage};
use crate::triple_point::balance_residual;
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// One member of the force-only family (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyMember {
    /// prescribed drop angle
    pub theta_d: f64,
    /// the wet membrane's angle (< 0: a bulge)
    pub theta_wm: f64,
    /// the dry membrane's angle, from the force balance (B1)–(B2)
    pub theta_dm: f64,
    /// mechanical tension of the wet part, T_wm^m
    pub t_wm_m: f64,
    /// mechanical tension of the dry part, T_dm^m
    pub t_dm_m: f64,
    /// total tension of the wet part, T_wm^m + gamma_sl + gamma_sv
    pub t_wm: f64,
    /// total tension of the dry part, T_dm^m + 2 gamma_sv
    pub t_dm: f64,
    /// a
    pub contact_radius: f64,
    /// A, reference (pre-stretched) radius of the contact circle, (3.7)
    pub contact_reference: f64,
    /// meridional stretch on the wet side of the triple point (from the
    /// pre-stretched state)
    pub stretch_s_wet: f64,
    /// meridional stretch on the dry side of the triple point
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
    settings.validate()?;
    supported(scene)?;
    let mut work = Work::new(scene.budget());
    let (v, w2) = (scene.volume(), scene.gravity());
    let sys = Membrane::new(scene, tolerance(settings), Stage::Volume { omega2: w2 });
    let x: [f64; M] = equilibrium(&sys, &mut work, settings, v, w2)?;
    let uniform = Problem::new(scene, tolerance(settings), w2, v, Closure::Uniform);
    let th0 = uniform.shape(&x).map_err(|_| unshootable())?.theta_d;
    if th0 == theta_d {
        return member(scene, settings, theta_d, &x);
    }
    // the uniform solution is the family member at th0
    let fam = sys.at(Stage::Angle {
        omega2: w2,
        volume: v,
    });
    let mut b = corrector(fam, &mut work, settings);
    let opts = Options {
        first_step: 0.5,
        min_step: 1e-3,
        cheap_iterations: 4,
        max_steps: settings.max_continuation_steps,
        ..Options::default()
    };
    let path = follow_natural(&mut b, x, th0, &[theta_d], &opts, false);
    let x = classify::finish(&b, &path, (th0, x), theta_d)?;
    member(scene, settings, theta_d, &x)
}

fn member(
    scene: &Scene,
    st: &ShootSettings,
    theta_d: f64,
    x: &[f64; M],
) -> Result<FamilyMember, ShootError> {
    let pb = Problem::new(
        scene,
        tolerance(st),
        scene.gravity(),
        scene.volume(),
        Closure::Family { theta_d },
    );
    let s = pb.shape(x).map_err(|_| unshootable())?;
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
    let bad = nums.iter().filter(|v| !v.is_finite()).count();
    if bad > 0 {
        return Err(ShootError::Rejected {
            checks: vec![CheckFailure {
                check: Check::Finite,
                value: bad as f64,
                allowed: 0.0,
            }],
        });
    }
    Ok(m)
}
