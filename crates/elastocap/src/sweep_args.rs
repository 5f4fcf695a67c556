//! The options of `elastocap sweep` as the command line parses them; the
//! sweep itself is `elastocap_app::sweep`.

use std::path::PathBuf;

/// The options of `elastocap sweep`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Args {
    /// scene file (TOML; the built-in default scene without it)
    pub scene: Option<PathBuf>,
    /// `FIELD=START:END:COUNT[:log]`: the varied scene field and its values (see the help text)
    #[arg(
        long,
        value_name = "FIELD=START:END:COUNT",
        help = "FIELD=START:END:COUNT[:log] (FIELD: drop.volume, membrane.pretension, \
                membrane.alpha0, surface.gamma_sv, surface.gamma_sl, surface.young_angle_deg, gravity.omega2); \
                twice for a grid: the path parameter first, then the lines' parameter"
    )]
    pub vary: Vec<String>,
    /// space the path parameter's values geometrically and step the path in ln
    #[arg(long)]
    pub log: bool,
    /// write sweep.csv and sweep.json into DIR (default sweep-out; with --json and no --out,
    /// only stdout)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// print sweep.json with every row to stdout
    #[arg(long)]
    pub json: bool,
    /// follow the branch around folds by pseudo-arclength (the far side is unstable)
    #[arg(long)]
    pub through_folds: bool,
    /// worker threads for the lines of a grid (default: the machine's cores)
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// run the K-th of N interleaved parts of a grid's lines (lines K, K+N, ...; 1-based)
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// draw each quantity against the path parameter into DIR
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// the figures' size, lettering, colours and formats (--format png by default;
    /// --plot-format is the old name of --format)
    #[command(flatten)]
    pub figure: crate::plot_args::PlotArgs,
    /// join the folders of the parts of a sharded grid (each holding sweep.csv and sweep.json)
    #[arg(long, value_name = "DIR", num_args = 1..)]
    pub merge: Vec<PathBuf>,
    /// repeat the sweep recorded in a sweep.json
    #[arg(long, value_name = "FILE")]
    pub rerun: Option<PathBuf>,
    /// continue the interrupted sweep in DIR (its --out folder) from the lines already written
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// a volume path with contact-angle hysteresis (stick-slide) in the order given, segments
    /// `drop.volume=A:B:N;B:C:M`; by the FE (docs/pinned.md)
    #[arg(long)]
    pub hysteresis: bool,
    /// total element count (overrides the scene's `[mesh] elements`)
    #[arg(
        long,
        help = "total element count (overrides the scene's [mesh] elements)",
        value_parser = crate::arg_values::element_count
    )]
    pub elements: Option<usize>,
}

impl From<&Args> for elastocap_app::sweep::Args {
    fn from(a: &Args) -> Self {
        elastocap_app::sweep::Args {
            scene: a.scene.clone(),
            vary: a.vary.clone(),
            log: a.log,
            out: a.out.clone(),
            json: a.json,
            through_folds: a.through_folds,
            threads: a.threads,
            shard: a.shard.clone(),
            plot: a.plot.clone(),
            figure: a.figure.options(),
            merge: a.merge.clone(),
            rerun: a.rerun.clone(),
            resume: a.resume.clone(),
            hysteresis: a.hysteresis,
            elements: a.elements,
        }
    }
}
