//! The physical inputs and the fit's limits, each with a documented default.

use crate::error::PhotoError;

/// Settings of a photograph fit.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotoSettings {
    /// The drop's density, kg/m^3. Required for a surface tension (default none).
    pub density_kg_m3: Option<f64>,
    /// The surrounding fluid's density, kg/m^3. Default 1.2 (air at 20 C).
    pub outer_density_kg_m3: f64,
    /// Gravity, m/s^2. Default 9.80665 (standard; give the local value for < 0.05%).
    pub gravity_m_s2: f64,
    /// Least Worthington number of a pendant drop. Default 0.1.
    pub min_worthington: f64,
    /// Least extent of the drop, px. Default 100.
    pub min_drop_px: f64,
    /// A sessile drop's surface tension is reported only when its relative
    /// standard error is below this. Default 0.05.
    pub max_sessile_gamma_error: f64,
    /// LM iterations at most. Default 100.
    pub max_iterations: usize,
    /// Compute the needle's fold volume for pendant drops. Default true.
    pub fold: bool,
}

impl Default for PhotoSettings {
    fn default() -> PhotoSettings {
        PhotoSettings {
            density_kg_m3: None,
            outer_density_kg_m3: 1.2,
            gravity_m_s2: 9.80665,
            min_worthington: 0.1,
            min_drop_px: 100.0,
            max_sessile_gamma_error: 0.05,
            max_iterations: 100,
            fold: true,
        }
    }
}

impl PhotoSettings {
    /// Check the values (a bad one is a typed error naming it).
    pub fn check(&self) -> Result<(), PhotoError> {
        let bad = |field, value: f64, allowed| PhotoError::Setting {
            field,
            value: value.to_string(),
            allowed,
        };
        if let Some(d) = self.density_kg_m3 {
            if !(d > 0.0 && d < 1e5) {
                return Err(bad("--density", d, "a density in kg/m^3, 0 < rho < 100000"));
            }
            if !(d - self.outer_density_kg_m3).is_finite() || d == self.outer_density_kg_m3 {
                return Err(bad(
                    "--density",
                    d,
                    "a density different from --outer-density (gravity must shape the drop)",
                ));
            }
        }
        let o = self.outer_density_kg_m3;
        if !(0.0..1e5).contains(&o) {
            return Err(bad(
                "--outer-density",
                o,
                "a density in kg/m^3, 0 <= rho < 100000",
            ));
        }
        let g = self.gravity_m_s2;
        if !(g > 0.0 && g < 1e3) {
            return Err(bad(
                "--gravity",
                g,
                "an acceleration in m/s^2, 0 < g < 1000",
            ));
        }
        if !(self.min_drop_px >= 20.0) {
            return Err(bad("min_drop_px", self.min_drop_px, ">= 20 px"));
        }
        Ok(())
    }

    /// delta_rho g, N/m^3, if the density is known.
    pub fn weight_density(&self) -> Option<f64> {
        self.density_kg_m3
            .map(|d| (d - self.outer_density_kg_m3) * self.gravity_m_s2)
    }
}
