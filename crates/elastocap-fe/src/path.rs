//! Path following in one scene parameter (sweeps): the branch of a scene
//! followed through requested values, warm-started point to point on one
//! mesh layout (one symbolic analysis), with step control between values,
//! a fold located by pseudo-arclength where the natural path stalls, and —
//! on request — the branch followed around the fold, every point marked
//! with its stability (KKT inertia). Each reported point is a full solve
//! result: remeshed for its own scene (it equals a cold solve's), checked,
//! and with its error estimate.

use std::sync::Arc;
use std::time::Instant;

use elastocap_model::{NoEquilibrium, Parameter, Scene};
use elastocap_path::{End, Options};

use crate::budget::Clock;
use crate::continuation::{solution_from_state, FeBranch, FeState};
use crate::coords::BranchCoords;
use crate::problem::Problem;
use crate::solution::{Solution, SolveError, Status};
use crate::solver::Solver;

/// What to follow.
#[derive(Debug, Clone, PartialEq)]
pub struct PathRequest {
    /// the scene parameter stepped along the path
    pub parameter: Parameter,
    /// the requested values, in path order
    pub values: Vec<f64>,
    /// step in ln(value) (a parameter over decades: the volume) rather than in the value
    pub log: bool,
    /// follow the branch around folds (pseudo-arclength), reporting the
    /// requested values met again on the far side
    pub through_folds: bool,
}

/// One point of a path: a requested value and its solution (or why none).
#[derive(Debug, Clone)]
pub struct PathPoint {
    /// the requested parameter value, in the parameter's own units
    pub value: f64,
    /// the solve result at `value`; `None` when no equilibrium was reached
    pub solution: Option<Solution>,
    /// when `solution` is `None`: how the attempt ended
    pub status: Status,
    /// when `solution` is `None`: the typed reason there is no equilibrium, if known
    pub reason: Option<NoEquilibrium>,
    /// the KKT inertia says a minimum (volume-controlled stability)
    pub stable: Option<bool>,
    /// on the far side of a fold (`through_folds`)
    pub past_fold: bool,
}

/// A fold met by the path.
#[derive(Debug, Clone)]
pub struct PathFold {
    /// the parameter's extreme value (V_max for the volume)
    pub value: f64,
    /// the located turning-point state as a solution at `value` (the
    /// KKT matrix is singular there: `stable` is false and the error
    /// estimate is present only when the coarser levels turned too)
    pub solution: Option<Box<Solution>>,
    /// the stability just before the fold, as found
    pub stable_before: Option<bool>,
    /// the stability just after the fold, as found
    pub stable_after: Option<bool>,
}

/// Why a path stopped following its branch (typed: a sweep records it).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "end", rename_all = "snake_case")]
pub enum PathEnd {
    /// every requested value was reached (with `through_folds`: the branch
    /// came back out of the requested range)
    Complete,
    /// the branch turns back at a fold at `value` (without
    /// `through_folds`): no equilibrium on it beyond
    Fold {
        /// the parameter's extreme value at the fold
        value: f64,
    },
    /// the corrector failed at every step down to the smallest one: the
    /// branch could not be followed past `value`; `status` is how the last
    /// corrector ended
    Stalled {
        /// the last parameter value reached on the branch
        value: f64,
        /// how the last corrector ended
        status: Status,
    },
    /// `steps` pseudo-arclength steps were taken (the follower's limit)
    /// without reaching the end, last at `value`
    MaxSteps {
        /// the parameter value of the last step
        value: f64,
        /// the number of steps taken
        steps: usize,
    },
    /// the scene's `[solver]` budget ran out at `value`
    Budget {
        /// the parameter value reached when the budget ran out
        value: f64,
    },
}

impl PathEnd {
    /// The parameter value where the branch was left (`None`: complete).
    pub fn value(&self) -> Option<f64> {
        match *self {
            PathEnd::Complete => None,
            PathEnd::Fold { value }
            | PathEnd::Stalled { value, .. }
            | PathEnd::MaxSteps { value, .. }
            | PathEnd::Budget { value } => Some(value),
        }
    }
    /// The JSON `end` name.
    pub fn name(&self) -> &'static str {
        match self {
            PathEnd::Complete => "complete",
            PathEnd::Fold { .. } => "fold",
            PathEnd::Stalled { .. } => "stalled",
            PathEnd::MaxSteps { .. } => "max_steps",
            PathEnd::Budget { .. } => "budget",
        }
    }
    /// One line: why the branch was left, for `parameter` (`None` when complete).
    pub fn describe(&self, parameter: Parameter) -> Option<String> {
        let f = parameter.field();
        let n = |x: f64| elastocap_model::error::Num(x);
        Some(match *self {
            PathEnd::Complete => return None,
            PathEnd::Fold { value } => format!(
                "the branch turns back at a fold at {f} = {}: no equilibrium on it beyond",
                n(value)
            ),
            PathEnd::Stalled { value, status } => format!(
                "the branch could not be followed past {f} = {}: the corrector failed ({status}) \
                 at every step down to the smallest; a finer mesh (--elements) may follow it \
                 further",
                n(value)
            ),
            PathEnd::MaxSteps { value, steps } => format!(
                "the path took its {steps} steps and stopped at {f} = {}",
                n(value)
            ),
            PathEnd::Budget { value } => format!(
                "the scene's [solver] budget (max_iterations, time_limit_s) ran out at {f} = {}",
                n(value)
            ),
        })
    }
}

/// The followed path.
#[derive(Debug, Clone)]
pub struct Path {
    /// the requested values in path order, solved or not
    pub points: Vec<PathPoint>,
    /// the folds met, in path order
    pub folds: Vec<PathFold>,
    /// why the path stopped following the branch
    pub end: PathEnd,
}

impl Solver {
    /// Follow `scene` through `request.values` of `request.parameter`.
    pub fn follow(&mut self, scene: &Scene, request: &PathRequest) -> Result<Path, SolveError> {
        let p = request.parameter;
        let mut path = Path {
            points: Vec::new(),
            folds: Vec::new(),
            end: PathEnd::Complete,
        };
        let Some(&v0) = request.values.first() else {
            return Ok(path);
        };
        let to_internal = |v: f64| if request.log { v.ln() } else { v };
        let from_internal = |l: f64| if request.log { l.exp() } else { l };
        // one layout for the whole path: the scene's element count, never refined
        let first = self.solve_request(
            &crate::request::Request::new(&scene.with(p, v0)?).with_elements(scene.elements()),
        )?;
        let mut good = first.equilibrium().then(|| first.clone());
        path.points.push(point(v0, first, false));
        let mut fold_limit: Option<(f64, NoEquilibrium)> = None;
        let mut k = 1;
        while k < request.values.len() {
            let t0 = Instant::now();
            let v = request.values[k];
            let Some(cur) = good.clone() else {
                // nothing converged yet: cold solves until one does
                let s = self.solve_request(
                    &crate::request::Request::new(&scene.with(p, v)?)
                        .with_elements(scene.elements()),
                )?;
                if s.equilibrium() {
                    good = Some(s.clone());
                }
                path.points.push(timed(point(v, s, false), t0));
                k += 1;
                continue;
            };
            if let Some((limit, reason)) = &fold_limit {
                let dir = (v - cur.scene().parameter(p).unwrap_or(v)).signum();
                if dir * (v - limit) > 0.0 {
                    path.points.push(unsolved(v, Some(reason.clone())));
                    k += 1;
                    continue;
                }
            }
            let target = scene.with(p, v)?;
            // a direct warm step first, sub-steps by natural continuation if it fails
            let s = self.warm(Arc::new(Problem::new(&target)), &cur.state, None)?;
            if s.equilibrium() && s.info.stable {
                good = Some(s.clone());
                path.points.push(timed(point(v, s, false), t0));
                k += 1;
                continue;
            }
            let walked = self.walk_between(scene, p, &cur, v, &to_internal, &from_internal)?;
            match walked {
                Walked::Reached(state) => {
                    let problem = Arc::new(Problem::new(&target));
                    let start = solution_from_state(problem.clone(), state);
                    let s = self.warm(problem, &start.state, None)?;
                    if s.equilibrium() {
                        good = Some(s.clone());
                    }
                    path.points.push(timed(point(v, s, false), t0));
                    k += 1;
                }
                Walked::Stalled(last) => {
                    // pseudo-arclength from the last minimum: a fold, or nothing
                    let remaining: Vec<f64> = request.values[k..].to_vec();
                    let arc = self.arclength(
                        scene,
                        p,
                        &last,
                        &remaining,
                        request,
                        &to_internal,
                        &from_internal,
                    )?;
                    if let Some(f) = arc.folds.first() {
                        let reason = NoEquilibrium::Fold {
                            parameter: p,
                            limit: f.value,
                            requested: v,
                            mechanism: NoEquilibrium::fold_mechanism(scene.kind(), false),
                            limit_error: None,
                        };
                        fold_limit = Some((f.value, reason));
                    }
                    path.folds.extend(arc.folds);
                    if request.through_folds {
                        path.end = arc.end;
                        path.points.extend(arc.points);
                        return Ok(path);
                    }
                    // without through_folds the walk goes on after a stall
                    // (warm or cold at the next value); a fold ends the branch
                    if matches!(arc.end, PathEnd::Fold { .. }) {
                        path.end = arc.end;
                    }
                    // the targets the arclength path landed on before the fold
                    let landed = arc.points.len();
                    path.points.extend(arc.points);
                    k += landed;
                    if landed == 0 {
                        path.points
                            .push(unsolved(v, fold_limit.as_ref().map(|f| f.1.clone())));
                        k += 1;
                    }
                    if let Some(last) = path.points.iter().rev().find_map(|q| q.solution.clone()) {
                        if last.equilibrium() && last.info.stable {
                            good = Some(last);
                        }
                    }
                }
            }
        }
        Ok(path)
    }

    /// Natural continuation on the finest mesh from `cur` to value `v`.
    fn walk_between(
        &mut self,
        scene: &Scene,
        p: Parameter,
        cur: &Solution,
        v: f64,
        to_internal: &dyn Fn(f64) -> f64,
        from_internal: &dyn Fn(f64) -> f64,
    ) -> Result<Walked, SolveError> {
        let clock = Clock::new(scene.budget());
        let scene_at = |l: f64| scene.with(p, from_internal(l)).ok();
        let mut cache = self.take_cache(&cur.state.mesh)?;
        let l0 = to_internal(cur.scene().parameter(p).unwrap_or(v));
        let start = state_of(cur, l0);
        let settings = self.settings().clone();
        let mut branch = FeBranch {
            settings: &settings,
            cache: &mut cache,
            clock: &clock,
            scene_at: &scene_at,
            coords: BranchCoords::at(&cur.state.mesh, &cur.state.u, cur.state.p),
            require_stable: true,
            last_iterations: 0,
        };
        let opts = Options {
            first_step: 0.5,
            min_step: 1e-3,
            max_step: 1.0,
            ..Options::default()
        };
        let walk = elastocap_path::follow_natural(
            &mut branch,
            start.clone(),
            l0,
            &[to_internal(v)],
            &opts,
            true,
        );
        self.put_cache(cache);
        Ok(match walk.end {
            End::Reached => Walked::Reached(walk.points.last().expect("reached").state.clone()),
            _ => Walked::Stalled(walk.points.last().map_or(start, |q| q.state.clone())),
        })
    }

    /// Pseudo-arclength from `last` through `targets`.
    #[allow(clippy::too_many_arguments)]
    fn arclength(
        &mut self,
        scene: &Scene,
        p: Parameter,
        last: &FeState,
        targets: &[f64],
        request: &PathRequest,
        to_internal: &dyn Fn(f64) -> f64,
        from_internal: &dyn Fn(f64) -> f64,
    ) -> Result<Path, SolveError> {
        let t_path = Instant::now();
        let clock = Clock::new(scene.budget());
        let scene_at = |l: f64| scene.with(p, from_internal(l)).ok();
        let mut cache = self.take_cache(&last.mesh)?;
        let settings = self.settings().clone();
        let internal: Vec<f64> = targets.iter().map(|&v| to_internal(v)).collect();
        let revisit: Vec<f64> = request.values.iter().map(|&v| to_internal(v)).collect();
        let (lo, hi) = request
            .values
            .iter()
            .map(|&v| to_internal(v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let opts = Options {
            first_step: 0.02,
            min_step: 1e-7,
            max_step: 0.05,
            grow: 1.5,
            cheap_iterations: 6,
            max_steps: 2000,
            through_folds: request.through_folds,
            window: Some((lo, hi)),
        };
        let found = {
            let mut branch = FeBranch {
                settings: &settings,
                cache: &mut cache,
                clock: &clock,
                scene_at: &scene_at,
                coords: BranchCoords::at(&last.mesh, &last.u, last.p),
                require_stable: false,
                last_iterations: 0,
            };
            elastocap_path::follow_arclength_revisiting(
                &mut branch,
                last.clone(),
                last.lambda,
                &internal,
                &revisit,
                &opts,
                false,
            )
        };
        self.put_cache(cache);
        // the arclength walk's time, shared evenly by the points it landed on
        let share = t_path.elapsed() / found.points.len().max(1) as u32;
        let last_lambda = found.points.last().map_or(last.lambda, |q| q.lambda);
        let end = path_end(&found, last_lambda, from_internal);
        let mut out = Path {
            points: Vec::new(),
            folds: Vec::new(),
            end,
        };
        let mut folds_passed = 0;
        let mut fold_at: Vec<f64> = Vec::new();
        for f in found.folds {
            fold_at.push(f.lambda);
            let value = from_internal(f.lambda);
            let solution = self.fold_solution(scene, p, value, f.state);
            out.folds.push(PathFold {
                value,
                solution,
                stable_before: f.stable_before,
                stable_after: f.stable_after,
            });
        }
        // points in path order; a point is past a fold once its state's
        // stability differs from the start's or a fold value was passed
        let mut seen = std::collections::HashMap::new();
        for q in found.points {
            let v = from_internal(q.lambda);
            let count = seen.entry(v.to_bits()).or_insert(0);
            *count += 1;
            if *count > 1 {
                folds_passed = folds_passed.max(1);
            }
            let problem = Arc::new(Problem::new(&scene.with(p, v)?));
            let t0 = Instant::now();
            let stable = q.state.stable;
            let mut sol = solution_from_state(problem, q.state);
            let clock = Clock::new(scene.budget());
            if self.settings().error_estimate() {
                sol.estimate.coarser = self.companions(&sol, &clock, stable)?;
            }
            let mut sol = self.finish_public(sol);
            sol.info.elapsed = share + t0.elapsed();
            out.points.push(point(v, sol, folds_passed > 0 || !stable));
        }
        Ok(out)
    }
}

impl Solver {
    /// The fold state as a finished solution at `value` (none when the
    /// scene there is refused).
    fn fold_solution(
        &mut self,
        scene: &Scene,
        p: Parameter,
        value: f64,
        state: FeState,
    ) -> Option<Box<Solution>> {
        let problem = Arc::new(Problem::new(&scene.with(p, value).ok()?));
        let stable = state.stable;
        let mut sol = solution_from_state(problem, state);
        if self.settings().error_estimate() {
            let clock = Clock::new(scene.budget());
            sol.estimate.coarser = self.companions(&sol, &clock, stable).unwrap_or_default();
        }
        Some(Box::new(self.finish_public(sol)))
    }
}

/// Why an arclength path stopped, in the parameter's own values
/// (`last_lambda`: the internal parameter of its last point).
fn path_end(
    found: &elastocap_path::Path<FeState, Status>,
    last_lambda: f64,
    from_internal: &dyn Fn(f64) -> f64,
) -> PathEnd {
    match found.end {
        End::Reached => PathEnd::Complete,
        End::Fold => PathEnd::Fold {
            value: found
                .folds
                .last()
                .map_or(from_internal(last_lambda), |f| from_internal(f.lambda)),
        },
        End::Stalled { failure, lambda } => PathEnd::Stalled {
            value: from_internal(lambda),
            status: failure.unwrap_or(Status::ContinuationStalled),
        },
        End::MaxSteps => PathEnd::MaxSteps {
            value: from_internal(last_lambda),
            steps: found.steps,
        },
        End::Expired => PathEnd::Budget {
            value: from_internal(last_lambda),
        },
    }
}

enum Walked {
    Reached(FeState),
    Stalled(FeState),
}

/// The branch state of a solution at internal parameter `lambda`.
fn state_of(s: &Solution, lambda: f64) -> FeState {
    FeState {
        mesh: s.state.mesh.clone(),
        u: s.state.u.clone(),
        p: s.state.p,
        lambda,
        stable: s.info.stable,
        inertia: s.info.kkt_inertia,
        energy: s.info.energy,
        kkt_residual: s.info.kkt_residual,
        iterations: s.info.iterations,
    }
}

/// `pt` with its solution's time set to the time since `t0` (the point's
/// whole attempt, sub-steps included).
fn timed(mut pt: PathPoint, t0: Instant) -> PathPoint {
    if let Some(s) = pt.solution.as_mut() {
        s.info.elapsed = t0.elapsed();
    }
    pt
}

/// A point without a solution: past the fold (`reason`), or where the
/// path stalled.
fn unsolved(value: f64, reason: Option<NoEquilibrium>) -> PathPoint {
    PathPoint {
        value,
        solution: None,
        status: if reason.is_some() {
            Status::NoEquilibrium
        } else {
            Status::ContinuationStalled
        },
        reason,
        stable: None,
        past_fold: false,
    }
}

fn point(value: f64, s: Solution, past_fold: bool) -> PathPoint {
    PathPoint {
        value,
        status: s.status(),
        reason: s.outcome().reason().cloned(),
        stable: Some(s.info.stable),
        past_fold,
        solution: Some(s),
    }
}
