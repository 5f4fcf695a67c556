//! `sweep.json`: everything needed to repeat a run (the scene as TOML,
//! what was varied, the settings, the exact command line) and what it
//! found (folds, failures, per-line summaries). `--rerun` reads it back.

use std::path::Path;

use elastocap_model::Scene;
use serde::{Deserialize, Serialize};

use super::line::{Fold, Line};
use super::line_part::{Failure, LinePart, LineSummary};
use super::spec::{check_pair, Shard, SweepError, Vary};

/// The `format` field of every sweep record.
pub const FORMAT: &str = "elastocap sweep 1";

/// What a sweep computes (with the scene, its identity: parts of one
/// sweep have equal plans).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// the path parameter
    pub inner: Vary,
    /// the lines' parameter (a grid), `None` for one path
    pub outer: Option<Vary>,
    /// the branch followed around folds
    pub through_folds: bool,
}

impl Plan {
    /// The outer values (one `None` line for a 1-D sweep).
    pub fn outer_values(&self) -> Vec<Option<f64>> {
        match &self.outer {
            Some(o) => o.values().into_iter().map(Some).collect(),
            None => vec![None],
        }
    }
}

/// How the run was done (not part of the sweep's identity, except the shard).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// worker threads
    pub threads: usize,
    /// this run's part of the grid's lines; `None`: every line
    pub shard: Option<Shard>,
    /// the element count of every solve
    pub elements: usize,
    /// the FE solver's settings, field by field (`elastocap_fe::Settings`;
    /// records older than this field's structure hold a text)
    pub solver: serde_json::Value,
}

/// Totals over the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// lines run
    pub lines: usize,
    /// points solved
    pub points: usize,
    /// points converged
    pub converged: usize,
    /// converged points that are not minima
    pub unstable: usize,
    /// points without a converged equilibrium
    pub failed: usize,
    /// wall time of the computation (a merge: the parts' sum)
    pub wall_s: f64,
}

/// The whole record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// [`FORMAT`]
    pub format: String,
    /// the command line, shell-quoted
    pub command: String,
    /// the command line, word by word
    pub argv: Vec<String>,
    /// the base scene as a scene file (the varied fields are set per point)
    pub scene: String,
    /// what was swept
    pub sweep: Plan,
    /// how it was run
    pub settings: RunSettings,
    /// each line's summary
    pub lines: Vec<LineSummary>,
    /// every fold found
    pub folds: Vec<Fold>,
    /// every failed point
    pub failures: Vec<Failure>,
    /// totals over the run
    pub summary: Summary,
    /// the part folders a merge joined
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parts: Option<Vec<String>>,
    /// `--json` only: the rows of sweep.csv as objects
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<serde_json::Value>>,
}

impl Record {
    /// The record of computed lines.
    pub fn new(
        argv: &[String],
        scene: &Scene,
        plan: &Plan,
        settings: RunSettings,
        lines: &[Line],
        wall_s: f64,
    ) -> Record {
        let mut r = Record {
            format: FORMAT.into(),
            command: shell_line(argv),
            argv: argv.to_vec(),
            scene: scene.to_toml_string(),
            sweep: plan.clone(),
            settings,
            lines: Vec::new(),
            folds: Vec::new(),
            failures: Vec::new(),
            summary: Summary {
                lines: 0,
                points: 0,
                converged: 0,
                unstable: 0,
                failed: 0,
                wall_s,
            },
            parts: None,
            points: None,
        };
        for l in lines {
            let part = LinePart::of(l);
            r.lines.push(part.summary);
            r.folds.extend(part.folds);
            r.failures.extend(part.failures);
        }
        r.total();
        r
    }

    /// Recount the summary from the lines (keeps `wall_s`).
    pub fn total(&mut self) {
        let s = &mut self.summary;
        s.lines = self.lines.len();
        s.points = self.lines.iter().map(|l| l.points).sum();
        s.converged = self.lines.iter().map(|l| l.converged).sum();
        s.unstable = self.lines.iter().map(|l| l.unstable).sum();
        s.failed = self.lines.iter().map(|l| l.failed).sum();
    }

    /// Read and check a record.
    pub fn read(path: &Path) -> Result<Record, SweepError> {
        let bad = |message: String| SweepError::Record {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        let r: Record =
            serde_json::from_str(&text).map_err(|e| bad(format!("not a sweep record ({e})")))?;
        if r.format != FORMAT {
            return Err(bad(format!("format {:?}; allowed: {FORMAT:?}", r.format)));
        }
        r.base_scene().map_err(|e| bad(format!("its scene: {e}")))?;
        r.sweep.inner.check()?;
        if let Some(o) = &r.sweep.outer {
            o.check()?;
            check_pair(&r.sweep.inner, o)?;
        }
        Ok(r)
    }

    /// The base scene.
    pub fn base_scene(&self) -> Result<Scene, elastocap_model::SceneError> {
        Scene::from_toml_str(&self.scene)
    }
}

/// The command line as one shell line (arguments quoted where needed).
pub fn shell_line(argv: &[String]) -> String {
    argv.iter()
        .map(|a| {
            let plain = !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_./:=,+-@%".contains(c));
            if plain {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The lines a run covers (its shard's, or all), in the order they are written.
pub(crate) fn jobs_lines(r: &Record) -> Vec<usize> {
    let n = r.sweep.outer.map_or(1, |o| o.count);
    (0..n)
        .filter(|i| r.settings.shard.is_none_or(|s| s.has(*i)))
        .collect()
}
