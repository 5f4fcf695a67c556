//! The shape fit shared by pendant and sessile drops: bounded LM from a
//! start, the outliers (dust, a reflection, a bump of the edge finder:
//! points more than [`OUTLIER_SD`] robust standard deviations off) left
//! out, the polish, and the covariance
//!
//!   C = c s^2 (J^T J)^-1,  s^2 = |r|^2 / (n - p),
//!
//! with c the correlation inflation: adjacent edge points share pixels over
//! the arclength L (`EdgeStats::correlation_length_px`, docs/image.md), and
//! what the profile cannot follow (uneven light, the edge model's error) is
//! correlated over longer lengths, so n points carry fewer than n
//! independent errors. c = 1 + 2 sum_k rho_k, the residuals' own
//! autocorrelation along the outline at lags k = 1, 2, ... (Geyer's initial
//! positive sequence: summed while positive, at most 4 L rho lags, rho
//! points per px), the variance factor of a mean of correlated errors.

use elastocap_image::Point;
use nalgebra::DMatrix;

use crate::lm::{self, Bounds, LmStatus};
use crate::residuals::{Evaluation, Model, UNKNOWNS};

/// Points this many robust standard deviations (1.4826 MAD) off the fit are outliers.
pub const OUTLIER_SD: f64 = 5.0;
/// ... but never closer than this to the fit, px.
pub const OUTLIER_FLOOR_PX: f64 = 0.05;

/// A converged shape fit.
#[derive(Clone, Debug)]
pub struct ShapeFit {
    /// The unknowns (apex x, y px, b0 px, beta, tilt rad).
    pub x: Vec<f64>,
    /// The final evaluation (inliers only).
    pub eval: Evaluation,
    /// Their covariance (inflated for the points' correlation).
    pub cov: DMatrix<f64>,
    /// RMS residual of the inliers, px.
    pub residual_rms_px: f64,
    /// Inliers used.
    pub points: usize,
    /// Points left out as outliers.
    pub outliers: usize,
    /// LM iterations (both rounds).
    pub iterations: usize,
    /// The variance inflation for correlated points.
    pub inflation: f64,
    /// The model on the inliers.
    pub model: Model,
}

/// Points per px of arclength along the outline (gaps over 3 px skipped).
pub fn density(points: &[Point]) -> f64 {
    let (mut len, mut n) = (0.0, 0usize);
    for w in points.windows(2) {
        let d = (w[1] - w[0]).norm();
        if d < 3.0 {
            len += d;
            n += 1;
        }
    }
    if len > 0.0 {
        n as f64 / len
    } else {
        1.0
    }
}

/// Fit `model` from `x0`; `correlation_px` the edge errors' correlation length.
pub fn fit(
    model: &Model,
    x0: &[f64],
    bounds: &Bounds,
    correlation_px: f64,
    max_iterations: usize,
) -> Result<ShapeFit, String> {
    let first = lm::fit(model, x0, bounds, max_iterations);
    check(&first.status)?;
    let (xr, e_all) = lm::polish(model, &first.x, bounds)
        .ok_or_else(|| "the profile could not be evaluated at the fit".to_string())?;
    let mut abs: Vec<f64> = e_all.r.iter().map(|v| v.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let robust = 1.4826 * abs[abs.len() / 2];
    let limit = (OUTLIER_SD * robust).max(OUTLIER_FLOOR_PX);
    let keep: Vec<Point> = model
        .points
        .iter()
        .zip(&e_all.r)
        .filter(|(_, r)| r.abs() <= limit)
        .map(|(p, _)| *p)
        .collect();
    let outliers = model.points.len() - keep.len();
    let mut iterations = first.iterations;
    let (model, x, eval) = if outliers == 0 {
        (model.clone(), xr, e_all)
    } else {
        let m = Model {
            points: keep,
            ..model.clone()
        };
        let second = lm::fit(&m, &xr, bounds, max_iterations);
        check(&second.status)?;
        iterations += second.iterations;
        let (x, e) = lm::polish(&m, &second.x, bounds)
            .ok_or_else(|| "the profile could not be evaluated at the fit".to_string())?;
        (m, x, e)
    };
    let n = eval.r.len();
    if n <= UNKNOWNS + 5 {
        return Err(format!("only {n} edge points fit the profile"));
    }
    let j = eval.j.as_ref().expect("polish evaluates the Jacobian");
    let ss: f64 = eval.r.iter().map(|v| v * v).sum();
    let s2 = ss / (n - UNKNOWNS) as f64;
    let max_lag = (4.0 * correlation_px * density(&model.points))
        .ceil()
        .max(1.0) as usize;
    let inflation = inflation(&model.points, &eval.r, max_lag);
    let inv = (j.transpose() * j)
        .cholesky()
        .ok_or_else(|| {
            "the unknowns are not determined by the edge points (singular Jacobian)".to_string()
        })?
        .inverse();
    let cov = inv * (s2 * inflation);
    Ok(ShapeFit {
        x,
        residual_rms_px: (ss / n as f64).sqrt(),
        eval,
        cov,
        points: n,
        outliers,
        iterations,
        inflation,
        model,
    })
}

/// The variance inflation `1 + 2 sum_k rho_k` of residuals `r` at `points`
/// (in outline order; pairs more than 3 px apart per step do not count).
pub fn inflation(points: &[Point], r: &[f64], max_lag: usize) -> f64 {
    let n = r.len();
    let var = r.iter().map(|v| v * v).sum::<f64>() / n as f64;
    if !(var > 0.0) {
        return 1.0;
    }
    let mut sum = 0.0;
    for k in 1..=max_lag.min(n / 4) {
        let (mut c, mut m) = (0.0, 0usize);
        for i in 0..n - k {
            if (points[i + k] - points[i]).norm() <= 3.0 * k as f64 {
                c += r[i] * r[i + k];
                m += 1;
            }
        }
        if m == 0 {
            break;
        }
        let rho = c / m as f64 / var;
        if rho <= 0.0 {
            break;
        }
        sum += rho;
    }
    1.0 + 2.0 * sum
}

fn check(status: &LmStatus) -> Result<(), String> {
    match status {
        LmStatus::Converged => Ok(()),
        LmStatus::MaxIterations => Err("the profile fit reached its iteration limit".into()),
        LmStatus::BadStart => Err("no profile at the starting guess".into()),
        LmStatus::StepFailed(s) => Err(format!("the step QP failed: {s}")),
    }
}

/// The standard error of `f(x)` by the delta method (central differences
/// with steps `h` per unknown).
pub fn delta_se(
    cov: &DMatrix<f64>,
    x: &[f64],
    h: &[f64],
    f: impl Fn(&[f64]) -> Option<f64>,
) -> Option<f64> {
    let mut g = [0.0; UNKNOWNS];
    for k in 0..UNKNOWNS {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[k] += h[k];
        xm[k] -= h[k];
        g[k] = (f(&xp)? - f(&xm)?) / (2.0 * h[k]);
    }
    let mut v = 0.0;
    for a in 0..UNKNOWNS {
        for b in 0..UNKNOWNS {
            v += g[a] * cov[(a, b)] * g[b];
        }
    }
    Some(v.max(0.0).sqrt())
}
