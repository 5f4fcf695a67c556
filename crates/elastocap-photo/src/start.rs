//! The cold start: the outline's apex and tilt, and for each shape
//! parameter on a coarse grid the apex radius that fits best (a few
//! one-unknown Gauss–Newton steps on every 4th point); the grid value with
//! the smallest residual starts the full fit.

use elastocap_image::Point;

use crate::residuals::Model;

/// Starting unknowns for `model` from the apex, tilt (rad), a first apex
/// radius (px) and the grid of shape parameters to try.
pub fn scan(model: &Model, apex: Point, tilt: f64, b0: f64, betas: &[f64]) -> Vec<f64> {
    let sub = Model {
        points: model.points.iter().step_by(4).copied().collect(),
        ..model.clone()
    };
    let mut best: Option<(f64, Vec<f64>)> = None;
    for &beta in betas {
        let mut x = vec![apex.x, apex.y, b0, beta, tilt];
        let mut cost = f64::INFINITY;
        for _ in 0..5 {
            let Some(e) = sub.evaluate(&x, true) else {
                break;
            };
            cost = e.r.iter().map(|v| v * v).sum::<f64>();
            let j = e.j.as_ref().expect("asked");
            let (mut jr, mut jj) = (0.0, 0.0);
            for i in 0..e.r.len() {
                jr += j[(i, 2)] * e.r[i];
                jj += j[(i, 2)] * j[(i, 2)];
            }
            if jj <= 0.0 {
                break;
            }
            let step = (-jr / jj).clamp(-0.3 * x[2], 0.3 * x[2]);
            x[2] = (x[2] + step).max(3.0);
            if step.abs() < 1e-3 {
                break;
            }
        }
        if let Some(e) = sub.evaluate(&x, false) {
            cost = e.r.iter().map(|v| v * v).sum::<f64>();
        }
        if cost.is_finite() && best.as_ref().is_none_or(|b| cost < b.0) {
            best = Some((cost, x));
        }
    }
    best.map(|b| b.1)
        .unwrap_or_else(|| vec![apex.x, apex.y, b0, betas[0], tilt])
}
