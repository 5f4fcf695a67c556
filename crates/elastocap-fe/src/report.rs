//! The user-facing result: an [`elastocap_model::Report`] from a [`Solution`].

use elastocap_model::{ContactLine, MembraneLaw, MembraneSide, Quantity, Report};

use crate::mesh::Part;
use crate::problem::MembraneModel;
use crate::solution::Solution;
use crate::triple_point::{analyze, membrane_elements, meridional_residual, MembraneContact};

/// Areas / (2 pi) of the wet and dry membrane, (3.13).
pub fn membrane_areas(sol: &Solution) -> (f64, f64) {
    let (mut wet, mut dry) = (0.0, 0.0);
    for e in sol.state.mesh.elements.iter() {
        if !matches!(e.part, Part::Wet | Part::Dry) {
            continue;
        }
        let g = e.geometry(&e.gather(&sol.state.u));
        let omega = 0.5 * (g.xa[0] + g.xb[0]) * g.length();
        if e.part == Part::Wet {
            wet += omega
        } else {
            dry += omega
        }
    }
    (wet, dry)
}

/// The membrane's numbers of a report: (t_m, tm_variation,
/// pretension_residual, meridional_residual, contact line).
struct MembraneNumbers {
    t_m: f64,
    tm_variation: f64,
    pretension_residual: f64,
    meridional_residual: f64,
    contact_line: ContactLine,
}

fn membrane_numbers(
    sol: &Solution,
    mc: &MembraneContact,
    model: &MembraneModel,
) -> MembraneNumbers {
    let pb = &sol.state.problem;
    let s = pb.scene();
    let t_m = 0.5 * (mc.wet.t_s_m + mc.dry.t_s_m);
    let els = membrane_elements(pb, &sol.state.mesh, &sol.state.u);
    let spread = |part: Option<Part>| {
        let (mn, mx, sum, n) = els
            .iter()
            .filter(|x| part.is_none_or(|p| x.part == p))
            .fold(
                (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0),
                |(a, b, s, n), x| (a.min(x.t_s), b.max(x.t_s), s + x.t_s, n + 1),
            );
        (mn, mx, sum / n as f64)
    };
    let equibiaxial = model.law.equibiaxial();
    let (ow, od) = membrane_areas(sol);
    // one uniform I2 tension: T^m = T0^m (current area) / (pre-stretched
    // area) (ERRATA item 6, (3.15) restated) is the reported T^m, from the
    // frustum areas: at 100 elements 1e-10 off where the contact line's
    // extrapolated stretches are 1e-7 off; (3.15) checks the latter
    let t_m_local = t_m;
    // (not on a member of the force-only family: its frozen A makes T^m jump)
    let t_m = if model.uniform && sol.state.frozen_contact_reference.is_none() {
        2.0 * model.t0m * (ow + od)
    } else {
        t_m
    };
    let (tm_variation, t0_pred) = if model.uniform {
        // (2.12): one uniform T^m over the whole membrane; (3.15) with the
        // contact line's: T0 = T^m / (2 (Omega_wm + Omega_dm)) + 2 gamma_sv
        let (mn, mx, _) = spread(None);
        (
            (mx - mn) / t_m,
            t_m_local / (2.0 * (ow + od)) + 2.0 * s.gamma_sv(),
        )
    } else if equibiaxial {
        // a swollen I2 membrane: T^m uniform on each side; (3.7) and (3.10)
        // with the wet pre-tension q T0^m give
        // T0^m = 1 / (2 (q Omega_wm / T_wm^m + Omega_dm / T_dm^m))
        let side = |p| {
            let (mn, mx, mean) = spread(Some(p));
            (mx - mn) / mean
        };
        let q = model.wet_ratio;
        (
            side(Part::Wet).max(side(Part::Dry)),
            1.0 / (2.0 * (q * ow / mc.wet.t_s_m + od / mc.dry.t_s_m)) + 2.0 * s.gamma_sv(),
        )
    } else {
        // T_s != T_phi: neither holds; (2.3a) is the check
        (f64::NAN, f64::NAN)
    };
    let total = |x: f64| model.lambda0.map(|l0| l0 * x);
    let side = |m: &crate::triple_point::Side, gamma: f64| MembraneSide {
        stretch_s: m.stretch_s,
        stretch_phi: mc.stretch_phi,
        stretch_s_total: total(m.stretch_s),
        stretch_phi_total: total(mc.stretch_phi),
        t_s_m: m.t_s_m,
        t_phi_m: m.t_phi_m,
        t_s: m.t_s_m + gamma,
        t_phi: m.t_phi_m + gamma,
    };
    MembraneNumbers {
        t_m,
        tm_variation,
        pretension_residual: (t0_pred - s.pretension()).abs() / s.pretension(),
        meridional_residual: meridional_residual(&els),
        contact_line: ContactLine {
            wet: side(&mc.wet, pb.gamma_wet),
            dry: side(&mc.dry, pb.gamma_dry),
        },
    }
}

/// Build the report of a solution. Membrane quantities are NaN (JSON
/// `null`) on a rigid substrate, the I2-only checks (`tm_variation`,
/// `pretension_residual`) NaN for a law with T_s != T_phi. A solution
/// whose estimate says so reports the Richardson-extrapolated values.
pub fn report(sol: &Solution) -> Report {
    let mut rep = discrete_report(sol);
    if sol.estimate.extrapolated {
        use_extrapolated(&mut rep);
    }
    rep
}

/// [`report`] with the discrete solution's own values, never the
/// Richardson-extrapolated ones.
pub fn discrete_report(sol: &Solution) -> Report {
    let tp = analyze(sol);
    let pb = &sol.state.problem;
    let s = pb.scene();
    let nan = f64::NAN;
    let membrane = match (tp.membrane.as_ref(), pb.membrane.as_ref()) {
        (Some(mc), Some(model)) => Some((mc, membrane_numbers(sol, mc, model))),
        _ => None,
    };
    let z_apex = sol.state.mesh.curves(&sol.state.u).drop[0][1];
    let beta = 0.5 * (sol.state.p - pb.omega2 * z_apex);
    let m = membrane.as_ref();
    let mut rep = Report {
        method: "fe".into(),
        status: sol.status(),
        reason: sol.outcome().reason().cloned(),
        checks_failed: sol.outcome().checks_failed().to_vec(),
        not_resolved: sol.outcome().not_resolved().cloned(),
        kind: s.kind().name().into(),
        volume: s.volume(),
        pretension: s.pretension(),
        theta_d_deg: tp.theta_d.to_degrees(),
        theta_wm_deg: m.map_or(nan, |(c, _)| c.theta_wm.to_degrees()),
        theta_dm_deg: m.map_or(nan, |(c, _)| c.theta_dm.to_degrees()),
        t_wm: m.map_or(nan, |(c, _)| c.t_wm),
        t_dm: m.map_or(nan, |(c, _)| c.t_dm),
        t_m: m.map_or(nan, |(_, n)| n.t_m),
        contact_radius: tp.contact_radius,
        contact_reference: m.map_or(nan, |(c, _)| c.contact_reference),
        apex_height: z_apex,
        apex_curvature: beta,
        pressure: sol.state.p,
        energy: sol.info.energy,
        stretch_s_wet: m.map_or(nan, |(c, _)| c.wet.stretch_s),
        stretch_s_dry: m.map_or(nan, |(c, _)| c.dry.stretch_s),
        stretch_jump: m.map_or(nan, |(c, _)| {
            (c.wet.stretch_s - c.dry.stretch_s).abs() / c.dry.stretch_s
        }),
        force_balance_residual: tp.force_balance_residual,
        tm_variation: m.map_or(nan, |(_, n)| n.tm_variation),
        pretension_residual: m.map_or(nan, |(_, n)| n.pretension_residual),
        lambda0: pb.membrane.as_ref().and_then(|x| x.lambda0),
        contact_line: m.map(|(_, n)| n.contact_line),
        contact_residual: m.map_or(nan, |(c, _)| c.contact_residual),
        meridional_residual: m.map_or(nan, |(_, n)| n.meridional_residual),
        newton_iterations: sol.info.iterations,
        kkt_residual: sol.info.kkt_residual,
        stable: sol.info.stable,
        kkt_negative_eigenvalues: Some(sol.info.kkt_inertia.negative),
        elements: Some(sol.state.mesh.layout.elements()),
        effects: sol.effects(),
        errors: sol.estimate.errors.clone(),
        solve_ms: sol.info.elapsed.as_secs_f64() * 1e3,
        extrapolated: false,
        contact: None,
    };
    // a pinned line: its force, signed stretch jump and drop area
    rep.contact = crate::pinning::contact_report(sol, &rep);
    if let (Some(c), None) = (rep.contact, pb.membrane.as_ref()) {
        let cos_young = pb.gamma_dry - pb.gamma_wet;
        rep.force_balance_residual =
            crate::pinning::plane_balance_residual(&rep, cos_young, c.pinning_force);
    }
    rep
}

/// The report's quantities replaced by their Richardson-extrapolated
/// values, and its error estimates by theirs.
fn use_extrapolated(rep: &mut Report) {
    let Some(e) = rep.errors.as_ref() else {
        return;
    };
    let (Some(values), Some(errors)) = (e.extrapolated.clone(), e.extrapolated_errors.clone())
    else {
        return;
    };
    for (q, v) in values
        .iter()
        .filter_map(|(n, v)| Some((Quantity::from_name(n)?, *v)))
    {
        if q.has_estimate() {
            rep.set(q, v);
        }
    }
    if let Some(e) = rep.errors.as_mut() {
        e.estimates = errors;
        e.method = format!("extrapolated, {}", e.method);
    }
    rep.extrapolated = true;
}
