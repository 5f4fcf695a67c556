//! A validated scene ([`Scene`]): its fields and what they tell (the kind,
//! the support, the pinned line, the effects a solve assembles).

use crate::contact::Contact;
use crate::hysteresis::{Hysteresis, Pin};
use crate::kind::Kind;
use crate::material::Material;
use crate::parameter::Parameter;

use super::budget::{Budget, MeshSpec};
use super::support::{Membrane, Support, Surface};

/// A validated scene: every number finite and physically meaningful.
/// Fields are private; read them with the accessors, change them with the
/// validating `with_*` methods.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub(super) kind: Kind,
    pub(super) volume: f64,
    pub(super) support: Support,
    /// `[contact]`: a pinned line and its hysteresis angles
    pub(super) contact: Option<Contact>,
    pub(super) surface: Option<Surface>,
    pub(super) omega2: Option<f64>,
    pub(super) mesh: MeshSpec,
    pub(super) budget: Budget,
}

impl Scene {
    /// Sessile or pendent.
    pub fn kind(&self) -> Kind {
        self.kind
    }
    /// j = +1 sessile, -1 pendent.
    pub fn j(&self) -> f64 {
        self.kind.j()
    }
    /// V / r0^3.
    pub fn volume(&self) -> f64 {
        self.volume
    }
    /// What the drop sits on.
    pub fn support(&self) -> &Support {
        &self.support
    }
    /// The membrane (`None` on a rigid substrate or a needle).
    pub fn membrane(&self) -> Option<&Membrane> {
        match &self.support {
            Support::Membrane(m) => Some(m),
            Support::Rigid | Support::Needle => None,
        }
    }
    /// The drop sits on a rigid plane (no membrane).
    pub fn is_rigid(&self) -> bool {
        self.support == Support::Rigid
    }
    /// The drop hangs from a needle's rim (lengths by its outer radius).
    pub fn is_needle(&self) -> bool {
        self.support == Support::Needle
    }
    /// The `[contact]` table (`None`: a free line without hysteresis).
    pub fn contact(&self) -> Option<&Contact> {
        self.contact.as_ref()
    }
    /// Where the contact line is pinned: `[contact]`'s radius, the rim of
    /// a needle, `None` for a free line.
    pub fn pin(&self) -> Option<Pin> {
        if self.is_needle() {
            return Some(Pin::Rim);
        }
        self.contact.and_then(|c| c.pin)
    }
    /// The pinning effect of this scene (`Some`: the field that names it —
    /// a needle's rim, a pinned line) that the commands built for free lines
    /// (the sweep's path follower, `family`, `infer`, `work-precision`)
    /// refuse, so that it is never solved as a free line. `solve`,
    /// `sweep --hysteresis`, `verify` and `shoot` take it.
    pub fn fe_unsupported(&self) -> Option<&'static str> {
        match self.pin() {
            Some(Pin::Rim) => Some("substrate.needle = true"),
            Some(_) => Some("contact.pinned = true"),
            None => None,
        }
    }
    /// The line's receding and advancing bounds (`None` without `[contact]`).
    pub fn hysteresis(&self) -> Option<Hysteresis> {
        let cos_young = self.surface.map_or(0.0, |s| s.cos_young());
        self.contact.map(|c| c.hysteresis(cos_young))
    }
    /// T0: total tension of the flat pre-stretched membrane (3.14); NaN on
    /// a rigid substrate (no membrane: reported as absent).
    pub fn pretension(&self) -> f64 {
        self.membrane().map_or(f64::NAN, |m| m.pretension)
    }
    /// The membrane's material (`None` on a rigid substrate).
    pub fn material(&self) -> Option<&Material> {
        self.membrane().map(|m| &m.material)
    }
    /// The pre-stretch lambda_0 (when the membrane's alpha0 is known).
    pub fn pre_stretch(&self) -> Option<f64> {
        self.membrane().and_then(|m| m.pre_stretch)
    }
    /// `None`: no solid surface energies (the term is not assembled).
    pub fn surface(&self) -> Option<Surface> {
        self.surface
    }
    /// `None`: no gravity (the term is not assembled). Otherwise
    /// omega^2 = (r0/l_c)^2 (2.21).
    pub fn omega2(&self) -> Option<f64> {
        self.omega2
    }
    /// omega^2, 0 without gravity.
    pub fn gravity(&self) -> f64 {
        self.omega2.unwrap_or(0.0)
    }
    /// Total element count over drop + wet + dry membrane.
    pub fn elements(&self) -> usize {
        self.mesh.elements
    }
    /// Whether the element count was given (the file's `[mesh] elements`,
    /// `--elements`, [`Scene::with_elements`]) rather than the default:
    /// a given count is solved as it is, never refined behind the user's back.
    pub fn elements_given(&self) -> bool {
        self.mesh.given
    }
    /// The `[mesh]` table: the element count and the angle tolerance.
    pub fn mesh(&self) -> MeshSpec {
        self.mesh
    }
    /// The `[solver]` table.
    pub fn budget(&self) -> Budget {
        self.budget
    }
    /// gamma_sv (0 without `[surface]`).
    pub fn gamma_sv(&self) -> f64 {
        self.surface.map_or(0.0, |s| s.gamma_sv)
    }
    /// gamma_sl (0 without `[surface]`).
    pub fn gamma_sl(&self) -> f64 {
        self.surface.map_or(0.0, |s| s.gamma_sl)
    }
    /// Mechanical pre-tension T0^m = T0 - 2 gamma_sv (ERRATA item 6); NaN
    /// on a rigid substrate.
    pub fn mechanical_pretension(&self) -> f64 {
        self.membrane().map_or(f64::NAN, |m| m.t0m)
    }
    /// Wet-membrane surface energy gamma_sl + gamma_sv.
    pub fn gamma_wet(&self) -> f64 {
        self.gamma_sl() + self.gamma_sv()
    }
    /// Dry-membrane surface energy 2 gamma_sv.
    pub fn gamma_dry(&self) -> f64 {
        2.0 * self.gamma_sv()
    }

    /// The value of a parameter (`None` when its effect is absent: no
    /// `[gravity]` for omega2, no `[surface]` for the surface energies).
    pub fn parameter(&self, p: Parameter) -> Option<f64> {
        match p {
            Parameter::Volume => Some(self.volume),
            Parameter::Pretension => self.membrane().map(|m| m.pretension),
            Parameter::GammaSv => self.surface.map(|s| s.gamma_sv),
            Parameter::GammaSl => self.surface.map(|s| s.gamma_sl),
            Parameter::YoungAngleDeg => self.surface.map(|s| s.young_angle().to_degrees()),
            Parameter::Omega2 => self.omega2,
            Parameter::Alpha0 => self.membrane().and_then(|m| m.material.alpha0()),
        }
    }

    /// Names of the effects this scene simulates (the energy terms, in the
    /// order the FE assembles them, and the volume constraint last).
    pub fn effects(&self) -> Vec<String> {
        let mut e = vec!["drop_surface".to_string()];
        match &self.support {
            Support::Membrane(m) => {
                e.push(strain_term_name(&m.material, m.swollen()).to_string());
                if self.surface.is_some() {
                    e.push("membrane_surface".to_string());
                }
            }
            Support::Rigid => {
                if self.surface.is_some() {
                    e.push("substrate_surface".to_string());
                }
            }
            Support::Needle => {}
        }
        if self.omega2.is_some() {
            e.push("gravity".to_string());
        }
        e.push("volume_constraint".to_string());
        if self.pin().is_some() {
            e.push(
                if self.is_needle() {
                    "needle_rim"
                } else {
                    "pinned_contact_line"
                }
                .to_string(),
            );
        }
        e
    }
}

/// The name of the strain-energy term of a material (`effects`).
pub fn strain_term_name(material: &Material, swollen: bool) -> &'static str {
    match (material, swollen) {
        (Material::I2 { .. }, false) => "membrane_strain_i2",
        (Material::I2 { .. }, true) => "membrane_strain_i2_swollen",
        (Material::MooneyRivlin { .. }, false) => "membrane_strain_mooney_rivlin",
        (Material::MooneyRivlin { .. }, true) => "membrane_strain_mooney_rivlin_swollen",
        (Material::NeoHookean { .. }, false) => "membrane_strain_neo_hookean",
        (Material::NeoHookean { .. }, true) => "membrane_strain_neo_hookean_swollen",
    }
}
