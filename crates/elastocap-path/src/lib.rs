//! elastocap-path: follow a branch of solutions of F(x, lambda) = 0 as one
//! scalar parameter lambda changes — the one continuation driver of the
//! workspace, used by the FE minimizer and by the shooting solver alike.
//!
//! The problem is a [`Branch`]: it solves F = 0 at a fixed lambda (the
//! natural corrector) and, for pseudo-arclength, on a hyperplane crossing
//! the branch (the arclength corrector). The follower owns step control,
//! predictors, landing on requested parameter values, fold detection and
//! location, and stability bookkeeping:
//!
//! - [`natural`]: lambda stepped towards each target, step halved on
//!   failure and grown on success; it cannot pass a fold (it stalls there);
//! - [`arclength`]: pseudo-arclength with a secant tangent; a turn of
//!   lambda is a fold, located to full precision ([`fold`]) and either the
//!   end of the path or, with `through_folds`, passed.

#![warn(missing_docs)]

pub mod arclength;
pub mod fold;
pub mod natural;

pub use arclength::{follow_arclength, follow_arclength_revisiting};
pub use natural::follow_natural;

/// A one-parameter family of systems F(x, lambda) = 0, as the path
/// follower sees it.
pub trait Branch {
    /// A solved (or predicted) state.
    type State: Clone;
    /// Why a corrector failed.
    type Failure: Clone + std::fmt::Debug;

    /// Natural corrector: solve F(x, lambda) = 0 from `guess`.
    fn solve_at(&mut self, lambda: f64, guess: &Self::State) -> Result<Self::State, Self::Failure>;

    /// Coordinates of a state, each of order one (the follower measures
    /// distances and secants in them, together with lambda / lambda_scale).
    fn coords(&self, state: &Self::State) -> Vec<f64>;

    /// A predicted state: `base` moved by `dy` in coordinates. The default
    /// returns `base` unchanged (no extrapolation).
    fn predict(&self, base: &Self::State, dy: &[f64]) -> Self::State {
        let _ = dy;
        base.clone()
    }

    /// Arclength corrector: solve F(x, lambda) = 0 on the hyperplane
    /// `plane` (in scaled coordinates), from `guess` at `lambda_guess`.
    /// Branches that cannot do this keep the default, which refuses (the
    /// follower then works in natural mode only).
    fn solve_on(
        &mut self,
        plane: &Plane,
        guess: &Self::State,
        lambda_guess: f64,
    ) -> OnPlane<Self::State, Self::Failure> {
        let _ = (plane, guess, lambda_guess);
        None
    }

    /// Whether a solved state is stable (for instance: a minimum of the
    /// energy under the branch's constraints); `None` when not known.
    fn stable(&mut self, state: &Self::State) -> Option<bool> {
        let _ = state;
        None
    }

    /// Corrector iterations of the last solve (step control grows the step
    /// after cheap solves).
    fn last_iterations(&self) -> usize {
        0
    }

    /// True when the solve's budget (time, iterations) is spent: the
    /// follower stops with [`End::Expired`].
    fn expired(&self) -> bool {
        false
    }
}

/// What an arclength corrector returns: `None` when the branch cannot solve
/// on a plane, else the state and its lambda, or why the corrector failed.
pub type OnPlane<S, F> = Option<Result<(S, f64), F>>;

/// The hyperplane n . (y - y0) + n_lambda (lambda - lambda0) / lambda_scale = 0
/// in the branch's coordinates y, with n a unit vector together with n_lambda.
#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    /// the n part of the unit normal, in the branch's coordinates y
    pub normal: Vec<f64>,
    /// the lambda part of the unit normal (n_lambda)
    pub normal_lambda: f64,
    /// the point y0 the plane passes through
    pub point: Vec<f64>,
    /// the parameter value lambda0 at that point
    pub point_lambda: f64,
    /// the scale dividing lambda - lambda0, so lambda and y compare in size
    pub lambda_scale: f64,
}

impl Plane {
    /// Signed distance of (y, lambda) from the plane.
    pub fn distance(&self, y: &[f64], lambda: f64) -> f64 {
        let mut d = self.normal_lambda * (lambda - self.point_lambda) / self.lambda_scale;
        for ((n, a), b) in self.normal.iter().zip(y).zip(&self.point) {
            d += n * (a - b);
        }
        d
    }
}

/// Step control and stopping, the same for both modes. Steps are fractions
/// of the parameter range |lambda_end - lambda_start| (natural mode) or
/// lengths in scaled coordinates (arclength mode).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// first step (default 0.25)
    pub first_step: f64,
    /// the path has stalled when the step falls below this (default 2e-3)
    pub min_step: f64,
    /// largest step (default 0.5)
    pub max_step: f64,
    /// factor after a cheap success (default 1.5)
    pub grow: f64,
    /// a success is cheap when the corrector took at most this many
    /// iterations (default: any success)
    pub cheap_iterations: usize,
    /// steps (successful or not) before giving up (default 2000)
    pub max_steps: usize,
    /// arclength mode: pass folds and go on (default false: stop at the first)
    pub through_folds: bool,
    /// arclength mode: the parameter window the path may explore with
    /// `through_folds` (default: the range between start and end)
    pub window: Option<(f64, f64)>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            first_step: 0.25,
            min_step: 2e-3,
            max_step: 0.5,
            grow: 1.5,
            cheap_iterations: usize::MAX,
            max_steps: 2000,
            through_folds: false,
            window: None,
        }
    }
}

/// A solved point of the path.
#[derive(Debug, Clone)]
pub struct PathPoint<S> {
    /// the parameter value of the point
    pub lambda: f64,
    /// the branch's solved state there
    pub state: S,
    /// the branch's stability verdict
    pub stable: Option<bool>,
    /// true at a requested parameter value (a target), false at an
    /// intermediate step
    pub target: bool,
}

/// A located fold (turning point) of lambda along the branch.
#[derive(Debug, Clone)]
pub struct Fold<S> {
    /// the extreme value of lambda (V_max for a fold in volume)
    pub lambda: f64,
    /// the state there
    pub state: S,
    /// +1: lambda has a maximum there, -1: a minimum
    pub direction: f64,
    /// stability just before the fold, as found
    pub stable_before: Option<bool>,
    /// stability just after the fold, as found
    pub stable_after: Option<bool>,
}

/// How a path ended.
#[derive(Debug, Clone)]
pub enum End<F> {
    /// every target was reached (arclength with `through_folds`: the path
    /// left the window)
    Reached,
    /// lambda turned back before the next target (not passed)
    Fold,
    /// the step shrank below the minimum: the last corrector failure
    Stalled {
        /// the corrector's last failure; `None` when the branch cannot do
        /// arclength or the secant step came out zero or NaN
        failure: Option<F>,
        /// the parameter value of the last solved point, where the path
        /// stopped
        lambda: f64,
    },
    /// `Options::max_steps` steps were taken
    MaxSteps,
    /// the branch's budget ran out
    Expired,
}

/// The result of following a branch.
#[derive(Debug, Clone)]
pub struct Path<S, F> {
    /// solved points in path order (targets, and intermediate points if kept)
    pub points: Vec<PathPoint<S>>,
    /// folds passed or met, in path order
    pub folds: Vec<Fold<S>>,
    /// targets the path crossed but could not land on (their corrector failed)
    pub missed: Vec<f64>,
    /// how the path ended
    pub end: End<F>,
    /// steps taken, accepted or not
    pub steps: usize,
}

impl<S, F> Path<S, F> {
    /// The last solved point.
    pub fn last(&self) -> Option<&PathPoint<S>> {
        self.points.last()
    }
    /// True when every target was reached.
    pub fn reached(&self) -> bool {
        matches!(self.end, End::Reached)
    }
}

/// Distance in scaled coordinates.
pub(crate) fn distance(a: &[f64], la: f64, b: &[f64], lb: f64, scale: f64) -> f64 {
    let mut s = ((la - lb) / scale).powi(2);
    for (x, y) in a.iter().zip(b) {
        s += (x - y).powi(2);
    }
    s.sqrt()
}

#[cfg(test)]
pub(crate) mod toy {
    //! A toy branch with a fold: F(x, lambda) = x^2 + lambda - 1, i.e.
    //! lambda = 1 - x^2, a maximum lambda = 1 at x = 0; stable for x < 0.
    use super::*;

    #[derive(Default)]
    pub struct Parabola {
        pub solves: usize,
    }

    fn newton(mut x: f64, f: impl Fn(f64) -> (f64, f64)) -> Result<f64, String> {
        for k in 0..50 {
            let (r, d) = f(x);
            if r.abs() < 1e-13 {
                return Ok(x);
            }
            if d == 0.0 || k == 49 {
                return Err("singular".into());
            }
            x -= r / d;
        }
        Err("no convergence".into())
    }

    impl Branch for Parabola {
        type State = f64;
        type Failure = String;
        fn solve_at(&mut self, lambda: f64, guess: &f64) -> Result<f64, String> {
            self.solves += 1;
            if lambda > 1.0 {
                return Err("no solution beyond the fold".into());
            }
            newton(*guess, |x| (x * x + lambda - 1.0, 2.0 * x))
        }
        fn coords(&self, s: &f64) -> Vec<f64> {
            vec![*s]
        }
        fn predict(&self, base: &f64, dy: &[f64]) -> f64 {
            base + dy[0]
        }
        fn solve_on(
            &mut self,
            plane: &Plane,
            guess: &f64,
            lambda_guess: f64,
        ) -> OnPlane<f64, String> {
            // two unknowns (x, lambda): F = 0 and the plane, by Newton
            let (mut x, mut l) = (*guess, lambda_guess);
            for _ in 0..50 {
                let r1 = x * x + l - 1.0;
                let r2 = plane.distance(&[x], l);
                if r1.abs() < 1e-13 && r2.abs() < 1e-13 {
                    return Some(Ok((x, l)));
                }
                let (a, b) = (2.0 * x, 1.0);
                let (c, d) = (plane.normal[0], plane.normal_lambda / plane.lambda_scale);
                let det = a * d - b * c;
                if det == 0.0 {
                    return Some(Err("singular".into()));
                }
                x -= (d * r1 - b * r2) / det;
                l -= (-c * r1 + a * r2) / det;
            }
            Some(Err("no convergence".into()))
        }
        fn stable(&mut self, s: &f64) -> Option<bool> {
            Some(*s < 0.0)
        }
    }
}
