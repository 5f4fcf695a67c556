//! Fill the model's [`Report`] from a converged membrane shape, run its
//! acceptance checks and attach the error estimate.

use elastocap_model::{Check, CheckFailure, Report, Scene, Status};

use crate::energy::{free_energy, reference_radius_sq};
use crate::membrane::Membrane;
use crate::shape::{Problem, Shape, M};
use crate::stage::{Shooting, Stage};
use crate::triple_point::balance_residual;
use crate::{ShootError, ShootSettings};

/// The reported numbers of a uniform-tension shape.
pub fn fill(scene: &Scene, pb: &Problem, s: &Shape, iterations: usize) -> Report {
    let j = scene.j();
    let t0m = scene.mechanical_pretension();
    let a_ref = reference_radius_sq(s, t0m).sqrt();
    // meridional stretch (relative to the pre-stretched state): k / lambda_phi
    let stretch = (s.t_wm_m / t0m) * a_ref / s.a;
    let residual = pb
        .residual_of(s)
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    Report {
        method: "shooting".into(),
        status: Status::Converged,
        reason: None,
        checks_failed: Vec::new(),
        not_resolved: None,
        kind: scene.kind().name().into(),
        volume: pb.volume,
        pretension: scene.pretension(),
        theta_d_deg: s.theta_d.to_degrees(),
        theta_wm_deg: s.theta_wm.to_degrees(),
        theta_dm_deg: s.theta_dm.to_degrees(),
        t_wm: s.t_wm,
        t_dm: s.t_dm,
        t_m: s.t_wm_m,
        contact_radius: s.a,
        contact_reference: a_ref,
        apex_height: s.z_apex,
        apex_curvature: s.beta,
        pressure: s.p,
        energy: free_energy(s, pb.omega2, scene.gamma_sv(), scene.gamma_sl(), t0m),
        stretch_s_wet: stretch,
        stretch_s_dry: stretch,
        stretch_jump: 0.0,
        force_balance_residual: balance_residual(
            j, s.theta_d, s.theta_wm, s.theta_dm, s.t_wm, s.t_dm,
        ),
        tm_variation: 0.0,
        pretension_residual: ((s.t0 - scene.pretension()) / scene.pretension()).abs(),
        newton_iterations: iterations,
        kkt_residual: residual,
        // Every returned state lies on the branch from the small
        // zero-gravity drop (a minimum) before its first fold: a fold ends
        // the path (classify.rs), and along a volume-controlled branch
        // stability changes only at a fold. Inferred, not a Hessian; and
        // non-axisymmetric modes are not examined.
        stable: true,
        kkt_negative_eigenvalues: None,
        elements: None,
        effects: scene.effects(),
        errors: None,
        solve_ms: 0.0,
        extrapolated: false,
        lambda0: scene.pre_stretch(),
        contact_line: None,
        contact_residual: f64::NAN,
        meridional_residual: f64::NAN,
        contact: None,
    }
}

/// Numbers a report must have finite.
pub fn numbers(r: &Report) -> [f64; 17] {
    [
        r.theta_d_deg,
        r.theta_wm_deg,
        r.theta_dm_deg,
        r.t_wm,
        r.t_dm,
        r.t_m,
        r.contact_radius,
        r.contact_reference,
        r.apex_height,
        r.apex_curvature,
        r.pressure,
        r.energy,
        r.stretch_s_wet,
        r.stretch_s_dry,
        r.force_balance_residual,
        r.pretension_residual,
        r.kkt_residual,
    ]
}

/// Acceptance checks recomputed from the shape, independent of Newton's
/// stopping test: finite numbers, the requested volume (B4), (2.27)
/// relative to the largest tension, (3.15), and a state inside the clamp
/// that meets it (the meridians join, the catenoid reaches z = 0).
pub fn acceptance(r: &Report, s: &Shape, pb: &Problem, st: &ShootSettings) -> Vec<CheckFailure> {
    let allowed = (1e3 * st.newton_tol).max(1e-9);
    let mut out = Vec::new();
    let mut check = |check, value: f64, allowed: f64| {
        if !(value <= allowed) {
            out.push(CheckFailure {
                check,
                value,
                allowed,
            });
        }
    };
    let bad = numbers(r).iter().filter(|v| !v.is_finite()).count();
    check(Check::Finite, bad as f64, 0.0);
    check(
        Check::Volume,
        ((s.volume - pb.volume) / pb.volume).abs(),
        allowed,
    );
    let scale = s.t_wm.max(s.t_dm).max(1.0);
    check(
        Check::ForceBalance,
        r.force_balance_residual / scale,
        allowed,
    );
    check(Check::Pretension, r.pretension_residual, allowed);
    let inside = if s.a > 0.0 && s.a < 1.0 { 0.0 } else { 1.0 };
    let join = s
        .z_clamp
        .abs()
        .max((s.z_wm - s.z_t).abs())
        .max((s.r_wm - s.a).abs());
    check(Check::Geometry, inside + join, allowed);
    out
}

/// A converged state that cannot be shot again (never expected).
pub fn unshootable() -> ShootError {
    ShootError::Rejected {
        checks: vec![CheckFailure {
            check: Check::Geometry,
            value: 1.0,
            allowed: 0.0,
        }],
    }
}

/// The report of the membrane state `x` at (omega2, V) = `at`, checked;
/// without error estimates (`estimate.rs`) and solve time.
pub fn membrane(
    sys: &Membrane,
    at: (f64, f64),
    x: &[f64; M],
    st: &ShootSettings,
    iterations: usize,
) -> Result<Report, ShootError> {
    // (omega2, V) exactly, not V = exp(ln V)
    let sys = sys.at(Stage::Gravity { volume: at.1 });
    let pb = sys.problem(at.0);
    let shape = pb.shape(x).map_err(|_| unshootable())?;
    let scene = sys
        .scene
        .with_volume(pb.volume)
        .unwrap_or_else(|_| sys.scene.clone());
    let r = fill(&scene, &pb, &shape, iterations);
    let checks = acceptance(&r, &shape, &pb, st);
    if !checks.is_empty() {
        return Err(ShootError::Rejected { checks });
    }
    Ok(r)
}
