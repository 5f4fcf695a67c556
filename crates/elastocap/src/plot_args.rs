//! The figure options every plotting command shares, as the command line
//! parses them; checked and applied by `elastocap_app::plot_args`.

use std::path::PathBuf;

use elastocap_app::plot_args::PlotSpec;
use elastocap_plot::Format;

/// The figure options of a command.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct PlotArgs {
    /// printed width of the figures, cm [default: 13.5, a journal's text width; 8.5 for a column]
    #[arg(long, value_name = "CM")]
    pub width_cm: Option<f64>,
    /// size of the lettering, points [default: 8]
    #[arg(long, value_name = "PT")]
    pub font_pt: Option<f64>,
    /// resolution of PNG files at the printed width, dots per inch [default: 600]
    #[arg(long, value_name = "DPI")]
    pub dpi: Option<f64>,
    /// draw curves in a colour-blind-safe palette (grey print by default)
    #[arg(long)]
    pub color: bool,
    /// figure formats: a comma-separated list of png, svg, pdf, or all (a --plot FILE
    /// takes its format from its extension; a --format naming another is refused)
    #[arg(long, alias = "plot-format", value_name = "LIST")]
    pub format: Option<String>,
}

impl PlotArgs {
    /// The options as the application library takes them.
    pub fn options(&self) -> elastocap_app::plot_args::PlotArgs {
        elastocap_app::plot_args::PlotArgs {
            width_cm: self.width_cm,
            font_pt: self.font_pt,
            dpi: self.dpi,
            color: self.color,
            format: self.format.clone(),
        }
    }

    /// The options for figures written into a folder (`--format`, or `default`).
    pub fn spec_for_dir(&self, default: &[Format]) -> Result<PlotSpec, String> {
        self.options().spec_for_dir(default)
    }

    /// The options for the figure files `paths` (the format of each from its extension).
    pub fn spec_for_files(&self, paths: &[PathBuf]) -> Result<PlotSpec, String> {
        self.options().spec_for_files(paths)
    }
}
