//! Natural-parameter continuation: follow a solution of the shooting system
//! while a parameter t runs from 0 to 1 (gravity switched on, then the
//! volume grown), with a secant predictor and step halving on failure.

use crate::newton::{self, NewtonParams};
use crate::shape::{Problem, M};

/// Where continuation stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Stuck {
    /// parameter value reached
    pub t: f64,
    pub residual: f64,
    pub iterations: usize,
    pub reason: String,
}

/// Result of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Followed {
    pub x: [f64; M],
    pub residual: f64,
    pub iterations: usize,
    pub steps: usize,
}

/// Follow x(t) from t = 0 (x0 need not be converged) to t = 1.
pub fn follow<P>(
    problem_at: P,
    x0: [f64; M],
    prm: &NewtonParams,
    first_step: f64,
    max_steps: usize,
    deadline: &dyn Fn() -> bool,
) -> Result<Followed, Stuck>
where
    P: Fn(f64) -> Problem,
{
    let mut iterations = 0;
    let start = newton::solve(|x| problem_at(0.0).residual(x), x0, prm).map_err(|e| Stuck {
        t: 0.0,
        residual: e.residual,
        iterations: e.iterations,
        reason: e.reason,
    })?;
    iterations += start.iterations;
    let (mut t, mut x, mut res) = (0.0, start.x, start.residual);
    let mut prev: Option<(f64, [f64; M])> = None;
    let mut dt = first_step.min(1.0);
    let mut steps = 0;
    while t < 1.0 {
        if steps >= max_steps || deadline() {
            return Err(Stuck {
                t,
                residual: res,
                iterations,
                reason: if deadline() {
                    "time limit".into()
                } else {
                    "too many continuation steps".into()
                },
            });
        }
        steps += 1;
        let t1 = (t + dt).min(1.0);
        // secant predictor
        let mut guess = x;
        if let Some((tp, xp)) = prev {
            let w = (t1 - t) / (t - tp);
            for i in 0..M {
                guess[i] = x[i] + w * (x[i] - xp[i]);
            }
        }
        let pb = problem_at(t1);
        // from a good predictor Newton converges in a few iterations; more means the step is too long
        let inner = NewtonParams {
            max_iter: prm.max_iter.min(12),
            ..*prm
        };
        match newton::solve(|y| pb.residual(y), guess, &inner) {
            Ok(s) => {
                iterations += s.iterations;
                prev = Some((t, x));
                t = t1;
                x = s.x;
                res = s.residual;
                if s.iterations <= 4 {
                    dt *= 1.6;
                }
            }
            Err(e) => {
                iterations += e.iterations;
                dt *= 0.5;
                if dt < 1e-3 {
                    return Err(Stuck {
                        t,
                        residual: e.residual,
                        iterations,
                        reason: e.reason,
                    });
                }
            }
        }
    }
    Ok(Followed {
        x,
        residual: res,
        iterations,
        steps,
    })
}
