//! Reading a scene file into its raw tables ([`RawScene`]).
//!
//! The file is parsed into a plain `toml::Table` and read field by field, so
//! that every error can name the full dotted path, the value and what is
//! allowed in one line (serde's messages carry neither the path nor a
//! single-line form).

use crate::contact::RawContact;
use crate::error::SceneError;
use crate::field::{get_bool, get_count, get_f64, get_str, get_table, only_keys, unknown_value};
use crate::kind::Kind;

use super::budget::Budget;
use super::limits::{
    ALLOWED_ALPHA0, ALLOWED_C1, ALLOWED_ELEMENTS, ALLOWED_GAMMA_SL, ALLOWED_GAMMA_SV,
    ALLOWED_ITERATIONS, ALLOWED_KIND, ALLOWED_MEMBRANE_KEYS, ALLOWED_NEEDLE, ALLOWED_OMEGA2,
    ALLOWED_PRETENSION, ALLOWED_RIGID, ALLOWED_TIME_LIMIT, ALLOWED_TOLERANCE, ALLOWED_TOP,
    ALLOWED_VOLUME, ALLOWED_WET_RATIO, ALLOWED_YOUNG, MISSING_SUPPORT,
};
use super::raw::{RawDrop, RawGravity, RawMembrane, RawMesh, RawScene, RawSubstrate, RawSurface};

impl RawScene {
    /// The raw tables of a scene file's TOML table (its `[units]` already
    /// converted): every key known, every value of its type.
    pub(super) fn from_table(t: &toml::Table) -> Result<RawScene, SceneError> {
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
        let kind = kind(t)?;
        let volume = drop_volume(t)?;
        let membrane = membrane(t)?;
        let substrate = substrate(t)?;
        let contact = contact(t)?;
        if membrane.is_none() && substrate.is_none() {
            return Err(MISSING_SUPPORT);
        }
        Ok(RawScene {
            kind,
            drop: RawDrop { volume },
            membrane,
            substrate,
            contact,
            surface: surface(t)?,
            gravity: gravity(t)?,
            mesh: mesh(t)?,
            solver: solver(t)?,
        })
    }
}

/// `kind`: sessile or pendent.
fn kind(t: &toml::Table) -> Result<Kind, SceneError> {
    Ok(match get_str(t, "kind", "kind", ALLOWED_KIND)? {
        None => {
            return Err(SceneError::Missing {
                field: "kind",
                hint: "allowed: kind = \"sessile\" or kind = \"pendent\"",
            })
        }
        Some("sessile") => Kind::Sessile,
        Some("pendent") => Kind::Pendent,
        Some(other) => return Err(unknown_value("kind", other, ALLOWED_KIND)),
    })
}

/// `[drop] volume`.
fn drop_volume(t: &toml::Table) -> Result<f64, SceneError> {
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
    Ok(volume)
}

/// `[membrane]`: the pre-tension, the material and its parameters.
fn membrane(t: &toml::Table) -> Result<Option<RawMembrane>, SceneError> {
    Ok(
        match get_table(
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
        },
    )
}

/// `[substrate]`: a rigid plane or a needle.
fn substrate(t: &toml::Table) -> Result<Option<RawSubstrate>, SceneError> {
    Ok(
        match get_table(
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
        },
    )
}

/// `[contact]`: a pinned line and its hysteresis angles.
fn contact(t: &toml::Table) -> Result<Option<RawContact>, SceneError> {
    Ok(
        match get_table(
            t,
            "contact",
            "contact",
            "a table [contact] with pinned = true and the line's radius",
        )? {
            None => None,
            Some(c) => Some(RawContact::from_table(c)?),
        },
    )
}

/// `[surface]`: the solid surface energies, or gamma_sv and a Young angle.
fn surface(t: &toml::Table) -> Result<Option<RawSurface>, SceneError> {
    Ok(
        match get_table(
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
        },
    )
}

/// `[gravity] omega2`.
fn gravity(t: &toml::Table) -> Result<Option<RawGravity>, SceneError> {
    Ok(
        match get_table(t, "gravity", "gravity", "a table [gravity] with omega2")? {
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
        },
    )
}

/// `[mesh]`: the element count and the angle tolerance.
fn mesh(t: &toml::Table) -> Result<Option<RawMesh>, SceneError> {
    Ok(
        match get_table(t, "mesh", "mesh", "a table [mesh] with elements = N")? {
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
        },
    )
}

/// `[solver]`: the iteration and time limits.
fn solver(t: &toml::Table) -> Result<Option<Budget>, SceneError> {
    Ok(
        match get_table(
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
        },
    )
}
