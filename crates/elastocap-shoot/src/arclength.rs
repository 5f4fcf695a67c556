//! Pseudo-arclength continuation of the shooting system in a parameter
//! lambda (ln V, or omega2), which passes turning points (folds) where the
//! natural continuation of `continuation.rs` stalls. The path is followed in
//! scaled coordinates u = (x / sc, lambda / sc_lambda); each corrector solves
//! F(x; lambda) = 0 together with the arclength condition
//! t . (u - u_prev) = h, where t is the secant tangent. The first turning
//! point of lambda (where it stops growing towards the target) is a fold of
//! the branch: there is no equilibrium on it beyond that lambda.

use crate::newton::{self, NewtonParams};
use crate::shape::{Problem, M};

/// One converged point of the branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub x: [f64; M],
    pub lam: f64,
}

/// How a followed path ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// The target was reached: the converged state there.
    Reached { x: [f64; M] },
    /// lambda turned back before the target: `points` are the last
    /// converged points, the last one already past the fold (lambda fell).
    Fold { points: Vec<Point> },
}

/// Result of a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub end: End,
    pub iterations: usize,
    pub steps: usize,
}

/// Why the path stopped without reaching the target or a fold.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcStuck {
    /// last converged point
    pub last: Point,
    pub residual: f64,
    pub iterations: usize,
    pub reason: String,
}

const N7: usize = M + 1;

/// The reason of an [`ArcStuck`] that ran out of Newton iterations.
pub const BUDGET: &str = "iteration budget";

fn scale(x: &[f64; M]) -> [f64; M] {
    let mut sc = [0.0; M];
    for i in 0..M {
        sc[i] = x[i].abs().max(0.05);
    }
    sc
}

/// Follow the branch through x0 (converged at lam0) from lam0 towards lam1,
/// with at most `budget` Newton iterations in all (reason "iteration budget").
#[allow(clippy::too_many_arguments)]
pub fn follow<P>(
    problem_at: P,
    x0: [f64; M],
    lam0: f64,
    lam1: f64,
    prm: &NewtonParams,
    first_step: f64,
    max_steps: usize,
    budget: usize,
    deadline: &dyn Fn() -> bool,
) -> Result<Path, ArcStuck>
where
    P: Fn(f64) -> Problem,
{
    follow_traced(
        problem_at, x0, lam0, lam1, prm, first_step, max_steps, budget, deadline, None,
    )
}

/// Points of a path followed through folds (for exploring a branch).
pub type Trace<'a> = &'a mut dyn FnMut(&Point) -> bool;

/// [`follow`], optionally through folds: with `trace`, every converged point
/// is passed to it, folds do not stop the path, and the path ends when the
/// trace returns false.
#[allow(clippy::too_many_arguments)]
pub fn follow_traced<P>(
    problem_at: P,
    x0: [f64; M],
    lam0: f64,
    lam1: f64,
    prm: &NewtonParams,
    first_step: f64,
    max_steps: usize,
    budget: usize,
    deadline: &dyn Fn() -> bool,
    mut trace: Option<Trace<'_>>,
) -> Result<Path, ArcStuck>
where
    P: Fn(f64) -> Problem,
{
    let dir = if lam1 >= lam0 { 1.0 } else { -1.0 };
    // the metric is rescaled at every step by the current point
    let mut sc = scale(&x0);
    let sl = (lam1 - lam0).abs().max(1e-3);
    let u = |x: &[f64; M], lam: f64, sc: &[f64; M]| -> [f64; N7] {
        let mut v = [0.0; N7];
        for i in 0..M {
            v[i] = x[i] / sc[i];
        }
        v[M] = lam / sl;
        v
    };
    // intermediate points need not be at roundoff: the end is polished
    let inner = NewtonParams {
        max_iter: prm.max_iter.min(12),
        tol: prm.tol.max(1e-9),
        ..*prm
    };
    let mut iterations = 0;
    let mut points = vec![Point { x: x0, lam: lam0 }];
    // first tangent: a short natural step in lambda
    let mut dl = first_step * (lam1 - lam0);
    let second = loop {
        let pb = problem_at(lam0 + dl);
        match newton::solve(|y| pb.residual(y), x0, &inner) {
            Ok(s) => {
                iterations += s.iterations;
                break Point {
                    x: s.x,
                    lam: lam0 + dl,
                };
            }
            Err(e) => {
                iterations += e.iterations;
                dl *= 0.25;
                if dl.abs() < 1e-8 * sl {
                    return Err(ArcStuck {
                        last: points[0],
                        residual: e.residual,
                        iterations,
                        reason: e.reason,
                    });
                }
            }
        }
    };
    if dir * (second.lam - lam1) >= 0.0 {
        return Ok(Path {
            end: End::Reached { x: second.x },
            iterations,
            steps: 1,
        });
    }
    points.push(second);
    let dist = |a: &Point, b: &Point| {
        let (ua, ub) = (u(&a.x, a.lam, &sc), u(&b.x, b.lam, &sc));
        ua.iter()
            .zip(&ub)
            .map(|(p, q)| (p - q) * (p - q))
            .sum::<f64>()
            .sqrt()
    };
    let h0 = dist(&points[0], &points[1]);
    let mut h = (2.0 * h0).clamp(1e-4, 0.1);
    let h_max = 0.15;
    let mut steps = 1;
    let mut refinements = 0;
    loop {
        if iterations > budget {
            return Err(ArcStuck {
                last: *points.last().unwrap(),
                residual: f64::INFINITY,
                iterations,
                reason: BUDGET.into(),
            });
        }
        if steps >= max_steps || deadline() {
            let last = *points.last().unwrap();
            return Err(ArcStuck {
                last,
                residual: 0.0,
                iterations,
                reason: if deadline() {
                    "time limit".into()
                } else {
                    "too many continuation steps".into()
                },
            });
        }
        steps += 1;
        let n = points.len();
        let (p0, p1) = (points[n - 2], points[n - 1]);
        sc = scale(&p1.x);
        let (u0, u1) = (u(&p0.x, p0.lam, &sc), u(&p1.x, p1.lam, &sc));
        let mut t = [0.0; N7];
        let mut norm = 0.0;
        for i in 0..N7 {
            t[i] = u1[i] - u0[i];
            norm += t[i] * t[i];
        }
        let norm = norm.sqrt();
        if !(norm > 0.0) {
            return Err(ArcStuck {
                last: p1,
                residual: 0.0,
                iterations,
                reason: "the branch stalled (zero secant)".into(),
            });
        }
        for v in t.iter_mut() {
            *v /= norm;
        }
        // the corrector: the point at scaled arclength hh from p1 along t
        let correct = |hh: f64| {
            let mut y0 = [0.0; N7];
            for i in 0..M {
                y0[i] = p1.x[i] + hh * t[i] * sc[i];
            }
            y0[M] = p1.lam + hh * t[M] * sl;
            let g = |y: &[f64; N7]| -> Result<[f64; N7], String> {
                let mut x = [0.0; M];
                x.copy_from_slice(&y[..M]);
                let r = problem_at(y[M]).residual(&x)?;
                let uy = u(&x, y[M], &sc);
                let mut out = [0.0; N7];
                out[..M].copy_from_slice(&r);
                out[M] = (0..N7).map(|i| t[i] * (uy[i] - u1[i])).sum::<f64>() - hh;
                Ok(out)
            };
            newton::solve(g, y0, &inner).map(|s| {
                let mut x = [0.0; M];
                x.copy_from_slice(&s.x[..M]);
                (Point { x, lam: s.x[M] }, s.iterations)
            })
        };
        match correct(h) {
            Ok((q, its)) => {
                iterations += its;
                // reached the target: land on it along the path (bisection in
                // the arclength, which keeps the crossing before any fold),
                // then polish with a natural solve there
                if dir * (q.lam - lam1) >= 0.0 {
                    // Illinois regula falsi on f(hh) = dir (lambda(hh) - lam1),
                    // bracketed by f(0) < 0 <= f(h)
                    let (mut lo, mut hi) = (0.0, h);
                    let (mut flo, mut fhi) = (dir * (p1.lam - lam1), dir * (q.lam - lam1));
                    let mut best = q;
                    let mut side = 0;
                    for _ in 0..40 {
                        if fhi.abs() <= 1e-8 * sl || hi - lo < 1e-14 {
                            break;
                        }
                        let mut mid = (lo * fhi - hi * flo) / (fhi - flo);
                        if !(mid > lo && mid < hi) {
                            mid = 0.5 * (lo + hi);
                        }
                        match correct(mid) {
                            Ok((m, its)) => {
                                iterations += its;
                                let fm = dir * (m.lam - lam1);
                                if fm >= 0.0 {
                                    hi = mid;
                                    fhi = fm;
                                    best = m;
                                    if side == 1 {
                                        flo *= 0.5;
                                    }
                                    side = 1;
                                } else {
                                    lo = mid;
                                    flo = fm;
                                    if side == -1 {
                                        fhi *= 0.5;
                                    }
                                    side = -1;
                                }
                            }
                            Err(e) => {
                                iterations += e.iterations;
                                hi = 0.5 * (lo + hi);
                            }
                        }
                    }
                    let pb = problem_at(lam1);
                    let fin =
                        newton::solve(|y| pb.residual(y), best.x, prm).map_err(|e| ArcStuck {
                            last: best,
                            residual: e.residual,
                            iterations: iterations + e.iterations,
                            reason: e.reason,
                        })?;
                    return Ok(Path {
                        end: End::Reached { x: fin.x },
                        iterations: iterations + fin.iterations,
                        steps,
                    });
                }
                let turned = dir * (q.lam - p1.lam) < 0.0;
                // a turn close below the target may be a step over the top of
                // a fold that the target lies under: approach it in shorter steps
                let margin = (p1.lam - p0.lam).abs() + (q.lam - p1.lam).abs();
                if turned && trace.is_none() && dir * (lam1 - p1.lam) < margin && refinements < 40 {
                    refinements += 1;
                    if h < 1e-3 * norm && points.len() > 2 {
                        // even short steps forward descend: p1 is already past
                        // the top, step again from p0
                        points.pop();
                        h = 0.25 * norm;
                    } else {
                        h *= 0.25;
                    }
                    continue;
                }
                points.push(q);
                if let Some(tr) = trace.as_mut() {
                    if !tr(&q) {
                        return Ok(Path {
                            end: End::Fold { points },
                            iterations,
                            steps,
                        });
                    }
                } else if turned {
                    let k = points.len().saturating_sub(4);
                    return Ok(Path {
                        end: End::Fold {
                            points: points[k..].to_vec(),
                        },
                        iterations,
                        steps,
                    });
                }
                if points.len() > 8 {
                    points.remove(0);
                }
                if its <= 3 {
                    h = (h * 1.5).min(h_max);
                }
            }
            Err(e) => {
                iterations += e.iterations;
                h *= 0.5;
                if h < 1e-7 {
                    return Err(ArcStuck {
                        last: p1,
                        residual: e.residual,
                        iterations,
                        reason: e.reason,
                    });
                }
            }
        }
    }
}

/// The largest volume of a branch near a fold found by [`follow`] in
/// lambda = ln V: the branch is parametrized by the unknown that changes the
/// most across the fold (V is not monotone there, that unknown is), and V(p)
/// is maximized by successive parabolic interpolation. V(p) solves the
/// shooting system with the volume equation replaced by x[c] = p.
/// Returns (V_max, x there).
pub fn volume_fold(
    pb: &Problem,
    points: &[Point],
    prm: &NewtonParams,
) -> Result<(f64, [f64; M]), String> {
    if points.len() < 2 {
        return Err("too few branch points around the fold".into());
    }
    let sc = scale(&points[0].x);
    let (first, last) = (&points[0], &points[points.len() - 1]);
    let c = (0..M)
        .max_by(|&i, &k| {
            let di = ((last.x[i] - first.x[i]) / sc[i]).abs();
            let dk = ((last.x[k] - first.x[k]) / sc[k]).abs();
            di.total_cmp(&dk)
        })
        .unwrap_or(0);
    let solve_at = |p: f64, from: &[f64; M]| -> Result<(f64, [f64; M]), String> {
        let f = |y: &[f64; M]| {
            let mut r = pb.residual(y)?;
            r[3] = (y[c] - p) / sc[c];
            Ok(r)
        };
        let s = newton::solve(f, *from, prm).map_err(|e| e.reason)?;
        let v = pb.shape(&s.x)?.volume;
        Ok((v, s.x))
    };
    // start at the highest point; bracket with a step from the spread of the points
    let top = points
        .iter()
        .max_by(|a, b| a.lam.total_cmp(&b.lam))
        .copied()
        .unwrap_or(*last);
    let spread = points
        .iter()
        .map(|q| (q.x[c] - top.x[c]).abs())
        .fold(0.0_f64, f64::max);
    let mut d = (0.25 * spread).max(1e-4 * sc[c]);
    let p0 = top.x[c];
    let mut tri: Vec<(f64, f64, [f64; M])> = vec![(p0, top.lam.exp(), top.x)];
    for _ in 0..30 {
        let lo = solve_at(p0 - d, &top.x);
        let hi = solve_at(p0 + d, &top.x);
        if let (Ok(a), Ok(b)) = (lo, hi) {
            tri = vec![(p0 - d, a.0, a.1), tri[0], (p0 + d, b.0, b.1)];
            break;
        }
        d *= 0.5;
    }
    if tri.len() < 3 {
        return Err("the branch near the fold cannot be parametrized".into());
    }
    for _ in 0..60 {
        tri.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (a, b, e) = (tri[0], tri[1], tri[2]);
        let num = (b.0 - a.0).powi(2) * (b.1 - e.1) - (b.0 - e.0).powi(2) * (b.1 - a.1);
        let den = (b.0 - a.0) * (b.1 - e.1) - (b.0 - e.0) * (b.1 - a.1);
        let w = e.0 - a.0;
        let p = if den.abs() > 0.0 && (num / den).is_finite() {
            // a downward parabola has its top there; else walk uphill
            (b.0 - 0.5 * num / den).clamp(a.0 - w, e.0 + w)
        } else if a.1 > e.1 {
            a.0 - w
        } else {
            e.0 + w
        };
        let near = tri
            .iter()
            .min_by(|u, v| (u.0 - p).abs().total_cmp(&(v.0 - p).abs()))
            .map(|t| t.2)
            .unwrap_or(top.x);
        let Ok((v, x)) = solve_at(p, &near) else {
            break;
        };
        let best = tri.iter().map(|t| t.1).fold(f64::MIN, f64::max);
        let moved = (p - b.0).abs();
        // replace the lowest point
        let low = (0..3)
            .min_by(|&i, &l| tri[i].1.total_cmp(&tri[l].1))
            .unwrap_or(0);
        if v > tri[low].1 {
            tri[low] = (p, v, x);
        } else {
            break;
        }
        if moved < 1e-10 * sc[c] || (v - best).abs() <= 1e-15 * v.abs() {
            break;
        }
    }
    let best = tri
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or("no fold point")?;
    Ok((best.1, best.2))
}
