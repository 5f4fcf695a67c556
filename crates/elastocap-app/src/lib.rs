//! The application library of elastocap: the commands' logic over the
//! library crates (the FE minimizer, the shooting cross-check, the inverse
//! fits, the plots), shared by the two thin front-ends: the command line
//! (crates/elastocap: argument parsing, progress bars, the exit code) and
//! the Python module (crates/elastocap-py). No argument parser here.
//!
//! A command returns its [`output::Output`] (the text for stdout, its exit
//! class, the one line of why it did not succeed) or an
//! [`output::AppError`]; it prints nothing. The libraries' progress goes
//! through the `log` facade; each front-end installs its own sink.

#![warn(missing_docs)]

pub mod compare;
pub mod family;
pub mod figures;
pub mod fit_image;
pub mod infer;
pub mod load;
pub mod output;
pub mod plot_args;
pub mod solve;
pub mod sweep;
pub mod verify_pinned;
pub mod work_precision;
