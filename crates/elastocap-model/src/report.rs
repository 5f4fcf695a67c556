//! What a solution reports: the JSON fields of `elastocap solve --json`
//! (and `elastocap shoot --json`, which fills the same fields).

use serde::{Deserialize, Serialize};

/// One equilibrium. Angles in degrees as in the paper (Fig 2, signs of §6:
/// theta_wm < 0 is a bulge); tensions total (mechanical + surface) unless
/// named `t_m`; lengths by r0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// "fe" (finite-element minimizer) or "shooting" (Appendix C)
    pub method: String,
    /// "converged" or the reason it is not
    pub status: String,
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
    /// true when the constrained Hessian is positive definite at the solution (a minimum)
    pub stable: bool,
    /// negative eigenvalues of the KKT matrix at the solution (1 at a minimum)
    pub kkt_negative_eigenvalues: usize,
    pub elements: usize,
    /// the energy terms that were assembled
    pub effects: Vec<String>,
}

impl Report {
    /// A readable table.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let mut row = |k: &str, v: String| {
            s.push_str(&format!("{k:<26} {v}\n"));
        };
        row("method", self.method.clone());
        row("status", self.status.clone());
        row("kind", self.kind.clone());
        row("volume V", format!("{}", self.volume));
        row("pretension T0", format!("{}", self.pretension));
        row("theta_d [deg]", format!("{:.8}", self.theta_d_deg));
        row("theta_wm [deg]", format!("{:.8}", self.theta_wm_deg));
        row("theta_dm [deg]", format!("{:.8}", self.theta_dm_deg));
        row("T_wm", format!("{:.10}", self.t_wm));
        row("T_dm", format!("{:.10}", self.t_dm));
        row("T^m", format!("{:.10}", self.t_m));
        row("contact radius a", format!("{:.10}", self.contact_radius));
        row(
            "contact reference A",
            format!("{:.10}", self.contact_reference),
        );
        row(
            "apex curvature beta",
            format!("{:.10}", self.apex_curvature),
        );
        row("pressure p", format!("{:.10}", self.pressure));
        row("energy H_T", format!("{:.12}", self.energy));
        row("stretch_s wet", format!("{:.10}", self.stretch_s_wet));
        row("stretch_s dry", format!("{:.10}", self.stretch_s_dry));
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
        row(
            "stable",
            format!(
                "{} (KKT negative eigenvalues: {})",
                self.stable, self.kkt_negative_eigenvalues
            ),
        );
        row("elements", format!("{}", self.elements));
        row("effects", self.effects.join(", "));
        s
    }
}
