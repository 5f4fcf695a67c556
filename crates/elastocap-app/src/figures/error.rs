//! What can stop `elastocap figures`: bad input (a scene file, an option),
//! a solve that cannot start, a figure point without an equilibrium, and
//! writing the output.

use std::path::PathBuf;

use elastocap_fe::SolveError;
use elastocap_model::SceneError;

/// Why the figures could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// A paper scene file is missing or invalid.
    #[error("{}: {source}", path.display())]
    Scene { path: PathBuf, source: SceneError },
    /// An option is out of range.
    #[error("{option} = {value} is out of range; allowed: {allowed}")]
    Option {
        option: &'static str,
        value: String,
        allowed: String,
    },
    /// A solve could not start.
    #[error("{figure}: {source}")]
    Solve {
        figure: &'static str,
        source: SolveError,
    },
    /// A point a figure cannot do without has no equilibrium.
    #[error("{figure}: no equilibrium at {at}: {why}")]
    Missing {
        figure: &'static str,
        at: String,
        why: String,
    },
    /// Writing an output file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Rendering a figure failed.
    #[error("cannot plot {}: {message}", path.display())]
    Plot { path: PathBuf, message: String },
}

impl FigureError {
    /// Bad input (exit code 2) rather than a failed computation (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, FigureError::Scene { .. } | FigureError::Option { .. })
    }
}
