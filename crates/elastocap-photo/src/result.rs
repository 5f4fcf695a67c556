//! One frame's result: the estimates with their standard errors, units in
//! the field names (`surface_tension_mn_m`, `volume_ul`, `area_mm2`).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// A value and its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Its standard error (same unit).
    pub std_error: f64,
}

impl Estimate {
    /// `value +- std_error`.
    pub fn new(value: f64, std_error: f64) -> Estimate {
        Estimate { value, std_error }
    }
}

/// A `[free]` parameter of the membrane form, as `infer` reports it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreeEstimate {
    /// The estimate (nondimensional, the scene's units).
    pub value: f64,
    /// Its standard error; `null` when a bound holds it.
    pub std_error: Option<f64>,
    /// An active bound or physical constraint holds it.
    pub at_bound: bool,
    /// The starting value (the scene's or the experiment's).
    pub start: f64,
    /// The estimate in SI (with the scene's `[units]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub si: Option<SiEstimate>,
}

/// An estimate in SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SiEstimate {
    /// The SI name, e.g. `membrane.pretension_n_m`.
    pub name: String,
    /// The value.
    pub value: f64,
    /// Its standard error.
    pub std_error: Option<f64>,
    /// The unit.
    pub unit: String,
}

/// A frame's fit, or its reason for having none.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FrameResult {
    /// The image (file) name.
    pub image: String,
    /// Position in the batch (0-based, over all shards).
    pub frame: usize,
    /// `frame * --interval-s`, when given.
    pub time_s: Option<f64>,
    /// `converged`, `refused` (the image cannot determine the unknowns) or `failed`.
    pub status: String,
    /// Why it was refused or failed, or notes on a converged fit.
    pub message: Option<String>,
    /// `pendant`, `sessile` or `membrane`.
    pub kind: Option<String>,
    /// Surface tension, mN/m (= mJ/m^2).
    pub surface_tension_mn_m: Option<Estimate>,
    /// Drop volume, uL (= mm^3): below the needle tip, or above the baseline.
    pub volume_ul: Option<Estimate>,
    /// Liquid–fluid interface area, mm^2.
    pub area_mm2: Option<Estimate>,
    /// Bond number delta_rho g b0^2 / gamma (b0 the apex radius).
    pub bond: Option<Estimate>,
    /// Worthington number delta_rho g V / (pi gamma D_needle) (pendant drops).
    pub worthington: Option<Estimate>,
    /// Apparent contact angle, degrees (sessile drops; the fitted profile at the baseline).
    pub contact_angle_deg: Option<Estimate>,
    /// Contact radius, mm (px without a scale in `contact_radius_px`).
    pub contact_radius_mm: Option<Estimate>,
    /// Contact radius, px.
    pub contact_radius_px: Option<Estimate>,
    /// Apex radius of curvature b0, mm.
    pub apex_radius_mm: Option<Estimate>,
    /// Apex radius of curvature b0, px.
    pub apex_radius_px: Option<Estimate>,
    /// Apex position (x, y), px of the frame.
    pub apex_x_px: Option<Estimate>,
    /// Apex row, px.
    pub apex_y_px: Option<Estimate>,
    /// Tilt of the fitted axis (gravity) from the image's +y, degrees, positive toward +x.
    pub tilt_deg: Option<Estimate>,
    /// The needle's (or baseline's) own tilt, degrees.
    pub reference_tilt_deg: Option<f64>,
    /// The scale used, px/mm.
    pub px_per_mm: Option<Estimate>,
    /// Densities and gravity used.
    pub density_kg_m3: Option<f64>,
    /// The outer fluid's density, kg/m^3.
    pub outer_density_kg_m3: Option<f64>,
    /// Gravity, m/s^2.
    pub gravity_m_s2: Option<f64>,
    /// RMS orthogonal distance of the edge points to the fitted profile, px.
    pub residual_rms_px: Option<f64>,
    /// Edge points fitted.
    pub points: Option<usize>,
    /// Edge points left out as outliers.
    pub outliers: Option<usize>,
    /// Variance inflation for the edge points' correlation.
    pub correlation_inflation: Option<f64>,
    /// Gauss–Newton iterations.
    pub iterations: Option<usize>,
    /// For a pendant drop growing in a batch: this frame is the last before
    /// the fold (the largest volume before the drop detaches).
    pub last_before_fold: Option<bool>,
    /// The largest volume a drop of this surface tension can hold on this
    /// needle (the fold of the pinned drop's family, Wo_max), uL.
    pub fold_volume_ul: Option<f64>,
    /// The membrane form: the scene's `[free]` parameters by `infer`'s names.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<BTreeMap<String, FreeEstimate>>,
    /// Time for the profile fit, ms.
    pub fit_ms: f64,
    /// Time for the whole frame (decoding, edges, fit), ms.
    pub frame_ms: f64,
}
