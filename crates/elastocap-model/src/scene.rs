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

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::contact::{Contact, RawContact};
use crate::error::SceneError;
use crate::field::{
    checked, get_bool, get_count, get_f64, get_str, get_table, one_line, only_keys, syntax_error,
    unknown_value,
};
use crate::hysteresis::{Hysteresis, Pin};
use crate::material::{Law, Material};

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

/// A scalar scene parameter that sweeps, continuation and fits can vary,
/// named by its dotted field in the scene file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Parameter {
    #[serde(rename = "drop.volume")]
    Volume,
    #[serde(rename = "membrane.pretension")]
    Pretension,
    #[serde(rename = "surface.gamma_sv")]
    GammaSv,
    #[serde(rename = "surface.gamma_sl")]
    GammaSl,
    #[serde(rename = "surface.young_angle_deg")]
    YoungAngleDeg,
    #[serde(rename = "gravity.omega2")]
    Omega2,
    /// alpha0 = mu t0 / gamma (3.1): shapes a Mooney–Rivlin or neo-Hookean
    /// membrane; for I2 it only fixes the reported pre-stretch (3.14)
    #[serde(rename = "membrane.alpha0")]
    Alpha0,
}

impl Parameter {
    /// Every parameter, in file order.
    pub const ALL: [Parameter; 7] = [
        Parameter::Volume,
        Parameter::Pretension,
        Parameter::Alpha0,
        Parameter::GammaSv,
        Parameter::GammaSl,
        Parameter::YoungAngleDeg,
        Parameter::Omega2,
    ];

    /// The dotted field name of the scene file.
    pub fn field(self) -> &'static str {
        match self {
            Parameter::Volume => "drop.volume",
            Parameter::Pretension => "membrane.pretension",
            Parameter::GammaSv => "surface.gamma_sv",
            Parameter::GammaSl => "surface.gamma_sl",
            Parameter::YoungAngleDeg => "surface.young_angle_deg",
            Parameter::Omega2 => "gravity.omega2",
            Parameter::Alpha0 => "membrane.alpha0",
        }
    }

    /// The paper's symbol, for tables and axis labels.
    pub fn symbol(self) -> &'static str {
        match self {
            Parameter::Volume => "V",
            Parameter::Pretension => "T0",
            Parameter::GammaSv => "gamma_sv",
            Parameter::GammaSl => "gamma_sl",
            Parameter::YoungAngleDeg => "theta_Y [deg]",
            Parameter::Omega2 => "omega^2",
            Parameter::Alpha0 => "alpha0",
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.field())
    }
}

impl FromStr for Parameter {
    type Err = SceneError;
    fn from_str(s: &str) -> Result<Parameter, SceneError> {
        Parameter::ALL
            .into_iter()
            .find(|p| p.field() == s.trim())
            .ok_or_else(|| SceneError::UnknownParameter {
                name: s.trim().to_string(),
            })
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

/// cos of an angle in degrees, exact where the cosine is rational (multiples
/// of 60 and 90 degrees), so that gamma_sv - cos(theta_Y) is exactly 0 for
/// gamma_sv = 0, theta_Y = 90 or gamma_sv = 1/2, theta_Y = 60.
pub fn cos_deg(deg: f64) -> f64 {
    let r = deg.rem_euclid(360.0);
    match r {
        0.0 => 1.0,
        60.0 | 300.0 => 0.5,
        90.0 | 270.0 => 0.0,
        120.0 | 240.0 => -0.5,
        180.0 => -1.0,
        _ => deg.to_radians().cos(),
    }
}

/// The `[mesh]` table: the element count, or the accuracy to refine to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshSpec {
    /// total element count over drop + wet + dry membrane (default 400)
    pub elements: usize,
    /// refine until the estimated discretization error of every angle is
    /// below this (radians); `None`: solve at `elements` only
    pub tolerance: Option<f64>,
    /// the element count was given (`[mesh] elements`, `--elements`,
    /// [`Scene::with_elements`]); false: the default, which a plain solve
    /// refines by itself until the state is resolved
    #[serde(default)]
    pub given: bool,
}

/// The `[solver]` table: the work one solve may do, the same for the FE
/// minimizer and the shooting solver.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// Newton iterations the whole solve may spend, over every mesh level
    /// and continuation step (default: no limit but the time limit).
    pub max_iterations: Option<usize>,
    /// Wall-clock limit of one solve in seconds (default 60).
    pub time_limit_s: Option<f64>,
}

/// Default of [`Budget::time_limit_s`].
pub const DEFAULT_TIME_LIMIT_S: f64 = 60.0;

impl Budget {
    /// The wall-clock limit (the default when not given).
    pub fn time_limit(&self) -> Duration {
        Duration::from_secs_f64(self.time_limit_s.unwrap_or(DEFAULT_TIME_LIMIT_S))
    }
    /// The iteration limit (`usize::MAX` when not given).
    pub fn iteration_limit(&self) -> usize {
        self.max_iterations.unwrap_or(usize::MAX)
    }
}

// ---------------------------------------------------------------- raw file

/// The file's tables as read (see `RawScene::from_table`), before the
/// physical checks of `Scene::from_raw`; also what `to_toml_string` writes.
#[derive(Debug, Clone, Serialize)]
struct RawScene {
    kind: Kind,
    drop: RawDrop,
    membrane: Option<RawMembrane>,
    substrate: Option<RawSubstrate>,
    contact: Option<RawContact>,
    surface: Option<RawSurface>,
    gravity: Option<RawGravity>,
    mesh: Option<RawMesh>,
    solver: Option<Budget>,
}

#[derive(Debug, Clone, Serialize)]
struct RawDrop {
    volume: f64,
}

#[derive(Debug, Clone, Serialize)]
struct RawMembrane {
    pretension: f64,
    material: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    c1: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha0: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wet_alpha0_ratio: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
struct RawSubstrate {
    #[serde(skip_serializing_if = "Option::is_none")]
    rigid: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    needle: Option<bool>,
}

#[derive(Debug, Clone, Serialize)]
struct RawSurface {
    gamma_sv: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    gamma_sl: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    young_angle_deg: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
struct RawGravity {
    omega2: f64,
}

#[derive(Debug, Clone, Serialize)]
struct RawMesh {
    #[serde(skip_serializing_if = "Option::is_none")]
    elements: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tolerance: Option<f64>,
}

impl RawScene {
    /// The `[surface]` table, added (both energies 0) when absent.
    fn surface_mut(&mut self) -> &mut RawSurface {
        self.surface.get_or_insert(RawSurface {
            gamma_sv: 0.0,
            gamma_sl: Some(0.0),
            young_angle_deg: None,
        })
    }
}

// ---------------------------------------------------------------- validated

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
    pretension: f64,
    material: Material,
    wet_alpha0_ratio: f64,
    /// lambda_0 when alpha0 is known
    pre_stretch: Option<f64>,
    /// T0 - 2 gamma_sv
    t0m: f64,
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

/// A validated scene: every number finite and physically meaningful.
/// Fields are private; read them with the accessors, change them with the
/// validating `with_*` methods.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    kind: Kind,
    volume: f64,
    support: Support,
    /// `[contact]`: a pinned line and its hysteresis angles
    contact: Option<Contact>,
    surface: Option<Surface>,
    omega2: Option<f64>,
    mesh: MeshSpec,
    budget: Budget,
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
        let mut table: toml::Table = text.parse().map_err(|e| syntax_error(text, &e))?;
        // an SI `[units]` table becomes the nondimensional fields (units.rs)
        let conversion = crate::units::apply(&mut table)?;
        let blame = |e| crate::units::blame(conversion.as_ref(), e);
        Scene::from_raw(RawScene::from_table(&table).map_err(blame)?).map_err(blame)
    }

    /// Read, parse and validate a scene file (at most [`MAX_FILE_BYTES`]).
    pub fn from_file(path: &std::path::Path) -> Result<Scene, SceneError> {
        use std::io::Read;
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
        Scene::from_toml_str(&text)
    }

    fn from_raw(raw: RawScene) -> Result<Scene, SceneError> {
        let volume = checked("drop.volume", raw.drop.volume, ALLOWED_VOLUME, |v| {
            (MIN_VOLUME..=MAX_VOLUME).contains(&v)
        })?;
        let needle = raw
            .substrate
            .as_ref()
            .is_some_and(|s| s.needle == Some(true));
        if needle {
            needle_checks(&raw)?;
        }
        let pretension = match (&raw.membrane, &raw.substrate) {
            (Some(m), Some(_)) => {
                return Err(SceneError::BothSupports {
                    pretension: m.pretension,
                })
            }
            (None, None) => return Err(MISSING_SUPPORT),
            (None, Some(_)) => None,
            (Some(m), None) => Some(checked(
                "membrane.pretension",
                m.pretension,
                ALLOWED_PRETENSION,
                |t| t > 0.0 && t <= MAX_MAGNITUDE,
            )?),
        };
        let surface = match raw.surface {
            None => None,
            Some(s) => Some(validated_surface(s)?),
        };
        let gsv = surface.map_or(0.0, |s| s.gamma_sv);
        let support = match (pretension, &raw.membrane) {
            (Some(pretension), Some(m)) => {
                Support::Membrane(validated_membrane(m, pretension, gsv)?)
            }
            _ if needle => Support::Needle,
            _ => Support::Rigid,
        };
        let contact = match &raw.contact {
            None => None,
            Some(c) => {
                let young = surface.map_or(90.0, |s| s.young_angle().to_degrees());
                let membrane = matches!(support, Support::Membrane(_));
                Some(Contact::validated(c, membrane, young)?)
            }
        };
        let omega2 = match raw.gravity {
            None => None,
            Some(g) => Some(checked("gravity.omega2", g.omega2, ALLOWED_OMEGA2, |w| {
                (0.0..=MAX_MAGNITUDE).contains(&w)
            })?),
        };
        let given = raw.mesh.as_ref().and_then(|m| m.elements);
        let elements = given.unwrap_or(DEFAULT_ELEMENTS);
        if !(MIN_ELEMENTS..=MAX_ELEMENTS).contains(&elements) {
            return Err(SceneError::CountOutOfRange {
                field: "mesh.elements",
                value: i64::try_from(elements).unwrap_or(i64::MAX),
                allowed: ALLOWED_ELEMENTS,
            });
        }
        let tolerance = match raw.mesh.as_ref().and_then(|m| m.tolerance) {
            None => None,
            Some(t) => Some(checked("mesh.tolerance", t, ALLOWED_TOLERANCE, |t| {
                (MIN_TOLERANCE..=MAX_TOLERANCE).contains(&t)
            })?),
        };
        let budget = raw.solver.unwrap_or_default();
        if let Some(t) = budget.time_limit_s {
            checked("solver.time_limit_s", t, ALLOWED_TIME_LIMIT, |t| {
                t > 0.0 && t <= MAX_TIME_LIMIT_S
            })?;
        }
        if budget.max_iterations == Some(0) {
            return Err(SceneError::CountOutOfRange {
                field: "solver.max_iterations",
                value: 0,
                allowed: ALLOWED_ITERATIONS,
            });
        }
        Ok(Scene {
            kind: raw.kind,
            volume,
            support,
            contact,
            surface,
            omega2,
            mesh: MeshSpec {
                elements,
                tolerance,
                given: given.is_some(),
            },
            budget,
        })
    }

    /// The scene as the file tables it came from (what the user gave).
    fn to_raw(&self) -> RawScene {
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

    // ------------------------------------------------------------ reading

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
    /// The pinning effect of this scene the finite-element minimizer does
    /// not solve yet (`Some`: the field that names it — a needle's rim, a
    /// pinned line), so that it is refused, never solved as a free line.
    /// The shooting solves these scenes.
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

    // ------------------------------------------------------------ changing (validated)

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

    /// The scene as TOML text (round-trips through [`Scene::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.to_raw()).expect("scene serializes")
    }
}

/// A scene serializes as its file tables (the TOML structure).
impl Serialize for Scene {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_raw().serialize(s)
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

const MISSING_SUPPORT: SceneError = SceneError::Missing {
    field: "membrane",
    hint: "allowed: a table [membrane] with pretension = T0 (> 0), or [substrate] with \
           rigid = true for a rigid plane",
};

/// A needle holds a pendent drop by its rim, alone: no sessile kind, no
/// membrane, no rigid plane, no `[contact]`.
fn needle_checks(raw: &RawScene) -> Result<(), SceneError> {
    let clash = |field, value: &str, allowed| {
        Err(SceneError::Incompatible {
            field,
            value: value.to_string(),
            with: "substrate.needle = true",
            allowed,
        })
    };
    if raw.kind == Kind::Sessile {
        return clash(
            "kind",
            "\"sessile\"",
            "kind = \"pendent\": a drop hangs from a needle (a drop sitting on a needle's tip \
             is not modelled)",
        );
    }
    if raw.substrate.as_ref().is_some_and(|s| s.rigid.is_some()) {
        return clash(
            "substrate.rigid",
            "true",
            "one support: rigid = true (a plane) or needle = true (a needle's rim)",
        );
    }
    if let Some(m) = &raw.membrane {
        return clash(
            "membrane.pretension",
            &crate::error::Num(m.pretension).to_string(),
            "no [membrane]: the needle is the drop's only support",
        );
    }
    if raw.contact.is_some() {
        return clash(
            "contact",
            "(a table)",
            "no [contact]: a needle pins the contact line at its rim r = 1 (the angle there is \
             free)",
        );
    }
    Ok(())
}

/// The membrane table's physical checks: no compression, the material's
/// parameters, a pre-tension the material can reach.
fn validated_membrane(m: &RawMembrane, pretension: f64, gsv: f64) -> Result<Membrane, SceneError> {
    let t0m = pretension - 2.0 * gsv;
    if t0m <= 0.0 {
        return Err(SceneError::Compression {
            pretension,
            gamma_sv: gsv,
        });
    }
    let material = Material::from_file(&m.material, m.alpha0, m.c1)?;
    let wet_alpha0_ratio = match m.wet_alpha0_ratio {
        None => 1.0,
        Some(q) => checked("membrane.wet_alpha0_ratio", q, ALLOWED_WET_RATIO, |q| {
            q > 0.0 && q <= MAX_MAGNITUDE
        })?,
    };
    if let (Some(alpha0), Some(c1)) = (material.alpha0(), material.c1()) {
        if let Err(largest) = crate::material::pre_stretch(t0m, alpha0, c1) {
            return Err(SceneError::UnreachablePretension {
                material: material.name(),
                pretension,
                alpha0,
                gamma_sv: gsv,
                largest: largest + 2.0 * gsv,
            });
        }
    }
    Ok(Membrane {
        pretension,
        material,
        wet_alpha0_ratio,
        pre_stretch: material.pre_stretch(t0m),
        t0m,
    })
}

/// The surface table's physical checks: partial wetting, non-negative energies.
fn validated_surface(s: RawSurface) -> Result<Surface, SceneError> {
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
        (Some(g), None) => (
            checked("surface.gamma_sl", g, ALLOWED_GAMMA_SL, |g| {
                g <= MAX_MAGNITUDE
            })?,
            None,
        ),
        (None, Some(deg)) => {
            let deg = checked("surface.young_angle_deg", deg, ALLOWED_YOUNG, |d| {
                d > 0.0 && d < 180.0
            })?;
            // (6.1): gamma_sl = gamma_sv - cos theta_Y; a rounding residue
            // of a few ulps below 0 is the exact case gamma_sl = 0
            let mut g = gamma_sv - cos_deg(deg);
            if g < 0.0 && g >= -4.0 * f64::EPSILON * gamma_sv.max(1.0) {
                g = 0.0;
            }
            (g, Some(deg))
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
    Ok(Surface {
        gamma_sv,
        gamma_sl,
        young_angle_deg: young,
    })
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

const ALLOWED_TOP: &str = "kind, [drop], [membrane] or [substrate], [contact], [surface], \
                           [gravity], [mesh], [solver], [units]";
const ALLOWED_KIND: &str = "\"sessile\" or \"pendent\"";
const ALLOWED_VOLUME: &str =
    "a drop volume 1e-12 <= V/r0^3 <= 1e6 (below 1e-12 the contact radius is under 1e-4 r0)";
const ALLOWED_PRETENSION: &str = "a pre-tension 0 < T0 <= 1e6 (and T0 > 2 gamma_sv)";
const ALLOWED_ALPHA0: &str =
    "a scaled shear modulus 0 < alpha0 = mu t0 / gamma <= 1e6 (for \"i2\" \
     only to report the pre-stretch)";
const ALLOWED_C1: &str = "a Mooney-Rivlin constant 0 <= c1 <= 1 (3.1)";
const ALLOWED_WET_RATIO: &str =
    "a wet-to-dry shear modulus ratio 0 < wet_alpha0_ratio <= 1e6 (default 1: not swollen)";
const ALLOWED_MEMBRANE_KEYS: &str = "pretension, material, c1, alpha0, wet_alpha0_ratio";
const ALLOWED_RIGID: &str =
    "rigid = true (a rigid plane; a deformable support is a [membrane] table instead)";
const ALLOWED_NEEDLE: &str =
    "needle = true (a drop hanging from a needle's rim; lengths by its outer radius)";
const ALLOWED_TOLERANCE: &str =
    "an angle tolerance 1e-12 <= tolerance <= 0.1 (radians) for the estimated discretization error";
const ALLOWED_GAMMA_SV: &str = "a membrane-air surface energy 0 <= gamma_sv <= 1e6";
const ALLOWED_GAMMA_SL: &str =
    "a membrane-liquid surface energy gamma_sl >= 0 with |gamma_sv - gamma_sl| < 1";
const ALLOWED_YOUNG: &str = "a Young angle strictly between 0 and 180 degrees";
const ALLOWED_OMEGA2: &str = "0 <= omega2 = (r0/l_c)^2 <= 1e6 (leave [gravity] out for none)";
const ALLOWED_ELEMENTS: &str = "a whole number of elements from 24 to 1000000";
const ALLOWED_ITERATIONS: &str = "a whole number of Newton iterations >= 1";
const ALLOWED_TIME_LIMIT: &str = "a wall-clock limit 0 < time_limit_s <= 1e6 seconds";

pub use crate::field::MAX_MAGNITUDE;
/// Smallest drop volume V/r0^3 (contact radius ~ 1e-4 r0).
pub const MIN_VOLUME: f64 = 1e-12;
/// Largest drop volume V/r0^3 a scene may give (larger drops reach the
/// clamp long before: the solvers say so as a physical outcome).
pub const MAX_VOLUME: f64 = MAX_MAGNITUDE;
/// Largest scene file read, in bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Range of `[mesh] tolerance` (radians).
pub const MIN_TOLERANCE: f64 = 1e-12;
pub const MAX_TOLERANCE: f64 = 0.1;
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
                "kind",
                "drop",
                "membrane",
                "substrate",
                "contact",
                "surface",
                "gravity",
                "mesh",
                "solver",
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

        let membrane = match get_table(
            t,
            "membrane",
            "membrane",
            "a table [membrane] with pretension = T0",
        )? {
            None => None,
            Some(m) => {
                only_keys(
                    m,
                    "membrane.",
                    &["pretension", "material", "c1", "alpha0", "wet_alpha0_ratio"],
                    ALLOWED_MEMBRANE_KEYS,
                )?;
                let pretension =
                    get_f64(m, "pretension", "membrane.pretension", ALLOWED_PRETENSION)?.ok_or(
                        SceneError::Missing {
                            field: "membrane.pretension",
                            hint: "allowed: a pre-tension 0 < T0 <= 1e6, e.g. pretension = 1.5",
                        },
                    )?;
                let material = get_str(
                    m,
                    "material",
                    "membrane.material",
                    crate::material::ALLOWED_MATERIAL,
                )?
                .unwrap_or("i2")
                .to_string();
                Some(RawMembrane {
                    pretension,
                    material,
                    c1: get_f64(m, "c1", "membrane.c1", ALLOWED_C1)?,
                    alpha0: get_f64(m, "alpha0", "membrane.alpha0", ALLOWED_ALPHA0)?,
                    wet_alpha0_ratio: get_f64(
                        m,
                        "wet_alpha0_ratio",
                        "membrane.wet_alpha0_ratio",
                        ALLOWED_WET_RATIO,
                    )?,
                })
            }
        };
        let substrate = match get_table(
            t,
            "substrate",
            "substrate",
            "a table [substrate] with rigid = true",
        )? {
            None => None,
            Some(sb) => {
                only_keys(sb, "substrate.", &["rigid", "needle"], "rigid, needle")?;
                let rigid = get_bool(sb, "rigid", "substrate.rigid", ALLOWED_RIGID)?;
                let needle = get_bool(sb, "needle", "substrate.needle", ALLOWED_NEEDLE)?;
                for (field, value, allowed) in [
                    ("substrate.rigid", rigid, ALLOWED_RIGID),
                    ("substrate.needle", needle, ALLOWED_NEEDLE),
                ] {
                    if value == Some(false) {
                        return Err(SceneError::UnknownValue {
                            field,
                            value: "false".into(),
                            allowed,
                        });
                    }
                }
                if rigid.is_none() && needle.is_none() {
                    return Err(SceneError::Missing {
                        field: "substrate.rigid",
                        hint: "allowed: rigid = true (a rigid plane) or needle = true (a needle)",
                    });
                }
                Some(RawSubstrate { rigid, needle })
            }
        };
        let contact = match get_table(
            t,
            "contact",
            "contact",
            "a table [contact] with pinned = true and the line's radius",
        )? {
            None => None,
            Some(c) => Some(RawContact::from_table(c)?),
        };
        if membrane.is_none() && substrate.is_none() {
            return Err(MISSING_SUPPORT);
        }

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
                only_keys(
                    ms,
                    "mesh.",
                    &["elements", "tolerance"],
                    "elements, tolerance",
                )?;
                Some(RawMesh {
                    elements: get_count(ms, "elements", "mesh.elements", ALLOWED_ELEMENTS)?,
                    tolerance: get_f64(ms, "tolerance", "mesh.tolerance", ALLOWED_TOLERANCE)?,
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
                Some(Budget {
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
            membrane,
            substrate,
            contact,
            surface,
            gravity,
            mesh,
            solver,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_matches_issue() {
        let s = Scene::default_scene();
        assert_eq!(s.kind, Kind::Sessile);
        assert_eq!(s.volume, 0.05);
        assert_eq!(s.pretension(), 1.5);
        let surf = s.surface.unwrap();
        assert!((surf.gamma_sl - (0.5 - 75f64.to_radians().cos())).abs() < 1e-15);
        assert!((surf.gamma_sl - 0.2412).abs() < 1e-4);
        assert_eq!(s.omega2, Some(10.0));
        assert_eq!(s.elements(), 400);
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
        assert_eq!(ok.budget().max_iterations, Some(7));
    }

    const MR: &str = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n";

    #[test]
    fn general_materials_are_read_and_checked() {
        let s = Scene::from_toml_str(&format!(
            "{MR}material = \"mooney-rivlin\"\nc1 = 0.25\nalpha0 = 0.5\nwet_alpha0_ratio = 0.5\n"
        ))
        .unwrap();
        let m = s.membrane().unwrap();
        assert_eq!(
            *m.material(),
            Material::MooneyRivlin {
                c1: 0.25,
                alpha0: 0.5
            }
        );
        assert_eq!(m.wet_alpha0_ratio(), 0.5);
        let l0 = s.pre_stretch().unwrap();
        let t = 0.5 * crate::material::equibiaxial_tension(0.25, l0);
        assert!((t - 1.5).abs() < 1e-14, "{t}");
        assert_eq!(Scene::from_toml_str(&s.to_toml_string()).unwrap(), s);
        assert_eq!(
            s.effects()[1],
            "membrane_strain_mooney_rivlin_swollen".to_string()
        );
        let nh =
            Scene::from_toml_str(&format!("{MR}material = \"neo-hookean\"\nalpha0 = 2\n")).unwrap();
        assert_eq!(nh.material().unwrap().c1(), Some(1.0));
        assert_eq!(nh.membrane().unwrap().wet_alpha0_ratio(), 1.0);
        assert_eq!(Scene::from_toml_str(&nh.to_toml_string()).unwrap(), nh);
        for (extra, needles) in [
            (
                "material = \"mooney-rivlin\"\nalpha0 = 0.5\n",
                &["membrane.c1 is missing", "0 <= c1 <= 1"][..],
            ),
            (
                "material = \"mooney-rivlin\"\nc1 = 0.5\n",
                &["membrane.alpha0 is missing", "mooney-rivlin"],
            ),
            (
                "material = \"mooney-rivlin\"\nc1 = 1.5\nalpha0 = 1\n",
                &["membrane.c1 = 1.5", "out of range", "0 <= c1 <= 1"],
            ),
            (
                "material = \"neo-hookean\"\n",
                &["membrane.alpha0 is missing", "neo-hookean"],
            ),
            (
                "material = \"neo-hookean\"\nalpha0 = 2\nc1 = 0.5\n",
                &[
                    "membrane.c1 = 0.5",
                    "neo-hookean",
                    "only with material = \"mooney-rivlin\"",
                ],
            ),
            ("c1 = 0.5\n", &["membrane.c1 = 0.5", "\"i2\""]),
            (
                "material = \"neo-hookean\"\nalpha0 = 1.5\n",
                &[
                    "membrane.pretension = 1.5",
                    "alpha0 = 1.5",
                    "pretension < alpha0 + 2 gamma_sv = 1.5",
                ],
            ),
            (
                "wet_alpha0_ratio = 0\n",
                &[
                    "membrane.wet_alpha0_ratio = 0",
                    "out of range",
                    "0 < wet_alpha0_ratio",
                ],
            ),
            (
                "wet_alpha0_ratio = \"soft\"\n",
                &["membrane.wet_alpha0_ratio = \"soft\"", "wrong type"],
            ),
            (
                "alpha = 1\n",
                &[
                    "membrane.alpha = 1",
                    "not a known field",
                    "wet_alpha0_ratio",
                ],
            ),
        ] {
            let e = err(&format!("{MR}{extra}"));
            for n in needles {
                assert!(e.contains(n), "{extra:?}: {n:?} not in {e}");
            }
        }
        // the largest neo-Hookean pre-tension counts gamma_sv: alpha0 + 2 gamma_sv
        let e = err(&format!(
            "{MR}material = \"neo-hookean\"\nalpha0 = 1\n[surface]\ngamma_sv = 0.25\ngamma_sl = 0.25\n"
        ));
        assert!(e.contains("= 1.5"), "{e}");
        assert!(Scene::from_toml_str(&format!(
            "{MR}material = \"neo-hookean\"\nalpha0 = 1.01\n[surface]\ngamma_sv = 0.25\ngamma_sl = 0.25\n"
        ))
        .is_ok());
    }

    #[test]
    fn a_rigid_substrate_replaces_the_membrane() {
        let rigid = "kind = \"pendent\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n";
        let s = Scene::from_toml_str(rigid).unwrap();
        assert!(s.is_rigid() && s.membrane().is_none() && s.material().is_none());
        assert!(s.pretension().is_nan() && s.mechanical_pretension().is_nan());
        assert_eq!(s.parameter(Parameter::Pretension), None);
        assert_eq!(Scene::from_toml_str(&s.to_toml_string()).unwrap(), s);
        assert_eq!(s.effects(), vec!["drop_surface", "volume_constraint"]);
        let e = s.with_pretension(2.0).unwrap_err().to_string();
        assert!(
            e.contains("membrane.pretension = 2") && e.contains("rigid [substrate]"),
            "{e}"
        );
        // a rigid plane has no compression check: gamma_sv is the solid's
        let s = Scene::from_toml_str(&format!(
            "{rigid}[surface]\ngamma_sv = 3\nyoung_angle_deg = 150\n"
        ))
        .unwrap();
        assert_eq!(s.effects()[1], "substrate_surface");
        for (text, needles) in [
            (
                format!("{rigid}[membrane]\npretension = 1.5\n"),
                &["[membrane]", "[substrate]", "mutually exclusive"][..],
            ),
            (
                "kind = \"sessile\"\n[drop]\nvolume = 0.05\n".to_string(),
                &["membrane is missing", "[substrate] with rigid = true"],
            ),
            (
                rigid.replace("true", "false"),
                &["substrate.rigid = false", "rigid = true"],
            ),
            (
                rigid.replace("true", "1"),
                &["substrate.rigid = 1", "wrong type"],
            ),
            (
                rigid.replace("rigid = true", ""),
                &["substrate.rigid is missing"],
            ),
            (
                rigid.replace("rigid = true", "rigid = true\nstiff = 1"),
                &["substrate.stiff = 1", "not a known field"],
            ),
        ] {
            let e = err(&text);
            for n in needles {
                assert!(e.contains(n), "{text:?}: {n:?} not in {e}");
            }
        }
    }

    const NEEDLE: &str =
        "kind = \"pendent\"\n[drop]\nvolume = 180.0\n[substrate]\nneedle = true\n[gravity]\nomega2 = 0.0175\n";

    #[test]
    fn a_needle_scene_is_read_and_round_trips() {
        let s = Scene::from_toml_str(NEEDLE).unwrap();
        assert!(s.is_needle() && !s.is_rigid() && s.membrane().is_none());
        assert_eq!(s.pin(), Some(Pin::Rim));
        assert!(s.contact().is_none() && s.hysteresis().is_none());
        assert!(s.pretension().is_nan());
        assert_eq!(
            s.effects(),
            vec!["drop_surface", "gravity", "volume_constraint", "needle_rim"]
        );
        let text = s.to_toml_string();
        assert!(
            text.contains("needle = true") && !text.contains("rigid"),
            "{text}"
        );
        assert_eq!(Scene::from_toml_str(&text).unwrap(), s);
        assert_eq!(s.with_volume(100.0).unwrap().volume(), 100.0);
        // the needle's wettability (Gibbs' criterion at the rim) is optional
        let w = Scene::from_toml_str(&format!(
            "{NEEDLE}[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 60\n"
        ))
        .unwrap();
        assert_eq!(Scene::from_toml_str(&w.to_toml_string()).unwrap(), w);
        for (text, needles) in [
            (
                NEEDLE.replace("pendent", "sessile"),
                &["kind = \"sessile\"", "substrate.needle = true", "pendent"][..],
            ),
            (
                format!("{NEEDLE}[membrane]\npretension = 2\n"),
                &["membrane.pretension = 2", "needle", "only support"],
            ),
            (
                NEEDLE.replace("needle = true", "needle = true\nrigid = true"),
                &["substrate.rigid", "one support"],
            ),
            (
                format!("{NEEDLE}[contact]\nreceding_angle_deg = 30\n"),
                &["contact = (a table)", "rim"],
            ),
            (
                NEEDLE.replace("needle = true", "needle = false"),
                &["substrate.needle = false", "needle = true"],
            ),
            (
                NEEDLE.replace("needle = true", "needle = 1"),
                &["substrate.needle = 1", "wrong type"],
            ),
            (
                NEEDLE.replace("needle = true", "pointy = true"),
                &["substrate.pointy", "rigid, needle"],
            ),
        ] {
            let e = err(&text);
            for n in needles {
                assert!(e.contains(n), "{text:?}: {n:?} not in {e}");
            }
        }
    }

    #[test]
    fn a_pinned_contact_line_is_read_and_checked() {
        let text = format!(
            "{MR}[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[contact]\npinned = true\n\
             contact_reference = 0.35\nreceding_angle_deg = 55\nadvancing_angle_deg = 95\n"
        );
        let s = Scene::from_toml_str(&text).unwrap();
        assert_eq!(s.pin(), Some(Pin::Reference(0.35)));
        let h = s.hysteresis().unwrap();
        assert_eq!(h.receding_angle_deg, Some(55.0));
        assert!((h.cos_young - 75f64.to_radians().cos()).abs() < 1e-15);
        assert_eq!(s.effects().last().unwrap(), "pinned_contact_line");
        assert_eq!(Scene::from_toml_str(&s.to_toml_string()).unwrap(), s);
        assert_eq!(
            s.with_volume(0.1).unwrap().pin(),
            Some(Pin::Reference(0.35))
        );
        // a rigid plane is pinned by its contact radius
        let rigid = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n\
                     [contact]\npinned = true\ncontact_radius = 0.3\n";
        let r = Scene::from_toml_str(rigid).unwrap();
        assert_eq!(r.pin(), Some(Pin::Radius(0.3)));
        assert_eq!(Scene::from_toml_str(&r.to_toml_string()).unwrap(), r);
        // angles alone: a free line with hysteresis
        let free =
            Scene::from_toml_str(&format!("{MR}[contact]\nadvancing_angle_deg = 120\n")).unwrap();
        assert_eq!(free.pin(), None);
        assert_eq!(
            free.hysteresis().unwrap().receding_force(),
            f64::NEG_INFINITY
        );
        let base = format!("{MR}[contact]\npinned = true\n");
        for (extra, needles) in [
            (
                "contact_reference = 1.2\n",
                &[
                    "contact.contact_reference = 1.2",
                    "out of range",
                    "inside the clamp",
                ][..],
            ),
            (
                "contact_reference = 0\n",
                &["contact.contact_reference = 0", "0 < contact_reference < 1"],
            ),
            ("", &["contact.contact_reference is missing"]),
            (
                "contact_radius = 0.3\n",
                &[
                    "contact.contact_radius = 0.3",
                    "membrane",
                    "contact_reference",
                ],
            ),
            (
                "contact_reference = 0.3\nreceding_angle_deg = 100\nadvancing_angle_deg = 60\n",
                &[
                    "receding_angle_deg = 100 > contact.advancing_angle_deg = 60",
                    "receding_angle_deg <= advancing_angle_deg",
                ],
            ),
            (
                "contact_reference = 0.3\nreceding_angle_deg = 100\n",
                &[
                    "Young angle 90 deg",
                    "[100, 180]",
                    "receding <= Young <= advancing",
                ],
            ),
            (
                "contact_reference = 0.3\nadvancing_angle_deg = 180\n",
                &["contact.advancing_angle_deg = 180", "between 0 and 180"],
            ),
            (
                "contact_reference = 0.3\nslip = 1\n",
                &["contact.slip = 1", "not a known field"],
            ),
            (
                "contact_reference = \"x\"\n",
                &["contact.contact_reference = \"x\"", "wrong type"],
            ),
        ] {
            let e = err(&format!("{base}{extra}"));
            for n in needles {
                assert!(e.contains(n), "{extra:?}: {n:?} not in {e}");
            }
        }
        for (text, needle) in [
            (
                format!("{MR}[contact]\npinned = false\n"),
                "contact.pinned is missing",
            ),
            (
                format!("{MR}[contact]\ncontact_reference = 0.3\n"),
                "free contact line",
            ),
            (
                rigid.replace("contact_radius", "contact_reference"),
                "contact.contact_reference = 0.3 does not go with a rigid [substrate]",
            ),
            (
                rigid.replace("0.3", "1"),
                "contact.contact_radius = 1 is out of range",
            ),
        ] {
            let e = err(&text);
            assert!(e.contains(needle), "{needle:?} not in {e}");
        }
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
