//! What a fit reports (`elastocap infer --json`): the estimates with their
//! standard errors, the correlation matrix, the reduced chi^2, every
//! residual, the status and the work done.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::covariance::covariance;
use crate::discretization::Discretization;
use crate::lm::Fit;
use crate::residuals::{Model, RowKind};

/// One estimated parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// the fitted value (nondimensional)
    pub value: f64,
    /// from (J^T W J)^-1 with the measured sd (not scaled by chi^2);
    /// `null` at an active bound (or without an identifiable fit)
    pub std_error: Option<f64>,
    /// std_error sqrt(max(chi2_reduced, 1))
    pub std_error_scaled: Option<f64>,
    /// how far the estimate lies from the one on the exact (continuum)
    /// model: Richardson over coarser meshes (`discretization`); `null`
    /// when the fit did not converge
    pub discretization_error: Option<f64>,
    /// an active constraint holds this parameter (at a bound)
    pub at_bound: bool,
    /// the start value
    pub start: f64,
    /// the same in SI (a scene with `[units]`)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub si: Option<SiValue>,
}

/// An estimate in SI (a scene with `[units]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SiValue {
    /// the SI name, e.g. "surface.gamma_sv_n_m" (alpha0: "membrane.mu_t0_n_m")
    pub name: String,
    /// the fitted value in `unit`
    pub value: f64,
    /// its standard error in `unit`
    pub std_error: Option<f64>,
    /// the scaled standard error in `unit`
    pub std_error_scaled: Option<f64>,
    /// the discretization error in `unit`
    pub discretization_error: Option<f64>,
    /// the start value in `unit`
    pub start: f64,
    /// the SI unit ("N/m", ...)
    pub unit: &'static str,
}

/// A length residual in SI (mm; a scene with `[units]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SiResidual {
    /// the measured value (mm)
    pub measured: f64,
    /// the model's value (mm)
    pub fitted: f64,
    /// the standard deviation (mm)
    pub sd: f64,
    /// "mm"
    pub unit: &'static str,
}

/// One residual.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    /// 1-based
    pub experiment: usize,
    /// "theta_d_deg", ..., or `"profile[i]"` (measured 0: the distance to the curve)
    pub quantity: String,
    /// the measured value (degrees for angles, r0 for lengths; 0 for a profile point)
    pub measured: f64,
    /// the model's value (a profile point: its signed distance to the curve)
    pub fitted: f64,
    /// the standard deviation (same unit)
    pub sd: f64,
    /// (fitted - measured) / sd
    pub normalized: f64,
    /// lengths (contact radius, heights, profile distances) in mm
    #[serde(skip_serializing_if = "Option::is_none")]
    pub si: Option<SiResidual>,
}

/// A constraint active at the solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActiveConstraint {
    /// the constraint, e.g. "surface.gamma_sv >= 0"
    pub constraint: String,
    /// the KKT multiplier, d(chi^2 / 2) per unit relaxation (> 0)
    pub multiplier: f64,
    /// a bound given in SI, as given (e.g. "surface.gamma_sv_n_m >= 0.025 N/m")
    #[serde(skip_serializing_if = "Option::is_none")]
    pub si: Option<String>,
}

/// The fit's report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InferReport {
    /// "converged", "maximum iterations reached", "forward solve failed",
    /// "step failed", "unidentifiable", "mesh too coarse", "poor fit"
    pub status: String,
    /// why the fit did not converge (`null` when it did)
    pub message: Option<String>,
    /// each unknown's estimate by its name ("surface.gamma_sv")
    pub estimates: BTreeMap<String, Estimate>,
    /// `correlation[a][b]` of the estimates (free subspace)
    pub correlation: BTreeMap<String, BTreeMap<String, f64>>,
    /// the sum of squared normalized residuals; `null` without a fitted state
    pub chi2: Option<f64>,
    /// the estimates' discretization errors and how they were made
    pub discretization: Option<Discretization>,
    /// chi^2 / (data - free parameters); `null` without degrees of freedom
    pub chi2_reduced: Option<f64>,
    /// data - free parameters (may be <= 0)
    pub degrees_of_freedom: i64,
    /// P(X >= chi2) for X ~ chi^2(degrees_of_freedom): below 1e-3 the fit
    /// is a `poor fit` (goodness.rs); `null` without degrees of freedom
    pub chi2_p_value: Option<f64>,
    /// every residual, experiment by experiment
    pub residuals: Vec<Residual>,
    /// the constraints (bounds) active at the solution
    pub active_constraints: Vec<ActiveConstraint>,
    /// what the standard errors mean
    pub std_error_kind: &'static str,
    /// accepted Gauss–Newton steps
    pub iterations: usize,
    /// FE solves done (cold or warm)
    pub forward_solves: usize,
    /// wall-clock time of the fit (s)
    pub time_s: f64,
}

const STD_ERROR_KIND: &str =
    "from (J^T W J)^-1 with W = 1/sd^2 of the measured file, not scaled by \
     chi2_reduced (std_error_scaled is); the free subspace when bounds are active";

impl InferReport {
    /// The report of `fit` on `model` (with SI values when `units` is given).
    pub fn new(
        model: &Model,
        fit: &Fit,
        discretization: Option<Discretization>,
        units: Option<&elastocap_model::units::Units>,
        time_s: f64,
    ) -> InferReport {
        let unknowns = &model.setup.unknowns;
        let n = unknowns.len();
        let x: Vec<f64> = fit
            .state
            .as_ref()
            .map_or_else(|| model.setup.start(), |s| s.x.clone());
        let identifiable = !matches!(fit.status, crate::lm::FitStatus::Unidentifiable(_));
        let active_rows: Vec<Vec<(usize, f64)>> =
            fit.active.iter().map(|(c, _)| c.coeffs.clone()).collect();
        let cov = fit
            .jacobian
            .as_ref()
            .filter(|_| identifiable)
            .and_then(|j| covariance(j, &active_rows));
        let g = crate::goodness::goodness(model, fit.state.as_ref(), &fit.active);
        let m = model.rows.len();
        let dof = g.map_or(m as i64 - n as i64, |g| g.degrees_of_freedom);
        let chi2 = g.map(|g| g.chi2);
        let chi2_reduced = chi2.filter(|_| dof > 0).map(|c| c / dof as f64);
        let inflate = chi2_reduced.map_or(1.0, |c| c.max(1.0).sqrt());
        let mut estimates = BTreeMap::new();
        for (k, u) in unknowns.iter().enumerate() {
            let at_bound = fit
                .active
                .iter()
                .any(|(c, _)| c.coeffs.iter().any(|&(i, _)| i == k));
            let se = cov.as_ref().and_then(|c| c.std_error[k]);
            let de = discretization
                .as_ref()
                .and_then(|d| d.errors.get(&u.name).copied());
            let si = units.and_then(|un| {
                let (_, unit) = crate::si::field(u.parameter)?;
                let f = |v: f64| crate::si::to_si(un, u.parameter, v);
                Some(SiValue {
                    name: crate::si::name(&u.name, u.parameter),
                    value: f(x[k]),
                    std_error: se.map(f),
                    std_error_scaled: se.map(|s| f(s * inflate)),
                    discretization_error: de.map(f),
                    start: f(u.start),
                    unit,
                })
            });
            estimates.insert(
                u.name.clone(),
                Estimate {
                    value: x[k],
                    std_error: se,
                    std_error_scaled: se.map(|s| s * inflate),
                    discretization_error: de,
                    at_bound,
                    start: u.start,
                    si,
                },
            );
        }
        let mut correlation = BTreeMap::new();
        if let Some(c) = &cov {
            for a in 0..n {
                let mut row = BTreeMap::new();
                for b in 0..n {
                    row.insert(unknowns[b].name.clone(), c.correlation[(a, b)]);
                }
                correlation.insert(unknowns[a].name.clone(), row);
            }
        }
        let residuals = residuals(model, fit, units);
        InferReport {
            status: fit.status.as_str().to_string(),
            message: fit.status.message(),
            estimates,
            correlation,
            chi2,
            discretization,
            chi2_reduced,
            degrees_of_freedom: dof,
            chi2_p_value: g.and_then(|g| g.p_value),
            residuals,
            active_constraints: fit
                .active
                .iter()
                .map(|(c, l)| ActiveConstraint {
                    constraint: c.label.clone(),
                    multiplier: *l,
                    si: units.and_then(|un| si_bound(un, unknowns, c)),
                })
                .collect(),
            std_error_kind: STD_ERROR_KIND,
            iterations: fit.iterations,
            forward_solves: model.solves,
            time_s,
        }
    }

    /// The fit converged (its status is "converged").
    pub fn converged(&self) -> bool {
        self.status == "converged"
    }

    /// A readable table.
    pub fn to_table(&self) -> String {
        let mut s = format!("status                     {}\n", self.status);
        if let Some(m) = &self.message {
            s.push_str(&format!("message                    {m}\n"));
        }
        self.estimates_table(&mut s);
        self.fit_table(&mut s);
        self.residuals_table(&mut s);
        s.push_str(&format!(
            "iterations                 {} ({} forward solves, {:.2} s)\n",
            self.iterations, self.forward_solves, self.time_s
        ));
        s.push_str(&format!(
            "std errors                 {}\n",
            self.std_error_kind
        ));
        s
    }

    /// The estimates, their std and discretization errors, in SI beside.
    fn estimates_table(&self, s: &mut String) {
        let num = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.2e}"));
        s.push_str(&format!(
            "{:<28} {:>16} {:>12} {:>12} {:>9}  start\n",
            "parameter", "estimate", "std error", "discr. error", "at bound"
        ));
        for (name, e) in &self.estimates {
            s.push_str(&format!(
                "{:<28} {:>16.8} {:>12} {:>12} {:>9}  {:.6}\n",
                name,
                e.value,
                num(e.std_error),
                num(e.discretization_error),
                if e.at_bound { "yes" } else { "no" },
                e.start
            ));
            if let Some(si) = &e.si {
                s.push_str(&format!(
                    "{:<28} {:>16.8e} {:>12} {:>12} {:>9}  {:.6e} {}\n",
                    format!("  {}", si.name),
                    si.value,
                    num(si.std_error),
                    num(si.discretization_error),
                    "",
                    si.start,
                    si.unit
                ));
            }
        }
    }

    /// How good the fit is: the discretization, the correlations, the
    /// active bounds, chi^2 and its p-value.
    fn fit_table(&self, s: &mut String) {
        if let Some(d) = &self.discretization {
            s.push_str(&format!(
                "discretization             {}, {}; worst {} at {:.3} std errors\n",
                d.method,
                if d.asymptotic {
                    "order 2 observed"
                } else {
                    "not asymptotic (conservative estimate)"
                },
                d.worst,
                d.worst_bias
            ));
        }
        if self.correlation.len() > 1 {
            s.push_str("correlation\n");
            for (a, row) in &self.correlation {
                let vals: Vec<String> = row.values().map(|v| format!("{v:>8.4}")).collect();
                s.push_str(&format!("  {a:<26} {}\n", vals.join(" ")));
            }
        }
        for c in &self.active_constraints {
            s.push_str(&format!(
                "active bound               {}{} (multiplier {:.3e})\n",
                c.constraint,
                c.si.as_ref()
                    .map_or(String::new(), |si| format!(", i.e. {si}")),
                c.multiplier
            ));
        }
        s.push_str(&format!(
            "chi2                       {}\n",
            self.chi2.map_or("-".into(), |c| format!("{c:.4}"))
        ));
        s.push_str(&format!(
            "chi2 reduced               {} ({} degrees of freedom)\n",
            self.chi2_reduced.map_or("-".into(), |c| format!("{c:.4}")),
            self.degrees_of_freedom
        ));
        s.push_str(&format!(
            "chi2 p-value               {}\n",
            self.chi2_p_value.map_or("-".into(), |p| format!(
                "{p:.3e}{}",
                if p < crate::goodness::MIN_P_VALUE {
                    " (poor fit: below 1e-3)"
                } else {
                    ""
                }
            ))
        ));
    }

    /// The residuals of each experiment (the profile's summarized).
    fn residuals_table(&self, s: &mut String) {
        let profile_rows = self
            .residuals
            .iter()
            .filter(|r| r.quantity.starts_with("profile["))
            .count();
        s.push_str(&format!(
            "{:<4} {:<18} {:>14} {:>14} {:>10} {:>10}\n",
            "exp", "quantity", "measured", "fitted", "sd", "(f-m)/sd"
        ));
        for r in self
            .residuals
            .iter()
            .filter(|r| !r.quantity.starts_with("profile["))
        {
            s.push_str(&format!(
                "{:<4} {:<18} {:>14.6} {:>14.6} {:>10.2e} {:>10.3}\n",
                r.experiment, r.quantity, r.measured, r.fitted, r.sd, r.normalized
            ));
            if let Some(si) = &r.si {
                s.push_str(&format!(
                    "{:<4} {:<18} {:>14.6} {:>14.6} {:>10.2e} {:>10}\n",
                    "",
                    format!("  in {}", si.unit),
                    si.measured,
                    si.fitted,
                    si.sd,
                    ""
                ));
            }
        }
        if profile_rows > 0 {
            let rms = (self
                .residuals
                .iter()
                .filter(|r| r.quantity.starts_with("profile["))
                .map(|r| r.normalized * r.normalized)
                .sum::<f64>()
                / profile_rows as f64)
                .sqrt();
            s.push_str(&format!(
                "profile                    {profile_rows} points, rms normalized distance {rms:.3}\n"
            ));
        }
    }
}

/// Each row's measured and fitted value and its normalized residual (in
/// mm beside, for a length of a `[units]` scene).
fn residuals(
    model: &Model,
    fit: &Fit,
    units: Option<&elastocap_model::units::Units>,
) -> Vec<Residual> {
    match &fit.state {
        None => Vec::new(),
        Some(s) => model
            .rows
            .iter()
            .enumerate()
            .map(|(i, row)| Residual {
                experiment: row.experiment + 1,
                quantity: row.label(),
                measured: row.measured,
                fitted: s.fitted[i],
                sd: row.sd,
                normalized: s.r[i],
                si: units.filter(|_| is_length(&row.kind)).map(|un| SiResidual {
                    measured: un.length_mm(row.measured),
                    fitted: un.length_mm(s.fitted[i]),
                    sd: un.length_mm(row.sd),
                    unit: "mm",
                }),
            })
            .collect(),
    }
}

/// A residual in r0 units: the contact radius, the heights, a profile
/// point's distance.
fn is_length(kind: &RowKind) -> bool {
    use crate::measured::Observable::*;
    match kind {
        RowKind::Quantity(o) => matches!(o, ContactRadius | ApexHeight | CentreDeflection),
        RowKind::ProfilePoint(..) => true,
    }
}

/// A user bound given in SI, in SI: "surface.gamma_sv_n_m >= 0.025 N/m".
fn si_bound(
    un: &elastocap_model::units::Units,
    unknowns: &[crate::free::Unknown],
    c: &crate::free::Constraint,
) -> Option<String> {
    let (&[(k, sign)], Some(at)) = (c.coeffs.as_slice(), c.at) else {
        return None;
    };
    let u = &unknowns[k];
    let (_, unit) = crate::si::field(u.parameter).filter(|_| u.si)?;
    Some(format!(
        "{} {} {} {unit}",
        crate::si::name(&u.name, u.parameter),
        if sign > 0.0 { ">=" } else { "<=" },
        elastocap_model::error::Num(crate::si::to_si(un, u.parameter, at))
    ))
}

/// The residual rows of the measured quantities (for plots).
pub fn quantity_rows(model: &Model) -> Vec<usize> {
    model
        .rows
        .iter()
        .enumerate()
        .filter(|(_, r)| matches!(r.kind, RowKind::Quantity(_)))
        .map(|(i, _)| i)
        .collect()
}
