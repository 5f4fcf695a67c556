//! Can the model explain the data? The chi^2 test of a fit: with the
//! residuals normalized by the stated sd, chi^2 = |r|^2 at the solution
//! follows the chi^2 distribution with m - n degrees of freedom (m data,
//! n parameters not held by an active bound) when the model is right and
//! the sd are the true standard deviations. Its p-value P(X >= chi^2) is
//! the chance of a misfit at least this large from the noise alone; below
//! [`MIN_P_VALUE`] the fit ends `poor fit` (exit 1): the estimates and
//! their std errors are reported, but the data contradict the model (or
//! the stated sd), so neither holds as a measurement.

use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::free::Constraint;
use crate::residuals::{Model, State};

/// A fit whose chi^2 p-value is below this is a poor fit: a misfit this
/// large arises from the stated noise in fewer than 1 in 1000 fits.
pub const MIN_P_VALUE: f64 = 1e-3;

/// The chi^2 test of a fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goodness {
    /// the sum of squared normalized residuals at the fit
    pub chi2: f64,
    /// data - parameters not held by an active bound (may be <= 0)
    pub degrees_of_freedom: i64,
    /// P(X >= chi^2) for X ~ chi^2(degrees_of_freedom); `None` without
    /// degrees of freedom
    pub p_value: Option<f64>,
}

/// The p-value of `chi2` with `dof` degrees of freedom (`None` for dof <= 0).
pub fn p_value(chi2: f64, dof: i64) -> Option<f64> {
    if dof <= 0 || !chi2.is_finite() {
        return None;
    }
    let d = ChiSquared::new(dof as f64).ok()?;
    Some(d.sf(chi2.max(0.0)))
}

/// The test at a fit's last state (`None` without one), with the
/// constraints `active` there.
pub fn goodness(
    model: &Model,
    state: Option<&State>,
    active: &[(Constraint, f64)],
) -> Option<Goodness> {
    let state = state?;
    let n = model.setup.unknowns.len();
    let fixed = active
        .iter()
        .filter(|(c, _)| c.boundary(&state.x).is_some())
        .count();
    let dof = model.rows.len() as i64 - (n - fixed.min(n)) as i64;
    let chi2 = 2.0 * state.cost();
    Some(Goodness {
        chi2,
        degrees_of_freedom: dof,
        p_value: p_value(chi2, dof),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_values_of_the_chi2_distribution() {
        // P(X >= k) for the median-ish k, and closed forms for dof = 2:
        // sf(x) = exp(-x / 2)
        for x in [0.1, 1.0, 5.0, 40.0, 231.2] {
            let p = p_value(x, 2).unwrap();
            let exact = (-x / 2.0f64).exp();
            assert!(
                (p - exact).abs() <= 1e-12 * exact.max(1e-300),
                "{x}: {p} {exact}"
            );
        }
        // dof = 1: sf(3.841) = 0.05
        assert!((p_value(3.841_458_820_694_124, 1).unwrap() - 0.05).abs() < 1e-9);
        assert_eq!(p_value(1.0, 0), None);
        assert_eq!(p_value(f64::NAN, 3), None);
    }
}
