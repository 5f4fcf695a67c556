//! What a finished line leaves for `sweep.json` ([`LinePart`]: its
//! summary, its folds, its failed points), also one line of
//! `sweep.lines.jsonl` while a sweep runs.

use elastocap_fe::path::PathEnd;
use serde::{Deserialize, Serialize};

use super::line::{Fold, Line};

/// A line's summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineSummary {
    /// the line's index (0-based)
    pub line: usize,
    /// its outer value (`None` for a path)
    pub outer_value: Option<f64>,
    /// its points
    pub points: usize,
    /// its converged points
    pub converged: usize,
    /// its converged points that are not minima
    pub unstable: usize,
    /// its points without a converged equilibrium
    pub failed: usize,
    /// symbolic analyses of the line's solver: 1 when the whole line ran
    /// on one mesh layout
    pub symbolic_analyses: usize,
    /// `follow` calls (more than 1 when refused values split the line)
    pub follows: usize,
    /// wall time of the line (ms)
    pub wall_ms: f64,
    /// what the line did besides following
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// why the line's path stopped following its branch (typed; `end`:
    /// "complete", "fold", "stalled", "max_steps", "budget")
    #[serde(default = "complete")]
    pub end: PathEnd,
    /// the same in words (`null` when complete)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_message: Option<String>,
}

fn complete() -> PathEnd {
    PathEnd::Complete
}

/// A failed point and why, in words.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// the line it is on
    pub line: usize,
    /// its index in the line's path order
    pub point: usize,
    /// the path parameter's value
    pub value: f64,
    /// the line's outer value (`None` for a path)
    pub outer_value: Option<f64>,
    /// the point's status
    pub status: String,
    /// the typed reason's name (no equilibrium), or the refusal's
    pub reason: Option<String>,
    /// why, in one line
    pub message: String,
}

/// What a finished line leaves for `sweep.json` (also one line of
/// `sweep.lines.jsonl` while a sweep runs, which `--resume` reads back).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinePart {
    /// the line's summary
    pub summary: LineSummary,
    /// the folds it met
    pub folds: Vec<Fold>,
    /// its failed points
    pub failures: Vec<Failure>,
    /// wall time of the computation when this line was written, s (summed
    /// over the runs a resumed sweep took)
    pub elapsed_s: f64,
}

impl LinePart {
    /// The part of a computed line (`elapsed_s` 0: the writer sets it).
    pub fn of(l: &Line) -> LinePart {
        let converged = l.points.iter().filter(|p| p.converged()).count();
        let unstable = l
            .points
            .iter()
            .filter(|p| p.converged() && p.stable == Some(false))
            .count();
        LinePart {
            summary: LineSummary {
                line: l.line,
                outer_value: l.outer_value,
                points: l.points.len(),
                converged,
                unstable,
                failed: l.points.len() - converged,
                symbolic_analyses: l.symbolic_analyses,
                follows: l.follows,
                wall_ms: l.wall_ms,
                notes: l.notes.clone(),
                end: l.end.clone(),
                end_message: l.end_message.clone(),
            },
            folds: l.folds.clone(),
            failures: l
                .points
                .iter()
                .filter(|p| !p.converged())
                .map(|p| Failure {
                    line: p.line,
                    point: p.index,
                    value: p.inner,
                    outer_value: p.outer,
                    status: p.status.clone(),
                    reason: p.reason.map(String::from),
                    message: p.message.clone().unwrap_or_default(),
                })
                .collect(),
            elapsed_s: 0.0,
        }
    }
}
