//! The reported quantities, once: each one's name (the JSON key and CSV
//! column, the Python attribute), its symbol in the paper, its unit (and
//! the SI unit of `[units]` scenes), whether it carries an error estimate,
//! whether it exists only with a membrane, and how to read it from a
//! [`Report`](crate::Report). String names stay at the edges (files, JSON, Python):
//! [`Quantity::name`] and [`Quantity::from_name`] (`str::parse`).

use serde::{Deserialize, Serialize};

/// What a quantity measures: its unit (nondimensional, as the paper's bars)
/// and its SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// An angle, in degrees.
    Angle,
    /// A length, by the clamp radius r0.
    Length,
    /// A curvature, by 1 / r0.
    Curvature,
    /// A tension, a surface energy or a force per length, by gamma.
    Tension,
    /// A pressure, by gamma / r0.
    Pressure,
    /// An energy, by gamma r0^2.
    Energy,
    /// A volume, by r0^3.
    Volume,
    /// An area, by r0^2.
    Area,
    /// A number without a unit (a stretch, a residual, a ratio).
    Ratio,
}

impl Dimension {
    /// The unit of the reported (nondimensional) value.
    pub fn unit(self) -> &'static str {
        match self {
            Dimension::Angle => "deg",
            Dimension::Length => "r0",
            Dimension::Curvature => "1/r0",
            Dimension::Tension => "gamma",
            Dimension::Pressure => "gamma/r0",
            Dimension::Energy => "gamma r0^2",
            Dimension::Volume => "r0^3",
            Dimension::Area => "r0^2",
            Dimension::Ratio => "1",
        }
    }

    /// The power of the length scale in the unit (lengths 1, curvatures and
    /// pressures -1, areas and energies 2, volumes 3, others 0): how the
    /// value scales when every length of a scene is scaled.
    pub fn length_power(self) -> i32 {
        match self {
            Dimension::Length => 1,
            Dimension::Curvature | Dimension::Pressure => -1,
            Dimension::Energy | Dimension::Area => 2,
            Dimension::Volume => 3,
            Dimension::Angle | Dimension::Tension | Dimension::Ratio => 0,
        }
    }

    /// The SI unit of the value in a scene with `[units]` (lengths in mm,
    /// volumes in microlitres, as `SiReport` writes them).
    pub fn si_unit(self) -> &'static str {
        match self {
            Dimension::Angle => "deg",
            Dimension::Length => "mm",
            Dimension::Curvature => "1/mm",
            Dimension::Tension => "N/m",
            Dimension::Pressure => "Pa",
            Dimension::Energy => "J",
            Dimension::Volume => "uL",
            Dimension::Area => "mm^2",
            Dimension::Ratio => "1",
        }
    }
}

/// One reported quantity of a [`Report`](crate::Report).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// The drop's volume V (the scene's).
    Volume,
    /// The membrane's pre-tension T0 (the scene's).
    Pretension,
    /// The drop's contact angle theta_d (Fig 2).
    #[serde(rename = "theta_d_deg")]
    ThetaD,
    /// The wet membrane's angle at the contact line theta_wm (< 0: a bulge).
    #[serde(rename = "theta_wm_deg")]
    ThetaWm,
    /// The dry membrane's angle at the contact line theta_dm.
    #[serde(rename = "theta_dm_deg")]
    ThetaDm,
    /// The wet membrane's total tension at the contact line T_wm.
    TWm,
    /// The dry membrane's total tension at the contact line T_dm.
    TDm,
    /// The membrane's mechanical tension T^m at the contact line.
    TM,
    /// The contact line's radius a.
    ContactRadius,
    /// The contact line's reference radius A (the membrane's material point).
    ContactReference,
    /// The drop apex's height.
    ApexHeight,
    /// The drop's curvature at the apex.
    ApexCurvature,
    /// The drop's Laplace pressure p (the volume's multiplier).
    Pressure,
    /// The free energy H_T (5.1)-(5.3).
    Energy,
    /// The wet side's meridional stretch at the contact line.
    StretchSWet,
    /// The dry side's meridional stretch at the contact line.
    StretchSDry,
    /// |lambda_s,wet - lambda_s,dry| / lambda_s,dry: 0 by (5.12).
    StretchJump,
    /// The residual of the triple point's force balance (2.27).
    ForceBalanceResidual,
    /// The variation of T^m along the membrane (constant for I2).
    TmVariation,
    /// The residual of the clamp's pre-tension.
    PretensionResidual,
    /// The residual of the contact-line invariant (5.9).
    ContactResidual,
    /// The residual of the meridional balance.
    MeridionalResidual,
    /// The scaled KKT residual of the last Newton step.
    KktResidual,
    /// A pinned line's force per length (the multiplier of A = A_pin).
    PinningForce,
    /// (lambda_s,wet - lambda_s,dry) / lambda_s,dry, signed.
    StretchJumpSigned,
    /// A needle drop's Worthington number Wo = delta_rho g V / (pi gamma D) = V omega2 / (2 pi) (Berry et al. 2015).
    Worthington,
    /// A needle's largest drop V_max.
    MaxVolume,
    /// The drop's liquid-air area.
    DropArea,
}

impl Quantity {
    /// Every quantity, in the order of `solve --json`.
    pub const ALL: [Quantity; 28] = [
        Quantity::Volume,
        Quantity::Pretension,
        Quantity::ThetaD,
        Quantity::ThetaWm,
        Quantity::ThetaDm,
        Quantity::TWm,
        Quantity::TDm,
        Quantity::TM,
        Quantity::ContactRadius,
        Quantity::ContactReference,
        Quantity::ApexHeight,
        Quantity::ApexCurvature,
        Quantity::Pressure,
        Quantity::Energy,
        Quantity::StretchSWet,
        Quantity::StretchSDry,
        Quantity::StretchJump,
        Quantity::ForceBalanceResidual,
        Quantity::TmVariation,
        Quantity::PretensionResidual,
        Quantity::ContactResidual,
        Quantity::MeridionalResidual,
        Quantity::KktResidual,
        Quantity::PinningForce,
        Quantity::StretchJumpSigned,
        Quantity::Worthington,
        Quantity::MaxVolume,
        Quantity::DropArea,
    ];

    /// The physical quantities of every equilibrium that carry an error
    /// estimate (the `errors` of a report, the `err_*` columns of a sweep).
    pub const ESTIMATED: [Quantity; 14] = [
        Quantity::ThetaD,
        Quantity::ThetaWm,
        Quantity::ThetaDm,
        Quantity::TWm,
        Quantity::TDm,
        Quantity::TM,
        Quantity::ContactRadius,
        Quantity::ContactReference,
        Quantity::ApexHeight,
        Quantity::ApexCurvature,
        Quantity::Pressure,
        Quantity::Energy,
        Quantity::StretchSWet,
        Quantity::StretchSDry,
    ];

    /// The angles at the contact line.
    pub const ANGLES: [Quantity; 3] = [Quantity::ThetaD, Quantity::ThetaWm, Quantity::ThetaDm];

    /// The quantities of a pinned or needle contact line
    /// (`ContactReport`), each with an error estimate where it applies.
    pub const CONTACT: [Quantity; 5] = [
        Quantity::PinningForce,
        Quantity::StretchJumpSigned,
        Quantity::Worthington,
        Quantity::MaxVolume,
        Quantity::DropArea,
    ];

    /// The name: JSON key, CSV column, Python attribute.
    pub const fn name(self) -> &'static str {
        match self {
            Quantity::Volume => "volume",
            Quantity::Pretension => "pretension",
            Quantity::ThetaD => "theta_d_deg",
            Quantity::ThetaWm => "theta_wm_deg",
            Quantity::ThetaDm => "theta_dm_deg",
            Quantity::TWm => "t_wm",
            Quantity::TDm => "t_dm",
            Quantity::TM => "t_m",
            Quantity::ContactRadius => "contact_radius",
            Quantity::ContactReference => "contact_reference",
            Quantity::ApexHeight => "apex_height",
            Quantity::ApexCurvature => "apex_curvature",
            Quantity::Pressure => "pressure",
            Quantity::Energy => "energy",
            Quantity::StretchSWet => "stretch_s_wet",
            Quantity::StretchSDry => "stretch_s_dry",
            Quantity::StretchJump => "stretch_jump",
            Quantity::ForceBalanceResidual => "force_balance_residual",
            Quantity::TmVariation => "tm_variation",
            Quantity::PretensionResidual => "pretension_residual",
            Quantity::ContactResidual => "contact_residual",
            Quantity::MeridionalResidual => "meridional_residual",
            Quantity::KktResidual => "kkt_residual",
            Quantity::PinningForce => "pinning_force",
            Quantity::StretchJumpSigned => "stretch_jump_signed",
            Quantity::Worthington => "worthington",
            Quantity::MaxVolume => "max_volume",
            Quantity::DropArea => "drop_area",
        }
    }

    /// The quantity of a name ([`Quantity::name`]); `None` if unknown.
    pub fn from_name(name: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == name)
    }

    /// The symbol in the paper (plain text).
    pub fn symbol(self) -> &'static str {
        match self {
            Quantity::Volume => "V",
            Quantity::Pretension => "T0",
            Quantity::ThetaD => "theta_d",
            Quantity::ThetaWm => "theta_wm",
            Quantity::ThetaDm => "theta_dm",
            Quantity::TWm => "T_wm",
            Quantity::TDm => "T_dm",
            Quantity::TM => "T^m",
            Quantity::ContactRadius => "a",
            Quantity::ContactReference => "A",
            Quantity::ApexHeight => "z_apex",
            Quantity::ApexCurvature => "kappa_apex",
            Quantity::Pressure => "p",
            Quantity::Energy => "H_T",
            Quantity::StretchSWet => "lambda_s,wet",
            Quantity::StretchSDry => "lambda_s,dry",
            Quantity::StretchJump => "|[lambda_s]|",
            Quantity::ForceBalanceResidual => "(2.27) residual",
            Quantity::TmVariation => "T^m variation",
            Quantity::PretensionResidual => "T0 residual",
            Quantity::ContactResidual => "(5.9) residual",
            Quantity::MeridionalResidual => "meridional residual",
            Quantity::KktResidual => "KKT residual",
            Quantity::PinningForce => "f",
            Quantity::StretchJumpSigned => "[lambda_s]",
            Quantity::Worthington => "Wo",
            Quantity::MaxVolume => "V_max",
            Quantity::DropArea => "A_drop",
        }
    }

    /// What it measures (its unit and SI unit).
    pub fn dimension(self) -> Dimension {
        use Quantity::*;
        match self {
            ThetaD | ThetaWm | ThetaDm => Dimension::Angle,
            ContactRadius | ContactReference | ApexHeight => Dimension::Length,
            ApexCurvature => Dimension::Curvature,
            Pretension | TWm | TDm | TM | PinningForce => Dimension::Tension,
            Pressure => Dimension::Pressure,
            Energy => Dimension::Energy,
            Volume | MaxVolume => Dimension::Volume,
            DropArea => Dimension::Area,
            StretchSWet | StretchSDry | StretchJump | ForceBalanceResidual | TmVariation
            | PretensionResidual | ContactResidual | MeridionalResidual | KktResidual
            | StretchJumpSigned | Worthington => Dimension::Ratio,
        }
    }

    /// It carries an error estimate (where it exists for the scene).
    pub fn has_estimate(self) -> bool {
        Quantity::ESTIMATED.contains(&self) || Quantity::CONTACT.contains(&self)
    }

    /// It exists only with a membrane (NaN on a rigid substrate).
    pub fn membrane_only(self) -> bool {
        use Quantity::*;
        matches!(
            self,
            Pretension
                | ThetaWm
                | ThetaDm
                | TWm
                | TDm
                | TM
                | ContactReference
                | StretchSWet
                | StretchSDry
        )
    }
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// A name that is no [`Quantity`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{name:?} is not a reported quantity; allowed: {}", allowed())]
pub struct UnknownQuantity {
    /// the name given
    pub name: String,
}

fn allowed() -> String {
    Quantity::ALL.map(Quantity::name).join(", ")
}

impl std::str::FromStr for Quantity {
    type Err = UnknownQuantity;
    fn from_str(name: &str) -> Result<Quantity, UnknownQuantity> {
        Quantity::from_name(name).ok_or_else(|| UnknownQuantity { name: name.into() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The length power is the power of r0 the unit names.
    #[test]
    fn length_powers_are_the_units_powers_of_r0() {
        for q in Quantity::ALL {
            let d = q.dimension();
            let power = match d.unit() {
                "r0" => 1,
                "1/r0" | "gamma/r0" => -1,
                "gamma r0^2" | "r0^2" => 2,
                "r0^3" => 3,
                _ => 0,
            };
            assert_eq!(d.length_power(), power, "{q:?}: {}", d.unit());
        }
    }

    #[test]
    fn names_round_trip_and_match_serde() {
        for q in Quantity::ALL {
            assert_eq!(Quantity::from_name(q.name()), Some(q));
            assert_eq!(q.name().parse::<Quantity>(), Ok(q));
            assert_eq!(serde_json::to_value(q).unwrap(), q.name());
            assert_eq!(q.to_string(), q.name());
        }
        assert!("nope".parse::<Quantity>().is_err());
        let mut names: Vec<_> = Quantity::ALL.map(Quantity::name).to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Quantity::ALL.len());
    }
}
