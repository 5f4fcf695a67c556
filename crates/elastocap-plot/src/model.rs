//! The generic figure model: plain data, filled by the caller and drawn by
//! [`render`](crate::render).
//!
//! Every type here is `Serialize + Deserialize`, and every field that has a
//! sensible default may be left out of a JSON/TOML description.
//!
//! Text fields (titles, axis labels, legend labels, annotations) accept a
//! small markup for sub- and superscripts, see [`crate::text`]:
//! `"θ_d"`, `"T̄_{wm}"`, `"V̄^*"`, `"10^{-3}"`.

use serde::{Deserialize, Serialize};

/// A figure: a grid of panels rendered into one image.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Figure {
    /// The panels, filled into the grid row by row.
    pub panels: Vec<Axes>,
    /// Number of grid rows.
    pub rows: usize,
    /// Number of grid columns.
    pub cols: usize,
    /// Image size in pixels, `[width, height]` (SVG: user units).
    pub size_px: [u32; 2],
    /// Font size of axis labels in pixels (tick labels are drawn slightly smaller).
    pub font_px: f64,
}

impl Default for Figure {
    fn default() -> Self {
        Figure {
            panels: Vec::new(),
            rows: 1,
            cols: 1,
            size_px: [800, 600],
            font_px: 16.0,
        }
    }
}

impl Figure {
    /// A figure of one panel, 800 x 600 pixels.
    pub fn single(axes: Axes) -> Self {
        Figure {
            panels: vec![axes],
            ..Figure::default()
        }
    }

    /// A `rows` x `cols` grid of panels (filled row by row) of the given size.
    pub fn grid(panels: Vec<Axes>, rows: usize, cols: usize, size_px: [u32; 2]) -> Self {
        Figure {
            panels,
            rows,
            cols,
            size_px,
            ..Figure::default()
        }
    }
}

/// One panel: a framed plot box with ticks on all four sides.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Axes {
    /// Drawn centred above the plot box, e.g. `"(a)"`; empty for none.
    pub title: String,
    /// Label under the x axis.
    pub x_label: String,
    /// Label left of the y axis (drawn rotated).
    pub y_label: String,
    /// Logarithmic x axis: points with `x <= 0` are skipped (they break the curve).
    pub log_x: bool,
    /// Logarithmic y axis: points with `y <= 0` are skipped (they break the curve).
    pub log_y: bool,
    /// Fixed x range `[min, max]`; `None` fits the data.
    pub x_range: Option<[f64; 2]>,
    /// Fixed y range `[min, max]`; `None` fits the data.
    pub y_range: Option<[f64; 2]>,
    /// One data unit has the same length on both axes. An automatic range is
    /// widened to fill the box; if both ranges are fixed the box shrinks instead.
    pub equal_aspect: bool,
    /// The data curves, drawn in order.
    pub curves: Vec<Curve>,
    /// Dashed horizontal/vertical reference lines (pre-tension, a fold, ...).
    pub ref_lines: Vec<RefLine>,
    /// Marked points with a text label ("minimum", "fold", ...).
    pub annotations: Vec<Annotation>,
    /// Where the legend goes (only curves with a non-empty label are listed).
    pub legend: LegendPosition,
    /// A small plot drawn inside this one.
    pub inset: Option<Inset>,
}

impl Axes {
    /// Empty axes with the given axis labels.
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Axes {
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Axes::default()
        }
    }
}

/// A polyline of data points.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Curve {
    /// Legend text; empty keeps the curve out of the legend.
    pub label: String,
    /// The points `[x, y]`. A non-finite point (NaN, inf) breaks the curve.
    /// In JSON a non-finite coordinate is written, and may be given, as `null`.
    #[serde(deserialize_with = "points::deserialize")]
    pub points: Vec<[f64; 2]>,
    /// Per-point stability, same length as `points`. A segment whose two end
    /// points are both unstable is drawn with the curve's
    /// [unstable dash](Dash::unstable_counterpart) (dashed for a solid curve).
    pub stable: Option<Vec<bool>>,
    /// `None` picks the next style of the grey-print cycle ([`crate::cycle`]).
    pub style: Option<Style>,
}

impl Curve {
    /// An unstyled curve (it gets the next automatic style).
    pub fn new(label: impl Into<String>, points: Vec<[f64; 2]>) -> Self {
        Curve {
            label: label.into(),
            points,
            ..Curve::default()
        }
    }

    /// The same curve with a per-point stability mask.
    pub fn with_stability(mut self, stable: Vec<bool>) -> Self {
        self.stable = Some(stable);
        self
    }

    /// The same curve with an explicit style.
    pub fn with_style(mut self, style: Style) -> Self {
        self.style = Some(style);
        self
    }
}

/// How a curve is stroked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Style {
    /// Dash pattern of the line.
    pub dash: Dash,
    /// Line (and marker) colour.
    pub color: Color,
    /// Line width in pixels; `0` draws no line (markers only, e.g. experimental data).
    pub width: f64,
    /// Marker drawn on (a subset of) the data points.
    pub marker: Option<Marker>,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            dash: Dash::Solid,
            color: Color::Grey(0.0),
            width: 1.6,
            marker: None,
        }
    }
}

impl Style {
    /// A line of the given pattern, grey level (0 black, 1 white) and width.
    pub fn line(dash: Dash, grey: f64, width: f64) -> Self {
        Style {
            dash,
            color: Color::Grey(grey),
            width,
            marker: None,
        }
    }

    /// The same style with a marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }
}

/// Line dash pattern. Patterns are laid out along the curve in screen space,
/// so they look the same at any zoom (see [`crate::dash`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Dash {
    /// Continuous line.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Dash, dot, dash, dot.
    DashDot,
    /// Dots.
    Dotted,
}

impl Dash {
    /// The pattern used for the unstable parts of a curve drawn with `self`:
    /// solid becomes dashed, dashed and dash-dot become dotted, dotted becomes dashed.
    pub fn unstable_counterpart(self) -> Dash {
        match self {
            Dash::Solid => Dash::Dashed,
            Dash::Dashed | Dash::DashDot => Dash::Dotted,
            Dash::Dotted => Dash::Dashed,
        }
    }
}

/// A colour: a grey level, or RGB for the occasional highlighted curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Color {
    /// Grey level: 0 black, 1 white (clamped to that range).
    Grey(f64),
    /// 8-bit sRGB.
    Rgb([u8; 3]),
}

impl Default for Color {
    fn default() -> Self {
        Color::Grey(0.0)
    }
}

impl Color {
    /// The colour as 8-bit RGB.
    pub fn rgb(self) -> [u8; 3] {
        match self {
            Color::Grey(g) => {
                let g = if g.is_finite() {
                    g.clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let v = (g * 255.0).round() as u8;
                [v, v, v]
            }
            Color::Rgb(c) => c,
        }
    }
}

/// A marker symbol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Marker {
    /// Symbol shape.
    pub shape: MarkerShape,
    /// Symbol size in pixels (about its diameter).
    pub size: f64,
    /// Filled with the line colour, or open (white inside).
    pub filled: bool,
    /// Minimum on-screen distance in pixels between successive markers of a
    /// curve, so dense curves are not smothered; `0` marks every point.
    pub every_px: f64,
}

impl Default for Marker {
    fn default() -> Self {
        Marker {
            shape: MarkerShape::Circle,
            size: 7.0,
            filled: false,
            every_px: 42.0,
        }
    }
}

impl Marker {
    /// A marker of the given shape and fill, default size and spacing.
    pub fn new(shape: MarkerShape, filled: bool) -> Self {
        Marker {
            shape,
            filled,
            ..Marker::default()
        }
    }

    /// The same marker on every data point (for sparse data such as experiments).
    pub fn on_every_point(mut self) -> Self {
        self.every_px = 0.0;
        self
    }
}

/// Marker symbol shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum MarkerShape {
    /// Circle.
    #[default]
    Circle,
    /// Axis-aligned square.
    Square,
    /// Triangle pointing up.
    TriangleUp,
    /// Triangle pointing down.
    TriangleDown,
    /// Square standing on a corner.
    Diamond,
    /// Diagonal cross (never filled).
    Cross,
    /// Upright cross (never filled).
    Plus,
}

/// A dashed reference line across the whole plot box, with a label.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RefLine {
    /// Horizontal (`y = value`) or vertical (`x = value`).
    pub orientation: Orientation,
    /// Where the line is, in data units.
    pub value: f64,
    /// Text next to the line (right end of a horizontal line, top of a vertical one).
    pub label: String,
    /// `None`: thin dashed mid-grey.
    pub style: Option<Style>,
}

impl Default for RefLine {
    fn default() -> Self {
        RefLine {
            orientation: Orientation::Horizontal,
            value: 0.0,
            label: String::new(),
            style: None,
        }
    }
}

impl RefLine {
    /// A horizontal line `y = value`.
    pub fn horizontal(value: f64, label: impl Into<String>) -> Self {
        RefLine {
            orientation: Orientation::Horizontal,
            value,
            label: label.into(),
            style: None,
        }
    }

    /// A vertical line `x = value`.
    pub fn vertical(value: f64, label: impl Into<String>) -> Self {
        RefLine {
            orientation: Orientation::Vertical,
            value,
            label: label.into(),
            style: None,
        }
    }
}

/// Orientation of a [`RefLine`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Orientation {
    /// `y = value`.
    #[default]
    Horizontal,
    /// `x = value`.
    Vertical,
}

/// A marked point with a text label.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Annotation {
    /// The point, in data units.
    pub at: [f64; 2],
    /// The label.
    pub text: String,
    /// Where the text goes relative to the point, in pixels, `y` up. The sign
    /// of each component picks the side: `[6, 6]` puts the text up and to the right.
    pub offset_px: [f64; 2],
    /// Symbol on the point; `None` for text only.
    pub marker: Option<Marker>,
    /// Colour of text and marker.
    pub color: Color,
    /// Let the renderer pick the side of the point (eight directions at the
    /// distance of `offset_px`) where the text covers the fewest curves and
    /// other labels; `offset_px`'s direction wins ties. On by default;
    /// [`Annotation::offset`] turns it off.
    pub auto_place: bool,
}

impl Default for Annotation {
    fn default() -> Self {
        Annotation {
            at: [0.0, 0.0],
            text: String::new(),
            offset_px: [7.0, 7.0],
            marker: Some(Marker {
                shape: MarkerShape::Circle,
                size: 6.0,
                filled: true,
                every_px: 0.0,
            }),
            color: Color::Grey(0.0),
            auto_place: true,
        }
    }
}

impl Annotation {
    /// A dot at `at` with `text` beside it, up and to the right unless that
    /// covers a curve (see [`auto_place`](Annotation::auto_place)).
    pub fn new(at: [f64; 2], text: impl Into<String>) -> Self {
        Annotation {
            at,
            text: text.into(),
            ..Annotation::default()
        }
    }

    /// The same annotation with the text at exactly this offset (pixels, `y` up).
    pub fn offset(mut self, dx: f64, dy: f64) -> Self {
        self.offset_px = [dx, dy];
        self.auto_place = false;
        self
    }

    /// The same annotation with its text placed clear of the curves.
    pub fn auto_placed(mut self) -> Self {
        self.auto_place = true;
        self
    }
}

/// Where the legend is placed inside the plot box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum LegendPosition {
    /// No legend.
    None,
    /// The corner that covers the fewest curve points.
    #[default]
    Best,
    /// Top left corner.
    UpperLeft,
    /// Top right corner.
    UpperRight,
    /// Bottom left corner.
    LowerLeft,
    /// Bottom right corner.
    LowerRight,
}

/// A small plot inside a panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inset {
    /// The inset's own axes (drawn with smaller text; its own inset is ignored).
    pub axes: Box<Axes>,
    /// `[x0, y0, x1, y1]`: the region the inset occupies, tick labels
    /// included, as fractions of the parent's plot box, origin lower left.
    pub rect: [f64; 4],
}

/// Point lists whose gaps (NaN) survive a trip through JSON, which writes
/// NaN as `null`: `null` reads back as NaN.
pub(crate) mod points {
    use serde::{Deserialize, Deserializer};

    /// Reads `[[x, y], ...]` where any coordinate may be `null` (= NaN).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
        let raw: Vec<[Option<f64>; 2]> = Vec::deserialize(d)?;
        Ok(raw
            .into_iter()
            .map(|p| p.map(|v| v.unwrap_or(f64::NAN)))
            .collect())
    }
}
