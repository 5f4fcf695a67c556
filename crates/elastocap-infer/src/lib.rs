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
//! - [`covariance`], [`identifiability`], [`report`]: what the data determine.
//!
//! docs/inverse.md describes the method and the file format.

// Dense loops index several arrays with one counter.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` on purpose: a NaN fails the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod covariance;
pub mod free;
pub mod identifiability;
pub mod jacobian;
pub mod lm;
pub mod measured;
pub mod profile_fit;
pub mod report;
pub mod residuals;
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
    #[error(transparent)]
    Measured(#[from] MeasuredError),
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An experiment's overrides make an invalid scene.
    #[error("experiment[{experiment}]: {source}")]
    Experiment {
        experiment: usize,
        source: SceneError,
    },
    /// The free parameters do not fit the scene.
    #[error("{field}: {message}")]
    Setup { field: String, message: String },
}

/// A finished fit: the report, the model (its solvers and rows) and the
/// loop's outcome (the fitted state).
pub struct Inference {
    pub report: InferReport,
    pub model: Model,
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
    let fit = lm::fit(&mut model, options);
    let report = InferReport::new(&model, &fit, units, t0.elapsed().as_secs_f64());
    Ok(Inference { report, model, fit })
}
