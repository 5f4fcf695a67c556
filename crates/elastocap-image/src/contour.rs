//! The silhouette's outer boundary as ordered pixel-level edge crossings.
//!
//! Every pair of 4-neighbour pixels of which one is inside the mask and one
//! outside is a crossing at the midpoint of their centres; the crossings of
//! each 2x2 cell are joined as in marching squares (a saddle cell keeps its
//! dark corners apart, matching the 4-connected pieces), so they form closed
//! loops around a mask padded with background. Crossings against the
//! padding, or within `margin` px of the frame's edge, are the frame cutting
//! the object, not an edge: they split a loop into open chains.

use std::collections::HashMap;
use std::ops::Sub;

use crate::geometry::Point;

/// One pixel-level crossing: the midpoint between an inside and an outside
/// pixel, and the unit normal from inside to outside (along x or y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Midpoint, px.
    pub p: Point,
    /// Outward normal (axis-aligned).
    pub n: Point,
}

/// A run of consecutive crossings of one loop, walked with the object on the
/// left of the direction of travel... in image axes (y down) that is: the
/// outward normal is the direction of travel turned by -90 degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The crossings in order.
    pub points: Vec<Crossing>,
    /// Whether the chain is a whole loop (the object does not reach the frame).
    pub closed: bool,
}

/// The chains of the mask's boundaries, longest first.
pub fn chains(mask: &[u8], w: usize, h: usize, margin: f64) -> Vec<Chain> {
    let wp = w + 2;
    let hp = h + 2;
    // the mask padded with one pixel of background all round
    let mut pad = vec![0u8; wp * hp];
    for j in 0..h {
        pad[(j + 1) * wp + 1..(j + 1) * wp + 1 + w].copy_from_slice(&mask[j * w..(j + 1) * w]);
    }
    let inside = |i: usize, j: usize| -> bool { pad[j * wp + i] == 1 };
    // crack ids: 2p (p, p+1) horizontal neighbours, 2p+1 (p, p+wp) vertical
    let mut order: Vec<usize> = Vec::new();
    let mut adj: HashMap<usize, [usize; 2]> = HashMap::new();
    let mut link = |a: usize, b: usize, order: &mut Vec<usize>| {
        for (x, y) in [(a, b), (b, a)] {
            let e = adj.entry(x).or_insert_with(|| {
                order.push(x);
                [usize::MAX; 2]
            });
            if e[0] == usize::MAX {
                e[0] = y;
            } else {
                e[1] = y;
            }
        }
    };
    for j in 0..hp - 1 {
        let (r0, r1) = (&pad[j * wp..(j + 1) * wp], &pad[(j + 1) * wp..(j + 2) * wp]);
        if r0 == r1 && r0.windows(2).all(|p| p[0] == p[1]) {
            continue;
        }
        for i in 0..wp - 1 {
            if r0[i] == r0[i + 1] && r1[i] == r1[i + 1] && r0[i] == r1[i] {
                continue;
            }
            let a = inside(i, j);
            let b = inside(i + 1, j);
            let c = inside(i + 1, j + 1);
            let d = inside(i, j + 1);
            let q = j * wp + i;
            let top = 2 * q;
            let bottom = 2 * (q + wp);
            let left = 2 * q + 1;
            let right = 2 * (q + 1) + 1;
            let code = (a as u8) | (b as u8) << 1 | (c as u8) << 2 | (d as u8) << 3;
            match code {
                0 | 15 => {}
                1 | 14 => link(top, left, &mut order),
                2 | 13 => link(top, right, &mut order),
                4 | 11 => link(right, bottom, &mut order),
                8 | 7 => link(bottom, left, &mut order),
                3 | 12 => link(left, right, &mut order),
                6 | 9 => link(top, bottom, &mut order),
                5 => {
                    // a and c dark: keep them apart
                    link(top, left, &mut order);
                    link(right, bottom, &mut order);
                }
                10 => {
                    link(top, right, &mut order);
                    link(bottom, left, &mut order);
                }
                _ => unreachable!(),
            }
        }
    }
    let crossing = |id: usize| -> (Crossing, bool) {
        let p = id / 2;
        let (i, j) = (p % wp, p / wp);
        let (i2, j2) = if id.is_multiple_of(2) {
            (i + 1, j)
        } else {
            (i, j + 1)
        };
        let pad = |i: usize, j: usize| i == 0 || j == 0 || i > w || j > h;
        let border = pad(i, j) || pad(i2, j2);
        let first_in = inside(i, j);
        let mid = Point::new((i + i2) as f64 * 0.5 - 1.0, (j + j2) as f64 * 0.5 - 1.0);
        let d = Point::new(i2 as f64 - i as f64, j2 as f64 - j as f64);
        let n = if first_in { d } else { d.scale(-1.0) };
        (Crossing { p: mid, n }, border)
    };
    let mut visited: HashMap<usize, bool> = HashMap::with_capacity(order.len());
    let mut out = Vec::new();
    for &start in &order {
        if visited.contains_key(&start) {
            continue;
        }
        let mut ring: Vec<(Crossing, bool)> = Vec::new();
        let (mut prev, mut cur) = (usize::MAX, start);
        loop {
            visited.insert(cur, true);
            ring.push(crossing(cur));
            let nb = adj[&cur];
            let next = if nb[0] != prev { nb[0] } else { nb[1] };
            if next == start || next == usize::MAX || visited.contains_key(&next) {
                break;
            }
            prev = cur;
            cur = next;
        }
        orient(&mut ring);
        let near = |p: Point| {
            p.x < margin
                || p.y < margin
                || p.x > w as f64 - 1.0 - margin
                || p.y > h as f64 - 1.0 - margin
        };
        let cut: Vec<bool> = ring.iter().map(|(c, b)| *b || near(c.p)).collect();
        split(&ring, &cut, &mut out);
    }
    out.sort_by_key(|c| std::cmp::Reverse(c.points.len()));
    out
}

/// Walk each loop so that the outward normal is the travel direction turned
/// by -90 degrees (in image axes: `t = (-n.y, n.x)`... checked by majority).
fn orient(ring: &mut [(Crossing, bool)]) {
    let n = ring.len();
    if n < 3 {
        return;
    }
    let mut score = 0.0;
    for k in 0..n {
        let t = ring[(k + 1) % n].0.p.sub(ring[(k + n - 1) % n].0.p);
        // want n = (t.y, -t.x)  i.e. n . (t.y, -t.x) > 0
        score += ring[k].0.n.dot(Point::new(t.y, -t.x));
    }
    if score < 0.0 {
        ring.reverse();
    }
}

fn split(ring: &[(Crossing, bool)], cut: &[bool], out: &mut Vec<Chain>) {
    let n = ring.len();
    match cut.iter().position(|&c| c) {
        None => out.push(Chain {
            points: ring.iter().map(|r| r.0).collect(),
            closed: true,
        }),
        Some(first_cut) => {
            let mut cur: Vec<Crossing> = Vec::new();
            for k in 1..=n {
                let idx = (first_cut + k) % n;
                if cut[idx] {
                    if !cur.is_empty() {
                        out.push(Chain {
                            points: std::mem::take(&mut cur),
                            closed: false,
                        });
                    }
                } else {
                    cur.push(ring[idx].0);
                }
            }
            if !cur.is_empty() {
                out.push(Chain {
                    points: cur,
                    closed: false,
                });
            }
        }
    }
}
