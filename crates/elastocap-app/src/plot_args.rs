//! The figure options every plotting command shares (`--width-cm`,
//! `--font-pt`, `--dpi`, `--color`, `--format`; the command line parses
//! them into [`PlotArgs`]), checked with the plot's path before any solve,
//! and the one place figures are written.

use std::path::{Path, PathBuf};

use elastocap_plot::{
    Figure, Format, DEFAULT_DPI, DPI_RANGE, FONT_PT, FONT_PT_RANGE, TEXT_WIDTH_CM, WIDTH_CM_RANGE,
};

/// The figure options of a command.
#[derive(Debug, Clone, Default)]
pub struct PlotArgs {
    /// printed width of the figures, cm [default: 13.5, a journal's text width; 8.5 for a column]
    pub width_cm: Option<f64>,
    /// size of the lettering, points [default: 8]
    pub font_pt: Option<f64>,
    /// resolution of PNG files at the printed width, dots per inch [default: 600]
    pub dpi: Option<f64>,
    /// draw curves in a colour-blind-safe palette (grey print by default)
    pub color: bool,
    /// figure formats: a comma-separated list of png, svg, pdf, or all (a --plot FILE
    /// takes its format from its extension; a --format naming another is refused)
    pub format: Option<String>,
}

/// Checked figure options.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// figure width (cm)
    pub width_cm: f64,
    /// lettering size (pt)
    pub font_pt: f64,
    /// raster resolution (dots per inch)
    pub dpi: f64,
    /// in colour (grey otherwise)
    pub color: bool,
    /// the image formats written
    pub formats: Vec<Format>,
}

impl Default for PlotSpec {
    fn default() -> Self {
        PlotSpec {
            width_cm: TEXT_WIDTH_CM,
            font_pt: FONT_PT,
            dpi: DEFAULT_DPI,
            color: false,
            formats: vec![Format::Svg, Format::Png],
        }
    }
}

fn range(option: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<f64, String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "{option} = {v} is out of range; allowed: {lo} to {hi} {unit}"
        ))
    }
}

/// `text` as a list of formats, for `option`.
pub fn formats(option: &str, text: &str) -> Result<Vec<Format>, String> {
    Format::list(text).map_err(|_| {
        format!("{option} = {text:?} is not valid; allowed: a comma-separated list of png, svg, pdf, or all")
    })
}

/// A directory a command will write into: it exists, or its parent does.
pub fn check_dir(option: &str, dir: &Path) -> Result<(), String> {
    if dir.is_dir() {
        return Ok(());
    }
    if dir.exists() {
        return Err(format!("{option} {}: not a directory", dir.display()));
    }
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty());
    match parent {
        Some(p) if !p.is_dir() => Err(format!(
            "{option} {}: the folder {} does not exist",
            dir.display(),
            p.display()
        )),
        _ => Ok(()),
    }
}

/// A file a command will write: its folder exists, it is not a folder.
pub fn check_file(option: &str, path: &Path) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!("{option} {}: is a directory", path.display()));
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    match parent {
        Some(p) if !p.is_dir() => Err(format!(
            "{option} {}: the folder {} does not exist",
            path.display(),
            p.display()
        )),
        _ => Ok(()),
    }
}

impl PlotArgs {
    /// The options for figures written into a folder (`--format`, or `default`).
    pub fn spec_for_dir(&self, default: &[Format]) -> Result<PlotSpec, String> {
        self.spec(self.format.as_deref(), "--format", default)
    }

    /// The options with formats `format` (a list; `None`: `default`).
    fn spec(
        &self,
        format: Option<&str>,
        option: &str,
        default: &[Format],
    ) -> Result<PlotSpec, String> {
        Ok(PlotSpec {
            width_cm: range(
                "--width-cm",
                self.width_cm.unwrap_or(TEXT_WIDTH_CM),
                WIDTH_CM_RANGE,
                "cm",
            )?,
            font_pt: range(
                "--font-pt",
                self.font_pt.unwrap_or(FONT_PT),
                FONT_PT_RANGE,
                "pt",
            )?,
            dpi: range(
                "--dpi",
                self.dpi.unwrap_or(DEFAULT_DPI),
                DPI_RANGE,
                "dots per inch",
            )?,
            color: self.color,
            formats: match format {
                Some(f) => formats(option, f)?,
                None => default.to_vec(),
            },
        })
    }

    /// The options for the figure files `paths` (the format of each from
    /// its extension); a `--format` that names another format is refused.
    pub fn spec_for_files(&self, paths: &[PathBuf]) -> Result<PlotSpec, String> {
        let mut spec = self.spec(None, "--format", &[])?;
        let wanted = self
            .format
            .as_deref()
            .map(|f| formats("--format", f))
            .transpose()?;
        for p in paths {
            let f = Format::from_path(p).map_err(|_| {
                format!(
                    "--plot {}: the extension names no figure format; allowed: .png, .svg, .pdf",
                    p.display()
                )
            })?;
            if let Some(w) = &wanted {
                if !w.contains(&f) {
                    return Err(format!(
                        "--plot {} is {} but --format asks for {}: give one of them, or a file ending in .{}",
                        p.display(),
                        f.extension(),
                        w.iter().map(|x| x.extension()).collect::<Vec<_>>().join(","),
                        w[0].extension()
                    ));
                }
            }
            check_file("--plot", p)?;
            if !spec.formats.contains(&f) {
                spec.formats.push(f);
            }
        }
        if self.dpi.is_some() && !spec.formats.contains(&Format::Png) && !paths.is_empty() {
            return Err("--dpi sets the resolution of PNG files; no --plot file is a .png".into());
        }
        Ok(spec)
    }
}

impl PlotSpec {
    /// The figure at these options' size, font and colours.
    pub fn apply(&self, fig: &mut Figure) {
        fig.width_cm = self.width_cm;
        fig.font_pt = self.font_pt;
        fig.color = self.color;
    }

    /// Writes `fig` to `path` in `format`.
    pub fn write(&self, fig: &Figure, path: &Path, format: Format) -> Result<(), String> {
        let mut fig = fig.clone();
        self.apply(&mut fig);
        elastocap_plot::render_as(&fig, path, format, self.dpi).map_err(|e| e.to_string())
    }

    /// Writes `fig` as `dir/stem.EXT` for every format; returns the files.
    pub fn write_all(
        &self,
        fig: &Figure,
        dir: &Path,
        stem: &str,
    ) -> Result<Vec<PathBuf>, (PathBuf, String)> {
        let mut out = Vec::new();
        for &f in &self.formats {
            let path = dir.join(format!("{stem}.{}", f.extension()));
            self.write(fig, &path, f).map_err(|e| (path.clone(), e))?;
            out.push(path);
        }
        Ok(out)
    }

    /// Writes `fig` to `path`, the format from its extension.
    pub fn write_file(&self, fig: &Figure, path: &Path) -> Result<(), String> {
        let f = Format::from_path(path).map_err(|e| e.to_string())?;
        self.write(fig, path, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_take_their_format_and_conflicts_are_refused() {
        let a = PlotArgs::default();
        let s = a.spec_for_files(&[PathBuf::from("x.pdf")]).unwrap();
        assert_eq!(s.formats, [Format::Pdf]);
        let svg = PlotArgs {
            format: Some("svg".into()),
            ..PlotArgs::default()
        };
        let e = svg.spec_for_files(&[PathBuf::from("x.png")]).unwrap_err();
        assert!(e.contains("--format asks for svg"), "{e}");
        assert!(a.spec_for_files(&[PathBuf::from("x.xyz")]).is_err());
        assert!(a
            .spec_for_files(&[PathBuf::from("/nonexistent-dir/x.png")])
            .unwrap_err()
            .contains("does not exist"));
        let wide = PlotArgs {
            width_cm: Some(100.0),
            ..PlotArgs::default()
        };
        assert!(wide
            .spec(None, "--format", &[])
            .unwrap_err()
            .contains("--width-cm = 100"));
        let dpi = PlotArgs {
            dpi: Some(300.0),
            ..PlotArgs::default()
        };
        assert!(dpi.spec_for_files(&[PathBuf::from("x.svg")]).is_err());
        assert_eq!(formats("--format", "all").unwrap(), Format::ALL);
    }
}
