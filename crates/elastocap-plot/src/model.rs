//! The generic figure model: plain data, filled by the caller and drawn by
//! [`render`](crate::render).
//!
//! Every type here is `Serialize + Deserialize`, and every field that has a
//! sensible default may be left out of a JSON/TOML description. Lengths are
//! in points (1/72 inch) at the figure's printed size.
//!
//! Text fields (axis labels, legend labels, annotations) take the markup of
//! [`crate::text`]: mathematics in `$…$` (`"$θ_d$ (deg)"`, `"$T̄_{wm}$"`).

use serde::{Deserialize, Serialize};

/// A journal's full text width, cm.
pub const TEXT_WIDTH_CM: f64 = 13.5;
/// A journal's column width, cm.
pub const COLUMN_WIDTH_CM: f64 = 8.5;
/// The default font size, points.
pub const FONT_PT: f64 = 8.0;

/// A figure: a grid of panels drawn at a printed size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Figure {
    /// The panels, filled into the grid row by row.
    pub panels: Vec<Axes>,
    /// Number of grid rows.
    pub rows: usize,
    /// Number of grid columns.
    pub cols: usize,
    /// Printed width, cm (13.5: a journal's text width; 8.5: a column).
    pub width_cm: f64,
    /// Printed height, cm; `None` fits the panels (their plot boxes'
    /// aspect, or the data's for equal-aspect panels).
    pub height_cm: Option<f64>,
    /// Size of the lettering, points (tick labels and legends are drawn at
    /// 0.9 of it, scripts at 0.75 of their base).
    pub font_pt: f64,
    /// Draw [`Color::Series`] curves in a colour-blind-safe palette
    /// ([`crate::PALETTE`]); grey print when off.
    pub color: bool,
    /// Label panels "(a)", "(b)", … at their top left (figures of more than one panel).
    pub panel_labels: bool,
    /// A key shared by all panels, drawn above them (curves without points:
    /// only their label and style are used).
    pub legend: Vec<Curve>,
}

impl Default for Figure {
    fn default() -> Self {
        Figure {
            panels: Vec::new(),
            rows: 1,
            cols: 1,
            width_cm: TEXT_WIDTH_CM,
            height_cm: None,
            font_pt: FONT_PT,
            color: false,
            panel_labels: true,
            legend: Vec::new(),
        }
    }
}

impl Figure {
    /// A figure of one panel.
    pub fn single(axes: Axes) -> Self {
        Figure {
            panels: vec![axes],
            ..Figure::default()
        }
    }

    /// A `rows` x `cols` grid of panels (filled row by row).
    pub fn grid(panels: Vec<Axes>, rows: usize, cols: usize) -> Self {
        Figure {
            panels,
            rows,
            cols,
            ..Figure::default()
        }
    }
}

/// One panel: a framed plot box with ticks on all four sides.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Axes {
    /// Drawn at the panel's top left; `None`: "(a)", "(b)", … by position
    /// when the figure has several panels; `Some("")`: none.
    pub panel_label: Option<String>,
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
    /// Labelled x ticks at these places instead of automatic ones (a
    /// categorical axis: measurements, experiments).
    pub x_ticks: Option<Vec<TickMark>>,
    /// One data unit has the same length on both axes. An automatic range is
    /// widened to fill the box; the figure's height fits the data.
    pub equal_aspect: bool,
    /// Plot box height / width; `None`: 0.72 (ignored with equal aspect).
    pub aspect: Option<f64>,
    /// The data curves, drawn in order.
    pub curves: Vec<Curve>,
    /// Reference lines (pre-tension, a fold, guide lines).
    pub ref_lines: Vec<RefLine>,
    /// Shaded ranges behind the data.
    pub bands: Vec<Band>,
    /// Marked points and labels on the data.
    pub annotations: Vec<Annotation>,
    /// Where the legend goes (only curves with a non-empty label are listed).
    pub legend: LegendPosition,
    /// Legend text for the dashed unstable parts of curves with a stability
    /// mask; `None`: "unstable branch".
    pub unstable_label: Option<String>,
    /// A small plot drawn inside this one.
    pub inset: Option<Inset>,
    /// A greyscale picture (a photograph) behind the data.
    pub image: Option<Raster>,
}

/// A greyscale picture drawn behind a panel's data, stretched over
/// `extent` in data units (pixels as squares on equal-aspect axes). Written
/// into SVG as an embedded PNG and composited under PNG figures; the PDF
/// converter has no image support here, so a PDF of it is refused.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Raster {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Grey levels row by row from the top row (`width * height`, 0 black).
    pub grey: Vec<u8>,
    /// `[x0, y0, x1, y1]`: data coordinates of the picture's left edge,
    /// bottom edge, right edge and top edge.
    pub extent: [f64; 4],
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

/// An explicit tick: where, and its label.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct TickMark {
    /// Position, data units.
    pub at: f64,
    /// Label (markup allowed).
    pub label: String,
}

/// A polyline of data points.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Curve {
    /// Legend text; empty keeps the curve out of the legend.
    pub label: String,
    /// The points `[x, y]`. A non-finite point (NaN, inf) breaks the curve.
    /// In JSON a non-finite coordinate is written, and may be given, as `null`.
    /// A curve without points is a legend entry only (a key).
    #[serde(deserialize_with = "points::deserialize")]
    pub points: Vec<[f64; 2]>,
    /// Per-point stability, same length as `points`. A segment whose two end
    /// points are both unstable is drawn with the curve's
    /// [unstable dash](Dash::unstable_counterpart), and the legend says so.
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

    /// A legend entry without data: `label` beside a sample of `style`.
    pub fn key(label: impl Into<String>, style: Style) -> Self {
        Curve {
            label: label.into(),
            style: Some(style),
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
    /// Line width, points; `0` draws no line (markers only, e.g. measured data).
    pub width: f64,
    /// Marker drawn on (a subset of) the data points.
    pub marker: Option<Marker>,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            dash: Dash::Solid,
            color: Color::Grey(0.0),
            width: 1.0,
            marker: None,
        }
    }
}

impl Style {
    /// A line of the given pattern, grey level (0 black, 1 white) and width (points).
    pub fn line(dash: Dash, grey: f64, width: f64) -> Self {
        Style {
            dash,
            color: Color::Grey(grey),
            width,
            marker: None,
        }
    }

    /// Markers only (no line).
    pub fn markers(marker: Marker) -> Self {
        Style {
            width: 0.0,
            marker: Some(marker),
            ..Style::default()
        }
    }

    /// The same style with a marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// The same style in colour `color`.
    pub fn with_color(mut self, color: Color) -> Self {
        self.color = color;
        self
    }
}

/// Line dash pattern (drawn as an SVG `stroke-dasharray`, scaled with the line width).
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

    /// The dash array in points for a line `width` points wide (`None`: solid),
    /// and whether it wants round caps (dots).
    pub fn array(self, width: f64) -> (Option<Vec<f64>>, bool) {
        let w = width.max(0.5);
        match self {
            Dash::Solid => (None, false),
            Dash::Dashed => (Some(vec![4.0 * w.sqrt(), 2.2 * w.sqrt()]), false),
            Dash::DashDot => (
                Some(vec![
                    4.0 * w.sqrt(),
                    1.6 * w.sqrt(),
                    0.9 * w,
                    1.6 * w.sqrt(),
                ]),
                false,
            ),
            Dash::Dotted => (Some(vec![0.01, 1.9 * w.max(0.8)]), true),
        }
    }
}

/// A colour.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Color {
    /// Grey level: 0 black, 1 white (clamped to that range).
    Grey(f64),
    /// 8-bit sRGB.
    Rgb([u8; 3]),
    /// The `index`-th colour of the palette when the figure is drawn in
    /// colour ([`Figure::color`]), grey level `grey` in grey print. Use it
    /// for curves that dashes or markers already tell apart: colour is
    /// added, never the only difference.
    Series {
        /// Palette index (cycles).
        index: usize,
        /// Grey level in grey print.
        grey: f64,
    },
}

impl Default for Color {
    fn default() -> Self {
        Color::Grey(0.0)
    }
}

/// The colour-blind-safe palette of colour figures (Okabe & Ito, 2008):
/// blue, vermillion, bluish green, reddish purple, orange, sky blue, yellow-free.
pub const PALETTE: [[u8; 3]; 6] = [
    [0x00, 0x72, 0xB2],
    [0xD5, 0x5E, 0x00],
    [0x00, 0x9E, 0x73],
    [0xCC, 0x79, 0xA7],
    [0xE6, 0x9F, 0x00],
    [0x56, 0xB4, 0xE9],
];

impl Color {
    /// The colour as 8-bit RGB, in colour (`color`) or grey print.
    pub fn rgb(self, color: bool) -> [u8; 3] {
        let grey = |g: f64| {
            let g = if g.is_finite() {
                g.clamp(0.0, 1.0)
            } else {
                0.0
            };
            let v = (g * 255.0).round() as u8;
            [v, v, v]
        };
        match self {
            Color::Grey(g) => grey(g),
            Color::Rgb(c) => c,
            Color::Series { index, grey: g } => {
                if color {
                    PALETTE[index % PALETTE.len()]
                } else {
                    grey(g)
                }
            }
        }
    }
}

/// A marker symbol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Marker {
    /// Symbol shape.
    pub shape: MarkerShape,
    /// Symbol size, points (about its diameter).
    pub size: f64,
    /// Filled with the line colour, or open (white inside).
    pub filled: bool,
    /// Least distance in points between successive markers of a curve, so
    /// dense curves are not smothered; `0` marks every point.
    pub every_pt: f64,
}

impl Default for Marker {
    fn default() -> Self {
        Marker {
            shape: MarkerShape::Circle,
            size: 3.6,
            filled: false,
            every_pt: 14.0,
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
        self.every_pt = 0.0;
        self
    }

    /// The same marker at `size` points.
    pub fn sized(mut self, size: f64) -> Self {
        self.size = size;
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

/// A reference line across the whole plot box, with a label placed clear of
/// the data beside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RefLine {
    /// Horizontal (`y = value`) or vertical (`x = value`).
    pub orientation: Orientation,
    /// Where the line is, in data units.
    pub value: f64,
    /// Text beside the line; empty for none.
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

    /// The same line drawn in `style`.
    pub fn with_style(mut self, style: Style) -> Self {
        self.style = Some(style);
        self
    }
}

/// Orientation of a [`RefLine`] or [`Band`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Orientation {
    /// `y = value`.
    #[default]
    Horizontal,
    /// `x = value`.
    Vertical,
}

/// A shaded range of one axis (behind the data), e.g. "within 15–20 % of T0".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Band {
    /// Horizontal (a y range) or vertical (an x range).
    pub orientation: Orientation,
    /// The range, data units.
    pub from: f64,
    /// The other end.
    pub to: f64,
    /// Grey level of the fill (default 0.9).
    pub grey: f64,
}

impl Default for Band {
    fn default() -> Self {
        Band {
            orientation: Orientation::Horizontal,
            from: 0.0,
            to: 0.0,
            grey: 0.9,
        }
    }
}

impl Band {
    /// A shaded y range.
    pub fn horizontal(from: f64, to: f64) -> Self {
        Band {
            from,
            to,
            ..Band::default()
        }
    }
}

/// A marked point with a text label placed clear of the data: near the
/// point if there is room, otherwise further away with a leader line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Annotation {
    /// The point, in data units.
    pub at: [f64; 2],
    /// The label.
    pub text: String,
    /// Preferred place of the text relative to the point, points, `y` up;
    /// its direction is tried first (and only, without `auto_place`).
    pub offset_pt: [f64; 2],
    /// Symbol on the point; `None` for text only.
    pub marker: Option<Marker>,
    /// Colour of text and marker.
    pub color: Color,
    /// Let the renderer find a free place (near the preferred one); on by default.
    pub auto_place: bool,
}

impl Default for Annotation {
    fn default() -> Self {
        Annotation {
            at: [0.0, 0.0],
            text: String::new(),
            offset_pt: [3.0, 3.0],
            marker: Some(Marker {
                shape: MarkerShape::Circle,
                size: 3.0,
                filled: true,
                every_pt: 0.0,
            }),
            color: Color::Grey(0.0),
            auto_place: true,
        }
    }
}

impl Annotation {
    /// A dot at `at` with `text` beside it.
    pub fn new(at: [f64; 2], text: impl Into<String>) -> Self {
        Annotation {
            at,
            text: text.into(),
            ..Annotation::default()
        }
    }

    /// A text naming the curve through `at` (no dot).
    pub fn label(at: [f64; 2], text: impl Into<String>) -> Self {
        Annotation {
            marker: None,
            ..Annotation::new(at, text)
        }
    }

    /// The same annotation preferring the text at this offset (points, `y` up).
    pub fn toward(mut self, dx: f64, dy: f64) -> Self {
        self.offset_pt = [dx, dy];
        self
    }

    /// The same annotation with the text at exactly this offset (points, `y` up).
    pub fn offset(mut self, dx: f64, dy: f64) -> Self {
        self.offset_pt = [dx, dy];
        self.auto_place = false;
        self
    }
}

/// Where the legend is placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum LegendPosition {
    /// No legend.
    None,
    /// Inside the plot box where it covers nothing, corners first; above the
    /// plot box when there is no such room.
    #[default]
    Best,
    /// Above the plot box, outside the axes.
    Outside,
    /// Top left corner (if free, else as [`LegendPosition::Best`]).
    UpperLeft,
    /// Top right corner (if free, else as `Best`).
    UpperRight,
    /// Bottom left corner (if free, else as `Best`).
    LowerLeft,
    /// Bottom right corner (if free, else as `Best`).
    LowerRight,
}

/// A small plot inside a panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inset {
    /// The inset's own axes (drawn with smaller text; its own inset is ignored).
    pub axes: Box<Axes>,
    /// `[x0, y0, x1, y1]`: the preferred region the inset occupies, tick
    /// labels included, as fractions of the parent's plot box, origin lower
    /// left. If it would cover data the inset moves (same size) to free room.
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
