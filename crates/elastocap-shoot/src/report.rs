//! Fill the model's [`Report`] from a converged shape.

use elastocap_model::{Report, Scene};

use crate::energy::{free_energy, reference_radius_sq};
use crate::shape::Shape;
use crate::triple_point::balance_residual;
use crate::ShootError;

/// Solver bookkeeping that goes into the report.
pub struct Meta {
    pub residual: f64,
    pub iterations: usize,
}

/// The report of a uniform-tension solution; typed error if anything is not finite.
pub fn build(scene: &Scene, s: &Shape, meta: &Meta) -> Result<Report, ShootError> {
    let j = scene.kind.j();
    let t0m = scene.mechanical_pretension();
    let w2 = scene.omega2.unwrap_or(0.0);
    let a_ref = reference_radius_sq(s, t0m).sqrt();
    // meridional stretch (relative to the pre-stretched state): k / lambda_phi
    let stretch = (s.t_wm_m / t0m) * a_ref / s.a;
    let r = Report {
        method: "shooting".into(),
        status: "converged".into(),
        kind: scene.kind.name().into(),
        volume: scene.volume,
        pretension: scene.pretension,
        theta_d_deg: s.theta_d.to_degrees(),
        theta_wm_deg: s.theta_wm.to_degrees(),
        theta_dm_deg: s.theta_dm.to_degrees(),
        t_wm: s.t_wm,
        t_dm: s.t_dm,
        t_m: s.t_wm_m,
        contact_radius: s.a,
        contact_reference: a_ref,
        apex_curvature: s.beta,
        pressure: s.p,
        energy: free_energy(s, w2, scene.gamma_sv(), scene.gamma_sl(), t0m),
        stretch_s_wet: stretch,
        stretch_s_dry: stretch,
        stretch_jump: 0.0,
        force_balance_residual: balance_residual(
            j, s.theta_d, s.theta_wm, s.theta_dm, s.t_wm, s.t_dm,
        ),
        tm_variation: 0.0,
        pretension_residual: ((s.t0 - scene.pretension) / scene.pretension).abs(),
        newton_iterations: meta.iterations,
        kkt_residual: meta.residual,
        // the small-volume branch (see `shoot`); the Hessian is not computed
        stable: true,
        kkt_negative_eigenvalues: 1,
        elements: 0,
        effects: scene.effects(),
    };
    let nums = [
        r.theta_d_deg,
        r.theta_wm_deg,
        r.theta_dm_deg,
        r.t_wm,
        r.t_dm,
        r.contact_reference,
        r.pressure,
        r.energy,
        r.stretch_s_wet,
        r.force_balance_residual,
        r.pretension_residual,
        r.kkt_residual,
    ];
    if nums.iter().any(|v| !v.is_finite()) {
        return Err(ShootError::NoEquilibrium {
            reason: "the converged shape has a non-finite derived quantity".into(),
        });
    }
    Ok(r)
}
