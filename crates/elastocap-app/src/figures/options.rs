//! What `elastocap figures` generates, and where: its options and their
//! checks.

use std::path::PathBuf;

use super::error::FigureError;
use super::scenes::default_dir;
use crate::plot_args::PlotSpec;

/// Points per curve of the command (the paper's curves are smooth at this density).
pub const DEFAULT_POINTS: usize = 60;
/// Allowed points per curve.
pub const POINTS_RANGE: (usize, usize) = (4, 400);

/// What to generate, and where.
#[derive(Debug, Clone)]
pub struct Options {
    /// output folder (figures and values.json)
    pub out: PathBuf,
    /// folder of the paper scene files
    pub scenes: PathBuf,
    /// size, lettering, colours and formats of the figures
    pub plot: PlotSpec,
    /// tensions of Figs 9(a) and 10(b) as T / T0 (the paper draws T)
    pub normalize: bool,
    /// elements of every solve
    pub elements: usize,
    /// points per curve: [`DEFAULT_POINTS`] for the command, fewer in tests
    pub points: usize,
    /// compare selected points with the shooting solver
    pub cross_check: bool,
}

impl Options {
    /// The command's defaults, writing to `out`.
    pub fn new(out: impl Into<PathBuf>) -> Options {
        Options {
            out: out.into(),
            scenes: default_dir(),
            plot: PlotSpec::default(),
            normalize: false,
            elements: elastocap_model::scene::DEFAULT_ELEMENTS,
            points: DEFAULT_POINTS,
            cross_check: true,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), FigureError> {
        use elastocap_model::scene::{MAX_ELEMENTS, MIN_ELEMENTS};
        if !(MIN_ELEMENTS..=MAX_ELEMENTS).contains(&self.elements) {
            return Err(FigureError::Option {
                option: "--elements",
                value: self.elements.to_string(),
                allowed: format!(
                    "a whole number of elements from {MIN_ELEMENTS} to {MAX_ELEMENTS}"
                ),
            });
        }
        if !(POINTS_RANGE.0..=POINTS_RANGE.1).contains(&self.points) {
            return Err(FigureError::Option {
                option: "points",
                value: self.points.to_string(),
                allowed: format!("{} to {} points per curve", POINTS_RANGE.0, POINTS_RANGE.1),
            });
        }
        Ok(())
    }
}
