//! Sessile or pendent: on which side of its support the drop is.

use serde::{Deserialize, Serialize};

/// Sessile (drop on top, j = +1) or pendent (drop hanging below, j = -1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// The drop sits on top of its support (j = +1).
    Sessile,
    /// The drop hangs below its support (j = -1).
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
    /// The scene file's name: `"sessile"` or `"pendent"`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Sessile => "sessile",
            Kind::Pendent => "pendent",
        }
    }
}
