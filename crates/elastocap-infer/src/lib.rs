//! elastocap-infer: the drop as an elastocapillary probe (§6 of the paper).
//! From measured angles, contact radii, heights or a measured profile of
//! one or several drops, infer the free scene parameters — the membrane's
//! pre-tension, the solid surface energies (or the Young angle), the
//! volumes — by bounded Gauss–Newton / Levenberg–Marquardt, each step a
//! convex QP solved by clarabel under the physical bounds and a trust
//! region, the forward model the FE minimizer warm-started between
//! iterations and its Jacobian from implicit differentiation of the KKT
//! system.
//!
//! - [`measured`]: the measured file (experiments, measurements, `[free]`);
//! - [`free`]: the unknowns, the experiments' scenes, the constraints;
//! - [`residuals`], [`jacobian`], [`profile_fit`]: the model and its derivatives;
//! - [`step`], [`lm`]: the QP step and the outer loop;
//! - [`covariance`], [`identifiability`], [`report`]: what the data determine;
//! - [`separation`]: for an unidentifiable set-up, which added measurement
//!   or drop would separate the parameters (from the sensitivities);
//! - [`goodness`]: the chi^2 test (a `poor fit` when the data contradict the model);
//! - [`discretization`]: the estimates' discretization error and its check;
//! - [`si`]: SI names, bounds and values for a scene with `[units]`.
//!
//! docs/inverse.md describes the method and the file format.

#![warn(missing_docs)]
// Dense loops index several arrays with one counter.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` on purpose: a NaN fails the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod covariance;
pub mod discretization;
pub mod free;
pub mod goodness;
pub mod identifiability;
pub mod jacobian;
pub mod lm;
pub mod measured;
pub mod profile_fit;
pub mod report;
pub mod residuals;
pub mod separation;
pub mod si;
pub mod step;

use std::time::Instant;

use elastocap_model::{Scene, SceneError};

pub use lm::{Fit, FitOptions, FitStatus};
pub use measured::{Measured, MeasuredError};
pub use report::InferReport;
pub use residuals::Model;

/// Why a fit cannot start (bad input).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InferError {
    /// The measured file is refused.
    #[error(transparent)]
    Measured(#[from] MeasuredError),
    /// The scene is refused.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An experiment's overrides make an invalid scene.
    #[error("experiment[{experiment}]: {source}")]
    Experiment {
        /// 1-based, in file order
        experiment: usize,
        /// why its scene is refused
        source: SceneError,
    },
    /// The free parameters do not fit the scene.
    #[error("{field}: {message}")]
    Setup {
        /// the `[free]` entry
        field: String,
        /// why, and what to change
        message: String,
    },
}

/// A finished fit: the report, the model (its solvers and rows) and the
/// loop's outcome (the fitted state).
pub struct Inference {
    /// what the fit found (estimates, residuals, chi^2)
    pub report: InferReport,
    /// the experiments' solvers and residual rows at the fit
    pub model: Model,
    /// the loop's outcome and its last accepted state
    pub fit: Fit,
}

/// Fit `measured` on `scene` (SI values in the report when `units` is given).
pub fn infer(
    scene: &Scene,
    measured: &Measured,
    units: Option<&elastocap_model::units::Units>,
    options: &FitOptions,
) -> Result<Inference, InferError> {
    let t0 = Instant::now();
    let setup = free::Setup::new(scene, measured)?;
    let mut model = Model::new(setup, measured);
    let mut fit = lm::fit(&mut model, options);
    let disc = discretization_check(&model, &mut fit);
    goodness_check(&model, &mut fit);
    let report = InferReport::new(&model, &fit, disc, units, t0.elapsed().as_secs_f64());
    Ok(Inference { report, model, fit })
}

/// A converged fit whose chi^2 p-value is below
/// [`goodness::MIN_P_VALUE`] is a poor fit: the data contradict the model.
fn goodness_check(model: &Model, fit: &mut Fit) {
    if fit.status != FitStatus::Converged {
        return;
    }
    let (Some(g), Some(state)) = (
        goodness::goodness(model, fit.state.as_ref(), &fit.active),
        &fit.state,
    ) else {
        return;
    };
    let Some(p_value) = g.p_value.filter(|&p| p < goodness::MIN_P_VALUE) else {
        return;
    };
    let mut order: Vec<usize> = (0..state.r.len()).collect();
    order.sort_by(|&a, &b| state.r[b].abs().total_cmp(&state.r[a].abs()));
    let worst = order
        .iter()
        .take(3)
        .map(|&i| {
            let row = &model.rows[i];
            (
                format!("experiment {} {}", row.experiment + 1, row.label()),
                state.r[i],
            )
        })
        .collect();
    fit.status = FitStatus::PoorFit {
        chi2: g.chi2,
        degrees_of_freedom: g.degrees_of_freedom,
        p_value,
        worst,
    };
}

/// The estimates' discretization error of a converged fit; a fit whose
/// estimates the mesh biases by more than
/// [`discretization::MAX_BIAS`] standard errors (or whose error cannot be
/// estimated) is not converged.
fn discretization_check(model: &Model, fit: &mut Fit) -> Option<discretization::Discretization> {
    if fit.status != FitStatus::Converged {
        return None;
    }
    let (Some(state), Some(j)) = (&fit.state, &fit.jacobian) else {
        return None;
    };
    let active: Vec<Vec<(usize, f64)>> = fit.active.iter().map(|(c, _)| c.coeffs.clone()).collect();
    let Some(cov) = covariance::covariance(j, &active) else {
        fit.status = FitStatus::MeshTooCoarse {
            reason: "the covariance at the solution is singular, so the estimates' \
                     discretization error cannot be propagated"
                .into(),
        };
        return None;
    };
    match discretization::estimate(model, state, j, &cov) {
        Err(reason) => {
            fit.status = FitStatus::MeshTooCoarse {
                reason: format!("the estimates' discretization error: {reason}"),
            };
            None
        }
        Ok(d) => {
            if d.worst_bias > discretization::MAX_BIAS {
                fit.status = FitStatus::MeshTooCoarse {
                    reason: format!(
                        "the discretization error of {} is {:.2} of its standard error \
                         (limit {}; {}): the mesh biases the estimate more than the data's \
                         noise allows; raise mesh.elements (or the experiments' elements) to \
                         about {}",
                        d.worst,
                        d.worst_bias,
                        discretization::MAX_BIAS,
                        d.method,
                        d.elements_needed
                    ),
                };
            }
            Some(d)
        }
    }
}
