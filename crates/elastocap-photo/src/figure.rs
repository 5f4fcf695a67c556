//! The per-frame figure of a fit: (a) the photograph in grey around the
//! drop with the sub-pixel edge points, the fitted outline, the needle
//! walls and tip or the baseline, the apex, and the fitted numbers in the
//! key; (b) the orthogonal residuals along the outline (px) against the
//! arclength from the apex (left of the axis negative), the outliers left
//! out marked. Image coordinates: x the column, y the row counted up from
//! the frame's bottom row (the figure is upright as the photograph).

use std::collections::HashSet;

use elastocap_image::{Baseline, Branch, Frame, Needle, Outline, Point};
use elastocap_plot::{
    Axes, Color, Curve, Dash, Figure, LegendPosition, Marker, MarkerShape, Raster, RefLine, Style,
};

use crate::result::{Estimate, FrameResult};
use crate::DropFit;

/// The photograph shown is at most this many px a side (box-averaged down).
pub const MAX_PICTURE_PX: usize = 1200;

const EDGE: [u8; 3] = [0xE6, 0x9F, 0x00];
const FIT: [u8; 3] = [0x00, 0x72, 0xB2];
const NEEDLE: [u8; 3] = [0x00, 0x9E, 0x73];
const BASE: [u8; 3] = [0xCC, 0x79, 0xA7];
const OUTLIER: [u8; 3] = [0xD5, 0x5E, 0x00];

/// Frame px to the figure's coordinates (y up from the bottom row).
fn up(frame_h: usize, p: Point) -> [f64; 2] {
    [p.x, (frame_h as f64 - 1.0) - p.y]
}

/// The region shown: every outline point, 12% margin, inside the frame
/// (columns `c0..c1`, rows `r0..r1`).
fn region(frame: &Frame, outline: &Outline) -> [usize; 4] {
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &outline.points {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    let (w, h) = (frame.width(), frame.height());
    if !(x0.is_finite() && y0.is_finite() && x1 > x0 && y1 > y0) {
        return [0, 0, w, h];
    }
    let m = 0.12 * (x1 - x0).max(y1 - y0) + 4.0;
    let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64) as usize;
    let c = [
        clamp((x0 - m).floor(), w),
        clamp((y0 - m).floor(), h),
        clamp((x1 + m).ceil() + 1.0, w),
        clamp((y1 + m).ceil() + 1.0, h),
    ];
    if c[2] <= c[0] + 1 || c[3] <= c[1] + 1 {
        [0, 0, w, h]
    } else {
        c
    }
}

/// The frame's pixels in `[c0, r0, c1, r1)` as grey levels, box-averaged by
/// a whole factor so that no side exceeds [`MAX_PICTURE_PX`].
pub fn picture(frame: &Frame, region: [usize; 4]) -> Raster {
    let [c0, r0, c1, r1] = region;
    let (w, h) = (c1 - c0, r1 - r0);
    let f = w.max(h).div_ceil(MAX_PICTURE_PX).max(1);
    let (pw, ph) = (w / f, h / f);
    let mut grey = Vec::with_capacity(pw * ph);
    for j in 0..ph {
        for i in 0..pw {
            let mut s = 0.0f32;
            for dj in 0..f {
                for di in 0..f {
                    s += frame.at(c0 + i * f + di, r0 + j * f + dj);
                }
            }
            let v = s / (f * f) as f32;
            grey.push((v.clamp(0.0, 1.0) * 255.0).round() as u8);
        }
    }
    let fh = frame.height() as f64;
    let (x0, x1) = (c0 as f64 - 0.5, (c0 + pw * f) as f64 - 0.5);
    // rows r0 .. r0 + ph f (top to bottom) -> y up from the bottom row
    let (ytop, ybot) = (fh - 0.5 - r0 as f64, fh - 0.5 - (r0 + ph * f) as f64);
    Raster {
        width: pw,
        height: ph,
        grey,
        extent: [x0, ybot, x1, ytop],
    }
}

/// `value ± se`, both to the standard error's second significant digit
/// (at least `digits` decimals).
fn pm(e: Option<Estimate>, digits: usize) -> Option<String> {
    e.map(|e| {
        if e.std_error == 0.0 {
            return format!("{}", e.value);
        }
        let d = if e.std_error > 0.0 && e.std_error.is_finite() {
            (1.0 - e.std_error.log10().floor()).clamp(0.0, 10.0) as usize
        } else {
            digits
        };
        let d = d.max(digits);
        format!("{:.d$} ± {:.d$}", e.value, e.std_error)
    })
}

/// The key's lines: the fitted numbers with their standard errors.
fn numbers(r: &FrameResult) -> Vec<String> {
    let mut out = Vec::new();
    let mut add = |label: &str, e: Option<Estimate>, digits: usize, unit: &str| {
        if let Some(t) = pm(e, digits) {
            out.push(format!("{label} = {t}{unit}"));
        }
    };
    add("$γ$", r.surface_tension_mn_m, 0, " mN/m");
    add("$θ$", r.contact_angle_deg, 0, "°");
    add("$V$", r.volume_ul, 0, " µL");
    add("$A$", r.area_mm2, 0, " mm²");
    add("Bond", r.bond, 0, "");
    add("Wo", r.worthington, 0, "");
    add("$b_0$", r.apex_radius_px, 0, " px");
    add("tilt", r.tilt_deg, 0, "°");
    let mut held = Vec::new();
    for (name, p) in r.parameters.iter().flatten() {
        let (name, value, se, unit) = match &p.si {
            Some(si) => (
                si.name.as_str(),
                si.value,
                si.std_error,
                format!(" {}", si.unit),
            ),
            None => (name.as_str(), p.value, p.std_error, String::new()),
        };
        match se {
            Some(e) => add(name, Some(Estimate::new(value, e)), 0, &unit),
            None => held.push(format!("{name} = {value}{unit} (at a bound)")),
        }
    }
    out.extend(held);
    if let Some(t) = pm(r.px_per_mm, 0) {
        out.push(format!("scale {t} px/mm"));
    }
    if let Some(rms) = r.residual_rms_px {
        out.push(format!(
            "rms {rms:.3} px, {} points ({} outliers)",
            r.points.unwrap_or(0),
            r.outliers.unwrap_or(0)
        ));
    }
    out
}

fn key(label: impl Into<String>) -> Curve {
    Curve::key(
        label,
        Style {
            width: 0.0,
            ..Style::default()
        },
    )
}

/// The figure of one frame: its outline, and the fit when there is one
/// (`result`'s numbers in the key; a failed fit's reason instead).
pub fn frame_figure(
    frame: &Frame,
    outline: &Outline,
    fit: Option<&DropFit>,
    result: &FrameResult,
) -> Figure {
    let fh = frame.height();
    let reg = region(frame, outline);
    let pic = picture(frame, reg);
    let [ex0, ey0, ex1, ey1] = pic.extent;
    let mut ax = Axes::new("$x$ (px)", "$y$ (px, up from the bottom row)");
    ax.equal_aspect = true;
    ax.x_range = Some([ex0, ex1]);
    ax.y_range = Some([ey0, ey1]);
    ax.image = Some(pic);
    ax.legend = LegendPosition::None;
    let mut legend = Vec::new();
    edge_points(&mut ax, &mut legend, outline, fit, fh);
    if let Some(n) = &outline.needle {
        needle(&mut ax, &mut legend, outline, n, fh);
    }
    if let Some(b) = &outline.baseline {
        baseline(&mut ax, &mut legend, b, reg, fh);
    }
    let mut panels = vec![ax];
    if let Some(f) = fit {
        panels.push(residual_axes(f, outline));
    }
    // the fitted numbers, or the reason
    let mut lines = vec![format!("{}: {}", result.image, result.status)];
    match result.status.as_str() {
        "converged" => lines.extend(numbers(result)),
        _ => lines.push(result.message.clone().unwrap_or_default()),
    }
    legend.extend(lines.into_iter().map(key));
    let n = panels.len();
    Figure {
        legend,
        panel_labels: n > 1,
        ..Figure::grid(panels, n, 1)
    }
}

/// The edge points: the drop's (inliers), the outliers, the rest of the
/// scene; and the fitted profile over them. `fh`: the frame's height.
fn edge_points(
    ax: &mut Axes,
    legend: &mut Vec<Curve>,
    outline: &Outline,
    fit: Option<&DropFit>,
    fh: usize,
) {
    let inliers: HashSet<(u64, u64)> = fit
        .map(|f| {
            f.fit
                .model
                .points
                .iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect()
        })
        .unwrap_or_default();
    // edge points: the drop's (inliers), the outliers, the rest of the scene
    let dot = |color: [u8; 3], shape: MarkerShape, size: f64| {
        Style::markers(Marker {
            shape,
            size,
            filled: true,
            every_pt: 3.0,
        })
        .with_color(Color::Rgb(color))
    };
    let mut drop_pts = Vec::new();
    let mut out_pts = Vec::new();
    let mut scene_pts = Vec::new();
    for p in &outline.points {
        let q = up(fh, p.point());
        if p.branch.is_drop() {
            if fit.is_none() || inliers.contains(&(p.x.to_bits(), p.y.to_bits())) {
                drop_pts.push(q);
            } else {
                out_pts.push(q);
            }
        } else if p.branch != Branch::Mirror {
            scene_pts.push(q);
        }
    }
    ax.curves.push(Curve {
        points: drop_pts,
        style: Some(dot(EDGE, MarkerShape::Circle, 0.9)),
        ..Curve::default()
    });
    legend.push(Curve::key(
        "edge points",
        dot(EDGE, MarkerShape::Circle, 2.0),
    ));
    if !scene_pts.is_empty() {
        ax.curves.push(Curve {
            points: scene_pts,
            style: Some(dot(NEEDLE, MarkerShape::Circle, 0.9)),
            ..Curve::default()
        });
    }
    if let Some(f) = fit {
        let line = Style::line(Dash::Solid, 0.0, 0.8).with_color(Color::Rgb(FIT));
        ax.curves.push(Curve {
            points: f.outline_px(1.0).into_iter().map(|p| up(fh, p)).collect(),
            style: Some(line.clone()),
            ..Curve::default()
        });
        legend.push(Curve::key("fitted profile", line));
    }
    if !out_pts.is_empty() {
        let x = Style::markers(Marker {
            shape: MarkerShape::Cross,
            size: 3.0,
            filled: false,
            every_pt: 0.0,
        })
        .with_color(Color::Rgb(OUTLIER));
        ax.curves.push(Curve {
            points: out_pts,
            style: Some(x.clone()),
            ..Curve::default()
        });
        legend.push(Curve::key("outliers (left out)", x));
    }
}

/// The part of `line` that `pts` cover, drawn up from the bottom row
/// (`fh`: the frame's height); empty when they cover none.
fn span(line: &elastocap_image::Line, pts: &[Point], fh: usize) -> Vec<[f64; 2]> {
    let ts: Vec<f64> = pts
        .iter()
        .map(|p| (*p - line.point).dot(line.dir))
        .collect();
    let (a, b) = ts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, &t| {
        (m.0.min(t), m.1.max(t))
    });
    if a.is_finite() && b > a {
        vec![up(fh, line.at(a)), up(fh, line.at(b))]
    } else {
        Vec::new()
    }
}

/// The needle's walls over their visible length, its tip.
fn needle(ax: &mut Axes, legend: &mut Vec<Curve>, outline: &Outline, n: &Needle, fh: usize) {
    let wall = Style::line(Dash::Dashed, 0.0, 0.8).with_color(Color::Rgb(NEEDLE));
    for (line, b) in [
        (&n.left, Branch::NeedleLeft),
        (&n.right, Branch::NeedleRight),
    ] {
        let pts: Vec<Point> = outline.branch(b).map(|p| p.point()).collect();
        let seg = span(line, &pts, fh);
        if !seg.is_empty() {
            ax.curves.push(Curve {
                points: seg,
                style: Some(wall.clone()),
                ..Curve::default()
            });
        }
    }
    let tip = Style::line(Dash::Solid, 0.0, 0.6)
        .with_color(Color::Rgb(NEEDLE))
        .with_marker(Marker {
            shape: MarkerShape::Plus,
            size: 4.0,
            filled: false,
            every_pt: 0.0,
        });
    ax.curves.push(Curve {
        points: vec![
            up(fh, n.contact_left),
            up(fh, n.tip),
            up(fh, n.contact_right),
        ],
        style: Some(tip),
        ..Curve::default()
    });
    legend.push(Curve::key(
        format!("needle walls, tip ({:.2} px wide)", n.diameter_px),
        wall,
    ));
}

/// The baseline across the region `reg`.
fn baseline(ax: &mut Axes, legend: &mut Vec<Curve>, b: &Baseline, reg: [usize; 4], fh: usize) {
    let base = Style::line(Dash::DashDot, 0.0, 0.8).with_color(Color::Rgb(BASE));
    let (cx0, cx1) = (reg[0] as f64, reg[2] as f64 - 1.0);
    let dir = b.line.dir;
    if dir.x.abs() > 1e-9 {
        let at = |x: f64| b.line.at((x - b.line.point.x) / dir.x);
        ax.curves.push(Curve {
            points: vec![up(fh, at(cx0)), up(fh, at(cx1))],
            style: Some(base.clone()),
            ..Curve::default()
        });
    }
    legend.push(Curve::key(
        if b.mirror {
            "baseline (mirror plane)"
        } else {
            "baseline"
        },
        base,
    ));
}

/// The figure of a membrane frame: [`frame_figure`]'s photograph, edge
/// points and key, with the fitted drop meridian and the band's two
/// envelopes drawn over them.
pub fn membrane_figure(
    frame: &Frame,
    outline: &Outline,
    fit: &crate::membrane::MembraneFit,
    result: &FrameResult,
) -> Figure {
    let mut fig = frame_figure(frame, outline, None, result);
    let fh = frame.height();
    let line = Style::line(Dash::Solid, 0.0, 0.8).with_color(Color::Rgb(FIT));
    for c in &fit.curves_px {
        fig.panels[0].curves.push(Curve {
            points: c.iter().map(|p| up(fh, *p)).collect(),
            style: Some(line.clone()),
            ..Curve::default()
        });
    }
    fig.legend
        .insert(1, Curve::key("fitted drop and membrane", line));
    fig
}

/// The residual panel: every drop point's orthogonal distance to the
/// fitted profile against its foot's arclength from the apex.
fn residual_axes(f: &DropFit, outline: &Outline) -> Axes {
    let x = &f.x;
    let (a, d, rt) = crate::residuals::frame(x);
    let b0 = x[2];
    let zeta = match f.fit.model.side {
        crate::profile::Side::Pendant => -1.0,
        crate::profile::Side::Sessile => 1.0,
    };
    let p = &f.fit.eval.profile;
    let inliers: HashSet<(u64, u64)> = f
        .fit
        .model
        .points
        .iter()
        .map(|q| (q.x.to_bits(), q.y.to_bits()))
        .collect();
    let (mut inl, mut outl) = (Vec::new(), Vec::new());
    for e in outline.drop_points() {
        let q = e.point() - a;
        let (u, v) = (q.dot(rt), q.dot(d));
        let su = if u >= 0.0 { 1.0 } else { -1.0 };
        let foot = p.foot(su * u / b0, zeta * v / b0);
        let pt = [su * foot.node.s * b0, b0 * foot.d];
        if inliers.contains(&(e.x.to_bits(), e.y.to_bits())) {
            inl.push(pt);
        } else {
            outl.push(pt);
        }
    }
    // the residuals in outline order, broken across the apex (sign change)
    inl.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut ax = Axes::new(
        "arclength from the apex (px; left of the axis negative)",
        "residual (px, + outside)",
    );
    ax.aspect = Some(0.3);
    ax.legend = LegendPosition::None;
    ax.curves.push(Curve {
        points: inl,
        style: Some(Style::line(Dash::Solid, 0.0, 0.5).with_color(Color::Rgb(FIT))),
        ..Curve::default()
    });
    if !outl.is_empty() {
        ax.curves.push(Curve {
            points: outl,
            style: Some(
                Style::markers(Marker {
                    shape: MarkerShape::Cross,
                    size: 3.0,
                    filled: false,
                    every_pt: 0.0,
                })
                .with_color(Color::Rgb(OUTLIER)),
            ),
            ..Curve::default()
        });
    }
    ax.ref_lines.push(RefLine::horizontal(0.0, ""));
    ax
}
