//! The `elastocap` command line: argument types (clap), progress bars, and
//! `fit-image`; every other command's logic is `elastocap_app`. `main.rs`
//! parses, calls and decides the exit code.

pub mod fit_image;
pub mod plot_args;
pub mod progress;
pub mod sweep_args;

/// Results are written through the application library's writer.
pub use elastocap_app::output;
