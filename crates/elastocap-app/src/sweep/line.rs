//! One line of a sweep: the path in the inner parameter at one outer value,
//! one `Solver::follow` call (one solver, so one symbolic factorization
//! per mesh layout), turned into points. A failed point keeps its place
//! with its status and reason; nothing here stops the line.

use std::collections::HashSet;
use std::time::Instant;

use elastocap_fe::path::{Path, PathEnd, PathPoint, PathRequest};
use elastocap_fe::{Request, Settings, Solution, Solver};
use elastocap_model::{NoEquilibrium, Parameter, Report, Scene, SceneError, Status};
use serde::{Deserialize, Serialize};

/// Status of a value the scene refuses for a reason that is not physics
/// (only in a grid: each value alone was accepted).
pub const INVALID_SCENE: &str = "invalid scene";
/// Status of a point whose solve could not start (a linear-algebra failure).
pub const SOLVE_ERROR: &str = "solve error";
/// Status of a requested value that the path, through a fold, met on the
/// near side of the branch but not again on the far side: the branch
/// ended first (its `reason` is the end's name, [`PathEnd::name`]).
pub const NOT_REACHED: &str = "not reached";

/// The `reason` of an "invalid scene" point.
pub fn refusal_name(e: &SceneError) -> &'static str {
    match e {
        SceneError::NegativeGammaSl { .. } => "negative_gamma_sl",
        SceneError::CompleteDrying { .. } => "complete_drying",
        SceneError::Compression { .. } => "compression",
        SceneError::CompleteWetting { .. } => "complete_wetting",
        SceneError::OutOfRange { .. } | SceneError::CountOutOfRange { .. } => "out_of_range",
        _ => "invalid",
    }
}

/// One point of a line, in path order.
#[derive(Debug, Clone)]
pub struct Point {
    /// the path parameter's value
    pub inner: f64,
    /// the grid line's value of the outer parameter (`None` for a path)
    pub outer: Option<f64>,
    /// the line it is on (0-based)
    pub line: usize,
    /// position in the line's path order
    pub index: usize,
    /// `Status::as_str`, or [`INVALID_SCENE`] / [`SOLVE_ERROR`]
    pub status: String,
    /// the typed reason's `name()` (no equilibrium), or the refusal's
    /// ([`refusal_name`], an invalid scene)
    pub reason: Option<&'static str>,
    /// a minimum of H_T at fixed volume (`None` without an equilibrium)
    pub stable: Option<bool>,
    /// negative eigenvalues of the KKT matrix (1 at a minimum)
    pub negatives: Option<usize>,
    /// on the far side of a fold (followed with `--through-folds`)
    pub past_fold: bool,
    /// the report of an equilibrium, converged or not resolved (`None` for
    /// every other point)
    pub report: Option<Report>,
    /// work of the attempt, also for a failed one that ran
    pub newton_iterations: Option<usize>,
    /// the scaled KKT residual of the attempt
    pub kkt_residual: Option<f64>,
    /// the point's own solve time where the solver measured it
    pub solve_ms: Option<f64>,
    /// why a failed point failed, one line
    pub message: Option<String>,
    /// the FE state of a converged point, when the job keeps it
    pub solution: Option<Box<Solution>>,
}

impl Point {
    /// The point's equilibrium converged.
    pub fn converged(&self) -> bool {
        self.status == Status::Converged.as_str()
    }
}

/// A fold met by a line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fold {
    /// the line it is on
    pub line: usize,
    /// the line's outer value (`None` for a path)
    pub outer_value: Option<f64>,
    /// the inner parameter's extreme value (V_max for the volume)
    pub value: f64,
    /// the branch before the fold is stable
    pub stable_before: Option<bool>,
    /// the branch after the fold is stable
    pub stable_after: Option<bool>,
}

/// A computed line.
#[derive(Debug, Clone)]
pub struct Line {
    /// the line's index (0-based)
    pub line: usize,
    /// its outer value (`None` for a path)
    pub outer_value: Option<f64>,
    /// its points, in path order
    pub points: Vec<Point>,
    /// the folds it met
    pub folds: Vec<Fold>,
    /// symbolic analyses of the line's solver (1: one layout, as asked)
    pub symbolic_analyses: usize,
    /// `follow` calls (more than one when refused values split the line)
    pub follows: usize,
    /// what the line did besides following (a path split point by point, ...)
    pub notes: Vec<String>,
    /// why the line's path stopped following its branch: the last
    /// `follow`'s end that was not complete (`Complete` otherwise)
    pub end: PathEnd,
    /// the end in words, with the last point reached on the branch
    pub end_message: Option<String>,
    /// wall time of the line (ms)
    pub wall_ms: f64,
}

/// What one line solves: the path parameter through `values` (stepped
/// in ln with `log`) at the outer value.
pub struct LineJob<'a> {
    /// the scene the line starts from
    pub base: &'a Scene,
    /// the path parameter
    pub parameter: Parameter,
    /// its values, in path order
    pub values: &'a [f64],
    /// step the path in ln
    pub log: bool,
    /// the outer parameter and its value on this line (`None` for a path)
    pub outer: Option<(Parameter, f64)>,
    /// the line's index (0-based)
    pub line: usize,
    /// follow the branch around folds
    pub through_folds: bool,
    /// keep each converged point's FE solution (profiles, warm starts)
    pub keep_solutions: bool,
}

impl LineJob<'_> {
    /// Follow the line.
    pub fn run(&self) -> Line {
        let t0 = Instant::now();
        let mut line = Line {
            line: self.line,
            outer_value: self.outer.map(|o| o.1),
            points: Vec::new(),
            folds: Vec::new(),
            symbolic_analyses: 0,
            follows: 0,
            notes: Vec::new(),
            end: PathEnd::Complete,
            end_message: None,
            wall_ms: 0.0,
        };
        let values = self.values.iter().copied();
        let scene = match self.outer {
            Some((p, v)) => self.base.with(p, v),
            None => Ok(self.base.clone()),
        };
        match scene {
            Err(e) => {
                for v in values {
                    self.push(&mut line, self.refused(v, &e));
                }
            }
            Ok(scene) => {
                let mut solver = Solver::new(Settings::default()).expect("default settings");
                // runs of values the scene accepts, each one path
                let mut run: Vec<f64> = Vec::new();
                for v in values {
                    match scene.with(self.parameter, v) {
                        Ok(_) => run.push(v),
                        Err(e) => {
                            self.follow(&mut solver, &scene, std::mem::take(&mut run), &mut line);
                            self.push(&mut line, self.refused(v, &e));
                        }
                    }
                }
                self.follow(&mut solver, &scene, run, &mut line);
                line.symbolic_analyses = solver.symbolic_analyses();
            }
        }
        line.wall_ms = t0.elapsed().as_secs_f64() * 1e3;
        line
    }

    fn push(&self, line: &mut Line, mut p: Point) {
        p.index = line.points.len();
        line.points.push(p);
    }

    /// A point with no solve behind it.
    fn bare(&self, v: f64, status: &str) -> Point {
        Point {
            inner: v,
            outer: self.outer.map(|o| o.1),
            line: self.line,
            index: 0,
            status: status.into(),
            reason: None,
            stable: None,
            negatives: None,
            past_fold: false,
            report: None,
            newton_iterations: None,
            kkt_residual: None,
            solve_ms: None,
            message: None,
            solution: None,
        }
    }

    /// A value the scene refuses: physics (compression, complete wetting)
    /// is "no equilibrium" with its reason, anything else "invalid scene".
    fn refused(&self, v: f64, e: &SceneError) -> Point {
        let mut p = match e.no_equilibrium() {
            Some(r) => {
                let mut p = self.bare(v, Status::NoEquilibrium.as_str());
                p.reason = Some(r.name());
                p
            }
            None => {
                let mut p = self.bare(v, INVALID_SCENE);
                p.reason = Some(refusal_name(e));
                p
            }
        };
        p.message = Some(e.to_string());
        p
    }

    /// Follow `values` from a cold first point; on a solve error, point by point.
    fn follow(&self, solver: &mut Solver, scene: &Scene, values: Vec<f64>, line: &mut Line) {
        if values.is_empty() {
            return;
        }
        line.follows += 1;
        let request = PathRequest {
            parameter: self.parameter,
            values: values.clone(),
            log: self.log,
            through_folds: self.through_folds,
        };
        let path = match solver.follow(scene, &request) {
            Ok(path) => path,
            Err(e) => {
                line.notes.push(format!(
                    "the path from {} = {} stopped ({e}); its points were solved one by one",
                    self.parameter.field(),
                    values[0]
                ));
                return self.one_by_one(solver, scene, &values, line);
            }
        };
        let first_fold = path.folds.first().map(|f| f.value);
        for f in &path.folds {
            line.folds.push(Fold {
                line: self.line,
                outer_value: self.outer.map(|o| o.1),
                value: f.value,
                stable_before: f.stable_before,
                stable_after: f.stable_after,
            });
        }
        let mut reached = HashSet::new();
        for q in &path.points {
            reached.insert(q.value.to_bits());
            let p = self.path_point(q);
            self.push(line, p);
        }
        if path.end != PathEnd::Complete {
            line.end = path.end.clone();
            line.end_message = self.end_message(&path);
        }
        self.unreached_past_folds(&path, &values, &reached, line);
        self.never_met(scene, &values, &reached, first_fold, line);
    }

    /// Why the path stopped, and the last point on the branch: how far it
    /// got (a pendent drop's far branch narrows its contact circle towards
    /// a neck).
    fn end_message(&self, path: &Path) -> Option<String> {
        let last = path.points.iter().rev().find_map(|q| {
            q.solution
                .as_ref()
                .filter(|s| s.converged())
                .map(|s| (q.value, s))
        });
        path.end.describe(self.parameter).map(|why| match last {
            Some((v, sol)) => format!(
                "{why}; the last point on the branch, {} = {}{}, has contact radius a = {}",
                self.parameter.field(),
                elastocap_model::error::Num(v),
                if path.points.iter().any(|q| q.past_fold && q.value == v) {
                    " (past the fold)"
                } else {
                    ""
                },
                elastocap_model::error::Num(elastocap_fe::report::report(sol).contact_radius)
            ),
            None => why,
        })
    }

    /// Through folds: the requested values the far side of the branch did
    /// not come back to because the branch ended first.
    fn unreached_past_folds(
        &self,
        path: &Path,
        values: &[f64],
        reached: &HashSet<u64>,
        line: &mut Line,
    ) {
        if let (true, Some(at), Some(why)) = (
            self.through_folds && !path.folds.is_empty(),
            path.end.value(),
            line.end_message.clone(),
        ) {
            let start_dir = (values[values.len() - 1] - values[0]).signum();
            let dir = if path.folds.len() % 2 == 1 {
                -start_dir
            } else {
                start_dir
            };
            let mut met_after: HashSet<u64> = HashSet::new();
            for q in path.points.iter().filter(|q| q.past_fold) {
                met_after.insert(q.value.to_bits());
            }
            for &v in values {
                if reached.contains(&v.to_bits())
                    && !met_after.contains(&v.to_bits())
                    && dir * (v - at) > 0.0
                {
                    let mut p = self.bare(v, NOT_REACHED);
                    p.reason = Some(path.end.name());
                    p.past_fold = true;
                    p.message = Some(format!("not reached on the far side of the fold: {why}"));
                    self.push(line, p);
                }
            }
        }
    }

    /// The requested values the path never met (beyond a fold it went
    /// around): no equilibrium there, or not reached.
    fn never_met(
        &self,
        scene: &Scene,
        values: &[f64],
        reached: &HashSet<u64>,
        first_fold: Option<f64>,
        line: &mut Line,
    ) {
        for &v in values {
            if reached.contains(&v.to_bits()) {
                continue;
            }
            let mut p = match first_fold {
                Some(limit) => {
                    let r = NoEquilibrium::Fold {
                        parameter: self.parameter,
                        limit,
                        requested: v,
                        mechanism: NoEquilibrium::fold_mechanism(scene.kind(), false),
                        limit_error: None,
                    };
                    let mut p = self.bare(v, Status::NoEquilibrium.as_str());
                    p.reason = Some(r.name());
                    p.message = Some(r.to_string());
                    p
                }
                None => {
                    let mut p = self.bare(v, Status::ContinuationStalled.as_str());
                    p.message = Some("the path did not reach this value".into());
                    p
                }
            };
            p.past_fold = false;
            self.push(line, p);
        }
    }

    /// The fallback when a path cannot continue: each value warm-started
    /// from the last converged point (cold when that fails).
    fn one_by_one(&self, solver: &mut Solver, scene: &Scene, values: &[f64], line: &mut Line) {
        let mut good: Option<Solution> = None;
        for &v in values {
            let target = scene
                .with(self.parameter, v)
                .expect("checked by the caller");
            // one layout: the scene's element count, never refined
            let cold = Request::new(&target).with_elements(scene.elements());
            let mut sol = match &good {
                Some(g) => solver.solve_request(&Request::new(&target).with_start(g.state())),
                None => solver.solve_request(&cold),
            };
            if good.is_some() && sol.as_ref().map_or(true, |s| !s.equilibrium()) {
                sol = solver.solve_request(&cold);
            }
            let p = match sol {
                Ok(sol) => {
                    let p = self.solved_point(v, &sol, false);
                    if sol.equilibrium() {
                        good = Some(sol);
                    }
                    p
                }
                Err(e) => {
                    let mut p = self.bare(v, SOLVE_ERROR);
                    p.message = Some(e.to_string());
                    p
                }
            };
            self.push(line, p);
        }
    }

    fn path_point(&self, q: &PathPoint) -> Point {
        match &q.solution {
            Some(sol) => self.solved_point(q.value, sol, q.past_fold),
            None => {
                let mut p = self.bare(q.value, q.status.as_str());
                p.reason = q.reason.as_ref().map(NoEquilibrium::name);
                p.message = Some(match &q.reason {
                    Some(r) => format!("no equilibrium: {r}"),
                    None => q.status.as_str().to_string(),
                });
                p.past_fold = q.past_fold;
                p
            }
        }
    }

    fn solved_point(&self, v: f64, sol: &Solution, past_fold: bool) -> Point {
        let rep = elastocap_fe::report::report(sol);
        let mut p = self.bare(v, sol.status().as_str());
        p.past_fold = past_fold;
        p.newton_iterations = Some(sol.info().iterations());
        p.kkt_residual = Some(sol.info().kkt_residual()).filter(|r| r.is_finite());
        p.solve_ms = Some(rep.solve_ms).filter(|&t| t > 0.0);
        if !sol.converged() {
            p.reason = sol.outcome().reason().map(NoEquilibrium::name);
            p.message = Some(crate::solve::why_not(sol, &rep));
        }
        // a state the layout does not resolve keeps its numbers (with their
        // conservative estimates); its status says so
        if sol.equilibrium() {
            p.stable = Some(sol.info().stable());
            p.negatives = Some(sol.info().kkt_inertia().negative);
            p.report = Some(rep);
            if self.keep_solutions {
                p.solution = Some(Box::new(sol.clone()));
            }
        }
        p
    }
}
