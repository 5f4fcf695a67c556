//! Pseudo-arclength continuation with a secant tangent in scaled
//! coordinates u = (y, lambda / lambda_scale): from the last two points,
//! t = (u1 - u0)/|u1 - u0|, the predictor u1 + h t, the corrector on the
//! plane t . (u - u1) = h. It passes turning points of lambda; a turn is a
//! fold, located by [`crate::fold`]. Requested parameter values (targets)
//! crossed by a step are landed on exactly (a corrector on the plane
//! lambda = target). With `through_folds` the path goes on past each fold
//! (landing on the targets again on the far side) until it leaves the
//! parameter window.

use crate::fold::{self, Sample, Secant};
use crate::{distance, Branch, End, Fold, Options, Path, PathPoint, Plane};

struct Point<S> {
    y: Vec<f64>,
    lambda: f64,
    state: S,
}

/// The plane lambda = value (a natural corrector solved by the arclength corrector).
fn lambda_plane(dim: usize, value: f64, scale: f64) -> Plane {
    Plane {
        normal: vec![0.0; dim],
        normal_lambda: 1.0,
        point: vec![0.0; dim],
        point_lambda: value,
        lambda_scale: scale,
    }
}

/// Follow the branch from `start` (solved at `lambda0`) through `targets`
/// (in order away from `lambda0`) by pseudo-arclength.
pub fn follow_arclength<B: Branch>(
    b: &mut B,
    start: B::State,
    lambda0: f64,
    targets: &[f64],
    opts: &Options,
    keep_steps: bool,
) -> Path<B::State, B::Failure> {
    follow_arclength_revisiting(b, start, lambda0, targets, &[], opts, keep_steps)
}

/// [`follow_arclength`]; with `through_folds`, the values landed on past
/// each fold are `targets` and `revisit` (e.g. the values a sweep reached
/// before the path began).
pub fn follow_arclength_revisiting<B: Branch>(
    b: &mut B,
    start: B::State,
    lambda0: f64,
    targets: &[f64],
    revisit: &[f64],
    opts: &Options,
    keep_steps: bool,
) -> Path<B::State, B::Failure> {
    let mut path = Path {
        points: Vec::new(),
        folds: Vec::new(),
        missed: Vec::new(),
        end: End::Reached,
        steps: 0,
    };
    let Some(&last_target) = targets.last() else {
        return path;
    };
    let scale = targets
        .iter()
        .map(|t| (t - lambda0).abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let dir = (last_target - lambda0).signum();
    // targets still to land on before the first fold, in order
    let mut pending: Vec<f64> = targets.to_vec();
    pending.retain(|&t| t != lambda0);
    // the first point: a short natural step
    let dl = (opts.first_step * scale).min(
        pending
            .first()
            .map_or(f64::INFINITY, |t| (t - lambda0).abs()),
    ) * dir;
    let p0 = Point {
        y: b.coords(&start),
        lambda: lambda0,
        state: start,
    };
    let p1 = match first_point(b, &p0, dl, scale, &mut path.steps) {
        Ok(p1) => p1,
        Err(f) => {
            path.end = End::Stalled {
                failure: Some(f),
                lambda: lambda0,
            };
            return path;
        }
    };
    record(b, &mut path, &mut pending, &p1, keep_steps);
    if pending.is_empty() && !opts.through_folds {
        return path;
    }
    let window = opts.window.unwrap_or_else(|| {
        targets
            .iter()
            .fold((lambda0, lambda0), |(a, c), &t| (a.min(t), c.max(t)))
    });
    let mut walk = Walk {
        b,
        opts,
        path,
        pending,
        targets,
        revisit,
        dir,
        scale,
        window,
        keep: keep_steps,
    };
    walk.arclength(p0, p1);
    walk.path
}

/// The first point of a path: a natural step `dl` from `p0`, quartered on
/// each failure; the last failure once the step falls below 1e-8 of the
/// scale or the budget is spent.
fn first_point<B: Branch>(
    b: &mut B,
    p0: &Point<B::State>,
    mut dl: f64,
    scale: f64,
    steps: &mut usize,
) -> Result<Point<B::State>, B::Failure> {
    loop {
        *steps += 1;
        match b.solve_at(p0.lambda + dl, &p0.state) {
            Ok(s) => {
                return Ok(Point {
                    y: b.coords(&s),
                    lambda: p0.lambda + dl,
                    state: s,
                })
            }
            Err(f) => {
                dl *= 0.25;
                if dl.abs() < 1e-8 * scale || b.expired() {
                    return Err(f);
                }
            }
        }
    }
}

/// The secant through `p0` and `p1` (`d` apart) in scaled coordinates,
/// based at `p1`.
fn secant<S>(p0: &Point<S>, p1: &Point<S>, d: f64, scale: f64) -> Secant {
    Secant {
        t: p1.y.iter().zip(&p0.y).map(|(a, c)| (a - c) / d).collect(),
        t_lambda: (p1.lambda - p0.lambda) / scale / d,
        base: p1.y.clone(),
        base_lambda: p1.lambda,
        scale,
    }
}

/// One pseudo-arclength walk: the branch, the path so far, the targets
/// still to land on and the direction lambda moves in.
struct Walk<'a, B: Branch> {
    b: &'a mut B,
    opts: &'a Options,
    path: Path<B::State, B::Failure>,
    pending: Vec<f64>,
    targets: &'a [f64],
    revisit: &'a [f64],
    dir: f64,
    scale: f64,
    /// the parameter window a path through folds stays in
    window: (f64, f64),
    keep: bool,
}

impl<B: Branch> Walk<'_, B> {
    /// Secant steps from the last two points `p0`, `p1` until the path
    /// ends (its end set in `self.path`).
    fn arclength(&mut self, mut p0: Point<B::State>, mut p1: Point<B::State>) {
        let opts = self.opts;
        let mut h = (2.0 * distance(&p0.y, p0.lambda, &p1.y, p1.lambda, self.scale))
            .clamp(opts.min_step, opts.max_step);
        loop {
            if self.b.expired() {
                self.path.end = End::Expired;
                return;
            }
            if self.path.steps >= opts.max_steps {
                self.path.end = End::MaxSteps;
                return;
            }
            self.path.steps += 1;
            let d = distance(&p0.y, p0.lambda, &p1.y, p1.lambda, self.scale);
            if d.is_nan() || d <= 0.0 {
                self.path.end = End::Stalled {
                    failure: None,
                    lambda: p1.lambda,
                };
                return;
            }
            let sec = secant(&p0, &p1, d, self.scale);
            let known = [Sample {
                hh: 0.0,
                lambda: p1.lambda,
                state: p1.state.clone(),
            }];
            let q = match fold::sample(self.b, &sec, h, &known) {
                Ok(q) => q,
                Err(f) => {
                    h *= 0.5;
                    if h < opts.min_step {
                        self.path.end = End::Stalled {
                            failure: f,
                            lambda: p1.lambda,
                        };
                        return;
                    }
                    continue;
                }
            };
            let cheap = self.b.last_iterations() <= opts.cheap_iterations;
            // a turn of lambda: the fold between p0 and q, the far side
            // walked from its top
            let top = if self.dir * (q.lambda - p1.lambda) < 0.0 {
                match self.pass_fold(&sec, d, &p0, &p1, &q) {
                    Some(top) => Some(top),
                    None => return,
                }
            } else {
                None
            };
            let qp = Point {
                y: self.b.coords(&q.state),
                lambda: q.lambda,
                state: q.state,
            };
            let from = top.as_ref().unwrap_or(&p1);
            land_between(
                self.b,
                &mut self.path,
                &mut self.pending,
                from,
                &qp_as_sample(&qp),
                self.dir,
                self.scale,
                self.keep,
            );
            record_step(self.b, &mut self.path, &qp, self.keep);
            p0 = p1;
            p1 = qp;
            let (lo, hi) = self.window;
            if !opts.through_folds && self.pending.is_empty() {
                self.path.end = End::Reached;
                return;
            }
            if opts.through_folds && (p1.lambda < lo || p1.lambda > hi) {
                self.path.end = End::Reached;
                return;
            }
            if cheap {
                h = (h * opts.grow).min(opts.max_step);
            }
        }
    }

    /// A step from `p1` to `q` whose lambda turned back: the fold between
    /// `p0` (`d` before `p1`) and `q` located, the targets under its top
    /// landed on first and the fold recorded. Without `through_folds` the
    /// path ends there (`None`); with it, the direction reverses, every
    /// target (and revisited value) past the top is pending again, and the
    /// top is returned as the far side's first point.
    fn pass_fold(
        &mut self,
        sec: &Secant,
        d: f64,
        p0: &Point<B::State>,
        p1: &Point<B::State>,
        q: &Sample<B::State>,
    ) -> Option<Point<B::State>> {
        // the extreme of lambda lies between p0 and q
        let tri = vec![
            Sample {
                hh: -d,
                lambda: p0.lambda,
                state: p0.state.clone(),
            },
            Sample {
                hh: 0.0,
                lambda: p1.lambda,
                state: p1.state.clone(),
            },
            q.clone(),
        ];
        let top = fold::locate(self.b, sec, self.dir, tri);
        // targets under the top are reached on the near side first
        land_between(
            self.b,
            &mut self.path,
            &mut self.pending,
            p1,
            &top,
            self.dir,
            self.scale,
            self.keep,
        );
        // the top may lie before p1 (lambda still grew to p1 past it)
        let (stable_before, stable_after) = if top.hh < 0.0 {
            (self.b.stable(&p0.state), self.b.stable(&p1.state))
        } else {
            (self.b.stable(&p1.state), self.b.stable(&q.state))
        };
        self.path.folds.push(Fold {
            lambda: top.lambda,
            state: top.state.clone(),
            direction: self.dir,
            stable_before,
            stable_after,
        });
        if !self.opts.through_folds {
            self.path.end = if self.pending.is_empty() {
                End::Reached
            } else {
                End::Fold
            };
            return None;
        }
        // past the fold every target is met again, in the other direction
        let dir = -self.dir;
        self.dir = dir;
        self.pending = self
            .targets
            .iter()
            .chain(self.revisit)
            .copied()
            .filter(|&v| dir * (v - top.lambda) > 0.0)
            .collect();
        self.pending.sort_by(|a, c| (dir * a).total_cmp(&(dir * c)));
        self.pending.dedup();
        Some(Point {
            y: self.b.coords(&top.state),
            lambda: top.lambda,
            state: top.state,
        })
    }
}

fn qp_as_sample<S: Clone>(p: &Point<S>) -> Sample<S> {
    Sample {
        hh: 0.0,
        lambda: p.lambda,
        state: p.state.clone(),
    }
}

/// Keep an intermediate step point.
fn record_step<B: Branch>(
    b: &mut B,
    path: &mut Path<B::State, B::Failure>,
    p: &Point<B::State>,
    keep: bool,
) {
    if keep {
        let stable = b.stable(&p.state);
        path.points.push(PathPoint {
            lambda: p.lambda,
            state: p.state.clone(),
            stable,
            target: false,
        });
    }
}

/// A point reached by a natural step: a target if it is one.
fn record<B: Branch>(
    b: &mut B,
    path: &mut Path<B::State, B::Failure>,
    pending: &mut Vec<f64>,
    p: &Point<B::State>,
    keep: bool,
) {
    let is_target = pending.first() == Some(&p.lambda);
    if is_target {
        pending.remove(0);
    }
    if is_target || keep {
        let stable = b.stable(&p.state);
        path.points.push(PathPoint {
            lambda: p.lambda,
            state: p.state.clone(),
            stable,
            target: is_target,
        });
    }
}

/// Land on every pending target that lies between `from` and `to` (in the
/// direction `dir`), by a corrector on the plane lambda = target from the
/// linear interpolation of the two states.
#[allow(clippy::too_many_arguments)]
fn land_between<B: Branch>(
    b: &mut B,
    path: &mut Path<B::State, B::Failure>,
    pending: &mut Vec<f64>,
    from: &Point<B::State>,
    to: &Sample<B::State>,
    dir: f64,
    scale: f64,
    _keep: bool,
) {
    let y_to = b.coords(&to.state);
    while let Some(&target) = pending.first() {
        let inside = dir * (target - from.lambda) > 0.0 && dir * (to.lambda - target) >= 0.0;
        if !inside {
            break;
        }
        pending.remove(0);
        let w = (target - from.lambda) / (to.lambda - from.lambda);
        let dy: Vec<f64> = y_to.iter().zip(&from.y).map(|(a, c)| w * (a - c)).collect();
        let guess = b.predict(&from.state, &dy);
        let plane = lambda_plane(from.y.len(), target, scale);
        let solved = match b.solve_on(&plane, &guess, target) {
            Some(Ok((s, _))) => Some(s),
            _ => b.solve_at(target, &guess).ok(),
        };
        match solved {
            Some(state) => {
                let stable = b.stable(&state);
                path.points.push(PathPoint {
                    lambda: target,
                    state,
                    stable,
                    target: true,
                });
            }
            None => path.missed.push(target),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy::Parabola;

    #[test]
    fn stops_at_the_fold_and_locates_it() {
        let mut b = Parabola::default();
        let opts = Options {
            first_step: 0.05,
            min_step: 1e-6,
            max_step: 0.2,
            ..Options::default()
        };
        let p = follow_arclength(&mut b, -1.0, 0.0, &[0.3, 0.6, 1.5], &opts, false);
        assert!(matches!(p.end, End::Fold), "{:?}", p.end);
        assert_eq!(p.folds.len(), 1);
        let f = &p.folds[0];
        assert!((f.lambda - 1.0).abs() < 1e-12, "{}", f.lambda);
        assert!(f.state.abs() < 1e-5, "{}", f.state);
        assert_eq!((f.stable_before, f.stable_after), (Some(true), Some(false)));
        let lam: Vec<f64> = p.points.iter().map(|q| q.lambda).collect();
        assert_eq!(lam, vec![0.3, 0.6]);
        for q in &p.points {
            assert!((q.state * q.state + q.lambda - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn through_the_fold_to_the_far_branch() {
        let mut b = Parabola::default();
        let opts = Options {
            first_step: 0.05,
            min_step: 1e-6,
            max_step: 0.2,
            through_folds: true,
            window: Some((0.0, 1.5)),
            ..Options::default()
        };
        let p = follow_arclength(&mut b, -1.0, 0.0, &[0.3, 0.6, 0.9, 1.5], &opts, false);
        assert!(p.reached(), "{:?}", p.end);
        assert_eq!(p.folds.len(), 1);
        let lam: Vec<f64> = p.points.iter().map(|q| q.lambda).collect();
        assert_eq!(lam, vec![0.3, 0.6, 0.9, 0.9, 0.6, 0.3]);
        // the far branch is the other root, unstable
        for q in &p.points[3..] {
            assert!(q.state > 0.0 && q.stable == Some(false));
            assert!((q.state - (1.0 - q.lambda).sqrt()).abs() < 1e-10);
        }
    }

    #[test]
    fn a_target_just_under_the_top_is_reached() {
        // a long step jumps over the top; the target below it is still landed on
        let mut b = Parabola::default();
        let opts = Options {
            first_step: 0.3,
            min_step: 1e-6,
            max_step: 2.0,
            ..Options::default()
        };
        let p = follow_arclength(&mut b, -1.0, 0.0, &[0.999], &opts, false);
        assert!(p.reached(), "{:?}", p.end);
        assert_eq!(p.points.len(), 1);
        assert!((p.points[0].state + 0.001f64.sqrt()).abs() < 1e-9);
    }
}
