//! Damped Newton's method with a forward-difference Jacobian and Gaussian
//! elimination with partial pivoting (the systems are 5 x 5).

/// Why Newton stopped without converging.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonFailure {
    pub residual: f64,
    pub iterations: usize,
    pub reason: String,
}

/// Newton parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonParams {
    pub tol: f64,
    pub max_iter: usize,
    /// relative forward-difference step
    pub fd_step: f64,
    /// per-unknown scale floors for the difference step
    pub floor: f64,
}

/// Converged solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solved<const M: usize> {
    pub x: [f64; M],
    pub residual: f64,
    pub iterations: usize,
}

fn norm<const M: usize>(r: &[f64; M]) -> f64 {
    r.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// Solve A d = b in place; `None` when A is singular.
pub fn lu_solve<const M: usize>(mut a: [[f64; M]; M], mut b: [f64; M]) -> Option<[f64; M]> {
    for k in 0..M {
        let p = (k..M).max_by(|&i, &l| a[i][k].abs().total_cmp(&a[l][k].abs()))?;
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
    let mut x = [0.0; M];
    for k in (0..M).rev() {
        let mut s = b[k];
        for c in k + 1..M {
            s -= a[k][c] * x[c];
        }
        x[k] = s / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Solve F(x) = 0 from x0. F may refuse a state (Err) — the step is then halved.
pub fn solve<const M: usize, F>(
    f: F,
    x0: [f64; M],
    prm: &NewtonParams,
) -> Result<Solved<M>, NewtonFailure>
where
    F: Fn(&[f64; M]) -> Result<[f64; M], String>,
{
    let mut x = x0;
    let mut r = f(&x).map_err(|reason| NewtonFailure {
        residual: f64::INFINITY,
        iterations: 0,
        reason,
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
        if it >= prm.max_iter {
            return Err(NewtonFailure {
                residual: rn,
                iterations: it,
                reason: "iteration limit".into(),
            });
        }
        it += 1;
        // forward-difference Jacobian, column by column
        let mut jac = [[0.0; M]; M];
        for c in 0..M {
            let h = prm.fd_step * x[c].abs().max(prm.floor);
            let mut xp = x;
            xp[c] += h;
            let rp = match f(&xp) {
                Ok(rp) => rp,
                Err(_) => {
                    // one-sided the other way
                    xp[c] = x[c] - h;
                    let rm = f(&xp).map_err(|reason| NewtonFailure {
                        residual: rn,
                        iterations: it,
                        reason,
                    })?;
                    let mut neg = [0.0; M];
                    for i in 0..M {
                        neg[i] = 2.0 * r[i] - rm[i];
                    }
                    neg
                }
            };
            for i in 0..M {
                jac[i][c] = (rp[i] - r[i]) / h;
            }
        }
        let mut rhs = r;
        for v in rhs.iter_mut() {
            *v = -*v;
        }
        let d = lu_solve(jac, rhs).ok_or_else(|| NewtonFailure {
            residual: rn,
            iterations: it,
            reason: "singular Jacobian (a fold or a degenerate shape)".into(),
        })?;
        // backtracking on the residual norm
        let mut lam = 1.0;
        let mut accepted = false;
        for _ in 0..20 {
            let mut xt = x;
            for i in 0..M {
                xt[i] += lam * d[i];
            }
            if let Ok(rt) = f(&xt) {
                let tn = norm(&rt);
                if tn.is_finite() && tn < (1.0 - 1e-4 * lam) * rn {
                    x = xt;
                    r = rt;
                    rn = tn;
                    accepted = true;
                    break;
                }
                // at roundoff level a full step that does not increase the residual is fine
                if lam == 1.0 && tn <= rn && tn < 1e3 * prm.tol {
                    x = xt;
                    r = rt;
                    rn = tn;
                    accepted = true;
                    break;
                }
            }
            lam *= 0.5;
        }
        if !accepted {
            return Err(NewtonFailure {
                residual: rn,
                iterations: it,
                reason: "line search failed (no decrease of the residual)".into(),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonlinear_system() {
        let f = |x: &[f64; 2]| Ok([x[0] * x[0] + x[1] * x[1] - 4.0, x[0] - x[1].exp()]);
        let prm = NewtonParams {
            tol: 1e-13,
            max_iter: 50,
            fd_step: 1e-7,
            floor: 1.0,
        };
        let s = solve(f, [1.0, 0.5], &prm).unwrap();
        let r = f(&s.x).unwrap();
        assert!(r[0].abs() < 1e-13 && r[1].abs() < 1e-13);
    }
}
