//! The measured file (`--measured FILE.toml`): one `[[experiment]]` per
//! drop (scene fields that override SCENE's, measurements `[value, sd]`,
//! optionally a measured profile) and the `[free]` unknowns. Unknown keys
//! are refused, and every error names the field, the value and what to
//! change.
//!
//! ```toml
//! [[experiment]]
//! volume = 0.05
//! pretension = 20.0
//! theta_d_deg = [74.2, 0.05]
//! [free]
//! "surface.gamma_sl" = [0.0, 1.5]
//! "surface.gamma_sv" = []
//! ```

use std::path::{Path, PathBuf};

use elastocap_model::error::Num;
use elastocap_model::units::Units;
use elastocap_model::{Kind, Parameter, Quantity};
use thiserror::Error;

/// A measured quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Observable {
    /// the drop's angle theta_d at the triple point (deg)
    ThetaD,
    /// the wet membrane's angle theta_wm (deg; < 0: a bulge)
    ThetaWm,
    /// the dry membrane's angle theta_dm (deg)
    ThetaDm,
    /// the contact radius a (by r0)
    ContactRadius,
    /// the apex's signed height above the clamp plane (by r0)
    ApexHeight,
    /// z of the membrane's centre (signed, z up; a sessile drop's sag is < 0)
    CentreDeflection,
}

impl Observable {
    /// every observable, in the file's order of keys
    pub const ALL: [Observable; 6] = [
        Observable::ThetaD,
        Observable::ThetaWm,
        Observable::ThetaDm,
        Observable::ContactRadius,
        Observable::ApexHeight,
        Observable::CentreDeflection,
    ];
    /// The key in the measured file (a report quantity's name).
    pub fn key(self) -> &'static str {
        self.report_quantity()
            .map_or("centre_deflection", Quantity::name)
    }
    /// The [`elastocap_model::Report`] quantity it is (`None`: read from
    /// the profile).
    pub fn report_quantity(self) -> Option<Quantity> {
        match self {
            Observable::ThetaD => Some(Quantity::ThetaD),
            Observable::ThetaWm => Some(Quantity::ThetaWm),
            Observable::ThetaDm => Some(Quantity::ThetaDm),
            Observable::ContactRadius => Some(Quantity::ContactRadius),
            Observable::ApexHeight => Some(Quantity::ApexHeight),
            Observable::CentreDeflection => None,
        }
    }
    /// The name of the report quantity it is ([`Observable::report_quantity`]).
    pub fn quantity(self) -> Option<&'static str> {
        self.report_quantity().map(Quantity::name)
    }
    /// Values a measurement may have.
    fn allowed(self) -> (&'static str, fn(f64) -> bool) {
        match self {
            Observable::ThetaD => ("0 < theta_d_deg < 180", |x| x > 0.0 && x < 180.0),
            Observable::ThetaWm | Observable::ThetaDm => {
                ("-180 < angle < 180 degrees", |x| x > -180.0 && x < 180.0)
            }
            Observable::ContactRadius => ("0 < contact_radius < 1 (by r0)", |x| x > 0.0 && x < 1.0),
            Observable::ApexHeight | Observable::CentreDeflection => {
                ("a height |z| < 100 (by r0)", |x| x.abs() < 100.0)
            }
        }
    }
}

/// One measurement with its standard deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// what was measured
    pub observable: Observable,
    /// the measured value (degrees for angles, r0 for lengths)
    pub value: f64,
    /// its standard deviation (same unit)
    pub sd: f64,
}

/// Which curve a measured profile point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfilePart {
    /// the drop's meridian (apex to triple point)
    Drop,
    /// the membrane (centre to triple point to clamp)
    Membrane,
}

/// One measured (r, z) point (scene units: by r0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// `None`: matched to the nearest of drop and membrane
    pub part: Option<ProfilePart>,
    /// radius (by r0)
    pub r: f64,
    /// height above the clamp plane (by r0)
    pub z: f64,
}

/// A measured side-view profile.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    /// the file the points were read from
    pub path: PathBuf,
    /// standard deviation of each point's position normal to the curve
    pub sd: f64,
    /// the points, in file order
    pub points: Vec<ProfilePoint>,
}

/// A scene field an experiment overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Override {
    /// a scene parameter set to a value (nondimensional)
    Parameter(Parameter, f64),
    /// sessile or pendent
    Kind(Kind),
    /// the mesh's element count
    Elements(usize),
}

/// One drop.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// 1-based, in file order
    pub number: usize,
    /// its `name`, if given
    pub name: Option<String>,
    /// the scene fields this drop sets
    pub overrides: Vec<Override>,
    /// its measured quantities
    pub measurements: Vec<Measurement>,
    /// its measured side-view profile, if any
    pub profile: Option<MeasuredProfile>,
}

/// An unknown as `[free]` gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpec {
    /// the scene field that is unknown
    pub parameter: Parameter,
    /// `Some(k)`: experiment k's own value (1-based); `None`: shared by all
    /// experiments (for `drop.volume`: one unknown per experiment)
    pub experiment: Option<usize>,
    /// bounds, nondimensional (converted from SI when `si`)
    pub lower: Option<f64>,
    /// upper bound, nondimensional
    pub upper: Option<f64>,
    /// given by its SI name (`"surface.gamma_sv_n_m"`, a scene with `[units]`)
    pub si: bool,
}

/// The measured file.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// the drops, in file order
    pub experiments: Vec<Experiment>,
    /// the `[free]` unknowns
    pub free: Vec<FreeSpec>,
}

/// Why a measured file is refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeasuredError {
    /// The file cannot be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// the file
        path: String,
        /// the operating system's reason
        message: String,
    },
    /// The file is not TOML.
    #[error("the measured file is not valid TOML: {message}")]
    Parse {
        /// the TOML parser's message
        message: String,
    },
    /// A field the file format does not have.
    #[error("{field} = {value} is not a known field; allowed here: {allowed}")]
    UnknownField {
        /// the field's path in the file (`experiment[1].volum`)
        field: String,
        /// its value as written
        value: String,
        /// the fields allowed there
        allowed: &'static str,
    },
    /// A field whose value has the wrong TOML type.
    #[error("{field} = {value} has the wrong type; allowed: {allowed}")]
    WrongType {
        /// the field's path in the file
        field: String,
        /// its value as written
        value: String,
        /// the type expected
        allowed: &'static str,
    },
    /// A number outside its range (or not finite).
    #[error("{field} = {} is out of range; allowed: {allowed}", Num(*value))]
    OutOfRange {
        /// the field's path in the file
        field: String,
        /// the value given
        value: f64,
        /// the range allowed
        allowed: &'static str,
    },
    /// A required field or table is absent.
    #[error("{field} is missing; {hint}")]
    Missing {
        /// the field's path in the file
        field: String,
        /// what to add
        hint: &'static str,
    },
    /// A field that is well-formed but cannot be used (with what to change).
    #[error("{field}: {message}")]
    Invalid {
        /// the field's path in the file
        field: String,
        /// why, and what to change
        message: String,
    },
    /// A line of a measured profile's file that cannot be read.
    #[error("{path}, line {line}: {message}")]
    Profile {
        /// the profile's file
        path: String,
        /// 1-based line number
        line: usize,
        /// what is wrong with it
        message: String,
    },
}

const ALLOWED_TOP: &str = "[[experiment]] (one per drop) and [free]";
const ALLOWED_EXPERIMENT: &str = "name, kind, volume, pretension, alpha0, gamma_sv, gamma_sl, \
     young_angle_deg, omega2, elements, theta_d_deg, theta_wm_deg, theta_dm_deg, \
     contact_radius, apex_height, centre_deflection, profile, profile_sd; with a scene's \
     [units] also volume_ul, pretension_n_m, mu_t0_n_m, gamma_sv_n_m, gamma_sl_n_m, contact_radius_mm, \
     apex_height_mm, centre_deflection_mm, profile_sd_mm";
const ALLOWED_FREE: &str = "drop.volume, membrane.pretension, membrane.alpha0 (non-I2 \
     materials), surface.gamma_sv, surface.gamma_sl, surface.young_angle_deg, gravity.omega2, each optionally with \
     [k] for experiment k's own value, = [] or [min, max]; with a scene's [units] the SI \
     names drop.volume_ul, membrane.pretension_n_m, membrane.mu_t0_n_m, surface.gamma_sv_n_m, \
     surface.gamma_sl_n_m with bounds in their units";
const ALLOWED_MEASUREMENT: &str = "[value, sd] with a finite value and sd > 0";
/// Largest measured profile read (points).
pub const MAX_PROFILE_POINTS: usize = 100_000;
/// Largest measured file read, in bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

fn show(v: &toml::Value) -> String {
    let s = v.to_string();
    let s: String = s.split_whitespace().collect::<Vec<_>>().join(" ");
    if s.chars().count() > 48 {
        format!("{}...", s.chars().take(48).collect::<String>())
    } else {
        s
    }
}

fn num(field: &str, v: &toml::Value, allowed: &'static str) -> Result<f64, MeasuredError> {
    let x = match v {
        toml::Value::Float(x) => *x,
        toml::Value::Integer(i) => *i as f64,
        _ => {
            return Err(MeasuredError::WrongType {
                field: field.to_string(),
                value: show(v),
                allowed,
            })
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(MeasuredError::OutOfRange {
            field: field.to_string(),
            value: x,
            allowed,
        })
    }
}

fn read_text(path: &Path) -> Result<String, MeasuredError> {
    use std::io::Read;
    let io = |m: String| MeasuredError::Io {
        path: path.display().to_string(),
        message: m,
    };
    let f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let mut bytes = Vec::new();
    f.take(MAX_FILE_BYTES * 8 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_FILE_BYTES * 8 {
        return Err(io(format!("larger than {} bytes", MAX_FILE_BYTES * 8)));
    }
    String::from_utf8(bytes).map_err(|_| io("not UTF-8 text".into()))
}

impl Measured {
    /// Read a measured file; a profile's path is relative to the file.
    pub fn from_file(path: &Path) -> Result<Measured, MeasuredError> {
        Measured::from_file_in(path, None)
    }

    /// Read a measured file for a scene with `[units]`: its SI keys
    /// (`contact_radius_mm`, `volume_ul`, a profile in mm, ...) are
    /// converted by the scene's scales.
    pub fn from_file_in(path: &Path, units: Option<&Units>) -> Result<Measured, MeasuredError> {
        let text = read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Measured::from_toml_str_in(&text, dir, units)
    }

    /// Parse a measured file's text; profile paths relative to `dir`.
    pub fn from_toml_str(text: &str, dir: &Path) -> Result<Measured, MeasuredError> {
        Measured::from_toml_str_in(text, dir, None)
    }

    /// Parse a measured file's text with the scene's SI scales (if any).
    pub fn from_toml_str_in(
        text: &str,
        dir: &Path,
        units: Option<&Units>,
    ) -> Result<Measured, MeasuredError> {
        parse(text, dir, units, false)
    }

    /// Read the measured file of a photograph fit (`fit-image --measured`):
    /// its `[free]` table as [`Measured::from_file_in`] reads it, and at most
    /// one `[[experiment]]` holding only scene overrides (the photograph is
    /// the measurement). Without `[[experiment]]` the scene is used as is.
    pub fn for_image(path: &Path, units: Option<&Units>) -> Result<Measured, MeasuredError> {
        let text = read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Measured::for_image_str(&text, dir, units)
    }

    /// [`Measured::for_image`] on a file's text.
    pub fn for_image_str(
        text: &str,
        dir: &Path,
        units: Option<&Units>,
    ) -> Result<Measured, MeasuredError> {
        parse(text, dir, units, true)
    }

    /// The number of measured values (profile points included).
    pub fn data_count(&self) -> usize {
        self.experiments
            .iter()
            .map(|e| e.measurements.len() + e.profile.as_ref().map_or(0, |p| p.points.len()))
            .sum()
    }
}

/// Parse a measured file; `image`: the photograph form (no measurements,
/// one experiment at most, none needed).
fn parse(
    text: &str,
    dir: &Path,
    units: Option<&Units>,
    image: bool,
) -> Result<Measured, MeasuredError> {
    {
        let t: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| MeasuredError::Parse {
                message: e.message().split_whitespace().collect::<Vec<_>>().join(" ")
                    + &e.span()
                        .map(|s| {
                            let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                            format!(" (line {line})")
                        })
                        .unwrap_or_default(),
            })?;
        if let Some((k, v)) = t
            .iter()
            .find(|(k, _)| k.as_str() != "experiment" && k.as_str() != "free")
        {
            return Err(MeasuredError::UnknownField {
                field: k.clone(),
                value: show(v),
                allowed: ALLOWED_TOP,
            });
        }
        let empty = toml::Value::Array(vec![toml::Value::Table(toml::Table::new())]);
        let experiments = match t.get("experiment") {
            None if image => match &empty {
                toml::Value::Array(a) => a,
                _ => unreachable!("an array"),
            },
            Some(toml::Value::Array(a)) if image && a.len() > 1 => {
                return Err(MeasuredError::Invalid {
                    field: "experiment".into(),
                    message: format!(
                        "{} [[experiment]] tables, but a photograph shows one drop; give one \
                         (its scene overrides) or none",
                        a.len()
                    ),
                })
            }
            None => {
                return Err(MeasuredError::Missing {
                    field: "experiment".into(),
                    hint: "add one [[experiment]] table per drop, with its measurements \
                           (e.g. theta_d_deg = [74.2, 0.05])",
                })
            }
            Some(toml::Value::Array(a)) if !a.is_empty() => a,
            Some(v) => {
                return Err(MeasuredError::WrongType {
                    field: "experiment".into(),
                    value: show(v),
                    allowed: "[[experiment]] tables, one per drop",
                })
            }
        };
        let experiments = experiments
            .iter()
            .enumerate()
            .map(|(i, e)| experiment(i + 1, e, dir, units, image))
            .collect::<Result<Vec<_>, _>>()?;
        let free = match t.get("free") {
            None => {
                return Err(MeasuredError::Missing {
                    field: "free".into(),
                    hint: "add a [free] table naming the unknowns, e.g. \
                           \"surface.gamma_sl\" = [] (physical bounds only)",
                })
            }
            Some(toml::Value::Table(f)) => free(f, experiments.len(), units)?,
            Some(v) => {
                return Err(MeasuredError::WrongType {
                    field: "free".into(),
                    value: show(v),
                    allowed: "a table [free] of \"dotted.name\" = [] or [min, max]",
                })
            }
        };
        Ok(Measured { experiments, free })
    }
}

/// The SI keys of an experiment: (key, nondimensional key, what it is).
#[derive(Clone, Copy)]
enum Si {
    /// a length measurement in mm
    Length(Observable),
    /// a scene field in its SI unit
    Field(Parameter),
    /// the profile's sd in mm
    ProfileSd,
}

fn si_key(k: &str) -> Option<Si> {
    Some(match k {
        "contact_radius_mm" => Si::Length(Observable::ContactRadius),
        "apex_height_mm" => Si::Length(Observable::ApexHeight),
        "centre_deflection_mm" => Si::Length(Observable::CentreDeflection),
        "volume_ul" => Si::Field(Parameter::Volume),
        "pretension_n_m" => Si::Field(Parameter::Pretension),
        "gamma_sv_n_m" => Si::Field(Parameter::GammaSv),
        "gamma_sl_n_m" => Si::Field(Parameter::GammaSl),
        // alpha0 gamma = mu t0 (3.5b)
        "mu_t0_n_m" => Si::Field(Parameter::Alpha0),
        "profile_sd_mm" => Si::ProfileSd,
        _ => return None,
    })
}

/// An SI key without a scene's `[units]`.
fn needs_units(field: String) -> MeasuredError {
    MeasuredError::Invalid {
        field,
        message: "an SI value needs a scene with a [units] table (r0_m, gamma_n_m); give the \
                  nondimensional key (without the unit suffix) or add [units] to the scene"
            .into(),
    }
}

fn experiment(
    number: usize,
    v: &toml::Value,
    dir: &Path,
    units: Option<&Units>,
    image: bool,
) -> Result<Experiment, MeasuredError> {
    let prefix = format!("experiment[{number}]");
    let toml::Value::Table(t) = v else {
        return Err(MeasuredError::WrongType {
            field: prefix,
            value: show(v),
            allowed: "a table [[experiment]]",
        });
    };
    let field = |k: &str| format!("{prefix}.{k}");
    let mut r = ExperimentReader {
        e: Experiment {
            number,
            name: None,
            overrides: Vec::new(),
            measurements: Vec::new(),
            profile: None,
        },
        profile_file: None,
        profile_sd: None,
    };
    for (k, v) in t {
        let f = field(k);
        if let Some(o) = Observable::ALL.iter().find(|o| o.key() == k) {
            r.e.measurements.push(measurement(&f, *o, v, 1.0)?);
        } else if let Some(si) = si_key(k) {
            let Some(u) = units else {
                return Err(needs_units(f));
            };
            r.si_entry(f, si, v, u)?;
        } else {
            r.entry(k, f, v)?;
        }
    }
    let mut e = r.finish(&field, dir, units)?;
    e.measurements.sort_by_key(|m| m.observable);
    if image {
        check_image_experiment(&e, &field)?;
        return Ok(e);
    }
    if e.measurements.is_empty() && e.profile.is_none() {
        return Err(MeasuredError::Missing {
            field: format!("{prefix}: measurements"),
            hint: "give at least one of theta_d_deg, theta_wm_deg, theta_dm_deg, \
                   contact_radius, apex_height, centre_deflection = [value, sd], or a profile",
        });
    }
    Ok(e)
}

/// An `[[experiment]]` table read so far.
struct ExperimentReader {
    e: Experiment,
    profile_file: Option<String>,
    profile_sd: Option<f64>,
}

impl ExperimentReader {
    /// The key `f` of an SI value (`u`: the scene's units).
    fn si_entry(
        &mut self,
        f: String,
        si: Si,
        v: &toml::Value,
        u: &Units,
    ) -> Result<(), MeasuredError> {
        // lengths by r0 (mm -> r0 units), tensions by gamma, volumes by r0^3
        let mm = u.length_from_mm(1.0);
        match si {
            Si::Length(o) => self.e.measurements.push(measurement(&f, o, v, mm)?),
            Si::Field(p) => {
                let x = num(&f, v, "a number (the scene field's value in SI)")?;
                let nd = match p {
                    Parameter::Volume => u.volume_from_ul(x),
                    _ => u.tension_from_n_m(x),
                };
                self.e.overrides.push(Override::Parameter(p, nd));
            }
            Si::ProfileSd => {
                let sd = num(&f, v, "a standard deviation > 0 of the profile points (mm)")?;
                if !(sd > 0.0) {
                    return Err(MeasuredError::OutOfRange {
                        field: f,
                        value: sd,
                        allowed: "a standard deviation > 0 of the profile points (mm)",
                    });
                }
                self.set_profile_sd(f, sd * mm)?;
            }
        }
        Ok(())
    }

    /// The profile's standard deviation, given once (by r0 or in mm).
    fn set_profile_sd(&mut self, f: String, sd: f64) -> Result<(), MeasuredError> {
        if self.profile_sd.replace(sd).is_some() {
            return Err(MeasuredError::Invalid {
                field: f,
                message: "profile_sd and profile_sd_mm are one number; give one".into(),
            });
        }
        Ok(())
    }

    /// A key `k` (field `f`) that is neither a measurement nor an SI value.
    fn entry(&mut self, k: &str, f: String, v: &toml::Value) -> Result<(), MeasuredError> {
        let e = &mut self.e;
        match k {
            "name" => match v {
                toml::Value::String(s) => e.name = Some(s.clone()),
                _ => {
                    return Err(MeasuredError::WrongType {
                        field: f,
                        value: show(v),
                        allowed: "a label string",
                    })
                }
            },
            "kind" => {
                let kind = match v.as_str() {
                    Some("sessile") => Kind::Sessile,
                    Some("pendent") => Kind::Pendent,
                    _ => {
                        return Err(MeasuredError::WrongType {
                            field: f,
                            value: show(v),
                            allowed: "\"sessile\" or \"pendent\"",
                        })
                    }
                };
                e.overrides.push(Override::Kind(kind));
            }
            "elements" => match v.as_integer() {
                Some(n) if (24..=1_000_000).contains(&n) => {
                    e.overrides.push(Override::Elements(n as usize))
                }
                _ => {
                    return Err(MeasuredError::WrongType {
                        field: f,
                        value: show(v),
                        allowed: "a whole number of elements from 24 to 1000000",
                    })
                }
            },
            "profile" => match v {
                toml::Value::String(s) => self.profile_file = Some(s.clone()),
                _ => {
                    return Err(MeasuredError::WrongType {
                        field: f,
                        value: show(v),
                        allowed: "a CSV file name (r, z columns, relative to the measured file)",
                    })
                }
            },
            "profile_sd" => {
                let sd = num(
                    &f,
                    v,
                    "a standard deviation > 0 of the profile points (by r0)",
                )?;
                if !(sd > 0.0) {
                    return Err(MeasuredError::OutOfRange {
                        field: f,
                        value: sd,
                        allowed: "a standard deviation > 0 of the profile points (by r0)",
                    });
                }
                self.set_profile_sd(f, sd)?;
            }
            other => {
                let p = Parameter::ALL
                    .into_iter()
                    .find(|p| p.field().split_once('.').map(|x| x.1) == Some(other));
                match p {
                    Some(p) => e.overrides.push(Override::Parameter(
                        p,
                        num(&f, v, "a number (the scene field's value, nondimensional)")?,
                    )),
                    None => {
                        return Err(MeasuredError::UnknownField {
                            field: f,
                            value: show(v),
                            allowed: ALLOWED_EXPERIMENT,
                        })
                    }
                }
            }
        }
        Ok(())
    }

    /// The experiment, its profile read (from `dir`) when a file and its
    /// standard deviation are both given.
    fn finish(
        self,
        field: &dyn Fn(&str) -> String,
        dir: &Path,
        units: Option<&Units>,
    ) -> Result<Experiment, MeasuredError> {
        let mut e = self.e;
        match (self.profile_file, self.profile_sd) {
            (None, None) => {}
            (Some(_), None) => {
                return Err(MeasuredError::Missing {
                    field: field("profile_sd"),
                    hint: "a measured profile needs the standard deviation of its points \
                           (by r0), e.g. profile_sd = 0.002",
                })
            }
            (None, Some(_)) => {
                return Err(MeasuredError::Missing {
                    field: field("profile"),
                    hint: "profile_sd is given without a profile = \"file.csv\"",
                })
            }
            (Some(file), Some(sd)) => {
                let path = dir.join(&file);
                e.profile = Some(MeasuredProfile {
                    points: read_profile(&path, units)?,
                    path,
                    sd,
                });
            }
        }
        Ok(e)
    }
}

/// fit-image's experiments hold no measurements and no profile (the
/// photograph is the measurement).
fn check_image_experiment(
    e: &Experiment,
    field: &dyn Fn(&str) -> String,
) -> Result<(), MeasuredError> {
    if let Some(m) = e.measurements.first() {
        return Err(MeasuredError::Invalid {
            field: field(m.observable.key()),
            message: "fit-image's measured file holds the unknowns ([free]) and scene \
                      overrides only: the photograph is the measurement; remove it (or fit \
                      it with `elastocap infer`)"
                .into(),
        });
    }
    if e.profile.is_some() {
        return Err(MeasuredError::Invalid {
            field: field("profile"),
            message: "fit-image's measured file takes no profile: the photograph's edges \
                      are the profile; remove it"
                .into(),
        });
    }
    Ok(())
}

/// A `[value, sd]` measurement, both multiplied by `scale` (an SI length
/// into r0 units; 1 otherwise) before the range check.
fn measurement(
    field: &str,
    o: Observable,
    v: &toml::Value,
    scale: f64,
) -> Result<Measurement, MeasuredError> {
    let wrong = || MeasuredError::WrongType {
        field: field.to_string(),
        value: show(v),
        allowed: ALLOWED_MEASUREMENT,
    };
    let toml::Value::Array(a) = v else {
        return Err(wrong());
    };
    if a.len() != 2 {
        return Err(wrong());
    }
    let value = num(field, &a[0], ALLOWED_MEASUREMENT)? * scale;
    let sd = num(&format!("{field} sd"), &a[1], ALLOWED_MEASUREMENT)? * scale;
    let (allowed, ok) = o.allowed();
    if !ok(value) {
        return Err(MeasuredError::OutOfRange {
            field: field.to_string(),
            value,
            allowed,
        });
    }
    if !(sd > 0.0) {
        return Err(MeasuredError::OutOfRange {
            field: format!("{field} sd"),
            value: sd,
            allowed: "a standard deviation > 0 (in the quantity's unit)",
        });
    }
    Ok(Measurement {
        observable: o,
        value,
        sd,
    })
}

/// A `[free]` key (field `f`): the parameter's name and the experiment
/// (1-based) of a `name[k]` key.
fn free_key<'k>(
    k: &'k str,
    f: &str,
    experiments: usize,
) -> Result<(&'k str, Option<usize>), MeasuredError> {
    Ok(match k.split_once('[') {
        None => (k, None),
        Some((n, rest)) => {
            let idx = rest
                .strip_suffix(']')
                .and_then(|s| s.parse::<usize>().ok())
                .filter(|&i| i >= 1 && i <= experiments);
            match idx {
                Some(i) => (n, Some(i)),
                None => {
                    return Err(MeasuredError::Invalid {
                        field: f.to_string(),
                        message: format!(
                            "[k] must name an experiment 1..={experiments} (in file order)"
                        ),
                    })
                }
            }
        }
    })
}

/// A `[free]` entry's bounds: `[]` (the physical bounds only) or `[min, max]`.
fn free_bounds(f: &str, v: &toml::Value) -> Result<(Option<f64>, Option<f64>), MeasuredError> {
    match v {
        toml::Value::Array(a) if a.is_empty() => Ok((None, None)),
        toml::Value::Array(a) if a.len() == 2 => {
            let lo = num(f, &a[0], "[min, max] with min < max")?;
            let hi = num(f, &a[1], "[min, max] with min < max")?;
            if !(lo < hi) {
                return Err(MeasuredError::Invalid {
                    field: f.to_string(),
                    message: format!(
                        "bounds [{}, {}] are empty; allowed: [min, max] with min < max, or [] \
                         for the physical bounds only",
                        Num(lo),
                        Num(hi)
                    ),
                });
            }
            Ok((Some(lo), Some(hi)))
        }
        _ => Err(MeasuredError::WrongType {
            field: f.to_string(),
            value: show(v),
            allowed: "[] (physical bounds only) or [min, max]",
        }),
    }
}

fn free(
    t: &toml::Table,
    experiments: usize,
    units: Option<&Units>,
) -> Result<Vec<FreeSpec>, MeasuredError> {
    let mut out: Vec<FreeSpec> = Vec::new();
    for (k, v) in t {
        let f = format!("free.\"{k}\"");
        let (name, experiment) = free_key(k, &f, experiments)?;
        // an SI name ("surface.gamma_sv_n_m"): bounds in its unit
        let si_parameter = crate::si::parameter(name);
        if si_parameter.is_some() && units.is_none() {
            return Err(needs_units(f));
        }
        let parameter: Parameter = match si_parameter {
            Some(p) => p,
            None => name.parse().map_err(|_| MeasuredError::UnknownField {
                field: f.clone(),
                value: show(v),
                allowed: ALLOWED_FREE,
            })?,
        };
        let mut bounds = free_bounds(&f, v)?;
        let si = si_parameter.is_some();
        if let (Some(u), true, Some(lo), Some(hi)) = (units, si, bounds.0, bounds.1) {
            bounds = (
                Some(crate::si::from_si(u, parameter, lo)),
                Some(crate::si::from_si(u, parameter, hi)),
            );
        }
        // with [units], dimensional bounds only in SI: a bare number would
        // be read by gamma (or r0^3), silently 14x off for water
        if let (Some(_), false, Some((si_name, unit)), Some(_)) =
            (units, si, crate::si::field(parameter), bounds.0)
        {
            let k_suffix = experiment.map_or(String::new(), |i| format!("[{i}]"));
            return Err(MeasuredError::Invalid {
                field: f,
                message: format!(
                    "the scene has [units], so bounds on {name} are given in SI: write \
                     \"{si_name}{k_suffix}\" = [min, max] in {unit} (or \"{name}{k_suffix}\" = [] \
                     for the physical bounds only)"
                ),
            });
        }
        if out.iter().any(|o| {
            o.parameter == parameter
                && (o.experiment.is_none() || experiment.is_none() || o.experiment == experiment)
        }) {
            return Err(MeasuredError::Invalid {
                field: f,
                message: format!(
                    "{name} is free twice (shared and per experiment); give either \"{name}\" \
                     or \"{name}[k]\" entries"
                ),
            });
        }
        out.push(FreeSpec {
            parameter,
            experiment,
            lower: bounds.0,
            upper: bounds.1,
            si,
        });
    }
    let has = |p: Parameter| out.iter().any(|o| o.parameter == p);
    if has(Parameter::GammaSl) && has(Parameter::YoungAngleDeg) {
        return Err(MeasuredError::Invalid {
            field: "free".into(),
            message: "surface.gamma_sl and surface.young_angle_deg are two names of one number \
                      (gamma_sl = gamma_sv - cos theta_Y, (6.1)); free only one of them"
                .into(),
        });
    }
    if out.is_empty() {
        return Err(MeasuredError::Missing {
            field: "free".into(),
            hint: "name at least one unknown, e.g. \"surface.gamma_sl\" = []",
        });
    }
    Ok(out)
}

/// A measured profile: CSV with a header naming columns `r` and `z` (by
/// r0; or `r_mm` and `z_mm` with a scene's `[units]`) and optionally `part`
/// (drop / membrane, or the solver's wet / dry).
pub fn read_profile(
    path: &Path,
    units: Option<&Units>,
) -> Result<Vec<ProfilePoint>, MeasuredError> {
    let text = read_text(path)?;
    let err = |line: usize, message: String| MeasuredError::Profile {
        path: path.display().to_string(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hl, header)) = lines.next() else {
        return Err(err(
            1,
            "empty; allowed: a header with columns r, z (and part)".into(),
        ));
    };
    let cols: Vec<&str> = header.split(',').map(|c| c.trim()).collect();
    let col = |name: &str| cols.iter().position(|c| c.eq_ignore_ascii_case(name));
    let (ir, iz, scale) = match (col("r"), col("z"), col("r_mm"), col("z_mm")) {
        (Some(ir), Some(iz), None, None) => (ir, iz, 1.0),
        (None, None, Some(ir), Some(iz)) => match units {
            Some(u) => (ir, iz, u.length_from_mm(1.0)),
            None => {
                return Err(err(
                    hl + 1,
                    "columns r_mm, z_mm need a scene with a [units] table (r0_m); give r, z \
                     by r0 or add [units] to the scene"
                        .into(),
                ))
            }
        },
        _ => {
            return Err(err(
                hl + 1,
                format!(
                    "header `{header}` lacks columns r and z; allowed: r,z or part,r,z (by r0), \
                     or r_mm,z_mm with a scene's [units]"
                ),
            ))
        }
    };
    let ip = col("part");
    let mut out = Vec::new();
    for (i, l) in lines {
        let f: Vec<&str> = l.split(',').map(|c| c.trim()).collect();
        let num = |j: usize, what: &str| -> Result<f64, MeasuredError> {
            f.get(j)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| err(i + 1, format!("{what} is not a finite number in `{l}`")))
        };
        let (r, z) = (num(ir, "r")? * scale, num(iz, "z")? * scale);
        if !(0.0..=1.0).contains(&r) {
            return Err(err(
                i + 1,
                format!("r = {r} outside 0 <= r <= 1 (by r0, the clamp radius)"),
            ));
        }
        let part = match ip.and_then(|j| f.get(j)) {
            None => None,
            Some(&"drop") => Some(ProfilePart::Drop),
            Some(&"membrane") | Some(&"wet") | Some(&"dry") => Some(ProfilePart::Membrane),
            Some(&"") => None,
            Some(other) => {
                return Err(err(
                    i + 1,
                    format!("part `{other}` is not drop, membrane, wet or dry"),
                ))
            }
        };
        out.push(ProfilePoint { part, r, z });
        if out.len() > MAX_PROFILE_POINTS {
            return Err(err(i + 1, format!("more than {MAX_PROFILE_POINTS} points")));
        }
    }
    if out.is_empty() {
        return Err(err(hl + 1, "no points after the header".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[[experiment]]
volume = 0.05
pretension = 20.0
theta_d_deg = [74.2, 0.05]
[[experiment]]
volume = 0.05
pretension = 1.5
theta_d_deg = [46.1, 0.05]
theta_wm_deg = [50.4, 0.05]
contact_radius = [0.321, 0.002]
[free]
"surface.gamma_sl" = [0.0, 1.5]
"surface.gamma_sv" = []
"#;

    fn err(text: &str) -> String {
        Measured::from_toml_str(text, Path::new("."))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn the_issue_format_parses() {
        let m = Measured::from_toml_str(GOOD, Path::new(".")).unwrap();
        assert_eq!(m.experiments.len(), 2);
        assert_eq!(m.experiments[1].measurements.len(), 3);
        assert_eq!(m.free.len(), 2);
        assert_eq!(m.data_count(), 4);
        let gsl = m
            .free
            .iter()
            .find(|f| f.parameter == Parameter::GammaSl)
            .unwrap();
        assert_eq!((gsl.lower, gsl.upper), (Some(0.0), Some(1.5)));
    }

    #[test]
    fn bad_files_name_the_field() {
        let cases = [
            (
                "theta_d_deg = [46.1, 0.05]",
                "theta_dd = [46.1, 0.05]",
                "experiment[2].theta_dd",
            ),
            (
                "theta_d_deg = [46.1, 0.05]",
                "theta_d_deg = [46.1, 0]",
                "experiment[2].theta_d_deg sd",
            ),
            (
                "theta_d_deg = [46.1, 0.05]",
                "theta_d_deg = 46.1",
                "experiment[2].theta_d_deg",
            ),
            (
                "theta_d_deg = [46.1, 0.05]",
                "theta_d_deg = [46.1, nan]",
                "experiment[2].theta_d_deg",
            ),
            (
                "\"surface.gamma_sv\" = []",
                "\"surface.gama_sv\" = []",
                "surface.gama_sv",
            ),
            (
                "\"surface.gamma_sv\" = []",
                "\"surface.gamma_sv\" = [1, 0]",
                "surface.gamma_sv",
            ),
            (
                "\"surface.gamma_sv\" = []",
                "\"surface.gamma_sv[3]\" = []",
                "surface.gamma_sv[3]",
            ),
            (
                "\"surface.gamma_sv\" = []",
                "\"surface.young_angle_deg\" = []",
                "two names",
            ),
            // (alpha0 is judged against the scene's material: tests/alpha0.rs)
            (
                "\"surface.gamma_sv\" = []",
                "\"surface.gamma_sv_n_m\" = []",
                "needs a scene with a [units] table",
            ),
            (
                "pretension = 1.5",
                "pretension = \"x\"",
                "experiment[2].pretension",
            ),
            ("[free]", "[fre]", "fre"),
        ];
        for (from, to, needle) in cases {
            let text = GOOD.replacen(from, to, 1);
            assert_ne!(text, GOOD, "{from}");
            let e = err(&text);
            assert!(e.contains(needle), "{to}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
        assert!(err("[free]\n\"surface.gamma_sv\" = []\n").contains("experiment"));
    }

    #[test]
    fn si_keys_are_converted_by_the_scene_units() {
        let u = Units::new(0.005, 0.072, Some(997.0), 9.81);
        let text = "[[experiment]]\nvolume_ul = 5\npretension_n_m = 0.08\n\
                    mu_t0_n_m = 0.036\ngamma_sv_n_m = 0.018\ncontact_radius_mm = [1.27, 0.005]\n\
                    apex_height_mm = [0.95, 0.01]\n[free]\n\"surface.gamma_sl\" = []\n";
        let m = Measured::from_toml_str_in(text, Path::new("."), Some(&u)).unwrap();
        let e = &m.experiments[0];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
        let over = |p: Parameter| {
            e.overrides
                .iter()
                .find_map(|o| match *o {
                    Override::Parameter(q, v) if q == p => Some(v),
                    _ => None,
                })
                .unwrap()
        };
        assert!(close(over(Parameter::Volume), 0.04));
        assert!(close(over(Parameter::Pretension), 0.08 / 0.072));
        assert!(close(over(Parameter::GammaSv), 0.25));
        assert!(close(over(Parameter::Alpha0), 0.5));
        let a = e
            .measurements
            .iter()
            .find(|m| m.observable == Observable::ContactRadius)
            .unwrap();
        assert!(close(a.value, 0.254) && close(a.sd, 0.001), "{a:?}");
        let h = e
            .measurements
            .iter()
            .find(|m| m.observable == Observable::ApexHeight)
            .unwrap();
        assert!(close(h.value, 0.19) && close(h.sd, 0.002), "{h:?}");
        // without [units] an SI key is refused, naming it
        let e = Measured::from_toml_str(
            "[[experiment]]\nvolume_ul = 5\ntheta_d_deg = [80, 0.1]\n[free]\n\
             \"surface.gamma_sl\" = []\n",
            Path::new("."),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("experiment[1].volume_ul") && e.contains("[units]"),
            "{e}"
        );
        // a profile in mm
        let dir =
            std::env::temp_dir().join(format!("elastocap-measured-si-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("p.csv"),
            "part,r_mm,z_mm\ndrop,0.5,1.0\nmembrane,4.0,-0.1\n",
        )
        .unwrap();
        let text = "[[experiment]]\nprofile = \"p.csv\"\nprofile_sd_mm = 0.01\n[free]\n\
                    \"surface.gamma_sl\" = []\n";
        let m = Measured::from_toml_str_in(text, &dir, Some(&u)).unwrap();
        let p = m.experiments[0].profile.as_ref().unwrap();
        assert!(close(p.sd, 0.002));
        assert!(close(p.points[0].r, 0.1) && close(p.points[0].z, 0.2));
        assert!(close(p.points[1].r, 0.8) && close(p.points[1].z, -0.02));
        let e = Measured::from_toml_str(text, &dir).unwrap_err().to_string();
        assert!(e.contains("profile_sd_mm"), "{e}");
        let e = Measured::from_toml_str(
            "[[experiment]]\nprofile = \"p.csv\"\nprofile_sd = 0.01\n[free]\n\
             \"surface.gamma_sl\" = []\n",
            &dir,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("r_mm, z_mm need a scene with a [units]"), "{e}");
    }

    #[test]
    fn the_photograph_form_takes_free_and_overrides_only() {
        let dir = Path::new(".");
        let m = Measured::for_image_str("[free]\n\"drop.volume\" = []\n", dir, None).unwrap();
        assert_eq!(m.experiments.len(), 1);
        assert!(m.experiments[0].overrides.is_empty());
        assert_eq!(m.free[0].parameter, Parameter::Volume);
        let m = Measured::for_image_str(
            "[[experiment]]\nvolume = 0.04\n[free]\n\"drop.volume\" = []\n",
            dir,
            None,
        )
        .unwrap();
        assert_eq!(
            m.experiments[0].overrides,
            vec![Override::Parameter(Parameter::Volume, 0.04)]
        );
        for (text, says) in [
            (
                "[[experiment]]\ntheta_d_deg = [70.0, 0.1]\n[free]\n\"drop.volume\" = []\n",
                "experiment[1].theta_d_deg",
            ),
            (
                "[[experiment]]\nvolume = 0.04\n[[experiment]]\nvolume = 0.05\n[free]\n\"drop.volume\" = []\n",
                "a photograph shows one drop",
            ),
            ("[[experiment]]\nvolume = 0.04\n", "free is missing"),
        ] {
            let e = Measured::for_image_str(text, dir, None).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        // the infer form still needs measurements
        assert!(Measured::from_toml_str("[free]\n\"drop.volume\" = []\n", dir).is_err());
    }
}
