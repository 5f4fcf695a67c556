//! Locating a fold: the extreme value of lambda along the branch near a
//! turn. The branch is parametrized by the distance hh along a fixed
//! secant direction t from a base point (each sample is an arclength
//! corrector on the plane t . (u - u_base) = hh), which stays monotone
//! through the turn; lambda(hh) is then maximized (or minimized) by
//! successive parabolic interpolation, bracketed by three samples.

use crate::{Branch, Plane};

/// One sample of the branch along the secant.
#[derive(Debug, Clone)]
pub struct Sample<S> {
    /// the distance along the secant direction t from the base point (in scaled coordinates)
    pub hh: f64,
    /// the parameter value lambda at the sample
    pub lambda: f64,
    /// the branch's solved state at the sample
    pub state: S,
}

/// A base point and a unit direction in scaled coordinates
/// u = (y, lambda / scale): the branch is sampled on the planes
/// t . (u - u_base) = hh.
#[derive(Debug, Clone)]
pub struct Secant {
    /// the y part of the unit secant direction t
    pub t: Vec<f64>,
    /// the lambda part of the unit secant direction (in scaled coordinates, lambda / scale)
    pub t_lambda: f64,
    /// the base point's coordinates y
    pub base: Vec<f64>,
    /// the base point's parameter value lambda
    pub base_lambda: f64,
    /// the scale dividing lambda in the scaled coordinates u = (y, lambda / scale)
    pub scale: f64,
}

impl Secant {
    /// The plane t . (u - u_base) = hh.
    pub fn plane_at(&self, hh: f64) -> Plane {
        Plane {
            point: self
                .base
                .iter()
                .zip(&self.t)
                .map(|(y, n)| y + hh * n)
                .collect(),
            point_lambda: self.base_lambda + hh * self.t_lambda * self.scale,
            normal: self.t.clone(),
            normal_lambda: self.t_lambda,
            lambda_scale: self.scale,
        }
    }
}

/// The sample at distance `hh`, corrected from the nearest known sample;
/// `Err` carries the corrector's failure (`None`: the branch cannot do
/// arclength).
pub fn sample<B: Branch>(
    b: &mut B,
    sec: &Secant,
    hh: f64,
    known: &[Sample<B::State>],
) -> Result<Sample<B::State>, Option<B::Failure>> {
    let near = known
        .iter()
        .min_by(|a, c| (a.hh - hh).abs().total_cmp(&(c.hh - hh).abs()))
        .ok_or(None)?;
    let plane = sec.plane_at(hh);
    let dy: Vec<f64> = sec.t.iter().map(|n| (hh - near.hh) * n).collect();
    let guess = b.predict(&near.state, &dy);
    let lam_guess = near.lambda + (hh - near.hh) * sec.t_lambda * sec.scale;
    match b.solve_on(&plane, &guess, lam_guess).ok_or(None)? {
        Ok((state, lambda)) => Ok(Sample { hh, lambda, state }),
        Err(f) => Err(Some(f)),
    }
}

/// The extreme of lambda bracketed by `tri` (three samples, the middle one
/// the most extreme in direction `dir`: +1 maximum, -1 minimum).
pub fn locate<B: Branch>(
    b: &mut B,
    sec: &Secant,
    dir: f64,
    mut tri: Vec<Sample<B::State>>,
) -> Sample<B::State> {
    let value = |s: &Sample<B::State>| dir * s.lambda;
    for _ in 0..60 {
        tri.sort_by(|a, c| a.hh.total_cmp(&c.hh));
        let (x0, x1, x2) = (tri[0].hh, tri[1].hh, tri[2].hh);
        let (f0, f1, f2) = (value(&tri[0]), value(&tri[1]), value(&tri[2]));
        let num = (x1 - x0).powi(2) * (f1 - f2) - (x1 - x2).powi(2) * (f1 - f0);
        let den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
        let mut x = if den != 0.0 && (num / den).is_finite() {
            x1 - 0.5 * num / den
        } else {
            f64::NAN
        };
        // fall back to a golden section of the larger interval
        let golden = 0.381_966_011_250_105;
        if !(x > x0 && x < x2) || (x - x1).abs() < 1e-12 * (x2 - x0) {
            x = if x2 - x1 > x1 - x0 {
                x1 + golden * (x2 - x1)
            } else {
                x1 - golden * (x1 - x0)
            };
        }
        if (x2 - x0) < 1e-10 * (x0.abs() + x2.abs()).max(1e-6) {
            break;
        }
        let Ok(s) = sample(b, sec, x, &tri) else {
            break;
        };
        let fs = value(&s);
        let converged = (fs - f1).abs() <= 1e-15 * f1.abs().max(1e-300);
        if fs >= f1 {
            // the new best: keep it in the middle
            if x < x1 {
                tri = vec![tri[0].clone(), s, tri[1].clone()];
            } else {
                tri = vec![tri[1].clone(), s, tri[2].clone()];
            }
        } else if x < x1 {
            tri[0] = s;
        } else {
            tri[2] = s;
        }
        if converged {
            break;
        }
    }
    tri.into_iter()
        .max_by(|a, c| value(a).total_cmp(&value(c)))
        .expect("three samples")
}
