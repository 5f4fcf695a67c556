//! The options of `elastocap sweep`, as the front-ends give them.

use std::path::PathBuf;

use crate::plot_args::PlotArgs;

/// Where a sweep writes when neither `--out` nor `--json` is given.
pub const DEFAULT_OUT: &str = "sweep-out";

/// The options of `elastocap sweep`.
#[derive(Debug, Clone, Default)]
pub struct Args {
    /// scene file (TOML; the built-in default scene without it)
    pub scene: Option<PathBuf>,
    /// `FIELD=START:END:COUNT[:log]`: the varied scene field and its values (see the help text)
    pub vary: Vec<String>,
    /// space the path parameter's values geometrically and step the path in ln
    pub log: bool,
    /// write sweep.csv and sweep.json into DIR (default sweep-out; with --json and no --out,
    /// only stdout)
    pub out: Option<PathBuf>,
    /// print sweep.json with every row to stdout
    pub json: bool,
    /// follow the branch around folds by pseudo-arclength (the far side is unstable)
    pub through_folds: bool,
    /// worker threads for the lines of a grid (default: the machine's cores)
    pub threads: Option<usize>,
    /// run the K-th of N interleaved parts of a grid's lines (lines K, K+N, ...; 1-based)
    pub shard: Option<String>,
    /// draw each quantity against the path parameter into DIR
    pub plot: Option<PathBuf>,
    /// the figures' size, lettering, colours and formats (--format png by default;
    /// --plot-format is the old name of --format)
    pub figure: PlotArgs,
    /// join the folders of the parts of a sharded grid (each holding sweep.csv and sweep.json)
    pub merge: Vec<PathBuf>,
    /// repeat the sweep recorded in a sweep.json
    pub rerun: Option<PathBuf>,
    /// continue the interrupted sweep in DIR (its --out folder) from the lines already written
    pub resume: Option<PathBuf>,
    /// a volume path with contact-angle hysteresis (stick-slide) in the order given, segments
    /// `drop.volume=A:B:N;B:C:M`; by the shooting (docs/pinned.md)
    pub hysteresis: bool,
    /// total element count (overrides the scene's `[mesh] elements`)
    pub elements: Option<usize>,
}
