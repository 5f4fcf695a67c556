//! Print-ready figures of drop–membrane equilibria, as SVG, PDF or PNG.
//!
//! The crate draws plain data: the solver crates (or a JSON file) fill a
//! [`Figure`] of [`Axes`] panels holding [`Curve`]s, reference lines, bands
//! and annotations, and [`render`] writes it, the format chosen by the file
//! extension. [`shape_axes`] turns computed equilibria ([`Shape`]) into a
//! to-scale cross-section with the triple-point angles marked.
//!
//! ```no_run
//! use elastocap_plot::{render, Axes, Curve, Figure, RefLine};
//!
//! let mut ax = Axes::new("$V̄$", "$T̄_{wm}$, $T̄_{dm}$");
//! ax.curves.push(Curve::new("$T̄_{wm}$", vec![[0.01, 1.25], [0.05, 1.28], [0.1, 1.31]]));
//! ax.curves.push(Curve::new("$T̄_{dm}$", vec![[0.01, 1.51], [0.05, 1.53], [0.1, 1.55]]));
//! ax.ref_lines.push(RefLine::horizontal(1.5, "$T̄_0$ = 1.5"));
//! render(&Figure::single(ax), "tensions.pdf".as_ref()).unwrap();
//! ```
//!
//! Design points:
//! * A figure is laid out at its printed size ([`Figure::width_cm`], 13.5 cm
//!   by default; [`Figure::font_pt`], 8 pt): lengths are points, the SVG
//!   carries its size in cm, PNGs are rendered at a DPI ([`render_png`]).
//! * One drawing ([`layout`]) gives all formats: the SVG is written from
//!   it, usvg's tree of that SVG is rasterised (resvg) or converted to PDF
//!   with embedded fonts (svg2pdf).
//! * Text uses the bundled STIX fonts ([`font`]), italic for mathematical
//!   variables (`$…$`, [`text`]); nothing reads a system font library.
//! * Labels, legends and insets go where they cover no curve, reference
//!   line, frame or other text, with a leader line when they must sit
//!   away from their point; a legend without room inside goes above the
//!   axes. [`check`] measures this, and the print sizes, on the drawing.
//! * Curves without a style cycle through styles that stay distinguishable
//!   in grey print ([`cycle`]); [`Color::Series`] adds a colour-blind-safe
//!   colour in colour figures.
//! * Non-finite points break a curve; points a log axis cannot show are
//!   skipped; nothing here panics on bad data, errors are [`PlotError`]s.

#![warn(missing_docs)]

pub mod check;
mod clip;
pub mod cycle;
pub mod draw;
mod error;
pub mod font;
mod legend;
mod marker;
mod model;
mod panel;
mod render;
mod room;
mod shape;
mod svg;
pub mod text;
mod ticks;

pub use draw::Drawing;
pub use error::PlotError;
pub use model::{
    Annotation, Axes, Band, Color, Curve, Dash, Figure, Inset, LegendPosition, Marker, MarkerShape,
    Orientation, Raster, RefLine, Style, TickMark, COLUMN_WIDTH_CM, FONT_PT, PALETTE,
    TEXT_WIDTH_CM,
};
pub use render::{
    layout, render, render_as, render_pdf, render_png, render_svg, Format, DEFAULT_DPI, DPI_RANGE,
    FONT_PT_RANGE, WIDTH_CM_RANGE,
};
pub use shape::{shape_axes, shape_figure, Shape};
