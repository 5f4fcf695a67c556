//! Mesh quality: the states a line search may accept (no node past the
//! axis or the clamp circle, no collapsed element, no fold) and the drop's
//! element-length spread that triggers re-guiding.

use crate::energy::length;
use crate::mesh::{dist, Mesh, Part};

/// Element lengths of a polyline.
fn segment_lengths(pts: &[[f64; 2]]) -> Vec<f64> {
    pts.windows(2).map(|w| dist(w[0], w[1])).collect()
}

/// (max - min) / mean of the drop's element lengths.
pub fn drop_spacing_spread(mesh: &Mesh, u: &[f64]) -> f64 {
    let lens = segment_lengths(&mesh.curves(u).drop);
    let mean = lens.iter().sum::<f64>() / lens.len() as f64;
    let (mn, mx) = lens
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    (mx - mn) / mean
}

/// Largest turning angle between consecutive segments of one curve that a
/// step may create (the line search's guard against folds): 60 deg.
pub const MAX_TURN_COS: f64 = 0.5;

/// A state the energy may be evaluated at: no node across the axis or the
/// clamp circle, no collapsed element, no fold (consecutive segments of a
/// curve turning by more than 60 deg, or a curve leaving the axis at more
/// than 60 deg from the horizontal), 0 < A < 1.
pub fn valid(mesh: &Mesh, u: &[f64]) -> bool {
    valid_with(mesh, u, MAX_TURN_COS)
}

/// [`valid`] with a given minimum cosine of the turning angle (-1: no fold check).
pub fn valid_with(mesh: &Mesh, u: &[f64], min_turn_cos: f64) -> bool {
    if u.iter().any(|x| !x.is_finite()) {
        return false;
    }
    let a = u[mesh.layout.contact_reference()];
    if !(a > 1e-9 && a < 1.0 - 1e-9) {
        return false;
    }
    let c = mesh.curves(u);
    let seg = |w: &[[f64; 2]]| [w[1][0] - w[0][0], w[1][1] - w[0][1]];
    let ok_curve = |pts: &[[f64; 2]], on_axis: bool, fixed_last: bool| {
        let n = pts.len();
        let nodes_ok = pts.iter().enumerate().all(|(i, x)| {
            (on_axis && i == 0) || (fixed_last && i == n - 1) || (x[0] > 0.0 && x[0] <= 1.0)
        });
        let segs: Vec<[f64; 2]> = pts.windows(2).map(seg).collect();
        let lens_ok = segs.iter().all(|d| d[0].hypot(d[1]) > 1e-14);
        let turns_ok = segs.windows(2).all(|w| {
            let (d1, d2) = (w[0], w[1]);
            d1[0] * d2[0] + d1[1] * d2[1] >= min_turn_cos * d1[0].hypot(d1[1]) * d2[0].hypot(d2[1])
        });
        // leaving the axis: the mirrored first segment must not turn by more than the limit
        let axis_ok = !on_axis || {
            let d = segs[0];
            let cos2 = (d[0] * d[0] - d[1] * d[1]) / (d[0] * d[0] + d[1] * d[1]);
            d[0] > 0.0 && cos2 >= min_turn_cos
        };
        nodes_ok && lens_ok && turns_ok && axis_ok
    };
    let (okd, okw, oky) = (
        ok_curve(&c.drop, true, false),
        ok_curve(&c.wet, true, false),
        ok_curve(&c.dry, false, true),
    );
    if !(okd && okw && oky) {
        return false;
    }
    // drop elements may not shrink to nothing relative to the others
    let lens = segment_lengths(&c.drop);
    let mean = lens.iter().sum::<f64>() / lens.len() as f64;
    if lens.iter().any(|&l| l < 0.05 * mean) {
        return false;
    }
    // membrane elements: no collapse in stretch
    for e in &mesh.elements {
        if e.part == Part::Drop {
            continue;
        }
        let g = e.geometry(&e.gather(u));
        let l = length(&g);
        let dr = g.rb - g.ra;
        if dr.is_nan() || dr <= 0.0 || l / dr < 1e-3 {
            return false;
        }
    }
    true
}
