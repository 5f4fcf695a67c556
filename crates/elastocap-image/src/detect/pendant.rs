//! The pendant drop's detector: one chain from the top edge (the needle)
//! and back, two straight walls, the drop between them.

use super::*;

impl Ctx<'_> {
    /// A pendant drop: one chain enters and leaves at the top edge.
    pub(super) fn pendant(&self) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let chain = self.pendant_chain()?;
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
        let (la, lb) = (pointing(fa.line, down), pointing(fb.line, down));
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
        self.check_bulge(&e[d0..d1])?;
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
        let (points, near) = self.pendant_points(e, [na, ib, d0, d1], a_is_left, &axis);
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

    /// The edge points by branch: the walls (`..na` and `ib..`, less the
    /// rim corners' exclusion), the drop (`d0..d1`) by side of `axis`; and
    /// how many near the corners or crowded are left out.
    fn pendant_points(
        &self,
        e: &[Edge],
        [na, ib, d0, d1]: [usize; 4],
        a_is_left: bool,
        axis: &Axis,
    ) -> (Vec<EdgePoint>, usize) {
        let ex = self.s.corner_exclusion_px;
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
                Some(side_of(axis, x.p))
            } else {
                near += 1;
                None
            };
            if let Some(b) = branch {
                points.push(point(x, b));
            }
        }
        (points, near)
    }

    /// The pendant drop's chain: it enters and leaves by the top edge.
    fn pendant_chain(&self) -> Result<&EdgeChain, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let tol = self.end_tol();
        self.map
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
            })
    }

    /// A needle with nothing hanging from it: the part between the walls
    /// (`drop`) is flat.
    fn check_bulge(&self, drop: &[Edge]) -> Result<(), ImageError> {
        let chord = Line {
            point: drop[0].p,
            dir: drop[drop.len() - 1].p.sub(drop[0].p).unit(),
        };
        let bulge = drop
            .iter()
            .map(|x| chord.offset(x.p).abs())
            .fold(0.0, f64::max);
        if bulge < 3.0 {
            return Err(ImageError::NoDrop {
                image: self.name.to_string(),
                detail: format!("the needle's end bulges only {bulge:.1} px: a needle with no drop hanging from it"),
            });
        }
        Ok(())
    }
}

/// `l` directed along `down` (its direction flipped when it points up).
fn pointing(mut l: Line, down: Point) -> Line {
    l.dir = if l.dir.dot(down) < 0.0 {
        l.dir.scale(-1.0)
    } else {
        l.dir
    };
    l
}
