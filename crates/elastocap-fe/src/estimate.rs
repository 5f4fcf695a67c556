//! A-posteriori error estimates by Richardson extrapolation over the nested
//! levels of a solve (h, 2h, 4h, 8h: the scheme converges at order 2,
//! docs/theory.md §6 and §8), with the algebraic error of each level — how
//! far one more Newton correction moves each quantity (`algebraic.rs`) —
//! as the floor below which a difference between levels means nothing.
//!
//! A quantity is *resolved* when two consecutive observed orders (from the
//! differences h-2h, 2h-4h and 4h-8h) lie in the band around 2, each order
//! tested with its differences' uncertainty (the levels' floors); its
//! estimate is Richardson's at the observed order (clamped to [1.5, 2]: an
//! order a little below 2 is real, h^2 log h at the axis; one above 2 is a
//! coarse level's h^4 content), plus its floor. Two rules give the
//! conservative estimate (order-1 bounds from the two finest differences,
//! max(|q_h - q_2h|, |q_2h - q_4h| / 2) at ratios 2) plus the floor instead:
//! both orders at or above the band (faster than order 2 at these levels),
//! and the finest difference at the floor with the next one at the floor
//! too or converging at order 2 or faster. Anything else — an order below
//! the band, an irregular sequence, too few levels — is not resolved, gets
//! the conservative estimate, and makes the state `not resolved`.

use std::collections::BTreeMap;

use elastocap_model::{Errors, Quantity, Report};

use crate::problem::Problem;
use crate::solution::Solution;

/// The quantities of [`Quantity::ESTIMATED`] that exist for the problem's
/// support (a rigid plane has no membrane angles, tensions or stretches).
pub fn present_quantities(problem: &Problem) -> Vec<Quantity> {
    let mut q: Vec<Quantity> = Quantity::ESTIMATED
        .into_iter()
        .filter(|q| problem.membrane.is_some() || !q.membrane_only())
        .collect();
    // a pinned line's own (`pinning.rs`)
    if problem.pin.is_some() {
        q.extend([Quantity::PinningForce, Quantity::DropArea]);
        if problem.membrane.is_some() {
            q.push(Quantity::StretchJumpSigned);
        }
    }
    q
}

/// Quantities evaluated pointwise from others (the stretches and T^m
/// extrapolated to the contact line from its two nearest elements, the apex
/// curvature from p - omega^2 z_apex): their sequences over the levels are
/// irregular where their errors are small next to the others' (measured:
/// orders 0.2-1.5 at 400-6400 elements on scenes whose other quantities
/// converge at 2.0). They get the conservative estimate when not resolved
/// and are listed in `unresolved`, but do not make the state unresolved.
pub const SECONDARY: [Quantity; 4] = [
    Quantity::TM,
    Quantity::StretchSWet,
    Quantity::StretchSDry,
    Quantity::ApexCurvature,
];

/// `name` is a [`SECONDARY`] quantity's.
pub fn is_secondary(name: &str) -> bool {
    SECONDARY.iter().any(|q| q.name() == name)
}

/// Observed orders within this range count as asymptotic. The lower edge
/// leaves room for the apex height's h^2 log h (the axis): observed 1.55-1.8
/// between 400 and 100 elements on pendent drops whose other quantities
/// converge at 2.0.
pub const ASYMPTOTIC_ORDER: (f64, f64) = (1.5, 2.6);

/// A difference between two levels within this multiple of the sum of
/// their floors is at the floor: it says nothing about the discretization.
pub const AT_FLOOR: f64 = 2.0;

/// Observed orders of the extrapolated sequence that are trusted: a clean
/// h^2 + h^4 remainder gives 4, the h^2 log h of the apex 2.
pub const EXTRAPOLATED_ORDER: (f64, f64) = (1.0, 4.6);
/// The most an extrapolated estimate divides by: order 3.5 (one observed
/// order cannot show that 4 holds).
const EXTRAPOLATED_ORDER_USED: f64 = 3.5;

/// Levels the resolution test needs: three differences, two orders.
pub const LEVELS: usize = 4;

/// The angle floor (radians) a scaled KKT tolerance typically leaves on
/// the default scenes: 1e-7 deg at 1e-10, in proportion otherwise. Only a
/// guide for the Newton tolerance of a solve to a tolerance; the estimates'
/// floors are each state's own (`algebraic.rs`).
pub fn angle_floor_rad(newton_tolerance: f64) -> f64 {
    (1e-7 * newton_tolerance / 1e-10).to_radians()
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
        // lo and hi adjacent: every further step leaves them as they are
        if mid == lo || mid == hi {
            break;
        }
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The estimate of one quantity from its values `v` on the levels (finest
/// first), their floors `fl` and the element ratios `rho` between
/// consecutive levels.
#[derive(Debug, Clone, PartialEq)]
struct One {
    /// the estimated error of q_h (discretization plus algebraic)
    error: f64,
    /// the observed orders from consecutive differences, finest first
    /// (`None` where the finer difference is at the floor)
    orders: Vec<Option<f64>>,
    resolved: bool,
    /// the order the estimate uses: the observed one clamped to [1.5, 2]
    /// when resolved, 2 otherwise
    order_used: f64,
}

/// The order of a difference ratio with the differences' uncertainties:
/// the interval of orders that differences d_a +- n_a (finer) and
/// d_b +- n_b (coarser) allow.
fn order_interval(d: (f64, f64), n: (f64, f64), rho: (f64, f64)) -> (f64, f64) {
    let (da, db) = d;
    let (na, nb) = n;
    let lo = observed_order((db - nb).max(0.0) / (da + na), rho.0, rho.1);
    let hi = if da > na {
        observed_order((db + nb) / (da - na), rho.0, rho.1)
    } else {
        12.0
    };
    (lo, hi)
}

fn in_band((lo, hi): (f64, f64)) -> bool {
    lo <= ASYMPTOTIC_ORDER.1 && hi >= ASYMPTOTIC_ORDER.0
}

/// Quantities at the axis, whose discretization error is h^2 (a + b ln h)
/// (the axis r = 0 of the axisymmetric elements): at 100-400 elements
/// their observed orders drift below 1.5 where b is large (measured: the
/// apex height of a pendent drop near its fold, orders 1.59 and 1.49 at
/// 400/300/200/100 elements, its error 0.44 times the conservative
/// estimate). They are resolved also when that form fits (`log_fit`).
pub const AXIS: [Quantity; 2] = [Quantity::ApexHeight, Quantity::ApexCurvature];

/// The fit of q* + a h^2 + b h^2 ln h through the three finest levels must
/// predict the fourth within this fraction of the coarsest difference (plus
/// the noise the levels' floors carry into the prediction). A pure power law
/// h^p misses by 0.14 of it at p = 1.4, 0.49 at p = 1; h^2 with an h^4
/// term of a tenth of it at 100 elements by 0.005 (levels 400/300/200/100).
pub const LOG_FIT: f64 = 0.1;

/// q* of the fit of q* + a h^2 + b h^2 ln h through the three finest of
/// `v` (h_0 = 1, h_{k+1} = rho_k h_k) when it predicts the fourth within
/// [`LOG_FIT`]; `None` otherwise.
fn log_fit(v: &[f64], fl: &[f64], rho: &[f64]) -> Option<f64> {
    if v.len() < 4 {
        return None;
    }
    let h = [1.0, rho[0], rho[0] * rho[1], rho[0] * rho[1] * rho[2]];
    let row = |x: f64| nalgebra::Vector3::new(1.0, x * x, x * x * x.ln());
    let m = nalgebra::Matrix3::from_rows(&[
        row(h[0]).transpose(),
        row(h[1]).transpose(),
        row(h[2]).transpose(),
    ]);
    let inv = m.try_inverse()?;
    // the prediction at level 3 as weights on levels 0-2
    let w = inv.transpose() * row(h[3]);
    let c = inv * nalgebra::Vector3::new(v[0], v[1], v[2]);
    let predicted = w[0] * v[0] + w[1] * v[1] + w[2] * v[2];
    let noise = w[0].abs() * fl[0] + w[1].abs() * fl[1] + w[2].abs() * fl[2] + fl[3];
    let miss = (predicted - v[3]).abs();
    (miss <= LOG_FIT * (v[2] - v[3]).abs() + AT_FLOOR * noise && c[0].is_finite()).then_some(c[0])
}

#[cfg(test)]
fn one(v: &[f64], fl: &[f64], rho: &[f64]) -> One {
    one_of(v, fl, rho, false)
}

/// [`one`] for a quantity at the axis (`axis`: [`AXIS`]) or not.
fn one_of(v: &[f64], fl: &[f64], rho: &[f64], axis: bool) -> One {
    let f0 = fl[0];
    let d: Vec<f64> = v.windows(2).map(|w| (w[0] - w[1]).abs()).collect();
    let n: Vec<f64> = fl.windows(2).map(|w| w[0] + w[1]).collect();
    let at_floor = |k: usize| d[k] <= AT_FLOOR * n[k];
    let orders: Vec<Option<f64>> = (0..d.len().saturating_sub(1))
        .map(|k| (!at_floor(k)).then(|| observed_order(d[k + 1] / d[k], rho[k], rho[k + 1])))
        .collect();
    // the order-1 bounds from the finest difference and from the next one
    // (its error at 2h by order 1, carried to h by order 1)
    let order_one = (d[0] + n[0]) / (rho[0] - 1.0);
    let conservative = match (d.get(1), rho.get(1)) {
        (Some(&d1), Some(&rho1)) => order_one.max((d1 + n[1]) / ((rho1 - 1.0) * rho[0])) + f0,
        _ => order_one + f0,
    };
    let unresolved = One {
        error: conservative,
        orders: orders.clone(),
        resolved: false,
        order_used: 2.0,
    };
    if d.len() < 2 {
        return unresolved;
    }
    let interval =
        |k: usize| order_interval((d[k], d[k + 1]), (n[k], n[k + 1]), (rho[k], rho[k + 1]));
    // at least the band's lower edge: converging at the scheme's order or faster
    let fast = |k: usize| interval(k).1 >= ASYMPTOTIC_ORDER.0;
    let conservatively = One {
        error: conservative,
        resolved: true,
        ..unresolved.clone()
    };
    // the finest difference in the algebraic noise: resolved to the floor
    // when the next one is in the noise too, or converges at order 2 or
    // faster (a difference at the floor hides no larger error then)
    if at_floor(0) {
        let next = at_floor(1) || (d.len() >= 3 && fast(1));
        return if next { conservatively } else { unresolved };
    }
    if d.len() < 3 {
        return unresolved;
    }
    // two consecutive orders, each in the band within its uncertainty
    if !(in_band(interval(0)) && in_band(interval(1))) {
        // at the axis: the h^2 log h form fits the four levels
        if let Some(q) = axis.then(|| log_fit(v, fl, rho)).flatten() {
            let at_edge = (d[0] + n[0]) / (rho[0].powf(ASYMPTOTIC_ORDER.0) - 1.0);
            return One {
                error: (v[0] - q).abs().max(at_edge) + f0,
                resolved: true,
                order_used: ASYMPTOTIC_ORDER.0,
                ..unresolved
            };
        }
        // both at or above the band (a coarse level's h^4 content): the
        // conservative estimate bounds the error
        let above = |k: usize| interval(k).0 >= ASYMPTOTIC_ORDER.0;
        return if above(0) && above(1) {
            conservatively
        } else {
            unresolved
        };
    }
    let used = orders[0].unwrap_or(2.0).clamp(ASYMPTOTIC_ORDER.0, 2.0);
    One {
        error: (d[0] + n[0]) / (rho[0].powf(used) - 1.0) + f0,
        orders,
        resolved: true,
        order_used: used,
    }
}

/// The order-2 Richardson value of q_h and q_2h, mesh ratio squared `r2`.
fn extrapolate(q_h: f64, q_2h: f64, r2: f64) -> f64 {
    q_h + (q_h - q_2h) / (r2 - 1.0)
}

/// The error of the order-2 extrapolated value ext of q_h (`a`), with
/// `fl` the extrapolated value's algebraic floor. With a fourth mesh (8h)
/// the extrapolations of (h, 2h), (2h, 4h) and (4h, 8h) give the
/// extrapolated sequence's own observed order p_e, and the error is
/// |ext - ext_2h| / (2^p_e - 1) with p_e at most 3.5 when it lies in
/// [`EXTRAPOLATED_ORDER`]; above it (a crossing of zero) |ext - ext_2h|;
/// below (not converging) the raw estimate plus the extrapolation's step. With three meshes p_e cannot be observed: the extrapolated
/// values are taken to converge at order 3 or better, |ext - ext_2h| / 7 —
/// an assumption, so a solve to a tolerance accepts that estimate only
/// with a margin (`Solver::refine`).
fn extrapolated_error(
    one: &One,
    (a, ext): (f64, f64),
    (ext_2h, ext_4h): (Option<f64>, Option<f64>),
    (r2, rho2): (f64, f64),
    fl: f64,
) -> f64 {
    let fallback = one.error + (ext - a).abs();
    let Some(ext_2h) = ext_2h.filter(|_| one.resolved) else {
        return fallback;
    };
    let d1 = (ext - ext_2h).abs();
    let Some(ext_4h) = ext_4h else {
        return d1 / 7.0 + fl;
    };
    let d2 = (ext_2h - ext_4h).abs();
    if d1 <= AT_FLOOR * fl && d2 <= 4.0 * AT_FLOOR * fl {
        return d1 + fl;
    }
    let p = observed_order(d2 / d1, r2.sqrt(), rho2);
    // below 1 not converging
    if !(p >= EXTRAPOLATED_ORDER.0) {
        return fallback;
    }
    // above the band: a crossing of zero between the coarser levels, or a
    // coarsest level whose parts could not all be halved (measured:
    // heldout18.toml at 256 elements, p_e 5.4 with the error 4.3 times
    // |ext - ext_2h| / 15): only order 1 is assumed, the step itself
    if p > EXTRAPOLATED_ORDER.1 {
        return d1 + fl;
    }
    d1 / (r2.powf(p.min(EXTRAPOLATED_ORDER_USED) / 2.0) - 1.0) + fl
}

/// The quantities of the triple point's force balance (5.12)-(5.13), by
/// unit: the three angles (deg), the membrane tensions. Each is a
/// combination of the others, so their discretization errors share the
/// same contributions (the drop's and the membrane's h^2 terms); near a
/// volume where one quantity's combination cancels (theta_wm and T_wm of
/// the default sessile scene at V 0.066, 1e-7 of theta_d's error at 400
/// elements) what remains is the contributions' h^4 terms and the levels'
/// spacing noise, and its orders say nothing (measured 1.60 and 0.16).
pub const BALANCES: [&[Quantity]; 2] = [
    &Quantity::ANGLES,
    &[Quantity::TWm, Quantity::TDm, Quantity::TM],
];

/// The spacing noise of level `k` in a balance whose quantities take the
/// values `siblings` (finest level first): the drop's nodes are re-guided
/// until their lengths vary by at most the spacing tolerance (`spacing`,
/// the setting, not the measured spread), so each level's h^2 error
/// constants vary by about that fraction of
/// the largest contribution, estimated by the balance's largest difference
/// between level k and the next coarser one (the coarsest: the last
/// difference). Below it a difference is at the floor.
fn balance_noise(siblings: &[Vec<f64>], k: usize, spacing: f64) -> f64 {
    siblings
        .iter()
        .filter(|v| v.len() >= 2)
        .map(|v| {
            let j = k.min(v.len() - 2);
            (v[j] - v[j + 1]).abs()
        })
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max)
        * spacing
}

/// The estimate of a converged solution with its coarser levels: `fine` is
/// its report, `floors[k]` the algebraic floors of level k (finest first,
/// [`crate::algebraic::floors`]).
///
/// `spacing` is the largest relative spread of the drop's element lengths
/// the levels may have (re-guiding stops at the spacing tolerance,
/// docs/theory.md §3): the constant of the h^2 error varies between levels
/// by about that fraction, which no extrapolation removes, so the
/// extrapolated values' estimates carry spacing × the raw estimate.
/// `tolerance` is the spacing tolerance itself, the fraction of the
/// triple-point balance's noise ([`BALANCES`]): the drop's lengths spread by
/// at most it, whatever the membrane labels' drift adds to `spacing`.
pub fn richardson(
    sol: &Solution,
    fine: &Report,
    floors: &[&BTreeMap<String, f64>],
    spacing: f64,
    tolerance: f64,
) -> Errors {
    let reports: Vec<&Report> = std::iter::once(fine)
        .chain(sol.estimate.coarser.iter().map(|c| &c.report))
        .collect();
    let elements: Vec<usize> = std::iter::once(sol.elements())
        .chain(sol.estimate.coarser.iter().map(|c| c.elements))
        .collect();
    // the element ratio between each level and the next coarser one
    let rho: Vec<f64> = elements
        .windows(2)
        .map(|w| w[0] as f64 / w[1] as f64)
        .collect();
    let r2s: Vec<f64> = rho.iter().map(|r| r * r).collect();
    let r2 = r2s[0];
    let rho2 = rho.get(1).copied().unwrap_or(2.0);
    let mut medians: Vec<f64> = Vec::new();
    let mut unresolved = Vec::new();
    let mut estimates = BTreeMap::new();
    let mut orders = BTreeMap::new();
    let mut algebraic = BTreeMap::new();
    let mut extrapolated = BTreeMap::new();
    let mut extrapolated_errors = BTreeMap::new();
    let values = |q: Quantity| -> Vec<f64> { reports.iter().map(|r| q.of(r)).collect() };
    let present = present_quantities(&sol.state.problem);
    for &q in &present {
        let v = values(q);
        let algebraic_floor: Vec<f64> = (0..v.len())
            .map(|k| {
                let f = floors
                    .get(k)
                    .and_then(|m| m.get(q.name()))
                    .copied()
                    .unwrap_or(f64::INFINITY);
                if f.is_nan() {
                    f64::INFINITY
                } else {
                    f
                }
            })
            .collect();
        // each level's floor with the spacing noise of the triple-point
        // balance its quantity belongs to
        let siblings: Vec<Vec<f64>> = BALANCES
            .iter()
            .find(|g| g.contains(&q))
            .map(|g| {
                g.iter()
                    .filter(|p| present.contains(p))
                    .map(|&p| values(p))
                    .collect()
            })
            .unwrap_or_default();
        let fl: Vec<f64> = algebraic_floor
            .iter()
            .enumerate()
            .map(|(k, f)| f + balance_noise(&siblings, k, tolerance))
            .collect();
        // ext[k]: the extrapolation of levels k and k + 1
        let ext: Vec<f64> = (0..r2s.len())
            .map(|k| extrapolate(v[k], v[k + 1], r2s[k]))
            .collect();
        // the algebraic floors first; the balance's noise only for a
        // quantity they leave unresolved (it never replaces a resolved
        // quantity's Richardson estimate by the conservative one)
        let axis = AXIS.contains(&q);
        let o = match one_of(&v, &algebraic_floor, &rho, axis) {
            o if o.resolved || siblings.is_empty() => o,
            _ => one_of(&v, &fl, &rho, axis),
        };
        if let Some(Some(p)) = o.orders.first() {
            medians.push(*p);
        }
        if !o.resolved {
            unresolved.push(q.to_string());
        }
        estimates.insert(q.to_string(), o.error);
        extrapolated.insert(q.to_string(), ext[0]);
        // the extrapolation's own algebraic error (the spacing noise is in
        // spacing x the raw estimate below)
        let fl_ext = (r2 * algebraic_floor[0] + algebraic_floor[1]) / (r2 - 1.0);
        let e = extrapolated_error(
            &o,
            (v[0], ext[0]),
            (ext.get(1).copied(), ext.get(2).copied()),
            (r2, rho2),
            fl_ext,
        );
        extrapolated_errors.insert(q.to_string(), e + spacing * o.error);
        algebraic.insert(q.to_string(), algebraic_floor[0]);
        orders.insert(q.to_string(), o.orders);
    }
    medians.sort_by(f64::total_cmp);
    let observed = (!medians.is_empty()).then(|| medians[medians.len() / 2]);
    let counts: Vec<String> = elements.iter().map(usize::to_string).collect();
    Errors {
        method: format!("richardson {} elements", counts.join("/")),
        estimates,
        observed_order: observed,
        asymptotic: unresolved.iter().all(|q| is_secondary(q)),
        orders,
        algebraic,
        unresolved,
        extrapolated: Some(extrapolated),
        extrapolated_errors: Some(extrapolated_errors),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q(h) = 1 + c2 h^2 + c3 h^2 ln h + c4 h^4 on h, 2h, 4h, 8h (floors
    /// `fl`): the estimates against the true errors of q_h and of its
    /// extrapolation.
    fn ratios_with(q: impl Fn(f64) -> f64, h: f64, fl: f64) -> (f64, f64, One) {
        let v = [q(h), q(2.0 * h), q(4.0 * h), q(8.0 * h)];
        let o = one(&v, &[fl; 4], &[2.0; 3]);
        let ext: Vec<f64> = (0..3).map(|k| extrapolate(v[k], v[k + 1], 4.0)).collect();
        let e_ext = extrapolated_error(
            &o,
            (v[0], ext[0]),
            (Some(ext[1]), Some(ext[2])),
            (4.0, 2.0),
            fl,
        );
        let exact = q(0.0);
        (
            (v[0] - exact).abs() / o.error,
            (ext[0] - exact).abs() / e_ext,
            o,
        )
    }

    fn ratios(c2: f64, c3: f64, c4: f64, h: f64) -> (f64, f64, One) {
        let q = move |h: f64| {
            let log = if h > 0.0 { h * h * h.ln() } else { 0.0 };
            1.0 + c2 * h * h + c3 * log + c4 * h.powi(4)
        };
        ratios_with(q, h, 1e-30)
    }

    #[test]
    fn a_pure_order_two_sequence_is_estimated_exactly() {
        let (raw, _, o) = ratios(3.0, 0.0, 0.0, 1e-2);
        assert!((raw - 1.0).abs() < 1e-9, "{raw}");
        assert!(o.resolved);
        for p in &o.orders {
            assert!((p.unwrap() - 2.0).abs() < 1e-9, "{o:?}");
        }
    }

    #[test]
    fn an_h2_log_h_sequence_is_estimated_within_a_factor_of_the_truth() {
        // the apex height of data/scenes/pendent.toml, fitted over 100 to
        // 1600 elements (h = 1/N): observed orders 1.65-1.8 from 200 on
        for h in [2.5e-3, 1.25e-3, 6.25e-4] {
            let (raw, ext, o) = ratios(0.24, 0.27, 0.0, h);
            assert!(o.resolved && o.order_used < 2.0, "{o:?}");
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
        let (raw, _, o) = ratios(1.0, 0.0, 40.0, 1e-2);
        assert!(o.orders[0].unwrap() > 2.0 && o.order_used == 2.0, "{o:?}");
        assert!(o.resolved, "{o:?}");
        assert!(raw <= 1.0, "raw {raw}");
    }

    #[test]
    fn an_axis_quantity_is_resolved_by_its_h2_log_h_form() {
        // levels 400/300/200/100 of q = 3.5 h^2 + h^2 ln h: observed orders
        // 1.39 and 1.11, below the band
        let q = |n: f64| {
            let h = 1.0 / n;
            3.5 * h * h + h * h * h.ln()
        };
        let v = [400.0, 300.0, 200.0, 100.0].map(q);
        let rho = [4.0 / 3.0, 1.5, 2.0];
        let fl = [1e-16; 4];
        let o = one_of(&v, &fl, &rho, true);
        assert!(o.resolved, "{o:?}");
        assert!(o.orders.iter().all(|p| p.unwrap() < 1.5), "{o:?}");
        let r = v[0].abs() / o.error;
        assert!((0.8..=1.0 + 1e-9).contains(&r), "error / estimate {r}");
        // the same numbers for a quantity away from the axis: not resolved
        assert!(!one_of(&v, &fl, &rho, false).resolved);
        // a power law below the band does not fit the form: not resolved
        for p in [0.28, 1.0, 1.2] {
            let v = [400.0, 300.0, 200.0, 100.0].map(|n: f64| n.powf(-p));
            assert!(!one_of(&v, &fl, &rho, true).resolved, "order {p}");
        }
    }

    #[test]
    fn one_order_in_the_band_is_not_enough() {
        // the finest order is 2.0 but the next one is not: a sequence that
        // changes its behaviour between 4h and 8h is not resolved
        let v = [1.0 + 1e-4, 1.0 + 4e-4, 1.0 + 16e-4, 1.0 + 16.1e-4];
        let o = one(&v, &[1e-14; 4], &[2.0; 3]);
        assert!((o.orders[0].unwrap() - 2.0).abs() < 1e-9, "{o:?}");
        assert!(!o.resolved, "{o:?}");
        // the conservative estimate: the order-1 bounds, max(|q_h - q_2h|,
        // |q_2h - q_4h| / 2) at ratios 2
        assert!((o.error - 6e-4).abs() < 1e-9, "{}", o.error);
    }

    #[test]
    fn a_slowly_converging_sequence_is_not_resolved() {
        // order 0.28 (the pendent drop above its fold of issue 18)
        let q = |h: f64| 1.0 + 0.3 * h.powf(0.28);
        let (raw, _, o) = ratios_with(q, 1e-3, 1e-15);
        assert!(!o.resolved && (o.orders[0].unwrap() - 0.28).abs() < 1e-6);
        // its conservative estimate still falls short: the state is refused
        assert!(raw > 1.0, "{raw}");
    }

    #[test]
    fn differences_at_the_floor_are_resolved_to_the_floor() {
        // every level within its algebraic error of the limit
        let fl = 1e-9;
        let v = [1.0 + 0.3e-9, 1.0 - 0.4e-9, 1.0 + 0.2e-9, 1.0 + 0.9e-9];
        let o = one(&v, &[fl; 4], &[2.0; 3]);
        assert!(o.resolved && o.orders.iter().all(|p| p.is_none()), "{o:?}");
        assert!(o.error >= fl && o.error < 10.0 * fl, "{}", o.error);
        // the same differences with a floor 1000 times smaller are noise
        // the algebra does not explain: not resolved
        let o = one(&v, &[fl / 1000.0; 4], &[2.0; 3]);
        assert!(!o.resolved, "{o:?}");
    }

    #[test]
    fn a_floor_above_the_differences_is_part_of_the_estimate() {
        // a large algebraic error (a poorly converged state) dominates
        let (_, _, o) = ratios_with(|h| 1.0 + h * h, 1e-3, 1e-4);
        assert!(o.resolved && o.error >= 1e-4, "{o:?}");
    }

    #[test]
    fn a_cancelling_balance_quantity_is_at_its_siblings_spacing_noise() {
        // the default sessile scene at V 0.066, levels 400/300/200/100
        // (deg): theta_wm's h^2 constant cancels, its orders 1.60 and 0.16
        let theta_d = [
            44.177544460924,
            44.177686729656,
            44.178093001538,
            44.180282222469,
        ];
        let theta_wm = [
            52.207628402766,
            52.207628231560,
            52.207627807723,
            52.207627016987,
        ];
        let rho = [4.0 / 3.0, 1.5, 2.0];
        let algebraic = [3.9e-11, 5.7e-12, 5.2e-10, 1.7e-12];
        let alone = one_of(&theta_wm, &algebraic, &rho, false);
        assert!(!alone.resolved, "{alone:?}");
        let siblings = vec![theta_d.to_vec(), theta_wm.to_vec()];
        let fl: Vec<f64> = (0..4)
            .map(|k| algebraic[k] + balance_noise(&siblings, k, 0.002))
            .collect();
        let o = one_of(&theta_wm, &fl, &rho, false);
        assert!(o.resolved && o.orders.iter().all(Option::is_none), "{o:?}");
        // the truth: 52.2076286373 at 6400 elements, still moving by 1.2e-7
        // per factor 4; the estimate bounds it and stays below theta_d's
        let at_6400 = 52.207628637307;
        assert!(o.error > 2.0 * (theta_wm[0] - at_6400).abs(), "{}", o.error);
        let d = one_of(&theta_d, &algebraic, &rho, false);
        assert!(o.error < 0.1 * d.error, "{} vs {}", o.error, d.error);
        // theta_d itself keeps its orders and its estimate
        let with = one_of(&theta_d, &fl, &rho, false);
        assert!(with.resolved && (with.error / d.error - 1.0).abs() < 0.02);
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
