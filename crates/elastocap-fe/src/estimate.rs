//! A-posteriori error estimates by Richardson extrapolation: the scheme
//! converges at order 2 (docs/theory.md §6), so with q_h on the mesh and
//! q_2h on the mesh of half the elements, |q_h - q| ~ |q_h - q_2h| / 3.
//! A third mesh (4h) gives each quantity's observed order; where it is not
//! close to 2 that quantity is not in the asymptotic range and gets the
//! conservative max(|q_h - q_2h|, |q_2h - q_4h| / 4); `asymptotic` is
//! true when every quantity converges at order 2.

use std::collections::BTreeMap;

use elastocap_model::report::{MEMBRANE_QUANTITIES, QUANTITIES};
use elastocap_model::{Errors, Report};

use crate::problem::Problem;
use crate::solution::Solution;

/// The quantities of [`QUANTITIES`] that exist for the problem's support
/// (a rigid plane has no membrane angles, tensions or stretches).
pub fn present_quantities(problem: &Problem) -> Vec<&'static str> {
    QUANTITIES
        .into_iter()
        .filter(|q| problem.membrane.is_some() || !MEMBRANE_QUANTITIES.contains(q))
        .collect()
}

/// Observed orders within this range count as asymptotic.
pub const ASYMPTOTIC_ORDER: (f64, f64) = (1.6, 2.6);

/// The floor of every estimate: what the Newton tolerance leaves in a
/// quantity — at the default scaled KKT tolerance 1e-10, 1e-7 deg for
/// angles and 1e-9 max(1, |q|) for the others, in proportion otherwise.
fn floor(q: &str, value: f64, newton_tolerance: f64) -> f64 {
    let k = newton_tolerance / 1e-10;
    if q.ends_with("_deg") {
        1e-7 * k
    } else {
        1e-9 * k * value.abs().max(1.0)
    }
}

/// The floor of the angle estimates in radians at a Newton tolerance.
pub fn angle_floor_rad(newton_tolerance: f64) -> f64 {
    floor("_deg", 0.0, newton_tolerance).to_radians()
}

/// The estimate of one quantity from its values on the meshes h, 2h and
/// (when there) 4h, with the mesh ratio squared `r2`: (estimate,
/// observed order, asymptotic). Each quantity is judged by its own order:
/// a quantity still pre-asymptotic while the others converge (an apex
/// curvature, a drop angle whose two coarse values agree by accident) gets
/// the conservative estimate max(|q_h - q_2h|, |q_2h - q_4h| / r2).
fn one(q: &str, a: f64, b: f64, c: Option<f64>, r2: f64, tol: f64) -> (f64, Option<f64>, bool) {
    let d1 = (a - b).abs();
    let fl = floor(q, a, tol);
    let Some(c) = c else {
        return ((d1 / (r2 - 1.0)).max(fl), None, false);
    };
    let d2 = (b - c).abs();
    if d1 <= fl && d2 <= 4.0 * fl {
        // both differences at the level of the solver's tolerance
        return (fl, None, true);
    }
    let p = (d2 / d1).log2();
    let asymptotic = p >= ASYMPTOTIC_ORDER.0 && p <= ASYMPTOTIC_ORDER.1;
    let e = if asymptotic {
        d1 / (r2 - 1.0)
    } else {
        d1.max(d2 / r2)
    };
    (e.max(fl), p.is_finite().then_some(p), asymptotic)
}

/// The estimate of a converged solution with its coarser levels, solved to
/// the scaled KKT tolerance `newton_tolerance`.
pub fn richardson(sol: &Solution, fine: &Report, newton_tolerance: f64) -> Errors {
    let levels: Vec<&Report> = sol.coarser.iter().map(|c| &c.report).collect();
    let coarse = levels[0];
    let n_f = sol.elements() as f64;
    let n_c = sol.coarser[0].elements as f64;
    let r2 = (n_f / n_c).powi(2);
    let mut orders: Vec<f64> = Vec::new();
    let mut all_asymptotic = levels.len() > 1;
    let r2c = sol
        .coarser
        .get(1)
        .map(|cc| (n_c / cc.elements as f64).powi(2));
    let mut estimates = BTreeMap::new();
    let mut extrapolated = BTreeMap::new();
    let mut extrapolated_errors = BTreeMap::new();
    for q in present_quantities(&sol.problem) {
        let get = |r: &Report| r.quantity(q).unwrap_or(f64::NAN);
        let (a, b) = (get(fine), get(coarse));
        let c = levels.get(1).map(|r| get(r));
        let (e, p, asymptotic) = one(q, a, b, c, r2, newton_tolerance);
        if let Some(p) = p {
            orders.push(p);
        }
        all_asymptotic &= asymptotic;
        estimates.insert(q.to_string(), e);
        let ext = a + (a - b) / (r2 - 1.0);
        extrapolated.insert(q.to_string(), ext);
        // the extrapolated value's error: from the extrapolation one level
        // down, where the quantity converges at order 2
        let e_ext = match (c, r2c) {
            (Some(c), Some(r2c)) if asymptotic => {
                let ext_2h = b + (b - c) / (r2c - 1.0);
                ((ext - ext_2h).abs() / 7.0).max(floor(q, a, newton_tolerance))
            }
            _ => e + (ext - a).abs(),
        };
        extrapolated_errors.insert(q.to_string(), e_ext);
    }
    orders.sort_by(f64::total_cmp);
    let observed = (!orders.is_empty()).then(|| orders[orders.len() / 2]);
    Errors {
        method: format!(
            "richardson {}/{}{} elements",
            sol.elements(),
            sol.coarser[0].elements,
            sol.coarser
                .get(1)
                .map_or(String::new(), |c| format!("/{}", c.elements))
        ),
        estimates,
        observed_order: observed,
        asymptotic: all_asymptotic,
        extrapolated: Some(extrapolated),
        extrapolated_errors: Some(extrapolated_errors),
    }
}
