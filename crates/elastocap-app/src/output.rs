//! What a command gives its front-end: an [`Output`] (the text for stdout,
//! how the command ended, the one line that says why it did not succeed)
//! or an [`AppError`] (nothing to show but the error). The application
//! library prints nothing; the command line writes the text and decides
//! the exit code, the Python module raises its typed exceptions.

use std::path::PathBuf;

use elastocap_model::SceneError;

/// How a command ended: its exit class and code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// Converged (or, for `verify`, agree): exit 0.
    Success,
    /// No equilibrium, not converged, or a verdict against: exit 1.
    NoEquilibrium,
    /// Bad input, or a result that could not be written: exit 2.
    BadInput,
    /// No verdict (`verify`: a solver ran out of budget or failed, so there
    /// is nothing to compare): exit 3.
    Inconclusive,
}

impl Exit {
    /// The process exit code.
    pub fn code(self) -> u8 {
        match self {
            Exit::Success => 0,
            Exit::NoEquilibrium => 1,
            Exit::BadInput => 2,
            Exit::Inconclusive => 3,
        }
    }
}

/// What a command produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// The text for stdout (a table, Markdown or JSON), complete.
    pub text: String,
    /// How the command ended.
    pub exit: Exit,
    /// Why it did not succeed, in one line (the front-end writes
    /// `error: {message}` on stderr); `None` when the text says it (or it
    /// succeeded).
    pub message: Option<String>,
}

impl Output {
    /// A command that succeeded with `text`.
    pub fn success(text: impl Into<String>) -> Output {
        Output {
            text: text.into(),
            exit: Exit::Success,
            message: None,
        }
    }

    /// Nothing written yet; it succeeded so far.
    pub fn new() -> Output {
        Output::success(String::new())
    }

    /// Append `text`.
    pub fn push(&mut self, text: &str) {
        self.text.push_str(text);
    }

    /// Append `text` and a newline.
    pub fn line(&mut self, text: &str) {
        self.text.push_str(text);
        self.text.push('\n');
    }

    /// The text so far, ended as `exit` with `message` (a stderr line).
    pub fn ended(mut self, exit: Exit, message: impl std::fmt::Display) -> Output {
        self.exit = exit;
        self.message = Some(message.to_string());
        self
    }

    /// The text so far, then `error` (a file not written after the report
    /// was shown): ended as the error's exit class with its line.
    pub fn failed(self, error: AppError) -> Output {
        let exit = error.exit();
        self.ended(exit, error)
    }

    /// The text so far, ended as `exit` with no stderr line (the text says why).
    pub fn with_exit(mut self, exit: Exit) -> Output {
        self.exit = exit;
        self
    }
}

impl Default for Output {
    fn default() -> Output {
        Output::new()
    }
}

/// Why a command has nothing to show but an error: bad input names the
/// field, the value and what is allowed; a failed solve says why.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// A scene file (or its overrides) is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An option is out of range.
    #[error("{field} = {value} is out of range; allowed: {allowed}")]
    OutOfRange {
        /// the option (`--elements`, ...)
        field: String,
        /// its value as given
        value: String,
        /// what is allowed
        allowed: String,
    },
    /// An option does not parse, or an item of it is out of range.
    #[error("{field} = {value} is not valid; allowed: {allowed}")]
    Invalid {
        /// the option
        field: String,
        /// its value as given
        value: String,
        /// what is allowed
        allowed: String,
    },
    /// Any other bad input, said in one line (what to change included).
    #[error("{0}")]
    BadInput(String),
    /// A result file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// the file
        path: PathBuf,
        /// why
        source: std::io::Error,
    },
    /// A figure could not be drawn or written.
    #[error("cannot plot {}: {message}", path.display())]
    Plot {
        /// the figure file
        path: PathBuf,
        /// why
        message: String,
    },
    /// The measurements or the free parameters of a fit.
    #[error(transparent)]
    Infer(#[from] elastocap_infer::InferError),
    /// A sweep's options or files.
    #[error(transparent)]
    Sweep(#[from] crate::sweep::spec::SweepError),
    /// The paper's figures.
    #[error(transparent)]
    Figures(#[from] crate::figures::error::FigureError),
    /// A solve failed before it had a state to report (exit 1).
    #[error("{0}")]
    Failed(String),
    /// No verdict, and nothing to show (exit 3).
    #[error("{0}")]
    NoVerdict(String),
}

impl AppError {
    /// The exit class of the error.
    pub fn exit(&self) -> Exit {
        match self {
            AppError::Failed(_) => Exit::NoEquilibrium,
            AppError::NoVerdict(_) => Exit::Inconclusive,
            AppError::Figures(e) if !e.is_bad_input() => Exit::NoEquilibrium,
            _ => Exit::BadInput,
        }
    }
}

/// A command's result.
pub type CommandResult = Result<Output, AppError>;

/// A JSON value, pretty, with a trailing newline (serde_json writes
/// non-finite numbers as null).
pub fn json(v: &impl serde::Serialize) -> String {
    format!(
        "{}\n",
        serde_json::to_string_pretty(v).expect("results serialize")
    )
}
