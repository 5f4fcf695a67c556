//! What a solution reports: the JSON fields of `elastocap solve --json`
//! (and `elastocap shoot --json`, which fills the same fields).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::outcome::{CheckFailure, NoEquilibrium, Status};

/// One equilibrium. Angles in degrees as in the paper (Fig 2, signs of §6:
/// theta_wm < 0 is a bulge); tensions total (mechanical + surface) unless
/// named `t_m`; lengths by r0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// "fe" (finite-element minimizer) or "shooting" (Appendix C)
    pub method: String,
    /// "converged" or how the solve ended (the JSON `status` string)
    pub status: Status,
    /// when no equilibrium exists: the physical reason, typed
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<NoEquilibrium>,
    /// the acceptance checks the returned state failed (empty when converged)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub checks_failed: Vec<CheckFailure>,
    pub kind: String,
    pub volume: f64,
    pub pretension: f64,
    /// drop angle with the horizontal at the triple point
    pub theta_d_deg: f64,
    /// wet-membrane angle at the triple point
    pub theta_wm_deg: f64,
    /// dry-membrane angle at the triple point
    pub theta_dm_deg: f64,
    /// total wet-membrane tension T_wm = T^m + gamma_sl + gamma_sv
    pub t_wm: f64,
    /// total dry-membrane tension T_dm = T^m + 2 gamma_sv
    pub t_dm: f64,
    /// mechanical tension T^m at the triple point
    pub t_m: f64,
    /// a: current radius of the contact circle
    pub contact_radius: f64,
    /// A: reference (pre-stretched) radius of the contact circle
    pub contact_reference: f64,
    /// signed height z of the drop's apex above the clamp plane (z up)
    #[serde(default)]
    pub apex_height: f64,
    /// beta = 1/b, curvature at the drop's apex
    pub apex_curvature: f64,
    /// the volume multiplier p (pressure at the clamp level z = 0)
    pub pressure: f64,
    /// H_T at the solution (strain energy relative to the pre-stretched state)
    pub energy: f64,
    /// meridional stretch lambda_s (relative to the pre-stretched state), wet side of the triple point
    pub stretch_s_wet: f64,
    /// meridional stretch, dry side of the triple point
    pub stretch_s_dry: f64,
    /// |wet - dry| / dry; (5.12) says 0
    pub stretch_jump: f64,
    /// residual of the force balance (2.27) with the reported angles and tensions
    pub force_balance_residual: f64,
    /// max minus min of the element-wise mechanical tension over the membrane, divided by t_m
    pub tm_variation: f64,
    /// residual of the pre-tension relation (3.15), relative to T0
    pub pretension_residual: f64,
    pub newton_iterations: usize,
    /// scaled KKT residual at the returned state
    pub kkt_residual: f64,
    /// true when the state is a minimum of H_T at fixed volume: for the FE
    /// the KKT matrix has exactly one negative eigenvalue; for shooting, the
    /// branch followed from small drops has passed no fold in volume
    pub stable: bool,
    /// negative eigenvalues of the KKT matrix at the solution (1 at a
    /// minimum); FE only (`None` for shooting)
    pub kkt_negative_eigenvalues: Option<usize>,
    /// element count (FE only)
    pub elements: Option<usize>,
    /// the energy terms that were assembled
    pub effects: Vec<String>,
    /// a-posteriori estimates of the discretization error of each quantity
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub errors: Option<Errors>,
    /// wall time of the solve itself in milliseconds (not process start-up)
    #[serde(default)]
    pub solve_ms: f64,
    /// the quantities are the Richardson-extrapolated values (a solve to a
    /// tolerance that extrapolation met), their `errors` those of the
    /// extrapolated values; false: the discrete solution's own values
    #[serde(default)]
    pub extrapolated: bool,
}

/// Names of the reported physical quantities that carry an error estimate.
pub const QUANTITIES: [&str; 14] = [
    "theta_d_deg",
    "theta_wm_deg",
    "theta_dm_deg",
    "t_wm",
    "t_dm",
    "t_m",
    "contact_radius",
    "contact_reference",
    "apex_height",
    "apex_curvature",
    "pressure",
    "energy",
    "stretch_s_wet",
    "stretch_s_dry",
];

/// Error estimates of a report's quantities: `estimates[q]` is the
/// estimated |value - exact| of quantity q, in q's unit (degrees for angles).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Errors {
    /// how the estimate was made, e.g. "richardson 400/200 elements"
    pub method: String,
    #[serde(flatten)]
    pub estimates: BTreeMap<String, f64>,
    /// convergence order observed from three meshes (None with two)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observed_order: Option<f64>,
    /// the observed order is close to the scheme's asymptotic order 2, so
    /// the estimate can be trusted; false: the meshes are too coarse
    pub asymptotic: bool,
    /// the Richardson-extrapolated values (one order higher), when made
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrapolated: Option<BTreeMap<String, f64>>,
    /// the estimated errors of the extrapolated values: |ext_h - ext_2h| / 7
    /// (exact for a remainder of order 3, a factor ~2 high for order 4)
    /// where the quantity converges at order 2, else the raw estimate plus
    /// the size of the extrapolation
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrapolated_errors: Option<BTreeMap<String, f64>>,
}

impl Errors {
    /// The estimate for quantity `q` (NaN when none).
    pub fn of(&self, q: &str) -> f64 {
        self.estimates.get(q).copied().unwrap_or(f64::NAN)
    }
    /// The largest error estimate of the extrapolated angles, in radians
    /// (infinite when there are none).
    pub fn extrapolated_angle_error_rad(&self) -> f64 {
        let Some(e) = &self.extrapolated_errors else {
            return f64::INFINITY;
        };
        ["theta_d_deg", "theta_wm_deg", "theta_dm_deg"]
            .iter()
            .map(|q| e.get(*q).copied().unwrap_or(f64::INFINITY).to_radians())
            .fold(0.0, f64::max)
    }

    /// The largest angle error estimate, in radians.
    pub fn angle_error_rad(&self) -> f64 {
        ["theta_d_deg", "theta_wm_deg", "theta_dm_deg"]
            .iter()
            .map(|q| self.of(q).to_radians())
            .fold(0.0, f64::max)
    }
}

impl Report {
    /// The value of a quantity by name (one of [`QUANTITIES`], or the other
    /// numeric fields: volume, pretension, residuals), `None` if unknown.
    pub fn quantity(&self, name: &str) -> Option<f64> {
        Some(match name {
            "theta_d_deg" => self.theta_d_deg,
            "theta_wm_deg" => self.theta_wm_deg,
            "theta_dm_deg" => self.theta_dm_deg,
            "t_wm" => self.t_wm,
            "t_dm" => self.t_dm,
            "t_m" => self.t_m,
            "contact_radius" => self.contact_radius,
            "contact_reference" => self.contact_reference,
            "apex_height" => self.apex_height,
            "apex_curvature" => self.apex_curvature,
            "pressure" => self.pressure,
            "energy" => self.energy,
            "stretch_s_wet" => self.stretch_s_wet,
            "stretch_s_dry" => self.stretch_s_dry,
            "volume" => self.volume,
            "pretension" => self.pretension,
            "stretch_jump" => self.stretch_jump,
            "force_balance_residual" => self.force_balance_residual,
            "tm_variation" => self.tm_variation,
            "pretension_residual" => self.pretension_residual,
            "kkt_residual" => self.kkt_residual,
            _ => return None,
        })
    }

    /// The error estimate of a quantity (NaN when there is none).
    pub fn error_of(&self, q: &str) -> f64 {
        self.errors.as_ref().map_or(f64::NAN, |e| e.of(q))
    }
}

impl Report {
    /// A readable table.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let mut row = |k: &str, v: String| {
            s.push_str(&format!("{k:<26} {v}\n"));
        };
        row("method", self.method.clone());
        row("status", self.status.as_str().to_string());
        if let Some(r) = &self.reason {
            row("reason", r.to_string());
        }
        for c in &self.checks_failed {
            row("failed check", c.to_string());
        }
        row("kind", self.kind.clone());
        row("volume V", format!("{}", self.volume));
        row("pretension T0", format!("{}", self.pretension));
        let errors = self.errors.as_ref();
        let mut q = |label: &str, name: &str, digits: usize| {
            let v = self.quantity(name).unwrap_or(f64::NAN);
            let e = errors.map_or(String::new(), |e| format!("  +- {:.1e}", e.of(name)));
            row(label, format!("{v:<20.digits$}{e}"));
        };
        q("theta_d [deg]", "theta_d_deg", 8);
        q("theta_wm [deg]", "theta_wm_deg", 8);
        q("theta_dm [deg]", "theta_dm_deg", 8);
        q("T_wm", "t_wm", 10);
        q("T_dm", "t_dm", 10);
        q("T^m", "t_m", 10);
        q("contact radius a", "contact_radius", 10);
        q("contact reference A", "contact_reference", 10);
        q("apex height z_apex", "apex_height", 10);
        q("apex curvature beta", "apex_curvature", 10);
        q("pressure p", "pressure", 10);
        q("energy H_T", "energy", 12);
        q("stretch_s wet", "stretch_s_wet", 10);
        q("stretch_s dry", "stretch_s_dry", 10);
        if let Some(e) = errors {
            row(
                "error estimate",
                format!(
                    "{} (observed order {}, {})",
                    e.method,
                    e.observed_order
                        .map_or("-".to_string(), |p| format!("{p:.2}")),
                    if e.asymptotic {
                        "asymptotic"
                    } else {
                        "NOT asymptotic: refine"
                    }
                ),
            );
        }
        row("stretch jump", format!("{:.3e}", self.stretch_jump));
        row(
            "(2.27) residual",
            format!("{:.3e}", self.force_balance_residual),
        );
        row("T^m variation", format!("{:.3e}", self.tm_variation));
        row(
            "(3.15) residual",
            format!("{:.3e}", self.pretension_residual),
        );
        row("newton iterations", format!("{}", self.newton_iterations));
        row("KKT residual", format!("{:.3e}", self.kkt_residual));
        match self.kkt_negative_eigenvalues {
            Some(n) => row(
                "stable",
                format!("{} (KKT negative eigenvalues: {n})", self.stable),
            ),
            None => row(
                "stable",
                format!(
                    "{} (the branch from small drops passed no fold)",
                    self.stable
                ),
            ),
        }
        if let Some(n) = self.elements {
            row("elements", format!("{n}"));
        }
        row("effects", self.effects.join(", "));
        row("solve time [ms]", format!("{:.3}", self.solve_ms));
        s
    }
}
