//! The SI view of a report ([`SiReport`]): its dimensional quantities in SI
//! units (lengths in mm, volumes in microlitres), by the scales of a
//! scene's `[units]` table ([`Units`]).

use serde::Serialize;

use crate::quantity::Quantity;
use crate::report::Report;
use crate::units::Units;

impl Units {
    /// A report's dimensional quantities in SI (lengths in mm).
    pub fn si(&self, rep: &Report) -> SiReport {
        SiReport {
            volume_ul: self.volume_ul(rep.volume),
            pretension_n_m: self.tension_n_m(rep.pretension),
            t_wm_n_m: self.tension_n_m(rep.t_wm),
            t_dm_n_m: self.tension_n_m(rep.t_dm),
            t_m_n_m: self.tension_n_m(rep.t_m),
            contact_radius_mm: self.length_mm(rep.contact_radius),
            contact_reference_mm: self.length_mm(rep.contact_reference),
            apex_height_mm: self.length_mm(rep.apex_height),
            apex_curvature_per_mm: rep.apex_curvature / (self.r0_m * 1e3),
            pressure_pa: self.pressure_pa(rep.pressure),
            energy_j: self.energy_j(rep.energy),
            pinning_force_n_m: Some(rep.value(Quantity::PinningForce))
                .filter(|f| !f.is_nan())
                .map(|f| self.tension_n_m(f)),
            max_volume_ul: Some(rep.value(Quantity::MaxVolume))
                .filter(|v| !v.is_nan())
                .map(|v| self.volume_ul(v)),
            drop_area_mm2: Some(rep.value(Quantity::DropArea))
                .filter(|v| !v.is_nan())
                .map(|v| v * (self.r0_m * 1e3) * (self.r0_m * 1e3)),
            skip_absent: rep.contact.is_some(),
        }
    }
}

/// A report's dimensional quantities in SI, beside the nondimensional ones
/// (the `si` object of `--json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SiReport {
    /// the drop volume (uL)
    pub volume_ul: f64,
    /// the pre-tension T0 (N/m)
    pub pretension_n_m: f64,
    /// the wet membrane's total tension T_wm at the triple point (N/m)
    pub t_wm_n_m: f64,
    /// the dry membrane's total tension T_dm at the triple point (N/m)
    pub t_dm_n_m: f64,
    /// the mechanical tension T^m at the triple point (N/m)
    pub t_m_n_m: f64,
    /// the contact radius a (mm)
    pub contact_radius_mm: f64,
    /// the contact line's reference radius A (mm)
    pub contact_reference_mm: f64,
    /// the apex height (mm)
    pub apex_height_mm: f64,
    /// the apex curvature beta (1/mm)
    pub apex_curvature_per_mm: f64,
    /// the Laplace pressure p (Pa)
    pub pressure_pa: f64,
    /// the free energy H_T (5.1) (J)
    pub energy_j: f64,
    /// a pinned line's force per length (N/m)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pinning_force_n_m: Option<f64>,
    /// a needle's largest drop (uL)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_volume_ul: Option<f64>,
    /// the drop's liquid-air area (mm^2)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drop_area_mm2: Option<f64>,
    /// the text table leaves out quantities that do not exist (NaN)
    #[serde(skip)]
    pub skip_absent: bool,
}

impl SiReport {
    /// Extra lines for the text report.
    pub fn to_table(&self) -> String {
        let rows = [
            ("volume [uL]", self.volume_ul),
            ("pretension T0 [N/m]", self.pretension_n_m),
            ("T_wm [N/m]", self.t_wm_n_m),
            ("T_dm [N/m]", self.t_dm_n_m),
            ("T^m [N/m]", self.t_m_n_m),
            ("contact radius a [mm]", self.contact_radius_mm),
            ("contact reference A [mm]", self.contact_reference_mm),
            ("apex height [mm]", self.apex_height_mm),
            ("apex curvature [1/mm]", self.apex_curvature_per_mm),
            ("pressure p [Pa]", self.pressure_pa),
            ("energy H_T [J]", self.energy_j),
        ];
        let extra = [
            ("pinning force f [N/m]", self.pinning_force_n_m),
            ("max volume V_max [uL]", self.max_volume_ul),
            ("drop area [mm^2]", self.drop_area_mm2),
        ];
        rows.iter()
            .copied()
            .chain(extra.iter().filter_map(|(k, v)| v.map(|v| (*k, v))))
            .filter(|(_, v)| !(self.skip_absent && v.is_nan()))
            .map(|(k, v)| format!("{k:<26} {v:.8e}\n"))
            .collect()
    }
}
