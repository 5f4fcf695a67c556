//! Scene files (TOML) and their validation into [`Scene`].
//!
//! All quantities are nondimensional as in the paper: lengths by the clamp
//! radius r0, tensions and surface energies by the liquid–air tension gamma.
//! A table that is left out names an effect that does not exist: no
//! `[gravity]` means no gravity term at all, no `[surface]` means zero solid
//! surface energies. The drop sits on a `[membrane]` or, with
//! `[substrate] rigid = true` in its place, on a rigid plane ([`Support`]).
//!
//! A [`Scene`] is valid by construction: its fields are private, and every
//! change (`Scene::with`, `with_volume`, ...) goes through the same
//! validation as the file.
//!
//! Files: `scene/parse.rs` reads the TOML table into the raw tables
//! (`scene/raw.rs`), `scene/validate.rs` checks them into a [`Scene`]
//! (`scene/validated.rs`), with what a drop sits on (`support.rs`), the
//! work it allows (`budget.rs`) and the fields' ranges (`limits.rs`)
//! beside; this file reads scene files ([`SceneFile`]) and changes scenes.

mod budget;
mod default;
mod limits;
mod parse;
mod raw;
mod support;
#[cfg(test)]
mod tests;
mod validate;
mod validated;

use std::io::Read;
use std::path::Path;

use crate::contact::RawContact;
use crate::error::SceneError;
use crate::field::{one_line, syntax_error};
use crate::kind::Kind;
use crate::parameter::Parameter;
use crate::units::Conversion;

use raw::{RawGravity, RawMesh, RawScene};

pub use crate::angle::cos_deg;
pub use budget::{Budget, MeshSpec, DEFAULT_TIME_LIMIT_S};
pub use default::DEFAULT_SCENE_TOML;
pub use limits::{
    ALLOWED_ELEMENTS, DEFAULT_ELEMENTS, MAX_ELEMENTS, MAX_FILE_BYTES, MAX_MAGNITUDE,
    MAX_TIME_LIMIT_S, MAX_TOLERANCE, MAX_VOLUME, MIN_ELEMENTS, MIN_TOLERANCE, MIN_VOLUME,
};
pub use support::{Membrane, Support, Surface};
pub use validated::{strain_term_name, Scene};

/// A scene file read once: the validated scene and the conversion of its
/// SI `[units]` table (`None` without one), which turns results back into SI.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFile {
    /// the validated, nondimensional scene
    pub scene: Scene,
    /// the `[units]` table's conversion, `None` without one
    pub units: Option<Conversion>,
}

impl SceneFile {
    /// Parse and validate a scene file's text (the `[units]` table, if any,
    /// converted to the nondimensional fields first).
    pub fn from_toml_str(text: &str) -> Result<SceneFile, SceneError> {
        let mut table: toml::Table = text.parse().map_err(|e| syntax_error(text, &e))?;
        // an SI `[units]` table becomes the nondimensional fields (units.rs)
        let units = crate::units::apply(&mut table)?;
        let blame = |e| crate::units::blame(units.as_ref(), e);
        let scene = Scene::from_raw(RawScene::from_table(&table).map_err(blame)?).map_err(blame)?;
        Ok(SceneFile { scene, units })
    }

    /// Read (at most [`MAX_FILE_BYTES`]), parse and validate a scene file.
    pub fn read(path: &Path) -> Result<SceneFile, SceneError> {
        let io = |e: std::io::Error| SceneError::Io {
            path: path.display().to_string(),
            message: one_line(&e.to_string()),
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::new();
        file.take(MAX_FILE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(SceneError::Io {
                path: path.display().to_string(),
                message: format!(
                    "larger than {MAX_FILE_BYTES} bytes; a scene file is a short TOML text"
                ),
            });
        }
        let text = String::from_utf8(bytes).map_err(|_| SceneError::Io {
            path: path.display().to_string(),
            message: "not UTF-8 text; a scene file is a TOML text".into(),
        })?;
        SceneFile::from_toml_str(&text)
    }
}

impl Scene {
    /// The built-in default scene (issue #2): sessile, V = 0.05, T0 = 1.5,
    /// gamma_sv = 0.5 with a Young angle of 75 deg, omega^2 = 10.
    pub fn default_scene() -> Scene {
        Scene::from_toml_str(DEFAULT_SCENE_TOML).expect("built-in scene is valid")
    }

    /// Parse and validate a scene file's text. Every error is one line
    /// naming the field, the value and what is allowed.
    pub fn from_toml_str(text: &str) -> Result<Scene, SceneError> {
        SceneFile::from_toml_str(text).map(|f| f.scene)
    }

    /// Read, parse and validate a scene file (at most [`MAX_FILE_BYTES`]).
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        SceneFile::read(path).map(|f| f.scene)
    }

    /// This scene with parameter `p` set to `value`, validated like a file.
    /// Setting omega2 on a scene without gravity switches gravity on;
    /// setting a surface energy on a scene without `[surface]` adds one
    /// (the other energy 0). gamma_sl and the Young angle are two ways to
    /// give the same number: setting one replaces the other, and setting
    /// gamma_sv keeps whichever the scene was given by.
    pub fn with(&self, p: Parameter, value: f64) -> Result<Scene, SceneError> {
        let mut raw = self.to_raw();
        match p {
            Parameter::Volume => raw.drop.volume = value,
            Parameter::Pretension => match raw.membrane.as_mut() {
                Some(m) => m.pretension = value,
                None => {
                    return Err(SceneError::NoMembrane {
                        field: "membrane.pretension",
                        value,
                    })
                }
            },
            Parameter::GammaSv => raw.surface_mut().gamma_sv = value,
            Parameter::GammaSl => {
                let s = raw.surface_mut();
                s.gamma_sl = Some(value);
                s.young_angle_deg = None;
            }
            Parameter::YoungAngleDeg => {
                let s = raw.surface_mut();
                s.young_angle_deg = Some(value);
                s.gamma_sl = None;
            }
            Parameter::Omega2 => raw.gravity = Some(RawGravity { omega2: value }),
            // validated with the pre-tension: a neo-Hookean membrane needs
            // T0 - 2 gamma_sv < alpha0 (the equibiaxial relation of (3.1))
            Parameter::Alpha0 => match raw.membrane.as_mut() {
                Some(m) => m.alpha0 = Some(value),
                None => {
                    return Err(SceneError::NoMembrane {
                        field: "membrane.alpha0",
                        value,
                    })
                }
            },
        }
        Scene::from_raw(raw)
    }

    /// This scene with drop volume `v` (validated).
    pub fn with_volume(&self, v: f64) -> Result<Scene, SceneError> {
        self.with(Parameter::Volume, v)
    }
    /// This scene with pre-tension `t` (validated).
    pub fn with_pretension(&self, t: f64) -> Result<Scene, SceneError> {
        self.with(Parameter::Pretension, t)
    }
    /// This scene as a sessile or pendent drop.
    pub fn with_kind(&self, kind: Kind) -> Scene {
        Scene {
            kind,
            ..self.clone()
        }
    }
    /// This scene with its contact line pinned at `position` (A on a
    /// membrane, a on a rigid plane), or free (`None`), its hysteresis
    /// angles kept (validated; free without angles: no `[contact]`).
    pub fn with_pin(&self, position: Option<f64>) -> Result<Scene, SceneError> {
        let mut raw = self.to_raw();
        let c = raw.contact.get_or_insert(RawContact {
            pinned: None,
            contact_reference: None,
            contact_radius: None,
            receding_angle_deg: None,
            advancing_angle_deg: None,
        });
        c.pinned = position.map(|_| true);
        c.contact_reference = None;
        c.contact_radius = None;
        if let Some(x) = position {
            if self.membrane().is_some() {
                c.contact_reference = Some(x);
            } else {
                c.contact_radius = Some(x);
            }
        }
        // a free line without angles has no [contact] table
        if position.is_none() && c.receding_angle_deg.is_none() && c.advancing_angle_deg.is_none() {
            raw.contact = None;
        }
        Scene::from_raw(raw)
    }
    /// This scene with `n` elements (validated).
    pub fn with_elements(&self, n: usize) -> Result<Scene, SceneError> {
        let mut raw = self.to_raw();
        raw.mesh = Some(RawMesh {
            elements: Some(n),
            tolerance: self.mesh.tolerance,
        });
        Scene::from_raw(raw)
    }
    /// This scene refined to the angle tolerance `t` (radians; `None`: none).
    pub fn with_tolerance(&self, t: Option<f64>) -> Result<Scene, SceneError> {
        let mut raw = self.to_raw();
        raw.mesh = Some(RawMesh {
            elements: self.mesh.given.then_some(self.mesh.elements),
            tolerance: t,
        });
        Scene::from_raw(raw)
    }
    /// This scene with the work budget `b` (validated).
    pub fn with_budget(&self, b: Budget) -> Result<Scene, SceneError> {
        let mut raw = self.to_raw();
        raw.solver = Some(b);
        Scene::from_raw(raw)
    }

    /// The scene as TOML text (round-trips through [`Scene::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.to_raw()).expect("scene serializes")
    }
}
