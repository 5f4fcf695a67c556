//! One [`Axes`] laid out in a cell of the page: ranges, margins for the
//! tick and axis labels, the plot box, bands, reference lines, curves,
//! markers, then the texts on the data (reference-line labels, annotations,
//! the legend, an inset) each placed where it covers nothing.

use crate::clip::clip_polyline;
use crate::cycle::auto_style;
use crate::draw::{Drawing, Geom, Item, Picture, Rgb, Role, Stroke, TextKind};
use crate::legend::{self, Entry, Geometry};
use crate::marker;
use crate::model::{
    Annotation, Axes, Curve, Dash, LegendPosition, Marker, Orientation, RefLine, Style,
};
use crate::room::{self, grow, Room};
use crate::text::{HAlign, Layout, VAlign};
use crate::ticks::{Scale, Tick, Ticks};
use crate::PlotError;

/// Sizes shared by the panels of a figure.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sizes {
    /// Axis labels and panel labels, points.
    pub font: f64,
    /// Tick labels, legends, labels on the data.
    pub small: f64,
    /// Colour figure.
    pub color: bool,
}

/// Frame and tick line widths, tick lengths, points.
pub(crate) const FRAME_WIDTH: f64 = 0.6;
const TICK_WIDTH: f64 = 0.5;
const MAJOR_TICK: f64 = 3.0;
const MINOR_TICK: f64 = 1.6;
/// Gap kept between a placed text and anything drawn, points.
pub(crate) const CLEARANCE: f64 = 1.0;
/// Default plot box height / width.
const ASPECT: f64 = 0.72;
const BLACK: Rgb = [0; 3];

/// The plot box on the page and the scales that map data into it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// `[x0, y0, x1, y1]`, points, y down.
    pub rect: [f64; 4],
    pub x: Scale,
    pub y: Scale,
}

impl Frame {
    /// Data point to page; NaN components for points the axes cannot show.
    pub fn px(&self, p: [f64; 2]) -> [f64; 2] {
        let [x0, y0, x1, y1] = self.rect;
        [
            x0 + self.x.unit(p[0]) * (x1 - x0),
            y1 - self.y.unit(p[1]) * (y1 - y0),
        ]
    }
}

/// Whether a point can be drawn on these axes (finite; positive on log axes).
fn drawable(ax: &Axes, p: [f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite() && (!ax.log_x || p[0] > 0.0) && (!ax.log_y || p[1] > 0.0)
}

/// The range of axis `k` (0 = x, 1 = y): explicit, or fitted to the data.
pub(crate) fn scale(ax: &Axes, k: usize, what: &str) -> Result<Scale, PlotError> {
    let (explicit, log, name) = if k == 0 {
        (ax.x_range, ax.log_x, "x")
    } else {
        (ax.y_range, ax.log_y, "y")
    };
    if let Some([lo, hi]) = explicit {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(PlotError::InvalidFigure(format!(
                "{what}: {name} range [{lo}, {hi}] must be finite with min < max"
            )));
        }
        if log && lo <= 0.0 {
            return Err(PlotError::InvalidFigure(format!(
                "{what}: log {name} axis needs a positive range, got [{lo}, {hi}]"
            )));
        }
        return Ok(Scale { log, lo, hi });
    }
    let other = if k == 0 { ax.y_range } else { ax.x_range };
    let in_other = |p: [f64; 2]| match other {
        Some([a, b]) => p[1 - k] >= a.min(b) && p[1 - k] <= a.max(b),
        None => true,
    };
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut add = |v: f64| {
        if v.is_finite() && (!log || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    for c in &ax.curves {
        for &p in &c.points {
            if drawable(ax, p) && in_other(p) {
                add(p[k]);
            }
        }
    }
    for a in &ax.annotations {
        if drawable(ax, a.at) && in_other(a.at) {
            add(a.at[k]);
        }
    }
    let along = |o: Orientation| {
        matches!(
            (o, k),
            (Orientation::Vertical, 0) | (Orientation::Horizontal, 1)
        )
    };
    for r in &ax.ref_lines {
        if along(r.orientation) {
            add(r.value);
        }
    }
    for b in &ax.bands {
        if along(b.orientation) {
            add(b.from);
            add(b.to);
        }
    }
    if let Some(r) = &ax.image {
        add(r.extent[k]);
        add(r.extent[k + 2]);
    }
    if k == 0 {
        if let Some(t) = &ax.x_ticks {
            for m in t {
                add(m.at);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(PlotError::EmptyData(format!(
            "{what}: no drawable point for the {name} axis and no {name}_range"
        )));
    }
    const PAD: f64 = 0.04;
    if log {
        let (mut a, mut b) = (lo.log10(), hi.log10());
        if b - a < 1e-9 {
            a -= 0.5;
            b += 0.5;
        }
        let pad = PAD * (b - a);
        Ok(Scale {
            log,
            lo: 10f64.powf(a - pad),
            hi: 10f64.powf(b + pad),
        })
    } else {
        if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
            let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            lo -= d;
            hi += d;
        }
        let pad = PAD * (hi - lo);
        Ok(Scale {
            log,
            lo: lo - pad,
            hi: hi + pad,
        })
    }
}

/// Ticks of an axis `len` points long.
fn ticks(
    s: &Scale,
    len: f64,
    horizontal: bool,
    explicit: Option<&Vec<crate::model::TickMark>>,
) -> Ticks {
    if let Some(list) = explicit {
        return Ticks {
            major: list
                .iter()
                .map(|m| Tick {
                    value: m.at,
                    label: m.label.clone(),
                })
                .collect(),
            minor: Vec::new(),
        };
    }
    // about one label per 38 pt along x, per 22 pt along y
    s.ticks(
        len * if horizontal {
            100.0 / 38.0
        } else {
            100.0 / 22.0
        },
    )
}

/// The legend entries of `ax` (the unstable-branch entry last).
fn entries(ax: &Axes, small: f64) -> Vec<Entry> {
    let mut out = Vec::new();
    let mut auto = 0;
    let mut unstable: Option<Style> = None;
    for c in &ax.curves {
        let style = resolve(c, &mut auto);
        if unstable.is_none() && has_unstable(c) && style.width > 0.0 {
            unstable = Some(Style {
                dash: style.dash.unstable_counterpart(),
                color: crate::model::Color::Grey(0.0),
                width: style.width,
                marker: None,
            });
        }
        if !c.label.trim().is_empty() {
            let sample = (style.width > 0.0 || style.marker.is_some()).then_some(style);
            out.push(Entry {
                label: Layout::new(&c.label, small),
                style: sample,
            });
        }
    }
    if let Some(s) = unstable {
        let text = ax
            .unstable_label
            .clone()
            .unwrap_or_else(|| "unstable branch".into());
        if !text.trim().is_empty() {
            out.push(Entry {
                label: Layout::new(&text, small),
                style: Some(s),
            });
        }
    }
    out
}

/// A curve's style: its own (absurd sizes tamed), or the next of the automatic cycle.
fn resolve(c: &Curve, auto: &mut usize) -> Style {
    let mut s = match &c.style {
        Some(s) => s.clone(),
        None => {
            *auto += 1;
            auto_style(*auto - 1)
        }
    };
    s.width = if s.width.is_finite() {
        s.width.clamp(0.0, 12.0)
    } else {
        0.0
    };
    if let Some(m) = &mut s.marker {
        m.size = if m.size.is_finite() {
            m.size.clamp(0.5, 24.0)
        } else {
            3.6
        };
        m.every_pt = if m.every_pt.is_finite() {
            m.every_pt.clamp(0.0, 1e4)
        } else {
            0.0
        };
    }
    s
}

fn has_unstable(c: &Curve) -> bool {
    c.stable
        .as_ref()
        .is_some_and(|s| s.windows(2).any(|w| !w[0] && !w[1]))
}

/// The laid-out panel: plot box, ticks, label layouts.
struct Placed {
    frame: Frame,
    xt: Ticks,
    yt: Ticks,
    x_label: Layout,
    y_label: Layout,
    panel_label: Option<Layout>,
    y_tick_width: f64,
    tick_height: f64,
    /// Top of the outside legend (if any), below the panel label.
    legend_top: f64,
    /// The cell, and the plot box before an equal-aspect shrink.
    cell: [f64; 4],
    full: [f64; 4],
}

fn max_width(t: &Ticks, size: f64) -> f64 {
    t.major
        .iter()
        .map(|t| Layout::new(&t.label, size).ink_width())
        .fold(0.0, f64::max)
}

/// Margins around the plot box: `[left, top, right, bottom]`.
struct Margins {
    m: [f64; 4],
    y_tick_width: f64,
    tick_height: f64,
    legend_top: f64,
}

#[allow(clippy::too_many_arguments)]
fn margins(
    ax: &Axes,
    s: &Sizes,
    yt: &Ticks,
    xt: &Ticks,
    panel_label: Option<&Layout>,
    legend: Option<&Geometry>,
    x_label: &Layout,
    y_label: &Layout,
) -> Margins {
    let pad = 0.5;
    let tick_height = xt
        .major
        .iter()
        .map(|t| Layout::new(&t.label, s.small).height())
        .fold(Layout::new("0123456789", s.small).height(), f64::max);
    let y_tick_width = max_width(yt, s.small);
    let left =
        pad + if y_label.is_empty() {
            0.0
        } else {
            y_label.height() + 0.35 * s.font
        } + y_tick_width
            + 0.3 * s.font;
    let mut top = pad;
    if let Some(l) = panel_label {
        top += l.height() + 0.3 * s.font;
    }
    let legend_top = top;
    if let Some(g) = legend {
        top += g.size[1] + 0.4 * s.font;
    }
    // the top y tick label reaches above the box
    top = top.max(pad + tick_height / 2.0 + 0.5);
    let bottom = 0.3 * s.font
        + tick_height
        + if x_label.is_empty() {
            0.0
        } else {
            0.3 * s.font + x_label.height()
        }
        + pad;
    let last_x = xt
        .major
        .last()
        .map_or(0.0, |t| Layout::new(&t.label, s.small).ink_width() / 2.0);
    let right = (last_x + pad).max(0.6 * s.font);
    let _ = ax;
    Margins {
        m: [left, top, right, bottom],
        y_tick_width,
        tick_height,
        legend_top,
    }
}

/// What a panel needs beyond its [`Axes`]: its label and the sizes.
pub(crate) struct Setup<'a> {
    pub sizes: Sizes,
    /// "(a)", or `None`.
    pub panel_label: Option<&'a str>,
    /// Put the legend above the plot box.
    pub legend_outside: bool,
    /// Names the panel in errors.
    pub what: String,
}

/// Equal-aspect adjustment of the ranges (automatic ranges widen; fixed ones shrink the box).
fn equal_aspect(ax: &Axes, rect: &mut [f64; 4], xs: &mut Scale, ys: &mut Scale) {
    if !ax.equal_aspect || xs.log || ys.log {
        return;
    }
    let (width, height) = (rect[2] - rect[0], rect[3] - rect[1]);
    let sx = width / (xs.hi - xs.lo);
    let sy = height / (ys.hi - ys.lo);
    if sx > sy * (1.0 + 1e-9) {
        if ax.x_range.is_none() {
            let (c, half) = ((xs.lo + xs.hi) / 2.0, width / sy / 2.0);
            xs.lo = c - half;
            xs.hi = c + half;
        } else {
            let w = (xs.hi - xs.lo) * sy;
            let cx = (rect[0] + rect[2]) / 2.0;
            rect[0] = cx - w / 2.0;
            rect[2] = cx + w / 2.0;
        }
    } else if sy > sx * (1.0 + 1e-9) {
        if ax.y_range.is_none() {
            let (c, half) = ((ys.lo + ys.hi) / 2.0, height / sx / 2.0);
            ys.lo = c - half;
            ys.hi = c + half;
        } else {
            let h = (ys.hi - ys.lo) * sx;
            let cy = (rect[1] + rect[3]) / 2.0;
            rect[1] = cy - h / 2.0;
            rect[3] = cy + h / 2.0;
        }
    }
}

/// The outside legend's geometry for a box `width` wide.
fn outside_legend(ax: &Axes, s: &Sizes, width: f64) -> Option<Geometry> {
    let e = entries(ax, s.small);
    (!e.is_empty()).then(|| Geometry::fitting(&e, s.small, width, 4))
}

/// Lays out the panel in `cell`: margins, plot box, ticks.
fn place(ax: &Axes, cell: [f64; 4], setup: &Setup) -> Result<Placed, PlotError> {
    let s = &setup.sizes;
    let what = &setup.what;
    let mut xs = scale(ax, 0, what)?;
    let mut ys = scale(ax, 1, what)?;
    let x_label = Layout::new(&ax.x_label, s.font);
    let y_label = Layout::new(&ax.y_label, s.font);
    let panel_label = setup.panel_label.map(|l| Layout::new(l, s.font));
    let (w, h) = (cell[2] - cell[0], cell[3] - cell[1]);
    // two passes: tick labels depend on the box, the box on the margins
    let mut xt = ticks(&xs, w * 0.8, true, ax.x_ticks.as_ref());
    let mut yt = ticks(&ys, h * 0.7, false, None);
    let mut rect = cell;
    let mut full = cell;
    let mut m = margins(
        ax,
        s,
        &yt,
        &xt,
        panel_label.as_ref(),
        None,
        &x_label,
        &y_label,
    );
    for _ in 0..3 {
        let legend = if setup.legend_outside && ax.legend != LegendPosition::None {
            outside_legend(ax, s, w - 1.0)
        } else {
            None
        };
        m = margins(
            ax,
            s,
            &yt,
            &xt,
            panel_label.as_ref(),
            legend.as_ref(),
            &x_label,
            &y_label,
        );
        rect = [
            cell[0] + m.m[0],
            cell[1] + m.m[1],
            cell[2] - m.m[2],
            cell[3] - m.m[3],
        ];
        if rect[2] - rect[0] < 2.0 * s.font || rect[3] - rect[1] < 2.0 * s.font {
            return Err(PlotError::InvalidFigure(format!(
                "{what}: the panel is too small for its labels; widen the figure (width_cm) or reduce font_pt"
            )));
        }
        full = rect;
        xs = scale(ax, 0, what)?;
        ys = scale(ax, 1, what)?;
        equal_aspect(ax, &mut rect, &mut xs, &mut ys);
        xt = ticks(&xs, rect[2] - rect[0], true, ax.x_ticks.as_ref());
        yt = ticks(&ys, rect[3] - rect[1], false, None);
    }
    Ok(Placed {
        frame: Frame { rect, x: xs, y: ys },
        y_tick_width: max_width(&yt, s.small).max(m.y_tick_width),
        xt,
        yt,
        x_label,
        y_label,
        panel_label,
        tick_height: m.tick_height,
        legend_top: cell[1] + m.legend_top,
        cell,
        full,
    })
}

/// The cell height at which `ax` gets its plot box aspect (or the data's,
/// with equal aspect) in a cell `width` wide.
pub(crate) fn needed_height(ax: &Axes, width: f64, setup: &Setup) -> Result<f64, PlotError> {
    let mut h = width * 0.8;
    for _ in 0..8 {
        let p = place(ax, [0.0, 0.0, width, h], setup)?;
        let [x0, y0, x1, y1] = p.full;
        let box_w = x1 - x0;
        let want = if ax.equal_aspect && !ax.log_x && !ax.log_y {
            // the data's aspect at the full box width
            let xs = scale(ax, 0, &setup.what)?;
            let ys = scale(ax, 1, &setup.what)?;
            box_w * (ys.hi - ys.lo) / (xs.hi - xs.lo)
        } else {
            box_w * ax.aspect.unwrap_or(ASPECT)
        };
        let needed = h - (y1 - y0) + want;
        if (needed - h).abs() < 0.05 {
            return Ok(needed);
        }
        h = needed.max(4.0 * setup.sizes.font);
    }
    Ok(h)
}

/// Stroke of a style on the page.
fn stroke(style: &Style, dash: Dash, color: bool) -> Stroke {
    let (d, round) = dash.array(style.width);
    Stroke {
        color: style.color.rgb(color),
        width: style.width,
        dash: d,
        round,
    }
}

/// Draws `ax` into `cell`; `panel` indexes its shapes. Returns false when a
/// `Best` legend found no free room inside (draw again with it outside).
pub(crate) fn draw(
    d: &mut Drawing,
    room: &mut Room,
    ax: &Axes,
    cell: [f64; 4],
    setup: &Setup,
    panel: usize,
    next_panel: &mut usize,
) -> Result<bool, PlotError> {
    check_stability_flags(ax, setup)?;
    let p = place(ax, cell, setup)?;
    let mut pt = Painter {
        d,
        room,
        ax,
        setup,
        s: setup.sizes,
        f: p.frame,
        panel,
    };
    pt.picture();
    pt.bands();
    pt.frame_obstacles();
    let ref_lines = pt.ref_lines();
    pt.curves();
    let notes = pt.annotation_dots();
    // Frame and ticks (drawn now; the room already holds them).
    draw_frame(pt.d, &p, &pt.s, panel);
    // Texts on the data, each where it covers nothing.
    let inner = pt.inner();
    let mut placed: Vec<[f64; 4]> = Vec::new();
    pt.ref_line_labels(&ref_lines, inner, &mut placed)?;
    pt.annotation_texts(&notes, inner, &mut placed);
    pt.inset(inner, next_panel)?;
    Ok(pt.legend(&p, inner))
}

/// A curve's stability flags, one per point (or none).
fn check_stability_flags(ax: &Axes, setup: &Setup) -> Result<(), PlotError> {
    for (i, c) in ax.curves.iter().enumerate() {
        if let Some(s) = &c.stable {
            if s.len() != c.points.len() {
                return Err(PlotError::InvalidFigure(format!(
                    "{}, curve {i} ({:?}): {} stability flags for {} points",
                    setup.what,
                    c.label,
                    s.len(),
                    c.points.len()
                )));
            }
        }
    }
    Ok(())
}

/// A reference line drawn on the page, waiting for its label.
type DrawnRefLine<'a> = (&'a RefLine, Vec<[f64; 2]>, Style);
/// An annotation's dot on the page: the annotation, where, colour, dot radius.
type Note<'a> = (&'a Annotation, [f64; 2], Rgb, f64);

/// What the steps of [`draw`] share: the page, its free room, the axes and
/// their plot box.
struct Painter<'a, 'b> {
    d: &'b mut Drawing,
    room: &'b mut Room,
    ax: &'a Axes,
    setup: &'a Setup<'a>,
    s: Sizes,
    f: Frame,
    panel: usize,
}

impl<'a> Painter<'a, '_> {
    /// The picture, behind everything.
    fn picture(&mut self) {
        let f = self.f;
        if let Some(r) = &self.ax.image {
            let [ex0, ey0, ex1, ey1] = r.extent;
            let (a, b) = (f.px([ex0, ey1]), f.px([ex1, ey0]));
            if a.iter().chain(&b).all(|v| v.is_finite()) {
                self.d.items.push(Item::Picture(Box::new(Picture {
                    raster: r.clone(),
                    rect: [a[0], a[1], b[0], b[1]],
                    clip: f.rect,
                })));
            }
        }
    }

    /// Bands, behind everything.
    fn bands(&mut self) {
        let f = self.f;
        let [x0, y0, x1, y1] = f.rect;
        for b in &self.ax.bands {
            let (a, c) = (b.from.min(b.to), b.from.max(b.to));
            let fill = crate::model::Color::Grey(b.grey).rgb(self.s.color);
            let poly = match b.orientation {
                Orientation::Horizontal => {
                    let (ya, yc) = (f.px([f.x.lo, a])[1], f.px([f.x.lo, c])[1]);
                    let (ya, yc) = (ya.clamp(y0, y1), yc.clamp(y0, y1));
                    vec![[x0, yc], [x1, yc], [x1, ya], [x0, ya]]
                }
                Orientation::Vertical => {
                    let (xa, xc) = (f.px([a, f.y.lo])[0], f.px([c, f.y.lo])[0]);
                    let (xa, xc) = (xa.clamp(x0, x1), xc.clamp(x0, x1));
                    vec![[xa, y0], [xc, y0], [xc, y1], [xa, y1]]
                }
            };
            if poly.iter().all(|q| q[0].is_finite() && q[1].is_finite()) {
                self.d
                    .shape(Geom::Polygon(poly), None, Some(fill), Role::Fill);
            }
        }
    }

    /// The frame and ticks are obstacles for texts inside the box.
    fn frame_obstacles(&mut self) {
        let [x0, y0, x1, y1] = self.f.rect;
        let room = &mut *self.room;
        room.rect([x0 - 0.5, y0 - 0.5, x1 + 0.5, y0 + MAJOR_TICK + 0.3]);
        room.rect([x0 - 0.5, y1 - MAJOR_TICK - 0.3, x1 + 0.5, y1 + 0.5]);
        room.rect([x0 - 0.5, y0 - 0.5, x0 + MAJOR_TICK + 0.3, y1 + 0.5]);
        room.rect([x1 - MAJOR_TICK - 0.3, y0 - 0.5, x1 + 0.5, y1 + 0.5]);
    }

    /// Reference lines (those inside the range), drawn.
    fn ref_lines(&mut self) -> Vec<DrawnRefLine<'a>> {
        let f = self.f;
        let [x0, y0, x1, y1] = f.rect;
        let mut ref_lines = Vec::new();
        for r in &self.ax.ref_lines {
            let style = r
                .style
                .clone()
                .unwrap_or_else(|| Style::line(Dash::Dashed, 0.45, 0.6));
            let line = match r.orientation {
                Orientation::Horizontal => {
                    let u = f.y.unit(r.value);
                    if !(0.0..=1.0).contains(&u) {
                        continue;
                    }
                    let y = y1 - u * (y1 - y0);
                    vec![[x0, y], [x1, y]]
                }
                Orientation::Vertical => {
                    let u = f.x.unit(r.value);
                    if !(0.0..=1.0).contains(&u) {
                        continue;
                    }
                    let x = x0 + u * (x1 - x0);
                    vec![[x, y1], [x, y0]]
                }
            };
            self.room.polyline(&line, style.width / 2.0);
            self.d.line(
                line.clone(),
                stroke(&style, style.dash, self.s.color),
                Role::Reference { panel: self.panel },
            );
            ref_lines.push((r, line, style));
        }
        ref_lines
    }

    /// Curves, then their markers.
    fn curves(&mut self) {
        let f = self.f;
        let panel = self.panel;
        let mut auto = 0;
        let mut styles = Vec::new();
        for (ci, c) in self.ax.curves.iter().enumerate() {
            let style = resolve(c, &mut auto);
            let page: Vec<[f64; 2]> = c.points.iter().map(|&q| f.px(q)).collect();
            if style.width > 0.0 {
                // runs of one kind; a segment is unstable when both ends are
                let mut runs: Vec<(bool, Vec<[f64; 2]>)> = Vec::new();
                for i in 0..page.len().saturating_sub(1) {
                    let unstable = c.stable.as_ref().is_some_and(|st| !st[i] && !st[i + 1]);
                    match runs.last_mut() {
                        Some((u, pts)) if *u == unstable => pts.push(page[i + 1]),
                        _ => runs.push((unstable, vec![page[i], page[i + 1]])),
                    }
                }
                for (unstable, pts) in runs {
                    let dash = if unstable {
                        style.dash.unstable_counterpart()
                    } else {
                        style.dash
                    };
                    for piece in clip_polyline(&pts, f.rect) {
                        self.room.polyline(&piece.points, style.width / 2.0);
                        self.d.line(
                            piece.points,
                            stroke(&style, dash, self.s.color),
                            Role::Data { panel, curve: ci },
                        );
                    }
                }
            }
            styles.push((page, style));
        }
        for (ci, (page, style)) in styles.iter().enumerate() {
            if let Some(m) = &style.marker {
                self.markers(ci, page, style, m);
            }
        }
    }

    /// The markers `m` of curve `ci` (`page`: its points on the page).
    fn markers(&mut self, ci: usize, page: &[[f64; 2]], style: &Style, m: &Marker) {
        let f = self.f;
        let visible: Vec<[f64; 2]> = page
            .iter()
            .map(|&q| {
                if crate::clip::inside(q, f.rect) {
                    q
                } else {
                    [f64::NAN; 2]
                }
            })
            .collect();
        for i in marker::marked_points(&visible, m.every_pt.max(0.0)) {
            let q = visible[i];
            marker::draw(
                self.d,
                m,
                q,
                style.color.rgb(self.s.color),
                Role::Marker {
                    panel: self.panel,
                    curve: ci,
                },
            );
            self.room.segment(q, q, marker::radius(m));
        }
    }

    /// Annotation dots (those inside the box), drawn.
    fn annotation_dots(&mut self) -> Vec<Note<'a>> {
        let f = self.f;
        let mut notes = Vec::new();
        for a in &self.ax.annotations {
            let q = f.px(a.at);
            if !crate::clip::inside(q, f.rect) {
                continue;
            }
            let color = a.color.rgb(self.s.color);
            let r = if let Some(m) = &a.marker {
                marker::draw(
                    self.d,
                    m,
                    q,
                    color,
                    Role::Marker {
                        panel: self.panel,
                        curve: usize::MAX,
                    },
                );
                self.room.segment(q, q, marker::radius(m));
                marker::radius(m)
            } else {
                0.0
            };
            notes.push((a, q, color, r));
        }
        notes
    }

    /// The plot box inside its ticks and clearance: where texts go.
    fn inner(&self) -> [f64; 4] {
        let [x0, y0, x1, y1] = self.f.rect;
        [
            x0 + MAJOR_TICK + CLEARANCE,
            y0 + MAJOR_TICK + CLEARANCE,
            x1 - MAJOR_TICK - CLEARANCE,
            y1 - MAJOR_TICK - CLEARANCE,
        ]
    }

    /// The reference lines' labels.
    fn ref_line_labels(
        &mut self,
        ref_lines: &[DrawnRefLine<'a>],
        inner: [f64; 4],
        placed: &mut Vec<[f64; 4]>,
    ) -> Result<(), PlotError> {
        for (r, line, style) in ref_lines {
            if r.label.trim().is_empty() {
                continue;
            }
            let l = Layout::new(&r.label, self.s.small);
            // the label darker than its (light) line, for print
            let c = style.color.rgb(self.s.color);
            let color = c.map(|v| (f64::from(v) * 0.55) as u8);
            label_ref_line(
                self.d,
                self.room,
                placed,
                inner,
                r.orientation,
                line,
                l,
                color,
                self.panel,
            )?;
        }
        Ok(())
    }

    /// The annotations' texts: placed automatically, or at their offsets.
    fn annotation_texts(
        &mut self,
        notes: &[Note<'a>],
        inner: [f64; 4],
        placed: &mut Vec<[f64; 4]>,
    ) {
        let panel = self.panel;
        for (a, q, color, r) in notes {
            if a.text.trim().is_empty() {
                continue;
            }
            let l = Layout::new(&a.text, self.s.small);
            let pref = a.offset_pt.map(|v| if v.is_finite() { v } else { 0.0 });
            if a.auto_place {
                place_label(
                    self.d,
                    self.room,
                    placed,
                    inner,
                    l,
                    *q,
                    [pref[0], -pref[1]],
                    *r,
                    *color,
                    panel,
                );
            } else {
                let (h, v) = anchor_for([pref[0], pref[1]]);
                let at = [q[0] + pref[0], q[1] - pref[1]];
                let [dx, dy] = l.origin_offset(h, v);
                let g = self.d.text(
                    l,
                    [at[0] + dx, at[1] + dy],
                    false,
                    *color,
                    TextKind::Label,
                    Some(panel),
                    &a.text,
                );
                let b = self.d.boxes[g].rect;
                self.room.rect(grow(b, CLEARANCE));
                placed.push(b);
            }
        }
    }

    /// The inset, where it covers nothing.
    fn inset(&mut self, inner: [f64; 4], next_panel: &mut usize) -> Result<(), PlotError> {
        let Some(inset) = &self.ax.inset else {
            return Ok(());
        };
        let (setup, s, panel) = (self.setup, self.s, self.panel);
        let [x0, y0, x1, y1] = self.f.rect;
        let [a, b, c, e] = inset.rect;
        if !([a, b, c, e].iter().all(|v| v.is_finite()) && c > a && e > b) {
            return Err(PlotError::InvalidFigure(format!(
                "{}: inset rectangle {:?} is not [x0, y0, x1, y1] with x0 < x1, y0 < y1",
                setup.what, inset.rect
            )));
        }
        let (w, h) = (x1 - x0, y1 - y0);
        let pref = [x0 + a * w, y1 - e * h, x0 + c * w, y1 - b * h];
        // the asked size where it is free, else smaller (down to half)
        let full = [pref[2] - pref[0], pref[3] - pref[1]];
        let mut found = None;
        for shrink in [1.0, 0.9, 0.8, 0.7, 0.6, 0.5] {
            let size = [full[0] * shrink, full[1] * shrink];
            if let Some(spot) = spot_near(self.room, inner, size, [pref[0], pref[1]]) {
                found = Some([spot[0], spot[1], spot[0] + size[0], spot[1] + size[1]]);
                break;
            }
        }
        let r = found.unwrap_or(pref);
        let id = *next_panel;
        *next_panel += 1;
        let d = &mut *self.d;
        let grp = d.open_box(
            r,
            TextKind::Inset,
            &format!("inset of {}", setup.what),
            Some(panel),
        );
        d.inset_of.push((grp, id));
        d.shape(
            Geom::Polygon(vec![[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]]),
            None,
            Some([255; 3]),
            Role::Fill,
        );
        let sub = Setup {
            sizes: Sizes {
                font: s.small,
                small: s.small,
                color: s.color,
            },
            panel_label: None,
            legend_outside: false,
            what: format!("{} inset", setup.what),
        };
        let mut inner_axes = (*inset.axes).clone();
        inner_axes.inset = None;
        let mut inner_room = Room::new(d.width, d.height);
        draw(d, &mut inner_room, &inner_axes, r, &sub, id, next_panel)?;
        self.room.rect(grow(r, CLEARANCE));
        Ok(())
    }

    /// The legend: outside below the panel label, or in a free corner
    /// inside. False when an inside legend found no room.
    fn legend(&mut self, p: &Placed, inner: [f64; 4]) -> bool {
        let (ax, s, cell, panel) = (self.ax, self.s, p.cell, self.panel);
        let x0 = self.f.rect[0];
        let list = entries(ax, s.small);
        let mut fitted = true;
        if !list.is_empty() && ax.legend != LegendPosition::None {
            if self.setup.legend_outside {
                let g = Geometry::fitting(&list, s.small, cell[2] - cell[0] - 1.0, 4);
                let at = [
                    x0.min(cell[2] - 0.5 - g.size[0]).max(cell[0] + 0.5),
                    p.legend_top,
                ];
                legend::draw(self.d, &g, &list, at, s.color, Some(panel));
            } else {
                let g = Geometry::new(&list, s.small, 1);
                let corner = match ax.legend {
                    LegendPosition::UpperLeft => Some(0),
                    LegendPosition::UpperRight => Some(1),
                    LegendPosition::LowerLeft => Some(2),
                    LegendPosition::LowerRight => Some(3),
                    _ => None,
                };
                match legend_spot(self.room, inner, g.size, corner) {
                    Some(at) => {
                        let grp = legend::draw(self.d, &g, &list, at, s.color, Some(panel));
                        self.room.rect(grow(self.d.boxes[grp].rect, CLEARANCE));
                    }
                    None => fitted = ax.legend == LegendPosition::Outside,
                }
                if ax.legend == LegendPosition::Outside {
                    fitted = false;
                }
            }
        }
        fitted
    }
}

/// Anchor of a text put on the side `dir` (x right, y up) of a point.
fn anchor_for(dir: [f64; 2]) -> (HAlign, VAlign) {
    let h = if dir[0] > 1e-9 {
        HAlign::Left
    } else if dir[0] < -1e-9 {
        HAlign::Right
    } else {
        HAlign::Center
    };
    let v = if dir[1] >= -1e-9 {
        VAlign::Bottom
    } else {
        VAlign::Top
    };
    (h, v)
}

/// The free spot (top left corner) for a box of `size` inside `region`
/// nearest the corner `corner` (0 UL, 1 UR, 2 LL, 3 LR), or any corner.
fn legend_spot(
    room: &mut Room,
    region: [f64; 4],
    size: [f64; 2],
    corner: Option<usize>,
) -> Option<[f64; 2]> {
    let [w, h] = size;
    let c = CLEARANCE;
    let (xa, xb) = (region[0] + c, region[2] - c - w);
    let (ya, yb) = (region[1] + c, region[3] - c - h);
    if xb < xa || yb < ya {
        return None;
    }
    let corners = [[xa, ya], [xb, ya], [xa, yb], [xb, yb]];
    // preference: upper right, upper left, lower right, lower left
    let order = [1usize, 0, 3, 2];
    let mut best: Option<(f64, [f64; 2])> = None;
    let step = 1.0;
    let nx = ((xb - xa) / step).floor() as usize;
    let ny = ((yb - ya) / step).floor() as usize;
    for j in 0..=ny {
        for i in 0..=nx {
            let x = (xa + i as f64 * step).min(xb);
            let y = (ya + j as f64 * step).min(yb);
            let score = match corner {
                Some(k) => (x - corners[k][0]).hypot(y - corners[k][1]),
                None => order
                    .iter()
                    .enumerate()
                    .map(|(rank, &k)| {
                        (x - corners[k][0]).hypot(y - corners[k][1]) + 4.0 * rank as f64
                    })
                    .fold(f64::INFINITY, f64::min),
            };
            if best.as_ref().is_some_and(|b| score >= b.0) {
                continue;
            }
            if room.free([x - c, y - c, x + w + c, y + h + c]) {
                best = Some((score, [x, y]));
            }
        }
        // rows of x only: nothing nearer a corner below a row already beaten
    }
    best.map(|b| b.1)
}

/// The free spot for a box of `size` inside `region` nearest `pref` (its top left).
fn spot_near(
    room: &mut Room,
    region: [f64; 4],
    size: [f64; 2],
    pref: [f64; 2],
) -> Option<[f64; 2]> {
    let [w, h] = size;
    let (xa, xb) = (region[0], region[2] - w);
    let (ya, yb) = (region[1], region[3] - h);
    if xb < xa || yb < ya {
        return None;
    }
    let mut best: Option<(f64, [f64; 2])> = None;
    let nx = (xb - xa).floor() as usize;
    let ny = (yb - ya).floor() as usize;
    for j in 0..=ny {
        for i in 0..=nx {
            let x = (xa + i as f64).min(xb);
            let y = (ya + j as f64).min(yb);
            let score = (x - pref[0]).hypot(y - pref[1]);
            if best.as_ref().is_some_and(|b| score >= b.0) {
                continue;
            }
            if room.free([x, y, x + w, y + h]) {
                best = Some((score, [x, y]));
            }
        }
    }
    best.map(|b| b.1)
}

/// Whether a segment crosses any of the boxes.
fn crosses(a: [f64; 2], b: [f64; 2], boxes: &[[f64; 4]]) -> bool {
    boxes
        .iter()
        .any(|r| crate::check::segment_hits(a, b, grow(*r, CLEARANCE)))
}

/// Places a label for the point `q` (marker radius `r`): the free spot
/// nearest the point, toward `pref` (x right, y down) on ties; a leader line
/// when it lands more than a few points away.
#[allow(clippy::too_many_arguments)]
fn place_label(
    d: &mut Drawing,
    room: &mut Room,
    placed: &mut Vec<[f64; 4]>,
    region: [f64; 4],
    l: Layout,
    q: [f64; 2],
    pref: [f64; 2],
    r: f64,
    color: Rgb,
    panel: usize,
) {
    let (w, h) = (l.ink_width(), l.height());
    let c = CLEARANCE;
    let plen = pref[0].hypot(pref[1]);
    let dir = if plen > 0.0 {
        [pref[0] / plen, pref[1] / plen]
    } else {
        [0.7, -0.7]
    };
    let mut best: Option<(f64, [f64; 4], bool)> = None;
    // near the point first, then anywhere in the panel
    for reach in [60.0, f64::INFINITY] {
        let (xa, xb) = (
            (q[0] - reach).max(region[0]),
            (q[0] + reach).min(region[2] - w),
        );
        let (ya, yb) = (
            (q[1] - reach).max(region[1]),
            (q[1] + reach).min(region[3] - h),
        );
        if !(xb >= xa && yb >= ya) {
            continue;
        }
        let nx = (xb - xa).floor() as usize;
        let ny = (yb - ya).floor() as usize;
        for j in 0..=ny {
            for i in 0..=nx {
                let x = (xa + i as f64).min(xb);
                let y = (ya + j as f64).min(yb);
                let b = [x, y, x + w, y + h];
                let dist = room::distance(q, b);
                let centre = [(b[0] + b[2]) / 2.0 - q[0], (b[1] + b[3]) / 2.0 - q[1]];
                let cl = centre[0].hypot(centre[1]).max(1e-9);
                let align = 1.0 - (centre[0] * dir[0] + centre[1] * dir[1]) / cl;
                let score = dist + 2.0 * align;
                if best.as_ref().is_some_and(|bb| score >= bb.0) {
                    continue;
                }
                if !room.free(grow(b, c)) {
                    continue;
                }
                let leader = dist > r + 4.0;
                if leader {
                    let end = room::nearest(q, b);
                    if crosses(q, end, placed) {
                        continue;
                    }
                }
                best = Some((score, b, leader));
            }
        }
        if best.is_some() {
            break;
        }
    }
    let (b, leader) = match best {
        Some((_, b, leader)) => (b, leader),
        // no free room within reach: beside the point, as asked
        None => {
            let at = [q[0] + dir[0] * (r + 2.0), q[1] + dir[1] * (r + 2.0)];
            let (hh, vv) = anchor_for([dir[0], -dir[1]]);
            let [dx, dy] = l.origin_offset(hh, vv);
            let b = l.ink_box([at[0] + dx, at[1] + dy]);
            (b, false)
        }
    };
    let origin = [b[0] + l.overhang[0], b[1] + l.ascent];
    let text = l.runs.iter().map(|r| r.text.as_str()).collect::<String>();
    let g = d.text(l, origin, false, color, TextKind::Label, Some(panel), &text);
    if leader {
        let end = room::nearest(q, b);
        let len = (end[0] - q[0]).hypot(end[1] - q[1]);
        if len > r + 1.0 {
            let u = [(end[0] - q[0]) / len, (end[1] - q[1]) / len];
            let start = [q[0] + u[0] * (r + 0.3), q[1] + u[1] * (r + 0.3)];
            let stop = [end[0] - u[0] * 0.8, end[1] - u[1] * 0.8];
            let s = Stroke {
                color: [90; 3],
                width: 0.5,
                dash: None,
                round: true,
            };
            room.segment(start, stop, 0.25);
            d.line(vec![start, stop], s, Role::Leader { group: g });
        }
    }
    room.rect(grow(d.boxes[g].rect, c));
    placed.push(d.boxes[g].rect);
}

/// Places a reference line's label beside the line (right end / top first),
/// or, without room there, as a label with a leader to the line.
#[allow(clippy::too_many_arguments)]
fn label_ref_line(
    d: &mut Drawing,
    room: &mut Room,
    placed: &mut Vec<[f64; 4]>,
    region: [f64; 4],
    o: Orientation,
    line: &[[f64; 2]],
    l: Layout,
    color: Rgb,
    panel: usize,
) -> Result<(), PlotError> {
    let (w, h) = (l.ink_width(), l.height());
    let c = CLEARANCE;
    // clear of the line's marked cells once grown by the clearance
    let gap = 2.2;
    let mut spot: Option<[f64; 4]> = None;
    match o {
        Orientation::Horizontal => {
            let y = line[0][1];
            'search: for (k, top) in [y - gap - h, y + gap].into_iter().enumerate() {
                let _ = k;
                if top < region[1] || top + h > region[3] {
                    continue;
                }
                let mut x = region[2] - w;
                while x >= region[0] {
                    let b = [x, top, x + w, top + h];
                    if room.free(grow(b, c)) {
                        spot = Some(b);
                        break 'search;
                    }
                    x -= 1.0;
                }
            }
        }
        Orientation::Vertical => {
            let x = line[0][0];
            'search: for left in [x + gap, x - gap - w] {
                if left < region[0] || left + w > region[2] {
                    continue;
                }
                let mut y = region[1];
                while y + h <= region[3] {
                    let b = [left, y, left + w, y + h];
                    if room.free(grow(b, c)) {
                        spot = Some(b);
                        break 'search;
                    }
                    y += 1.0;
                }
            }
        }
    }
    match spot {
        Some(b) => {
            let origin = [b[0] + l.overhang[0], b[1] + l.ascent];
            let text = l.runs.iter().map(|r| r.text.as_str()).collect::<String>();
            let g = d.text(l, origin, false, color, TextKind::Label, Some(panel), &text);
            room.rect(grow(d.boxes[g].rect, c));
            placed.push(d.boxes[g].rect);
        }
        None => {
            // a leader to the line's far end (right / top)
            let q = match o {
                Orientation::Horizontal => [region[2] - 4.0, line[0][1]],
                Orientation::Vertical => [line[0][0], region[1] + 4.0],
            };
            place_label(
                d,
                room,
                placed,
                region,
                l,
                q,
                [-1.0, -1.0],
                0.0,
                color,
                panel,
            );
        }
    }
    Ok(())
}

/// Indices of the labels to keep so that neighbours do not overlap: every
/// `n`-th for the smallest `n` that works.
fn thin(pos: &[f64], size: &[f64], gap: f64) -> usize {
    for n in 1..=pos.len().max(1) {
        let ok = (n..pos.len()).step_by(n).all(|i| {
            let j = i - n;
            (pos[i] - pos[j]).abs() >= (size[i] + size[j]) / 2.0 + gap
        });
        if ok {
            return n;
        }
    }
    pos.len().max(1)
}

/// Frame, inward ticks on all four sides, tick labels, axis labels, panel label.
fn draw_frame(d: &mut Drawing, p: &Placed, s: &Sizes, panel: usize) {
    let x_boxes = x_ticks(d, p, s, panel);
    y_ticks(d, p, s, panel, &x_boxes);
    let [x0, y0, x1, y1] = p.frame.rect;
    d.items.push(Item::Shape(crate::draw::Shape {
        geom: Geom::Polygon(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]),
        stroke: Some(Stroke {
            color: BLACK,
            width: FRAME_WIDTH,
            dash: None,
            round: false,
        }),
        fill: None,
        role: Role::Frame { panel },
    }));
    axis_labels(d, p, s, panel);
}

/// Whether `v` lies in `[a, b]` (to a hundredth of a point).
fn within(v: f64, a: f64, b: f64) -> bool {
    v >= a - 0.01 && v <= b + 0.01
}

/// The stroke of the ticks.
const TICK: Stroke = Stroke {
    color: BLACK,
    width: TICK_WIDTH,
    dash: None,
    round: false,
};

/// The x ticks (bottom and top) and their labels (thinned to keep apart);
/// returns the labels' boxes.
fn x_ticks(d: &mut Drawing, p: &Placed, s: &Sizes, panel: usize) -> Vec<[f64; 4]> {
    let f = &p.frame;
    let [x0, y0, x1, y1] = f.rect;
    let tick = TICK;
    let role = Role::Tick { panel };
    let mut xpos = Vec::new();
    let mut xlab = Vec::new();
    for t in &p.xt.major {
        let x = x0 + f.x.unit(t.value) * (x1 - x0);
        if !within(x, x0, x1) {
            continue;
        }
        d.line(vec![[x, y1], [x, y1 - MAJOR_TICK]], tick.clone(), role);
        d.line(vec![[x, y0], [x, y0 + MAJOR_TICK]], tick.clone(), role);
        xpos.push(x);
        xlab.push(Layout::new(&t.label, s.small));
    }
    for &v in &p.xt.minor {
        let x = x0 + f.x.unit(v) * (x1 - x0);
        if within(x, x0, x1) {
            d.line(vec![[x, y1], [x, y1 - MINOR_TICK]], tick.clone(), role);
            d.line(vec![[x, y0], [x, y0 + MINOR_TICK]], tick.clone(), role);
        }
    }
    let widths: Vec<f64> = xlab.iter().map(|l| l.ink_width()).collect();
    let every = thin(&xpos, &widths, 0.5 * s.small);
    let mut x_boxes = Vec::new();
    for i in (0..xpos.len()).step_by(every) {
        let l = xlab[i].clone();
        let [dx, dy] = l.origin_offset(HAlign::Center, VAlign::Top);
        let what = p.xt.major.get(i).map_or(String::new(), |t| t.label.clone());
        let origin = [xpos[i] + dx, y1 + 0.3 * s.font + dy];
        let g = d.text(l, origin, false, BLACK, TextKind::Tick, Some(panel), &what);
        x_boxes.push(d.boxes[g].rect);
    }
    x_boxes
}

/// The y ticks (left and right) and their labels, each giving way to the
/// x labels' boxes `x_boxes` at the corner.
fn y_ticks(d: &mut Drawing, p: &Placed, s: &Sizes, panel: usize, x_boxes: &[[f64; 4]]) {
    let f = &p.frame;
    let [x0, y0, x1, y1] = f.rect;
    let tick = TICK;
    let role = Role::Tick { panel };
    let mut ypos = Vec::new();
    let mut ylab = Vec::new();
    for t in &p.yt.major {
        let y = y1 - f.y.unit(t.value) * (y1 - y0);
        if !within(y, y0, y1) {
            continue;
        }
        d.line(vec![[x0, y], [x0 + MAJOR_TICK, y]], tick.clone(), role);
        d.line(vec![[x1, y], [x1 - MAJOR_TICK, y]], tick.clone(), role);
        ypos.push(y);
        ylab.push(Layout::new(&t.label, s.small));
    }
    for &v in &p.yt.minor {
        let y = y1 - f.y.unit(v) * (y1 - y0);
        if within(y, y0, y1) {
            d.line(vec![[x0, y], [x0 + MINOR_TICK, y]], tick.clone(), role);
            d.line(vec![[x1, y], [x1 - MINOR_TICK, y]], tick.clone(), role);
        }
    }
    let heights: Vec<f64> = ylab.iter().map(|l| l.height()).collect();
    let every = thin(&ypos, &heights, 0.25 * s.small);
    for i in (0..ypos.len()).step_by(every) {
        let l = ylab[i].clone();
        let [dx, dy] = l.origin_offset(HAlign::Right, VAlign::Middle);
        let origin = [x0 - 0.3 * s.font + dx, ypos[i] + dy];
        // the corner: a y label meeting the first x label gives way
        let b = grow(l.ink_box(origin), 0.5);
        if x_boxes.iter().any(|x| room::overlaps(b, *x)) {
            continue;
        }
        let what = p.yt.major.get(i).map_or(String::new(), |t| t.label.clone());
        d.text(l, origin, false, BLACK, TextKind::Tick, Some(panel), &what);
    }
}

/// The axis labels and the panel label.
fn axis_labels(d: &mut Drawing, p: &Placed, s: &Sizes, panel: usize) {
    let [x0, y0, x1, y1] = p.frame.rect;
    if !p.x_label.is_empty() {
        let l = p.x_label.clone();
        let [dx, dy] = l.origin_offset(HAlign::Center, VAlign::Top);
        let y = y1 + 0.3 * s.font + p.tick_height + 0.3 * s.font;
        d.text(
            l,
            [(x0 + x1) / 2.0 + dx, y + dy],
            false,
            BLACK,
            TextKind::AxisLabel,
            Some(panel),
            "x label",
        );
    }
    if !p.y_label.is_empty() {
        let l = p.y_label.clone();
        // rotated: its ink top faces left; the ink's right edge sits before the tick labels
        let right = x0 - 0.3 * s.font - p.y_tick_width - 0.35 * s.font;
        let ox = right - l.descent;
        let oy = (y0 + y1) / 2.0 + l.width / 2.0;
        d.text(
            l,
            [ox, oy],
            true,
            BLACK,
            TextKind::AxisLabel,
            Some(panel),
            "y label",
        );
    }
    if let Some(l) = &p.panel_label {
        let origin = [p.cell[0] + 0.5 + l.overhang[0], p.cell[1] + 0.5 + l.ascent];
        d.text(
            l.clone(),
            origin,
            false,
            BLACK,
            TextKind::PanelLabel,
            Some(panel),
            "panel label",
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_labels_apart() {
        let pos = [0.0, 10.0, 20.0, 30.0, 40.0];
        assert_eq!(thin(&pos, &[4.0; 5], 1.0), 1);
        assert_eq!(thin(&pos, &[12.0; 5], 1.0), 2);
        assert_eq!(thin(&[], &[], 1.0), 1);
    }

    #[test]
    fn auto_range_skips_what_log_axes_cannot_show() {
        let ax = Axes {
            log_y: true,
            curves: vec![Curve::new(
                "",
                vec![[0.0, 0.0], [1.0, 10.0], [2.0, 100.0], [3.0, -5.0]],
            )],
            ..Axes::default()
        };
        let y = scale(&ax, 1, "test").unwrap();
        assert!(
            y.lo > 5.0 && y.lo < 10.0 && y.hi > 100.0 && y.hi < 200.0,
            "{y:?}"
        );
        let x = scale(&ax, 0, "test").unwrap();
        assert!(x.lo > 0.5 && x.hi < 2.5, "only x of drawable points: {x:?}");
    }
}
