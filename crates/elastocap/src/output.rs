//! Writing results: stdout that survives a closed pipe (`... | head`),
//! JSON without NaN, and the one-line error of a failed command.

use std::io::Write;
use std::process::ExitCode;

/// Exit codes: 0 converged, 1 no equilibrium / not converged, 2 bad input,
/// 3 no verdict (`verify`: a solver ran out of budget or failed, so there
/// is nothing to compare).
pub const NO_EQUILIBRIUM: u8 = 1;
pub const BAD_INPUT: u8 = 2;
pub const INCONCLUSIVE: u8 = 3;

/// Print to stdout; a closed pipe ends the program quietly (exit 0), as
/// `head` expects, instead of a panic.
pub fn print(text: &str) {
    let mut out = std::io::stdout().lock();
    if out
        .write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .is_err()
    {
        std::process::exit(0);
    }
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
