//! The drawing: what a figure lays out, as a list of shapes and texts in
//! points (1/72 inch, y down), each tagged with what it is. The SVG writer
//! draws it; [`crate::check`] measures it (collisions, sizes) exactly as it
//! is drawn.

use crate::text::Layout;

/// 8-bit sRGB.
pub type Rgb = [u8; 3];

/// What a shape is, for the collision and size checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The line of data curve `curve` of panel `panel` (insets count as panels).
    Data {
        /// Panel index.
        panel: usize,
        /// Curve index within the panel.
        curve: usize,
    },
    /// A marker on a data point of a curve.
    Marker {
        /// Panel index.
        panel: usize,
        /// Curve index within the panel.
        curve: usize,
    },
    /// A reference line (or a band's edge).
    Reference {
        /// Panel index.
        panel: usize,
    },
    /// The axes' frame.
    Frame {
        /// Panel index.
        panel: usize,
    },
    /// A tick mark (on the frame, pointing in).
    Tick {
        /// Panel index.
        panel: usize,
    },
    /// The leader line of text box `group`: may touch its own text.
    Leader {
        /// The text box it belongs to.
        group: usize,
    },
    /// Drawn inside text box `group` (a legend's line samples and frame).
    Inside {
        /// The text box.
        group: usize,
    },
    /// A filled background (band, inset or legend fill): no obstacle.
    Fill,
    /// An accent stroke of a text: part of the text.
    Accent,
}

/// A stroke: colour, width (points), dash array (points), round caps.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    /// Line colour.
    pub color: Rgb,
    /// Width in points.
    pub width: f64,
    /// Dash pattern in points (`None`: solid).
    pub dash: Option<Vec<f64>>,
    /// Round caps and joins (dotted lines, accents); butt caps and round joins otherwise.
    pub round: bool,
}

/// Geometry of a shape, points, y down.
#[derive(Debug, Clone, PartialEq)]
pub enum Geom {
    /// An open polyline.
    Line(Vec<[f64; 2]>),
    /// A closed polygon.
    Polygon(Vec<[f64; 2]>),
    /// A circle.
    Circle {
        /// Centre.
        c: [f64; 2],
        /// Radius.
        r: f64,
    },
}

impl Geom {
    /// The segments of the outline.
    pub(crate) fn segments(&self) -> Vec<[[f64; 2]; 2]> {
        match self {
            Geom::Line(p) => p.windows(2).map(|w| [w[0], w[1]]).collect(),
            Geom::Polygon(p) => {
                let mut s: Vec<[[f64; 2]; 2]> = p.windows(2).map(|w| [w[0], w[1]]).collect();
                if let (Some(&a), Some(&b)) = (p.last(), p.first()) {
                    s.push([a, b]);
                }
                s
            }
            Geom::Circle { c, r } => {
                let n = 16;
                let pts: Vec<[f64; 2]> = (0..=n)
                    .map(|k| {
                        let t = std::f64::consts::TAU * k as f64 / n as f64;
                        [c[0] + r * t.cos(), c[1] + r * t.sin()]
                    })
                    .collect();
                pts.windows(2).map(|w| [w[0], w[1]]).collect()
            }
        }
    }

    /// Bounding box `[x0, y0, x1, y1]`.
    pub(crate) fn bbox(&self) -> [f64; 4] {
        match self {
            Geom::Line(p) | Geom::Polygon(p) => p.iter().fold(
                [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ],
                |b, q| {
                    [
                        b[0].min(q[0]),
                        b[1].min(q[1]),
                        b[2].max(q[0]),
                        b[3].max(q[1]),
                    ]
                },
            ),
            Geom::Circle { c, r } => [c[0] - r, c[1] - r, c[0] + r, c[1] + r],
        }
    }
}

/// A stroked and/or filled shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The geometry.
    pub geom: Geom,
    /// Outline, if stroked.
    pub stroke: Option<Stroke>,
    /// Fill colour, if filled.
    pub fill: Option<Rgb>,
    /// What it is.
    pub role: Role,
}

/// What a text box is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextKind {
    /// A tick label.
    Tick,
    /// An axis label.
    AxisLabel,
    /// A panel label, "(a)".
    PanelLabel,
    /// A legend (the whole box).
    Legend,
    /// A label on the data: an annotation, a reference line's label, a curve's name.
    Label,
    /// An inset (its whole area, tick labels included).
    Inset,
}

/// A text (or a legend, or an inset) as one box that must stay clear.
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    /// `[x0, y0, x1, y1]`, points.
    pub rect: [f64; 4],
    /// What it is.
    pub kind: TextKind,
    /// Its text (a legend: its entries), for messages.
    pub what: String,
    /// The panel it belongs to (`None`: the figure).
    pub panel: Option<usize>,
}

/// A laid-out text at a place.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Text {
    pub layout: Layout,
    /// Start of the baseline.
    pub origin: [f64; 2],
    /// Rotated by −90° about `origin` (reads upwards).
    pub rotated: bool,
    pub color: Rgb,
    /// Its box in [`Drawing::boxes`].
    pub group: usize,
}

impl Text {
    /// The ink box on the page.
    pub fn rect(&self) -> [f64; 4] {
        let b = self.layout.ink_box(self.origin);
        if !self.rotated {
            return b;
        }
        // rotation by −90° about the origin: (dx, dy) -> (dy, −dx)
        let [ox, oy] = self.origin;
        let (dx0, dx1) = (b[0] - ox, b[2] - ox);
        let (dy0, dy1) = (b[1] - oy, b[3] - oy);
        [ox + dy0, oy - dx1, ox + dy1, oy - dx0]
    }
}

/// A picture placed on the page.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Picture {
    /// The picture.
    pub raster: crate::model::Raster,
    /// Where its corners go, `[x0, y0, x1, y1]` points, y down (x0, y0 the top left).
    pub rect: [f64; 4],
    /// The plot box it is clipped to.
    pub clip: [f64; 4],
}

/// One drawn item.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Item {
    Shape(Shape),
    Text(Text),
    Picture(Box<Picture>),
}

/// A laid-out figure: page size and the items in drawing order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Drawing {
    /// Page width, points.
    pub width: f64,
    /// Page height, points.
    pub height: f64,
    /// Physical width, centimetres (the SVG's `width`).
    pub width_cm: f64,
    pub(crate) items: Vec<Item>,
    /// Every text box (single texts, legends, insets), indexed by `group`.
    pub boxes: Vec<TextBox>,
    /// Inset boxes and the panel index of the inset drawn in each.
    pub inset_of: Vec<(usize, usize)>,
}

impl Drawing {
    /// Adds a shape.
    pub(crate) fn shape(
        &mut self,
        geom: Geom,
        stroke: Option<Stroke>,
        fill: Option<Rgb>,
        role: Role,
    ) {
        self.items.push(Item::Shape(Shape {
            geom,
            stroke,
            fill,
            role,
        }));
    }

    /// Adds a stroked polyline.
    pub(crate) fn line(&mut self, pts: Vec<[f64; 2]>, stroke: Stroke, role: Role) {
        if pts.len() >= 2 {
            self.shape(Geom::Line(pts), Some(stroke), None, role);
        }
    }

    /// Opens a new text box and returns its group index.
    pub(crate) fn open_box(
        &mut self,
        rect: [f64; 4],
        kind: TextKind,
        what: &str,
        panel: Option<usize>,
    ) -> usize {
        self.boxes.push(TextBox {
            rect,
            kind,
            what: what.to_string(),
            panel,
        });
        self.boxes.len() - 1
    }

    /// Adds a text as a box of its own; returns the group.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn text(
        &mut self,
        layout: Layout,
        origin: [f64; 2],
        rotated: bool,
        color: Rgb,
        kind: TextKind,
        panel: Option<usize>,
        what: &str,
    ) -> usize {
        let t = Text {
            layout,
            origin,
            rotated,
            color,
            group: self.boxes.len(),
        };
        let g = self.open_box(t.rect(), kind, what, panel);
        self.items.push(Item::Text(t));
        g
    }

    /// Adds a text inside an open box (a legend entry).
    pub(crate) fn text_in(&mut self, layout: Layout, origin: [f64; 2], color: Rgb, group: usize) {
        self.items.push(Item::Text(Text {
            layout,
            origin,
            rotated: false,
            color,
            group,
        }));
    }

    /// The shapes drawn.
    pub fn shapes(&self) -> impl Iterator<Item = &Shape> {
        self.items.iter().filter_map(|i| match i {
            Item::Shape(s) => Some(s),
            _ => None,
        })
    }

    pub(crate) fn pictures(&self) -> impl Iterator<Item = &Picture> {
        self.items.iter().filter_map(|i| match i {
            Item::Picture(p) => Some(p.as_ref()),
            _ => None,
        })
    }

    pub(crate) fn texts(&self) -> impl Iterator<Item = &Text> {
        self.items.iter().filter_map(|i| match i {
            Item::Text(t) => Some(t),
            _ => None,
        })
    }

    /// Every text run's size in points, with whether it is a script and its text.
    pub fn text_sizes(&self) -> Vec<(f64, bool, String)> {
        self.texts()
            .flat_map(|t| {
                let base = t.layout.size;
                t.layout
                    .runs
                    .iter()
                    .filter(|r| !r.text.trim().is_empty())
                    .map(move |r| (r.size, r.size < base * 0.999, r.text.clone()))
            })
            .collect()
    }
}
