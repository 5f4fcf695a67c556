//! The `[contact]` table: a pinned contact line and its hysteresis angles.
//!
//! ```toml
//! [contact]
//! pinned = true              # the line stays where it is:
//! contact_reference = 0.35   #   on a membrane: its radius A in the pre-stretched state
//! # contact_radius = 0.30    #   on a rigid plane: its radius a
//! receding_angle_deg = 55    # optional: receding <= Young <= advancing
//! advancing_angle_deg = 95
//! ```
//!
//! Without `pinned = true` the angles belong to a free line (a path with
//! hysteresis starts at the free equilibrium and pins there).

use serde::Serialize;

use crate::error::SceneError;
use crate::field::{checked, get_bool, get_f64, only_keys};
use crate::hysteresis::{Hysteresis, Pin};
use crate::quantity::Quantity;

/// The keys; a pin's position is named by its quantity.
const KEYS: [&str; 5] = [
    "pinned",
    Quantity::ContactReference.name(),
    Quantity::ContactRadius.name(),
    "receding_angle_deg",
    "advancing_angle_deg",
];
pub(crate) const ALLOWED_KEYS: &str =
    "pinned, contact_reference, contact_radius, receding_angle_deg, advancing_angle_deg";
const ALLOWED_PINNED: &str = "pinned = true (the line stays where it is; leave [contact] out \
                              for a free line)";
const ALLOWED_REFERENCE: &str =
    "a reference radius 0 < contact_reference < 1 (the line's radius A in the pre-stretched \
     state, inside the clamp at 1)";
const ALLOWED_RADIUS: &str =
    "a contact radius 0 < contact_radius < 1 (the plane ends at the clamp radius 1)";
const ALLOWED_ANGLE: &str = "an angle strictly between 0 and 180 degrees";

/// The `[contact]` table as the file gives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct RawContact {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pinned: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_reference: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_radius: Option<f64>,
    /// the receding contact angle theta_R in degrees (hysteresis)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub receding_angle_deg: Option<f64>,
    /// the advancing contact angle theta_A in degrees (hysteresis)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub advancing_angle_deg: Option<f64>,
}

impl RawContact {
    pub(crate) fn from_table(c: &toml::Table) -> Result<RawContact, SceneError> {
        only_keys(c, "contact.", &KEYS, ALLOWED_KEYS)?;
        Ok(RawContact {
            pinned: get_bool(c, "pinned", "contact.pinned", ALLOWED_PINNED)?,
            contact_reference: get_f64(
                c,
                Quantity::ContactReference.name(),
                "contact.contact_reference",
                ALLOWED_REFERENCE,
            )?,
            contact_radius: get_f64(
                c,
                Quantity::ContactRadius.name(),
                "contact.contact_radius",
                ALLOWED_RADIUS,
            )?,
            receding_angle_deg: get_f64(
                c,
                "receding_angle_deg",
                "contact.receding_angle_deg",
                ALLOWED_ANGLE,
            )?,
            advancing_angle_deg: get_f64(
                c,
                "advancing_angle_deg",
                "contact.advancing_angle_deg",
                ALLOWED_ANGLE,
            )?,
        })
    }
}

/// A validated `[contact]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// where the line is pinned (`None`: a free line with hysteresis angles)
    pub pin: Option<Pin>,
    /// the receding contact angle theta_R in degrees (hysteresis)
    pub receding_angle_deg: Option<f64>,
    /// the advancing contact angle theta_A in degrees (hysteresis)
    pub advancing_angle_deg: Option<f64>,
}

impl Contact {
    /// The force range of the line with Young's cos theta_Y.
    pub fn hysteresis(&self, cos_young: f64) -> Hysteresis {
        Hysteresis {
            receding_angle_deg: self.receding_angle_deg,
            advancing_angle_deg: self.advancing_angle_deg,
            cos_young,
        }
    }

    pub(crate) fn to_raw(self) -> RawContact {
        RawContact {
            pinned: self.pin.map(|_| true),
            contact_reference: match self.pin {
                Some(Pin::Reference(a)) => Some(a),
                _ => None,
            },
            contact_radius: match self.pin {
                Some(Pin::Radius(a)) => Some(a),
                _ => None,
            },
            receding_angle_deg: self.receding_angle_deg,
            advancing_angle_deg: self.advancing_angle_deg,
        }
    }

    /// The table's checks. `membrane`: the drop sits on a membrane (else a
    /// rigid plane); `young_deg`: the Young angle of the scene's surface
    /// energies (90 without `[surface]`).
    pub(crate) fn validated(
        raw: &RawContact,
        membrane: bool,
        young_deg: f64,
    ) -> Result<Contact, SceneError> {
        let angle = |field, v: Option<f64>| match v {
            None => Ok(None),
            Some(d) => checked(field, d, ALLOWED_ANGLE, |d| d > 0.0 && d < 180.0).map(Some),
        };
        let receding = angle("contact.receding_angle_deg", raw.receding_angle_deg)?;
        let advancing = angle("contact.advancing_angle_deg", raw.advancing_angle_deg)?;
        let pinned = raw.pinned == Some(true);
        // the radius that does not belong to this support
        let (own, other) = if membrane {
            (
                (raw.contact_reference, "contact.contact_reference"),
                (raw.contact_radius, "contact.contact_radius"),
            )
        } else {
            (
                (raw.contact_radius, "contact.contact_radius"),
                (raw.contact_reference, "contact.contact_reference"),
            )
        };
        if let Some(v) = other.0 {
            return Err(SceneError::Incompatible {
                field: other.1,
                value: crate::error::Num(v).to_string(),
                with: if membrane {
                    "a [membrane]"
                } else {
                    "a rigid [substrate]"
                },
                allowed: if membrane {
                    "on a membrane the line is pinned by contact_reference, its radius A in the \
                     pre-stretched state"
                } else {
                    "on a rigid plane the line is pinned by contact_radius, its radius a"
                },
            });
        }
        let pin = match (pinned, own.0) {
            (true, None) => {
                return Err(SceneError::Missing {
                    field: if membrane {
                        "contact.contact_reference"
                    } else {
                        "contact.contact_radius"
                    },
                    hint: if membrane {
                        "contact.pinned = true on a membrane needs contact_reference, the line's \
                         radius A in the pre-stretched state (0 < A < 1)"
                    } else {
                        "contact.pinned = true on a rigid plane needs contact_radius, the line's \
                         radius a (0 < a < 1)"
                    },
                })
            }
            (false, Some(v)) => {
                return Err(SceneError::Incompatible {
                    field: own.1,
                    value: crate::error::Num(v).to_string(),
                    with: "a free contact line (no contact.pinned = true)",
                    allowed: "a pinned line's radius: add pinned = true, or leave the radius out",
                })
            }
            (false, None) => None,
            (true, Some(v)) => {
                let allowed = if membrane {
                    ALLOWED_REFERENCE
                } else {
                    ALLOWED_RADIUS
                };
                let v = checked(own.1, v, allowed, |x| x > 0.0 && x < 1.0)?;
                Some(if membrane {
                    Pin::Reference(v)
                } else {
                    Pin::Radius(v)
                })
            }
        };
        if pin.is_none() && receding.is_none() && advancing.is_none() {
            return Err(SceneError::Missing {
                field: "contact.pinned",
                hint: "[contact] needs pinned = true (with the line's radius) or \
                       receding_angle_deg / advancing_angle_deg; leave [contact] out for a \
                       free line",
            });
        }
        if let (Some(r), Some(a)) = (receding, advancing) {
            if r > a {
                return Err(SceneError::HysteresisOrder {
                    receding: r,
                    advancing: a,
                });
            }
        }
        // receding <= Young <= advancing (a few ulps of the Young angle's
        // own arccos are not a violation)
        let eps = 1e-9;
        let below = receding.is_some_and(|r| young_deg < r - eps);
        let above = advancing.is_some_and(|a| young_deg > a + eps);
        if below || above {
            return Err(SceneError::YoungOutsideHysteresis {
                young: young_deg,
                receding: receding.unwrap_or(0.0),
                advancing: advancing.unwrap_or(180.0),
            });
        }
        Ok(Contact {
            pin,
            receding_angle_deg: receding,
            advancing_angle_deg: advancing,
        })
    }
}
