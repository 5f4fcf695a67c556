//! The scalar scene parameters that sweeps, continuation and fits vary.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::SceneError;

/// A scalar scene parameter that sweeps, continuation and fits can vary,
/// named by its dotted field in the scene file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Parameter {
    /// The drop volume V / r0^3 (`drop.volume`).
    #[serde(rename = "drop.volume")]
    Volume,
    /// The membrane's pre-tension T0 / gamma (`membrane.pretension`, (3.14)).
    #[serde(rename = "membrane.pretension")]
    Pretension,
    /// The membrane–air surface energy gamma_sv / gamma (`surface.gamma_sv`).
    #[serde(rename = "surface.gamma_sv")]
    GammaSv,
    /// The membrane–liquid surface energy gamma_sl / gamma (`surface.gamma_sl`).
    #[serde(rename = "surface.gamma_sl")]
    GammaSl,
    /// The Young angle in degrees, cos theta_Y = gamma_sv - gamma_sl (6.1)
    /// (`surface.young_angle_deg`).
    #[serde(rename = "surface.young_angle_deg")]
    YoungAngleDeg,
    /// The gravity number omega^2 = rho g r0^2 / gamma (2.21) (`gravity.omega2`).
    #[serde(rename = "gravity.omega2")]
    Omega2,
    /// alpha0 = mu t0 / gamma (3.1): shapes a Mooney–Rivlin or neo-Hookean
    /// membrane; for I2 it only fixes the reported pre-stretch (3.14)
    #[serde(rename = "membrane.alpha0")]
    Alpha0,
}

impl Parameter {
    /// Every parameter, in file order.
    pub const ALL: [Parameter; 7] = [
        Parameter::Volume,
        Parameter::Pretension,
        Parameter::Alpha0,
        Parameter::GammaSv,
        Parameter::GammaSl,
        Parameter::YoungAngleDeg,
        Parameter::Omega2,
    ];

    /// The dotted field name of the scene file.
    pub fn field(self) -> &'static str {
        match self {
            Parameter::Volume => "drop.volume",
            Parameter::Pretension => "membrane.pretension",
            Parameter::GammaSv => "surface.gamma_sv",
            Parameter::GammaSl => "surface.gamma_sl",
            Parameter::YoungAngleDeg => "surface.young_angle_deg",
            Parameter::Omega2 => "gravity.omega2",
            Parameter::Alpha0 => "membrane.alpha0",
        }
    }

    /// The paper's symbol, for tables and axis labels.
    pub fn symbol(self) -> &'static str {
        match self {
            Parameter::Volume => "V",
            Parameter::Pretension => "T0",
            Parameter::GammaSv => "gamma_sv",
            Parameter::GammaSl => "gamma_sl",
            Parameter::YoungAngleDeg => "theta_Y [deg]",
            Parameter::Omega2 => "omega^2",
            Parameter::Alpha0 => "alpha0",
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.field())
    }
}

impl FromStr for Parameter {
    type Err = SceneError;
    fn from_str(s: &str) -> Result<Parameter, SceneError> {
        Parameter::ALL
            .into_iter()
            .find(|p| p.field() == s.trim())
            .ok_or_else(|| SceneError::UnknownParameter {
                name: s.trim().to_string(),
            })
    }
}
