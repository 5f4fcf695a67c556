//! The scene file's tables as read ([`RawScene`]), before the physical
//! checks; also what a scene writes back as TOML.

use serde::Serialize;

use crate::contact::RawContact;
use crate::kind::Kind;

use super::budget::Budget;
use super::support::Support;
use super::validated::Scene;

/// The file's tables as read (see `RawScene::from_table`), before the
/// physical checks of `Scene::from_raw`; also what `to_toml_string` writes.
#[derive(Debug, Clone, Serialize)]
pub(super) struct RawScene {
    pub(super) kind: Kind,
    pub(super) drop: RawDrop,
    pub(super) membrane: Option<RawMembrane>,
    pub(super) substrate: Option<RawSubstrate>,
    pub(super) contact: Option<RawContact>,
    pub(super) surface: Option<RawSurface>,
    pub(super) gravity: Option<RawGravity>,
    pub(super) mesh: Option<RawMesh>,
    pub(super) solver: Option<Budget>,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct RawDrop {
    pub(super) volume: f64,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct RawMembrane {
    pub(super) pretension: f64,
    pub(super) material: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) c1: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) alpha0: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) wet_alpha0_ratio: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct RawSubstrate {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) rigid: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) needle: Option<bool>,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct RawSurface {
    pub(super) gamma_sv: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) gamma_sl: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) young_angle_deg: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct RawGravity {
    pub(super) omega2: f64,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct RawMesh {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) elements: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) tolerance: Option<f64>,
}

impl RawScene {
    /// The `[surface]` table, added (both energies 0) when absent.
    pub(super) fn surface_mut(&mut self) -> &mut RawSurface {
        self.surface.get_or_insert(RawSurface {
            gamma_sv: 0.0,
            gamma_sl: Some(0.0),
            young_angle_deg: None,
        })
    }
}

impl Scene {
    /// The scene as the file tables it came from (what the user gave).
    pub(super) fn to_raw(&self) -> RawScene {
        RawScene {
            kind: self.kind,
            drop: RawDrop {
                volume: self.volume,
            },
            membrane: self.membrane().map(|m| RawMembrane {
                pretension: m.pretension,
                material: m.material.name().to_string(),
                c1: m.material.c1_in_file(),
                alpha0: m.material.alpha0(),
                wet_alpha0_ratio: m.swollen().then_some(m.wet_alpha0_ratio),
            }),
            substrate: match self.support {
                Support::Membrane(_) => None,
                Support::Rigid => Some(RawSubstrate {
                    rigid: Some(true),
                    needle: None,
                }),
                Support::Needle => Some(RawSubstrate {
                    rigid: None,
                    needle: Some(true),
                }),
            },
            contact: self.contact.map(|c| c.to_raw()),
            surface: self.surface.map(|s| RawSurface {
                gamma_sv: s.gamma_sv,
                gamma_sl: s.young_angle_deg.is_none().then_some(s.gamma_sl),
                young_angle_deg: s.young_angle_deg,
            }),
            gravity: self.omega2.map(|w| RawGravity { omega2: w }),
            mesh: Some(RawMesh {
                elements: self.mesh.given.then_some(self.mesh.elements),
                tolerance: self.mesh.tolerance,
            }),
            solver: (self.budget != Budget::default()).then_some(self.budget),
        }
    }
}

/// A scene serializes as its file tables (the TOML structure).
impl Serialize for Scene {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_raw().serialize(s)
    }
}
