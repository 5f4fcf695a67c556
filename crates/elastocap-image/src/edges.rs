//! From a frame to ordered chains of sub-pixel edge points: flatten the
//! background, threshold (Otsu), take the silhouette's outer boundary,
//! refine each crossing by the step fit along its normal, twice (the
//! second time with the normal and curvature of the refined chain).
use std::ops::{Add, Sub};

use crate::background::{flatten, otsu, subsample, Background};
use crate::contour::{chains, Chain};
use crate::error::ImageError;
use crate::frame::Frame;
use crate::geometry::Point;
use crate::refine::{fit_step, Pixels, StepFit, StepSettings};
use crate::silhouette::{silhouette, Piece};

/// One sub-pixel edge point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// Position, px (frame coordinates).
    pub p: Point,
    /// Outward unit normal (from the object to the background).
    pub n: Point,
    /// Curvature, 1/px, positive where the object is convex.
    pub curvature: f64,
    /// Fitted blur sigma, px.
    pub blur: f64,
    /// Standard error of the position along the normal, px.
    pub error: f64,
    /// Arclength along the chain from its first point, px.
    pub s: f64,
    /// Another part of the outline lies within reach of this point's fit
    /// window (near a corner, a wedge or a neck): its position may be biased.
    pub crowded: bool,
}

/// A chain of refined edge points in boundary order.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeChain {
    /// The points, in order; the outward normal is the direction of travel turned by -90 degrees.
    pub edges: Vec<Edge>,
    /// A whole loop (the object does not reach the frame's border).
    pub closed: bool,
    /// Pixel-level crossings the chain started from (the rejected ones included).
    pub crossings: usize,
}

/// The edges of a frame and how they were found.
#[derive(Clone, Debug)]
pub struct EdgeMap {
    /// The chains, longest first.
    pub chains: Vec<EdgeChain>,
    /// The flattened frame (background = 1).
    pub flat: Vec<f32>,
    /// The frame's width, px.
    pub width: usize,
    /// The frame's height, px.
    pub height: usize,
    /// The background surface divided out.
    pub background: Background,
    /// Otsu's threshold of the flattened frame.
    pub threshold: f64,
    /// Relative contrast between the two classes' means.
    pub contrast: f64,
    /// The kept dark pieces.
    pub pieces: Vec<Piece>,
    /// Median fitted blur sigma, px.
    pub blur: f64,
    /// Noise: median of the step fits' residual RMS (flattened units).
    pub noise: f64,
    /// Crossings whose step fit was rejected.
    pub rejected: usize,
}

/// Find the edges of `frame` (already cropped to its ROI).
pub fn find_edges(
    frame: &Frame,
    step: &StepSettings,
    min_contrast: f64,
) -> Result<EdgeMap, ImageError> {
    let (w, h) = (frame.width(), frame.height());
    let (flat, background) = flatten(frame.data(), w, h);
    let (t, m0, m1) = otsu(subsample(&flat, w).into_iter());
    let contrast = if m1 > 0.0 {
        ((m1 - m0) / m1) as f64
    } else {
        0.0
    };
    if !(contrast >= min_contrast) {
        return Err(ImageError::NoContrast {
            image: frame.name().to_string(),
            contrast,
            min: min_contrast,
        });
    }
    let sil = silhouette(&flat, w, h, t);
    if sil.pieces.is_empty() {
        return Err(ImageError::NoDrop {
            image: frame.name().to_string(),
            detail: "no dark object of at least 40 px".into(),
        });
    }
    let margin = step.half_along.hypot(step.half_across) + 1.0;
    let raw = chains(&sil.mask, w, h, margin);
    let mut out = Vec::new();
    let mut rejected = 0;
    let mut blurs = Vec::new();
    let mut noises = Vec::new();
    for ch in raw.iter().filter(|c| c.points.len() >= 8) {
        let (ec, rej) = refine_chain(&flat, w, h, ch, step, &mut blurs, &mut noises);
        rejected += rej;
        if ec.edges.len() >= 4 {
            out.push(ec);
        }
    }
    out.sort_by_key(|c| std::cmp::Reverse(c.edges.len()));
    let reach = step.half_along.hypot(step.half_across) + 2.0 * median_of(&blurs);
    mark_crowded(&mut out, reach);
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    Ok(EdgeMap {
        chains: out,
        width: w,
        height: h,
        background,
        threshold: t as f64,
        contrast,
        pieces: sil.pieces,
        blur: median(&mut blurs),
        noise: median(&mut noises),
        rejected,
        flat,
    })
}

fn refine_chain(
    img: &[f32],
    w: usize,
    h: usize,
    ch: &Chain,
    step: &StepSettings,
    blurs: &mut Vec<f64>,
    noises: &mut Vec<f64>,
) -> (EdgeChain, usize) {
    let pts: Vec<Point> = ch.points.iter().map(|c| c.p).collect();
    let crack_n: Vec<Point> = ch.points.iter().map(|c| c.n).collect();
    // pass 1: normals and curvature of the pixel-level chain
    let cur: Vec<Option<(Point, Point, f64, StepFit)>> = (0..pts.len())
        .map(|k| {
            let (n, kappa) = local_frame(&pts, k, ch.closed, 3, 6);
            let n = if n.dot(crack_n[k]) > 0.0 {
                n
            } else {
                crack_n[k]
            };
            fit_step(
                &Pixels {
                    data: img,
                    width: w,
                    height: h,
                },
                pts[k],
                n,
                kappa,
                step,
                None,
            )
            .map(|f| (pts[k].add(n.scale(f.offset)), n, kappa, f))
        })
        .collect();
    // pass 2: normals and curvature of the refined chain
    let idx: Vec<usize> = (0..cur.len()).filter(|&k| cur[k].is_some()).collect();
    let refined: Vec<Point> = idx.iter().map(|&k| cur[k].expect("kept").0).collect();
    let mut next = vec![None; cur.len()];
    for (m, &k) in idx.iter().enumerate() {
        let (n, kappa) = local_frame(&refined, m, ch.closed, 3, 6);
        let n0 = cur[k].expect("kept").1;
        let n = if n.dot(n0) > 0.5 { n } else { n0 };
        let prev = cur[k].expect("kept").3;
        let start = StepFit {
            offset: 0.0,
            ..prev
        };
        next[k] = fit_step(
            &Pixels {
                data: img,
                width: w,
                height: h,
            },
            refined[m],
            n,
            kappa,
            step,
            Some(&start),
        )
        .map(|f| {
            blurs.push(f.width);
            noises.push(f.rms);
            (
                refined[m].add(n.scale(f.offset)),
                n,
                kappa,
                f.width,
                f.offset_error,
            )
        });
    }
    let cur = next;
    let mut edges: Vec<Edge> = Vec::with_capacity(cur.len());
    for (p, n, kappa, blur, error) in cur.iter().flatten().copied() {
        let s = edges.last().map_or(0.0, |e: &Edge| e.s + e.p.sub(p).norm());
        edges.push(Edge {
            p,
            n,
            curvature: kappa,
            blur,
            error,
            s,
            crowded: false,
        });
    }
    let rejected = pts.len() - edges.len();
    (
        EdgeChain {
            edges,
            closed: ch.closed,
            crossings: pts.len(),
        },
        rejected,
    )
}

/// Outward normal (from the chain's orientation) and curvature at `k`: the
/// tangent from the points `k -/+ a`, the curvature from the sagitta of the
/// chord `k -/+ b`.
pub(crate) fn local_frame(p: &[Point], k: usize, closed: bool, a: usize, b: usize) -> (Point, f64) {
    let n = p.len();
    let at = |d: isize| -> Point {
        let i = k as isize + d;
        if closed {
            p[i.rem_euclid(n as isize) as usize]
        } else {
            p[i.clamp(0, n as isize - 1) as usize]
        }
    };
    let t = at(a as isize).sub(at(-(a as isize))).unit();
    let normal = Point::new(t.y, -t.x);
    let (l, r) = (at(-(b as isize)), at(b as isize));
    let half = r.sub(l).norm() * 0.5;
    let q = l.add(r).scale(0.5).sub(p[k]);
    let kappa = if half > 0.5 {
        -2.0 * q.dot(normal) / (half * half + q.dot(q))
    } else {
        0.0
    };
    (normal, kappa)
}

fn median_of(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(1.0)
}

/// Flag the points that have another part of the outline (another chain, or
/// a part of the same chain much farther along it than across) within `reach` px.
fn mark_crowded(chains: &mut [EdgeChain], reach: f64) {
    use std::collections::HashMap;
    let cell = reach.max(1.0);
    let key = |p: Point| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<(usize, usize)>> = HashMap::new();
    for (c, ch) in chains.iter().enumerate() {
        for (k, e) in ch.edges.iter().enumerate() {
            grid.entry(key(e.p)).or_default().push((c, k));
        }
    }
    let mut flags: Vec<Vec<bool>> = chains.iter().map(|c| vec![false; c.edges.len()]).collect();
    for (c, ch) in chains.iter().enumerate() {
        let total = ch.edges.last().map_or(0.0, |e| e.s);
        for (k, e) in ch.edges.iter().enumerate() {
            let (gi, gj) = key(e.p);
            'search: for di in -1..=1 {
                for dj in -1..=1 {
                    let Some(v) = grid.get(&(gi + di, gj + dj)) else {
                        continue;
                    };
                    for &(c2, k2) in v {
                        let o = &chains[c2].edges[k2];
                        if o.p.sub(e.p).norm() >= reach {
                            continue;
                        }
                        let far = if c2 != c {
                            true
                        } else {
                            let mut ds = (o.s - e.s).abs();
                            if ch.closed {
                                ds = ds.min(total - ds);
                            }
                            // topologically far, geometrically near: a fold of the outline
                            ds > 1.25 * o.p.sub(e.p).norm() + 2.0
                        };
                        if far {
                            flags[c][k] = true;
                            break 'search;
                        }
                    }
                }
            }
        }
    }
    for (ch, f) in chains.iter_mut().zip(flags) {
        for (e, f) in ch.edges.iter_mut().zip(f) {
            e.crowded = f;
        }
    }
}
