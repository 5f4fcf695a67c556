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

    /// A pendant drop: one chain enters and leaves at the top edge.
    fn pendant(&self) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        let chain = self
            .map
            .chains
            .iter()
            .find(|c| {
                !c.closed
                    && edge_of(c.edges[0].p, w, h, tol) == Some("top")
                    && edge_of(c.edges[c.edges.len() - 1].p, w, h, tol) == Some("top")
            })
            .ok_or_else(|| {
                // say why: a cut drop or no object from the top
                for c in &self.map.chains {
                    if c.closed {
                        continue;
                    }
                    for e in [c.edges[0].p, c.edges[c.edges.len() - 1].p] {
                        if let Some(side) = edge_of(e, w, h, tol) {
                            if side != "top" {
                                return ImageError::DropCut {
                                    image: self.name.to_string(),
                                    side,
                                };
                            }
                        }
                    }
                }
                ImageError::NoNeedle {
                    image: self.name.to_string(),
                    detail: "no dark object enters from the top edge of the frame (or roi)".into(),
                }
            })?;
        let e = &chain.edges;
        let down = Point::new(0.0, 1.0);
        let fwd: Vec<Point> = e.iter().map(|x| x.p).collect();
        let rev: Vec<Point> = fwd.iter().rev().copied().collect();
        let no_wall = |which: &str| ImageError::NoNeedle {
            image: self.name.to_string(),
            detail: format!("the {which} end of the outline shows no straight wall of >= 12 px"),
        };
        let (na, fa) = grow_wall(&fwd, self.s.wall_tolerance_px, self.s.corner_exclusion_px)
            .ok_or_else(|| no_wall("first"))?;
        let (nb, fb) = grow_wall(&rev, self.s.wall_tolerance_px, self.s.corner_exclusion_px)
            .ok_or_else(|| no_wall("last"))?;
        let ib = e.len() - nb; // first index of the second wall
        if na + 10 >= ib {
            return Err(ImageError::NoDrop {
                image: self.name.to_string(),
                detail: "the dark object from the top edge is straight-walled throughout: a needle with no drop".into(),
            });
        }
        let (mut la, mut lb) = (fa.line, fb.line);
        la.dir = if la.dir.dot(down) < 0.0 {
            la.dir.scale(-1.0)
        } else {
            la.dir
        };
        lb.dir = if lb.dir.dot(down) < 0.0 {
            lb.dir.scale(-1.0)
        } else {
            lb.dir
        };
        let wall_angle = la.dir.cross(lb.dir).asin().to_degrees();
        if wall_angle.abs() > 1.5 {
            return Err(ImageError::NoNeedle {
                image: self.name.to_string(),
                detail: format!("the two walls are {wall_angle:.2} deg apart, not parallel (a needle's walls are)"),
            });
        }
        let a_is_left = la.point.x < lb.point.x;
        // the drop: between the walls, away from the rim corners
        let ex = self.s.corner_exclusion_px;
        let (sa, sb) = (e[na.saturating_sub(1)].s, e[ib].s);
        let d0 = index_at(e, sa + ex);
        let d1 = index_at(e, sb - ex);
        if d1 <= d0 + self.s.min_drop_points {
            return Err(self.too_few(d1.saturating_sub(d0)));
        }
        // a needle with nothing hanging from it: the part between the walls is flat
        {
            let chord = Line {
                point: e[d0].p,
                dir: e[d1 - 1].p.sub(e[d0].p).unit(),
            };
            let bulge = e[d0..d1]
                .iter()
                .map(|x| chord.offset(x.p).abs())
                .fold(0.0, f64::max);
            if bulge < 3.0 {
                return Err(ImageError::NoDrop {
                    image: self.name.to_string(),
                    detail: format!("the needle's end bulges only {bulge:.1} px: a needle with no drop hanging from it"),
                });
            }
        }
        // contact points: each wall line met by its side of the drop
        let span = 24.0;
        let ca = extrapolate_to_line(&e[d0..index_at(e, sa + ex + span)], &la, false)
            .unwrap_or(e[na - 1].p);
        let cb =
            extrapolate_to_line(&e[index_at(e, sb - ex - span)..d1], &lb, true).unwrap_or(e[ib].p);
        let dir = la.dir.add(lb.dir).unit();
        let mid = la.point.add(lb.point).scale(0.5);
        let axis_line = Line { point: mid, dir };
        let diameter = 0.5 * (la.offset(lb.point).abs() + lb.offset(la.point).abs());
        let diameter_error = fa.offset_error.hypot(fb.offset_error);
        let along_tip = 0.5 * (ca.sub(mid).dot(dir) + cb.sub(mid).dot(dir));
        let tip = axis_line.at(along_tip);
        let (left, right, cl, cr, len_l, len_r) = if a_is_left {
            (la, lb, ca, cb, wall_len(&fwd[..na]), wall_len(&rev[..nb]))
        } else {
            (lb, la, cb, ca, wall_len(&rev[..nb]), wall_len(&fwd[..na]))
        };
        let needle = Needle {
            left,
            right,
            axis: axis_line,
            diameter_px: diameter,
            diameter_error_px: diameter_error,
            wall_angle_deg: wall_angle,
            contact_left: cl,
            contact_right: cr,
            tip,
            wall_length_px: [len_l, len_r],
        };
        // the apex: the drop's extreme point along the axis
        let drop = &e[d0..d1];
        let pre_axis = Axis {
            origin: tip,
            down: dir,
        };
        let apex = apex_along(drop, &pre_axis, 1.0).ok_or_else(|| self.too_few(drop.len()))?;
        let axis = Axis {
            origin: apex,
            down: dir,
        };
        let mut points = Vec::with_capacity(e.len());
        let wall_a = if a_is_left {
            Branch::NeedleLeft
        } else {
            Branch::NeedleRight
        };
        let wall_b = if a_is_left {
            Branch::NeedleRight
        } else {
            Branch::NeedleLeft
        };
        let mut near = 0;
        for (k, x) in e.iter().enumerate() {
            let branch = if k + ex_count(e, k, na, true, ex) < na {
                Some(wall_a)
            } else if k >= ib + ex_count(e, k, ib, false, ex) {
                Some(wall_b)
            } else if k >= d0 && k < d1 && !x.crowded {
                Some(side_of(&axis, x.p))
            } else {
                near += 1;
                None
            };
            if let Some(b) = branch {
                points.push(point(x, b));
            }
        }
        let tilt = dir.x.atan2(dir.y).to_degrees();
        Ok(Outline {
            image: self.name.to_string(),
            frame_size: [w, h],
            roi: None,
            kind: DropKind::Pendant,
            stats: self.stats(&points, near),
            points,
            axis,
            tilt_deg: tilt,
            apex,
            apex_visible: true,
            needle: Some(needle),
            baseline: None,
            scale: None,
        })
    }

    /// A sessile drop: its chain meets the substrate line or its mirror
    /// image at two corners, one each side of the apex.
    fn sessile(&self) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        let touches_top = |c: &EdgeChain| {
            !c.closed
                && (edge_of(c.edges[0].p, w, h, tol) == Some("top")
                    || edge_of(c.edges[c.edges.len() - 1].p, w, h, tol) == Some("top"))
        };
        if let Some(halves) = self.needle_halves() {
            return self.sessile_needle_in(halves);
        }
        let chain = self
            .map
            .chains
            .iter()
            .find(|c| !touches_top(c))
            .ok_or_else(|| ImageError::NoDrop {
                image: self.name.to_string(),
                detail: "every outline reaches the top edge: no drop resting on a substrate".into(),
            })?;
        let rotated;
        let e = if chain.closed {
            // a closed outline (drop and mirror image): start at its lowest point
            rotated = rotate_to_lowest(&chain.edges);
            &rotated
        } else {
            &chain.edges
        };
        // the apex: topmost point (the image's up, refined after the baseline is known)
        let top = (0..e.len())
            .min_by(|&a, &b| e[a].p.y.total_cmp(&e[b].p.y))
            .expect("non-empty");
        let cs = corners(e, self.s.corner_window_px, self.s.corner_deg.to_radians());
        let before = cs.iter().copied().filter(|&k| k < top).max();
        let after = cs.iter().copied().filter(|&k| k > top).min();
        let (ka, kb) = match (before, after) {
            (Some(a), Some(b)) => (a, b),
            _ if chain.closed => {
                // no corners (a contact angle near 90 deg above its mirror image):
                // the mirror plane halfway between the apex and the image's apex
                let low = e[0].p;
                let dir = e[top].p.sub(low).perp().unit();
                let l = Line {
                    point: e[top].p.add(low).scale(0.5),
                    dir,
                };
                let cross = |r: std::ops::Range<usize>| {
                    r.clone().find(|&k| {
                        k + 1 < e.len() && (l.offset(e[k].p) > 0.0) != (l.offset(e[k + 1].p) > 0.0)
                    })
                };
                match (cross(0..top), cross(top..e.len())) {
                    (Some(a), Some(b)) => (a, b),
                    _ => return Err(self.no_baseline()),
                }
            }
            _ => return Err(self.no_baseline()),
        };
        let ex = self.s.corner_exclusion_px;
        let span = 24.0;
        let (sa, sb) = (e[ka].s, e[kb].s);
        let d0 = index_at(e, sa + ex);
        let d1 = index_at(e, sb - ex);
        if d1 <= d0 + self.s.min_drop_points {
            return Err(self.too_few(d1.saturating_sub(d0)));
        }
        let drop_a = clean_run(&e[d0..d1], span, false);
        let drop_b = clean_run(&e[d0..d1], span, true);
        let (drop_a, drop_b) = (&drop_a[..], &drop_b[..]);
        // substrate points: the chain beyond the corners, if straight and level with them
        let raw = Line {
            point: e[ka].p,
            dir: e[kb].p.sub(e[ka].p).unit(),
        };
        let beyond_a: Vec<Point> = e[..index_at(e, sa - ex)]
            .iter()
            .filter(|x| !x.crowded)
            .map(|x| x.p)
            .collect();
        let beyond_b: Vec<Point> = e[index_at(e, sb + ex)..]
            .iter()
            .filter(|x| !x.crowded)
            .map(|x| x.p)
            .collect();
        let flat = |pts: &[Point]| {
            pts.len() >= 8
                && pts
                    .iter()
                    .all(|p| raw.offset(*p).abs() < 2.0 + 0.02 * p.sub(raw.point).norm())
        };
        let substrate = !chain.closed && flat(&beyond_a) && flat(&beyond_b);
        let mut base = if substrate {
            let all: Vec<Point> = beyond_a.iter().chain(beyond_b.iter()).copied().collect();
            fit_line(&all, raw.dir).map(|f| f.line).unwrap_or(raw)
        } else {
            // the mirror plane: the line across which the image matches the drop
            let drop: Vec<Point> = e[d0..d1]
                .iter()
                .filter(|x| !x.crowded)
                .map(|x| x.p)
                .collect();
            let mirror: Vec<Point> = beyond_a
                .iter()
                .rev()
                .chain(beyond_b.iter())
                .copied()
                .collect();
            mirror_plane(&drop, &mirror, raw)
        };
        if base.dir.x < 0.0 {
            base.dir = base.dir.scale(-1.0);
        }
        let ca = extrapolate_to_line(drop_a, &base, false).unwrap_or(e[ka].p);
        let cb = extrapolate_to_line(drop_b, &base, true).unwrap_or(e[kb].p);
        if base.dir.x < 0.0 {
            base.dir = base.dir.scale(-1.0);
        }
        let (cl, cr) = if ca.x < cb.x { (ca, cb) } else { (cb, ca) };
        let down = Point::new(-base.dir.y, base.dir.x); // base.dir turned +90 in image axes: (1,0)->(0,1)
        let mid = cl.add(cr).scale(0.5);
        let pre = Axis { origin: mid, down };
        let apex = apex_along(&e[d0..d1], &pre, -1.0).ok_or_else(|| self.too_few(d1 - d0))?;
        let axis = Axis { origin: apex, down };
        let mut points = Vec::with_capacity(e.len());
        let mut near = 0;
        for (k, x) in e.iter().enumerate() {
            let b = if x.crowded {
                None
            } else if k >= d0 && k < d1 {
                Some(side_of(&axis, x.p))
            } else if (x.s - sa).abs() < ex || (x.s - sb).abs() < ex {
                None
            } else if substrate {
                Some(Branch::Substrate)
            } else {
                Some(Branch::Mirror)
            };
            match b {
                Some(b) => points.push(point(x, b)),
                None => near += 1,
            }
        }
        let tilt = down.x.atan2(down.y).to_degrees();
        let baseline = Baseline {
            line: base,
            contact_left: cl,
            contact_right: cr,
            mirror: !substrate,
            substrate,
        };
        let needle = self.dosing_needle(chain);
        Ok(Outline {
            image: self.name.to_string(),
            frame_size: [w, h],
            roi: None,
            kind: DropKind::Sessile,
            stats: self.stats(&points, near),
            points,
            axis,
            tilt_deg: tilt,
            apex,
            apex_visible: true,
            needle,
            baseline: Some(baseline),
            scale: None,
        })
    }

    /// A needle dipped into a sessile drop cuts its outline in two: chains
    /// from the left and the right edge (the substrate) to the top edge (the
    /// needle). Each is returned oriented from its side edge.
    fn needle_halves(&self) -> Option<[Vec<Edge>; 2]> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        let mut found: Vec<(&'static str, Vec<Edge>)> = Vec::new();
        for c in self.map.chains.iter().filter(|c| !c.closed) {
            let (a, b) = (c.edges[0].p, c.edges[c.edges.len() - 1].p);
            let side = match (edge_of(a, w, h, tol), edge_of(b, w, h, tol)) {
                (Some(s @ ("left" | "right")), Some("top")) => Some((s, false)),
                (Some("top"), Some(s @ ("left" | "right"))) => Some((s, true)),
                _ => None,
            };
            if let Some((s, rev)) = side {
                if found.iter().all(|f| f.0 != s) {
                    let e = if rev {
                        reversed(&c.edges)
                    } else {
                        c.edges.clone()
                    };
                    found.push((s, e));
                }
            }
        }
        if found.len() != 2 {
            return None;
        }
        found.sort_by_key(|f| f.0 != "left");
        let r = found.pop()?.1;
        let l = found.pop()?.1;
        Some([l, r])
    }

    /// A sessile drop with the needle in it: per half, the substrate from
    /// the side edge to the contact corner, the drop up to where it meets
    /// the needle, the needle's wall up to the top edge. The apex is hidden.
    fn sessile_needle_in(&self, halves: [Vec<Edge>; 2]) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let ex = self.s.corner_exclusion_px;
        let span = 24.0;
        let up = Point::new(0.0, -1.0);
        struct Half {
            e: Vec<Edge>,
            contact: usize,
            junction: usize,
            wall: crate::geometry::LineFit,
        }
        let mut parts = Vec::new();
        for e in halves {
            // the wall, grown from the top edge down
            let from_top: Vec<Point> = e.iter().rev().map(|x| x.p).collect();
            let (nw, wall) =
                grow_wall(&from_top, self.s.wall_tolerance_px, ex).ok_or_else(|| {
                    ImageError::NoNeedle {
                        image: self.name.to_string(),
                        detail: "the needle in the drop shows no straight wall of >= 12 px".into(),
                    }
                })?;
            let junction = e.len() - nw;
            let cs = corners(&e, self.s.corner_window_px, self.s.corner_deg.to_radians());
            let contact = cs
                .iter()
                .copied()
                .find(|&k| e[k].s + 2.0 * ex < e[junction].s)
                .ok_or_else(|| self.no_baseline())?;
            parts.push(Half {
                e,
                contact,
                junction,
                wall,
            });
        }
        // the baseline: the substrate lines of both halves
        let mut sub: Vec<Point> = Vec::new();
        for p in &parts {
            let end = index_at(&p.e, p.e[p.contact].s - ex);
            sub.extend(p.e[..end].iter().filter(|x| !x.crowded).map(|x| x.p));
        }
        let guess = parts[1].e[parts[1].contact].p - parts[0].e[parts[0].contact].p;
        let mut base = fit_line(&sub, guess.unit())
            .filter(|f| f.n >= 16)
            .map(|f| f.line)
            .ok_or_else(|| self.no_baseline())?;
        if base.dir.x < 0.0 {
            base.dir = base.dir.scale(-1.0);
        }
        let down = Point::new(-base.dir.y, base.dir.x);
        let mut contacts = Vec::new();
        let mut drops = Vec::new();
        for p in &parts {
            let (d0, d1) = (
                index_at(&p.e, p.e[p.contact].s + ex),
                index_at(&p.e, p.e[p.junction].s - ex),
            );
            if d1 <= d0 + self.s.min_drop_points / 2 {
                return Err(self.too_few(d1.saturating_sub(d0)));
            }
            let run = clean_run(&p.e[d0..d1], span, false);
            contacts.push(extrapolate_to_line(&run, &base, false).unwrap_or(p.e[p.contact].p));
            drops.push((d0, d1));
        }
        let (cl, cr) = (contacts[0], contacts[1]);
        let mid = cl.add(cr).scale(0.5);
        // the needle
        let fix = |mut l: Line| {
            if l.dir.dot(up) > 0.0 {
                l.dir = l.dir.scale(-1.0);
            }
            l
        };
        let (ll, lr) = (fix(parts[0].wall.line), fix(parts[1].wall.line));
        let wall_angle = ll.dir.cross(lr.dir).asin().to_degrees();
        if wall_angle.abs() > 1.5 {
            return Err(ImageError::NoNeedle {
                image: self.name.to_string(),
                detail: format!("the two walls are {wall_angle:.2} deg apart, not parallel (a needle's walls are)"),
            });
        }
        let ndir = ll.dir.add(lr.dir).unit();
        let naxis = Line {
            point: ll.point.add(lr.point).scale(0.5),
            dir: ndir,
        };
        let (jl, jr) = (
            parts[0].e[parts[0].junction].p,
            parts[1].e[parts[1].junction].p,
        );
        let tip = naxis.at(0.5 * (jl.sub(naxis.point).dot(ndir) + jr.sub(naxis.point).dot(ndir)));
        let needle = Needle {
            left: ll,
            right: lr,
            axis: naxis,
            diameter_px: 0.5 * (ll.offset(lr.point).abs() + lr.offset(ll.point).abs()),
            diameter_error_px: parts[0].wall.offset_error.hypot(parts[1].wall.offset_error),
            wall_angle_deg: wall_angle,
            contact_left: jl,
            contact_right: jr,
            tip,
            wall_length_px: [
                wall_len(
                    &parts[0].e[parts[0].junction..]
                        .iter()
                        .map(|x| x.p)
                        .collect::<Vec<_>>(),
                ),
                wall_len(
                    &parts[1].e[parts[1].junction..]
                        .iter()
                        .map(|x| x.p)
                        .collect::<Vec<_>>(),
                ),
            ],
        };
        // the apex is behind the needle: the axis point level with the junctions
        let axis0 = Axis { origin: mid, down };
        let along = 0.5 * (axis0.to_axis_frame(jl).1 + axis0.to_axis_frame(jr).1);
        let apex = axis0.from_axis_frame(0.0, along);
        let axis = Axis { origin: apex, down };
        let mut points = Vec::new();
        let mut near = 0;
        for (i, p) in parts.iter().enumerate() {
            let (d0, d1) = drops[i];
            let (sc, sj) = (p.e[p.contact].s, p.e[p.junction].s);
            let wall = if i == 0 {
                Branch::NeedleLeft
            } else {
                Branch::NeedleRight
            };
            for (k, x) in p.e.iter().enumerate() {
                let b = if x.crowded {
                    None
                } else if k >= d0 && k < d1 {
                    Some(side_of(&axis, x.p))
                } else if x.s < sc - ex {
                    Some(Branch::Substrate)
                } else if x.s > sj + ex {
                    Some(wall)
                } else {
                    None
                };
                match b {
                    Some(b) => points.push(point(x, b)),
                    None => near += 1,
                }
            }
        }
        Ok(Outline {
            image: self.name.to_string(),
            frame_size: [w, h],
            roi: None,
            kind: DropKind::Sessile,
            stats: self.stats(&points, near),
            points,
            axis,
            tilt_deg: down.x.atan2(down.y).to_degrees(),
            apex,
            apex_visible: false,
            needle: Some(needle),
            baseline: Some(Baseline {
                line: base,
                contact_left: cl,
                contact_right: cr,
                mirror: false,
                substrate: true,
            }),
            scale: None,
        })
    }

    /// A drop on (or under) a membrane seen edge-on: chains from the left
    /// to the right edge; the one with the bump holds the drop between its
    /// two corners; the rest is the membrane's silhouette.
    fn membrane(&self) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        let spans: Vec<&EdgeChain> = self
            .map
            .chains
            .iter()
            .filter(|c| {
                !c.closed && {
                    let a = edge_of(c.edges[0].p, w, h, tol);
                    let b = edge_of(c.edges[c.edges.len() - 1].p, w, h, tol);
                    matches!(
                        (a, b),
                        (Some("left"), Some("right")) | (Some("right"), Some("left"))
                    )
                }
            })
            .collect();
        if spans.is_empty() {
            return Err(ImageError::NoBaseline {
                image: self.name.to_string(),
                detail: "no membrane silhouette spans the frame from the left to the right edge"
                    .into(),
            });
        }
        // the bump: the largest departure from the line through the chain's ends
        let bump = |c: &EdgeChain| -> (f64, usize) {
            let e = &c.edges;
            let l = Line {
                point: e[0].p,
                dir: e[e.len() - 1].p.sub(e[0].p).unit(),
            };
            (0..e.len())
                .map(|k| (l.offset(e[k].p).abs(), k))
                .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
        };
        let (ci, (_, top)) = spans
            .iter()
            .enumerate()
            .map(|(i, c)| (i, bump(c)))
            .fold((0, (-1.0, 0)), |a, b| if b.1 .0 > a.1 .0 { b } else { a });
        let chain = spans[ci];
        let e = &chain.edges;
        let cs = corners(e, self.s.corner_window_px, self.s.corner_deg.to_radians());
        let (Some(ka), Some(kb)) = (
            cs.iter().copied().filter(|&k| k < top).max(),
            cs.iter().copied().filter(|&k| k > top).min(),
        ) else {
            return Err(ImageError::NoDrop {
                image: self.name.to_string(),
                detail: "the membrane's silhouette shows no drop (no pair of contact corners around a bump)".into(),
            });
        };
        let ex = self.s.corner_exclusion_px;
        let span = 24.0;
        let (sa, sb) = (e[ka].s, e[kb].s);
        let raw = Line {
            point: e[ka].p,
            dir: e[kb].p.sub(e[ka].p).unit(),
        };
        let drop_a = &e[index_at(e, sa + ex)..index_at(e, sa + ex + span)];
        let drop_b = &e[index_at(e, sb - ex - span)..index_at(e, sb - ex)];
        let out_a = &e[index_at(e, (sa - ex - span).max(0.0))..index_at(e, sa - ex)];
        let out_b = &e[index_at(e, sb + ex)..index_at(e, sb + ex + span)];
        let meet = |d: &[Edge], o: &[Edge], d_end: bool, fallback: Point| -> Point {
            // intersect the two branches' tangent extensions
            let fl = |x: &[Edge]| {
                fit_line(&x.iter().map(|q| q.p).collect::<Vec<_>>(), raw.dir).map(|f| f.line)
            };
            match (fl(o), extrapolate_to_line(d, &fl(o).unwrap_or(raw), d_end)) {
                (Some(_), Some(p)) => p,
                _ => fallback,
            }
        };
        let ca = meet(drop_a, out_a, false, e[ka].p);
        let cb = meet(drop_b, out_b, true, e[kb].p);
        let (cl, cr) = if ca.x < cb.x { (ca, cb) } else { (cb, ca) };
        let mut line = Line {
            point: cl,
            dir: cr.sub(cl).unit(),
        };
        if line.dir.x < 0.0 {
            line.dir = line.dir.scale(-1.0);
        }
        let mid = cl.add(cr).scale(0.5);
        let mut down = Point::new(-line.dir.y, line.dir.x);
        // a drop under the membrane hangs: its apex is below the contact line
        let hangs = e[top].p.sub(mid).dot(down) > 0.0;
        let sign = if hangs { 1.0 } else { -1.0 };
        let d0 = index_at(e, sa + ex);
        let d1 = index_at(e, sb - ex);
        if d1 <= d0 + self.s.min_drop_points {
            return Err(self.too_few(d1.saturating_sub(d0)));
        }
        let apex = apex_along(&e[d0..d1], &Axis { origin: mid, down }, sign)
            .ok_or_else(|| self.too_few(d1 - d0))?;
        if down.y < 0.0 {
            down = down.scale(-1.0);
        }
        let axis = Axis { origin: apex, down };
        let mut points = Vec::new();
        let mut near = 0;
        for (ch_i, c) in spans.iter().enumerate() {
            for (k, x) in c.edges.iter().enumerate() {
                let b = if ch_i != ci {
                    Some(Branch::Membrane)
                } else if x.crowded && k >= d0 && k < d1 {
                    None
                } else if k >= d0 && k < d1 {
                    Some(side_of(&axis, x.p))
                } else if (x.s - sa).abs() < ex || (x.s - sb).abs() < ex {
                    None
                } else {
                    Some(Branch::Membrane)
                };
                match b {
                    Some(b) => points.push(point(x, b)),
                    None => near += 1,
                }
            }
        }
        let needle = self.dosing_needle(chain);
        Ok(Outline {
            image: self.name.to_string(),
            frame_size: [w, h],
            roi: None,
            kind: DropKind::Membrane,
            stats: self.stats(&points, near),
            points,
            axis,
            tilt_deg: down.x.atan2(down.y).to_degrees(),
            apex,
            apex_visible: true,
            needle,
            baseline: Some(Baseline {
                line,
                contact_left: cl,
                contact_right: cr,
                mirror: false,
                substrate: false,
            }),
            scale: None,
        })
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
