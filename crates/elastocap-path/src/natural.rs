//! Natural-parameter continuation: lambda stepped towards each target with
//! a secant predictor; a failed corrector halves the step, a (cheap)
//! success grows it. It cannot pass a fold: there the step shrinks until
//! the path stalls, and [`crate::arclength`] takes over.

use crate::{Branch, End, Options, Path, PathPoint};

/// Follow the branch from `start` (solved at `lambda0`) to each of
/// `targets` in turn. With `keep_steps`, intermediate points are kept too.
pub fn follow_natural<B: Branch>(
    b: &mut B,
    start: B::State,
    lambda0: f64,
    targets: &[f64],
    opts: &Options,
    keep_steps: bool,
) -> Path<B::State, B::Failure> {
    let range = targets
        .iter()
        .map(|t| (t - lambda0).abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut path = Path {
        points: Vec::new(),
        folds: Vec::new(),
        missed: Vec::new(),
        end: End::Reached,
        steps: 0,
    };
    let (mut lam, mut cur) = (lambda0, start);
    let mut prev: Option<(f64, Vec<f64>)> = None;
    let mut step = opts.first_step;
    for &target in targets {
        while lam != target {
            if b.expired() {
                path.end = End::Expired;
                return path;
            }
            if path.steps >= opts.max_steps {
                path.end = End::MaxSteps;
                return path;
            }
            path.steps += 1;
            let room = target - lam;
            let dl = room.signum() * (step * range).min(room.abs());
            let next = if dl == room { target } else { lam + dl };
            let guess = match &prev {
                Some((lp, yp)) if *lp != lam => {
                    let y = b.coords(&cur);
                    let w = (next - lam) / (lam - lp);
                    let dy: Vec<f64> = y.iter().zip(yp).map(|(a, c)| w * (a - c)).collect();
                    b.predict(&cur, &dy)
                }
                _ => cur.clone(),
            };
            match b.solve_at(next, &guess) {
                Ok(s) => {
                    if b.last_iterations() <= opts.cheap_iterations {
                        step = (step * opts.grow).min(opts.max_step);
                    }
                    prev = Some((lam, b.coords(&cur)));
                    lam = next;
                    cur = s;
                    let at_target = lam == target;
                    if at_target || keep_steps {
                        let stable = b.stable(&cur);
                        path.points.push(PathPoint {
                            lambda: lam,
                            state: cur.clone(),
                            stable,
                            target: at_target,
                        });
                    }
                }
                Err(f) => {
                    step *= 0.5;
                    if step < opts.min_step {
                        path.end = End::Stalled {
                            failure: Some(f),
                            lambda: lam,
                        };
                        return path;
                    }
                }
            }
        }
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy::Parabola;

    #[test]
    fn reaches_every_target_on_the_stable_side() {
        let mut b = Parabola::default();
        let targets = [0.2, 0.5, 0.9];
        let p = follow_natural(&mut b, -1.0, 0.0, &targets, &Options::default(), false);
        assert!(p.reached(), "{:?}", p.end);
        assert_eq!(p.points.len(), 3);
        for (pt, t) in p.points.iter().zip(targets) {
            assert_eq!(pt.lambda, t);
            assert!((pt.state + (1.0 - t).sqrt()).abs() < 1e-12);
            assert_eq!(pt.stable, Some(true));
        }
    }

    #[test]
    fn stalls_at_the_fold() {
        let mut b = Parabola::default();
        let p = follow_natural(&mut b, -1.0, 0.0, &[1.5], &Options::default(), true);
        match p.end {
            End::Stalled { lambda, failure } => {
                assert!(lambda <= 1.0 && lambda > 0.99, "{lambda}");
                assert!(failure.is_some());
            }
            e => panic!("{e:?}"),
        }
    }
}
