//! Publication-quality figures of drop–membrane equilibria, as PNG or SVG.
//!
//! The crate draws plain data: the solver crates (or a JSON file) fill a
//! [`Figure`] of [`Axes`] panels holding [`Curve`]s, reference lines and
//! annotations, and [`render`] writes it, the format chosen by the file
//! extension. [`shape_axes`] turns computed equilibria ([`Shape`]) into a
//! to-scale cross-section with the triple-point angles marked, and
//! [`shape_figure`] wraps it in a figure sized to the shapes
//! ([`Figure::fit_height`] does that for any equal-aspect figure).
//!
//! ```no_run
//! use elastocap_plot::{render, Axes, Curve, Figure, RefLine};
//!
//! let mut ax = Axes::new("V̄", "T̄_wm, T̄_dm");
//! ax.curves.push(Curve::new("T̄_wm", vec![[0.01, 1.25], [0.05, 1.28], [0.1, 1.31]]));
//! ax.curves.push(Curve::new("T̄_dm", vec![[0.01, 1.51], [0.05, 1.53], [0.1, 1.55]]));
//! ax.ref_lines.push(RefLine::horizontal(1.5, "T̄_0 = 1.5"));
//! render(&Figure::single(ax), "tensions.svg".as_ref()).unwrap();
//! ```
//!
//! Design points:
//! * Text uses a bundled DejaVu Sans ([`font`]); nothing links a system font
//!   library. Labels accept `_`/`^` sub- and superscripts ([`text`]).
//! * Curves without a style cycle through styles that stay distinguishable
//!   in grey print ([`cycle`]); dash patterns are laid out in screen space
//!   ([`dash`]), so dash-dot exists and dense curves still look dashed.
//! * Non-finite points break a curve; points a log axis cannot show are
//!   skipped; nothing here panics on bad data, errors are [`PlotError`]s.
//! * Per-point stability draws unstable branches dashed ([`Curve::stable`]).
//! * Bitmaps are drawn supersampled and averaged down; [`check`] decodes
//!   PNGs for tests.

#![warn(missing_docs)]

mod annotate;
mod canvas;
pub mod check;
mod clip;
pub mod cycle;
pub mod dash;
mod error;
pub mod font;
mod legend;
mod marker;
mod model;
mod panel;
mod render;
mod shape;
mod stroke;
pub mod text;
mod ticks;

pub use error::PlotError;
pub use model::{
    Annotation, Axes, Color, Curve, Dash, Figure, Inset, LegendPosition, Marker, MarkerShape,
    Orientation, RefLine, Style,
};
pub use render::{render, render_png, render_svg, Format};
pub use shape::{shape_axes, shape_figure, Shape};
