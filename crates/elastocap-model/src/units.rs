//! SI-unit scenes: the optional `[units]` table of a scene file, converted
//! exactly once into the nondimensional tables the solvers read, and the
//! scales that turn a nondimensional result back into SI.
//!
//! The scales are those of §2.2 (2.18), (2.21), (2.22) and (3.5): lengths by
//! the clamp radius r0, tensions and surface energies by the liquid–air
//! tension gamma, so
//!
//! | nondimensional | from SI |
//! | --- | --- |
//! | `gravity.omega2` | rho g r0^2 / gamma (2.21) |
//! | `drop.volume` | V / r0^3 (V in microlitres: 1 uL = 1e-9 m^3) |
//! | `membrane.pretension` | T0 / gamma, or alpha0 lambda0^2 + 2 gamma_sv (3.14) from mu, t0, lambda0 |
//! | `membrane.alpha0` | mu t0 / gamma (3.5b) |
//! | `surface.gamma_sv`, `surface.gamma_sl` | gamma_sv / gamma, gamma_sl / gamma (3.5c,d) |
//!
//! A needle scene (`[substrate] needle = true`) has the needle's outer
//! radius R = D / 2 as its length scale (`needle_diameter_m` = D in place
//! of `r0_m`), so omega2 = delta_rho g R^2 / gamma and V / R^3. With
//! `rho_ambient_kg_m3` (the surrounding phase: air, or another liquid)
//! the density in omega2 is the difference delta_rho = rho - rho_ambient.
//!
//! Each conversion is one multiplication or division by a scale computed
//! once ([`Units`]), and the way back uses the same scale, so SI -> nondim
//! -> SI is exact to one rounding (<= 1 ulp).

use serde::Serialize;

use crate::error::{Num, SceneError};
use crate::field::{checked, get_f64, get_str, only_keys};

/// The keys of `[units]`.
pub const UNIT_KEYS: [&str; 13] = [
    "r0_m",
    "needle_diameter_m",
    "rho_ambient_kg_m3",
    "gamma_n_m",
    "rho_kg_m3",
    "g_m_s2",
    "volume_ul",
    "pretension_n_m",
    "mu_pa",
    "t0_m",
    "lambda0",
    "gamma_sv_n_m",
    "gamma_sl_n_m",
];
const ALLOWED_UNITS: &str = "r0_m, needle_diameter_m, gamma_n_m, rho_kg_m3, rho_ambient_kg_m3, \
                             g_m_s2, volume_ul, pretension_n_m, mu_pa, t0_m, lambda0, \
                             gamma_sv_n_m, gamma_sl_n_m";
const ALLOWED_NEEDLE_D: &str =
    "a needle's outer diameter 0 < needle_diameter_m <= 1 (metres; its half is the length scale)";
const ALLOWED_RHO_AMBIENT: &str = "an ambient-phase density 0 <= rho_ambient_kg_m3 <= rho_kg_m3 \
                                   (kg/m^3; air 1.2; a drop lighter than its surroundings rises: \
                                   not modelled)";
const ALLOWED_R0: &str = "a clamp radius 0 < r0_m <= 1000 (metres)";
const ALLOWED_GAMMA: &str = "a liquid-air tension 0 < gamma_n_m <= 10 (N/m; water 0.072)";
const ALLOWED_RHO: &str =
    "a liquid density 0 <= rho_kg_m3 <= 1e5 (kg/m^3; water 997); leave it out for no gravity";
const ALLOWED_G: &str = "a gravitational acceleration 0 <= g_m_s2 <= 1000 (m/s^2; default 9.81)";
const ALLOWED_VOLUME_UL: &str = "a drop volume volume_ul > 0 (microlitres)";
const ALLOWED_PRETENSION_N_M: &str = "a membrane pre-tension pretension_n_m > 0 (N/m)";
const ALLOWED_MU: &str = "a shear modulus mu_pa > 0 (Pa)";
const ALLOWED_T0: &str = "an unstretched membrane thickness t0_m > 0 (metres)";
const ALLOWED_LAMBDA0: &str = "an isotropic pre-stretch lambda0 >= 1 (below 1 is compression)";
const ALLOWED_GAMMA_S: &str = "a solid surface energy >= 0 (N/m)";

/// Default of `units.g_m_s2`.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The SI scales of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Units {
    /// clamp radius r0 (m): the length scale
    pub r0_m: f64,
    /// liquid–air tension gamma [N/m]: the tension scale
    pub gamma_n_m: f64,
    /// liquid density [kg/m^3] (`None`: the scene's gravity is not from units)
    pub rho_kg_m3: Option<f64>,
    /// gravitational acceleration [m/s^2]
    pub g_m_s2: f64,
    /// microlitres per nondimensional volume unit: r0^3 / 1e-9 m^3
    volume_scale_ul: f64,
    /// the surrounding phase's density [kg/m^3] (`None`: 0, as air is taken)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_ambient_kg_m3: Option<f64>,
    /// the length scale `r0_m` is a needle's outer radius D / 2
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub needle: bool,
}

impl Units {
    /// Scales from r0 (m) and gamma (N/m) (and the liquid's rho, g).
    pub fn new(r0_m: f64, gamma_n_m: f64, rho_kg_m3: Option<f64>, g_m_s2: f64) -> Units {
        Units {
            r0_m,
            gamma_n_m,
            rho_kg_m3,
            g_m_s2,
            volume_scale_ul: r0_m * r0_m * r0_m * 1e9,
            rho_ambient_kg_m3: None,
            needle: false,
        }
    }

    /// These scales with the surrounding phase's density.
    pub fn with_ambient(self, rho_ambient_kg_m3: Option<f64>) -> Units {
        Units {
            rho_ambient_kg_m3,
            ..self
        }
    }

    /// These scales for a needle of outer diameter `2 r0_m`.
    pub fn for_needle(self, needle: bool) -> Units {
        Units { needle, ..self }
    }

    /// The density in omega^2: rho, less the ambient phase's when given.
    fn delta_rho(&self) -> Option<f64> {
        self.rho_kg_m3
            .map(|rho| self.rho_ambient_kg_m3.map_or(rho, |a| rho - a))
    }

    /// omega^2 = delta_rho g r0^2 / gamma (2.21), when the density is given.
    pub fn omega2(&self) -> Option<f64> {
        self.delta_rho()
            .map(|rho| rho * self.g_m_s2 * (self.r0_m * self.r0_m) / self.gamma_n_m)
    }
    /// The capillary length l_c = sqrt(gamma / (delta_rho g)) (m) (2.21).
    pub fn capillary_length_m(&self) -> Option<f64> {
        self.delta_rho()
            .map(|rho| (self.gamma_n_m / (rho * self.g_m_s2)).sqrt())
    }

    /// A volume in microlitres, nondimensional (V / r0^3).
    pub fn volume_from_ul(&self, v_ul: f64) -> f64 {
        v_ul / self.volume_scale_ul
    }
    /// A nondimensional volume in microlitres.
    pub fn volume_ul(&self, v: f64) -> f64 {
        v * self.volume_scale_ul
    }
    /// A tension or surface energy in N/m, nondimensional (by gamma).
    pub fn tension_from_n_m(&self, t: f64) -> f64 {
        t / self.gamma_n_m
    }
    /// A nondimensional tension or surface energy in N/m.
    pub fn tension_n_m(&self, t: f64) -> f64 {
        t * self.gamma_n_m
    }
    /// A nondimensional length in millimetres.
    pub fn length_mm(&self, x: f64) -> f64 {
        x * (self.r0_m * 1e3)
    }
    /// A length in millimetres, nondimensional.
    pub fn length_from_mm(&self, x_mm: f64) -> f64 {
        x_mm / (self.r0_m * 1e3)
    }
    /// A nondimensional pressure (by gamma / r0) in Pa.
    pub fn pressure_pa(&self, p: f64) -> f64 {
        p * (self.gamma_n_m / self.r0_m)
    }
    /// A nondimensional energy (by gamma r0^2) in J.
    pub fn energy_j(&self, e: f64) -> f64 {
        e * (self.gamma_n_m * self.r0_m * self.r0_m)
    }
    /// alpha0 = mu t0 / gamma (3.5b).
    pub fn alpha0(&self, mu_pa: f64, t0_m: f64) -> f64 {
        mu_pa * t0_m / self.gamma_n_m
    }
}

/// One converted field: the nondimensional field written, its value, and
/// where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Converted {
    /// the nondimensional field written, e.g. `drop.volume`
    pub field: &'static str,
    /// its value
    pub value: f64,
    /// the formula with the SI values, e.g. "rho g r0^2 / gamma"
    pub from: String,
    /// the formula alone, e.g. "V / r0^3"
    #[serde(skip)]
    pub formula: &'static str,
    /// the `[units]` fields the file wrote that this value comes from
    #[serde(skip)]
    pub sources: Vec<(&'static str, f64)>,
}

impl Converted {
    /// "units.volume_ul = 5 and units.r0_m = 1e-300".
    fn written(&self) -> String {
        let parts: Vec<String> = self
            .sources
            .iter()
            .map(|(f, v)| format!("{f} = {}", Num(*v)))
            .collect();
        match parts.as_slice() {
            [] => String::new(),
            [one] => one.clone(),
            [init @ .., last] => format!("{} and {last}", init.join(", ")),
        }
    }
    /// "units.volume_ul or units.r0_m".
    fn fields(&self) -> String {
        let f: Vec<&str> = self.sources.iter().map(|(f, _)| *f).collect();
        match f.as_slice() {
            [] => String::new(),
            [one] => one.to_string(),
            [init @ .., last] => format!("{} or {last}", init.join(", ")),
        }
    }
}

/// A validation error of the nondimensional scene told in the fields the
/// user wrote: where it names a field `[units]` derived, the `[units]`
/// fields and values it came from lead (a `drop.volume = inf` the file
/// never wrote is `units.volume_ul = 5 and units.r0_m = 1e-300 give ...`).
pub(crate) fn blame(conversion: Option<&Conversion>, e: SceneError) -> SceneError {
    let Some(c) = conversion else {
        return e;
    };
    let single = match &e {
        SceneError::NotFinite {
            field,
            value,
            allowed,
        } => Some((*field, *value, "not a finite number", *allowed)),
        SceneError::OutOfRange {
            field,
            value,
            allowed,
        } => Some((*field, *value, "out of range", *allowed)),
        _ => None,
    };
    if let Some((field, value, what, allowed)) = single {
        if let Some(k) = c.converted.iter().find(|k| k.field == field) {
            return SceneError::FromUnits {
                message: format!(
                    "{} give {field} = {} = {}, {what}; allowed: {allowed}; change {}",
                    k.written(),
                    k.formula,
                    Num(value),
                    k.fields()
                ),
                written: k.sources.clone(),
                inner: Box::new(e),
            };
        }
    }
    let text = e.to_string();
    let named: Vec<&Converted> = c
        .converted
        .iter()
        .filter(|k| text.contains(k.field))
        .collect();
    if named.is_empty() {
        return e;
    }
    let from: Vec<String> = named
        .iter()
        .map(|k| format!("{} = {} from {}", k.field, k.formula, k.written()))
        .collect();
    SceneError::FromUnits {
        message: format!("{text} ([units]: {})", from.join("; ")),
        written: named.iter().flat_map(|k| k.sources.clone()).collect(),
        inner: Box::new(e),
    }
}

/// What a `[units]` table did: its scales and each converted field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Conversion {
    /// the scales
    pub units: Units,
    /// every field written, in the order of the conversion
    pub converted: Vec<Converted>,
}

impl Conversion {
    /// The conversion of a scene file's text (`None`: no `[units]`). Errors
    /// as [`crate::Scene::from_toml_str`] gives them.
    pub fn from_toml_str(text: &str) -> Result<Option<Conversion>, SceneError> {
        let mut table: toml::Table = text
            .parse()
            .map_err(|e| crate::field::syntax_error(text, &e))?;
        apply(&mut table)
    }

    /// The short table `solve` prints.
    pub fn to_table(&self) -> String {
        let u = &self.units;
        let mut s = if u.needle {
            format!(
                "units: needle radius R = D / 2 = {} m, gamma = {} N/m",
                Num(u.r0_m),
                Num(u.gamma_n_m)
            )
        } else {
            format!(
                "units: r0 = {} m, gamma = {} N/m",
                Num(u.r0_m),
                Num(u.gamma_n_m)
            )
        };
        if let Some(rho) = u.rho_kg_m3 {
            s.push_str(&format!(
                ", rho = {} kg/m^3, g = {} m/s^2",
                Num(rho),
                Num(u.g_m_s2)
            ));
        }
        if let Some(a) = u.rho_ambient_kg_m3 {
            s.push_str(&format!(", rho_ambient = {} kg/m^3", Num(a)));
        }
        s.push('\n');
        for c in &self.converted {
            s.push_str(&format!(
                "  {:<20} = {:<16} = {}\n",
                c.field,
                Num(c.value),
                c.from
            ));
        }
        if let Some(l) = u.capillary_length_m() {
            s.push_str(&format!(
                "  capillary length l_c = sqrt(gamma / ({} g)) = {} mm\n",
                if u.rho_ambient_kg_m3.is_some() {
                    "delta_rho"
                } else {
                    "rho"
                },
                Num(l * 1e3)
            ));
        }
        s
    }
}

/// Put `value` at `table.key` unless the file already gives it there.
fn put(
    t: &mut toml::Table,
    table: &str,
    key: &str,
    field: &'static str,
    si_field: &'static str,
    si_value: f64,
    value: f64,
) -> Result<(), SceneError> {
    let sub = t
        .entry(table.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(sub) = sub else {
        return Err(crate::field::wrong_type(
            field_table(field),
            sub,
            "a table (the scene's own; [units] fills it)",
        ));
    };
    if let Some(v) = sub.get(key) {
        return Err(SceneError::Exclusive {
            first: si_field,
            first_value: si_value,
            second: field,
            second_value: v
                .as_float()
                .or(v.as_integer().map(|i| i as f64))
                .unwrap_or(f64::NAN),
        });
    }
    sub.insert(key.to_string(), toml::Value::Float(value));
    Ok(())
}

fn field_table(field: &'static str) -> &'static str {
    match field.split_once('.') {
        Some(("drop", _)) => "drop",
        Some(("membrane", _)) => "membrane",
        Some(("surface", _)) => "surface",
        _ => "gravity",
    }
}

/// A number the file already gives at `table.key` (0 when absent or not a number).
fn given(t: &toml::Table, table: &str, key: &str) -> f64 {
    t.get(table)
        .and_then(|s| s.as_table())
        .and_then(|s| s.get(key))
        .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
        .unwrap_or(0.0)
}

/// Take `[units]` out of a scene file's table and write the nondimensional
/// fields it gives (a field the file also gives is refused as exclusive).
pub(crate) fn apply(t: &mut toml::Table) -> Result<Option<Conversion>, SceneError> {
    let Some(raw) = t.remove("units") else {
        return Ok(None);
    };
    let toml::Value::Table(u) = &raw else {
        return Err(crate::field::wrong_type(
            "units",
            &raw,
            "a table [units] with r0_m and gamma_n_m",
        ));
    };
    only_keys(u, "units.", &UNIT_KEYS, ALLOWED_UNITS)?;
    let needle = t
        .get("substrate")
        .and_then(|s| s.as_table())
        .and_then(|s| s.get("needle"))
        .and_then(|v| v.as_bool())
        == Some(true);
    let s = Scales::read(u, needle)?;
    let units = Units::new(s.r0, s.gamma, s.rho, s.g)
        .with_ambient(s.ambient)
        .for_needle(needle);
    let mut converted = Vec::new();
    gravity(t, u, &s, &units, &mut converted)?;
    volume(t, u, &s, &units, &mut converted)?;
    surface_energies(t, u, &s, &units, &mut converted)?;
    let mu = get_f64(u, "mu_pa", "units.mu_pa", ALLOWED_MU)?;
    let t0 = get_f64(u, "t0_m", "units.t0_m", ALLOWED_T0)?;
    let lambda0 = get_f64(u, "lambda0", "units.lambda0", ALLOWED_LAMBDA0)?;
    pretension(t, u, (&s, &units), lambda0, &mut converted)?;
    membrane_modulus(t, (mu, t0, lambda0), (&s, &units), &mut converted)?;
    Ok(Some(Conversion { units, converted }))
}

/// The scales `[units]` gives: the length (a clamp radius, or a needle's
/// outer radius D / 2), the liquid-air tension, the densities and gravity.
struct Scales {
    /// a needle's scene (lengths by D / 2)
    needle: bool,
    /// the field that gives the length scale, and its value (r0 or D, m)
    length_field: &'static str,
    length_value: f64,
    /// the length scale, m
    r0: f64,
    /// the liquid-air tension, N/m
    gamma: f64,
    /// the drop's density, kg/m^3
    rho: Option<f64>,
    /// gravity, m/s^2 (the standard value unless given)
    g: f64,
    /// the ambient phase's density, kg/m^3
    ambient: Option<f64>,
}

impl Scales {
    /// Read and check the scales of `[units]` `u`.
    fn read(u: &toml::Table, needle: bool) -> Result<Scales, SceneError> {
        let (length_field, length_value) = length_scale(u, needle)?;
        let gamma = get_f64(u, "gamma_n_m", "units.gamma_n_m", ALLOWED_GAMMA)?.ok_or(
            SceneError::Missing {
                field: "units.gamma_n_m",
                hint: "allowed: the liquid-air tension in N/m, e.g. gamma_n_m = 0.072 (the \
                       tension scale)",
            },
        )?;
        let gamma = checked("units.gamma_n_m", gamma, ALLOWED_GAMMA, |x| {
            x > 0.0 && x <= 10.0
        })?;
        let rho = match get_f64(u, "rho_kg_m3", "units.rho_kg_m3", ALLOWED_RHO)? {
            None => None,
            Some(r) => Some(checked("units.rho_kg_m3", r, ALLOWED_RHO, |x| {
                (0.0..=1e5).contains(&x)
            })?),
        };
        let g = match get_f64(u, "g_m_s2", "units.g_m_s2", ALLOWED_G)? {
            None => STANDARD_GRAVITY,
            Some(g) => {
                if rho.is_none() {
                    return Err(SceneError::Missing {
                        field: "units.rho_kg_m3",
                        hint: "units.g_m_s2 is given without the liquid density: add rho_kg_m3 \
                               (kg/m^3) or leave g_m_s2 out",
                    });
                }
                checked("units.g_m_s2", g, ALLOWED_G, |x| (0.0..=1e3).contains(&x))?
            }
        };
        let ambient = ambient_density(u, rho)?;
        Ok(Scales {
            needle,
            length_field,
            length_value,
            r0: if needle {
                0.5 * length_value
            } else {
                length_value
            },
            gamma,
            rho,
            g,
            ambient,
        })
    }

    /// "R" for a needle's radius, "r0" for a clamp's.
    fn length_symbol(&self) -> &'static str {
        if self.needle {
            "R"
        } else {
            "r0"
        }
    }
}

/// The length scale's field and value: a needle's outer diameter D (the
/// scale is D / 2), or the clamp radius r0; the other one refused.
fn length_scale(u: &toml::Table, needle: bool) -> Result<(&'static str, f64), SceneError> {
    let diameter = || {
        get_f64(
            u,
            "needle_diameter_m",
            "units.needle_diameter_m",
            ALLOWED_NEEDLE_D,
        )
    };
    if needle {
        if let Some(r) = get_f64(u, "r0_m", "units.r0_m", ALLOWED_R0)? {
            return Err(SceneError::Incompatible {
                field: "units.r0_m",
                value: Num(r).to_string(),
                with: "substrate.needle = true",
                allowed: "a needle scene's length scale is its outer radius: give \
                          units.needle_diameter_m (its half is the scale) instead of r0_m",
            });
        }
        let d = diameter()?.ok_or(SceneError::Missing {
            field: "units.needle_diameter_m",
            hint: "allowed: the needle's outer diameter in metres, e.g. needle_diameter_m = \
                   0.00072 (its half is the length scale)",
        })?;
        let d = checked("units.needle_diameter_m", d, ALLOWED_NEEDLE_D, |x| {
            x > 0.0 && x <= 1.0
        })?;
        return Ok(("units.needle_diameter_m", d));
    }
    if let Some(d) = diameter()? {
        return Err(SceneError::Incompatible {
            field: "units.needle_diameter_m",
            value: Num(d).to_string(),
            with: "a scene without a needle",
            allowed: "a needle's diameter only with [substrate] needle = true; a clamp's \
                      radius is units.r0_m",
        });
    }
    let r0 = get_f64(u, "r0_m", "units.r0_m", ALLOWED_R0)?.ok_or(SceneError::Missing {
        field: "units.r0_m",
        hint: "allowed: the clamp radius in metres, e.g. r0_m = 0.005 (the length scale)",
    })?;
    Ok((
        "units.r0_m",
        checked("units.r0_m", r0, ALLOWED_R0, |x| x > 0.0 && x <= 1e3)?,
    ))
}

/// The ambient phase's density (it needs the drop's, and is at most it).
fn ambient_density(u: &toml::Table, rho: Option<f64>) -> Result<Option<f64>, SceneError> {
    let Some(a) = get_f64(
        u,
        "rho_ambient_kg_m3",
        "units.rho_ambient_kg_m3",
        ALLOWED_RHO_AMBIENT,
    )?
    else {
        return Ok(None);
    };
    let Some(rho) = rho else {
        return Err(SceneError::Missing {
            field: "units.rho_kg_m3",
            hint: "units.rho_ambient_kg_m3 is given without the drop's density: add \
                   rho_kg_m3 (kg/m^3) or leave rho_ambient_kg_m3 out",
        });
    };
    Ok(Some(checked(
        "units.rho_ambient_kg_m3",
        a,
        ALLOWED_RHO_AMBIENT,
        |x| (0.0..=rho).contains(&x),
    )?))
}

/// Keep how a nondimensional field was computed.
fn record(
    converted: &mut Vec<Converted>,
    field: &'static str,
    value: f64,
    formula: &'static str,
    sources: Vec<(&'static str, f64)>,
    from: String,
) {
    converted.push(Converted {
        field,
        value,
        from,
        formula,
        sources,
    });
}

/// `gravity.omega2` = delta_rho g r0^2 / gamma (2.21), when a density is given.
fn gravity(
    t: &mut toml::Table,
    u: &toml::Table,
    s: &Scales,
    units: &Units,
    converted: &mut Vec<Converted>,
) -> Result<(), SceneError> {
    let (Some(rho), Some(w)) = (s.rho, units.omega2()) else {
        return Ok(());
    };
    put(
        t,
        "gravity",
        "omega2",
        "gravity.omega2",
        "units.rho_kg_m3",
        rho,
        w,
    )?;
    let mut sources = vec![("units.rho_kg_m3", rho)];
    if let Some(a) = s.ambient {
        sources.push(("units.rho_ambient_kg_m3", a));
    }
    if u.contains_key("g_m_s2") {
        sources.push(("units.g_m_s2", s.g));
    }
    sources.extend([
        (s.length_field, s.length_value),
        ("units.gamma_n_m", s.gamma),
    ]);
    let (formula, from) = match (s.needle, s.ambient) {
        (false, None) => (
            "rho g r0^2 / gamma",
            format!(
                "rho g r0^2 / gamma = {} * {} * {}^2 / {}",
                Num(rho),
                Num(s.g),
                Num(s.r0),
                Num(s.gamma)
            ),
        ),
        (needle, a) => (
            if needle {
                "(rho - rho_ambient) g (D/2)^2 / gamma"
            } else {
                "(rho - rho_ambient) g r0^2 / gamma"
            },
            format!(
                "(rho - rho_ambient) g {}^2 / gamma = ({} - {}) * {} * {}^2 / {}",
                s.length_symbol(),
                Num(rho),
                Num(a.unwrap_or(0.0)),
                Num(s.g),
                Num(s.r0),
                Num(s.gamma)
            ),
        ),
    };
    record(converted, "gravity.omega2", w, formula, sources, from);
    Ok(())
}

/// `drop.volume` = V / r0^3 from `volume_ul`.
fn volume(
    t: &mut toml::Table,
    u: &toml::Table,
    s: &Scales,
    units: &Units,
    converted: &mut Vec<Converted>,
) -> Result<(), SceneError> {
    let Some(v) = get_f64(u, "volume_ul", "units.volume_ul", ALLOWED_VOLUME_UL)? else {
        return Ok(());
    };
    let v = checked("units.volume_ul", v, ALLOWED_VOLUME_UL, |x| x > 0.0)?;
    let nd = units.volume_from_ul(v);
    put(t, "drop", "volume", "drop.volume", "units.volume_ul", v, nd)?;
    record(
        converted,
        "drop.volume",
        nd,
        if s.needle { "V / (D/2)^3" } else { "V / r0^3" },
        vec![("units.volume_ul", v), (s.length_field, s.length_value)],
        format!(
            "V / {}^3 = {} uL / ({} m)^3",
            s.length_symbol(),
            Num(v),
            Num(s.r0)
        ),
    );
    Ok(())
}

/// `surface.gamma_sv`, `surface.gamma_sl` = the SI energies / gamma (3.5c,d).
fn surface_energies(
    t: &mut toml::Table,
    u: &toml::Table,
    s: &Scales,
    units: &Units,
    converted: &mut Vec<Converted>,
) -> Result<(), SceneError> {
    for (key, si_field, nd_key, nd_field) in [
        (
            "gamma_sv_n_m",
            "units.gamma_sv_n_m",
            "gamma_sv",
            "surface.gamma_sv",
        ),
        (
            "gamma_sl_n_m",
            "units.gamma_sl_n_m",
            "gamma_sl",
            "surface.gamma_sl",
        ),
    ] {
        if let Some(x) = get_f64(u, key, si_field, ALLOWED_GAMMA_S)? {
            let x = checked(si_field, x, ALLOWED_GAMMA_S, |x| x >= 0.0)?;
            let nd = units.tension_from_n_m(x);
            put(t, "surface", nd_key, nd_field, si_field, x, nd)?;
            record(
                converted,
                nd_field,
                nd,
                if nd_key == "gamma_sv" {
                    "gamma_sv / gamma"
                } else {
                    "gamma_sl / gamma"
                },
                vec![(si_field, x), ("units.gamma_n_m", s.gamma)],
                format!("{key} / gamma = {} / {}", Num(x), Num(s.gamma)),
            );
        }
    }
    Ok(())
}

/// `membrane.pretension` = T0 / gamma from `pretension_n_m` (not with
/// `lambda0`, which gives it by (3.14)).
fn pretension(
    t: &mut toml::Table,
    u: &toml::Table,
    (s, units): (&Scales, &Units),
    lambda0: Option<f64>,
    converted: &mut Vec<Converted>,
) -> Result<(), SceneError> {
    let Some(tp) = get_f64(
        u,
        "pretension_n_m",
        "units.pretension_n_m",
        ALLOWED_PRETENSION_N_M,
    )?
    else {
        return Ok(());
    };
    let tp = checked("units.pretension_n_m", tp, ALLOWED_PRETENSION_N_M, |x| {
        x > 0.0
    })?;
    if let Some(l) = lambda0 {
        return Err(SceneError::Exclusive {
            first: "units.pretension_n_m",
            first_value: tp,
            second: "units.lambda0",
            second_value: l,
        });
    }
    let nd = units.tension_from_n_m(tp);
    put(
        t,
        "membrane",
        "pretension",
        "membrane.pretension",
        "units.pretension_n_m",
        tp,
        nd,
    )?;
    record(
        converted,
        "membrane.pretension",
        nd,
        "T0 / gamma",
        vec![("units.pretension_n_m", tp), ("units.gamma_n_m", s.gamma)],
        format!("T0 / gamma = {} / {}", Num(tp), Num(s.gamma)),
    );
    Ok(())
}

/// `membrane.alpha0` = mu t0 / gamma (3.5b) from `mu_pa` and `t0_m`, and
/// with `lambda0` the pre-tension it gives (3.14).
fn membrane_modulus(
    t: &mut toml::Table,
    (mu, t0, lambda0): (Option<f64>, Option<f64>, Option<f64>),
    (s, units): (&Scales, &Units),
    converted: &mut Vec<Converted>,
) -> Result<(), SceneError> {
    let (mu, t0) = match (mu, t0) {
        (None, None) => {
            if lambda0.is_some() {
                return Err(SceneError::Missing {
                    field: "units.mu_pa",
                    hint: "units.lambda0 needs the membrane's shear modulus mu_pa and \
                           thickness t0_m (the pre-tension follows from (3.14))",
                });
            }
            return Ok(());
        }
        (Some(_), None) | (None, Some(_)) => {
            return Err(SceneError::Missing {
                field: if mu.is_none() {
                    "units.mu_pa"
                } else {
                    "units.t0_m"
                },
                hint: "give both the shear modulus mu_pa (Pa) and the unstretched thickness \
                       t0_m (m): alpha0 = mu t0 / gamma",
            })
        }
        (Some(mu), Some(t0)) => (mu, t0),
    };
    let mu = checked("units.mu_pa", mu, ALLOWED_MU, |x| x > 0.0)?;
    let t0 = checked("units.t0_m", t0, ALLOWED_T0, |x| x > 0.0)?;
    let alpha0 = units.alpha0(mu, t0);
    put(
        t,
        "membrane",
        "alpha0",
        "membrane.alpha0",
        "units.mu_pa",
        mu,
        alpha0,
    )?;
    record(
        converted,
        "membrane.alpha0",
        alpha0,
        "mu t0 / gamma",
        vec![
            ("units.mu_pa", mu),
            ("units.t0_m", t0),
            ("units.gamma_n_m", s.gamma),
        ],
        format!(
            "mu t0 / gamma = {} Pa * {} m / {}",
            Num(mu),
            Num(t0),
            Num(s.gamma)
        ),
    );
    match lambda0 {
        Some(l) => prestretch(t, (mu, t0, l, alpha0), s, converted),
        None => Ok(()),
    }
}

/// `membrane.pretension` from the pre-stretch `lambda0` of a membrane of
/// modulus `mu` and thickness `t0` (alpha0 = mu t0 / gamma), by material.
fn prestretch(
    t: &mut toml::Table,
    (mu, t0, l, alpha0): (f64, f64, f64, f64),
    s: &Scales,
    converted: &mut Vec<Converted>,
) -> Result<(), SceneError> {
    let l = checked("units.lambda0", l, ALLOWED_LAMBDA0, |x| x >= 1.0)?;
    let gsv = given(t, "surface", "gamma_sv");
    let material = t
        .get("membrane")
        .and_then(|m| m.as_table())
        .map(|m| get_str(m, "material", "membrane.material", ""))
        .transpose()?
        .flatten()
        .unwrap_or("i2")
        .to_string();
    let c1 = t
        .get("membrane")
        .and_then(|m| m.as_table())
        .and_then(|m| m.get("c1"))
        .and_then(|v| v.as_float());
    let nd = pretension_from_prestretch(&material, alpha0, c1, l, gsv)?;
    put(
        t,
        "membrane",
        "pretension",
        "membrane.pretension",
        "units.lambda0",
        l,
        nd,
    )?;
    let i2 = material == "i2";
    record(
        converted,
        "membrane.pretension",
        nd,
        if i2 {
            "alpha0 lambda0^2 + 2 gamma_sv (3.14)"
        } else {
            "alpha0 (1 - lambda0^-6)(c1 + (1 - c1) lambda0^2) + 2 gamma_sv"
        },
        vec![
            ("units.mu_pa", mu),
            ("units.t0_m", t0),
            ("units.lambda0", l),
            ("units.gamma_n_m", s.gamma),
        ],
        if i2 {
            format!(
                "alpha0 lambda0^2 + 2 gamma_sv (3.14) = {} * {}^2 + 2 * {}",
                Num(alpha0),
                Num(l),
                Num(gsv)
            )
        } else {
            format!(
                "alpha0 (1 - lambda0^-6)(c1 + (1 - c1) lambda0^2) + 2 gamma_sv, \
                 alpha0 = {}, lambda0 = {}, gamma_sv = {}",
                Num(alpha0),
                Num(l),
                Num(gsv)
            )
        },
    );
    Ok(())
}

/// The total pre-tension T0 of a flat membrane pre-stretched by lambda0,
/// by material: I2 (3.14), T0 = alpha0 lambda0^2 + 2 gamma_sv (ERRATA 6);
/// Mooney-Rivlin and neo-Hookean by the exact equibiaxial relation
/// T0 = alpha0 (1 - lambda0^-6)(c1 + (1 - c1) lambda0^2) + 2 gamma_sv.
fn pretension_from_prestretch(
    material: &str,
    alpha0: f64,
    c1: Option<f64>,
    lambda0: f64,
    gamma_sv: f64,
) -> Result<f64, SceneError> {
    let general =
        |c1: f64| alpha0 * crate::material::equibiaxial_tension(c1, lambda0) + 2.0 * gamma_sv;
    match material {
        "i2" => Ok(alpha0 * lambda0 * lambda0 + 2.0 * gamma_sv),
        "neo-hookean" => Ok(general(1.0)),
        // c1 is validated (0 <= c1 <= 1) with the rest of the membrane table
        "mooney-rivlin" => match c1 {
            Some(c1) => Ok(general(c1)),
            None => Err(SceneError::Missing {
                field: "membrane.c1",
                hint: "a Mooney-Rivlin membrane needs c1 in [0, 1] (3.1) for its \
                       pre-tension to follow from units.lambda0",
            }),
        },
        other => Err(crate::field::unknown_value(
            "membrane.material",
            other,
            "a material whose pre-tension follows from units.lambda0: \"i2\" (3.14), \
             \"mooney-rivlin\" or \"neo-hookean\"; otherwise give units.pretension_n_m",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    const WATER: &str = r#"kind = "sessile"
[units]
r0_m = 0.005
gamma_n_m = 0.072
rho_kg_m3 = 997
volume_ul = 5
pretension_n_m = 0.1
gamma_sv_n_m = 0.02
gamma_sl_n_m = 0.04
"#;

    /// |a - b| in units in the last place of b (the spacing of the floats
    /// just above |b|). Two roundings, x / s then * s, leave < 2 ulp, and the
    /// difference of two floats in one binade is whole ulps: <= 1.
    fn ulps(a: f64, b: f64) -> f64 {
        let b = b.abs();
        (a.abs() - b).abs() / (f64::from_bits(b.to_bits() + 1) - b)
    }

    #[test]
    fn conversion_matches_the_formulas() {
        let s = Scene::from_toml_str(WATER).unwrap();
        let w = 997.0 * 9.81 * 0.005f64.powi(2) / 0.072;
        assert!((s.gravity() - w).abs() <= 1e-15 * w);
        assert!((s.volume() - 5e-9 / 0.005f64.powi(3)).abs() < 1e-15);
        assert!((s.pretension() - 0.1 / 0.072).abs() < 1e-15);
        assert!((s.gamma_sv() - 0.02 / 0.072).abs() < 1e-15);
        assert!((s.gamma_sl() - 0.04 / 0.072).abs() < 1e-15);
        let c = Conversion::from_toml_str(WATER).unwrap().unwrap();
        assert_eq!(c.converted.len(), 5);
        assert!(c.to_table().contains("gravity.omega2"));
    }

    #[test]
    fn round_trip_si_nondim_si_within_one_ulp() {
        // a deterministic spread of magnitudes (no RNG in the model crate)
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let x = 1.0 + (i as f64 * 0.618_033_988_75).fract();
            let r0 = x * 10f64.powi(i % 7 - 5);
            let gamma = 0.01 + x * 0.07;
            let u = Units::new(r0, gamma, Some(1000.0), 9.81);
            let v_ul = x * 10f64.powi(i % 5 - 2);
            let t = x * 0.3;
            worst = worst
                .max(ulps(u.volume_ul(u.volume_from_ul(v_ul)), v_ul))
                .max(ulps(u.tension_n_m(u.tension_from_n_m(t)), t))
                .max(ulps(u.length_mm(u.length_from_mm(t)), t));
        }
        assert!(worst <= 1.0, "worst round trip {worst} ulp");
        // exact where the scales are powers of two
        let u = Units::new(0.5, 0.0625, None, 9.81);
        for x in [0.1, 0.3, 1.7, 123.456] {
            assert_eq!(u.tension_n_m(u.tension_from_n_m(x)), x);
            assert_eq!(u.length_mm(u.length_from_mm(x)), x);
        }
    }

    #[test]
    fn scene_round_trip_through_results() {
        let s = Scene::from_toml_str(WATER).unwrap();
        let u = Conversion::from_toml_str(WATER).unwrap().unwrap().units;
        assert!(ulps(u.volume_ul(s.volume()), 5.0) <= 1.0);
        assert!(ulps(u.tension_n_m(s.pretension()), 0.1) <= 1.0);
        assert!(ulps(u.tension_n_m(s.gamma_sv()), 0.02) <= 1.0);
        let rho = s.gravity() * u.gamma_n_m / (u.g_m_s2 * u.r0_m * u.r0_m);
        assert!(ulps(rho, 997.0) <= 4.0);
    }

    #[test]
    fn prestretch_gives_the_pretension_by_3_14() {
        let text = WATER.replace(
            "pretension_n_m = 0.1\n",
            "mu_pa = 3e5\nt0_m = 2e-5\nlambda0 = 1.2\n",
        );
        let s = Scene::from_toml_str(&text).unwrap();
        let alpha0 = 3e5 * 2e-5 / 0.072;
        assert!((s.material().unwrap().alpha0().unwrap() - alpha0).abs() < 1e-12 * alpha0);
        let t0 = alpha0 * 1.44 + 2.0 * 0.02 / 0.072;
        assert!((s.pretension() - t0).abs() < 1e-12 * t0);
    }

    #[test]
    fn prestretch_of_a_general_membrane_is_the_exact_equibiaxial_one() {
        for (material, lambda0) in [
            ("material = \"neo-hookean\"\n", 1.3),
            ("material = \"mooney-rivlin\"\nc1 = 0.3\n", 1.7),
        ] {
            let text = WATER.replace(
                "pretension_n_m = 0.1\n",
                &format!("mu_pa = 3e5\nt0_m = 2e-5\nlambda0 = {lambda0}\n"),
            ) + "[membrane]\n"
                + material;
            let s = Scene::from_toml_str(&text).unwrap();
            let t0m = s.pretension() - 2.0 * s.gamma_sv();
            let back = s.material().unwrap().pre_stretch(t0m).unwrap();
            assert!((back - lambda0).abs() < 1e-12, "{material}: {back}");
        }
        // Mooney-Rivlin without c1 names the field
        let text = WATER.replace(
            "pretension_n_m = 0.1\n",
            "mu_pa = 3e5\nt0_m = 2e-5\nlambda0 = 1.2\n",
        ) + "[membrane]\nmaterial = \"mooney-rivlin\"\n";
        let e = Scene::from_toml_str(&text).unwrap_err().to_string();
        assert!(e.contains("membrane.c1"), "{e}");
    }

    #[test]
    fn bad_units_are_typed_errors_naming_the_field() {
        let cases = [
            ("r0_m = 0.005", "r0_m = 0.005\nradius = 1", "units.radius"),
            ("r0_m = 0.005\n", "", "units.r0_m"),
            ("r0_m = 0.005", "r0_m = -1", "units.r0_m"),
            ("gamma_n_m = 0.072", "gamma_n_m = \"x\"", "units.gamma_n_m"),
            ("volume_ul = 5", "volume_ul = 0", "units.volume_ul"),
            (
                "pretension_n_m = 0.1",
                "pretension_n_m = 0.1\nlambda0 = 2",
                "exclusive",
            ),
            ("pretension_n_m = 0.1", "mu_pa = 1e5", "units.t0_m"),
            ("rho_kg_m3 = 997", "rho_kg_m3 = nan", "units.rho_kg_m3"),
            ("rho_kg_m3 = 997\n", "g_m_s2 = 9.8\n", "units.rho_kg_m3"),
        ];
        for (from, to, needle) in cases {
            let text = WATER.replace(from, to);
            let e = Scene::from_toml_str(&text).unwrap_err().to_string();
            assert!(e.to_lowercase().contains(needle), "{to}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
        // an SI value and its nondimensional field together
        let e = Scene::from_toml_str(&format!("{WATER}[drop]\nvolume = 0.04\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("units.volume_ul") && e.contains("drop.volume"),
            "{e}"
        );
    }

    /// A water drop from a 0.72 mm needle: R = D / 2 the length scale,
    /// omega2 = (rho - rho_ambient) g R^2 / gamma.
    const NEEDLE: &str = r#"kind = "pendent"
[substrate]
needle = true
[units]
needle_diameter_m = 0.00072
gamma_n_m = 0.072
rho_kg_m3 = 997
rho_ambient_kg_m3 = 1.2
volume_ul = 5
"#;

    #[test]
    fn a_needle_scene_is_scaled_by_the_needle_radius() {
        let s = Scene::from_toml_str(NEEDLE).unwrap();
        let r = 0.00036;
        let w = (997.0 - 1.2) * 9.81 * r * r / 0.072;
        assert!((s.gravity() - w).abs() <= 1e-15 * w, "{}", s.gravity());
        assert!((s.volume() - 5e-9 / r.powi(3)).abs() <= 1e-13 * s.volume());
        let c = Conversion::from_toml_str(NEEDLE).unwrap().unwrap();
        assert!(c.units.needle && c.units.r0_m == r);
        let table = c.to_table();
        assert!(
            table.contains("needle radius R = D / 2 = 0.00036 m"),
            "{table}"
        );
        assert!(
            table.contains("(rho - rho_ambient) g R^2 / gamma"),
            "{table}"
        );
        assert!(ulps(c.units.volume_ul(s.volume()), 5.0) <= 1.0);
        // Wo = delta_rho g V / (pi gamma D) = V omega2 / (2 pi)
        let wo_si = (997.0 - 1.2) * 9.81 * 5e-9 / (std::f64::consts::PI * 0.072 * 0.00072);
        let wo = s.volume() * s.gravity() / (2.0 * std::f64::consts::PI);
        assert!((wo - wo_si).abs() < 1e-13 * wo_si, "{wo} {wo_si}");
        // without a needle the JSON of the units is as before
        let plain = Conversion::from_toml_str(WATER).unwrap().unwrap();
        let v = serde_json::to_value(plain.units).unwrap();
        assert!(v.get("needle").is_none() && v.get("rho_ambient_kg_m3").is_none());
        for (from, to, needles) in [
            (
                "needle_diameter_m = 0.00072",
                "r0_m = 0.005",
                &[
                    "units.r0_m = 0.005",
                    "substrate.needle = true",
                    "needle_diameter_m",
                ][..],
            ),
            (
                "needle_diameter_m = 0.00072\n",
                "",
                &["units.needle_diameter_m is missing"],
            ),
            (
                "needle_diameter_m = 0.00072",
                "needle_diameter_m = -1",
                &["units.needle_diameter_m = -1", "out of range"],
            ),
            (
                "rho_ambient_kg_m3 = 1.2",
                "rho_ambient_kg_m3 = 1200",
                &[
                    "units.rho_ambient_kg_m3 = 1200",
                    "lighter than its surroundings",
                ],
            ),
            (
                "rho_kg_m3 = 997\n",
                "",
                &["units.rho_kg_m3 is missing", "rho_ambient_kg_m3"],
            ),
        ] {
            let text = NEEDLE.replace(from, to);
            let e = Scene::from_toml_str(&text).unwrap_err().to_string();
            for n in needles {
                assert!(e.contains(n), "{to}: {n:?} not in {e}");
            }
            assert!(!e.contains('\n'), "{e}");
        }
        let e = Scene::from_toml_str(&format!("{WATER}needle_diameter_m = 0.001\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("units.needle_diameter_m = 0.001") && e.contains("without a needle"),
            "{e}"
        );
    }

    #[test]
    fn a_derived_field_out_of_range_names_the_si_fields_written() {
        // r0^3 underflows: the volume the file never wrote would be inf
        let e = Scene::from_toml_str(&WATER.replace("r0_m = 0.005", "r0_m = 1e-300"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(
                "units.volume_ul = 5 and units.r0_m = 1e-300 give drop.volume = V / r0^3 = inf"
            ),
            "{e}"
        );
        assert!(e.contains("change units.volume_ul or units.r0_m"), "{e}");
        assert!(!e.contains('\n'), "{e}");
        // a pre-tension out of range by a tiny gamma
        let e = Scene::from_toml_str(&WATER.replace("gamma_n_m = 0.072", "gamma_n_m = 1e-300"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("units.gamma_n_m = 1e-300"), "{e}");
        // a cross-field refusal (compression) keeps its physics and says
        // where its numbers came from
        let text = WATER.replace("pretension_n_m = 0.1", "pretension_n_m = 0.03");
        let err = Scene::from_toml_str(&text).unwrap_err();
        let e = err.to_string();
        assert!(e.contains("compression"), "{e}");
        assert!(
            e.contains("membrane.pretension = T0 / gamma from units.pretension_n_m = 0.03"),
            "{e}"
        );
        assert!(e.contains("units.gamma_sv_n_m = 0.02"), "{e}");
        assert!(err.no_equilibrium().is_some());
        // a field the file wrote itself is named as before
        let e = Scene::from_toml_str(&format!("{WATER}[mesh]\nelements = 3\n"))
            .unwrap_err()
            .to_string();
        assert!(!e.contains("[units]"), "{e}");
    }
}
