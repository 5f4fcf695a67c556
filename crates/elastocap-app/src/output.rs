//! Writing results: stdout whose write errors are recorded for the
//! front-end (a closed pipe, `... | head`, stays quiet there),
//! JSON without NaN, and the one-line error of a failed command.

use std::io::Write;
use std::process::ExitCode;
use std::sync::Mutex;

/// Exit codes: 0 converged, 1 no equilibrium / not converged, 2 bad input,
/// 3 no verdict (`verify`: a solver ran out of budget or failed, so there
/// is nothing to compare).
pub const NO_EQUILIBRIUM: u8 = 1;
pub const BAD_INPUT: u8 = 2;
pub const INCONCLUSIVE: u8 = 3;

/// The first error writing stdout; later prints are skipped.
static WRITE_ERROR: Mutex<Option<(std::io::ErrorKind, String)>> = Mutex::new(None);

/// Print to stdout. A failed write (a closed pipe, a full disk) is
/// recorded, not an exit: later prints are skipped and the front-end asks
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

/// A JSON value, pretty, with a trailing newline (serde_json writes
/// non-finite numbers as null).
pub fn json(v: &impl serde::Serialize) -> String {
    format!(
        "{}\n",
        serde_json::to_string_pretty(v).expect("results serialize")
    )
}

/// One line on stderr and the exit code `code`.
pub fn fail(code: u8, message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(code)
}
