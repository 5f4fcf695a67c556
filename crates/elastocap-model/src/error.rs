//! Typed errors for scene input: each is one line naming the field (its full
//! dotted path), the value and what is allowed.

use std::fmt;

use thiserror::Error;

/// A number as an error message shows it: TOML's `nan`/`inf`, exponent
/// form for very large or small magnitudes, and at most 12 significant
/// digits (a computed 1.0999999999999999 reads 1.1, and 1e300 is not 301 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("nan");
        }
        if x.is_infinite() {
            return f.write_str(if x > 0.0 { "inf" } else { "-inf" });
        }
        // rounded to 12 significant digits, then the shortest text of that
        let r: f64 = format!("{x:.11e}").parse().unwrap_or(x);
        if r == 0.0 || (1e-4..1e9).contains(&r.abs()) {
            write!(f, "{r}")
        } else {
            write!(f, "{r:e}")
        }
    }
}

/// Why a scene (a file, a dict, a change of a scene) is refused: one line
/// naming the field, the value given and what is allowed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// The scene file cannot be read (or is too large, or not UTF-8 text).
    #[error("cannot read scene file {path}: {message}")]
    Io {
        /// the scene file
        path: String,
        /// why, in one line
        message: String,
    },
    /// Not a TOML document at all (syntax): where, and what the parser expected.
    #[error("scene file is not valid TOML: {message}")]
    Parse {
        /// why, in one line
        message: String,
    },
    /// A parameter name (as a sweep or fit gives it) that names no scalar scene field.
    #[error(
        "{name:?} is not a scene parameter; allowed: drop.volume, membrane.pretension, \
         membrane.alpha0, surface.gamma_sv, surface.gamma_sl, surface.young_angle_deg, gravity.omega2"
    )]
    UnknownParameter {
        /// the name given
        name: String,
    },
    /// A key the scene format does not have.
    #[error("{field} = {value} is not a known field; allowed here: {allowed}")]
    UnknownField {
        /// the field, as its dotted path
        field: String,
        /// the value given
        value: String,
        /// what is allowed
        allowed: &'static str,
    },
    /// A value of the wrong TOML type (a string where a number belongs, ...).
    #[error("{field} = {value} has the wrong type; allowed: {allowed}")]
    WrongType {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: String,
        /// what is allowed
        allowed: &'static str,
    },
    /// A string that names no known variant (kind, material).
    #[error("{field} = {value} is not a known value; allowed: {allowed}")]
    UnknownValue {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: String,
        /// what is allowed
        allowed: &'static str,
    },
    /// A number that is NaN or infinite.
    #[error("{field} = {} is not a finite number; allowed: {allowed}", Num(*value))]
    NotFinite {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: f64,
        /// what is allowed
        allowed: &'static str,
    },
    /// A number outside its field's range.
    #[error("{field} = {} is out of range; allowed: {allowed}", Num(*value))]
    OutOfRange {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: f64,
        /// what is allowed
        allowed: &'static str,
    },
    /// A whole-number field (element or iteration count) out of its range.
    #[error("{field} = {value} is out of range; allowed: {allowed}")]
    CountOutOfRange {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: i64,
        /// what is allowed
        allowed: &'static str,
    },
    /// Two fields that give the same quantity two ways.
    #[error(
        "{first} = {} and {second} = {} are mutually exclusive; allowed: give only one of them",
        Num(*first_value), Num(*second_value)
    )]
    Exclusive {
        /// the first field given
        first: &'static str,
        /// its value
        first_value: f64,
        /// the other field given
        second: &'static str,
        /// its value
        second_value: f64,
    },
    /// A field (or table) that must be given.
    #[error("{field} is missing; {hint}")]
    Missing {
        /// the field, as its dotted path
        field: &'static str,
        /// what to give
        hint: &'static str,
    },
    /// T0 <= 2 gamma_sv: the mechanical pre-tension T0^m = T0 - 2 gamma_sv
    /// (ERRATA 6) would compress the membrane.
    #[error(
        "membrane.pretension = {} with surface.gamma_sv = {}: the mechanical pre-tension \
         T0 - 2 gamma_sv = {} <= 0 puts the membrane in compression (it would wrinkle); \
         allowed: pretension > 2 gamma_sv",
        Num(*pretension), Num(*gamma_sv), Num(pretension - 2.0 * gamma_sv)
    )]
    Compression {
        /// the pre-tension T0 / gamma
        pretension: f64,
        /// the membrane–air energy gamma_sv / gamma
        gamma_sv: f64,
    },
    /// gamma_sv - gamma_sl >= 1: complete wetting (no Young angle).
    #[error(
        "surface.gamma_sv - surface.gamma_sl = {} >= 1 (gamma_sv = {}, gamma_sl = {}): \
         complete wetting, the liquid spreads into a film and no drop equilibrium exists; \
         allowed: gamma_sv - gamma_sl < 1",
        Num(gamma_sv - gamma_sl), Num(*gamma_sv), Num(*gamma_sl)
    )]
    CompleteWetting {
        /// the membrane–air energy gamma_sv / gamma
        gamma_sv: f64,
        /// the membrane–liquid energy gamma_sl / gamma
        gamma_sl: f64,
    },
    /// gamma_sl - gamma_sv >= 1: complete drying (no Young angle).
    #[error(
        "surface.gamma_sl - surface.gamma_sv = {} >= 1 (gamma_sv = {}, gamma_sl = {}): \
         complete drying, the drop would not touch the membrane; allowed: \
         gamma_sl - gamma_sv < 1",
        Num(gamma_sl - gamma_sv), Num(*gamma_sv), Num(*gamma_sl)
    )]
    CompleteDrying {
        /// the membrane–air energy gamma_sv / gamma
        gamma_sv: f64,
        /// the membrane–liquid energy gamma_sl / gamma
        gamma_sl: f64,
    },
    /// A Young angle that gives gamma_sl = gamma_sv - cos theta_Y < 0 (6.1).
    #[error(
        "surface.young_angle_deg = {} with surface.gamma_sv = {} gives gamma_sl = \
         gamma_sv - cos(theta_Y) = {} < 0, a negative membrane-liquid surface energy; \
         allowed: gamma_sv >= cos(theta_Y) = {}",
        Num(*young_angle_deg), Num(*gamma_sv),
        Num(gamma_sv - young_angle_deg.to_radians().cos()),
        Num(young_angle_deg.to_radians().cos())
    )]
    NegativeGammaSl {
        /// the Young angle (deg)
        young_angle_deg: f64,
        /// the membrane–air energy gamma_sv / gamma
        gamma_sv: f64,
    },
    /// A field of `[membrane]` that the named material does not have.
    #[error(
        "{field} = {} does not apply to membrane.material = \"{material}\"; allowed: {allowed}",
        Num(*value)
    )]
    NotForMaterial {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: f64,
        /// the material's name
        material: &'static str,
        /// what is allowed
        allowed: &'static str,
    },
    /// A pre-tension no pre-stretch lambda_0 >= 1 of the material gives:
    /// T0 - 2 gamma_sv = alpha0 (1 - lambda_0^-6) < alpha0 for a
    /// neo-Hookean (c1 = 1) membrane.
    #[error(
        "membrane.pretension = {} with membrane.alpha0 = {} and surface.gamma_sv = {}: a \
         {material} membrane reaches at most T0 - 2 gamma_sv = alpha0 (1 - lambda0^-6) < alpha0 \
         at any pre-stretch lambda0; allowed: pretension < alpha0 + 2 gamma_sv = {}",
        Num(*pretension), Num(*alpha0), Num(*gamma_sv), Num(*largest)
    )]
    UnreachablePretension {
        /// the material's name
        material: &'static str,
        /// the pre-tension T0 / gamma
        pretension: f64,
        /// the scaled shear modulus alpha0 = mu t0 / gamma (3.1)
        alpha0: f64,
        /// the membrane–air energy gamma_sv / gamma
        gamma_sv: f64,
        /// the largest pre-tension T0 (exclusive): alpha0 + 2 gamma_sv
        largest: f64,
    },
    /// Both `[membrane]` and `[substrate]`: a drop sits on one support.
    #[error(
        "[membrane] (pretension = {}) and [substrate] are mutually exclusive: the drop sits on a \
         membrane or on a rigid substrate; allowed: give only one of them",
        Num(*pretension)
    )]
    BothSupports {
        /// the pre-tension T0 / gamma
        pretension: f64,
    },
    /// A field `[units]` derived is invalid: the message names the
    /// `[units]` fields and values it came from.
    #[error("{message}")]
    FromUnits {
        /// why, in one line
        message: String,
        /// the `[units]` fields (and values) the invalid value came from
        written: Vec<(&'static str, f64)>,
        /// the error as the nondimensional scene gave it
        inner: Box<SceneError>,
    },
    /// A field (or table) that does not go with another part of the scene
    /// (a needle with a membrane, a plane's contact radius on a membrane, ...).
    #[error("{field} = {value} does not go with {with}; allowed: {allowed}")]
    Incompatible {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: String,
        /// what it does not go with
        with: &'static str,
        /// what is allowed
        allowed: &'static str,
    },
    /// The receding angle above the advancing one.
    #[error(
        "contact.receding_angle_deg = {} > contact.advancing_angle_deg = {}: a line recedes at \
         a smaller angle than it advances at; allowed: receding_angle_deg <= advancing_angle_deg",
        Num(*receding), Num(*advancing)
    )]
    HysteresisOrder {
        /// the receding angle theta_R (deg)
        receding: f64,
        /// the advancing angle theta_A (deg)
        advancing: f64,
    },
    /// The Young angle outside [receding, advancing].
    #[error(
        "the Young angle {} deg (of [surface]; 90 without it) lies outside [contact.receding_angle_deg, \
         contact.advancing_angle_deg] = [{}, {}]: the free line would not be at rest; allowed: \
         receding <= Young <= advancing",
        Num(*young), Num(*receding), Num(*advancing)
    )]
    YoungOutsideHysteresis {
        /// the Young angle (deg)
        young: f64,
        /// the receding angle theta_R (deg)
        receding: f64,
        /// the advancing angle theta_A (deg)
        advancing: f64,
    },
    /// A membrane parameter set on a scene whose drop sits on a rigid substrate.
    #[error(
        "{field} = {} cannot be set: the scene has a rigid [substrate] and no membrane; allowed: \
         a scene with [membrane]",
        Num(*value)
    )]
    NoMembrane {
        /// the field, as its dotted path
        field: &'static str,
        /// the value given
        value: f64,
    },
}
