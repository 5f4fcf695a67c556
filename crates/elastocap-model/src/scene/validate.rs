//! The physical checks that turn the raw tables into a [`Scene`]: ranges,
//! one support, no compression, partial wetting, a pre-tension the
//! material reaches.

use crate::angle::cos_deg;
use crate::contact::Contact;
use crate::error::SceneError;
use crate::field::checked;
use crate::kind::Kind;
use crate::material::Material;

use super::budget::MeshSpec;
use super::limits::*;
use super::raw::{RawMembrane, RawScene, RawSurface};
use super::support::{Membrane, Support, Surface};
use super::validated::Scene;

impl Scene {
    /// The scene of the raw tables, every physical check passed.
    pub(super) fn from_raw(raw: RawScene) -> Result<Scene, SceneError> {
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
}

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
