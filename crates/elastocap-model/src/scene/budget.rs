//! The work a scene allows: its mesh (`[mesh]`) and the budget of one
//! solve (`[solver]`).

use std::time::Duration;

use serde::{Deserialize, Serialize};

/// The `[mesh]` table: the element count, or the accuracy to refine to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshSpec {
    /// total element count over drop + wet + dry membrane (default 400)
    pub elements: usize,
    /// refine until the estimated discretization error of every angle is
    /// below this (radians); `None`: solve at `elements` only
    pub tolerance: Option<f64>,
    /// the element count was given (`[mesh] elements`, `--elements`,
    /// [`crate::Scene::with_elements`]); false: the default, which a plain solve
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
