//! The `elastocap` command line: argument types (clap), progress bars, the
//! writer of stdout and the log sink, and `fit-image`; every other
//! command's logic is `elastocap_app`. `main.rs` parses, calls, prints and
//! decides the exit code.

// The arguments' doc comments are clap's --help text, where `[units]`
// names a TOML table, not an intra-doc link.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod arg_values;
pub mod fit_image;
pub mod log_sink;
pub mod output;
pub mod plot_args;
pub mod progress;
pub mod sweep_args;
