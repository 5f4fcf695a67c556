//! The `elastocap` command line: argument types (clap), progress bars, the
//! writer of stdout and the log sink, and `fit-image`; every other
//! command's logic is `elastocap_app`. `main.rs` parses, calls, prints and
//! decides the exit code.

pub mod fit_image;
pub mod log_sink;
pub mod output;
pub mod plot_args;
pub mod progress;
pub mod sweep_args;
