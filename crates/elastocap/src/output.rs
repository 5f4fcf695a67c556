//! The command line's writer: stdout whose write errors are recorded (a
//! closed pipe, `... | head`, stays quiet; any other failed write is an
//! error line and exit 2, decided in `main`), the one-line error of a
//! failed command, and a command's [`Output`] or [`AppError`] shown and
//! turned into its exit code.

use std::io::Write;
use std::process::ExitCode;
use std::sync::Mutex;

use elastocap_app::output::{AppError, CommandResult, Output};

pub use elastocap_app::output::json;

/// Exit codes: 0 converged, 1 no equilibrium / not converged, 2 bad input,
/// 3 no verdict (`verify`).
pub const NO_EQUILIBRIUM: u8 = 1;
/// Bad input, or the results could not be written.
pub const BAD_INPUT: u8 = 2;
/// No verdict.
pub const INCONCLUSIVE: u8 = 3;

/// The first error writing stdout; later prints are skipped.
static WRITE_ERROR: Mutex<Option<(std::io::ErrorKind, String)>> = Mutex::new(None);

/// Print to stdout. A failed write (a closed pipe, a full disk) is
/// recorded, not an exit: later prints are skipped and `main` asks
/// [`write_error`] before it decides the exit code.
pub fn print(text: &str) {
    let mut failed = WRITE_ERROR.lock().unwrap_or_else(|e| e.into_inner());
    if failed.is_some() {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        *failed = Some((e.kind(), e.to_string()));
    }
}

/// The first error writing stdout, if any ([`print()`]): its kind and its
/// message.
pub fn write_error() -> Option<(std::io::ErrorKind, String)> {
    WRITE_ERROR
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .clone()
}

/// [`print()`] with a newline.
pub fn println(text: &str) {
    print(&format!("{text}\n"));
}

/// One line on stderr and the exit code `code`.
pub fn fail(code: u8, message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(code)
}

/// Show a command's output (its text on stdout, then why it did not
/// succeed on stderr) and give its exit code.
pub fn show_output(o: &Output) -> ExitCode {
    if !o.text.is_empty() {
        print(&o.text);
    }
    match &o.message {
        Some(m) => fail(o.exit.code(), m),
        None => ExitCode::from(o.exit.code()),
    }
}

/// Show an error (one line on stderr) and give its exit code.
pub fn show_error(e: &AppError) -> ExitCode {
    fail(e.exit().code(), e)
}

/// Show a command's result and give its exit code.
pub fn show(result: CommandResult) -> ExitCode {
    match result {
        Ok(o) => show_output(&o),
        Err(e) => show_error(&e),
    }
}
