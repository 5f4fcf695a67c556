//! A-posteriori error estimates by Richardson extrapolation: the scheme
//! converges at order 2 (docs/theory.md §6), so with q_h on the mesh and
//! q_2h on the mesh of half the elements, |q_h - q| ~ |q_h - q_2h| / 3.
//! A third mesh (4h) gives each quantity's observed order p; where it is not
//! close to 2 that quantity is not in the asymptotic range and gets the
//! conservative max(|q_h - q_2h|, |q_2h - q_4h| / 4); `asymptotic` is
//! true when every quantity converges at order 2. An observed order a
//! little below 2 (the apex height converges as h^2 log h: the axis) is
//! used as it is: |q_h - q| ~ |q_h - q_2h| / (2^p - 1).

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

/// The order p of a sequence whose error is C h^p, from the ratio
/// `d2 / d1` of its successive differences on meshes h, rho1 h and
/// rho1 rho2 h: d2 / d1 = rho1^p (rho2^p - 1) / (rho1^p - 1), which is
/// increasing in p (bisection on [0, 12]; log2(d2 / d1) when both ratios
/// are 2). Outside the bracket: the bracket's end; NaN for a NaN ratio.
fn observed_order(ratio: f64, rho1: f64, rho2: f64) -> f64 {
    if ratio.is_nan() {
        return f64::NAN;
    }
    let f = |p: f64| {
        let (a, b) = (rho1.powf(p), rho2.powf(p));
        (a * (b - 1.0) / (a - 1.0)).ln() - ratio.ln()
    };
    let (mut lo, mut hi) = (1e-6, 12.0);
    if f(lo) >= 0.0 {
        return 0.0;
    }
    if f(hi) <= 0.0 {
        return hi;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The estimate of one quantity from its values on the meshes h, 2h and
/// (when there) 4h, with the mesh ratio squared `r2`. Each quantity is
/// judged by its own order: a quantity still pre-asymptotic while the
/// others converge (an apex curvature, a drop angle whose two coarse values
/// agree by accident) gets the conservative estimate
/// max(|q_h - q_2h|, |q_2h - q_4h| / r2).
#[derive(Debug, Clone, Copy, PartialEq)]
struct One {
    /// the estimated error of q_h
    error: f64,
    /// the observed order (three meshes, differences above the floor)
    order: Option<f64>,
    asymptotic: bool,
    /// the order the estimate uses: the observed one clamped to [1.6, 2]
    /// when asymptotic, 2 otherwise
    order_used: f64,
}

fn one(q: &str, a: f64, b: f64, c: Option<f64>, r2: f64, rho2: f64, tol: f64) -> One {
    let d1 = (a - b).abs();
    let fl = floor(q, a, tol);
    let order2 = |error: f64, order, asymptotic| One {
        error,
        order,
        asymptotic,
        order_used: 2.0,
    };
    let Some(c) = c else {
        return order2((d1 / (r2 - 1.0)).max(fl), None, false);
    };
    let d2 = (b - c).abs();
    if d1 <= fl && d2 <= 4.0 * fl {
        // both differences at the level of the solver's tolerance
        return order2(fl, None, true);
    }
    let p = observed_order(d2 / d1, r2.sqrt(), rho2);
    let asymptotic = p >= ASYMPTOTIC_ORDER.0 && p <= ASYMPTOTIC_ORDER.1;
    if !asymptotic {
        return order2(d1.max(d2 / r2).max(fl), p.is_finite().then_some(p), false);
    }
    // an order above 2 is a coarse level's h^4 content, not faster
    // convergence: never trusted beyond 2
    let used = p.min(2.0);
    One {
        error: (d1 / (r2.powf(used / 2.0) - 1.0)).max(fl),
        order: Some(p),
        asymptotic,
        order_used: used,
    }
}

/// The order-2 Richardson value of q_h and q_2h, mesh ratio squared `r2`.
fn extrapolate(q_h: f64, q_2h: f64, r2: f64) -> f64 {
    q_h + (q_h - q_2h) / (r2 - 1.0)
}

/// The error of the order-2 extrapolated value ext of q_h (`a`).
/// With a fourth mesh (8h) the extrapolations of (h, 2h), (2h, 4h) and
/// (4h, 8h) give the extrapolated sequence's own observed order p_e, and
/// the error is |ext - ext_2h| / (2^p_e - 1) with p_e clamped to [1, 4]
/// (below 1 the sequence is not converging: the raw estimate plus the
/// extrapolation's step). With three meshes p_e cannot be observed: the
/// extrapolated values are taken to converge at order 3 or better,
/// |ext - ext_2h| / 7 — an assumption, so a solve to a tolerance accepts
/// that estimate only with a margin (`Solver::refine`).
fn extrapolated_error(
    one: &One,
    (a, ext): (f64, f64),
    (ext_2h, ext_4h): (Option<f64>, Option<f64>),
    (r2, rho2): (f64, f64),
    fl: f64,
) -> f64 {
    let fallback = one.error + (ext - a).abs();
    let Some(ext_2h) = ext_2h.filter(|_| one.asymptotic) else {
        return fallback;
    };
    let d1 = (ext - ext_2h).abs();
    let Some(ext_4h) = ext_4h else {
        return (d1 / 7.0).max(fl);
    };
    let d2 = (ext_2h - ext_4h).abs();
    if d1 <= fl && d2 <= 4.0 * fl {
        return fl;
    }
    let p = observed_order(d2 / d1, r2.sqrt(), rho2);
    if !(p >= 1.0) {
        return fallback.max(fl);
    }
    (d1 / (r2.powf(p.min(4.0) / 2.0) - 1.0)).max(fl)
}

/// The estimate of a converged solution with its coarser levels, solved to
/// the scaled KKT tolerance `newton_tolerance`.
pub fn richardson(sol: &Solution, fine: &Report, newton_tolerance: f64) -> Errors {
    let reports: Vec<&Report> = std::iter::once(fine)
        .chain(sol.coarser.iter().map(|c| &c.report))
        .collect();
    let elements: Vec<usize> = std::iter::once(sol.elements())
        .chain(sol.coarser.iter().map(|c| c.elements))
        .collect();
    // the mesh ratio squared between each level and the next coarser one
    let r2s: Vec<f64> = elements
        .windows(2)
        .map(|w| (w[0] as f64 / w[1] as f64).powi(2))
        .collect();
    let r2 = r2s[0];
    let rho2 = r2s.get(1).map_or(2.0, |r| r.sqrt());
    let mut orders: Vec<f64> = Vec::new();
    let mut all_asymptotic = reports.len() > 2;
    let mut estimates = BTreeMap::new();
    let mut extrapolated = BTreeMap::new();
    let mut extrapolated_errors = BTreeMap::new();
    for q in present_quantities(&sol.problem) {
        let v: Vec<f64> = reports
            .iter()
            .map(|r| r.quantity(q).unwrap_or(f64::NAN))
            .collect();
        // ext[k]: the extrapolation of levels k and k + 1
        let ext: Vec<f64> = (0..r2s.len())
            .map(|k| extrapolate(v[k], v[k + 1], r2s[k]))
            .collect();
        let o = one(q, v[0], v[1], v.get(2).copied(), r2, rho2, newton_tolerance);
        if let Some(p) = o.order {
            orders.push(p);
        }
        all_asymptotic &= o.asymptotic;
        estimates.insert(q.to_string(), o.error);
        extrapolated.insert(q.to_string(), ext[0]);
        let fl = floor(q, v[0], newton_tolerance);
        let e = extrapolated_error(
            &o,
            (v[0], ext[0]),
            (ext.get(1).copied(), ext.get(2).copied()),
            (r2, rho2),
            fl,
        );
        extrapolated_errors.insert(q.to_string(), e);
    }
    orders.sort_by(f64::total_cmp);
    let observed = (!orders.is_empty()).then(|| orders[orders.len() / 2]);
    let counts: Vec<String> = elements.iter().map(usize::to_string).collect();
    Errors {
        method: format!("richardson {} elements", counts.join("/")),
        estimates,
        observed_order: observed,
        asymptotic: all_asymptotic,
        extrapolated: Some(extrapolated),
        extrapolated_errors: Some(extrapolated_errors),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q(h) = 1 + c2 h^2 + c3 h^2 ln h + c4 h^4 on h, 2h, 4h: the estimates
    /// against the true errors of q_h and of its extrapolation.
    fn ratios(c2: f64, c3: f64, c4: f64, h: f64) -> (f64, f64, One) {
        let q = |h: f64| 1.0 + c2 * h * h + c3 * h * h * h.ln() + c4 * h.powi(4);
        let (a, b, c) = (q(h), q(2.0 * h), q(4.0 * h));
        let o = one("x", a, b, Some(c), 4.0, 2.0, 1e-30);
        let fl = floor("x", a, 1e-30);
        let d = q(8.0 * h);
        let (ext, ext_2h, ext_4h) = (
            extrapolate(a, b, 4.0),
            extrapolate(b, c, 4.0),
            extrapolate(c, d, 4.0),
        );
        let e_ext = extrapolated_error(&o, (a, ext), (Some(ext_2h), Some(ext_4h)), (4.0, 2.0), fl);
        ((a - 1.0).abs() / o.error, (ext - 1.0).abs() / e_ext, o)
    }

    #[test]
    fn a_pure_order_two_sequence_is_estimated_exactly() {
        let (raw, _, o) = ratios(3.0, 0.0, 0.0, 1e-2);
        assert!((raw - 1.0).abs() < 1e-9, "{raw}");
        assert!(o.asymptotic && (o.order.unwrap() - 2.0).abs() < 1e-9);
    }

    #[test]
    fn an_h2_log_h_sequence_is_estimated_within_a_factor_of_the_truth() {
        // the apex height of data/scenes/pendent.toml, fitted over 100 to
        // 1600 elements (h = 1/N): observed orders 1.65-1.8 from 200 on
        for h in [5e-3, 2.5e-3, 1.25e-3, 6.25e-4] {
            let (raw, ext, o) = ratios(0.24, 0.27, 0.0, h);
            assert!(o.asymptotic && o.order_used < 2.0, "{o:?}");
            assert!((0.8..1.25).contains(&raw), "raw {raw} at h = {h}");
            assert!(
                (1.0 / 3.0..3.0).contains(&ext),
                "extrapolated {ext} at h = {h}"
            );
        }
    }

    #[test]
    fn an_h4_term_never_makes_the_estimate_smaller_than_order_two_gives() {
        // an observed order above 2 from a coarse level's h^4 content
        let (raw, ext, o) = ratios(1.0, 0.0, 400.0, 1e-2);
        assert!(o.order.unwrap() > 2.0 && o.order_used == 2.0, "{o:?}");
        assert!(raw <= 1.0, "raw {raw}");
        // a pure h^4 remainder: the four meshes see order 4 exactly
        assert!((ext - 1.0).abs() < 1e-6, "extrapolated {ext}");
    }

    #[test]
    fn the_observed_order_of_unequal_mesh_ratios() {
        // levels 128/64/35 (a part at its minimum of 8 elements)
        let (rho1, rho2): (f64, f64) = (2.0, 64.0 / 35.0);
        for p in [1.0, 1.7, 2.0, 3.0, 4.0] {
            let (d1, d2) = (rho1.powf(p) - 1.0, rho1.powf(p) * (rho2.powf(p) - 1.0));
            let got = observed_order(d2 / d1, rho1, rho2);
            assert!((got - p).abs() < 1e-9, "{got} for {p}");
        }
        assert!((observed_order(4.0, 2.0, 2.0) - 2.0).abs() < 1e-12);
    }
}
