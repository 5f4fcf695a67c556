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
    Scene {
        /// the scene file
        path: PathBuf,
        /// why
        source: SceneError,
    },
    /// An option is out of range.
    #[error("{option} = {value} is out of range; allowed: {allowed}")]
    Option {
        /// the option
        option: &'static str,
        /// its value
        value: String,
        /// what is allowed
        allowed: String,
    },
    /// A solve could not start.
    #[error("{figure}: {source}")]
    Solve {
        /// the figure (`fig3`, ...)
        figure: &'static str,
        /// why
        source: SolveError,
    },
    /// A point a figure cannot do without has no equilibrium.
    #[error("{figure}: no equilibrium at {at}: {why}")]
    Missing {
        /// the figure (`fig3`, ...)
        figure: &'static str,
        /// the parameter's value
        at: String,
        /// why it has none
        why: String,
    },
    /// Writing an output file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// the file
        path: PathBuf,
        /// why
        source: std::io::Error,
    },
    /// Rendering a figure failed.
    #[error("cannot plot {}: {message}", path.display())]
    Plot {
        /// the figure file
        path: PathBuf,
        /// why
        message: String,
    },
}

impl FigureError {
    /// Bad input (exit code 2) rather than a failed computation (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, FigureError::Scene { .. } | FigureError::Option { .. })
    }
}
