//! Typed errors for scene input: each is one line naming the field (its full
//! dotted path), the value and what is allowed.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    #[error("cannot read scene file {path}: {message}")]
    Io { path: String, message: String },
    /// Not a TOML document at all (syntax): where, and what the parser expected.
    #[error("scene file is not valid TOML: {message}")]
    Parse { message: String },
    /// A key the scene format does not have.
    #[error("{field} = {value} is not a known field; allowed here: {allowed}")]
    UnknownField {
        field: String,
        value: String,
        allowed: &'static str,
    },
    /// A value of the wrong TOML type (a string where a number belongs, ...).
    #[error("{field} = {value} has the wrong type; allowed: {allowed}")]
    WrongType {
        field: &'static str,
        value: String,
        allowed: &'static str,
    },
    /// A string that names no known variant (kind, material).
    #[error("{field} = {value} is not a known value; allowed: {allowed}")]
    UnknownValue {
        field: &'static str,
        value: String,
        allowed: &'static str,
    },
    #[error("{field} = {value} is not a finite number; allowed: {allowed}")]
    NotFinite {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("{field} = {value} is out of range; allowed: {allowed}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A whole-number field (element or iteration count) out of its range.
    #[error("{field} = {value} is out of range; allowed: {allowed}")]
    CountOutOfRange {
        field: &'static str,
        value: i64,
        allowed: &'static str,
    },
    #[error(
        "{first} = {first_value} and {second} = {second_value} are mutually exclusive; \
         allowed: give only one of them"
    )]
    Exclusive {
        first: &'static str,
        first_value: f64,
        second: &'static str,
        second_value: f64,
    },
    #[error("{field} is missing; {hint}")]
    Missing {
        field: &'static str,
        hint: &'static str,
    },
    #[error(
        "membrane.pretension = {pretension} with surface.gamma_sv = {gamma_sv}: the mechanical \
         pre-tension T0 - 2 gamma_sv = {} <= 0 puts the membrane in compression (it would \
         wrinkle); allowed: pretension > 2 gamma_sv", pretension - 2.0 * gamma_sv
    )]
    Compression { pretension: f64, gamma_sv: f64 },
    #[error(
        "surface.gamma_sv - surface.gamma_sl = {} >= 1 (gamma_sv = {gamma_sv}, gamma_sl = \
         {gamma_sl}): complete wetting, the liquid spreads into a film and no drop equilibrium \
         exists; allowed: gamma_sv - gamma_sl < 1", gamma_sv - gamma_sl
    )]
    CompleteWetting { gamma_sv: f64, gamma_sl: f64 },
    #[error(
        "surface.gamma_sl - surface.gamma_sv = {} >= 1 (gamma_sv = {gamma_sv}, gamma_sl = \
         {gamma_sl}): complete drying, the drop would not touch the membrane; allowed: \
         gamma_sl - gamma_sv < 1", gamma_sl - gamma_sv
    )]
    CompleteDrying { gamma_sv: f64, gamma_sl: f64 },
    #[error(
        "surface.young_angle_deg = {young_angle_deg} with surface.gamma_sv = {gamma_sv} gives \
         gamma_sl = gamma_sv - cos(theta_Y) = {} < 0, a negative membrane-liquid surface \
         energy; allowed: gamma_sv >= cos(theta_Y) = {}",
         gamma_sv - young_angle_deg.to_radians().cos(), young_angle_deg.to_radians().cos()
    )]
    NegativeGammaSl { young_angle_deg: f64, gamma_sv: f64 },
}
