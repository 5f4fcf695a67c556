//! The application library of elastocap: the commands' logic over the
//! library crates (the FE minimizer, the shooting cross-check, the inverse
//! fits, the plots), shared by the two thin front-ends: the command line
//! (crates/elastocap: argument parsing, progress bars, the exit code) and
//! the Python module (crates/elastocap-py). No argument parser here.
//!
//! What a command prints goes through [`output`] (stdout and the one-line
//! error of a failed command); a write error is recorded there, never an
//! exit, and the front-end reports it.

pub mod compare;
pub mod family;
pub mod figures;
pub mod infer;
pub mod load;
pub mod log_sink;
pub mod output;
pub mod plot_args;
pub mod solve;
pub mod sweep;
pub mod verify_pinned;
pub mod work_precision;
