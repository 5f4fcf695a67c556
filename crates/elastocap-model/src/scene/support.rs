//! What the drop sits on or hangs from ([`Support`]: a membrane, a rigid
//! plane or a needle), and the validated `[membrane]` and `[surface]`
//! tables.

use serde::Serialize;

use crate::material::{Law, Material};

/// What the drop sits on (sessile) or hangs from (pendent).
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// the clamped, pre-stretched membrane of the paper (`[membrane]`)
    Membrane(Membrane),
    /// a rigid plane at z = 0, the clamp plane (`[substrate] rigid = true`):
    /// the classical sessile or pendent drop with Young's contact angle
    Rigid,
    /// a rigid needle (`[substrate] needle = true`): a pendent drop whose
    /// contact line is pinned at the rim of the tip, r = 1, z = 0, lengths
    /// by the needle's outer radius (pendant-drop tensiometry)
    Needle,
}

/// A validated `[membrane]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct Membrane {
    pub(super) pretension: f64,
    pub(super) material: Material,
    pub(super) wet_alpha0_ratio: f64,
    /// lambda_0 when alpha0 is known
    pub(super) pre_stretch: Option<f64>,
    /// T0 - 2 gamma_sv
    pub(super) t0m: f64,
}

impl Membrane {
    /// The pre-tension T0 (3.14).
    pub fn pretension(&self) -> f64 {
        self.pretension
    }
    /// The material and its parameters.
    pub fn material(&self) -> &Material {
        &self.material
    }
    /// The wet membrane's shear modulus over the dry one's (1: not swollen).
    pub fn wet_alpha0_ratio(&self) -> f64 {
        self.wet_alpha0_ratio
    }
    /// The pre-stretch lambda_0 from the unstretched state (when alpha0 is known).
    pub fn pre_stretch(&self) -> Option<f64> {
        self.pre_stretch
    }
    /// T0^m = T0 - 2 gamma_sv.
    pub fn mechanical_pretension(&self) -> f64 {
        self.t0m
    }
    /// The dry membrane's law, W per pre-stretched area.
    pub fn law(&self) -> Law {
        self.material
            .law(self.t0m)
            .expect("a validated membrane reaches its pre-tension")
    }
    /// The wet membrane's law: the dry one times `wet_alpha0_ratio`.
    pub fn wet_law(&self) -> Law {
        self.law().scaled(self.wet_alpha0_ratio)
    }
    /// The wet part has another modulus than the dry part.
    pub fn swollen(&self) -> bool {
        self.wet_alpha0_ratio != 1.0
    }
}

/// Solid surface energies (present only when the scene has `[surface]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Surface {
    /// membrane–air energy gamma_sv / gamma
    pub gamma_sv: f64,
    /// membrane–liquid energy gamma_sl / gamma
    pub gamma_sl: f64,
    /// the Young angle as the file gave it (then gamma_sl = gamma_sv - cos theta_Y, (6.1))
    pub young_angle_deg: Option<f64>,
}

impl Surface {
    /// cos of the Young angle, (6.1): gamma_sv - gamma_sl.
    pub fn cos_young(&self) -> f64 {
        self.gamma_sv - self.gamma_sl
    }
    /// Young–Dupré angle in radians.
    pub fn young_angle(&self) -> f64 {
        match self.young_angle_deg {
            Some(d) => d.to_radians(),
            None => self.cos_young().clamp(-1.0, 1.0).acos(),
        }
    }
}
