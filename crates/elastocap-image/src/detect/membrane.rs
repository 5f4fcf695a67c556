//! The membrane detector: a drop on (or under) a membrane seen edge-on, the
//! membrane's silhouette spanning the frame from the left to the right edge.

use super::*;

impl Ctx<'_> {
    /// A drop on (or under) a membrane seen edge-on: chains from the left
    /// to the right edge; the one with the bump holds the drop between its
    /// two corners; the rest is the membrane's silhouette.
    pub(super) fn membrane(&self) -> Result<Outline, ImageError> {
        let (w, h) = (self.map.width, self.map.height);
        let spans = self.membrane_spans()?;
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
        let (ca, cb) = contacts(e, [ka, kb], ex, span);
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
        let (points, near) = membrane_points(&spans, ci, [d0, d1], [sa, sb], ex, &axis);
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

    /// The chains from the left to the right edge: the membrane's silhouette.
    fn membrane_spans(&self) -> Result<Vec<&EdgeChain>, ImageError> {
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
        Ok(spans)
    }
}

/// The bump of a chain: the largest departure from the line through its
/// ends, and where.
fn bump(c: &EdgeChain) -> (f64, usize) {
    let e = &c.edges;
    let l = Line {
        point: e[0].p,
        dir: e[e.len() - 1].p.sub(e[0].p).unit(),
    };
    (0..e.len())
        .map(|k| (l.offset(e[k].p).abs(), k))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

/// The contact points at the corners `ka`, `kb` of chain `e`: where the
/// drop's and the membrane's tangent extensions meet (`ex` from the corner,
/// over `span`); the corners themselves where they do not.
fn contacts(e: &[Edge], [ka, kb]: [usize; 2], ex: f64, span: f64) -> (Point, Point) {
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
    (
        meet(drop_a, out_a, false, e[ka].p),
        meet(drop_b, out_b, true, e[kb].p),
    )
}

/// The edge points by branch: the drop's chain `spans[ci]` between `d0`
/// and `d1` by side of `axis`, the rest membrane away from the contacts at
/// arc lengths `sa`, `sb` (by `ex`); and how many are left out.
fn membrane_points(
    spans: &[&EdgeChain],
    ci: usize,
    [d0, d1]: [usize; 2],
    [sa, sb]: [f64; 2],
    ex: f64,
    axis: &Axis,
) -> (Vec<EdgePoint>, usize) {
    let mut points = Vec::new();
    let mut near = 0;
    for (ch_i, c) in spans.iter().enumerate() {
        for (k, x) in c.edges.iter().enumerate() {
            let b = if ch_i != ci {
                Some(Branch::Membrane)
            } else if x.crowded && k >= d0 && k < d1 {
                None
            } else if k >= d0 && k < d1 {
                Some(side_of(axis, x.p))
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
    (points, near)
}
