//! Finding the outline: the settings, the choice of what the frame shows,
//! and the assembly of the typed [`Outline`].

use std::ops::{Add, Sub};
use std::path::Path;

use crate::corners::{corners, extrapolate_to_line, index_at};
use crate::edges::{find_edges, Edge, EdgeChain, EdgeMap};
use crate::error::ImageError;
use crate::frame::Frame;
use crate::geometry::{fit_line, fit_poly, Line, Point};
use crate::outline::{
    Axis, Baseline, Branch, DropKind, EdgePoint, EdgeStats, Needle, Outline, Scale, ScaleSource,
};
use crate::read::{read_frame, ReadLimits};
use crate::refine::StepSettings;
use crate::roi::Roi;

mod membrane;
mod pendant;
mod sessile;

/// What the caller expects the frame to show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Expect {
    /// Decide from where the silhouette meets the frame's edges (default):
    /// only the top edge -> pendant; left and right and bottom -> sessile on
    /// a dark substrate; left and right only -> membrane; none -> sessile
    /// with its mirror image.
    #[default]
    Auto,
    /// A pendant drop on a needle.
    Pendant,
    /// A sessile drop on a rigid plane.
    Sessile,
    /// A drop on or under a membrane.
    Membrane,
}

/// The outline finder's settings. Every field has a documented default
/// (`OutlineSettings::default()`); lengths in px.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlineSettings {
    /// What the frame shows. Default [`Expect::Auto`].
    pub expect: Expect,
    /// Search only this region. Default: the whole frame.
    pub roi: Option<Roi>,
    /// The needle's outer diameter, mm: the scale from the walls' separation. Default none.
    pub needle_diameter_mm: Option<f64>,
    /// A given scale, px per mm (instead of the needle's). Default none.
    pub px_per_mm: Option<f64>,
    /// The step-profile fit. Default [`StepSettings::default`].
    pub step: StepSettings,
    /// Least relative contrast between drop and background. Default 0.15.
    pub min_contrast: f64,
    /// Turning angle that marks a corner, degrees. Default 8.
    pub corner_deg: f64,
    /// Arclength over which the turning angle is measured, px. Default 6.
    pub corner_window_px: f64,
    /// Points closer than this (arclength) to a corner are not used, px. Default 6.
    pub corner_exclusion_px: f64,
    /// A needle wall's points lie within this of its line, px. Default 0.35.
    pub wall_tolerance_px: f64,
    /// Least number of drop points. Default 40.
    pub min_drop_points: usize,
}

impl Default for OutlineSettings {
    fn default() -> OutlineSettings {
        OutlineSettings {
            expect: Expect::Auto,
            roi: None,
            needle_diameter_mm: None,
            px_per_mm: None,
            step: StepSettings::default(),
            min_contrast: 0.15,
            corner_deg: 8.0,
            corner_window_px: 6.0,
            corner_exclusion_px: 6.0,
            wall_tolerance_px: 0.35,
            min_drop_points: 40,
        }
    }
}

impl OutlineSettings {
    fn check(&self, image: &str) -> Result<(), ImageError> {
        let bad = |field: &'static str, value: f64, allowed: &str| ImageError::Setting {
            image: image.to_string(),
            field,
            value: value.to_string(),
            allowed: allowed.to_string(),
        };
        if let Some(d) = self.needle_diameter_mm {
            if !(d > 0.0 && d < 1e3) {
                return Err(bad(
                    "needle_diameter_mm",
                    d,
                    "a diameter in mm, 0 < d < 1000",
                ));
            }
        }
        if let Some(s) = self.px_per_mm {
            if !(s > 0.0 && s < 1e7) {
                return Err(bad("px_per_mm", s, "a scale in px/mm, 0 < s < 1e7"));
            }
            if self.needle_diameter_mm.is_some() {
                return Err(bad(
                    "px_per_mm",
                    s,
                    "give either px_per_mm or needle_diameter_mm, not both",
                ));
            }
        }
        let checks: [(&'static str, f64, f64, f64); 8] = [
            ("min_contrast", self.min_contrast, 0.01, 1.0),
            ("corner_deg", self.corner_deg, 1.0, 90.0),
            ("corner_window_px", self.corner_window_px, 2.0, 50.0),
            ("corner_exclusion_px", self.corner_exclusion_px, 0.0, 100.0),
            ("wall_tolerance_px", self.wall_tolerance_px, 0.05, 5.0),
            ("step.half_along", self.step.half_along, 0.5, 10.0),
            ("step.half_across", self.step.half_across, 2.0, 12.0),
            ("step.max_width", self.step.max_width, 0.3, 10.0),
        ];
        for (f, v, lo, hi) in checks {
            if !(v >= lo && v <= hi) {
                return Err(bad(f, v, &format!("{lo} to {hi}")));
            }
        }
        Ok(())
    }
}

/// Read `path` and find its outline.
pub fn read_outline(
    path: impl AsRef<Path>,
    limits: &ReadLimits,
    settings: &OutlineSettings,
) -> Result<Outline, ImageError> {
    let frame = read_frame(path, limits)?;
    find_outline(&frame, settings)
}

/// Find the outline of the drop in `frame`.
pub fn find_outline(frame: &Frame, settings: &OutlineSettings) -> Result<Outline, ImageError> {
    let name = frame.name().to_string();
    settings.check(&name)?;
    let cropped;
    let (work, dx, dy) = match &settings.roi {
        Some(r) => {
            cropped = frame.crop(r)?;
            (&cropped, r.x as f64, r.y as f64)
        }
        None => (frame, 0.0, 0.0),
    };
    let map = find_edges(work, &settings.step, settings.min_contrast)?;
    let kind = match settings.expect {
        Expect::Pendant => DropKind::Pendant,
        Expect::Sessile => DropKind::Sessile,
        Expect::Membrane => DropKind::Membrane,
        Expect::Auto => auto_kind(&map, &name)?,
    };
    let ctx = Ctx {
        s: settings,
        name: &name,
        map: &map,
    };
    let mut out = match kind {
        DropKind::Pendant => ctx.pendant()?,
        DropKind::Sessile => ctx.sessile()?,
        DropKind::Membrane => ctx.membrane()?,
    };
    out.frame_size = [frame.width(), frame.height()];
    out.roi = settings.roi;
    out.scale = match (settings.px_per_mm, settings.needle_diameter_mm, &out.needle) {
        (Some(s), _, _) => Some(Scale { px_per_mm: s, std_error: 0.0, source: ScaleSource::Given }),
        (None, Some(d), Some(n)) => Some(Scale {
            px_per_mm: n.diameter_px / d,
            std_error: n.diameter_error_px / d,
            source: ScaleSource::Needle { diameter_mm: d },
        }),
        (None, Some(_), None) => {
            return Err(ImageError::NoNeedle {
                image: name,
                detail: "needle_diameter_mm was given but no needle (two parallel walls from the top edge) is in the frame".into(),
            })
        }
        _ => None,
    };
    if dx != 0.0 || dy != 0.0 {
        translate(&mut out, Point::new(dx, dy));
    }
    Ok(out)
}

fn auto_kind(map: &EdgeMap, name: &str) -> Result<DropKind, ImageError> {
    let main = &map.pieces[0];
    let [top, bottom, left, right] = main.touches;
    Ok(match (top, bottom, left, right) {
        (true, false, false, false) => DropKind::Pendant,
        (_, true, true, true) => DropKind::Sessile,
        (_, false, true, true) => DropKind::Membrane,
        (false, false, false, false) => DropKind::Sessile,
        _ => {
            let side = if bottom {
                "bottom"
            } else if left {
                "left"
            } else if right {
                "right"
            } else {
                "top"
            };
            return Err(ImageError::DropCut {
                image: name.to_string(),
                side,
            });
        }
    })
}

struct Ctx<'a> {
    s: &'a OutlineSettings,
    name: &'a str,
    map: &'a EdgeMap,
}

/// Which frame edge a chain's end lies at (within `tol` of the cut margin).
fn edge_of(p: Point, w: usize, h: usize, tol: f64) -> Option<&'static str> {
    if p.y < tol {
        Some("top")
    } else if p.y > h as f64 - 1.0 - tol {
        Some("bottom")
    } else if p.x < tol {
        Some("left")
    } else if p.x > w as f64 - 1.0 - tol {
        Some("right")
    } else {
        None
    }
}

impl Ctx<'_> {
    fn margin(&self) -> f64 {
        self.s.step.half_along.hypot(self.s.step.half_across) + 1.0
    }
    fn end_tol(&self) -> f64 {
        self.margin() + 4.0
    }

    fn stats(&self, points: &[EdgePoint], near_corners: usize) -> EdgeStats {
        let mut sig: Vec<f64> = points
            .iter()
            .filter(|p| p.branch.is_drop())
            .map(|p| p.sigma)
            .collect();
        sig.sort_by(f64::total_cmp);
        EdgeStats {
            threshold: self.map.threshold,
            contrast: self.map.contrast,
            background_variation: self.map.background.variation,
            blur_px: self.map.blur,
            noise: self.map.noise,
            median_sigma_px: sig.get(sig.len() / 2).copied().unwrap_or(f64::NAN),
            rejected: self.map.rejected,
            near_corners,
            correlation_length_px: 2.0 * self.s.step.half_along,
        }
    }

    fn no_baseline(&self) -> ImageError {
        ImageError::NoBaseline {
            image: self.name.to_string(),
            detail: "the outline shows no corner (contact point) on both sides of the drop: neither a substrate line nor a mirror image".into(),
        }
    }

    fn too_few(&self, found: usize) -> ImageError {
        ImageError::TooFewEdgePoints {
            image: self.name.to_string(),
            found,
            min: self.s.min_drop_points,
        }
    }

    /// A needle apart from the drop (entering from the top edge and leaving
    /// by it, both ends straight): its walls for the scale.
    fn dosing_needle(&self, drop: &EdgeChain) -> Option<Needle> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        let c = self.map.chains.iter().find(|c| {
            !std::ptr::eq(*c, drop)
                && !c.closed
                && edge_of(c.edges[0].p, w, h, tol) == Some("top")
                && edge_of(c.edges[c.edges.len() - 1].p, w, h, tol) == Some("top")
        })?;
        let fwd: Vec<Point> = c.edges.iter().map(|x| x.p).collect();
        let rev: Vec<Point> = fwd.iter().rev().copied().collect();
        let (na, fa) = grow_wall(&fwd, self.s.wall_tolerance_px, 0.0)?;
        let (nb, fb) = grow_wall(&rev, self.s.wall_tolerance_px, 0.0)?;
        let down = Point::new(0.0, 1.0);
        let fix = |mut l: Line| {
            if l.dir.dot(down) < 0.0 {
                l.dir = l.dir.scale(-1.0);
            }
            l
        };
        let (la, lb) = (fix(fa.line), fix(fb.line));
        let ang = la.dir.cross(lb.dir).asin().to_degrees();
        if ang.abs() > 1.5 {
            return None;
        }
        let (left, right) = if la.point.x < lb.point.x {
            (la, lb)
        } else {
            (lb, la)
        };
        let dir = la.dir.add(lb.dir).unit();
        let axis = Line {
            point: la.point.add(lb.point).scale(0.5),
            dir,
        };
        let ea = fwd[na - 1];
        let eb = rev[nb - 1];
        let tip = axis.at(0.5 * (ea.sub(axis.point).dot(dir) + eb.sub(axis.point).dot(dir)));
        Some(Needle {
            left,
            right,
            axis,
            diameter_px: 0.5 * (la.offset(lb.point).abs() + lb.offset(la.point).abs()),
            diameter_error_px: fa.offset_error.hypot(fb.offset_error),
            wall_angle_deg: ang,
            contact_left: if left == la { ea } else { eb },
            contact_right: if left == la { eb } else { ea },
            tip,
            wall_length_px: [wall_len(&fwd[..na]), wall_len(&rev[..nb])],
        })
    }
}

/// The first (or, `from_end`, the last) `span` px of uncrowded points of `e`.
fn clean_run(e: &[Edge], span: f64, from_end: bool) -> Vec<Edge> {
    let it: Box<dyn Iterator<Item = &Edge>> = if from_end {
        Box::new(e.iter().rev())
    } else {
        Box::new(e.iter())
    };
    let mut out: Vec<Edge> = Vec::new();
    for x in it.filter(|x| !x.crowded) {
        if let Some(f) = out.first() {
            if (x.s - f.s).abs() > span {
                break;
            }
        }
        out.push(*x);
    }
    if from_end {
        out.reverse();
    }
    out
}

/// `e` walked backwards, arclength recomputed.
fn reversed(e: &[Edge]) -> Vec<Edge> {
    let mut out: Vec<Edge> = e.iter().rev().copied().collect();
    let mut s = 0.0;
    for k in 0..out.len() {
        if k > 0 {
            s += out[k].p.sub(out[k - 1].p).norm();
        }
        out[k].s = s;
    }
    out
}

/// The closed chain `e` started at its lowest point, arclength recomputed.
fn rotate_to_lowest(e: &[Edge]) -> Vec<Edge> {
    let k0 = (0..e.len())
        .max_by(|&a, &b| e[a].p.y.total_cmp(&e[b].p.y))
        .unwrap_or(0);
    let mut out: Vec<Edge> = e[k0..].iter().chain(e[..k0].iter()).copied().collect();
    let mut s = 0.0;
    for k in 0..out.len() {
        if k > 0 {
            s += out[k].p.sub(out[k - 1].p).norm();
        }
        out[k].s = s;
    }
    out
}

/// How many indices before (wall end, `before`) or after the boundary `at`
/// lie within `ex` arclength of it: a wall point within `ex` of the corner
/// is excluded like the drop's.
fn ex_count(e: &[Edge], _k: usize, at: usize, before: bool, ex: f64) -> usize {
    if before {
        let s = e[at.saturating_sub(1)].s;
        at - index_at(e, s - ex).min(at)
    } else {
        let s = e[at].s;
        index_at(e, s + ex).saturating_sub(at)
    }
}

fn point(e: &Edge, branch: Branch) -> EdgePoint {
    EdgePoint {
        x: e.p.x,
        y: e.p.y,
        nx: e.n.x,
        ny: e.n.y,
        sigma: e.error,
        branch,
    }
}

fn side_of(axis: &Axis, p: Point) -> Branch {
    if axis.to_axis_frame(p).0 < 0.0 {
        Branch::DropLeft
    } else {
        Branch::DropRight
    }
}

fn wall_len(p: &[Point]) -> f64 {
    p.first()
        .zip(p.last())
        .map_or(0.0, |(a, b)| a.sub(*b).norm())
}

/// Grow a straight wall from the start of `pts` (ordered away from the
/// frame's edge) while the points stay within `tol` of the line fitted to
/// them; returns how many points are on the wall and the line fitted to
/// those `exclude` px (arclength) short of its end.
pub(crate) fn grow_wall(
    pts: &[Point],
    tol: f64,
    exclude: f64,
) -> Option<(usize, crate::geometry::LineFit)> {
    let down = Point::new(0.0, 1.0);
    let mut n = 12.min(pts.len());
    if n < 12 {
        return None;
    }
    for _ in 0..40 {
        let fit = fit_line(&pts[..n], down)?;
        let tol = tol.max(3.0 * fit.rms);
        let limit = (2 * n).max(n + 20).min(pts.len());
        let mut run = 0;
        let mut end = limit;
        for (i, p) in pts[..limit].iter().enumerate() {
            if fit.line.offset(*p).abs() > tol {
                run += 1;
                if run == 4 {
                    end = i + 1 - 4;
                    break;
                }
            } else {
                run = 0;
            }
        }
        if end == n || (end < n && end >= 12) {
            n = end;
            if end == limit && limit < pts.len() {
                continue;
            }
            break;
        }
        if end < 12 {
            return None;
        }
        n = end;
    }
    // fit short of the corner
    let mut s = 0.0;
    let mut cut = n;
    for k in (1..n).rev() {
        s += pts[k].sub(pts[k - 1]).norm();
        if s >= exclude {
            cut = k;
            break;
        }
    }
    let m = if exclude > 0.0 { cut } else { n };
    if m < 8 {
        return None;
    }
    let fit = fit_line(&pts[..m], down)?;
    Some((n, fit))
}

/// The apex: the extreme point of `drop` along `sign * axis.down`, refined
/// by a parabola through the points near it in the axis frame.
fn apex_along(drop: &[Edge], axis: &Axis, sign: f64) -> Option<Point> {
    let uv: Vec<(f64, f64)> = drop.iter().map(|e| axis.to_axis_frame(e.p)).collect();
    let (k, &(u0, v0)) = uv
        .iter()
        .enumerate()
        .max_by(|a, b| (sign * a.1 .1).total_cmp(&(sign * b.1 .1)))?;
    let _ = k;
    let width = uv.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max)
        - uv.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let half = (0.12 * width).max(4.0);
    let near: Vec<&(f64, f64)> = uv
        .iter()
        .filter(|p| (p.0 - u0).abs() < half && sign * (v0 - p.1) < half)
        .collect();
    let xs: Vec<f64> = near.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = near.iter().map(|p| p.1).collect();
    let (u, v) = match fit_poly(&xs, &ys, 2) {
        Some(p) if xs.len() >= 5 => {
            // vertex where the slope vanishes (Newton from u0)
            let mut u = u0;
            for _ in 0..5 {
                let d2 = (p.slope(u + 0.5) - p.slope(u - 0.5)).max(-1e9);
                if d2.abs() < 1e-12 {
                    break;
                }
                u -= p.slope(u) / d2;
            }
            if (u - u0).abs() < half {
                (u, p.eval(u))
            } else {
                (u0, v0)
            }
        }
        _ => (u0, v0),
    };
    Some(axis.from_axis_frame(u, v))
}

fn translate(o: &mut Outline, d: Point) {
    for p in &mut o.points {
        p.x += d.x;
        p.y += d.y;
    }
    let mv = |p: &mut Point| *p = p.add(d);
    mv(&mut o.apex);
    mv(&mut o.axis.origin);
    if let Some(n) = &mut o.needle {
        mv(&mut n.left.point);
        mv(&mut n.right.point);
        mv(&mut n.axis.point);
        mv(&mut n.contact_left);
        mv(&mut n.contact_right);
        mv(&mut n.tip);
    }
    if let Some(b) = &mut o.baseline {
        mv(&mut b.line.point);
        mv(&mut b.contact_left);
        mv(&mut b.contact_right);
    }
}

/// The mirror plane: the line across which the reflected `mirror` points
/// fall on the polyline `drop` (least squares, Gauss–Newton in the line's
/// offset and angle from `init`; points more than 3 px off after the first
/// round are left out: a reflection is often dimmer or partly hidden).
fn mirror_plane(drop: &[Point], mirror: &[Point], init: Line) -> Line {
    if drop.len() < 8 || mirror.len() < 8 {
        return init;
    }
    let reflect = |l: &Line, p: Point| {
        let n = l.dir.perp();
        p.sub(n.scale(2.0 * l.offset(p)))
    };
    let dist = |p: Point| -> f64 {
        let mut best = f64::INFINITY;
        for w in drop.windows(2) {
            let (a, b) = (w[0], w[1]);
            let v = b.sub(a);
            let t = (p.sub(a).dot(v) / v.dot(v).max(1e-12)).clamp(0.0, 1.0);
            best = best.min(p.sub(a.add(v.scale(t))).norm());
        }
        best
    };
    let line_of = |q: [f64; 2]| {
        let dir = Point::new(q[1].cos(), q[1].sin());
        Line {
            point: init.point.add(init.dir.perp().scale(q[0])),
            dir,
        }
    };
    let mut q = [0.0, init.dir.y.atan2(init.dir.x)];
    let mut cut = f64::INFINITY;
    for round in 0..12 {
        let l = line_of(q);
        let r0: Vec<f64> = mirror.iter().map(|&p| dist(reflect(&l, p))).collect();
        let use_: Vec<bool> = r0.iter().map(|&r| r < cut).collect();
        let h = [1e-3, 1e-5];
        let mut jac = [[0.0; 2]; 2];
        let mut g = [0.0; 2];
        let mut cols = Vec::new();
        for (a, ha) in h.iter().enumerate() {
            let mut qa = q;
            qa[a] += ha;
            let la = line_of(qa);
            cols.push(
                mirror
                    .iter()
                    .map(|&p| (dist(reflect(&la, p)) - dist(reflect(&l, p))) / ha)
                    .collect::<Vec<f64>>(),
            );
        }
        for k in 0..mirror.len() {
            if !use_[k] {
                continue;
            }
            for a in 0..2 {
                g[a] += cols[a][k] * r0[k];
                for b in 0..2 {
                    jac[a][b] += cols[a][k] * cols[b][k];
                }
            }
        }
        let mut m = [
            jac[0][0] * (1.0 + 1e-6),
            jac[0][1],
            jac[1][0],
            jac[1][1] * (1.0 + 1e-6),
        ];
        let mut rhs = [-g[0], -g[1]];
        let Some(dq) = crate::geometry::solve(&mut m, &mut rhs, 2) else {
            break;
        };
        q[0] += dq[0].clamp(-3.0, 3.0);
        q[1] += dq[1].clamp(-0.02, 0.02);
        if round == 0 {
            cut = 3.0;
        }
        if dq[0].abs() < 1e-5 && dq[1].abs() < 1e-7 && round > 1 {
            break;
        }
    }
    line_of(q)
}
