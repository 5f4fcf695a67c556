//! Typed errors for scene input: each names the field, the value and what is allowed.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    #[error("cannot read scene file {path}: {message}")]
    Io { path: String, message: String },
    #[error("scene file is not valid: {message}")]
    Parse { message: String },
    #[error("{field} = {value} is not a finite number; give a finite value")]
    NotFinite { field: &'static str, value: f64 },
    #[error("{field} = {value} is out of range; allowed: {allowed}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("{first} and {second} are mutually exclusive; give only one of them")]
    Exclusive {
        first: &'static str,
        second: &'static str,
    },
    #[error("{field} is missing; {hint}")]
    Missing {
        field: &'static str,
        hint: &'static str,
    },
    #[error(
        "membrane.pretension = {pretension} with surface.gamma_sv = {gamma_sv}: the mechanical \
         pre-tension T0 - 2 gamma_sv = {} <= 0 puts the membrane in compression (it would \
         wrinkle); use pretension > 2 gamma_sv", pretension - 2.0 * gamma_sv
    )]
    Compression { pretension: f64, gamma_sv: f64 },
    #[error(
        "surface.gamma_sv - surface.gamma_sl = {} >= 1 (gamma_sv = {gamma_sv}, gamma_sl = \
         {gamma_sl}): complete wetting, the liquid spreads into a film and no drop equilibrium \
         exists; use gamma_sv - gamma_sl < 1", gamma_sv - gamma_sl
    )]
    CompleteWetting { gamma_sv: f64, gamma_sl: f64 },
    #[error(
        "surface.gamma_sl - surface.gamma_sv = {} >= 1 (gamma_sv = {gamma_sv}, gamma_sl = \
         {gamma_sl}): complete drying, the drop would not touch the membrane; use \
         gamma_sl - gamma_sv < 1", gamma_sl - gamma_sv
    )]
    CompleteDrying { gamma_sv: f64, gamma_sl: f64 },
}
