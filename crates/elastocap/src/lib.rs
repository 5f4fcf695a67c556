//! The `elastocap` command line as a library: one module per command, each
//! over the library crates (the FE minimizer, the shooting cross-check,
//! the plots). `main.rs` only parses arguments.

pub mod compare;
pub mod family;
pub mod figures;
pub mod fit_image;
pub mod infer;
pub mod load;
pub mod log_sink;
pub mod output;
pub mod plot_args;
pub mod solve;
pub mod sweep;
pub mod verify_pinned;
pub mod work_precision;
