//! A drop hanging from a needle's rim (`[substrate] needle = true`,
//! docs/pinned.md) by the finite elements: a pendent drop under a rigid
//! plate whose line is pinned at the rim (the flat tip carries no surface
//! energy, the angle at the rim is free; `pinning.rs`).
//!
//! The needle scene's lengths are by the needle's outer radius R, and its
//! drop reaches several R from the axis; the FE's plane ends at the clamp
//! radius 1 (no drop node may pass it). So the FE solves the similar scene
//! with every length times [`RIM_RADIUS`] s: the rim at a = s, volume
//! V s^3, omega2 / s^2 (omega2 = delta_rho g L^2 / gamma with L = R / s);
//! the report is scaled back (lengths / s, curvatures and pressures * s,
//! areas and energies / s^2). The mesh is similar at every s: the result
//! does not depend on it (0.15 and 0.2 give the same digits).
//!
//! The largest volume the needle holds is the fold of the held branch
//! (`pinned_fold.rs`, scaled back by s^3); past it the solve is that fold
//! (`no equilibrium`, V_max with its estimate). Gibbs' criterion at the
//! rim: the angle there within [theta_Y, theta_Y + 90 deg] of the needle's
//! own Young angle (`[surface]`; [0, 270] without one); outside it the line
//! would climb the needle's wall or recede onto its tip, which is not
//! modelled: a typed `leaves_pin`.

use elastocap_model::{
    ContactReport, ContactState, Errors, NoEquilibrium, Profile, Quantity, Report, Scene,
    SceneError, Status,
};

use crate::request::Request;
use crate::solution::{Outcome, Solution, SolveError};
use crate::solver::Solver;

/// The rim's radius in the FE's lengths: the drop of a tensiometry scene
/// (Wo up to 0.9: a few R wide) stays inside the clamp radius 1.
pub const RIM_RADIUS: f64 = 0.2;

/// The FE's scene of a needle scene: the pendent drop under a plate,
/// pinned at a = [`RIM_RADIUS`], lengths scaled by it.
pub fn plate_scene(needle: &Scene) -> Result<Scene, SceneError> {
    let s = RIM_RADIUS;
    let mut toml = format!(
        "kind = \"pendent\"\n[drop]\nvolume = {:e}\n[substrate]\nrigid = true\n",
        needle.volume() * s * s * s
    );
    if let Some(w) = needle.omega2() {
        toml.push_str(&format!("[gravity]\nomega2 = {:e}\n", w / (s * s)));
    }
    toml.push_str(&format!("[contact]\npinned = true\ncontact_radius = {s}\n"));
    let plate = Scene::from_toml_str(&toml)?
        .with_tolerance(needle.mesh().tolerance)?
        .with_budget(needle.budget())?;
    if needle.elements_given() {
        plate.with_elements(needle.elements())
    } else {
        Ok(plate)
    }
}

/// Gibbs' range of the angle at a sharp rim (a flat tip meeting a vertical
/// wall), degrees: [theta_Y, theta_Y + 90] for the needle's Young angle,
/// [0, 270] for any wettability.
pub fn rim_range_deg(needle: &Scene) -> (f64, f64) {
    match needle.surface() {
        Some(s) => {
            let y = s.young_angle().to_degrees();
            (y, y + 90.0)
        }
        None => (0.0, 270.0),
    }
}

/// `rep` of the plate scene in the needle's units (lengths by R).
fn to_needle_units(mut rep: Report, needle: &Scene) -> Report {
    let s = RIM_RADIUS;
    // a quantity's value scales back as s^-(the power of length in its unit)
    let scale =
        |q: &str| Quantity::from_name(q).map_or(1.0, |q| s.powi(-q.dimension().length_power()));
    for (q, slot) in [
        (Quantity::ContactRadius, &mut rep.contact_radius),
        (Quantity::ApexHeight, &mut rep.apex_height),
        (Quantity::ApexCurvature, &mut rep.apex_curvature),
        (Quantity::Pressure, &mut rep.pressure),
        (Quantity::Energy, &mut rep.energy),
    ] {
        *slot *= scale(q.name());
    }
    // (the state a fold's walk reached lies at a smaller volume)
    rep.volume = if rep.status == Status::Converged {
        needle.volume()
    } else {
        rep.volume * scale(Quantity::Volume.name())
    };
    let area = rep.contact.map_or(f64::NAN, |c| c.drop_area) * scale(Quantity::DropArea.name());
    let worthington = rep.volume * needle.gravity() / (2.0 * std::f64::consts::PI);
    rep.contact = Some(ContactReport {
        drop_area: area,
        worthington,
        ..ContactReport::empty(ContactState::Pinned)
    });
    if let Some(e) = rep.errors.as_mut() {
        scale_errors(e, &scale);
        // the volume is the scene's: Wo exact but for rounding
        e.set(Quantity::Worthington, 4.0 * f64::EPSILON * worthington);
    }
    rep.method = "fe (needle)".into();
    rep
}

fn scale_errors(e: &mut Errors, scale: &dyn Fn(&str) -> f64) {
    // the rim's force is no needle quantity (NaN, as the shooting's)
    e.remove(Quantity::PinningForce);
    let maps = [
        Some(&mut e.estimates),
        Some(&mut e.algebraic),
        e.extrapolated.as_mut(),
        e.extrapolated_errors.as_mut(),
    ];
    for m in maps.into_iter().flatten() {
        for (q, v) in m.iter_mut() {
            *v *= scale(q);
        }
    }
}

/// A fold's volumes in the needle's units (the plate's / s^3).
fn fold_to_needle_units(reason: Option<&mut NoEquilibrium>, needle: &Scene) {
    let k = RIM_RADIUS.powi(-3);
    if let Some(NoEquilibrium::Fold {
        limit,
        requested,
        limit_error,
        ..
    }) = reason
    {
        *limit *= k;
        *requested = needle.volume();
        if let Some(e) = limit_error.as_mut() {
            *e *= k;
        }
    }
}

/// The drop's profile of a needle solve ([`solve`]'s solution: the plate's
/// state) in the needle's units: r, z and the arc length by R, so the rim
/// is at (1, 0) and the apex at z = the report's apex height. A plate has
/// no membrane: the drop's curve alone.
pub fn profile(sol: &Solution) -> Profile {
    let mut p = crate::profile::profile(sol);
    let k = 1.0 / RIM_RADIUS;
    for row in &mut p.rows {
        row.s *= k;
        row.r *= k;
        row.z *= k;
    }
    p
}

/// Solve a needle scene: the FE's solution of its plate scene
/// ([`plate_scene`]) and the report in the needle's units, with the
/// largest volume the needle holds (its estimate beside the others) and
/// Gibbs' criterion at the rim checked. Past the largest volume the
/// solution's status is `no equilibrium` with the fold (its limit in the
/// needle's units); a rim angle outside [`rim_range_deg`] is `no
/// equilibrium`, `leaves_pin`. The solution's state is the plate's (its
/// lengths are the needle's times [`RIM_RADIUS`]); its `reason` is in the
/// needle's units.
pub fn solve(solver: &mut Solver, needle: &Scene) -> Result<(Solution, Report), SolveError> {
    let plate = plate_scene(needle)?;
    let mut sol = solver.solve_request(&Request::new(&plate))?;
    fold_to_needle_units(sol.outcome.reason_mut(), needle);
    let mut max_volume = None;
    if sol.converged() {
        let angle = crate::report::report(&sol).theta_d_deg;
        let (lo, hi) = rim_range_deg(needle);
        if !(angle >= lo && angle <= hi) {
            sol.outcome = Outcome::no_equilibrium(NoEquilibrium::LeavesPin {
                angle_deg: angle,
                min_deg: lo,
                max_deg: hi,
                needle: true,
            });
            sol.estimate.errors = None;
        } else if needle.gravity() > 0.0 {
            let settings = solver.settings().clone();
            max_volume = crate::pinned_fold::max_volume(&settings, &sol);
        }
    }
    let mut rep = to_needle_units(crate::report::report(&sol), needle);
    let k = RIM_RADIUS.powi(-3);
    if let (Some(c), Some((v, e))) = (rep.contact.as_mut(), max_volume) {
        c.max_volume = v * k;
        if let Some(errs) = rep.errors.as_mut() {
            errs.set(Quantity::MaxVolume, e * k);
        }
    }
    Ok((sol, rep))
}
