//! The general membrane's reported quantities: a report's [`Quantity`]
//! where the general membrane has the same one, and its own where the
//! tensions split into meridional and hoop parts (T_s != T_phi).

use elastocap_model::Quantity;

use super::GeneralReport;

/// One quantity of a [`GeneralReport`] that carries an error estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GeneralQuantity {
    /// A report's quantity, the same here.
    Shared(Quantity),
    /// total meridional tension at the contact line, wet side
    TSWet,
    /// total hoop tension at the contact line, wet side
    TPhiWet,
    /// total meridional tension at the contact line, dry side
    TSDry,
    /// total hoop tension at the contact line, dry side
    TPhiDry,
    /// mechanical meridional tension at the contact line, wet side
    TSMWet,
    /// mechanical hoop tension at the contact line, wet side
    TPhiMWet,
    /// mechanical meridional tension at the contact line, dry side
    TSMDry,
    /// mechanical hoop tension at the contact line, dry side
    TPhiMDry,
    /// height of the wet membrane's centre
    MembraneCentreHeight,
    /// equibiaxial stretch at the centre
    CentreStretch,
    /// total tension at the centre
    CentreTension,
    /// lambda_phi = a / A at the contact line
    StretchPhi,
}

use GeneralQuantity::*;

/// The quantities that carry an error estimate, in the order of the
/// report's fields.
pub const GENERAL_QUANTITIES: [GeneralQuantity; 23] = [
    Shared(Quantity::ThetaD),
    Shared(Quantity::ThetaWm),
    Shared(Quantity::ThetaDm),
    TSWet,
    TPhiWet,
    TSDry,
    TPhiDry,
    TSMWet,
    TPhiMWet,
    TSMDry,
    TPhiMDry,
    Shared(Quantity::ContactRadius),
    Shared(Quantity::ContactReference),
    Shared(Quantity::ApexHeight),
    Shared(Quantity::ApexCurvature),
    Shared(Quantity::Pressure),
    MembraneCentreHeight,
    CentreStretch,
    CentreTension,
    Shared(Quantity::StretchSWet),
    Shared(Quantity::StretchSDry),
    StretchPhi,
    Shared(Quantity::Energy),
];

impl GeneralQuantity {
    /// The name: the key of its error estimate (a shared one's is
    /// [`Quantity::name`]).
    pub fn name(self) -> &'static str {
        match self {
            Shared(q) => q.name(),
            TSWet => "t_s_wet",
            TPhiWet => "t_phi_wet",
            TSDry => "t_s_dry",
            TPhiDry => "t_phi_dry",
            TSMWet => "t_s_m_wet",
            TPhiMWet => "t_phi_m_wet",
            TSMDry => "t_s_m_dry",
            TPhiMDry => "t_phi_m_dry",
            MembraneCentreHeight => "membrane_centre_height",
            CentreStretch => "centre_stretch",
            CentreTension => "centre_tension",
            StretchPhi => "stretch_phi",
        }
    }

    /// The quantity of a name ([`GeneralQuantity::name`]); `None` if unknown.
    pub fn from_name(name: &str) -> Option<GeneralQuantity> {
        GENERAL_QUANTITIES.into_iter().find(|q| q.name() == name)
    }

    /// An angle (its estimate carries the closure's rounding in degrees).
    pub fn is_angle(self) -> bool {
        matches!(self, Shared(q) if Quantity::ANGLES.contains(&q))
    }

    /// The general membrane's counterpart of a report's quantity (the
    /// meridional total tensions T_s for t_wm and t_dm); `None` where it
    /// has none (T^m: T_s^m and T_phi^m differ).
    pub fn counterpart(q: Quantity) -> Option<GeneralQuantity> {
        match q {
            Quantity::TWm => Some(TSWet),
            Quantity::TDm => Some(TSDry),
            q => Some(Shared(q)).filter(|g| GENERAL_QUANTITIES.contains(g)),
        }
    }

    /// Its value in `r`.
    pub fn of(self, r: &GeneralReport) -> f64 {
        match self {
            Shared(Quantity::ThetaD) => r.theta_d_deg,
            Shared(Quantity::ThetaWm) => r.theta_wm_deg,
            Shared(Quantity::ThetaDm) => r.theta_dm_deg,
            Shared(Quantity::ContactRadius) => r.contact_radius,
            Shared(Quantity::ContactReference) => r.contact_reference,
            Shared(Quantity::ApexHeight) => r.apex_height,
            Shared(Quantity::ApexCurvature) => r.apex_curvature,
            Shared(Quantity::Pressure) => r.pressure,
            Shared(Quantity::StretchSWet) => r.stretch_s_wet,
            Shared(Quantity::StretchSDry) => r.stretch_s_dry,
            Shared(Quantity::Energy) => r.energy,
            Shared(_) => f64::NAN,
            TSWet => r.t_s_wet,
            TPhiWet => r.t_phi_wet,
            TSDry => r.t_s_dry,
            TPhiDry => r.t_phi_dry,
            TSMWet => r.t_s_m_wet,
            TPhiMWet => r.t_phi_m_wet,
            TSMDry => r.t_s_m_dry,
            TPhiMDry => r.t_phi_m_dry,
            MembraneCentreHeight => r.membrane_centre_height,
            CentreStretch => r.centre_stretch,
            CentreTension => r.centre_tension,
            StretchPhi => r.stretch_phi,
        }
    }
}

impl std::fmt::Display for GeneralQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        for q in GENERAL_QUANTITIES {
            assert_eq!(GeneralQuantity::from_name(q.name()), Some(q));
            if let Shared(s) = q {
                assert_eq!(GeneralQuantity::counterpart(s), Some(q));
            } else {
                assert!(Quantity::from_name(q.name()).is_none(), "{q}");
            }
        }
        let mut names = GENERAL_QUANTITIES.map(GeneralQuantity::name).to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), GENERAL_QUANTITIES.len());
        assert_eq!(GeneralQuantity::counterpart(Quantity::TM), None);
    }
}
