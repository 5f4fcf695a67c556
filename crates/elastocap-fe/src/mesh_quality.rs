//! Mesh quality: the states a line search may accept (no node past the
//! axis or the clamp circle, no collapsed element, no fold) and the drop's
//! element-length spread that triggers re-guiding. A [`Checker`] keeps its
//! buffers, so the Newton loop checks states without allocating.

use crate::mesh::{Curves, Mesh};

/// Largest turning angle between consecutive segments of one curve that a
/// step may create (the line search's guard against folds): 60 deg.
pub const MAX_TURN_COS: f64 = 0.5;

/// The membrane labels' drift counts this many times the drop's spacing
/// spread: re-guiding at convergence keeps the labels within a tenth of
/// the drop's tolerance of the family's, so that a warm-started re-solve
/// equals a cold solve (t_wm to 2e-10 on the 30-point volume path of
/// `tests/sweep.rs`, 1.3e-7 with the drop's tolerance).
const MEMBRANE_DRIFT_WEIGHT: f64 = 10.0;

/// Reusable buffers for state checks.
#[derive(Debug, Default)]
pub(crate) struct Checker {
    curves: Curves,
}

/// Whether a curve's nodes and segments are acceptable: nodes inside
/// 0 < r <= 1 (but a node on the axis, or a fixed last node), segments of
/// positive length, no turn sharper than `min_turn_cos`, and a curve that
/// starts on the axis leaving it within that turn of the horizontal.
fn curve_ok(pts: &[[f64; 2]], on_axis: bool, fixed_last: bool, min_turn_cos: f64) -> bool {
    let n = pts.len();
    for (i, x) in pts.iter().enumerate() {
        let exempt = (on_axis && i == 0) || (fixed_last && i == n - 1);
        if !(exempt || x[0] > 0.0 && x[0] <= 1.0) {
            return false;
        }
    }
    let seg = |i: usize| [pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1]];
    for i in 0..n - 1 {
        let d = seg(i);
        if !(d[0].hypot(d[1]) > 1e-14) {
            return false;
        }
        if i + 1 < n - 1 {
            let e = seg(i + 1);
            let dot = d[0] * e[0] + d[1] * e[1];
            if dot < min_turn_cos * d[0].hypot(d[1]) * e[0].hypot(e[1]) {
                return false;
            }
        }
    }
    if on_axis {
        // the mirrored first segment must not turn by more than the limit
        let d = seg(0);
        let cos2 = (d[0] * d[0] - d[1] * d[1]) / (d[0] * d[0] + d[1] * d[1]);
        if !(d[0] > 0.0 && cos2 >= min_turn_cos) {
            return false;
        }
    }
    true
}

/// Membrane elements do not collapse: R increases and lambda_s >= 1e-3.
fn membrane_ok(pts: &[[f64; 2]], refs: &[f64]) -> bool {
    for i in 0..pts.len() - 1 {
        let dr = refs[i + 1] - refs[i];
        let l = (pts[i + 1][0] - pts[i][0]).hypot(pts[i + 1][1] - pts[i][1]);
        if !(dr > 0.0) || l / dr < 1e-3 {
            return false;
        }
    }
    true
}

impl Checker {
    /// [`valid_with`] with these buffers.
    pub fn valid_with(&mut self, mesh: &Mesh, u: &[f64], min_turn_cos: f64) -> bool {
        if u.iter().any(|x| !x.is_finite()) {
            return false;
        }
        let a = u[mesh.layout.contact_reference()];
        if !(a > 1e-9 && a < 1.0 - 1e-9) {
            return false;
        }
        mesh.curves_into(u, &mut self.curves);
        let c = &self.curves;
        if !(curve_ok(&c.drop, true, false, min_turn_cos)
            && curve_ok(&c.wet, true, false, min_turn_cos)
            && curve_ok(&c.dry, false, true, min_turn_cos))
        {
            return false;
        }
        // drop elements may not shrink to nothing relative to the others
        let n = c.drop.len() - 1;
        let len =
            |i: usize| (c.drop[i + 1][0] - c.drop[i][0]).hypot(c.drop[i + 1][1] - c.drop[i][1]);
        let mean = (0..n).map(len).sum::<f64>() / n as f64;
        if (0..n).any(|i| len(i) < 0.05 * mean) {
            return false;
        }
        membrane_ok(&c.wet, &c.wet_reference) && membrane_ok(&c.dry, &c.dry_reference)
    }

    /// How far the nodes drifted from what re-guiding would make of them:
    /// the larger of the drop's element-length spread, (max - min) / mean,
    /// and [`MEMBRANE_DRIFT_WEIGHT`] times the membrane labels' largest
    /// distance from the family's, over the local label spacing.
    pub fn spacing_spread(&mut self, mesh: &Mesh, u: &[f64]) -> f64 {
        mesh.curves_into(u, &mut self.curves);
        let d = &self.curves.drop;
        let n = d.len() - 1;
        let (mut mn, mut mx, mut sum) = (f64::INFINITY, 0.0f64, 0.0);
        for i in 0..n {
            let l = (d[i + 1][0] - d[i][0]).hypot(d[i + 1][1] - d[i][1]);
            mn = mn.min(l);
            mx = mx.max(l);
            sum += l;
        }
        let drop = (mx - mn) / (sum / n as f64);
        let a = u[mesh.layout.contact_reference()];
        let drift = |refs: &[f64], label: &dyn Fn(usize) -> f64| {
            (1..refs.len() - 1)
                .map(|i| {
                    let spacing = 0.5 * (label(i + 1) - label(i - 1));
                    (refs[i] - label(i)).abs() / spacing
                })
                .fold(0.0f64, f64::max)
        };
        let c = &self.curves;
        let wet = drift(&c.wet_reference, &|i| mesh.wet_label(i, a));
        let dry = drift(&c.dry_reference, &|j| mesh.dry_label(j, a));
        drop.max(MEMBRANE_DRIFT_WEIGHT * wet.max(dry))
    }
}

/// A state the energy may be evaluated at: no node across the axis or the
/// clamp circle, no collapsed element, no fold (consecutive segments of a
/// curve turning by more than 60 deg, or a curve leaving the axis at more
/// than 60 deg from the horizontal), 0 < A < 1.
pub fn valid(mesh: &Mesh, u: &[f64]) -> bool {
    valid_with(mesh, u, MAX_TURN_COS)
}

/// [`valid`] with a given minimum cosine of the turning angle (-1: no fold check).
pub fn valid_with(mesh: &Mesh, u: &[f64], min_turn_cos: f64) -> bool {
    Checker::default().valid_with(mesh, u, min_turn_cos)
}
