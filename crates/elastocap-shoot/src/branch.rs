//! A shooting system as an `elastocap_path::Branch`: states are the
//! shooting unknowns, the natural corrector is Newton on F(x; lambda) = 0,
//! the arclength corrector Newton on F = 0 plus the plane equation (one
//! unknown more: lambda). Every Newton iteration is charged to the solve's
//! [`Work`]; each solve may use at most the iterations still allowed.

use elastocap_path::{Branch, Plane};

use crate::newton::{self, NewtonFailure, NewtonParams};
use crate::shape::Shot;
use crate::stage::Shooting;
use crate::work::Work;

/// Below this magnitude an unknown is measured absolutely, above it
/// relatively (as `x / max(|x|, 0.05)` did in the crate's former follower).
const FLOOR: f64 = 0.05;

/// Scaled coordinate of an unknown: y = asinh(x / FLOOR), so dy = dx / |x|
/// for |x| >> FLOOR and dx / FLOOR near zero; smooth and invertible.
pub fn coord(x: f64) -> f64 {
    (x / FLOOR).asinh()
}

fn uncoord(y: f64) -> f64 {
    FLOOR * y.sinh()
}

/// [`coord`] of every unknown (the path follower's coordinates).
pub fn coords<const N: usize>(x: &[f64; N]) -> Vec<f64> {
    x.iter().map(|&v| coord(v)).collect()
}

/// The unknowns `base` moved by `dy` in [`coord`] space (the predictor).
pub fn step_in_coords<const N: usize>(base: &[f64; N], dy: &[f64]) -> [f64; N] {
    let mut x = *base;
    for (xi, d) in x.iter_mut().zip(dy) {
        *xi = uncoord(coord(*xi) + d);
    }
    x
}

/// The shooting system `system` followed by the path follower.
pub struct ShootBranch<'w, S, const N: usize> {
    pub system: S,
    pub work: &'w mut Work,
    /// Newton tolerance and per-solve iteration cap
    pub newton: NewtonParams,
    last_iterations: usize,
    /// the last corrector failure (the follower's arclength mode keeps none)
    pub last_failure: Option<NewtonFailure>,
}

impl<'w, S: Shooting<N>, const N: usize> ShootBranch<'w, S, N> {
    pub fn new(system: S, work: &'w mut Work, newton: NewtonParams) -> Self {
        ShootBranch {
            system,
            work,
            newton,
            last_iterations: 0,
            last_failure: None,
        }
    }

    /// Record a solve's iterations and failure.
    fn note(
        &mut self,
        out: (Result<Vec<f64>, NewtonFailure>, usize),
    ) -> Result<Vec<f64>, NewtonFailure> {
        self.last_iterations = out.1;
        if let Err(e) = &out.0 {
            self.last_failure = Some(*e);
        }
        out.0
    }
}

/// Newton on `f` from `x0`, capped by and charged to the work budget;
/// also returns the iterations taken.
fn charged<F>(
    work: &mut Work,
    newton: &NewtonParams,
    f: F,
    x0: &[f64],
) -> (Result<Vec<f64>, NewtonFailure>, usize)
where
    F: Fn(&[f64]) -> Result<Vec<f64>, Shot>,
{
    let prm = NewtonParams {
        max_iter: newton.max_iter.min(work.remaining()),
        ..*newton
    };
    match newton::solve(f, x0, &prm) {
        Ok(s) => {
            work.charge(s.iterations, s.residual);
            (Ok(s.x), s.iterations)
        }
        Err(e) => {
            work.charge(e.iterations, e.residual);
            (Err(e), e.iterations)
        }
    }
}

/// The first N entries of `v` as an array.
pub(crate) fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut x = [0.0; N];
    x.copy_from_slice(&v[..N]);
    x
}

impl<S: Shooting<N>, const N: usize> Branch for ShootBranch<'_, S, N> {
    type State = [f64; N];
    type Failure = NewtonFailure;

    fn solve_at(&mut self, lambda: f64, guess: &[f64; N]) -> Result<[f64; N], NewtonFailure> {
        let sys = &self.system;
        let f = |x: &[f64]| sys.residual(lambda, &array(x)).map(|r| r.to_vec());
        let out = charged(self.work, &self.newton, f, guess);
        self.note(out).map(|x| array(&x))
    }

    fn coords(&self, x: &[f64; N]) -> Vec<f64> {
        coords(x)
    }

    fn predict(&self, base: &[f64; N], dy: &[f64]) -> [f64; N] {
        step_in_coords(base, dy)
    }

    fn solve_on(
        &mut self,
        plane: &Plane,
        guess: &[f64; N],
        lambda_guess: f64,
    ) -> Option<Result<([f64; N], f64), NewtonFailure>> {
        // a plane lambda = const is a natural corrector: solve it exactly there
        if plane.normal.iter().all(|&n| n == 0.0) {
            let l = plane.point_lambda;
            return Some(self.solve_at(l, guess).map(|x| (x, l)));
        }
        let mut u0 = guess.to_vec();
        u0.push(lambda_guess);
        let sys = &self.system;
        let f = |u: &[f64]| {
            let x: [f64; N] = array(u);
            let mut r = sys.residual(u[N], &x)?.to_vec();
            let y = coords(&x);
            r.push(plane.distance(&y, u[N]));
            Ok(r)
        };
        let out = charged(self.work, &self.newton, f, &u0);
        Some(self.note(out).map(|u| (array(&u), u[N])))
    }

    fn last_iterations(&self) -> usize {
        self.last_iterations
    }

    fn expired(&self) -> bool {
        self.work.spent()
    }
}
