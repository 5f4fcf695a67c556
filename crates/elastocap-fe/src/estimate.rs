//! A-posteriori error estimates by Richardson extrapolation: the scheme
//! converges at order 2 (docs/theory.md §6), so with q_h on the mesh and
//! q_2h on the mesh of half the elements, |q_h - q| ~ |q_h - q_2h| / 3.
//! A third mesh (4h) gives the observed order; when it is not close to 2
//! the meshes are not in the asymptotic range, and the estimate is the
//! full difference |q_h - q_2h| (no division), flagged `asymptotic: false`.

use std::collections::BTreeMap;

use elastocap_model::report::QUANTITIES;
use elastocap_model::{Errors, Report};

use crate::report::report;
use crate::solution::Solution;

/// Observed orders within this range count as asymptotic.
pub const ASYMPTOTIC_ORDER: (f64, f64) = (1.6, 2.6);

/// The estimate of a converged solution with its coarser levels.
pub fn richardson(sol: &Solution) -> Errors {
    let fine = report(sol);
    let levels: Vec<Report> = sol.coarser.iter().map(|c| report(c)).collect();
    let coarse = &levels[0];
    let n_f = sol.elements() as f64;
    let n_c = sol.coarser[0].elements() as f64;
    let r2 = (n_f / n_c).powi(2);
    // observed order from the three levels, per quantity; the median of
    // those whose differences are well above roundoff
    let mut orders: Vec<f64> = Vec::new();
    if let Some(cc) = levels.get(1) {
        for q in QUANTITIES {
            let (a, b, c) = (
                fine.quantity(q).unwrap_or(f64::NAN),
                coarse.quantity(q).unwrap_or(f64::NAN),
                cc.quantity(q).unwrap_or(f64::NAN),
            );
            let (d1, d2) = ((a - b).abs(), (b - c).abs());
            if d1 > 1e-12 * a.abs().max(1e-3) && d2.is_finite() && d1.is_finite() {
                orders.push((d2 / d1).log2());
            }
        }
    }
    orders.sort_by(f64::total_cmp);
    let observed = (!orders.is_empty()).then(|| orders[orders.len() / 2]);
    let asymptotic =
        observed.is_some_and(|p| p >= ASYMPTOTIC_ORDER.0 && p <= ASYMPTOTIC_ORDER.1);
    let mut estimates = BTreeMap::new();
    let mut extrapolated = BTreeMap::new();
    for q in QUANTITIES {
        let (a, b) = (
            fine.quantity(q).unwrap_or(f64::NAN),
            coarse.quantity(q).unwrap_or(f64::NAN),
        );
        let d = a - b;
        let e = if asymptotic { d.abs() / (r2 - 1.0) } else { d.abs() };
        estimates.insert(q.to_string(), e);
        extrapolated.insert(q.to_string(), a + d / (r2 - 1.0));
    }
    Errors {
        method: format!(
            "richardson {}/{}{} elements",
            sol.elements(),
            sol.coarser[0].elements(),
            sol.coarser
                .get(1)
                .map_or(String::new(), |c| format!("/{}", c.elements()))
        ),
        estimates,
        observed_order: observed,
        asymptotic,
        extrapolated: Some(extrapolated),
    }
}
