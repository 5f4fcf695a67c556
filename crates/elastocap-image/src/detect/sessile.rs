//! The sessile drop's detectors: a drop whose chain meets the substrate line
//! (or its mirror image) at two corners, and a drop with the needle dipped
//! in it (two halves, each from a side edge to the top edge).

use super::*;

impl Ctx<'_> {
    /// A sessile drop: its chain meets the substrate line or its mirror
    /// image at two corners, one each side of the apex.
    pub(super) fn sessile(&self) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        if let Some(halves) = self.needle_halves() {
            return self.sessile_needle_in(halves);
        }
        let chain = self.sessile_chain()?;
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
        let (ka, kb) = self.contact_corners(e, top, chain.closed)?;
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
        let (points, near) = sessile_points(e, [d0, d1], [sa, sb], ex, substrate, &axis);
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

    /// Per half: the needle's wall grown from the top edge down, the
    /// junction where it meets the drop, the contact corner below it.
    fn needle_in_halves(&self, halves: [Vec<Edge>; 2]) -> Result<Vec<Half>, ImageError> {
        let ex = self.s.corner_exclusion_px;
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
        Ok(parts)
    }

    /// The needle of the two halves' walls (checked parallel), its tip
    /// between the junctions.
    fn needle_of(&self, parts: &[Half]) -> Result<Needle, ImageError> {
        let up = Point::new(0.0, -1.0);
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
        Ok(Needle {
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
        })
    }

    /// The sessile drop's chain: the first that does not reach the top edge.
    fn sessile_chain(&self) -> Result<&EdgeChain, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        let touches_top = |c: &EdgeChain| {
            !c.closed
                && (edge_of(c.edges[0].p, w, h, tol) == Some("top")
                    || edge_of(c.edges[c.edges.len() - 1].p, w, h, tol) == Some("top"))
        };
        self.map
            .chains
            .iter()
            .find(|c| !touches_top(c))
            .ok_or_else(|| ImageError::NoDrop {
                image: self.name.to_string(),
                detail: "every outline reaches the top edge: no drop resting on a substrate".into(),
            })
    }

    /// The contact corners of chain `e`, one each side of its topmost point
    /// `top`; for a `closed` chain without corners, where it crosses the
    /// mirror plane.
    fn contact_corners(
        &self,
        e: &[Edge],
        top: usize,
        closed: bool,
    ) -> Result<(usize, usize), ImageError> {
        let cs = corners(e, self.s.corner_window_px, self.s.corner_deg.to_radians());
        let before = cs.iter().copied().filter(|&k| k < top).max();
        let after = cs.iter().copied().filter(|&k| k > top).min();
        Ok(match (before, after) {
            (Some(a), Some(b)) => (a, b),
            _ if closed => {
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
        let parts = self.needle_in_halves(halves)?;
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
        let needle = self.needle_of(&parts)?;
        let (jl, jr) = (
            parts[0].e[parts[0].junction].p,
            parts[1].e[parts[1].junction].p,
        );
        // the apex is behind the needle: the axis point level with the junctions
        let axis0 = Axis { origin: mid, down };
        let along = 0.5 * (axis0.to_axis_frame(jl).1 + axis0.to_axis_frame(jr).1);
        let apex = axis0.from_axis_frame(0.0, along);
        let axis = Axis { origin: apex, down };
        let (points, near) = needle_in_points(&parts, &drops, ex, &axis);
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
}

/// The edge points of a sessile drop's chain `e` by branch: the drop
/// (`d0..d1`) by side of `axis`, the rest substrate (or mirror image) away
/// from the contacts at arc lengths `sa`, `sb` (by `ex`); and how many are
/// left out.
fn sessile_points(
    e: &[Edge],
    [d0, d1]: [usize; 2],
    [sa, sb]: [f64; 2],
    ex: f64,
    substrate: bool,
    axis: &Axis,
) -> (Vec<EdgePoint>, usize) {
    let mut points = Vec::with_capacity(e.len());
    let mut near = 0;
    for (k, x) in e.iter().enumerate() {
        let b = if x.crowded {
            None
        } else if k >= d0 && k < d1 {
            Some(side_of(axis, x.p))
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
    (points, near)
}

/// One half of a drop with the needle in it.
struct Half {
    e: Vec<Edge>,
    contact: usize,
    junction: usize,
    wall: crate::geometry::LineFit,
}

/// The edge points of the two halves by branch: the drop (`drops`, by side
/// of `axis`), the substrate before the contact, the needle's wall after the
/// junction (`ex` away from both); and how many are left out.
fn needle_in_points(
    parts: &[Half],
    drops: &[(usize, usize)],
    ex: f64,
    axis: &Axis,
) -> (Vec<EdgePoint>, usize) {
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
                Some(side_of(axis, x.p))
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
    (points, near)
}
