//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while rendering a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The output format (a path's extension, or a name) is not `png`, `svg`
    /// or `pdf` (case-insensitive).
    #[error("unsupported figure format {0:?}: use png, svg or pdf")]
    UnknownExtension(String),

    /// Reading or writing a file failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file involved.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },

    /// There is nothing to draw: no panels, or a panel with neither a finite
    /// (and, on log axes, positive) data point nor an explicit range.
    #[error("nothing to plot: {0}")]
    EmptyData(String),

    /// The figure description is inconsistent (grid too small, zero size, an
    /// empty or non-finite explicit range, a stability mask of the wrong length, ...).
    #[error("invalid figure: {0}")]
    InvalidFigure(String),

    /// The SVG could not be rasterised or converted to PDF.
    #[error("drawing backend error: {0}")]
    Backend(String),

    /// PNG encoding or decoding failed.
    #[error("PNG error: {0}")]
    Png(String),

    /// The bundled font could not be loaded.
    #[error("font error: {0}")]
    Font(String),
}

impl PlotError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        PlotError::Io {
            path: path.into(),
            source,
        }
    }
}
