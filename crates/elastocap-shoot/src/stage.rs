//! What the path follower varies: a [`Stage`] maps its parameter lambda to
//! (omega2, V), and a [`Shooting`] system is F(x; lambda) = 0 over one
//! stage. Two systems implement it: the membrane (`membrane.rs`, six
//! unknowns) and the rigid plane (`rigid.rs`, two).

use elastocap_model::{Kind, Parameter};

use crate::rk::Tolerance;
use crate::shape::Shot;
use crate::ShootError;

/// One continuation stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stage {
    /// gravity switched on at a fixed volume: lambda = omega2
    Gravity { volume: f64 },
    /// the volume grown at fixed gravity: lambda = ln V
    Volume { omega2: f64 },
    /// the force-only family (§4) at fixed (omega2, V): lambda = theta_d
    Angle { omega2: f64, volume: f64 },
    /// a pinned line moved at fixed (omega2, V): lambda = A (3.7)
    Reference { omega2: f64, volume: f64 },
    /// the pinning force held by a sliding line, at fixed (omega2, V): lambda = f
    Force { omega2: f64, volume: f64 },
}

impl Stage {
    /// (omega2, V) at lambda.
    pub fn omega2_volume(&self, lambda: f64) -> (f64, f64) {
        match *self {
            Stage::Gravity { volume } => (lambda, volume),
            Stage::Volume { omega2 } => (omega2, lambda.exp()),
            Stage::Angle { omega2, volume }
            | Stage::Reference { omega2, volume }
            | Stage::Force { omega2, volume } => (omega2, volume),
        }
    }

    /// The scene parameter lambda stands for (`None`: the family's drop angle).
    pub fn parameter(&self) -> Option<Parameter> {
        match self {
            Stage::Gravity { .. } => Some(Parameter::Omega2),
            Stage::Volume { .. } => Some(Parameter::Volume),
            Stage::Angle { .. } | Stage::Reference { .. } | Stage::Force { .. } => None,
        }
    }

    /// The parameter's value at lambda (omega2, V or theta_d).
    pub fn value(&self, lambda: f64) -> f64 {
        match self {
            Stage::Volume { .. } => lambda.exp(),
            Stage::Gravity { .. }
            | Stage::Angle { .. }
            | Stage::Reference { .. }
            | Stage::Force { .. } => lambda,
        }
    }
}

/// A shooting system over a stage, as the solve strategy and the outcome
/// classification see it.
pub trait Shooting<const N: usize>: Sized {
    fn stage(&self) -> Stage;
    /// The same system over another stage.
    fn at(&self, stage: Stage) -> Self;
    fn kind(&self) -> Kind;
    /// The integrator's tolerances, and the system with others.
    fn tol(&self) -> Tolerance;
    fn with_tol(&self, tol: Tolerance) -> Self;
    /// F(x; lambda).
    fn residual(&self, lambda: f64, x: &[f64; N]) -> Result<[f64; N], Shot>;
    /// A start guess without gravity at `volume` (to be polished by Newton).
    fn zero_gravity(&self, volume: f64) -> Result<[f64; N], ShootError>;
    /// The contact radius a of a state (`None` if it cannot be shot).
    fn contact_radius(&self, lambda: f64, x: &[f64; N]) -> Option<f64>;
    /// The membrane wraps the liquid with Neumann's triangle nearly flat
    /// (the Engulfs rule of `classify.rs`).
    fn wrapped(&self, lambda: f64, x: &[f64; N]) -> bool;
    /// The state for humans, one line.
    fn describe(&self, lambda: f64, x: &[f64; N]) -> String;
}
