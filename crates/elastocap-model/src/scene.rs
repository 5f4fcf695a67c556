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

/// The file's tables as read (see `RawScene::from_table`), before the
/// physical checks of `Scene::from_raw`; also what `to_toml_string` writes.
#[derive(Debug, Clone, Serialize)]
struct RawScene {
    kind: Kind,
    drop: RawDrop,
    membrane: RawMembrane,
    surface: Option<RawSurface>,
    gravity: Option<RawGravity>,
    mesh: Option<RawMesh>,
    solver: Option<SolverTable>,
}

#[derive(Debug, Clone, Serialize)]
struct RawDrop {
    volume: f64,
}

#[derive(Debug, Clone, Serialize)]
struct RawMembrane {
    pretension: f64,
    material: Material,
}

#[derive(Debug, Clone, Serialize)]
struct RawSurface {
    gamma_sv: f64,
    gamma_sl: Option<f64>,
    young_angle_deg: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
struct RawGravity {
    omega2: f64,
}

#[derive(Debug, Clone, Serialize)]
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

    /// Parse and validate a scene file's text. Every error is one line
    /// naming the field, the value and what is allowed.
    pub fn from_toml_str(text: &str) -> Result<Scene, SceneError> {
        let table: toml::Table = text.parse().map_err(|e| syntax_error(text, &e))?;
        Scene::from_raw(RawScene::from_table(&table)?)
    }

    /// Read, parse and validate a scene file.
    pub fn from_file(path: &std::path::Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            path: path.display().to_string(),
            message: one_line(&e.to_string()),
        })?;
        Scene::from_toml_str(&text)
    }

    fn from_raw(raw: RawScene) -> Result<Scene, SceneError> {
        let volume = checked("drop.volume", raw.drop.volume, ALLOWED_VOLUME, |v| {
            (MIN_VOLUME..=MAX_MAGNITUDE).contains(&v)
        })?;
        let pretension = checked(
            "membrane.pretension",
            raw.membrane.pretension,
            ALLOWED_PRETENSION,
            |t| t > 0.0 && t <= MAX_MAGNITUDE,
        )?;
        let surface = match raw.surface {
            None => None,
            Some(s) => {
                let gamma_sv = checked("surface.gamma_sv", s.gamma_sv, ALLOWED_GAMMA_SV, |g| {
                    (0.0..=MAX_MAGNITUDE).contains(&g)
                })?;
                let (gamma_sl, young) = match (s.gamma_sl, s.young_angle_deg) {
                    (Some(g), Some(deg)) => {
                        return Err(SceneError::Exclusive {
                            first: "surface.gamma_sl",
                            first_value: g,
                            second: "surface.young_angle_deg",
                            second_value: deg,
                        })
                    }
                    (None, None) => {
                        return Err(SceneError::Missing {
                            field: "surface.gamma_sl",
                            hint: "allowed: give exactly one of surface.gamma_sl (>= 0) or \
                                   surface.young_angle_deg (0 < theta_Y < 180)",
                        })
                    }
                    (Some(g), None) => (finite("surface.gamma_sl", g, ALLOWED_GAMMA_SL)?, None),
                    (None, Some(deg)) => {
                        let deg = checked("surface.young_angle_deg", deg, ALLOWED_YOUNG, |d| {
                            d > 0.0 && d < 180.0
                        })?;
                        // (6.1): gamma_sl = gamma_sv - cos theta_Y
                        (gamma_sv - deg.to_radians().cos(), Some(deg))
                    }
                };
                let spread = gamma_sv - gamma_sl;
                if spread >= 1.0 {
                    return Err(SceneError::CompleteWetting { gamma_sv, gamma_sl });
                }
                if spread <= -1.0 {
                    return Err(SceneError::CompleteDrying { gamma_sv, gamma_sl });
                }
                if gamma_sl < 0.0 {
                    return Err(match young {
                        Some(young_angle_deg) => SceneError::NegativeGammaSl {
                            young_angle_deg,
                            gamma_sv,
                        },
                        None => SceneError::OutOfRange {
                            field: "surface.gamma_sl",
                            value: gamma_sl,
                            allowed: ALLOWED_GAMMA_SL,
                        },
                    });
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
            Some(g) => Some(checked("gravity.omega2", g.omega2, ALLOWED_OMEGA2, |w| {
                (0.0..=MAX_MAGNITUDE).contains(&w)
            })?),
        };
        let elements = raw
            .mesh
            .and_then(|m| m.elements)
            .unwrap_or(DEFAULT_ELEMENTS);
        if !(MIN_ELEMENTS..=MAX_ELEMENTS).contains(&elements) {
            return Err(SceneError::CountOutOfRange {
                field: "mesh.elements",
                value: i64::try_from(elements).unwrap_or(i64::MAX),
                allowed: ALLOWED_ELEMENTS,
            });
        }
        let solver = raw.solver.unwrap_or(SolverTable {
            max_iterations: None,
            time_limit_s: None,
        });
        if let Some(t) = solver.time_limit_s {
            checked("solver.time_limit_s", t, ALLOWED_TIME_LIMIT, |t| {
                t > 0.0 && t <= MAX_TIME_LIMIT_S
            })?;
        }
        if solver.max_iterations == Some(0) {
            return Err(SceneError::CountOutOfRange {
                field: "solver.max_iterations",
                value: 0,
                allowed: ALLOWED_ITERATIONS,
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

// ---------------------------------------------------------------- reading the table
//
// The file is parsed into a plain `toml::Table` and read field by field, so
// that every error can name the full dotted path, the value and what is
// allowed in one line (serde's messages carry neither the path nor a
// single-line form).

const ALLOWED_TOP: &str = "kind, [drop], [membrane], [surface], [gravity], [mesh], [solver]";
const ALLOWED_KIND: &str = "\"sessile\" or \"pendent\"";
const ALLOWED_VOLUME: &str =
    "a drop volume 1e-12 <= V/r0^3 <= 1e6 (below 1e-12 the contact radius is under 1e-4 r0)";
const ALLOWED_PRETENSION: &str = "a pre-tension 0 < T0 <= 1e6 (and T0 > 2 gamma_sv)";
const ALLOWED_MATERIAL: &str = "\"i2\" (the paper's I2 membrane, the default)";
const ALLOWED_GAMMA_SV: &str = "a membrane-air surface energy 0 <= gamma_sv <= 1e6";
const ALLOWED_GAMMA_SL: &str =
    "a membrane-liquid surface energy gamma_sl >= 0 with |gamma_sv - gamma_sl| < 1";
const ALLOWED_YOUNG: &str = "a Young angle strictly between 0 and 180 degrees";
const ALLOWED_OMEGA2: &str = "0 <= omega2 = (r0/l_c)^2 <= 1e6 (leave [gravity] out for none)";
const ALLOWED_ELEMENTS: &str = "a whole number of elements from 24 to 1000000";
const ALLOWED_ITERATIONS: &str = "a whole number of Newton iterations >= 1";
const ALLOWED_TIME_LIMIT: &str = "a wall-clock limit 0 < time_limit_s <= 1e6 seconds";

/// Largest magnitude of volume, pre-tension, surface energies and omega2:
/// beyond it the scene is absurd and products of such numbers could overflow.
pub const MAX_MAGNITUDE: f64 = 1e6;
/// Smallest drop volume V/r0^3 (contact radius ~ 1e-4 r0).
pub const MIN_VOLUME: f64 = 1e-12;
/// Largest total element count a scene may ask for.
pub const MAX_ELEMENTS: usize = 1_000_000;
/// Largest `solver.time_limit_s` (about 11.6 days).
pub const MAX_TIME_LIMIT_S: f64 = 1e6;

impl RawScene {
    fn from_table(t: &toml::Table) -> Result<RawScene, SceneError> {
        only_keys(
            t,
            "",
            &[
                "kind", "drop", "membrane", "surface", "gravity", "mesh", "solver",
            ],
            ALLOWED_TOP,
        )?;
        let kind = match get_str(t, "kind", "kind", ALLOWED_KIND)? {
            None => {
                return Err(SceneError::Missing {
                    field: "kind",
                    hint: "allowed: kind = \"sessile\" or kind = \"pendent\"",
                })
            }
            Some("sessile") => Kind::Sessile,
            Some("pendent") => Kind::Pendent,
            Some(other) => return Err(unknown_value("kind", other, ALLOWED_KIND)),
        };

        let d = get_table(t, "drop", "drop", "a table [drop] with volume = V")?.ok_or(
            SceneError::Missing {
                field: "drop",
                hint: "allowed: a table [drop] with volume = V (> 0)",
            },
        )?;
        only_keys(d, "drop.", &["volume"], "volume")?;
        let volume =
            get_f64(d, "volume", "drop.volume", ALLOWED_VOLUME)?.ok_or(SceneError::Missing {
                field: "drop.volume",
                hint: "allowed: a drop volume 1e-12 <= V/r0^3 <= 1e6, e.g. volume = 0.05",
            })?;

        let m = get_table(
            t,
            "membrane",
            "membrane",
            "a table [membrane] with pretension = T0",
        )?
        .ok_or(SceneError::Missing {
            field: "membrane",
            hint: "allowed: a table [membrane] with pretension = T0 (> 0)",
        })?;
        only_keys(
            m,
            "membrane.",
            &["pretension", "material"],
            "pretension, material",
        )?;
        let pretension = get_f64(m, "pretension", "membrane.pretension", ALLOWED_PRETENSION)?
            .ok_or(SceneError::Missing {
                field: "membrane.pretension",
                hint: "allowed: a pre-tension 0 < T0 <= 1e6, e.g. pretension = 1.5",
            })?;
        let material = match get_str(m, "material", "membrane.material", ALLOWED_MATERIAL)? {
            None | Some("i2") => Material::I2,
            Some(other) => return Err(unknown_value("membrane.material", other, ALLOWED_MATERIAL)),
        };

        let surface = match get_table(
            t,
            "surface",
            "surface",
            "a table [surface] with gamma_sv and gamma_sl or young_angle_deg",
        )? {
            None => None,
            Some(s) => {
                only_keys(
                    s,
                    "surface.",
                    &["gamma_sv", "gamma_sl", "young_angle_deg"],
                    "gamma_sv, gamma_sl, young_angle_deg",
                )?;
                let gamma_sv = get_f64(s, "gamma_sv", "surface.gamma_sv", ALLOWED_GAMMA_SV)?
                    .ok_or(SceneError::Missing {
                        field: "surface.gamma_sv",
                        hint: "allowed: a membrane-air surface energy gamma_sv >= 0 (leave \
                               [surface] out for none)",
                    })?;
                Some(RawSurface {
                    gamma_sv,
                    gamma_sl: get_f64(s, "gamma_sl", "surface.gamma_sl", ALLOWED_GAMMA_SL)?,
                    young_angle_deg: get_f64(
                        s,
                        "young_angle_deg",
                        "surface.young_angle_deg",
                        ALLOWED_YOUNG,
                    )?,
                })
            }
        };

        let gravity = match get_table(t, "gravity", "gravity", "a table [gravity] with omega2")? {
            None => None,
            Some(g) => {
                only_keys(g, "gravity.", &["omega2"], "omega2")?;
                let omega2 = get_f64(g, "omega2", "gravity.omega2", ALLOWED_OMEGA2)?
                    .ok_or(SceneError::Missing {
                    field: "gravity.omega2",
                    hint: "allowed: 0 <= omega2 = (r0/l_c)^2 <= 1e6 (leave [gravity] out for none)",
                })?;
                Some(RawGravity { omega2 })
            }
        };

        let mesh = match get_table(t, "mesh", "mesh", "a table [mesh] with elements = N")? {
            None => None,
            Some(ms) => {
                only_keys(ms, "mesh.", &["elements"], "elements")?;
                Some(RawMesh {
                    elements: get_count(ms, "elements", "mesh.elements", ALLOWED_ELEMENTS)?,
                })
            }
        };

        let solver = match get_table(
            t,
            "solver",
            "solver",
            "a table [solver] with max_iterations and/or time_limit_s",
        )? {
            None => None,
            Some(sv) => {
                only_keys(
                    sv,
                    "solver.",
                    &["max_iterations", "time_limit_s"],
                    "max_iterations, time_limit_s",
                )?;
                Some(SolverTable {
                    max_iterations: get_count(
                        sv,
                        "max_iterations",
                        "solver.max_iterations",
                        ALLOWED_ITERATIONS,
                    )?,
                    time_limit_s: get_f64(
                        sv,
                        "time_limit_s",
                        "solver.time_limit_s",
                        ALLOWED_TIME_LIMIT,
                    )?,
                })
            }
        };

        Ok(RawScene {
            kind,
            drop: RawDrop { volume },
            membrane: RawMembrane {
                pretension,
                material,
            },
            surface,
            gravity,
            mesh,
            solver,
        })
    }
}

/// Refuse any key of `t` not in `keys`; `prefix` is the table's dotted path plus ".".
fn only_keys(
    t: &toml::Table,
    prefix: &str,
    keys: &[&str],
    allowed: &'static str,
) -> Result<(), SceneError> {
    match t.iter().find(|(k, _)| !keys.contains(&k.as_str())) {
        None => Ok(()),
        Some((k, v)) => Err(SceneError::UnknownField {
            field: format!("{prefix}{}", show_key(k)),
            value: show(v),
            allowed,
        }),
    }
}

fn get_table<'a>(
    t: &'a toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<&'a toml::Table>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Table(x)) => Ok(Some(x)),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

fn get_str<'a>(
    t: &'a toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<&'a str>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

/// A number: a TOML float, or an integer taken as a float.
fn get_f64(
    t: &toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<f64>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(x)) => Ok(Some(*x)),
        Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

/// A whole, non-negative count (TOML integer).
fn get_count(
    t: &toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<usize>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Integer(i)) => match usize::try_from(*i) {
            Ok(n) => Ok(Some(n)),
            Err(_) => Err(SceneError::CountOutOfRange {
                field,
                value: *i,
                allowed,
            }),
        },
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

fn wrong_type(field: &'static str, v: &toml::Value, allowed: &'static str) -> SceneError {
    SceneError::WrongType {
        field,
        value: show(v),
        allowed,
    }
}

fn unknown_value(field: &'static str, value: &str, allowed: &'static str) -> SceneError {
    SceneError::UnknownValue {
        field,
        value: show(&toml::Value::String(value.to_string())),
        allowed,
    }
}

/// Longest value or key shown in an error message, in characters.
const SHOW_MAX: usize = 48;

fn truncate(s: &str) -> String {
    if s.chars().count() <= SHOW_MAX {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(SHOW_MAX).collect();
        t.push_str("...");
        t
    }
}

/// A value as one short line of TOML-like text (strings quoted and escaped).
fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{}\"", truncate(&s.escape_debug().to_string())),
        toml::Value::Float(x) if x.is_nan() => "nan".to_string(),
        toml::Value::Float(x) => x.to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(_) => format!("(an array) {}", truncate(&escaped_line(&v.to_string()))),
        toml::Value::Table(_) => format!("(a table) {}", truncate(&escaped_line(&v.to_string()))),
    }
}

/// A key as written: bare if it is a bare key, else quoted and escaped.
fn show_key(k: &str) -> String {
    let bare = !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        truncate(k)
    } else {
        format!("\"{}\"", truncate(&k.escape_debug().to_string()))
    }
}

/// One line: whitespace runs collapsed, control characters escaped.
fn escaped_line(s: &str) -> String {
    one_line(s)
        .chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_debug().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

/// A TOML syntax error as one line: line, column, the offending text and the parser's message.
fn syntax_error(text: &str, e: &toml::de::Error) -> SceneError {
    let message = escaped_line(e.message());
    let Some(span) = e.span() else {
        return SceneError::Parse { message };
    };
    // Byte offsets, clamped to the text and moved back to char boundaries.
    let floor = |mut i: usize| {
        i = i.min(text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let start = floor(span.start);
    let end = floor(span.end.max(span.start));
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() + 1;
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_text = truncate(&escaped_line(text[line_start..line_end].trim()));
    let token = truncate(&escaped_line(&text[start..end.min(line_end)]));
    let at = if token.is_empty() {
        String::new()
    } else {
        format!(" at `{token}`")
    };
    SceneError::Parse {
        message: format!("line {line}, column {column}{at} (in `{line_text}`): {message}"),
    }
}

/// `v` if finite, else [`SceneError::NotFinite`].
fn finite(field: &'static str, v: f64, allowed: &'static str) -> Result<f64, SceneError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SceneError::NotFinite {
            field,
            value: v,
            allowed,
        })
    }
}

/// `v` if finite and `ok(v)`, else the matching error.
fn checked(
    field: &'static str,
    v: f64,
    allowed: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, SceneError> {
    let v = finite(field, v, allowed)?;
    if ok(v) {
        Ok(v)
    } else {
        Err(SceneError::OutOfRange {
            field,
            value: v,
            allowed,
        })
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

    fn err(text: &str) -> String {
        let e = Scene::from_toml_str(text).unwrap_err().to_string();
        assert!(
            !e.contains('\n') && !e.contains('\r'),
            "not one line: {e:?}"
        );
        e
    }

    #[test]
    fn errors_are_one_line_with_odd_keys_and_values() {
        let base = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n";
        // a key with a newline in it
        let e = err(&format!("{base}\"a\\nb\" = 1\n"));
        assert!(e.contains("membrane.\"a\\nb\" = 1"), "{e}");
        // a multi-line string value
        let e = err(&base.replace("0.05", "\"\"\"one\ntwo\"\"\""));
        assert!(e.contains("drop.volume = \"one\\ntwo\""), "{e}");
        // a long value is cut
        let long = "x".repeat(500);
        let e = err(&base.replace("0.05", &format!("\"{long}\"")));
        assert!(e.len() < 200 && e.contains("..."), "{e}");
        // an inline table and an array of tables
        let e = err(&format!("{base}[gravity]\nomega2 = {{ a = 1 }}\n"));
        assert!(e.contains("gravity.omega2 = (a table)"), "{e}");
        let e = err(&base.replace("[drop]", "[[drop]]"));
        assert!(e.contains("drop = (an array)"), "{e}");
    }

    #[test]
    fn syntax_errors_give_line_column_and_text() {
        let e = err("kind = \"sessile\"\n[drop]\nvolume = = 1\n");
        assert!(
            e.contains("line 3, column 10") && e.contains("volume = = 1"),
            "{e}"
        );
        // offsets are character-based and stay on char boundaries
        let e = err("k\u{e9}\u{1F600} = \u{e9}\n");
        assert!(e.contains("line 1"), "{e}");
        for text in [
            "[",
            "\"",
            "a = '",
            "\u{0}",
            "a = 1\r",
            "[a]\n[a]",
            "=\u{1F600}",
        ] {
            err(text);
        }
    }

    #[test]
    fn counts_are_whole_numbers_in_range() {
        let base = DEFAULT_SCENE_TOML;
        let e = err(&base.replace("elements = 400", "elements = 2000000"));
        assert!(e.contains("mesh.elements = 2000000"), "{e}");
        let e = err(&format!("{base}[solver]\nmax_iterations = 1.5\n"));
        assert!(
            e.contains("solver.max_iterations = 1.5 has the wrong type"),
            "{e}"
        );
        let ok = Scene::from_toml_str(&format!("{base}[solver]\nmax_iterations = 7\n")).unwrap();
        assert_eq!(ok.solver.max_iterations, Some(7));
    }

    #[test]
    fn numbers_in_messages_are_short() {
        use crate::error::Num;
        let cases = [
            (0.05, "0.05"),
            (-0.0, "-0"),
            (1.0999999999999999, "1.1"),
            (1e300, "1e300"),
            (5e-324, "5e-324"),
            (-2.5e-7, "-2.5e-7"),
            (123456789.0, "123456789"),
            (15.268562161466281, "15.2685621615"),
            (f64::NAN, "nan"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, want) in cases {
            assert_eq!(Num(x).to_string(), want);
        }
    }
}
