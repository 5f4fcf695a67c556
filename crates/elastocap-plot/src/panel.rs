//! Drawing one [`Axes`] into a rectangle of the image: ranges, layout of the
//! plot box and its labels, ticks, curves, reference lines, annotations,
//! legend and inset.

use plotters::prelude::DrawingBackend;

use crate::canvas::{Canvas, Rgb};
use crate::clip::inside;
use crate::cycle::auto_style;
use crate::legend::{self, Entry};
use crate::marker;
use crate::model::{Axes, Curve, Dash, LegendPosition, Orientation, Style};
use crate::stroke;
use crate::text::{HAlign, Layout, VAlign};
use crate::ticks::{Scale, Ticks};
use crate::PlotError;

/// Text sizes relative to the figure's font size.
const TICK_TEXT: f64 = 0.85;
const SMALL_TEXT: f64 = 0.85;
/// Line widths of the frame and ticks.
const FRAME_WIDTH: f64 = 1.0;
const BLACK: Rgb = [0; 3];
const WHITE: Rgb = [255; 3];

/// The plot box on screen and the scales that map data into it.
#[derive(Debug, Clone, Copy)]
struct Frame {
    /// `[x0, y0, x1, y1]`, screen pixels, y down.
    rect: [f64; 4],
    x: Scale,
    y: Scale,
}

impl Frame {
    /// Data point to screen; NaN components for points the axes cannot show.
    fn px(&self, p: [f64; 2]) -> [f64; 2] {
        let [x0, y0, x1, y1] = self.rect;
        [
            x0 + self.x.unit(p[0]) * (x1 - x0),
            y1 - self.y.unit(p[1]) * (y1 - y0),
        ]
    }
}

/// The cell height at which `ax` (equal aspect, linear axes) fills a cell
/// `width` wide exactly, its plot box matching the data's aspect ratio;
/// `None` for axes without equal aspect. `guess` seeds the iteration (the
/// y tick labels, and so the left margin, depend on the height).
pub(crate) fn fitted_height(
    ax: &Axes,
    width: f64,
    guess: f64,
    em: f64,
    what: &str,
) -> Result<Option<f64>, PlotError> {
    if !ax.equal_aspect || ax.log_x || ax.log_y {
        return Ok(None);
    }
    let xs = scale(ax, 0, what)?;
    let ys = scale(ax, 1, what)?;
    let mut h = guess.max(8.0 * em);
    for _ in 0..6 {
        let m = margins(ax, [0.0, 0.0, width, h], em, &ys);
        let box_w = width - m.left - m.right;
        let room = legend_room(ax, em * SMALL_TEXT).unwrap_or(0.0);
        let needed = box_w * (ys.hi - ys.lo) / (xs.hi - xs.lo) + m.top + m.bottom + room;
        let done = (needed - h).abs() < 0.25;
        h = needed.max(4.0 * em);
        if done {
            break;
        }
    }
    Ok(Some(h))
}

/// Draws `ax` into `cell` (screen rectangle). `em` is the label font size;
/// `what` names the panel in error messages; insets of insets are ignored.
pub(crate) fn draw<DB: DrawingBackend>(
    cv: &Canvas<DB>,
    ax: &Axes,
    cell: [f64; 4],
    em: f64,
    what: &str,
    nested: bool,
) -> Result<(), PlotError> {
    for (i, c) in ax.curves.iter().enumerate() {
        if let Some(s) = &c.stable {
            if s.len() != c.points.len() {
                return Err(PlotError::InvalidFigure(format!(
                    "{what}, curve {i} ({:?}): {} stability flags for {} points",
                    c.label,
                    s.len(),
                    c.points.len()
                )));
            }
        }
    }
    let xs = scale(ax, 0, what)?;
    let ys = scale(ax, 1, what)?;
    let small = em * SMALL_TEXT;
    let mut p = place(ax, cell, em, xs, ys, what)?;
    if let Some(room) = legend_room(ax, small) {
        // With an automatic y range, a legend that would cover data in every
        // corner gets room of its own above the data.
        let screen: Vec<Vec<[f64; 2]>> = ax
            .curves
            .iter()
            .map(|c| c.points.iter().map(|&q| p.frame.px(q)).collect())
            .collect();
        let labels = legend_labels(ax, small);
        let g = legend::Geometry::new(labels.iter(), small);
        let (_, covered) = g.place(p.frame.rect, LegendPosition::Best, &screen);
        let h = p.frame.rect[3] - p.frame.rect[1];
        if covered > 0 && room < 0.6 * h {
            p = place(ax, cell, em, xs, extend_top(ys, room / h), what)?;
        }
    }
    let f = p.frame;

    // Reference lines, behind the data. Everything drawn is remembered (in
    // screen coordinates) so annotations and the legend can keep clear of it.
    let mut drawn: Vec<Vec<[f64; 2]>> = Vec::new();
    for r in &ax.ref_lines {
        if let Some((line, label)) = draw_ref_line(cv, &f, r, small)? {
            drawn.push(line);
            drawn.push(box_outline(label));
        }
    }

    // Curves.
    let mut entries = Vec::new();
    let mut auto = 0;
    for c in &ax.curves {
        let style = match &c.style {
            Some(s) => s.clone(),
            None => {
                auto += 1;
                auto_style(auto - 1)
            }
        };
        let screen = draw_curve(cv, &f, c, &style)?;
        if !c.label.trim().is_empty() {
            entries.push(Entry {
                label: Layout::new(&c.label, small),
                style,
            });
        }
        drawn.push(screen);
    }

    // Annotations, then the legend clear of curves and annotation texts.
    let notes: Vec<_> = ax.annotations.iter().map(|a| (a, f.px(a.at))).collect();
    let boxes = crate::annotate::draw(cv, f.rect, &notes, small, &drawn)?;
    drawn.extend(boxes.into_iter().map(box_outline));

    draw_frame(cv, &p, em)?;
    legend::draw(cv, f.rect, ax.legend, &entries, small, &drawn)?;

    if let (Some(inset), false) = (&ax.inset, nested) {
        let [a, b, c, d] = inset.rect;
        if [a, b, c, d].iter().all(|v| v.is_finite()) && c > a && d > b {
            let [x0, y0, x1, y1] = f.rect;
            let (w, h) = (x1 - x0, y1 - y0);
            let r = [x0 + a * w, y1 - d * h, x0 + c * w, y1 - b * h];
            cv.rect(r, Some(WHITE), None)?;
            draw(cv, &inset.axes, r, em * 0.8, &format!("{what} inset"), true)?;
        } else {
            return Err(PlotError::InvalidFigure(format!(
                "{what}: inset rectangle {:?} is not [x0, y0, x1, y1] with x0 < x1, y0 < y1",
                inset.rect
            )));
        }
    }
    Ok(())
}

/// Layouts of the legend labels of `ax`.
fn legend_labels(ax: &Axes, small: f64) -> Vec<Layout> {
    ax.curves
        .iter()
        .filter(|c| !c.label.trim().is_empty())
        .map(|c| Layout::new(&c.label, small))
        .collect()
}

/// Height (pixels) a [`LegendPosition::Best`] legend needs above the data
/// when the y range is automatic; `None` when no room is ever made.
fn legend_room(ax: &Axes, small: f64) -> Option<f64> {
    if ax.legend != LegendPosition::Best || ax.y_range.is_some() {
        return None;
    }
    let labels = legend_labels(ax, small);
    if labels.is_empty() {
        return None;
    }
    let g = legend::Geometry::new(labels.iter(), small);
    Some(g.size[1] + 2.0 * g.margin)
}

/// `s` with its upper end raised so the old range fills the lower
/// `1 - frac` of the axis.
fn extend_top(s: Scale, frac: f64) -> Scale {
    let keep = (1.0 - frac).clamp(0.1, 1.0);
    if s.log {
        let (a, b) = (s.lo.log10(), s.hi.log10());
        Scale {
            hi: 10f64.powf(a + (b - a) / keep),
            ..s
        }
    } else {
        Scale {
            hi: s.lo + (s.hi - s.lo) / keep,
            ..s
        }
    }
}

/// A text box as a polyline for coverage counting: its outline and a line
/// through its middle (so a box inside a candidate region counts too).
fn box_outline(b: [f64; 4]) -> Vec<[f64; 2]> {
    let ym = (b[1] + b[3]) / 2.0;
    vec![
        [b[0], b[1]],
        [b[2], b[1]],
        [b[2], b[3]],
        [b[0], b[3]],
        [b[0], ym],
        [b[2], ym],
    ]
}

/// Whether a point can be drawn on these axes (finite; positive on log axes).
fn drawable(ax: &Axes, p: [f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite() && (!ax.log_x || p[0] > 0.0) && (!ax.log_y || p[1] > 0.0)
}

/// The range of axis `k` (0 = x, 1 = y): explicit, or fitted to the data.
fn scale(ax: &Axes, k: usize, what: &str) -> Result<Scale, PlotError> {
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

    // Data extent, limited to points within the other axis' fixed range.
    let other = if k == 0 { ax.y_range } else { ax.x_range };
    let in_other = |p: [f64; 2]| match other {
        Some([a, b]) => p[1 - k] >= a.min(b) && p[1 - k] <= a.max(b),
        None => true,
    };
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut add = |v: f64| {
        lo = lo.min(v);
        hi = hi.max(v);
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
    for r in &ax.ref_lines {
        let along = matches!(
            (r.orientation, k),
            (Orientation::Vertical, 0) | (Orientation::Horizontal, 1)
        );
        if along && r.value.is_finite() && (!log || r.value > 0.0) {
            add(r.value);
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

/// The laid-out panel: plot box, ticks and where the labels go.
struct Placed {
    frame: Frame,
    xt: Ticks,
    yt: Ticks,
    title: Layout,
    x_label: Layout,
    y_label: Layout,
    tick_em: f64,
    y_tick_width: f64,
    tick_height: f64,
}

fn max_width(labels: &Ticks, em: f64) -> f64 {
    labels
        .major
        .iter()
        .map(|t| Layout::new(&t.label, em).width)
        .fold(0.0, f64::max)
}

/// Space around the plot box for the tick labels, axis labels and title.
struct Margins {
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
    y_tick_width: f64,
    tick_height: f64,
    tick_em: f64,
    title: Layout,
    x_label: Layout,
    y_label: Layout,
}

fn margins(ax: &Axes, cell: [f64; 4], em: f64, ys: &Scale) -> Margins {
    let tick_em = em * TICK_TEXT;
    let pad = 0.45 * em;
    let title = Layout::new(&ax.title, em);
    let x_label = Layout::new(&ax.x_label, em);
    let y_label = Layout::new(&ax.y_label, em);
    let tick_height = Layout::new("0", tick_em).height();
    let top = pad
        + if title.is_empty() {
            0.35 * em
        } else {
            title.height() + 0.45 * em
        };
    let bottom = pad
        + 0.45 * em
        + tick_height
        + if x_label.is_empty() {
            0.0
        } else {
            0.35 * em + x_label.height()
        };
    let height = (cell[3] - cell[1]) - top - bottom;
    let y_tick_width = max_width(&ys.ticks(height.max(1.0)), tick_em);
    let left =
        pad + if y_label.is_empty() {
            0.0
        } else {
            y_label.height() + 0.4 * em
        } + y_tick_width
            + 0.4 * em;
    let right = pad + 0.9 * em;
    Margins {
        left,
        top,
        right,
        bottom,
        y_tick_width,
        tick_height,
        tick_em,
        title,
        x_label,
        y_label,
    }
}

/// Lays out the panel: margins for the labels, the plot box, equal aspect.
fn place(
    ax: &Axes,
    cell: [f64; 4],
    em: f64,
    mut xs: Scale,
    mut ys: Scale,
    what: &str,
) -> Result<Placed, PlotError> {
    let m = margins(ax, cell, em, &ys);
    let too_small = || {
        PlotError::InvalidFigure(format!(
            "{what}: the panel is too small for its labels; enlarge size_px or reduce font_px"
        ))
    };
    let height = (cell[3] - cell[1]) - m.top - m.bottom;
    let width = (cell[2] - cell[0]) - m.left - m.right;
    if height < 2.0 * em || width < 2.0 * em {
        return Err(too_small());
    }
    let Margins {
        left,
        top,
        right,
        bottom,
        y_tick_width,
        tick_height,
        tick_em,
        title,
        x_label,
        y_label,
    } = m;
    let mut rect = [
        cell[0] + left,
        cell[1] + top,
        cell[2] - right,
        cell[3] - bottom,
    ];

    if ax.equal_aspect && !xs.log && !ys.log {
        let sx = width / (xs.hi - xs.lo);
        let sy = height / (ys.hi - ys.lo);
        if sx > sy * (1.0 + 1e-9) {
            if ax.x_range.is_none() {
                let (c, half) = ((xs.lo + xs.hi) / 2.0, width / sy / 2.0);
                xs = Scale {
                    lo: c - half,
                    hi: c + half,
                    ..xs
                };
            } else {
                let w = (xs.hi - xs.lo) * sy;
                let cx = (rect[0] + rect[2]) / 2.0;
                rect[0] = cx - w / 2.0;
                rect[2] = cx + w / 2.0;
            }
        } else if sy > sx * (1.0 + 1e-9) {
            if ax.y_range.is_none() {
                let (c, half) = ((ys.lo + ys.hi) / 2.0, height / sx / 2.0);
                ys = Scale {
                    lo: c - half,
                    hi: c + half,
                    ..ys
                };
            } else {
                let h = (ys.hi - ys.lo) * sx;
                let cy = (rect[1] + rect[3]) / 2.0;
                rect[1] = cy - h / 2.0;
                rect[3] = cy + h / 2.0;
            }
        }
    }
    let xt = xs.ticks(rect[2] - rect[0]);
    let yt = ys.ticks(rect[3] - rect[1]);
    Ok(Placed {
        frame: Frame { rect, x: xs, y: ys },
        y_tick_width: max_width(&yt, tick_em).max(y_tick_width),
        xt,
        yt,
        title,
        x_label,
        y_label,
        tick_em,
        tick_height,
    })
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

/// Frame, inward ticks on all four sides, tick labels, axis labels, title.
fn draw_frame<DB: DrawingBackend>(cv: &Canvas<DB>, p: &Placed, em: f64) -> Result<(), PlotError> {
    let f = &p.frame;
    let [x0, y0, x1, y1] = f.rect;
    let major = 0.42 * em;
    let minor = 0.24 * em;
    let tw = 0.85 * FRAME_WIDTH;
    let within = |v: f64, a: f64, b: f64| v >= a - 0.5 && v <= b + 0.5;

    // X ticks.
    let mut xpos = Vec::new();
    let mut xlab = Vec::new();
    for t in &p.xt.major {
        let x = x0 + f.x.unit(t.value) * (x1 - x0);
        if !within(x, x0, x1) {
            continue;
        }
        cv.polyline(&[[x, y1], [x, y1 - major]], BLACK, tw)?;
        cv.polyline(&[[x, y0], [x, y0 + major]], BLACK, tw)?;
        xpos.push(x);
        xlab.push(Layout::new(&t.label, p.tick_em));
    }
    for &v in &p.xt.minor {
        let x = x0 + f.x.unit(v) * (x1 - x0);
        if within(x, x0, x1) {
            cv.polyline(&[[x, y1], [x, y1 - minor]], BLACK, tw)?;
            cv.polyline(&[[x, y0], [x, y0 + minor]], BLACK, tw)?;
        }
    }
    let widths: Vec<f64> = xlab.iter().map(|l| l.width).collect();
    let every = thin(&xpos, &widths, 0.6 * em);
    for i in (0..xpos.len()).step_by(every) {
        cv.text(
            &xlab[i],
            [xpos[i], y1 + 0.45 * em],
            HAlign::Center,
            VAlign::Top,
            false,
            BLACK,
        )?;
    }

    // Y ticks.
    let mut ypos = Vec::new();
    let mut ylab = Vec::new();
    for t in &p.yt.major {
        let y = y1 - f.y.unit(t.value) * (y1 - y0);
        if !within(y, y0, y1) {
            continue;
        }
        cv.polyline(&[[x0, y], [x0 + major, y]], BLACK, tw)?;
        cv.polyline(&[[x1, y], [x1 - major, y]], BLACK, tw)?;
        ypos.push(y);
        ylab.push(Layout::new(&t.label, p.tick_em));
    }
    for &v in &p.yt.minor {
        let y = y1 - f.y.unit(v) * (y1 - y0);
        if within(y, y0, y1) {
            cv.polyline(&[[x0, y], [x0 + minor, y]], BLACK, tw)?;
            cv.polyline(&[[x1, y], [x1 - minor, y]], BLACK, tw)?;
        }
    }
    let heights: Vec<f64> = ylab.iter().map(|l| l.height()).collect();
    let every = thin(&ypos, &heights, 0.15 * em);
    for i in (0..ypos.len()).step_by(every) {
        cv.text(
            &ylab[i],
            [x0 - 0.4 * em, ypos[i]],
            HAlign::Right,
            VAlign::Middle,
            false,
            BLACK,
        )?;
    }

    cv.rect(f.rect, None, Some((BLACK, FRAME_WIDTH)))?;

    // Axis labels and title.
    let xc = (x0 + x1) / 2.0;
    let yc = (y0 + y1) / 2.0;
    let xl_y = y1 + 0.45 * em + p.tick_height + 0.35 * em;
    cv.text(
        &p.x_label,
        [xc, xl_y],
        HAlign::Center,
        VAlign::Top,
        false,
        BLACK,
    )?;
    let yl_x = x0 - 0.4 * em - p.y_tick_width - 0.4 * em - p.y_label.height();
    cv.text(
        &p.y_label,
        [yl_x, yc],
        HAlign::Center,
        VAlign::Top,
        true,
        BLACK,
    )?;
    cv.text(
        &p.title,
        [xc, y0 - 0.45 * em],
        HAlign::Center,
        VAlign::Bottom,
        false,
        BLACK,
    )?;
    Ok(())
}

/// A drawn reference line (screen polyline) and its label's box.
type DrawnRefLine = (Vec<[f64; 2]>, [f64; 4]);

/// A dashed line across the box and its label; returns the line and the
/// label's box (screen), or `None` if the line is outside the range.
fn draw_ref_line<DB: DrawingBackend>(
    cv: &Canvas<DB>,
    f: &Frame,
    r: &crate::model::RefLine,
    em: f64,
) -> Result<Option<DrawnRefLine>, PlotError> {
    let style = r
        .style
        .clone()
        .unwrap_or_else(|| Style::line(Dash::Dashed, 0.35, 1.1));
    let [x0, y0, x1, y1] = f.rect;
    let color = style.color.rgb();
    let label = Layout::new(&r.label, em);
    match r.orientation {
        Orientation::Horizontal => {
            let u = f.y.unit(r.value);
            if !(0.0..=1.0).contains(&u) {
                return Ok(None);
            }
            let y = y1 - u * (y1 - y0);
            stroke::dashed(
                cv,
                &[[x0, y], [x1, y]],
                style.dash,
                color,
                style.width,
                f.rect,
            )?;
            // Above the line, at its right end; below it if there is no room.
            let (ty, v) = if y - y0 > label.height() + 0.5 * em {
                (y - 0.25 * em, VAlign::Bottom)
            } else {
                (y + 0.25 * em, VAlign::Top)
            };
            let at = [x1 - 0.8 * em, ty];
            cv.text(&label, at, HAlign::Right, v, false, color)?;
            Ok(Some((
                vec![[x0, y], [x1, y]],
                label.bbox(at, HAlign::Right, v),
            )))
        }
        Orientation::Vertical => {
            let u = f.x.unit(r.value);
            if !(0.0..=1.0).contains(&u) {
                return Ok(None);
            }
            let x = x0 + u * (x1 - x0);
            stroke::dashed(
                cv,
                &[[x, y1], [x, y0]],
                style.dash,
                color,
                style.width,
                f.rect,
            )?;
            // Beside the line, clear of the frame's top edge and ticks.
            let (tx, h) = if x1 - x > label.width + 1.2 * em {
                (x + 0.4 * em, HAlign::Left)
            } else {
                (x - 0.4 * em, HAlign::Right)
            };
            let at = [tx, y0 + 0.8 * em];
            cv.text(&label, at, h, VAlign::Top, false, color)?;
            Ok(Some((
                vec![[x, y1], [x, y0]],
                label.bbox(at, h, VAlign::Top),
            )))
        }
    }
}

/// Draws a curve (line with stability dashes, then markers) and returns its
/// visible screen polyline for legend placement.
fn draw_curve<DB: DrawingBackend>(
    cv: &Canvas<DB>,
    f: &Frame,
    c: &Curve,
    style: &Style,
) -> Result<Vec<[f64; 2]>, PlotError> {
    let screen: Vec<[f64; 2]> = c.points.iter().map(|&p| f.px(p)).collect();
    let color = style.color.rgb();
    if style.width > 0.0 {
        match &c.stable {
            Some(stable) if stable.iter().any(|s| !s) => {
                // Runs of segments of one kind; a segment is unstable when
                // both of its end points are.
                let mut runs: Vec<(bool, Vec<[f64; 2]>)> = Vec::new();
                for i in 0..screen.len().saturating_sub(1) {
                    let unstable = !stable[i] && !stable[i + 1];
                    match runs.last_mut() {
                        Some((u, pts)) if *u == unstable => pts.push(screen[i + 1]),
                        _ => runs.push((unstable, vec![screen[i], screen[i + 1]])),
                    }
                }
                for (unstable, pts) in runs {
                    let dash = if unstable {
                        style.dash.unstable_counterpart()
                    } else {
                        style.dash
                    };
                    stroke::dashed(cv, &pts, dash, color, style.width, f.rect)?;
                }
            }
            _ => stroke::dashed(cv, &screen, style.dash, color, style.width, f.rect)?,
        }
    }
    if let Some(m) = &style.marker {
        let visible: Vec<[f64; 2]> = screen
            .iter()
            .map(|&p| if inside(p, f.rect) { p } else { [f64::NAN; 2] })
            .collect();
        for i in marker::marked_points(&visible, m.every_px.max(0.0)) {
            marker::draw(cv, m, visible[i], color)?;
        }
    }
    Ok(screen
        .into_iter()
        .map(|p| if inside(p, f.rect) { p } else { [f64::NAN; 2] })
        .collect())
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
    fn fitted_height_gives_a_box_with_the_data_aspect() {
        let shape = crate::Shape {
            j: 1.0,
            drop: vec![[0.0, 0.2], [0.3, 0.0]],
            wet: vec![[0.0, -0.05], [0.3, 0.0]],
            dry: vec![[0.3, 0.0], [1.0, 0.0]],
            ..crate::Shape::default()
        };
        let mut ax = crate::shape_axes(&[shape], false);
        ax.title = "(a)".into();
        let em = 16.0;
        let h = fitted_height(&ax, 800.0, 400.0, em, "t").unwrap().unwrap();
        let xs = scale(&ax, 0, "t").unwrap();
        let ys = scale(&ax, 1, "t").unwrap();
        let p = place(&ax, [0.0, 0.0, 800.0, h], em, xs, ys, "t").unwrap();
        let [x0, y0, x1, y1] = p.frame.rect;
        let px_per_x = (x1 - x0) / (p.frame.x.hi - p.frame.x.lo);
        let px_per_y = (y1 - y0) / (p.frame.y.hi - p.frame.y.lo);
        assert!(
            (px_per_x / px_per_y - 1.0).abs() < 1e-9,
            "{px_per_x} {px_per_y}"
        );
        // The box fills the cell's width (less margins): nothing was shrunk.
        assert!(x1 - x0 > 800.0 - 8.0 * em, "{x0} {x1}");
        // Any cell size keeps the aspect, by shrinking the box or widening a range.
        for (w, h) in [(800.0, 800.0), (900.0, 200.0)] {
            let p = place(&ax, [0.0, 0.0, w, h], em, xs, ys, "t").unwrap();
            let [x0, y0, x1, y1] = p.frame.rect;
            let ax_ = (x1 - x0) / (p.frame.x.hi - p.frame.x.lo);
            let ay_ = (y1 - y0) / (p.frame.y.hi - p.frame.y.lo);
            assert!((ax_ / ay_ - 1.0).abs() < 1e-9);
        }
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
