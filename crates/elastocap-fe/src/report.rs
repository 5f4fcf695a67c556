//! The user-facing result: an [`elastocap_model::Report`] from a [`Solution`].

use elastocap_model::{MembraneLaw, Report};

use crate::mesh::Part;
use crate::solution::Solution;
use crate::triple_point::{analyze, membrane_elements};

/// Areas / (2 pi) of the wet and dry membrane, (3.13).
pub fn membrane_areas(sol: &Solution) -> (f64, f64) {
    let (mut wet, mut dry) = (0.0, 0.0);
    for e in sol.mesh.elements.iter() {
        if e.part == Part::Drop {
            continue;
        }
        let g = e.geometry(&e.gather(&sol.u));
        let omega = 0.5 * (g.xa[0] + g.xb[0]) * g.length();
        if e.part == Part::Wet {
            wet += omega
        } else {
            dry += omega
        }
    }
    (wet, dry)
}

/// Build the report of a solution.
pub fn report(sol: &Solution) -> Report {
    let tp = analyze(sol);
    let pb = &sol.problem;
    let s = pb.scene();
    let t_m = 0.5 * (tp.t_m_wet + tp.t_m_dry);
    // the spread of the mechanical tension over the membrane: (2.12) says
    // uniform for an equibiaxial (I2) law
    let els = membrane_elements(pb, &sol.mesh, &sol.u);
    let (mn, mx) = els
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x.t_s), b.max(x.t_s))
        });
    let tm_variation = if pb.law.equibiaxial() {
        (mx - mn) / t_m
    } else {
        f64::NAN
    };
    let (ow, od) = membrane_areas(sol);
    // (3.15) with uniform T^m: T0 = T^m / (2 (Omega_wm + Omega_dm)) + 2 gamma_sv
    let t0_pred = t_m / (2.0 * (ow + od)) + 2.0 * s.gamma_sv();
    let z_apex = sol.mesh.curves(&sol.u).drop[0][1];
    let beta = 0.5 * (sol.p - pb.omega2 * z_apex);
    let mut rep = Report {
        method: "fe".into(),
        status: sol.status,
        reason: sol.reason.clone(),
        checks_failed: sol.checks_failed.clone(),
        kind: s.kind().name().into(),
        volume: s.volume(),
        pretension: s.pretension(),
        theta_d_deg: tp.theta_d.to_degrees(),
        theta_wm_deg: tp.theta_wm.to_degrees(),
        theta_dm_deg: tp.theta_dm.to_degrees(),
        t_wm: tp.t_wm,
        t_dm: tp.t_dm,
        t_m,
        contact_radius: tp.contact_radius,
        contact_reference: tp.contact_reference,
        apex_height: z_apex,
        apex_curvature: beta,
        pressure: sol.p,
        energy: sol.energy,
        stretch_s_wet: tp.stretch_s_wet,
        stretch_s_dry: tp.stretch_s_dry,
        stretch_jump: (tp.stretch_s_wet - tp.stretch_s_dry).abs() / tp.stretch_s_dry,
        force_balance_residual: tp.force_balance_residual,
        tm_variation,
        pretension_residual: if pb.law.equibiaxial() {
            (t0_pred - s.pretension()).abs() / s.pretension()
        } else {
            f64::NAN
        },
        newton_iterations: sol.iterations,
        kkt_residual: sol.kkt_residual,
        stable: sol.stable,
        kkt_negative_eigenvalues: Some(sol.kkt_inertia.negative),
        elements: Some(sol.mesh.layout.elements()),
        effects: sol.effects(),
        errors: sol.errors.clone(),
        solve_ms: sol.elapsed.as_secs_f64() * 1e3,
        extrapolated: false,
    };
    if sol.extrapolated {
        use_extrapolated(&mut rep);
    }
    rep
}

/// The report's quantities replaced by their Richardson-extrapolated
/// values, and its error estimates by theirs.
fn use_extrapolated(rep: &mut Report) {
    let Some(e) = rep.errors.as_mut() else {
        return;
    };
    let (Some(values), Some(errors)) = (e.extrapolated.clone(), e.extrapolated_errors.clone())
    else {
        return;
    };
    for (q, v) in &values {
        let slot = match q.as_str() {
            "theta_d_deg" => &mut rep.theta_d_deg,
            "theta_wm_deg" => &mut rep.theta_wm_deg,
            "theta_dm_deg" => &mut rep.theta_dm_deg,
            "t_wm" => &mut rep.t_wm,
            "t_dm" => &mut rep.t_dm,
            "t_m" => &mut rep.t_m,
            "contact_radius" => &mut rep.contact_radius,
            "contact_reference" => &mut rep.contact_reference,
            "apex_height" => &mut rep.apex_height,
            "apex_curvature" => &mut rep.apex_curvature,
            "pressure" => &mut rep.pressure,
            "energy" => &mut rep.energy,
            "stretch_s_wet" => &mut rep.stretch_s_wet,
            "stretch_s_dry" => &mut rep.stretch_s_dry,
            _ => continue,
        };
        *slot = *v;
    }
    e.estimates = errors;
    e.method = format!("extrapolated, {}", e.method);
    rep.extrapolated = true;
}
