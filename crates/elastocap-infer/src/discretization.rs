//! The discretization error of the estimates: what the fitted parameters
//! would move by on the exact (continuum) model instead of the FE one.
//!
//! At the fitted x every experiment is re-solved on meshes of N/2 and N/4
//! elements (cold solves). The fit on a coarser mesh is, to first order, one
//! Gauss–Newton step from the fine fit: x_2h - x_h = -C J^T (r_2h - r_h),
//! with C the covariance of the free subspace and r the normalized
//! residuals (J^T r_h vanishes there at the solution). The estimates then
//! converge like the forward model, at order 2, and Richardson's rule of
//! elastocap-fe (estimate.rs) applies to each one: with d1 = x_h - x_2h,
//! d2 = x_2h - x_4h and the observed order p = log2(|d2| / |d1|),
//! |x_h - x| ~ |d1| / (r^2 - 1) when p is close to 2, else the conservative
//! max(|d1|, |d2| / r^2) (r the mesh ratio).
//!
//! The check: an estimate whose discretization error exceeds
//! [`MAX_BIAS`] of its standard error is biased by the mesh more than the
//! data's noise allows; the fit is then not reported as converged, and the
//! message gives the element count that would meet the limit (error ~ N^-2).

use std::collections::BTreeMap;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::covariance::Covariance;
use crate::residuals::{ForwardFailure, Model, State};

/// Largest discretization error of an estimate, in its standard errors.
pub const MAX_BIAS: f64 = 0.2;
/// Observed orders within this range count as asymptotic (as elastocap-fe).
pub const ASYMPTOTIC_ORDER: (f64, f64) = (1.6, 2.6);
/// Fewest elements of a coarse level.
const MIN_ELEMENTS: usize = 24;

/// The discretization error of each estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Discretization {
    /// e.g. "richardson 400/200/100 elements per experiment"
    pub method: String,
    /// per estimate: its error estimate (0 for a parameter held by a bound)
    pub errors: BTreeMap<String, f64>,
    /// per estimate: the observed order (`null` when its shifts vanish)
    pub observed_order: BTreeMap<String, Option<f64>>,
    /// every estimate converges at order 2 (its error is then the
    /// Richardson estimate, else the conservative one)
    pub asymptotic: bool,
    /// the largest error / std_error over the estimates
    pub worst_bias: f64,
    /// the estimate with the worst bias
    pub worst: String,
    /// elements per experiment that would bring every bias under
    /// [`MAX_BIAS`] (the current count when it does already)
    pub elements_needed: usize,
}

/// The error of one estimate from its shifts on the two mesh pairs.
fn richardson(d1: f64, d2: f64, r2: f64, r2c: f64) -> (f64, Option<f64>, bool) {
    let (a1, a2) = (d1.abs(), d2.abs());
    if a1 == 0.0 && a2 == 0.0 {
        return (0.0, None, true);
    }
    let p = (a2 / a1).log2() * 2.0 / r2.log2();
    let asymptotic = p >= ASYMPTOTIC_ORDER.0 && p <= ASYMPTOTIC_ORDER.1;
    let e = if asymptotic {
        a1 / (r2 - 1.0)
    } else {
        a1.max(a2 / r2c)
    };
    (e, p.is_finite().then_some(p), asymptotic)
}

/// The model with every experiment's mesh divided by `divisor`.
fn coarse(model: &Model, divisor: usize) -> Result<(Model, usize), String> {
    let mut setup = model.setup.clone();
    let mut fewest = usize::MAX;
    for (e, s) in setup.scenes.iter_mut().enumerate() {
        let n = s.elements() / divisor;
        if n < MIN_ELEMENTS {
            return Err(format!(
                "experiment {}: {} elements leave {n} on the coarsest level (at least \
                 {MIN_ELEMENTS} needed); use at least {} elements",
                e + 1,
                s.elements(),
                MIN_ELEMENTS * divisor
            ));
        }
        *s = s.with_elements(n).map_err(|err| err.to_string())?;
        fewest = fewest.min(n);
    }
    Ok((Model::with_rows(setup, model.rows.clone()), fewest))
}

/// The discretization error of the estimates at the fitted `state`, with
/// the Jacobian `j` and the covariance `cov` of the free subspace.
pub fn estimate(
    model: &Model,
    state: &State,
    j: &DMatrix<f64>,
    cov: &Covariance,
) -> Result<Discretization, String> {
    let n_fine = model
        .setup
        .scenes
        .iter()
        .map(|s| s.elements())
        .min()
        .expect("one experiment at least");
    let (mut half, n_half) = coarse(model, 2)?;
    let (mut quarter, n_quarter) = coarse(model, 4)?;
    let solve = |m: &mut Model, level: &str| {
        m.evaluate(&state.x).map_err(|f: ForwardFailure| {
            format!(
                "experiment {}: no equilibrium on the {level} mesh at the fitted parameters \
                 ({}); use more elements",
                f.experiment + 1,
                f.reason
            )
        })
    };
    let r_half = solve(&mut half, "half")?;
    let r_quarter = solve(&mut quarter, "quarter")?;
    // the shift of the estimates from one mesh to the next: -C J^T dr
    let g = &cov.matrix * j.transpose();
    let shift = |a: &[f64], b: &[f64]| -> DVector<f64> {
        let dr = DVector::from_iterator(a.len(), a.iter().zip(b).map(|(x, y)| y - x));
        -(&g * dr)
    };
    let d1 = -shift(&state.r, &r_half.r);
    let d2 = -shift(&r_half.r, &r_quarter.r);
    let r2 = (n_fine as f64 / n_half as f64).powi(2);
    let r2c = (n_half as f64 / n_quarter as f64).powi(2);
    let mut errors = BTreeMap::new();
    let mut observed_order = BTreeMap::new();
    let mut asymptotic = true;
    let (mut worst_bias, mut worst) = (0.0f64, String::new());
    for (k, u) in model.setup.unknowns.iter().enumerate() {
        let (e, p, a) = match cov.std_error[k] {
            // held by an active bound: it stays there on every mesh
            None => (0.0, None, true),
            Some(_) => richardson(d1[k], d2[k], r2, r2c),
        };
        asymptotic &= a;
        if let Some(se) = cov.std_error[k].filter(|&s| s > 0.0) {
            if e / se > worst_bias || worst.is_empty() {
                worst_bias = worst_bias.max(e / se);
                worst = u.name.clone();
            }
        }
        errors.insert(u.name.clone(), e);
        observed_order.insert(u.name.clone(), p);
    }
    let elements_needed = if worst_bias <= MAX_BIAS {
        n_fine
    } else {
        (n_fine as f64 * (worst_bias / MAX_BIAS).sqrt()).ceil() as usize
    };
    Ok(Discretization {
        method: format!("richardson {n_fine}/{n_half}/{n_quarter} elements per experiment"),
        errors,
        observed_order,
        asymptotic,
        worst_bias,
        worst,
        elements_needed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_of_an_order_two_sequence() {
        // x_h = x + c h^2 with h = 1/N: N = 400, 200, 100
        let (x, c) = (0.3, 5.0);
        let at = |n: f64| x + c / (n * n);
        let (d1, d2) = (at(400.0) - at(200.0), at(200.0) - at(100.0));
        let (e, p, a) = richardson(d1, d2, 4.0, 4.0);
        assert!(a);
        assert!((p.unwrap() - 2.0).abs() < 1e-9);
        assert!((e - (at(400.0) - x)).abs() < 1e-15);
        // first order: not asymptotic, the conservative max(|d1|, |d2| / 4)
        let at1 = |n: f64| x + c / n;
        let (d1, d2) = (at1(400.0) - at1(200.0), at1(200.0) - at1(100.0));
        let (e, p, a) = richardson(d1, d2, 4.0, 4.0);
        assert!(!a && (p.unwrap() - 1.0).abs() < 1e-9);
        assert!((e - d1.abs()).abs() < 1e-15);
    }
}
