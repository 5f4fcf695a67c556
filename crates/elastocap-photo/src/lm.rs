//! Bounded Gauss–Newton / Levenberg–Marquardt on the orthogonal distances,
//! each step the convex QP of `elastocap_infer::step` (the physical bounds
//! as constraints, a trust-region box, Moré's column scaling), then the
//! polish that makes the result independent of the start: the converged
//! unknowns are rounded to a fixed grid ([`GRID`], far below their
//! standard errors but far above the fit's convergence) and a fixed number
//! of Gauss–Newton steps is taken from there. Two starts that converge into
//! the same grid cell give the same bits.

use elastocap_infer::free::Constraint;
use elastocap_infer::step::{solve_step, Step, StepError};
use nalgebra::{DMatrix, DVector};

use crate::residuals::{Evaluation, Model, NAMES, UNKNOWNS};

/// The polish's rounding grid per unknown (px, px, px, 1, rad).
pub const GRID: [f64; UNKNOWNS] = [1e-5, 1e-5, 1e-5, 1e-8, 1e-8];
/// The polish's Gauss–Newton steps.
pub const POLISH_STEPS: usize = 2;
/// A step smaller than this many standard errors in every unknown ends the fit.
pub const STEP_TOLERANCE: f64 = 1e-7;

/// Lower and upper bounds of each unknown.
pub type Bounds = [(f64, f64); UNKNOWNS];

/// How the loop ended.
#[derive(Clone, Debug, PartialEq)]
pub enum LmStatus {
    /// Converged.
    Converged,
    /// Hit the iteration limit.
    MaxIterations,
    /// No profile at the start.
    BadStart,
    /// The step QP failed.
    StepFailed(String),
}

/// The outcome.
#[derive(Clone, Debug)]
pub struct LmFit {
    /// How it ended.
    pub status: LmStatus,
    /// The unknowns.
    pub x: Vec<f64>,
    /// The evaluation there (with the Jacobian).
    pub eval: Option<Evaluation>,
    /// Accepted steps.
    pub iterations: usize,
    /// Bounds active at the end (unknown names).
    pub active: Vec<&'static str>,
}

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

fn constraints(x: &[f64], bounds: &Bounds) -> Vec<Constraint> {
    let mut c = Vec::new();
    for k in 0..UNKNOWNS {
        let (lo, hi) = bounds[k];
        if lo.is_finite() {
            c.push(Constraint {
                label: format!("{} >= {lo}", NAMES[k]),
                value: x[k] - lo,
                coeffs: vec![(k, 1.0)],
                at: Some(lo),
            });
        }
        if hi.is_finite() {
            c.push(Constraint {
                label: format!("{} <= {hi}", NAMES[k]),
                value: hi - x[k],
                coeffs: vec![(k, -1.0)],
                at: Some(hi),
            });
        }
    }
    c
}

/// The bounded step: the unconstrained (damped) Gauss–Newton step when it
/// keeps every bound and the box (then it is the QP's solution), else the
/// QP solved by clarabel.
fn bounded_step(
    j: &DMatrix<f64>,
    r: &[f64],
    cons: &[Constraint],
    scale: &[f64],
    radius: &[f64],
    mu: f64,
) -> Result<Step, StepError> {
    let n = j.ncols();
    let mut js = j.clone();
    for k in 0..n {
        js.column_mut(k).scale_mut(1.0 / scale[k]);
    }
    let rv = DVector::from_column_slice(r);
    let p = js.transpose() * &js + DMatrix::identity(n, n) * mu;
    let q = js.transpose() * &rv;
    // Levenberg–Marquardt: raise the damping until the step fits the box
    let tr = (0..n).map(|k| p[(k, k)]).sum::<f64>() / n as f64;
    let mut m = mu;
    for attempt in 0..80 {
        let pm = &p + DMatrix::identity(n, n) * (m - mu);
        let Some(ch) = pm.cholesky() else {
            m = (m * 10.0).max(1e-12 * tr);
            continue;
        };
        let delta = -ch.solve(&q);
        if !delta.iter().all(|v| v.is_finite()) {
            break;
        }
        let inside_box = (0..n).all(|k| delta[k].abs() <= radius[k] * (1.0 + 1e-12));
        if !inside_box {
            m = (m * 4.0).max(1e-9 * tr);
            continue;
        }
        let d: Vec<f64> = (0..n).map(|k| delta[k] / scale[k]).collect();
        let feasible = cons
            .iter()
            .all(|c| c.value + c.coeffs.iter().map(|&(k, a)| a * d[k]).sum::<f64>() >= 0.0);
        if !feasible {
            break;
        }
        let jd = &js * &delta;
        return Ok(Step {
            predicted: -(q.dot(&delta) + 0.5 * jd.dot(&jd)),
            d,
            active: Vec::new(),
            box_active: attempt > 0,
        });
    }
    solve_step(j, r, cons, scale, radius, mu)
}

/// Standard errors from `s^2 (J^T J)^-1`, `s^2 = |r|^2 / (n - p)`.
pub fn std_errors(j: &DMatrix<f64>, r: &[f64]) -> Option<Vec<f64>> {
    let n = r.len();
    if n <= UNKNOWNS {
        return None;
    }
    let s2 = 2.0 * cost(r) / (n - UNKNOWNS) as f64;
    let inv = (j.transpose() * j).cholesky()?.inverse();
    Some((0..UNKNOWNS).map(|k| (s2 * inv[(k, k)]).sqrt()).collect())
}

fn clamp(x: &mut [f64], bounds: &Bounds) {
    for k in 0..UNKNOWNS {
        x[k] = x[k].clamp(bounds[k].0, bounds[k].1);
    }
}

/// Fit from `x0`.
pub fn fit(model: &Model, x0: &[f64], bounds: &Bounds, max_iterations: usize) -> LmFit {
    let mut x = x0.to_vec();
    clamp(&mut x, bounds);
    let mut out = LmFit {
        status: LmStatus::MaxIterations,
        x: x.clone(),
        eval: None,
        iterations: 0,
        active: Vec::new(),
    };
    let Some(mut e) = model.evaluate(&x, true) else {
        out.status = LmStatus::BadStart;
        return out;
    };
    let col = |j: &DMatrix<f64>| -> Vec<f64> {
        (0..UNKNOWNS)
            .map(|k| j.column(k).norm().max(1e-12))
            .collect()
    };
    let mut scale = col(e.j.as_ref().expect("asked"));
    let mut radius = (2.0 * cost(&e.r)).sqrt().max(1.0);
    let mut mu = 1e-9;
    loop {
        let j = e.j.as_ref().expect("asked");
        let cons = constraints(&x, bounds);
        let radii = vec![radius; UNKNOWNS];
        let step = match bounded_step(j, &e.r, &cons, &scale, &radii, mu) {
            Ok(s) => s,
            Err(err) => {
                log::debug!(
                    "photo fit: step failed at iteration {} x {:?} radius {radius} mu {mu} cost {}: {err}",
                    out.iterations,
                    x,
                    cost(&e.r)
                );
                out.status = LmStatus::StepFailed(err.to_string());
                break;
            }
        };
        out.active = step
            .active
            .iter()
            .map(|&(i, _)| NAMES[cons[i].coeffs[0].0])
            .collect();
        let se = std_errors(j, &e.r);
        let c = cost(&e.r);
        let negligible = (0..UNKNOWNS).all(|k| match &se {
            Some(s) => step.d[k].abs() <= STEP_TOLERANCE * s[k],
            None => step.d[k].abs() <= 1e-12 * (1.0 + x[k].abs()),
        });
        if (negligible && !step.box_active) || step.predicted <= 1e-15 * (1.0 + c) {
            out.status = LmStatus::Converged;
            break;
        }
        if out.iterations >= max_iterations {
            break;
        }
        let mut xn: Vec<f64> = x.iter().zip(&step.d).map(|(a, d)| a + d).collect();
        for &(i, _) in &step.active {
            if let Some((k, at)) = cons[i].boundary(&x) {
                xn[k] = at;
            }
        }
        clamp(&mut xn, bounds);
        let dmax = (0..UNKNOWNS).fold(0.0f64, |m, k| m.max((step.d[k] * scale[k]).abs()));
        match model.evaluate(&xn, true) {
            Some(trial) if c - cost(&trial.r) > 1e-4 * step.predicted => {
                let rho = (c - cost(&trial.r)) / step.predicted;
                out.iterations += 1;
                x = xn;
                e = trial;
                for (s, cn) in scale.iter_mut().zip(col(e.j.as_ref().expect("asked"))) {
                    *s = s.max(cn);
                }
                if rho > 0.75 {
                    mu = (mu / 3.0).max(1e-12);
                    if step.box_active {
                        radius *= 2.0;
                    }
                } else if rho < 0.25 {
                    radius = 0.25 * dmax;
                    mu *= 2.0;
                }
            }
            _ => {
                radius = 0.25 * dmax;
                mu *= 4.0;
                if radius < 1e-14 {
                    out.status = LmStatus::Converged;
                    break;
                }
            }
        }
    }
    out.x = x;
    out.eval = Some(e);
    out
}

/// Round to [`GRID`] and take [`POLISH_STEPS`] Gauss–Newton steps (each
/// kept only if it lowers the cost): a function of the rounded point and
/// the data alone.
pub fn polish(model: &Model, x: &[f64], bounds: &Bounds) -> Option<(Vec<f64>, Evaluation)> {
    let mut x: Vec<f64> = (0..UNKNOWNS)
        .map(|k| (x[k] / GRID[k]).round() * GRID[k])
        .collect();
    clamp(&mut x, bounds);
    let mut e = model.evaluate(&x, true)?;
    for _ in 0..POLISH_STEPS {
        let j = e.j.as_ref().expect("asked");
        let scale: Vec<f64> = (0..UNKNOWNS)
            .map(|k| j.column(k).norm().max(1e-12))
            .collect();
        let cons = constraints(&x, bounds);
        let Ok(step) = bounded_step(j, &e.r, &cons, &scale, &[1e3; UNKNOWNS], 0.0) else {
            break;
        };
        let mut xn: Vec<f64> = x.iter().zip(&step.d).map(|(a, d)| a + d).collect();
        clamp(&mut xn, bounds);
        match model.evaluate(&xn, true) {
            Some(t) if cost(&t.r) <= cost(&e.r) => {
                x = xn;
                e = t;
            }
            _ => break,
        }
    }
    Some((x, e))
}
