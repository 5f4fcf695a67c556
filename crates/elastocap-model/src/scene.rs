//! Scene files (TOML) and their validation into [`Scene`].
//!
//! All quantities are nondimensional as in the paper: lengths by the clamp
//! radius r0, tensions and surface energies by the liquid–air tension gamma.
//! A table that is left out names an effect that does not exist: no
//! `[gravity]` means no gravity term at all, no `[surface]` means zero solid
//! surface energies.

use serde::{Deserialize, Serialize};

use crate::error::SceneError;

/// Smallest total element count a scene may ask for.
pub const MIN_ELEMENTS: usize = 24;
/// Element count used when a scene has no `[mesh]` table.
pub const DEFAULT_ELEMENTS: usize = 400;

/// Sessile (drop on top, j = +1) or pendent (drop hanging below, j = -1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Sessile,
    Pendent,
}

impl Kind {
    /// The paper's j = +1 (sessile) or -1 (pendent), used in (2.27).
    pub fn j(self) -> f64 {
        match self {
            Kind::Sessile => 1.0,
            Kind::Pendent => -1.0,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Kind::Sessile => "sessile",
            Kind::Pendent => "pendent",
        }
    }
}

/// Membrane constitutive law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Material {
    /// W = W(I2), the paper's I2 membrane (3.2): equibiaxial tension.
    #[default]
    I2,
}

impl Material {
    pub fn name(self) -> &'static str {
        match self {
            Material::I2 => "i2",
        }
    }
}

// ---------------------------------------------------------------- raw file

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    kind: Kind,
    drop: RawDrop,
    membrane: RawMembrane,
    surface: Option<RawSurface>,
    gravity: Option<RawGravity>,
    mesh: Option<RawMesh>,
    solver: Option<SolverTable>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawDrop {
    volume: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawMembrane {
    pretension: f64,
    #[serde(default)]
    material: Material,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawSurface {
    gamma_sv: f64,
    gamma_sl: Option<f64>,
    young_angle_deg: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawGravity {
    omega2: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    elements: Option<usize>,
}

/// Optional `[solver]` table: bounds on the work of one solve.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolverTable {
    /// Maximum number of Newton iterations (default 200).
    pub max_iterations: Option<usize>,
    /// Wall-clock limit of one solve in seconds (default 60).
    pub time_limit_s: Option<f64>,
}

// ---------------------------------------------------------------- validated

/// Solid surface energies (present only when the scene has `[surface]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Surface {
    /// membrane–air energy gamma_sv / gamma
    pub gamma_sv: f64,
    /// membrane–liquid energy gamma_sl / gamma
    pub gamma_sl: f64,
}

impl Surface {
    /// cos of the Young angle, (6.1): gamma_sv - gamma_sl.
    pub fn cos_young(&self) -> f64 {
        self.gamma_sv - self.gamma_sl
    }
    /// Young–Dupré angle in radians.
    pub fn young_angle(&self) -> f64 {
        self.cos_young().clamp(-1.0, 1.0).acos()
    }
}

/// A validated scene: every number finite and physically meaningful.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    pub kind: Kind,
    /// V / r0^3 > 0
    pub volume: f64,
    /// T0: total tension of the flat pre-stretched membrane (3.14)
    pub pretension: f64,
    pub material: Material,
    /// `None`: no solid surface energies (the term is not assembled).
    pub surface: Option<Surface>,
    /// `None`: no gravity (the term is not assembled). Otherwise omega^2 = (r0/l_c)^2 (2.21).
    pub omega2: Option<f64>,
    /// total element count over drop + wet + dry membrane
    pub elements: usize,
    pub solver: SolverTable,
}

impl Scene {
    /// The built-in default scene (issue #2): sessile, V = 0.05, T0 = 1.5,
    /// gamma_sv = 0.5 with a Young angle of 75 deg, omega^2 = 10.
    pub fn default_scene() -> Scene {
        Scene::from_toml_str(DEFAULT_SCENE_TOML).expect("built-in scene is valid")
    }

    /// Parse and validate a scene file's text.
    pub fn from_toml_str(text: &str) -> Result<Scene, SceneError> {
        let raw: RawScene = toml::from_str(text).map_err(|e| SceneError::Parse {
            message: one_line(&e.to_string()),
        })?;
        Scene::from_raw(raw)
    }

    /// Read, parse and validate a scene file.
    pub fn from_file(path: &std::path::Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Scene::from_toml_str(&text)
    }

    fn from_raw(raw: RawScene) -> Result<Scene, SceneError> {
        let volume = finite("drop.volume", raw.drop.volume)?;
        if volume <= 0.0 {
            return Err(SceneError::OutOfRange {
                field: "drop.volume",
                value: volume,
                allowed: "a drop volume V/r0^3 > 0",
            });
        }
        let pretension = finite("membrane.pretension", raw.membrane.pretension)?;
        let surface = match raw.surface {
            None => None,
            Some(s) => {
                let gamma_sv = finite("surface.gamma_sv", s.gamma_sv)?;
                let gamma_sl = match (s.gamma_sl, s.young_angle_deg) {
                    (Some(_), Some(_)) => {
                        return Err(SceneError::Exclusive {
                            first: "surface.gamma_sl",
                            second: "surface.young_angle_deg",
                        })
                    }
                    (None, None) => {
                        return Err(SceneError::Missing {
                            field: "surface.gamma_sl",
                            hint: "give surface.gamma_sl or surface.young_angle_deg",
                        })
                    }
                    (Some(g), None) => finite("surface.gamma_sl", g)?,
                    (None, Some(deg)) => {
                        let deg = finite("surface.young_angle_deg", deg)?;
                        if !(deg > 0.0 && deg < 180.0) {
                            return Err(SceneError::OutOfRange {
                                field: "surface.young_angle_deg",
                                value: deg,
                                allowed: "a Young angle strictly between 0 and 180 degrees",
                            });
                        }
                        // (6.1): gamma_sl = gamma_sv - cos theta_Y
                        gamma_sv - deg.to_radians().cos()
                    }
                };
                if gamma_sv < 0.0 {
                    return Err(SceneError::OutOfRange {
                        field: "surface.gamma_sv",
                        value: gamma_sv,
                        allowed: "a membrane–air surface energy >= 0",
                    });
                }
                let spread = gamma_sv - gamma_sl;
                if spread >= 1.0 {
                    return Err(SceneError::CompleteWetting { gamma_sv, gamma_sl });
                }
                if spread <= -1.0 {
                    return Err(SceneError::CompleteDrying { gamma_sv, gamma_sl });
                }
                Some(Surface { gamma_sv, gamma_sl })
            }
        };
        let gsv = surface.map_or(0.0, |s| s.gamma_sv);
        if pretension - 2.0 * gsv <= 0.0 {
            return Err(SceneError::Compression {
                pretension,
                gamma_sv: gsv,
            });
        }
        let omega2 = match raw.gravity {
            None => None,
            Some(g) => {
                let w = finite("gravity.omega2", g.omega2)?;
                if w < 0.0 {
                    return Err(SceneError::OutOfRange {
                        field: "gravity.omega2",
                        value: w,
                        allowed: "omega2 = (r0/l_c)^2 >= 0 (leave [gravity] out for none)",
                    });
                }
                Some(w)
            }
        };
        let elements = raw
            .mesh
            .and_then(|m| m.elements)
            .unwrap_or(DEFAULT_ELEMENTS);
        if elements < MIN_ELEMENTS {
            return Err(SceneError::OutOfRange {
                field: "mesh.elements",
                value: elements as f64,
                allowed: "at least 24 elements",
            });
        }
        let solver = raw.solver.unwrap_or(SolverTable {
            max_iterations: None,
            time_limit_s: None,
        });
        if let Some(t) = solver.time_limit_s {
            let t = finite("solver.time_limit_s", t)?;
            if t <= 0.0 {
                return Err(SceneError::OutOfRange {
                    field: "solver.time_limit_s",
                    value: t,
                    allowed: "a wall-clock limit > 0 seconds",
                });
            }
        }
        if solver.max_iterations == Some(0) {
            return Err(SceneError::OutOfRange {
                field: "solver.max_iterations",
                value: 0.0,
                allowed: "at least one iteration",
            });
        }
        Ok(Scene {
            kind: raw.kind,
            volume,
            pretension,
            material: raw.membrane.material,
            surface,
            omega2,
            elements,
            solver,
        })
    }

    /// gamma_sv (0 without `[surface]`).
    pub fn gamma_sv(&self) -> f64 {
        self.surface.map_or(0.0, |s| s.gamma_sv)
    }
    /// gamma_sl (0 without `[surface]`).
    pub fn gamma_sl(&self) -> f64 {
        self.surface.map_or(0.0, |s| s.gamma_sl)
    }
    /// Mechanical pre-tension T0^m = T0 - 2 gamma_sv = mu t0 lambda_0^2 (ERRATA item 6).
    pub fn mechanical_pretension(&self) -> f64 {
        self.pretension - 2.0 * self.gamma_sv()
    }
    /// Wet-membrane surface energy gamma_sl + gamma_sv.
    pub fn gamma_wet(&self) -> f64 {
        self.gamma_sl() + self.gamma_sv()
    }
    /// Dry-membrane surface energy 2 gamma_sv.
    pub fn gamma_dry(&self) -> f64 {
        2.0 * self.gamma_sv()
    }
    /// Names of the effects this scene simulates.
    pub fn effects(&self) -> Vec<String> {
        let mut e = vec![
            "drop_surface".to_string(),
            "volume_constraint".to_string(),
            format!("membrane_strain_{}", self.material.name()),
        ];
        if self.surface.is_some() {
            e.push("membrane_surface".to_string());
        }
        if self.omega2.is_some() {
            e.push("gravity".to_string());
        }
        e
    }

    /// The scene as TOML text (round-trips through [`Scene::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        let raw = RawScene {
            kind: self.kind,
            drop: RawDrop {
                volume: self.volume,
            },
            membrane: RawMembrane {
                pretension: self.pretension,
                material: self.material,
            },
            surface: self.surface.map(|s| RawSurface {
                gamma_sv: s.gamma_sv,
                gamma_sl: Some(s.gamma_sl),
                young_angle_deg: None,
            }),
            gravity: self.omega2.map(|w| RawGravity { omega2: w }),
            mesh: Some(RawMesh {
                elements: Some(self.elements),
            }),
            solver: if self.solver.max_iterations.is_none() && self.solver.time_limit_s.is_none() {
                None
            } else {
                Some(self.solver)
            },
        };
        toml::to_string(&raw).expect("scene serializes")
    }
}

/// The built-in default scene as a scene file.
pub const DEFAULT_SCENE_TOML: &str = r#"kind = "sessile"

[drop]
volume = 0.05

[membrane]
pretension = 1.5
material = "i2"

[surface]
gamma_sv = 0.5
young_angle_deg = 75

[gravity]
omega2 = 10.0

[mesh]
elements = 400
"#;

fn finite(field: &'static str, v: f64) -> Result<f64, SceneError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SceneError::NotFinite { field, value: v })
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_matches_issue() {
        let s = Scene::default_scene();
        assert_eq!(s.kind, Kind::Sessile);
        assert_eq!(s.volume, 0.05);
        assert_eq!(s.pretension, 1.5);
        let surf = s.surface.unwrap();
        assert!((surf.gamma_sl - (0.5 - 75f64.to_radians().cos())).abs() < 1e-15);
        assert!((surf.gamma_sl - 0.2412).abs() < 1e-4);
        assert_eq!(s.omega2, Some(10.0));
        assert_eq!(s.elements, 400);
    }

    #[test]
    fn round_trip() {
        let s = Scene::default_scene();
        let back = Scene::from_toml_str(&s.to_toml_string()).unwrap();
        assert_eq!(s, back);
    }

    #[test]
    fn unknown_field_is_named() {
        let text = DEFAULT_SCENE_TOML.replace("volume = 0.05", "volume = 0.05\nvolum = 1");
        let err = Scene::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains("volum"), "{err}");
    }

    #[test]
    fn bad_values_are_refused() {
        let cases = [
            ("volume = 0.05", "volume = -0.05", "drop.volume"),
            ("volume = 0.05", "volume = 0.0", "drop.volume"),
            ("volume = 0.05", "volume = nan", "drop.volume"),
            ("pretension = 1.5", "pretension = 0.9", "compression"),
            (
                "young_angle_deg = 75",
                "young_angle_deg = 75\ngamma_sl = 0.2",
                "exclusive",
            ),
            ("young_angle_deg = 75", "gamma_sl = -0.6", "wetting"),
            ("elements = 400", "elements = 3", "mesh.elements"),
            ("omega2 = 10.0", "omega2 = inf", "gravity.omega2"),
        ];
        for (from, to, needle) in cases {
            let text = DEFAULT_SCENE_TOML.replace(from, to);
            let err = Scene::from_toml_str(&text).unwrap_err().to_string();
            assert!(err.to_lowercase().contains(needle), "{to}: {err}");
        }
    }
}
