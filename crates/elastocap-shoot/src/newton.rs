//! Damped Newton's method with a forward-difference Jacobian and Gaussian
//! elimination with partial pivoting (the systems have at most 7 unknowns:
//! the shooting unknowns and, for pseudo-arclength, the parameter).

use std::fmt;

use crate::shape::Shot;

/// Why a Newton solve failed (typed: the path follower classifies by it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cause {
    /// the start state cannot be shot
    Start(Shot),
    /// the iterations allowed to this solve ran out
    IterationLimit,
    /// the Jacobian is singular (a fold or a degenerate shape)
    Singular,
    /// no step along the Newton direction lowers the residual; `shot` is
    /// why the last trial state could not be shot, if it could not
    LineSearch {
        /// the last trial's shot failure (`None`: it was shot)
        shot: Option<Shot>,
    },
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Cause::Start(s) => write!(f, "the start state cannot be shot ({s})"),
            Cause::IterationLimit => f.write_str("Newton ran out of iterations"),
            Cause::Singular => f.write_str("singular Jacobian (a fold or a degenerate shape)"),
            Cause::LineSearch { shot: None } => {
                f.write_str("line search failed (no decrease of the residual)")
            }
            Cause::LineSearch { shot: Some(s) } => {
                write!(f, "line search failed (trial states cannot be shot: {s})")
            }
        }
    }
}

impl Cause {
    /// The shot failure behind this cause, if any.
    pub fn shot(&self) -> Option<Shot> {
        match *self {
            Cause::Start(s) => Some(s),
            Cause::LineSearch { shot } => shot,
            Cause::IterationLimit | Cause::Singular => None,
        }
    }
}

/// Why Newton stopped without converging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonFailure {
    /// max-norm of the residual at the last iterate (inf if never shot)
    pub residual: f64,
    /// iterations done
    pub iterations: usize,
    /// why it stopped
    pub cause: Cause,
}

/// Newton parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonParams {
    /// convergence: max |residual| <= tol
    pub tol: f64,
    /// iterations at most
    pub max_iter: usize,
    /// relative forward-difference step
    pub fd_step: f64,
    /// floor of the per-unknown scale of the difference step
    pub floor: f64,
}

/// Converged solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// the unknowns
    pub x: Vec<f64>,
    /// max-norm of the residual there
    pub residual: f64,
    /// iterations done
    pub iterations: usize,
}

fn norm(r: &[f64]) -> f64 {
    r.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// Solve A d = b (A row-major, n x n); `None` when A is singular.
pub fn lu_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &l| a[i][k].abs().total_cmp(&a[l][k].abs()))?;
        if a[p][k].abs() < 1e-300 || !a[p][k].is_finite() {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (top, rest) = a.split_at_mut(k + 1);
        let pivot = &top[k];
        for (i, row) in rest.iter_mut().enumerate() {
            let m = row[k] / pivot[k];
            for (x, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= m * p;
            }
            b[k + 1 + i] -= m * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let mut s = b[k];
        for c in k + 1..n {
            s -= a[k][c] * x[c];
        }
        x[k] = s / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Forward-difference Jacobian at x (F(x) = r), column by column; a
/// column whose forward state cannot be shot is differenced backwards.
fn jacobian<F>(f: &F, x: &[f64], r: &[f64], prm: &NewtonParams) -> Result<Vec<Vec<f64>>, Shot>
where
    F: Fn(&[f64]) -> Result<Vec<f64>, Shot>,
{
    let n = x.len();
    let mut jac = vec![vec![0.0; n]; n];
    for c in 0..n {
        let h = prm.fd_step * x[c].abs().max(prm.floor);
        let mut xp = x.to_vec();
        xp[c] += h;
        let rp = match f(&xp) {
            Ok(rp) => rp,
            Err(_) => {
                xp[c] = x[c] - h;
                let rm = f(&xp)?;
                (0..n).map(|i| 2.0 * r[i] - rm[i]).collect()
            }
        };
        for i in 0..n {
            jac[i][c] = (rp[i] - r[i]) / h;
        }
    }
    Ok(jac)
}

/// The Newton step still pending at x: -J^-1 F(x) (`None` if singular or
/// not shootable).
pub fn correction<F>(f: F, x: &[f64], prm: &NewtonParams) -> Option<Vec<f64>>
where
    F: Fn(&[f64]) -> Result<Vec<f64>, Shot>,
{
    let r = f(x).ok()?;
    let jac = jacobian(&f, x, &r, prm).ok()?;
    lu_solve(jac, r.iter().map(|v| -v).collect())
}

/// Solve F(x) = 0 from x0. F may refuse a state (Err): a trial step is
/// then halved, a difference step taken the other way.
pub fn solve<F>(f: F, x0: &[f64], prm: &NewtonParams) -> Result<Solved, NewtonFailure>
where
    F: Fn(&[f64]) -> Result<Vec<f64>, Shot>,
{
    let mut x = x0.to_vec();
    let mut r = f(&x).map_err(|s| NewtonFailure {
        residual: f64::INFINITY,
        iterations: 0,
        cause: Cause::Start(s),
    })?;
    let mut rn = norm(&r);
    let mut it = 0;
    loop {
        if rn <= prm.tol {
            return Ok(Solved {
                x,
                residual: rn,
                iterations: it,
            });
        }
        let failure = move |cause, it| NewtonFailure {
            residual: rn,
            iterations: it,
            cause,
        };
        if it >= prm.max_iter {
            return Err(failure(Cause::IterationLimit, it));
        }
        it += 1;
        let jac = jacobian(&f, &x, &r, prm).map_err(|s| failure(Cause::Start(s), it))?;
        let rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        let d = lu_solve(jac, rhs).ok_or_else(|| failure(Cause::Singular, it))?;
        // backtracking on the residual norm
        let mut lam = 1.0;
        let mut accepted = false;
        let mut refused = None;
        for _ in 0..20 {
            let xt: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + lam * b).collect();
            match f(&xt) {
                Ok(rt) => {
                    let tn = norm(&rt);
                    // at roundoff level a full step that does not increase the residual is fine
                    let roundoff = lam == 1.0 && tn <= rn && tn < 1e3 * prm.tol;
                    if tn.is_finite() && (tn < (1.0 - 1e-4 * lam) * rn || roundoff) {
                        x = xt;
                        r = rt;
                        rn = tn;
                        accepted = true;
                        break;
                    }
                }
                Err(s) => refused = Some(s),
            }
            lam *= 0.5;
        }
        if !accepted {
            return Err(failure(Cause::LineSearch { shot: refused }, it));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonlinear_system() {
        let f = |x: &[f64]| Ok(vec![x[0] * x[0] + x[1] * x[1] - 4.0, x[0] - x[1].exp()]);
        let prm = NewtonParams {
            tol: 1e-13,
            max_iter: 50,
            fd_step: 1e-7,
            floor: 1.0,
        };
        let s = solve(f, &[1.0, 0.5], &prm).unwrap();
        let r = f(&s.x).unwrap();
        assert!(r[0].abs() < 1e-13 && r[1].abs() < 1e-13);
    }
}
