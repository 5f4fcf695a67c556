//! The shared state of one run of the figures: the scenes, one solver,
//! the samples kept for the cold-solve checks and the pending
//! cross-checks; what one figure makes; a missed point as an error.

use elastocap_fe::Solver;
use elastocap_model::{Parameter, Report, Scene};
use elastocap_plot::Figure;

use super::crosscheck;
use super::curve::{self, Point, Traced};
use super::error::FigureError;
use super::labels;
use super::options::Options;
use super::scenes::PaperScenes;

/// A point of a figure's data: its scene (with the element count) and
/// report, to be checked against a cold solve.
#[derive(Debug, Clone)]
pub struct Sample {
    /// the figure it belongs to (`fig3`, ...)
    pub figure: &'static str,
    /// the curve's label
    pub curve: String,
    /// its scene, with the element count
    pub scene: Scene,
    /// the force-only family members of Fig 3 hold A here
    pub frozen_contact_reference: Option<f64>,
    /// its report
    pub report: Report,
}

/// What one figure made: images (file stem, figure, caption), key values, summary lines.
pub(crate) struct Made {
    pub(crate) name: &'static str,
    pub(crate) figures: Vec<(&'static str, Figure, String)>,
    pub(crate) values: serde_json::Value,
    pub(crate) summary: Vec<String>,
}

/// Shared state of one run: the scenes, one solver (its symbolic
/// factorizations reused across curves), the samples and pending checks.
pub(crate) struct Ctx {
    pub(crate) opts: Options,
    pub(crate) scenes: PaperScenes,
    pub(crate) solver: Solver,
    pub(crate) samples: Vec<Sample>,
    pub(crate) checks: Vec<crosscheck::Pending>,
}

impl Ctx {
    /// Follow `scene` through `values` of `p`, keeping every point as a sample.
    pub(crate) fn trace(
        &mut self,
        figure: &'static str,
        curve: &str,
        scene: &Scene,
        p: Parameter,
        values: &[f64],
        log: bool,
    ) -> Result<Traced, FigureError> {
        let t = curve::trace(&mut self.solver, scene, p, values, log)
            .map_err(|source| FigureError::Solve { figure, source })?;
        for pt in t.points() {
            self.samples.push(Sample {
                figure,
                curve: curve.to_string(),
                scene: pt.solution.scene().clone(),
                frozen_contact_reference: None,
                report: pt.report.clone(),
            });
        }
        Ok(t)
    }

    /// Compare `p` with the shooting solver at the end of the run.
    pub(crate) fn cross_check(&mut self, label: impl Into<String>, p: &Point) {
        if self.opts.cross_check {
            self.checks.push(crosscheck::Pending {
                label: label.into(),
                scene: p.solution.scene().clone(),
                fe: p.report.clone(),
            });
        }
    }
}

/// A missed point that a figure needs, as an error.
pub(crate) fn missing(figure: &'static str, t: &Traced, value: f64) -> FigureError {
    let why = t
        .missed()
        .find(|m| m.value == value)
        .map_or("not reached".to_string(), |m| match &m.reason {
            Some(r) => r.to_string(),
            None => m.status.clone(),
        });
    FigureError::Missing {
        figure,
        at: format!("{} = {}", t.parameter, labels::num(value)),
        why,
    }
}
